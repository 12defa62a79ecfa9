#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/interop/sofast_compare.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunEvaluate(int argc, char** argv) {
  CLI::App app(
      "Compare a recovered normal map with ground truth: the thesis's "
      "measures (black "
      "pixels, average and highest vector distance, eq. 6.1) and angular "
      "errors.",
      "mesoscan evaluate");
  std::string normals, truth, sees, capture, confidence;
  std::vector<std::string> sofast;
  double wrong_deg = 5;
  RecoverOptions recover;
  RecoverFlags flags;
  app.add_option("--normals", normals, "recovered normals.npy");
  app.add_option("--truth", truth,
                 "ground-truth normals.npy (a simulated capture's truth/)");
  app.add_option("--sofast-expected", sofast,
                 "OpenCSP results (.h5, one or more): recover --capture and "
                 "compare coverage, screen points and normals with them");
  app.add_option("--capture", capture,
                 "with --sofast-expected: a capture folder from `import "
                 "sofast` (recovered with the recover options below)");
  AddRecoverOptions(&app, &recover, &flags);
  app.add_option("--sees-screen", sees, "truth/sees_screen.png, for coverage");
  app.add_option("--wrong-deg", wrong_deg, "errors above this count as wrong")
      ->capture_default_str();
  app.add_option("--confidence", confidence,
                 "the result's within_1deg.png (or confidence.png): also "
                 "print, per threshold, the pixels at or above it, their "
                 "mean stated share, their share within 1 deg and their mean "
                 "error");
  return RunParsed("evaluate", &app, argc, argv, [&] {
    if (!sofast.empty()) {
      Require(!capture.empty(), "--sofast-expected", "needs --capture DIR");
      FinishRecoverOptions(flags, &recover);
      std::printf("%s\n", FormatSofastHeader().c_str());
      for (const std::string& expected : sofast)
        std::printf("%s\n", FormatSofastRow(
                                CompareWithSofast(capture, expected, recover))
                                .c_str());
      return 0;
    }
    Require(!normals.empty() && !truth.empty(), "evaluate",
            "needs --normals and --truth (or --sofast-expected and --capture)");
    const NormalMap recovered = ReadNormalsNpy(normals);
    const NormalMap truth_map = ReadNormalsNpy(truth);
    const Plane<uint8_t> mask =
        sees.empty() ? Plane<uint8_t>() : ReadMask(sees);
    const Metrics m = Evaluate(recovered, truth_map, mask, wrong_deg);
    // Read before anything is printed: a bad file prints nothing.
    const Plane<uint8_t> confidence_map =
        confidence.empty() ? Plane<uint8_t>() : ReadGray8(confidence);
    std::vector<ConfidenceBin> bins;
    if (!confidence.empty()) {
      Require(confidence_map.width() == truth_map.width() &&
                  confidence_map.height() == truth_map.height(),
              confidence,
              "is " + std::to_string(confidence_map.width()) + "x" +
                  std::to_string(confidence_map.height()) +
                  ", the normals are " + std::to_string(truth_map.width()) +
                  "x" + std::to_string(truth_map.height()));
      bins = ErrorsByConfidence(recovered, truth_map, confidence_map,
                                {0, 64, 128, 192, 230, 243, 250, 255});
    }
    std::printf("%s%s", MetricsHeader().c_str(),
                MetricsRow(normals, m).c_str());
    if (!bins.empty()) std::printf("\n%s", ConfidenceTable(bins).c_str());
    return 0;
  });
}

}  // namespace mesoscan
