#include "mesoscan/interop/sofast_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mesoscan/illumination/model_io.h"
#include "mesoscan/interop/hdf5_file.h"
#include "mesoscan/interop/sofast_import.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

const char kFacet[] = "DataSofastCalculation/facet/facet_000/";

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const std::size_t k =
      std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}

std::vector<double> Read(const Hdf5File& file, const std::string& name,
                         std::size_t size) {
  const std::vector<double> v = file.ReadDoubles(name);
  Require(v.size() == size, file.Where(name),
          "has " + std::to_string(v.size()) + " values, expected " +
              std::to_string(size));
  return v;
}

// Angles (mrad) between `normals` and the reference normals of `pixels`.
std::vector<double> NormalErrors(
    const NormalMap& normals, const std::vector<long>& pixels,
    const std::vector<Eigen::Vector3d>& reference) {
  std::vector<double> out;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const Eigen::Vector3f n = normals.data()[pixels[k]];
    if (!HasNormal(n)) continue;
    const double c =
        std::clamp(n.cast<double>().normalized().dot(reference[k]), -1.0, 1.0);
    out.push_back(1000 * std::acos(c));
  }
  return out;
}

}  // namespace

SofastComparison CompareWithSofast(const fs::path& capture_dir,
                                   const fs::path& expected_h5,
                                   const RecoverOptions& options) {
  const Hdf5File file(expected_h5);
  SofastComparison c;
  c.display_model = file.Has("DisplayShape/screen_model")
                        ? file.ReadString("DisplayShape/screen_model")
                        : "";
  const CaptureManifest manifest = ReadCaptureManifest(capture_dir);
  const Setup setup = ReadSetup(manifest.setup);
  const int w = setup.camera.width, h = setup.camera.height;

  // OpenCSP's processed pixels, row-major, and its per-pixel results.
  const std::string mask_name =
      std::string(kFacet) + "CalculationImageProcessingFacet/mask_processed";
  std::vector<std::size_t> dims;
  const std::vector<double> mask = file.ReadDoubles(mask_name, &dims);
  Require(
      dims.size() == 2 && dims[0] == static_cast<std::size_t>(h) &&
          dims[1] == static_cast<std::size_t>(w),
      file.Where(mask_name),
      "is not the capture's " + std::to_string(w) + "x" + std::to_string(h));
  std::vector<long> pixels;
  std::vector<uint8_t> reference(mask.size(), 0);
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i] != 0) {
      pixels.push_back(static_cast<long>(i));
      reference[i] = 1;
    }
  const std::size_t n = pixels.size();
  c.reference_pixels = static_cast<long>(n);
  const std::string geometry =
      std::string(kFacet) + "CalculationDataGeometryFacet/";
  const std::vector<double> fractions =
      Read(file, geometry + "v_screen_points_fractional_screens", 2 * n);
  const std::vector<double> slopes = Read(
      file, std::string(kFacet) + "SlopeSolverData/slopes_facet_xy", 2 * n);
  const std::vector<double> align =
      Read(file, std::string(kFacet) + "SlopeSolverData/trans_alignment", 16);
  const std::vector<double> r_optic =
      Read(file, geometry + "SpatialOrientation/r_cam_optic", 3);
  const Eigen::Matrix3d r_cam_optic =
      RotationOfVector(Eigen::Vector3d(r_optic[0], r_optic[1], r_optic[2]));
  const std::vector<double> v_optic =
      Read(file, geometry + "SpatialOrientation/v_cam_optic_cam", 3);
  Eigen::Matrix3d t_align;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) t_align(r, k) = align[r * 4 + k];
  // Slopes in the aligned facet frame -> camera-frame normals.
  const Eigen::Matrix3d camera_from_aligned =
      r_cam_optic.transpose() * t_align.transpose();
  std::vector<Eigen::Vector3d> normals(n);
  for (std::size_t k = 0; k < n; ++k)
    normals[k] = (camera_from_aligned *
                  Eigen::Vector3d(-slopes[k], -slopes[n + k], 1).normalized())
                     .normalized();
  SamplePlane opencsp;
  opencsp.point = Eigen::Vector3d(v_optic[0], v_optic[1], v_optic[2]) * 1000;
  opencsp.normal = camera_from_aligned.col(2).normalized();
  if (opencsp.normal.dot(opencsp.point) > 0) opencsp.normal = -opencsp.normal;
  for (auto& nk : normals)
    if (nk.dot(opencsp.normal) < 0) nk = -nk;

  // Recover as imported (mesoscan's plane), then with OpenCSP's; the files
  // are read once.
  const Model model = ReadModel(manifest.model);
  std::vector<Plane<uint16_t>> images;
  for (const fs::path& p : manifest.images) images.push_back(ReadIntensity(p));
  const Plane<uint16_t> black = ReadIntensity(manifest.black);
  const Plane<uint16_t> white = ReadIntensity(manifest.white);
  const Plane<uint8_t> capture_mask =
      ReadCaptureMask(manifest.mask, setup.camera);
  auto recover = [&](const Setup& s) {
    std::vector<Plane<uint16_t>> copies;
    for (const Plane<uint16_t>& image : images) copies.push_back(image.Clone());
    return RecoverImages(s, model, std::move(copies), black.Clone(),
                         white.Clone(), options, capture_mask);
  };
  const Recovery own = recover(setup);
  Setup with_opencsp = setup;
  with_opencsp.sample = opencsp;
  const Recovery theirs = recover(with_opencsp);

  // Coverage and screen positions (the same with either plane).
  const Screen& screen = setup.screens[0];
  std::vector<double> screen_mm;
  for (std::size_t k = 0; k < n; ++k) {
    const long i = pixels[k];
    if (!HasNormal(own.normals.data()[i])) continue;
    ++c.covered;
    const Eigen::Vector3f mine = own.screen_points.point.data()[i];
    const Eigen::Vector2d f =
        SofastFractions(Eigen::Vector2d(fractions[k], fractions[n + k]));
    const Eigen::Vector3d ref =
        screen.PointInCamera(f.x() * screen.width_px, f.y() * screen.height_px);
    screen_mm.push_back((mine.cast<double>() - ref).norm());
  }
  for (std::size_t i = 0; i < reference.size(); ++i)
    c.extra += !reference[i] && HasNormal(own.normals.data()[i]);
  c.screen_median_mm = Quantile(screen_mm, 0.5);
  c.screen_p95_mm = Quantile(screen_mm, 0.95);
  const std::vector<double> e_theirs =
      NormalErrors(theirs.normals, pixels, normals);
  c.normal_mean_mrad = Mean(e_theirs);
  c.normal_median_mrad = Quantile(e_theirs, 0.5);
  c.normal_p95_mrad = Quantile(e_theirs, 0.95);
  const std::vector<double> e_own = NormalErrors(own.normals, pixels, normals);
  c.own_mean_mrad = Mean(e_own);
  c.own_median_mrad = Quantile(e_own, 0.5);
  c.own_p95_mrad = Quantile(e_own, 0.95);
  c.plane_angle_mrad =
      1000 *
      std::acos(std::clamp(setup.sample.normal.dot(opencsp.normal), -1.0, 1.0));
  c.plane_offset_mm = opencsp.normal.dot(setup.sample.point - opencsp.point);
  return c;
}

std::string FormatSofastHeader() {
  return "| display | OpenCSP px | covered % | extra % | screen median mm | "
         "screen p95 mm | normal mean mrad (OpenCSP plane) | median | p95 | "
         "normal mean mrad (own plane) | median | p95 | plane angle mrad | "
         "plane offset mm |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";
}

std::string FormatSofastRow(const SofastComparison& c) {
  char row[512];
  const double n = std::max<long>(1, c.reference_pixels);
  std::snprintf(row, sizeof(row),
                "| %s | %ld | %.2f | %.2f | %.3f | %.3f | %.4f | %.4f | %.4f | "
                "%.3f | %.3f | %.3f | %.2f | %.1f |",
                c.display_model.c_str(), c.reference_pixels,
                100 * c.covered / n, 100 * c.extra / n, c.screen_median_mm,
                c.screen_p95_mm, c.normal_mean_mrad, c.normal_median_mrad,
                c.normal_p95_mrad, c.own_mean_mrad, c.own_median_mrad,
                c.own_p95_mrad, c.plane_angle_mrad, c.plane_offset_mm);
  return row;
}

}  // namespace mesoscan
