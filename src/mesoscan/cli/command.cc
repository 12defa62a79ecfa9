#include "mesoscan/cli/command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>

#include "mesoscan/util/error.h"

namespace mesoscan {

int Guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const CLI::CallForHelp&) {
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mesoscan %s: %s\n", command.c_str(), e.what());
    return e.get_exit_code() == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "mesoscan %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}

int RunParsed(const std::string& command, CLI::App* app, int argc, char** argv,
              const std::function<int()>& body) {
  try {
    app->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app->exit(e);
  }
  return Guarded(command, body);
}

void ParseSize(const std::string& text, const std::string& option, int* width,
               int* height) {
  int w = 0, h = 0;
  char extra = 0;
  Require(std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &extra) == 2 && w > 0 &&
              h > 0,
          option, "'" + text + "' is not a size like 640x480");
  *width = w;
  *height = h;
}

int RunMain(int argc, char** argv) {
  struct Command {
    const char* name;
    int (*run)(int, char**);
    const char* help;
  };
  static const Command commands[] = {
      {"demo", RunDemo,
       "simulate a scan of a built-in sample, recover it, report accuracy"},
      {"model", RunModel,
       "create a multiplexed illumination model (thesis XML)"},
      {"patterns", RunPatterns,
       "write a model's pattern images for each screen"},
      {"simulate", RunSimulate,
       "render a capture folder of a sample (built-in, normal or height map)"},
      {"sample", RunSample, "write a built-in sample's height map (.npy)"},
      {"capture", RunCapture,
       "show the patterns and photograph them into a capture folder"},
      {"display", RunDisplay,
       "show a test chart or a pattern full screen; list the monitors"},
      {"measure-display", RunMeasureDisplay,
       "settle time and response curve of the display, through the camera"},
      {"import", RunImport,
       "another system's measurement as a capture folder (OpenCSP SOFAST)"},
      {"recover", RunRecover, "decode a capture folder into a normal map"},
      {"merge", RunMerge,
       "recover several views of one sample and merge their normal maps"},
      {"filter", RunFilter, "bilateral-filter a normal map"},
      {"integrate", RunIntegrate,
       "normal map -> height map, mesh, relit picture and scan figure"},
      {"evaluate", RunEvaluate, "compare a normal map with ground truth"},
      {"experiments", RunExperiments,
       "reproduce the thesis's chapter-6 tables on the simulator"},
      {"setup", RunSetup,
       "write setup.json from tape-measure numbers (two screens, or a camera "
       "above one screen)"},
      {"calibrate", RunCalibrate,
       "camera, sample plane and screen poses (mirror, chrome ball); import "
       "OpenCV or tclcalib results; merges into setup.json"},
  };
  if (argc >= 2) {
    for (const Command& c : commands)
      if (std::strcmp(argv[1], c.name) == 0) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(
      argc >= 2 && std::strcmp(argv[1], "--help") != 0 ? stderr : stdout,
      "usage: mesoscan <command> [options]   (mesoscan <command> --help)\n\n");
  for (const Command& c : commands) std::printf("  %-16s %s\n", c.name, c.help);
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 ||
      std::strcmp(argv[1], "-h") == 0)
    return argc < 2 ? 2 : 0;
  std::fprintf(stderr, "mesoscan: unknown command '%s'\n", argv[1]);
  return 2;
}

}  // namespace mesoscan
