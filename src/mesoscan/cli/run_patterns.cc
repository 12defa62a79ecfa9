#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"

namespace mesoscan {

int RunPatterns(int argc, char** argv) {
  CLI::App app(
      "Write every pattern of a model as one 8-bit PNG per screen at the "
      "screen's "
      "native resolution (MSB first), plus DIR/manifest.json.",
      "mesoscan patterns");
  std::string model_path, setup_path, out;
  app.add_option("--model", model_path, "model XML")->required();
  app.add_option("--setup", setup_path, "setup.json")->required();
  app.add_option("--out", out, "output folder")->required();
  return RunParsed("patterns", &app, argc, argv, [&] {
    const Model model = ReadModel(model_path);
    const Setup setup = ReadSetup(setup_path);
    WritePatterns(out, model, setup);
    std::printf("wrote %d patterns x %zu screens to %s\n", model.num_patterns(),
                setup.screens.size(), out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
