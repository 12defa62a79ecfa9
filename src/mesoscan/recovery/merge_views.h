// Several views of one sample merged into one normal map: captures taken
// with the screens in different places (moved, or the sample stage with
// its camera tilted in front of them), each recovered on its own. Where
// more than one view has a normal, the best-lit decode wins: the one with
// the highest highlight level (white - black, as a share of full scale)
// times its confidence.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/recovery/capture_recovery.h"

namespace mesoscan {

// One recovered view and its highlight level per pixel (white - black, as
// a share of full scale; empty: 1 everywhere).
struct View {
  std::string name;  // for messages: its capture folder
  Recovery recovery;
  Plane<float> level;
};

struct MergeOptions {
  // Two views' camera intrinsics and sample planes must agree this closely
  // (relative, and mm / radians) for their pixels to see the same points.
  double tolerance = 1e-6;
  void Check() const;  // throws InputError
};

struct MergedViews {
  Recovery merged;          // the first view's setup, the winners' values
  Plane<uint8_t> view;      // per pixel: index + 1 of the winning view, 0: none
  std::vector<long> count;  // per view: its pixels with a normal
  std::vector<long> won;    // per view: the pixels it gave the merge
  long merged_count = 0;    // pixels with a normal in the merge
};

// Throws InputError naming the view for images of another size, or a
// camera or sample plane that differs from the first view's.
MergedViews MergeViews(const std::vector<View>& views,
                       const MergeOptions& options);

// Recovers each capture folder (as `mesoscan recover` does) and merges them.
MergedViews MergeCaptures(const std::vector<std::filesystem::path>& captures,
                          const RecoverOptions& recover,
                          const MergeOptions& options);

// What `mesoscan merge` writes: WriteRecovery's files of the merge, plus
// view.png (index + 1 of the view each normal came from; 0: none); all or
// none.
void WriteMergedViews(const std::filesystem::path& out_dir,
                      const MergedViews& merged);

}  // namespace mesoscan
