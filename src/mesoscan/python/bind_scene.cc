// Models, cameras, screens, setups, pattern images and the simulator.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/python/arrays.h"
#include "mesoscan/python/bindings.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// An isometry as a 4 x 4 matrix property.
template <typename C>
void IsometryProperty(py::class_<C>& c, const char* name,
                      Eigen::Isometry3d C::*field, const char* doc) {
  c.def_property(
      name,
      [field](const C& o) { return Eigen::Matrix4d((o.*field).matrix()); },
      [field, name](C& o, const Eigen::Matrix4d& m) {
        Require(m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)), name,
                "the last row of a rigid transform must be 0 0 0 1");
        (o.*field).matrix() = m;
      },
      doc);
}

}  // namespace

void BindScene(py::module_& m) {
  // Models.
  py::class_<PhaseShiftCode>(m, "PhaseShiftCode",
                             "The sinusoids of a PHASESHIFT model.")
      .def(py::init<>())
      .def_readwrite("periods", &PhaseShiftCode::periods,
                     "x, and y unless periods_y is set")
      .def_readwrite("periods_y", &PhaseShiftCode::periods_y)
      .def_readwrite("cycles", &PhaseShiftCode::cycles,
                     "periods are cycles across the desktop, not pixels")
      .def_property(
          "origin",
          [](const PhaseShiftCode& p) {
            return std::vector<double>{p.origin[0], p.origin[1]};
          },
          [](PhaseShiftCode& p, const std::array<double, 2>& o) {
            p.origin[0] = o[0];
            p.origin[1] = o[1];
          },
          "per axis: desktop fraction where the phase is 0")
      .def_property(
          "direction",
          [](const PhaseShiftCode& p) {
            return std::vector<int>{p.direction[0], p.direction[1]};
          },
          [](PhaseShiftCode& p, const std::array<int, 2>& d) {
            p.direction[0] = d[0];
            p.direction[1] = d[1];
          },
          "per axis: +1 phase grows with the coordinate, -1 falls")
      .def_readwrite("steps", &PhaseShiftCode::steps)
      .def_readwrite("gamma", &PhaseShiftCode::gamma)
      .def_readwrite("value_min", &PhaseShiftCode::value_min)
      .def_readwrite("value_max", &PhaseShiftCode::value_max);

  py::class_<Model>(m, "Model", "A multiplexed illumination model.")
      .def(py::init<>())
      .def_readwrite("name", &Model::name)
      .def_property(
          "type", [](const Model& model) { return ModelTypeName(model.type); },
          [](Model& model, const std::string& t) {
            model.type = ParseModelType(t);
          })
      .def_readwrite("horizontal_lights", &Model::horizontal_lights)
      .def_readwrite("vertical_lights", &Model::vertical_lights)
      .def_readwrite("phase", &Model::phase, "PHASESHIFT models only")
      .def_readwrite("multiplex", &Model::multiplex,
                     "W: patterns x lights, weights in 0..1")
      .def_readwrite("demultiplex", &Model::demultiplex,
                     "T: lights x patterns (may be empty)")
      .def_property_readonly("num_lights", &Model::num_lights)
      .def_property_readonly("num_patterns", &Model::num_patterns)
      .def_property_readonly(
          "periods", [](const Model& model) { return model.phase.periods; })
      .def_property_readonly(
          "steps", [](const Model& model) { return model.phase.steps; })
      .def(
          "check", [](const Model& model) { model.Check(); },
          "Raises InputError for an inconsistent model.")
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
      "A coded, Gray, XOR, Hadamard or SINGLE model of horizontal x vertical "
      "lights (types as `mesoscan model create --type`).");
  m.def("create_phase_shift_model", &CreatePhaseShiftModel, py::arg("periods"),
        py::arg("steps") = 4, py::arg("gamma") = 2.2, py::arg("name") = "",
        "A PHASESHIFT model: sinusoids of these periods (screen pixels).");
  m.def("read_model", &ReadModel, py::arg("path"), "Reads a model XML file.");
  m.def("write_model", &WriteModel, py::arg("path"), py::arg("model"),
        "Writes a model XML file (and its matrix files beside it).");

  m.def(
      "read_image",
      [](const fs::path& path) {
        return Owned<uint16_t>(ReadIntensity(path), 1);
      },
      py::arg("path"),
      "A photo as mesoscan reads it: H x W uint16 intensity (8-bit values "
      "times 257, colour averaged).");
  m.def("set_threads", &SetNumThreads, py::arg("threads"),
        "Worker threads of every call (0: all cores).");

  // Cameras, screens, setups.
  py::class_<Camera>(m, "Camera", "A pinhole camera with OpenCV distortion.")
      .def(py::init<>())
      .def_readwrite("width", &Camera::width)
      .def_readwrite("height", &Camera::height)
      .def_readwrite("K", &Camera::K, "3 x 3 intrinsic matrix (pixels)")
      .def_readwrite("distortion", &Camera::distortion, "k1, k2, p1, p2, k3")
      .def("pixel_ray", &Camera::PixelRay, py::arg("u"), py::arg("v"),
           "The unit ray through pixel (u, v), camera frame.")
      .def("project", &Camera::Project, py::arg("x_in_camera"),
           "The pixel of a camera-frame point, distortion applied.");
  py::class_<Screen> screen(m, "Screen", "A flat (or measured) screen.");
  screen.def(py::init<>())
      .def_readwrite("name", &Screen::name)
      .def_readwrite("width_px", &Screen::width_px)
      .def_readwrite("height_px", &Screen::height_px)
      .def_readwrite("pixel_pitch_mm", &Screen::pixel_pitch_mm, "x, y")
      .def_property_readonly("has_shape", &Screen::HasShape,
                             "a measured shape replaces the flat plane")
      .def("point_in_camera", &Screen::PointInCamera, py::arg("sx"),
           py::arg("sy"), "Screen pixel (continuous) to camera frame (mm).");
  IsometryProperty(screen, "camera_from_screen", &Screen::camera_from_screen,
                   "4 x 4 rigid transform, mm");
  py::class_<SamplePlane>(m, "SamplePlane", "The sample's base plane.")
      .def(py::init<>())
      .def_readwrite("point", &SamplePlane::point, "camera frame, mm")
      .def_readwrite("normal", &SamplePlane::normal, "unit, toward the camera");
  py::class_<DisplayResponse>(m, "DisplayResponse",
                              "Measured display value -> relative light.")
      .def(py::init<>())
      .def_readwrite("values", &DisplayResponse::values)
      .def_readwrite("light", &DisplayResponse::light);
  py::class_<Setup>(m, "Setup", "Camera, screens and sample plane (mm).")
      .def(py::init<>())
      .def_readwrite("camera", &Setup::camera)
      .def_readwrite("screens", &Setup::screens,
                     "a copy: assign the whole list to change it")
      .def_readwrite("sample", &Setup::sample)
      .def_readwrite("response", &Setup::response)
      .def_property_readonly("camera_width",
                             [](const Setup& s) { return s.camera.width; })
      .def_property_readonly("camera_height",
                             [](const Setup& s) { return s.camera.height; })
      .def_property_readonly("num_screens",
                             [](const Setup& s) { return s.screens.size(); })
      .def_property_readonly("sample_from_camera", &Setup::SampleFromCamera,
                             "rotation: camera frame to the sample frame")
      .def(
          "check", [](const Setup& s) { s.Check(); },
          "Raises InputError for an impossible setup.");
  m.def("read_setup", &ReadSetup, py::arg("path"), "Reads setup.json.");
  m.def(
      "write_setup",
      [](const fs::path& path, const Setup& setup, bool report) {
        if (!report) return WriteSetup(path, setup);
        const TiltReport r = MeasurableTilts(setup, TiltRangeOptions());
        WriteSetup(path, setup, &r);
      },
      py::arg("path"), py::arg("setup"), py::arg("report") = false,
      "Writes setup.json (report: with the measurable tilts, as `mesoscan "
      "setup` writes it).");
  m.def(
      "measurable_tilts",
      [](const Setup& setup, int edge_samples, double near_edge_deg) {
        TiltRangeOptions o;
        o.edge_samples = edge_samples;
        o.near_edge_deg = near_edge_deg;
        const TiltReport report = MeasurableTilts(setup, o);
        py::list points;
        for (const TiltAtPoint& at : report.points) {
          py::list screens;
          for (const TiltRegion& r : at.screens) {
            py::dict d;
            d["screen"] = r.screen;
            Eigen::MatrixX2d outline(r.outline.size(), 2);
            for (std::size_t i = 0; i < r.outline.size(); ++i)
              outline.row(i) = r.outline[i].transpose();
            d["outline_deg"] = outline;
            d["tilt_x_deg"] = std::make_pair(r.min.x(), r.max.x());
            d["tilt_y_deg"] = std::make_pair(r.min.y(), r.max.y());
            d["base_plane_margin_deg"] = r.base_margin_deg;
            screens.append(d);
          }
          py::dict p;
          p["where"] = at.where;
          p["point_in_camera"] = at.point_in_camera;
          p["base_plane_margin_deg"] = at.base_margin_deg;
          p["screens"] = screens;
          points.append(p);
        }
        py::dict out;
        out["points"] = points;
        out["warnings"] = report.warnings;
        return out;
      },
      py::arg("setup"),
      py::arg("edge_samples") = TiltRangeOptions().edge_samples,
      py::arg("near_edge_deg") = TiltRangeOptions().near_edge_deg,
      "The surface tilts (deg, sample frame) that reflect each screen into "
      "the camera at the image centre's and corners' base-plane points: "
      "outlines, ranges, the base plane's margin (< 0: outside), warnings.");
  m.def("_two_screen_setup", &MakeTwoScreenSetup, py::arg("options"));
  m.def("_camera_above_screen_setup", &MakeCameraAboveScreenSetup,
        py::arg("options"));
  m.def(
      "pattern_images",
      [](const Model& model, const Setup& setup) {
        model.Check();
        setup.Check();
        const std::optional<LightGrid> grid = LightGridOf(model, setup);
        py::list out;
        for (int j = 0; j < model.num_patterns(); ++j)
          out.append(OwnedList<uint8_t>(
              RenderPatternScreens(model, grid ? &*grid : nullptr, setup, j),
              1));
        return out;
      },
      py::arg("model"), py::arg("setup"),
      "What the screens show for each pattern: [pattern][screen] uint8 "
      "arrays of the screen's size.");

  // Simulation.
  m.def("sample_names", &BuiltInSampleNames,
        "The simulator's built-in samples.");
  m.def(
      "_simulate",
      [](const fs::path& dir, const Setup& setup, const Model& model,
         const std::string& sample, const SimulateOptions& options) {
        options.Check();
        const std::unique_ptr<Sample> s = MakeBuiltInSample(sample);
        py::gil_scoped_release release;
        return WriteSimulatedCapture(dir, setup, model, *s, options);
      },
      py::arg("dir"), py::arg("setup"), py::arg("model"), py::arg("sample"),
      py::arg("options"));
  py::class_<SimulatedCapture> simulated(
      m, "SimulatedCapture", "A rendered capture in memory, with truth.");
  simulated.def_property_readonly(
      "images",
      [](const py::object& self) {
        return ViewList<uint16_t>(self.cast<const SimulatedCapture&>().images,
                                  1, self);
      },
      "uint16 H x W per pattern (or light), in order (views)");
  PlaneProperty<uint16_t>(simulated, "black", &SimulatedCapture::black, 1,
                          "uint16 H x W (None without black_white)");
  PlaneProperty<uint16_t>(simulated, "white", &SimulatedCapture::white, 1,
                          "uint16 H x W (None without black_white)");
  simulated
      .def_property_readonly(
          "truth_normals",
          [](const py::object& self) {
            return View<float>(
                self.cast<const SimulatedCapture&>().truth.normals, 3, self);
          },
          "H x W x 3 float32, camera frame, NaN off the sample")
      .def_property_readonly(
          "sees_screen",
          [](const py::object& self) {
            return View<uint8_t>(
                self.cast<const SimulatedCapture&>().truth.sees_screen, 1,
                self);
          },
          "H x W uint8, 255 where the true reflection reaches a screen")
      .def_property_readonly(
          "single", [](const SimulatedCapture& c) { return c.truth.single; });
  m.def(
      "_simulate_images",
      [](const Setup& setup, const Model& model, const std::string& sample,
         const SimulateOptions& options) {
        options.Check();
        const std::unique_ptr<Sample> s = MakeBuiltInSample(sample);
        py::gil_scoped_release release;
        return SimulateCapture(setup, model, *s, options);
      },
      py::arg("setup"), py::arg("model"), py::arg("sample"),
      py::arg("options"));
}

}  // namespace mesoscan::python
