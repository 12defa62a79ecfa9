// The Python module `mesoscan` (pybind11): the library's models, setups,
// simulation, recovery, evaluation, integration, calibration, the SOFAST
// import and capture, with numpy arrays. Thin, like the CLI: every function
// converts its arguments, calls the library and returns. InputError becomes
// mesoscan.InputError, a ValueError, with the same one-line message; long
// calls release the GIL. The keyword-argument layer is in __init__.py.
#include <pybind11/pybind11.h>

#include "mesoscan/python/bindings.h"
#include "mesoscan/util/error.h"

PYBIND11_MODULE(_mesoscan, m) {
  using namespace mesoscan;
  m.doc() = "mesoscan: surface normals from a screen and a camera";
  pybind11::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  python::BindOptions(m);
  python::BindScene(m);
  python::BindRecovery(m);
  python::BindAcquisition(m);
}
