#include "mesoscan/recovery/merge_views.h"

#include <cmath>

#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;

namespace {

// Throws InputError naming `view` when its camera or sample plane is not the
// first view's: then its pixels see other surface points.
void RequireSameView(const Setup& first, const Setup& other,
                     const std::string& view, double tol) {
  const Camera& a = first.camera;
  const Camera& b = other.camera;
  Require(a.width == b.width && a.height == b.height, view,
          "its camera is " + std::to_string(b.width) + "x" +
              std::to_string(b.height) + " but the first view's is " +
              std::to_string(a.width) + "x" + std::to_string(a.height));
  bool same = (a.K - b.K).norm() <= tol * a.K.norm();
  for (int i = 0; i < 5; ++i)
    same &= std::abs(a.distortion[i] - b.distortion[i]) <= tol;
  Require(same, view,
          "its camera's intrinsics differ from the first view's: the views "
          "must be taken with the same camera and lens setting");
  const double scale = std::max(1.0, first.sample.point.norm());
  Require((first.sample.point - other.sample.point).norm() <= tol * scale &&
              (first.sample.normal - other.sample.normal).norm() <= tol,
          view,
          "its sample plane (camera frame) differs from the first view's: the "
          "camera must stay fixed to the sample (move the screens, or tilt "
          "the sample with its camera)");
}

// Highlight level of a capture: (white - black) / full scale, per pixel.
Plane<float> LevelOf(const fs::path& capture) {
  const CaptureManifest m = ReadCaptureManifest(capture);
  if (m.white.empty()) return Plane<float>();
  const Plane<uint16_t> white = ReadIntensity(m.white);
  Plane<uint16_t> black;
  if (!m.black.empty()) black = ReadIntensity(m.black);
  Plane<float> level(white.width(), white.height());
  for (std::size_t i = 0; i < level.size(); ++i)
    level.data()[i] =
        (float(white.data()[i]) - (black.empty() ? 0.f : black.data()[i])) /
        65535.f;
  return level;
}

}  // namespace

void MergeOptions::Check() const {
  Require(tolerance >= 0 && std::isfinite(tolerance), "merge",
          "tolerance must be >= 0");
}

MergedViews MergeViews(const std::vector<View>& views,
                       const MergeOptions& options) {
  options.Check();
  Require(views.size() >= 2, "merge", "needs two or more views");
  const Recovery& first = views[0].recovery;
  const int w = first.normals.width(), h = first.normals.height();
  for (const View& v : views) {
    RequireSameView(first.setup, v.recovery.setup, v.name, options.tolerance);
    MESO_CHECK(v.recovery.normals.width() == w &&
               v.recovery.normals.height() == h);
    MESO_CHECK(v.level.empty() ||
               (v.level.width() == w && v.level.height() == h));
  }
  MergedViews out;
  out.count.assign(views.size(), 0);
  out.won.assign(views.size(), 0);
  out.view = Plane<uint8_t>(w, h, 0);
  Recovery& m = out.merged;
  m.setup = first.setup;
  m.model = first.model;
  m.method = first.method;
  m.normals = NormalMap(w, h, Eigen::Vector3f::Constant(NAN));
  m.confidence = Plane<float>(w, h, 0.f);
  m.screen_points = ScreenPointMap(w, h);
  bool gloss = false;
  for (const View& v : views) gloss |= !v.recovery.gloss.empty();
  if (gloss) m.gloss = Plane<float>(w, h, NAN);
  for (std::size_t i = 0; i < m.normals.size(); ++i) {
    int best = -1;
    float best_score = -1;
    for (std::size_t k = 0; k < views.size(); ++k) {
      const Recovery& r = views[k].recovery;
      if (!HasNormal(r.normals.data()[i])) continue;
      ++out.count[k];
      const float confidence =
          r.confidence.empty() ? 1.f : r.confidence.data()[i];
      const float level =
          views[k].level.empty() ? 1.f : views[k].level.data()[i];
      const float score = confidence * level;
      if (score > best_score) {
        best_score = score;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) continue;
    const Recovery& r = views[best].recovery;
    ++out.won[best];
    ++out.merged_count;
    out.view.data()[i] = static_cast<uint8_t>(best + 1);
    m.normals.data()[i] = r.normals.data()[i];
    m.confidence.data()[i] =
        r.confidence.empty() ? 1.f : r.confidence.data()[i];
    if (!r.screen_points.point.empty()) {
      m.screen_points.point.data()[i] = r.screen_points.point.data()[i];
      m.screen_points.screen.data()[i] = r.screen_points.screen.data()[i];
    }
    if (gloss && !r.gloss.empty()) m.gloss.data()[i] = r.gloss.data()[i];
  }
  return out;
}

MergedViews MergeCaptures(const std::vector<fs::path>& captures,
                          const RecoverOptions& recover,
                          const MergeOptions& options) {
  options.Check();
  recover.Check();
  Require(captures.size() >= 2, "merge", "needs two or more captures");
  Require(captures.size() <= 254, "merge", "at most 254 views");
  std::vector<View> views;
  for (const fs::path& c : captures) {
    View v;
    v.name = c.string();
    v.recovery = RecoverCapture(c, recover);
    v.level = LevelOf(c);
    if (!views.empty())
      RequireSameView(views[0].recovery.setup, v.recovery.setup, v.name,
                      options.tolerance);
    views.push_back(std::move(v));
  }
  return MergeViews(views, options);
}

void WriteMergedViews(const fs::path& out_dir, const MergedViews& merged) {
  WriteFolderAtomically(out_dir, [&](const fs::path& stage) {
    WriteRecoveryFiles(stage, merged.merged);
    WriteGray8(stage / "view.png", merged.view);
  });
}

}  // namespace mesoscan
