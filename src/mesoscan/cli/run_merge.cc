#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/recovery/merge_views.h"

namespace mesoscan {

int RunMerge(int argc, char** argv) {
  CLI::App app(
      "Recover two or more captures of the same sample, taken with the same "
      "camera, the screens in different places or the sample tilted (each "
      "setup.json's sample plane), and merge them into the first view's "
      "pixels: per pixel the best-lit decode.",
      "mesoscan merge");
  std::vector<std::string> captures;
  std::string out;
  RecoverOptions options;
  RecoverFlags flags;
  MergeOptions merge;
  app.add_option("--captures", captures, "capture folders, one per view")
      ->required();
  app.add_option("--out", out, "output folder")->required();
  AddRecoverOptions(&app, &options, &flags);
  return RunParsed("merge", &app, argc, argv, [&] {
    FinishRecoverOptions(flags, &options);
    const MergedViews m = MergeCaptures(
        std::vector<std::filesystem::path>(captures.begin(), captures.end()),
        options, merge);
    WriteMergedViews(out, m);
    const double pixels = static_cast<double>(m.merged.normals.size());
    for (std::size_t k = 0; k < captures.size(); ++k)
      std::printf(
          "view %zu (%s): %ld pixels have a normal (%.1f %%), %ld "
          "given to the merge\n",
          k + 1, captures[k].c_str(), m.count[k], 100.0 * m.count[k] / pixels,
          m.won[k]);
    std::printf(
        "merged: %ld pixels have a normal (%.1f %%); wrote %s "
        "(recover's files and view.png)\n",
        m.merged_count, 100.0 * m.merged_count / pixels, out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
