#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunSample(int argc, char** argv) {
  CLI::App app(
      "Write a built-in sample's height map (.npy of float32 mm, row 0 on "
      "top, centred on the sample point), as `simulate --height-map` and "
      "tools/blender_reference read it.",
      "mesoscan sample");
  std::string name = "wall", size = "600x450", out;
  double mm_per_pixel = 0.1;
  app.add_option("--name", name, "wall, bumps, coin or flat")
      ->capture_default_str();
  app.add_option("--size", size, "grid size")->capture_default_str();
  app.add_option("--mm-per-pixel", mm_per_pixel, "grid pitch on the plane")
      ->capture_default_str();
  app.add_option("--out", out, ".npy file to write")->required();
  return RunParsed("sample", &app, argc, argv, [&] {
    int width = 0, height = 0;
    ParseSize(size, "--size", &width, &height);
    const Plane<float> map =
        BuiltInHeightMap(name, width, height, mm_per_pixel);
    WriteNpy(
        out,
        {static_cast<std::size_t>(height), static_cast<std::size_t>(width)},
        map.data());
    const auto [lo, hi] =
        std::minmax_element(map.data(), map.data() + map.size());
    std::printf("wrote %s: %s, %dx%d at %.4g mm, heights %.4g to %.4g mm\n",
                out.c_str(), name.c_str(), width, height, mm_per_pixel, *lo,
                *hi);
    return 0;
  });
}

}  // namespace mesoscan
