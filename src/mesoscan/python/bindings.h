// The parts of the Python module, each binding one layer of the library.
#pragma once

#include <pybind11/pybind11.h>

namespace mesoscan::python {

// Every Options struct as a class of the same fields and defaults, with
// check(); enums as their CLI names.
void BindOptions(pybind11::module_& m);
// Models, cameras, screens, setups, pattern images, simulation.
void BindScene(pybind11::module_& m);
// Recovery, evaluation, integration and meshes.
void BindRecovery(pybind11::module_& m);
// Camera calibration, the SOFAST import, capture.
void BindAcquisition(pybind11::module_& m);

}  // namespace mesoscan::python
