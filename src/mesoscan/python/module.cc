// The Python module `mesoscan` (pybind11): the library's models, setups,
// simulation and recovery with numpy arrays. Thin, like the CLI: every
// function parses its arguments, calls the library and returns; options are
// keyword arguments with the library's defaults, checked by its Check().
// InputError becomes mesoscan.InputError, a ValueError, with the same
// one-line message; long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace mesoscan {
namespace {

// A numpy view of `plane` (H x W, or H x W x channels of T's scalars) whose
// base is `owner`, the Python object that holds the plane: no copy.
template <typename Scalar, typename T>
py::object View(const Plane<T>& plane, int channels, const py::object& owner) {
  if (plane.empty()) return py::none();
  std::vector<py::ssize_t> shape = {plane.height(), plane.width()};
  std::vector<py::ssize_t> strides = {
      static_cast<py::ssize_t>(sizeof(T)) * plane.width(), sizeof(T)};
  if (channels > 1) {
    shape.push_back(channels);
    strides.push_back(sizeof(Scalar));
  }
  py::array a(py::dtype::of<Scalar>(), shape, strides,
              reinterpret_cast<const Scalar*>(plane.data()), owner);
  // Read-only: the recovery is shared by every view of it.
  py::detail::array_proxy(a.ptr())->flags &=
      ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A 2-D uint16 numpy array as a Plane (copied: recovery owns its inputs).
Plane<uint16_t> PlaneOf(const py::handle& object, const std::string& what,
                        int width, int height) {
  const py::array a = py::array::ensure(object);
  Require(static_cast<bool>(a), what, "is not an array");
  Require(a.dtype().is(py::dtype::of<uint16_t>()), what,
          "must be uint16 (got " + std::string(py::str(a.dtype())) + ")");
  Require(a.ndim() == 2, what,
          "must be 2-D (H x W), got " + std::to_string(a.ndim()) + "-D");
  Require(a.shape(0) == height && a.shape(1) == width, what,
          "is " + std::to_string(a.shape(1)) + "x" +
              std::to_string(a.shape(0)) + " but the camera is " +
              std::to_string(width) + "x" + std::to_string(height));
  const auto c = py::array_t<uint16_t, py::array::c_style>::ensure(a);
  Plane<uint16_t> p(width, height);
  std::copy(c.data(), c.data() + p.size(), p.data());
  return p;
}

// Keyword options of recover(): the common ones; the rest keep the
// library's defaults.
RecoverOptions OptionsOf(const std::string& method, bool filter,
                         bool correct_lobes, bool subtract_black,
                         int refine_height, bool diffuse_fallback) {
  RecoverOptions o;
  o.method = ParseRecoveryMethod(method);
  o.filter = filter;
  o.correct_lobes = correct_lobes;
  o.subtract_black = subtract_black;
  o.refine_height = refine_height;
  o.diffuse_fallback = diffuse_fallback;
  o.Check();
  return o;
}

py::object Wrap(Recovery r) {
  return py::cast(std::make_shared<Recovery>(std::move(r)));
}

const Recovery& Of(const py::object& self) {
  return self.cast<const Recovery&>();
}

}  // namespace
}  // namespace mesoscan

PYBIND11_MODULE(_mesoscan, m) {
  using namespace mesoscan;
  m.doc() = "mesoscan: surface normals from a screen and a camera";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  // Models.
  py::class_<Model>(m, "Model", "A multiplexed illumination model.")
      .def_readwrite("name", &Model::name)
      .def_property_readonly(
          "type", [](const Model& model) { return ModelTypeName(model.type); })
      .def_readonly("horizontal_lights", &Model::horizontal_lights)
      .def_readonly("vertical_lights", &Model::vertical_lights)
      .def_property_readonly("num_lights", &Model::num_lights)
      .def_property_readonly("num_patterns", &Model::num_patterns)
      .def_property_readonly(
          "periods", [](const Model& model) { return model.phase.periods; })
      .def_property_readonly(
          "steps", [](const Model& model) { return model.phase.steps; })
      .def("__repr__", [](const Model& model) {
        return "<mesoscan.Model " + ModelTypeName(model.type) + " '" +
               model.name + "', " + std::to_string(model.num_patterns()) +
               " patterns>";
      });
  m.def(
      "create_model",
      [](const std::string& type, int horizontal, int vertical,
         const std::string& name) {
        return CreateModel(ParseModelType(type), horizontal, vertical, name);
      },
      py::arg("type"), py::arg("horizontal"), py::arg("vertical"),
      py::arg("name") = "",
      "A coded, Hadamard or SINGLE model of horizontal x vertical lights.");
  m.def("create_phase_shift_model", &CreatePhaseShiftModel, py::arg("periods"),
        py::arg("steps") = 4, py::arg("gamma") = 2.2, py::arg("name") = "",
        "A PHASESHIFT model: sinusoids of these periods (screen pixels).");
  m.def("read_model", &ReadModel, py::arg("path"), "Reads a model XML file.");
  m.def("write_model", &WriteModel, py::arg("path"), py::arg("model"),
        "Writes a model XML file (and its matrix files beside it).");

  m.def(
      "read_image",
      [](const fs::path& path) {
        const Plane<uint16_t> p = ReadIntensity(path);
        py::array_t<uint16_t> a({p.height(), p.width()});
        std::copy(p.data(), p.data() + p.size(), a.mutable_data());
        return a;
      },
      py::arg("path"),
      "A photo as mesoscan reads it: H x W uint16 intensity (8-bit values "
      "times 257, colour averaged).");
  m.def("set_threads", &SetNumThreads, py::arg("threads"),
        "Worker threads of every call (0: all cores).");

  // Setups.
  py::class_<Setup>(m, "Setup", "Camera, screens and sample plane (mm).")
      .def_property_readonly("camera_width",
                             [](const Setup& s) { return s.camera.width; })
      .def_property_readonly("camera_height",
                             [](const Setup& s) { return s.camera.height; })
      .def_property_readonly("num_screens",
                             [](const Setup& s) { return s.screens.size(); })
      .def("check", [](const Setup& s) { s.Check(); });
  m.def("read_setup", &ReadSetup, py::arg("path"), "Reads setup.json.");
  m.def("write_setup", &WriteSetup, py::arg("path"), py::arg("setup"),
        "Writes setup.json.");
  m.def(
      "two_screen_setup",
      [](int camera_width, int camera_height, double distance_mm,
         double field_of_view_mm) {
        TwoScreenOptions o;
        o.camera_width = camera_width;
        o.camera_height = camera_height;
        o.distance_mm = distance_mm;
        o.field_of_view_mm = field_of_view_mm;
        return MakeTwoScreenSetup(o);
      },
      py::arg("camera_width") = TwoScreenOptions().camera_width,
      py::arg("camera_height") = TwoScreenOptions().camera_height,
      py::arg("distance_mm") = TwoScreenOptions().distance_mm,
      py::arg("field_of_view_mm") = TwoScreenOptions().field_of_view_mm,
      "The thesis's two screens either side of a camera looking down.");
  m.def(
      "pattern_images",
      [](const Model& model, const Setup& setup) {
        const std::optional<LightGrid> grid = LightGridOf(model, setup);
        py::list out;
        for (int j = 0; j < model.num_patterns(); ++j) {
          py::list screens;
          for (Plane<uint8_t>& p :
               RenderPatternScreens(model, grid ? &*grid : nullptr, setup, j)) {
            py::array_t<uint8_t> a({p.height(), p.width()});
            std::copy(p.data(), p.data() + p.size(), a.mutable_data());
            screens.append(a);
          }
          out.append(screens);
        }
        return out;
      },
      py::arg("model"), py::arg("setup"),
      "What the screens show for each pattern: [pattern][screen] uint8 "
      "arrays of the screen's size.");

  // Simulation.
  m.def(
      "simulate",
      [](const fs::path& dir, const Setup& setup, const Model& model,
         const std::string& sample, bool perfect_mirror, double noise_sigma) {
        SimulateOptions o;
        o.render.perfect_mirror = perfect_mirror;
        o.render.noise_sigma = noise_sigma;
        o.Check();
        const std::unique_ptr<Sample> s = MakeBuiltInSample(sample);
        py::gil_scoped_release release;
        return WriteSimulatedCapture(dir, setup, model, *s, o);
      },
      py::arg("dir"), py::arg("setup"), py::arg("model"),
      py::arg("sample") = "coin", py::arg("perfect_mirror") = false,
      py::arg("noise_sigma") = RenderOptions().noise_sigma,
      "Renders a capture folder of a built-in sample (coin, bumps, ...) with "
      "ground truth; returns the number of images.");

  // Recovery.
  py::class_<Recovery, std::shared_ptr<Recovery>>(
      m, "Recovery", "Normals and what came with them; arrays are views.")
      .def_property_readonly(
          "method",
          [](const py::object& r) { return RecoveryMethodName(Of(r).method); })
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
      "recover",
      [](const fs::path& capture, const std::string& method, bool filter,
         bool correct_lobes, bool subtract_black, int refine_height,
         bool diffuse_fallback) {
        const RecoverOptions o =
            OptionsOf(method, filter, correct_lobes, subtract_black,
                      refine_height, diffuse_fallback);
        Recovery r;
        {
          py::gil_scoped_release release;
          r = RecoverCapture(capture, o);
        }
        return Wrap(std::move(r));
      },
      py::arg("capture"), py::arg("method") = "auto", py::arg("filter") = false,
      py::arg("correct_lobes") = true, py::arg("subtract_black") = true,
      py::arg("refine_height") = 0, py::arg("diffuse_fallback") = false,
      "Recovers a capture folder (what `mesoscan recover` does).");
  m.def(
      "recover_images",
      [](const Setup& setup, const Model& model, const py::list& patterns,
         const py::object& black, const py::object& white,
         const std::string& method, bool filter, bool correct_lobes,
         bool subtract_black, int refine_height, bool diffuse_fallback) {
        const RecoverOptions o =
            OptionsOf(method, filter, correct_lobes, subtract_black,
                      refine_height, diffuse_fallback);
        const int w = setup.camera.width, h = setup.camera.height;
        Require(static_cast<int>(patterns.size()) == model.num_patterns(),
                "patterns",
                "has " + std::to_string(patterns.size()) +
                    " images but model '" + model.name + "' needs " +
                    std::to_string(model.num_patterns()));
        std::vector<Plane<uint16_t>> images;
        for (std::size_t j = 0; j < patterns.size(); ++j)
          images.push_back(PlaneOf(
              patterns[j], "patterns[" + std::to_string(j) + "]", w, h));
        Plane<uint16_t> b =
            black.is_none() ? Plane<uint16_t>() : PlaneOf(black, "black", w, h);
        Plane<uint16_t> wt =
            white.is_none() ? Plane<uint16_t>() : PlaneOf(white, "white", w, h);
        Recovery r;
        {
          py::gil_scoped_release release;
          r = RecoverImages(setup, model, std::move(images), std::move(b),
                            std::move(wt), o, fs::path());
        }
        return Wrap(std::move(r));
      },
      py::arg("setup"), py::arg("model"), py::arg("patterns"),
      py::arg("black") = py::none(), py::arg("white") = py::none(),
      py::arg("method") = "auto", py::arg("filter") = false,
      py::arg("correct_lobes") = true, py::arg("subtract_black") = true,
      py::arg("refine_height") = 0, py::arg("diffuse_fallback") = false,
      "Recovers photos held in numpy arrays (uint16, H x W, one per "
      "pattern, in the model's order).");
}
