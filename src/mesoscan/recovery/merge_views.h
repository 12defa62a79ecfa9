// Several views of one sample merged into one normal map: captures taken
// with the same camera, the screens in different places or the sample
// tilted or moved (each setup.json's sample plane), each recovered on its
// own. Views whose sample plane differs from the first's are registered to
// it through the sample frames: each setup's SampleFromCamera about its
// sample point is the same material frame (exact for a tilt about the
// camera's x or y axis, as `setup` makes it), and their normals
// are turned back into the first view's frame. Where more than one view
// has a normal, the best-lit decode wins: the one with the highest
// highlight level (white - black, as a share of full scale) times its
// confidence.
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
  // Two views' camera intrinsics must agree this closely (relative) to be
  // merged, and sample planes this closely (relative, and radians) to be
  // taken as the same without registration.
  double tolerance = 1e-6;
  void Check() const;  // throws InputError
};

struct MergedViews {
  Recovery merged;          // the first view's setup and pixels, the winners'
                            // values
  Plane<uint8_t> view;      // per pixel: index + 1 of the winning view, 0: none
  std::vector<long> count;  // per view: the first view's pixels it has a
                            // normal for
  std::vector<long> won;    // per view: the pixels it gave the merge
  long merged_count = 0;    // pixels with a normal in the merge
};

// Where each of the first view's pixels lies in another view of the same
// camera: the sample frame (SampleFromCamera about the sample point) of
// each setup is the same material frame, so a base-plane point of the
// first view maps into the other view's camera frame; nearest pixel.
struct ViewRegistration {
  bool identity = true;  // the same sample plane: the same pixels
  Eigen::Matrix3f first_from_other = Eigen::Matrix3f::Identity();
  std::vector<int> source;  // per first-view pixel: the view's pixel, or -1
};

// Identity when the sample planes agree within `tolerance` (relative, and
// radians); throws InputError naming `view` when none of the first view's
// sample falls in the other view's image.
ViewRegistration RegisterView(const Setup& first, const Setup& other,
                              const std::string& view, double tolerance);

// Throws InputError naming the view for a camera that differs from the
// first view's, or a sample plane that shows none of the first view's
// sample.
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
