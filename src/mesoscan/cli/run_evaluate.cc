#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"

namespace mesoscan {

int RunEvaluate(int argc, char** argv) {
  return Guarded("evaluate", [&] {
    CLI::App app(
        "Compare a recovered normal map with ground truth: the thesis's "
        "measures (black "
        "pixels, average and highest vector distance, eq. 6.1) and angular "
        "errors.",
        "mesoscan evaluate");
    std::string normals, truth, sees;
    double wrong_deg = 5;
    app.add_option("--normals", normals, "recovered normals.npy")->required();
    app.add_option("--truth", truth,
                   "ground-truth normals.npy (a simulated capture's truth/)")
        ->required();
    app.add_option("--sees-screen", sees,
                   "truth/sees_screen.png, for coverage");
    app.add_option("--wrong-deg", wrong_deg, "errors above this count as wrong")
        ->capture_default_str();
    if (const int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
    const NormalMap recovered = ReadNormalsNpy(normals);
    const NormalMap truth_map = ReadNormalsNpy(truth);
    const Plane<uint8_t> mask =
        sees.empty() ? Plane<uint8_t>() : ReadMask(sees);
    const Metrics m = Evaluate(recovered, truth_map, mask, wrong_deg);
    std::printf("%s%s", MetricsHeader().c_str(),
                MetricsRow(normals, m).c_str());
    return 0;
  });
}

}  // namespace mesoscan
