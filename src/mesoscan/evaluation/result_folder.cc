#include "mesoscan/evaluation/result_folder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>

#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/evaluation/visualize.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/json_file.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

// An H x W x channels npy file of the normals' size, as floats.
NpyArray ReadSized(const fs::path& path, int w, int h, std::size_t channels) {
  NpyArray a = ReadNpy(path);
  std::vector<std::size_t> want = {std::size_t(h), std::size_t(w)};
  if (channels > 1) want.push_back(channels);
  Require(a.shape == want, path.string(),
          "is not " + std::to_string(h) + " x " + std::to_string(w) +
              (channels > 1 ? " x " + std::to_string(channels) : "") +
              " (the normals' size)");
  return a;
}

// The same into `plane`, one T per pixel (float, or a vector of floats).
template <typename T>
void ReadSizedNpy(const fs::path& path, int w, int h, Plane<T>* plane) {
  static_assert(sizeof(T) % sizeof(float) == 0);
  const NpyArray a = ReadSized(path, w, h, sizeof(T) / sizeof(float));
  *plane = Plane<T>(w, h);
  std::copy(a.values.begin(), a.values.end(),
            reinterpret_cast<float*>(plane->data()));
}

Plane<uint8_t> ReadSizedGray(const fs::path& path, int w, int h) {
  Plane<uint8_t> p = ReadGray8(path);
  Require(p.width() == w && p.height() == h, path.string(),
          "is " + std::to_string(p.width()) + " x " +
              std::to_string(p.height()) + ", the normals " +
              std::to_string(w) + " x " + std::to_string(h));
  return p;
}

// (min, max) of the finite values.
std::pair<float, float> Range(const Plane<float>& p) {
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p.data()[i])) {
      lo = std::min(lo, p.data()[i]);
      hi = std::max(hi, p.data()[i]);
    }
  return {lo, hi};
}

}  // namespace

ResultFolder ReadResultFolder(const fs::path& dir_in, ResultParts parts) {
  fs::path dir = dir_in;
  if (!fs::exists(dir / "normals.npy") && fs::exists(dir / "result"))
    dir /= "result";
  Require(fs::is_directory(dir), dir_in.string(), "is not a folder");
  Require(fs::exists(dir / "normals.npy"), dir_in.string(),
          "holds no normals.npy (not a result folder of mesoscan recover)");
  ResultFolder r;
  r.dir = dir;
  r.normals = ReadNormalsNpy(dir / "normals.npy");
  // The capture: recovery.json's, else a capture/ beside the result.
  if (fs::exists(dir / "recovery.json")) {
    const nlohmann::json about = ReadJsonFile(dir / "recovery.json");
    const auto c = about.find("capture");
    if (c != about.end() && c->is_string() &&
        fs::is_directory(c->get<std::string>()))
      r.capture_dir = c->get<std::string>();
  }
  if (r.capture_dir.empty() &&
      fs::exists(dir.parent_path() / "capture" / "manifest.json"))
    r.capture_dir = dir.parent_path() / "capture";
  if (fs::exists(dir / "setup.json"))
    r.setup = ReadSetup(dir / "setup.json");
  else if (!r.capture_dir.empty() && fs::exists(r.capture_dir / "setup.json"))
    r.setup = ReadSetup(r.capture_dir / "setup.json");
  if (parts == ResultParts::kAll) ReadResultLayers(&r);
  return r;
}

void ReadResultLayers(ResultFolder* result) {
  ResultFolder& r = *result;
  const fs::path& dir = r.dir;
  const int w = r.normals.width(), h = r.normals.height();
  // One task per file, read over the threads; the first error is thrown.
  std::vector<std::function<void()>> tasks;
  if (!r.capture_dir.empty() &&
      fs::exists(r.capture_dir / "truth" / "normals.npy"))
    tasks.push_back([&] {
      r.truth = ReadNormalsNpy(r.capture_dir / "truth" / "normals.npy");
      if (r.truth.width() != w || r.truth.height() != h) r.truth = NormalMap();
    });
  auto add_png = [&](const char* name, Plane<uint8_t>* plane) {
    if (fs::exists(dir / name))
      tasks.push_back(
          [&, name, plane] { *plane = ReadSizedGray(dir / name, w, h); });
  };
  auto add_npy = [&](const char* name, auto* plane) {
    if (fs::exists(dir / name))
      tasks.push_back(
          [&, name, plane] { ReadSizedNpy(dir / name, w, h, plane); });
  };
  add_png("mask.png", &r.mask);
  add_png("confidence.png", &r.confidence);
  add_png("within_1deg.png", &r.within_1deg);
  add_npy("error_deg.npy", &r.expected_error);
  add_png("screen_index.png", &r.screen_index);
  add_npy("gloss.npy", &r.gloss);
  add_npy("height.npy", &r.height);
  add_npy("slopes.npy", &r.slopes);
  add_npy("screen_points.npy", &r.screen_points);
  std::vector<std::exception_ptr> errors(tasks.size());
  ParallelFor(0, static_cast<long>(tasks.size()), [&](long b, long e) {
    for (long i = b; i < e; ++i) try {
        tasks[i]();
      } catch (...) {
        errors[i] = std::current_exception();
      }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

Eigen::Matrix3f SampleFromCameraOf(const ResultFolder& r) {
  if (!r.setup) return Eigen::Matrix3f::Identity();
  return r.setup->SampleFromCamera().cast<float>();
}

NormalMap NormalsInSampleFrame(const ResultFolder& r) {
  const Eigen::Matrix3f sample_from_camera = SampleFromCameraOf(r);
  NormalMap n(r.width(), r.height_px());
  for (std::size_t i = 0; i < n.size(); ++i)
    n.data()[i] =
        HasNormal(r.normals.data()[i])
            ? Eigen::Vector3f(sample_from_camera * r.normals.data()[i])
            : NoNormal();
  return n;
}

std::vector<ResultLayer> AllResultLayers() {
  return {ResultLayer::kNormals,        ResultLayer::kMask,
          ResultLayer::kConfidence,     ResultLayer::kGloss,
          ResultLayer::kScreenPosition, ResultLayer::kHeight,
          ResultLayer::kError,          ResultLayer::kExpectedError};
}

std::string ResultLayerName(ResultLayer layer) {
  switch (layer) {
    case ResultLayer::kNormals:
      return "normals";
    case ResultLayer::kMask:
      return "mask";
    case ResultLayer::kConfidence:
      return "confidence";
    case ResultLayer::kGloss:
      return "gloss";
    case ResultLayer::kScreenPosition:
      return "screen position";
    case ResultLayer::kHeight:
      return "height";
    case ResultLayer::kError:
      return "error against truth";
    case ResultLayer::kExpectedError:
      return "expected error";
  }
  return "";
}

bool HasResultLayer(const ResultFolder& r, ResultLayer layer) {
  switch (layer) {
    case ResultLayer::kNormals:
      return true;
    case ResultLayer::kMask:
      return !r.mask.empty();
    case ResultLayer::kConfidence:
      return !r.confidence.empty();
    case ResultLayer::kGloss:
      return !r.gloss.empty();
    case ResultLayer::kScreenPosition:
      return !r.screen_points.empty() && r.setup.has_value();
    case ResultLayer::kHeight:
      return !r.height.empty();
    case ResultLayer::kError:
      return !r.truth.empty();
    case ResultLayer::kExpectedError:
      return !r.expected_error.empty();
  }
  return false;
}

Plane<Rgb8> ResultLayerImage(const ResultFolder& r, ResultLayer layer) {
  const int w = r.width(), h = r.height_px();
  Plane<Rgb8> out(w, h, Rgb8(0, 0, 0));
  if (!HasResultLayer(r, layer)) return out;
  auto grey = [](uint8_t v) { return Rgb8(v, v, v); };
  switch (layer) {
    case ResultLayer::kNormals: {
      const NormalMap n = NormalsInSampleFrame(r);
      for (std::size_t i = 0; i < out.size(); ++i)
        out.data()[i] = NormalColour(n.data()[i]);
      break;
    }
    case ResultLayer::kMask:
      for (std::size_t i = 0; i < out.size(); ++i)
        out.data()[i] = grey(r.mask.data()[i]);
      break;
    case ResultLayer::kConfidence:
      for (std::size_t i = 0; i < out.size(); ++i)
        out.data()[i] = grey(r.confidence.data()[i]);
      break;
    case ResultLayer::kGloss: {
      Plane<float> log_n(w, h);
      for (std::size_t i = 0; i < out.size(); ++i)
        log_n.data()[i] =
            r.gloss.data()[i] > 0 ? std::log10(r.gloss.data()[i]) : NAN;
      const auto [lo, hi] = Range(log_n);
      for (std::size_t i = 0; i < out.size(); ++i)
        if (std::isfinite(log_n.data()[i]))
          out.data()[i] =
              RampColour(hi > lo ? (log_n.data()[i] - lo) / (hi - lo) : 0.5f);
      break;
    }
    case ResultLayer::kScreenPosition: {
      // Each screen's point in its own pixels, over the desktop's extent.
      const Setup& setup = *r.setup;
      const double dw = setup.DesktopWidth(), dh = setup.DesktopHeight();
      for (std::size_t i = 0; i < out.size(); ++i) {
        const int s = r.screen_index.empty() ? 0 : r.screen_index.data()[i] - 1;
        const Eigen::Vector3f& p = r.screen_points.data()[i];
        if (s < 0 || s >= static_cast<int>(setup.screens.size()) ||
            !p.allFinite())
          continue;
        // The point lies on the screen: the ray to it meets it there.
        const std::optional<Eigen::Vector2d> px = setup.screens[s].Trace(
            Eigen::Vector3d::Zero(), p.cast<double>().normalized());
        if (!px) continue;
        const double u = (px->x() + setup.DesktopOffset(s)) / dw,
                     v = px->y() / dh;
        out.data()[i] =
            Rgb8(static_cast<uint8_t>(255 * std::clamp(u, 0.0, 1.0)),
                 static_cast<uint8_t>(255 * std::clamp(v, 0.0, 1.0)), 64);
      }
      break;
    }
    case ResultLayer::kHeight: {
      const auto [lo, hi] = Range(r.height);
      for (std::size_t i = 0; i < out.size(); ++i)
        if (std::isfinite(r.height.data()[i]))
          out.data()[i] = RampColour(
              hi > lo ? (r.height.data()[i] - lo) / (hi - lo) : 0.5f);
      break;
    }
    case ResultLayer::kError: {
      const std::vector<uint8_t> rgb = ErrorMapRgb(r.normals, r.truth, 2.0);
      for (std::size_t i = 0; i < out.size(); ++i)
        out.data()[i] = Rgb8(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
      break;
    }
    case ResultLayer::kExpectedError:
      for (std::size_t i = 0; i < out.size(); ++i)
        if (std::isfinite(r.expected_error.data()[i]))
          out.data()[i] = ErrorColour(r.expected_error.data()[i], 2.0);
      break;
  }
  return out;
}

PixelReport InspectPixel(const ResultFolder& r, int x, int y) {
  MESO_CHECK(x >= 0 && y >= 0 && x < r.width() && y < r.height_px());
  PixelReport p;
  p.x = x;
  p.y = y;
  const Eigen::Vector3f n = r.normals(x, y);
  p.has_normal = HasNormal(n);
  if (p.has_normal) {
    p.normal_in_camera = n;
    p.normal_in_sample = SampleFromCameraOf(r) * n;
    p.tilt_deg = AngleBetweenDeg(p.normal_in_sample, Eigen::Vector3f::UnitZ());
    if (!r.truth.empty() && HasNormal(r.truth(x, y)))
      p.error_deg = AngleBetweenDeg(n, r.truth(x, y));
  }
  if (!r.slopes.empty()) p.slope = r.slopes(x, y);
  if (!r.confidence.empty()) p.confidence = r.confidence(x, y) / 255.0;
  if (!r.within_1deg.empty()) p.within_1deg = r.within_1deg(x, y) / 255.0;
  if (!r.expected_error.empty()) p.expected_error_deg = r.expected_error(x, y);
  if (!r.gloss.empty()) p.gloss = r.gloss(x, y);
  if (!r.height.empty()) p.height = r.height(x, y);
  if (!r.screen_points.empty() && r.screen_points(x, y).allFinite()) {
    p.screen_point = r.screen_points(x, y);
    p.screen = r.screen_index.empty() ? 0 : r.screen_index(x, y) - 1;
  }
  return p;
}

Mesh ViewMesh(const ResultFolder& r, int step) {
  MESO_CHECK(step >= 1);
  if (r.height.empty() || !r.setup) return Mesh();
  return MeshFromHeight(Subsample(r.height, step),
                        step * BasePlaneMmPerPixel(*r.setup),
                        Subsample(NormalsInSampleFrame(r), step));
}

std::vector<PhotoValue> PhotoValuesAt(const fs::path& capture_dir, int x,
                                      int y) {
  const CaptureManifest m = ReadCaptureManifest(capture_dir);
  std::vector<fs::path> paths;
  if (!m.black.empty()) paths.push_back(m.black);
  if (!m.white.empty()) paths.push_back(m.white);
  paths.insert(paths.end(), m.images.begin(), m.images.end());
  std::vector<PhotoValue> values;
  for (const fs::path& path : paths) {
    const Plane<uint16_t> photo = ReadIntensity(path);
    Require(
        x >= 0 && y >= 0 && x < photo.width() && y < photo.height(),
        path.string(),
        "has no pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
    values.push_back({path.filename().string(), photo(x, y) / 65535.0});
  }
  return values;
}

}  // namespace mesoscan
