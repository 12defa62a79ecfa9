// numpy arrays <-> mesoscan planes for the Python module. Outputs are handed
// out without a copy: a view into an object Python already holds, or the
// plane itself moved into the array's owner. Inputs are checked (dtype,
// shape) with InputError messages naming the argument, then copied, since
// the library owns what it decodes.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <type_traits>
#include <vector>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/image.h"

namespace mesoscan::python {

namespace py = pybind11;

// Shape and strides of a plane of T seen as Scalar[H][W] or
// Scalar[H][W][channels].
template <typename Scalar, typename T>
void PlaneLayout(const Plane<T>& plane, int channels,
                 std::vector<py::ssize_t>* shape,
                 std::vector<py::ssize_t>* strides) {
  static_assert(sizeof(T) % sizeof(Scalar) == 0);
  *shape = {plane.height(), plane.width()};
  *strides = {static_cast<py::ssize_t>(sizeof(T)) * plane.width(),
              static_cast<py::ssize_t>(sizeof(T))};
  if (channels > 1) {
    shape->push_back(channels);
    strides->push_back(sizeof(Scalar));
  }
}

// `a` with numpy's writeable flag cleared: views of a shared result.
inline py::array ReadOnly(py::array a) {
  py::detail::array_proxy(a.ptr())->flags &=
      ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A read-only numpy view of `plane`, kept alive by `owner` (the Python object
// that holds it). None for an empty plane.
template <typename Scalar, typename T>
py::object View(const Plane<T>& plane, int channels, const py::object& owner) {
  if (plane.empty()) return py::none();
  std::vector<py::ssize_t> shape, strides;
  PlaneLayout<Scalar>(plane, channels, &shape, &strides);
  py::array a(py::dtype::of<Scalar>(), shape, strides,
              reinterpret_cast<const Scalar*>(plane.data()), owner);
  return ReadOnly(a);
}

// Read-only views of each plane, as a list.
template <typename Scalar, typename T>
py::list ViewList(const std::vector<Plane<T>>& planes, int channels,
                  const py::object& owner) {
  py::list out;
  for (const Plane<T>& p : planes) out.append(View<Scalar>(p, channels, owner));
  return out;
}

// A read-only property of class C that views its plane member `field`.
template <typename Scalar, typename C, typename T>
void PlaneProperty(py::class_<C>& c, const char* name, Plane<T> C::*field,
                   int channels, const char* doc) {
  c.def_property_readonly(
      name,
      [field, channels](const py::object& self) {
        return View<Scalar>(self.cast<const C&>().*field, channels, self);
      },
      doc);
}

// A read-only N x 3 view of 3-vectors of Scalar (rows), kept alive by
// `owner`.
template <typename Scalar>
py::array RowsView(const std::vector<Eigen::Matrix<Scalar, 3, 1>>& rows,
                   const py::object& owner) {
  static_assert(sizeof(Eigen::Matrix<Scalar, 3, 1>) == 3 * sizeof(Scalar));
  py::array a(py::dtype::of<Scalar>(),
              {static_cast<py::ssize_t>(rows.size()), py::ssize_t{3}},
              {static_cast<py::ssize_t>(3 * sizeof(Scalar)),
               static_cast<py::ssize_t>(sizeof(Scalar))},
              reinterpret_cast<const Scalar*>(rows.data()), owner);
  return ReadOnly(a);
}

// A writeable numpy array that owns `plane` (moved, not copied). None for an
// empty plane.
template <typename Scalar, typename T>
py::object Owned(Plane<T> plane, int channels) {
  if (plane.empty()) return py::none();
  std::vector<py::ssize_t> shape, strides;
  PlaneLayout<Scalar>(plane, channels, &shape, &strides);
  auto* held = new Plane<T>(std::move(plane));
  py::capsule owner(held, [](void* p) { delete static_cast<Plane<T>*>(p); });
  return py::array(py::dtype::of<Scalar>(), shape, strides,
                   reinterpret_cast<const Scalar*>(held->data()), owner);
}

// Owned arrays of each plane, as a list.
template <typename Scalar, typename T>
py::list OwnedList(std::vector<Plane<T>> planes, int channels) {
  py::list out;
  for (Plane<T>& p : planes) out.append(Owned<Scalar>(std::move(p), channels));
  return out;
}

// The H x W (channels 1) or H x W x channels numpy array `object` of Scalar
// as a plane of T, copied. Throws InputError naming `what` for another dtype
// or number of dimensions, or (width, height > 0) another size.
template <typename Scalar, typename T>
Plane<T> PlaneOf(const py::handle& object, const std::string& what,
                 int channels, int width = 0, int height = 0) {
  static_assert(sizeof(T) % sizeof(Scalar) == 0);
  MESO_CHECK(sizeof(Scalar) * channels == sizeof(T));
  Require(
      py::isinstance<py::array>(object), what,
      "is not a numpy array (got " +
          std::string(py::str(py::type::handle_of(object).attr("__name__"))) +
          ")");
  const py::array a = py::reinterpret_borrow<py::array>(object);
  Require(a.dtype().is(py::dtype::of<Scalar>()), what,
          "must be " + std::string(py::str(py::dtype::of<Scalar>())) +
              " (got " + std::string(py::str(a.dtype())) + ")");
  const int ndim = channels > 1 ? 3 : 2;
  const std::string layout =
      channels > 1 ? "H x W x " + std::to_string(channels) : "H x W";
  Require(a.ndim() == ndim && (channels == 1 || a.shape(2) == channels), what,
          "must be " + layout + ", got shape " +
              std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(
                  a.shape(), a.shape() + a.ndim()))))));
  if (width > 0)
    Require(a.shape(0) == height && a.shape(1) == width, what,
            "is " + std::to_string(a.shape(1)) + "x" +
                std::to_string(a.shape(0)) + " but the camera is " +
                std::to_string(width) + "x" + std::to_string(height));
  const auto c = py::array_t<Scalar, py::array::c_style>::ensure(a);
  Plane<T> p(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  std::copy(c.data(), c.data() + p.size() * channels,
            reinterpret_cast<Scalar*>(p.data()));
  return p;
}

}  // namespace mesoscan::python
