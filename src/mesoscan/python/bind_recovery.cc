// Recovery, evaluation against ground truth, integration and meshes.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <memory>

#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/interop/sofast_compare.h"
#include "mesoscan/python/arrays.h"
#include "mesoscan/python/bindings.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/recovery/merge_views.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"

namespace mesoscan::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

const Recovery& Of(const py::object& self) {
  return self.cast<const Recovery&>();
}

// A normal map argument: H x W x 3 float32.
NormalMap NormalsOf(const py::handle& object, const std::string& what) {
  return PlaneOf<float, Eigen::Vector3f>(object, what, 3);
}

// The truth of `Metrics` as a dict, for printing and tables.
py::dict MetricsDict(const Metrics& m) {
  py::dict d;
  d["pixels"] = m.pixels;
  d["recovered"] = m.recovered;
  d["scored"] = m.scored;
  d["sees_screen"] = m.sees_screen;
  d["recovered_on_screen"] = m.recovered_on_screen;
  d["black_percent"] = m.black_percent;
  d["mean_distance"] = m.mean_distance;
  d["max_distance"] = m.max_distance;
  d["mean_deg"] = m.mean_deg;
  d["median_deg"] = m.median_deg;
  d["max_deg"] = m.max_deg;
  d["within_1deg_percent"] = m.within_1deg_percent;
  d["within_5deg_percent"] = m.within_5deg_percent;
  d["coverage_percent"] = m.coverage_percent;
  d["off_screen"] = m.off_screen;
  d["mean_deg_on_screen"] = m.mean_deg_on_screen;
  d["wrong"] = m.wrong;
  d["wrong_deg"] = m.wrong_deg;
  return d;
}

py::object Wrap(Recovery r) {
  return py::cast(std::make_shared<Recovery>(std::move(r)));
}

}  // namespace

void BindRecovery(py::module_& m) {
  py::class_<Recovery, std::shared_ptr<Recovery>>(
      m, "Recovery", "Normals and what came with them; arrays are views.")
      .def_property_readonly(
          "method",
          [](const py::object& r) { return RecoveryMethodName(Of(r).method); })
      .def_property_readonly("setup",
                             [](const py::object& r) { return Of(r).setup; })
      .def_property_readonly("model",
                             [](const py::object& r) { return Of(r).model; })
      .def_property_readonly(
          "normals",
          [](const py::object& r) { return View<float>(Of(r).normals, 3, r); },
          "H x W x 3 float32, camera frame, NaN where none (no copy)")
      .def_property_readonly(
          "mask",
          [](const py::object& r) { return View<uint8_t>(Of(r).mask, 1, r); },
          "H x W uint8, 255 where a pixel could get a normal (None: all)")
      .def_property_readonly(
          "confidence",
          [](const py::object& r) {
            return View<float>(Of(r).confidence, 1, r);
          },
          "H x W float32 in 0..1 (None for the light-grid methods)")
      .def_property_readonly(
          "error_deg",
          [](const py::object& r) {
            return View<float>(Of(r).errors.rms_deg, 1, r);
          },
          "H x W float32, each normal's expected RMS error (degrees; NaN: "
          "none)")
      .def_property_readonly(
          "within_1deg",
          [](const py::object& r) {
            return View<float>(Of(r).errors.within, 1, r);
          },
          "H x W float32, each normal's probability of being within 1 "
          "degree (0: none)")
      .def_property_readonly(
          "gloss",
          [](const py::object& r) { return View<float>(Of(r).gloss, 1, r); },
          "H x W float32 Phong exponent (phase shifting; NaN: unknown)")
      .def_property_readonly(
          "screen_points",
          [](const py::object& r) {
            return View<float>(Of(r).screen_points.point, 3, r);
          },
          "H x W x 3 float32, the camera-frame screen point each pixel sees")
      .def_property_readonly(
          "height",
          [](const py::object& r) { return View<float>(Of(r).height, 1, r); },
          "with refine_height: H x W float32 mm above the base plane")
      .def_property_readonly(
          "slopes",
          [](const Recovery& r) {
            const std::size_t h = r.normals.height(), w = r.normals.width();
            const std::vector<float> s =
                SlopesInSampleFrame(r.setup, r.normals);
            py::array_t<float> a({h, w, std::size_t{2}});
            std::copy(s.begin(), s.end(), a.mutable_data());
            return a;
          },
          "H x W x 2 float32: dz/dx, dz/dy in the sample frame (computed)")
      .def_property_readonly("linearised",
                             [](const Recovery& r) { return r.linearised; })
      .def(
          "write",
          [](const Recovery& r, const fs::path& dir) {
            py::gil_scoped_release release;
            WriteRecovery(dir, r);
          },
          py::arg("dir"), "Writes the files `mesoscan recover` writes.");
  m.def(
      "_recover",
      [](const fs::path& capture, const RecoverOptions& options) {
        options.Check();
        Recovery r;
        {
          py::gil_scoped_release release;
          r = RecoverCapture(capture, options);
        }
        return Wrap(std::move(r));
      },
      py::arg("capture"), py::arg("options"));
  // For bench/bench_python.py: the same RecoverCapture timed inside C++ (ms),
  // so that the Python call can be compared with it in one process.
  m.def(
      "_recover_cpp_ms",
      [](const fs::path& capture, const RecoverOptions& options) {
        options.Check();
        py::gil_scoped_release release;
        const auto start = std::chrono::steady_clock::now();
        const Recovery r = RecoverCapture(capture, options);
        return std::chrono::duration<double, std::milli>(
                   std::chrono::steady_clock::now() - start)
            .count();
      },
      py::arg("capture"), py::arg("options"));
  m.def(
      "_recover_images",
      [](const Setup& setup, const Model& model, const py::list& patterns,
         const py::object& black, const py::object& white,
         const py::object& mask, const RecoverOptions& options) {
        options.Check();
        setup.Check();
        model.Check();
        const int w = setup.camera.width, h = setup.camera.height;
        Require(static_cast<int>(patterns.size()) == model.num_patterns(),
                "patterns",
                "has " + std::to_string(patterns.size()) +
                    " images but model '" + model.name + "' needs " +
                    std::to_string(model.num_patterns()));
        std::vector<Plane<uint16_t>> images;
        for (std::size_t j = 0; j < patterns.size(); ++j)
          images.push_back(PlaneOf<uint16_t, uint16_t>(
              patterns[j], "patterns[" + std::to_string(j) + "]", 1, w, h));
        Plane<uint16_t> b = black.is_none() ? Plane<uint16_t>()
                                            : PlaneOf<uint16_t, uint16_t>(
                                                  black, "black", 1, w, h);
        Plane<uint16_t> wt = white.is_none() ? Plane<uint16_t>()
                                             : PlaneOf<uint16_t, uint16_t>(
                                                   white, "white", 1, w, h);
        const Plane<uint8_t> allowed =
            mask.is_none() ? Plane<uint8_t>()
                           : PlaneOf<uint8_t, uint8_t>(mask, "mask", 1, w, h);
        Recovery r;
        {
          py::gil_scoped_release release;
          r = RecoverImages(setup, model, std::move(images), std::move(b),
                            std::move(wt), options, allowed);
        }
        return Wrap(std::move(r));
      },
      py::arg("setup"), py::arg("model"), py::arg("patterns"), py::arg("black"),
      py::arg("white"), py::arg("mask"), py::arg("options"));

  // Several views merged.
  py::class_<MergedViews, std::shared_ptr<MergedViews>> merged(
      m, "MergedViews",
      "Views of one sample merged: per pixel the best-lit decode.");
  merged
      .def_property_readonly(
          "recovery",
          [](const std::shared_ptr<MergedViews>& v) {
            // Shares the merge's ownership: its arrays stay views.
            return std::shared_ptr<Recovery>(v, &v->merged);
          },
          "the merge as a Recovery")
      .def_readonly("count", &MergedViews::count,
                    "per view: its pixels with a normal")
      .def_readonly("won", &MergedViews::won,
                    "per view: the pixels it gave the merge")
      .def_readonly("merged_count", &MergedViews::merged_count)
      .def(
          "write",
          [](const MergedViews& v, const fs::path& dir) {
            py::gil_scoped_release release;
            WriteMergedViews(dir, v);
          },
          py::arg("dir"), "Writes what `mesoscan merge` writes.");
  merged.def_property_readonly(
      "view",
      [](const py::object& self) {
        return View<uint8_t>(self.cast<const MergedViews&>().view, 1, self);
      },
      "H x W uint8: index + 1 of the view each normal came from (0: none)");
  m.def(
      "_merge_captures",
      [](const std::vector<fs::path>& captures, const RecoverOptions& options) {
        options.Check();
        py::gil_scoped_release release;
        return std::make_shared<MergedViews>(
            MergeCaptures(captures, options, MergeOptions()));
      },
      py::arg("captures"), py::arg("options"));

  // Evaluation.
  m.def(
      "evaluate",
      [](const py::object& normals, const py::object& truth,
         const py::object& sees_screen, double wrong_deg) {
        const NormalMap recovered = NormalsOf(normals, "normals");
        const NormalMap truth_map = NormalsOf(truth, "truth");
        Require(recovered.width() == truth_map.width() &&
                    recovered.height() == truth_map.height(),
                "truth", "is not the size of the normals");
        Plane<uint8_t> sees;
        if (!sees_screen.is_none()) {
          sees =
              PlaneOf<uint8_t, uint8_t>(sees_screen, "sees_screen", 1,
                                        truth_map.width(), truth_map.height());
        }
        Require(wrong_deg > 0, "wrong_deg", "must be > 0");
        return MetricsDict(Evaluate(recovered, truth_map, sees, wrong_deg));
      },
      py::arg("normals"), py::arg("truth"), py::arg("sees_screen") = py::none(),
      py::arg("wrong_deg") = 5.0,
      "The thesis's measures (black pixels, eq. 6.1 distances) and angular "
      "errors of a normal map against the truth (H x W x 3 float32 each; "
      "sees_screen: H x W uint8 for coverage). Returns a dict.");
  m.def(
      "_compare_with_sofast",
      [](const fs::path& capture, const fs::path& expected,
         const RecoverOptions& options) {
        options.Check();
        SofastComparison c;
        {
          py::gil_scoped_release release;
          c = CompareWithSofast(capture, expected, options);
        }
        py::dict d;
        d["reference_pixels"] = c.reference_pixels;
        d["covered"] = c.covered;
        d["extra"] = c.extra;
        d["screen_median_mm"] = c.screen_median_mm;
        d["screen_p95_mm"] = c.screen_p95_mm;
        d["normal_mean_mrad"] = c.normal_mean_mrad;
        d["normal_median_mrad"] = c.normal_median_mrad;
        d["normal_p95_mrad"] = c.normal_p95_mrad;
        d["own_mean_mrad"] = c.own_mean_mrad;
        d["own_median_mrad"] = c.own_median_mrad;
        d["own_p95_mrad"] = c.own_p95_mrad;
        d["plane_angle_mrad"] = c.plane_angle_mrad;
        d["plane_offset_mm"] = c.plane_offset_mm;
        d["display_model"] = c.display_model;
        return d;
      },
      py::arg("capture"), py::arg("expected"), py::arg("options"));

  // Integration and meshes.
  py::class_<SurfaceResult> surface(
      m, "Surface", "A height map from a normal map; arrays are views.");
  PlaneProperty<float>(surface, "height", &SurfaceResult::height, 1,
                       "H x W float32 mm toward the camera, NaN outside; "
                       "each region has mean 0");
  PlaneProperty<float>(surface, "normals_in_sample",
                       &SurfaceResult::normals_in_sample, 3,
                       "H x W x 3 float32, sample frame");
  PlaneProperty<uint8_t>(surface, "relit", &SurfaceResult::relit, 1,
                         "H x W uint8 picture under the relighting light");
  surface.def_readonly("mm_per_pixel", &SurfaceResult::mm_per_pixel)
      .def(
          "write",
          [](const SurfaceResult& s, const fs::path& dir, bool mesh) {
            py::gil_scoped_release release;
            WriteSurfaceResult(dir, s, mesh);
          },
          py::arg("dir"), py::arg("mesh") = true,
          "Writes what `mesoscan integrate` writes (height.npy, .png, .exr, "
          "relit.png, mesh.ply and mesh.obj).");
  m.def(
      "_integrate",
      [](const py::object& normals, const Setup& setup,
         const IntegrateOptions& integrate, const RelightOptions& relight) {
        integrate.Check();
        relight.Check();
        setup.Check();
        const NormalMap n = NormalsOf(normals, "normals");
        RequireCameraSize(setup.camera, n.width(), n.height(), "normals");
        py::gil_scoped_release release;
        return ReconstructSurface(n, setup, integrate, relight);
      },
      py::arg("normals"), py::arg("setup"), py::arg("integrate"),
      py::arg("relight"));

  py::class_<Mesh>(m, "Mesh", "A triangle mesh in the sample frame (mm).")
      .def_property_readonly(
          "vertices",
          [](const py::object& self) {
            return RowsView(self.cast<const Mesh&>().vertices, self);
          },
          "N x 3 float32 (a view)")
      .def_property_readonly(
          "normals",
          [](const py::object& self) {
            return RowsView(self.cast<const Mesh&>().normals, self);
          },
          "N x 3 float32 (empty without normals)")
      .def_property_readonly(
          "triangles",
          [](const py::object& self) {
            return RowsView(self.cast<const Mesh&>().triangles, self);
          },
          "M x 3 int32 vertex indices")
      .def(
          "write_ply",
          [](const Mesh& mesh, const fs::path& path) {
            WriteMeshPly(path, mesh);
          },
          py::arg("path"), "Binary PLY.")
      .def(
          "write_obj",
          [](const Mesh& mesh, const fs::path& path) {
            WriteMeshObj(path, mesh);
          },
          py::arg("path"), "Text OBJ.");
  m.def(
      "mesh_from_height",
      [](const py::object& height, double mm_per_pixel,
         const py::object& normals_in_sample) {
        const Plane<float> h = PlaneOf<float, float>(height, "height", 1);
        Require(mm_per_pixel > 0 && std::isfinite(mm_per_pixel), "mm_per_pixel",
                "must be > 0");
        NormalMap n;
        if (!normals_in_sample.is_none()) {
          n = NormalsOf(normals_in_sample, "normals_in_sample");
          Require(n.width() == h.width() && n.height() == h.height(),
                  "normals_in_sample", "is not the size of the height map");
        }
        py::gil_scoped_release release;
        return MeshFromHeight(h, mm_per_pixel, n);
      },
      py::arg("height"), py::arg("mm_per_pixel"),
      py::arg("normals_in_sample") = py::none(),
      "One vertex per pixel with a height, two triangles per 2 x 2 block "
      "whose corners all have one.");
}

}  // namespace mesoscan::python
