// Camera calibration, the SOFAST import and capture.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <functional>
#include <future>
#include <thread>

#include "mesoscan/acquisition/capture.h"
#include "mesoscan/acquisition/rig.h"
#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/interop/sofast_import.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/python/arrays.h"
#include "mesoscan/python/bindings.h"

namespace mesoscan::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// Runs `work` in a thread with the GIL released, checking for Ctrl-C every
// 100 ms: on one it sets `*stop` (the work stops at its next check), waits
// for it and raises KeyboardInterrupt.
template <typename R>
R RunInterruptible(const std::function<R()>& work, std::atomic<bool>* stop) {
  std::packaged_task<R()> task(work);
  std::future<R> result = task.get_future();
  std::thread worker(std::move(task));
  bool interrupted = false;
  while (true) {
    std::future_status status;
    {
      py::gil_scoped_release release;
      status = result.wait_for(std::chrono::milliseconds(100));
    }
    if (status == std::future_status::ready) break;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      *stop = true;
    }
  }
  worker.join();
  if (interrupted) throw py::error_already_set();
  return result.get();
}

}  // namespace

void BindAcquisition(py::module_& m) {
  // Camera calibration.
  py::class_<CameraCalibration>(m, "CameraCalibration",
                                "A camera calibrated from target photos.")
      .def_readonly("camera", &CameraCalibration::camera)
      .def_readonly("rms_px", &CameraCalibration::rms_px,
                    "reprojection RMS over all points of the used photos")
      .def_property_readonly(
          "images",
          [](const CameraCalibration& c) {
            py::list out;
            for (const CalibrationImage& i : c.images) {
              py::dict d;
              d["photo"] = i.path.string();
              d["found"] = i.found;
              d["points"] = i.points;
              d["rms_px"] = i.rms_px;
              out.append(d);
            }
            return out;
          },
          "per photo: photo, found, points, rms_px");
  m.def(
      "_calibrate_camera",
      [](const py::list& photos, const CameraCalibrationOptions& options) {
        options.Check();
        std::vector<Plane<uint8_t>> images;
        std::vector<fs::path> names;
        for (std::size_t i = 0; i < photos.size(); ++i) {
          const py::handle p = photos[i];
          if (py::isinstance<py::array>(p)) {
            names.push_back("photos[" + std::to_string(i) + "]");
            images.push_back(
                PlaneOf<uint8_t, uint8_t>(p, names.back().string(), 1));
          } else {
            names.push_back(p.cast<fs::path>());
            images.push_back(ReadGray8(names.back()));
          }
        }
        py::gil_scoped_release release;
        return CalibrateCameraImages(images, names, options);
      },
      py::arg("photos"), py::arg("options"));
  m.def("read_opencv_calibration", &ReadOpenCvCalibration, py::arg("path"),
        "A camera from an OpenCV FileStorage calibration (XML or YAML).");

  // The SOFAST import.
  py::class_<SofastImport> sofast(m, "SofastImport",
                                  "A SOFAST measurement as a mesoscan "
                                  "capture; arrays are views.");
  sofast.def_readonly("name", &SofastImport::name)
      .def_readonly("setup", &SofastImport::setup)
      .def_readonly("model", &SofastImport::model)
      .def_property_readonly(
          "patterns",
          [](const py::object& self) {
            return ViewList<uint16_t>(self.cast<const SofastImport&>().patterns,
                                      1, self);
          },
          "uint16 H x W photos in mesoscan's order");
  PlaneProperty<uint16_t>(sofast, "black", &SofastImport::black, 1,
                          "uint16 H x W");
  PlaneProperty<uint16_t>(sofast, "white", &SofastImport::white, 1,
                          "uint16 H x W");
  PlaneProperty<uint8_t>(sofast, "facet_mask", &SofastImport::facet_mask, 1,
                         "H x W uint8, 255 where the optic is");
  sofast
      .def_property_readonly(
          "camera_from_facet",
          [](const SofastImport& i) {
            return Eigen::Matrix4d(i.camera_from_facet.matrix());
          },
          "4 x 4: facet metres to camera-frame mm")
      .def_readonly("facet_fitted", &SofastImport::facet_fitted)
      .def_readonly("corners_px", &SofastImport::corners_px)
      .def_readonly("reprojection_px", &SofastImport::reprojection_px)
      .def(
          "write",
          [](const SofastImport& i, const fs::path& dir) {
            py::gil_scoped_release release;
            WriteSofastCapture(dir, i);
          },
          py::arg("dir"),
          "Writes the capture folder `mesoscan import sofast` writes.");
  m.def(
      "_import_sofast",
      [](const SofastFiles& files, const SofastImportOptions& options) {
        options.Check();
        py::gil_scoped_release release;
        return ImportSofast(files, options);
      },
      py::arg("files"), py::arg("options"));
  py::class_<SofastFiles>(m, "_SofastFiles")
      .def(py::init<>())
      .def_readwrite("measurement", &SofastFiles::measurement)
      .def_readwrite("camera", &SofastFiles::camera)
      .def_readwrite("display", &SofastFiles::display)
      .def_readwrite("orientation", &SofastFiles::orientation)
      .def_readwrite("calibration", &SofastFiles::calibration)
      .def_readwrite("facet", &SofastFiles::facet);

  // Capture.
  m.def(
      "_capture",
      [](const fs::path& out, const Model& model, const Setup& setup,
         RigOptions rig_options, CaptureOptions options, bool verbose) {
        model.Check();
        setup.Check();
        rig_options.Check();
        std::atomic<bool> stop{false};
        rig_options.stop = &stop;
        options.stop = &stop;
        options.Check();
        const CaptureReport report = RunInterruptible<CaptureReport>(
            [&] {
              Rig rig(setup, rig_options);
              return CaptureScan(out, model, setup, rig.display(), rig.camera(),
                                 options, verbose ? stdout : nullptr);
            },
            &stop);
        py::dict d;
        d["taken"] = report.taken;
        d["resumed"] = report.resumed;
        d["retaken"] = report.retaken;
        d["exposure"] = report.exposure;
        d["saturated"] = report.saturated;
        return d;
      },
      py::arg("out"), py::arg("model"), py::arg("setup"), py::arg("rig"),
      py::arg("options"), py::arg("verbose"));
}

}  // namespace mesoscan::python
