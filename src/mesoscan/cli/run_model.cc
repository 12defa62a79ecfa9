#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/acquisition/display_check.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/illumination/demultiplex.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunModel(int argc, char** argv) {
  CLI::App app(
      "Create a multiplexed illumination model: the thesis's XML file (fig. "
      "5.2) "
      "with its multiplex and demultiplex matrices beside it.",
      "mesoscan model");
  app.require_subcommand(1);
  CLI::App* create = app.add_subcommand("create", "create a model file");
  std::string type = "CODEDILLUMINATION_GRAY_COMPLEMENTS", out, name;
  int horizontal = 64, vertical = 64;
  bool least_squares = false;
  std::vector<double> periods{1024, 128, 16};
  int steps = 4;
  double gamma = 2.2;
  create
      ->add_option(
          "--type", type,
          "SINGLE, CODEDILLUMINATION, CODEDILLUMINATION_COMPLEMENTS, "
          "CODEDILLUMINATION_GRAY, CODEDILLUMINATION_GRAY_COMPLEMENTS, "
          "CODEDILLUMINATION_XOR_COMPLEMENTS, HADAMARD, PHASESHIFT")
      ->capture_default_str();
  std::string material;
  create->add_option(
      "--material", material,
      "what the sample is made of: mirror, metal or dielectric (plastic, "
      "paint, lacquer, tape, leather, skin); picks the recommended --type and "
      "--periods unless they are given");
  create->add_option("--horizontal", horizontal, "lights across (all screens)")
      ->capture_default_str();
  create->add_option("--vertical", vertical, "lights down")
      ->capture_default_str();
  create->add_option("--name", name, "model name (default: type and size)");
  create
      ->add_option("--periods", periods,
                   "PHASESHIFT: sinusoid periods in screen pixels, coarse "
                   "to fine (a coarsest one at least the screens' width "
                   "and height decodes directly; otherwise all are searched)")
      ->delimiter(',')
      ->capture_default_str();
  create->add_option("--steps", steps, "PHASESHIFT: shifts per period")
      ->capture_default_str();
  create
      ->add_option("--gamma", gamma,
                   "PHASESHIFT: display gamma that the pattern values "
                   "pre-compensate")
      ->capture_default_str();
  std::vector<double> periods_y, values, origin, direction;
  bool cycles = false, linear = false;
  create
      ->add_option("--periods-y", periods_y,
                   "PHASESHIFT: the y axis's own periods (default: --periods)")
      ->delimiter(',');
  create->add_flag("--cycles", cycles,
                   "PHASESHIFT: periods are cycles across the desktop's "
                   "width (x) or height (y), not pixels (OpenCSP's way)");
  create
      ->add_option("--values", values,
                   "PHASESHIFT: MIN,MAX display values the patterns span "
                   "(default 0,255)")
      ->delimiter(',')
      ->expected(2);
  create
      ->add_option("--origin", origin,
                   "PHASESHIFT: X,Y where each phase is 0, as a fraction of "
                   "the desktop's width and height (default 0,0)")
      ->delimiter(',')
      ->expected(2);
  create
      ->add_option("--direction", direction,
                   "PHASESHIFT: X,Y, each 1 (phase grows with the position) "
                   "or -1 (default 1,1)")
      ->delimiter(',')
      ->expected(2);
  create->add_flag("--linear", linear,
                   "PHASESHIFT: values linear in the cosine (gamma 1, not "
                   "pre-compensated); recover linearises the photos with "
                   "the setup's display response (measure-display "
                   "--save-response)");
  std::string profile_path;
  create->add_option("--display-profile", profile_path,
                     "PHASESHIFT: take the gamma from this display.json "
                     "(mesoscan measure-display)");
  create->add_option("--out", out, "model XML file to write")->required();
  create->add_flag("--least-squares", least_squares,
                   "demultiplex by the thesis's per-row constrained least "
                   "squares (eq. 4.13) "
                   "instead of the closed form");
  return RunParsed("model", &app, argc, argv, [&] {
    if (!material.empty()) {
      const ModelRecommendation rec =
          RecommendedModel(ParseMaterial(material, "--material"));
      if (create->count("--type") == 0) type = ModelTypeName(rec.type);
      if (create->count("--periods") == 0) periods = rec.periods;
      if (create->count("--steps") == 0) steps = rec.steps;
      std::printf("recommended for %s: %s", material.c_str(),
                  ModelTypeName(rec.type).c_str());
      for (std::size_t i = 0; i < rec.periods.size(); ++i)
        std::printf("%s%g", i ? "," : " ", rec.periods[i]);
      std::printf(" x %d (%s)\n", rec.steps, rec.why.c_str());
    }
    const ModelType model_type = ParseModelType(type);
    if (!profile_path.empty()) {
      Require(model_type == ModelType::kPhaseShift, "--display-profile",
              "only PHASESHIFT patterns have grey levels to pre-compensate");
      Require(create->count("--gamma") == 0, "--display-profile",
              "give it or --gamma, not both");
      gamma = ReadDisplayProfile(profile_path).gamma;
    }
    if (linear) {
      Require(create->count("--gamma") == 0 && profile_path.empty(), "--linear",
              "means gamma 1: give no --gamma or --display-profile");
      gamma = 1;
    }
    if (model_type == ModelType::kPhaseShift) {
      Model model = CreatePhaseShiftModel(
          cycles ? std::vector<double>{1e9} : periods, steps, gamma, name);
      model.phase.periods = periods;
      model.phase.periods_y = periods_y;
      model.phase.cycles = cycles;
      if (!values.empty()) {
        model.phase.value_min = values[0];
        model.phase.value_max = values[1];
      }
      for (int a = 0; a < 2; ++a) {
        if (!origin.empty()) model.phase.origin[a] = origin[a];
        if (!direction.empty()) {
          Require(direction[a] == 1 || direction[a] == -1, "--direction",
                  "each value must be 1 or -1");
          model.phase.direction[a] = static_cast<int>(direction[a]);
        }
      }
      if (name.empty() && cycles) {
        char text[64];
        model.name = "PHASESHIFT_cycles";
        for (double p : periods) {
          std::snprintf(text, sizeof(text), "_%g", p);
          model.name += text;
        }
        model.name += "x" + std::to_string(steps);
      }
      model.Check("model create");
      WriteModel(out, model);
      std::printf(
          "wrote %s: PHASESHIFT, %d + %d periods%s x %d steps, %d patterns\n",
          out.c_str(), model.phase.NumPeriods(0), model.phase.NumPeriods(1),
          cycles ? " (cycles)" : "", steps, model.num_patterns());
      return 0;
    }
    Model model = CreateModel(model_type, horizontal, vertical, name);
    if (least_squares && model.IsCoded())
      model.demultiplex =
          DemultiplexConstrainedLeastSquares(model.multiplex.cast<double>())
              .cast<float>();
    WriteModel(out, model);
    std::printf("wrote %s: %s, %d x %d lights, %d patterns\n", out.c_str(),
                ModelTypeName(model.type).c_str(), horizontal, vertical,
                model.num_patterns());
    return 0;
  });
}

}  // namespace mesoscan
