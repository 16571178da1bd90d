#pragma once
// Conversions shared by the bindings: numpy views of the library's vectors (no copy, the owner
// kept alive as the array's base), numpy arrays into vectors, 2x2 and Voigt matrices, and
// nlohmann JSON into Python objects (so dicts are identical to the CLI's JSON files).
#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "granmod/core/mat2.hpp"
#include "granmod/elasticity/voigt.hpp"
#include "granmod/io/json_output.hpp"

namespace granmod::python {

namespace py = pybind11;

/// A 1-D numpy view of `v` whose base is `owner`; read-only unless `writable`.
template <class T>
py::array_t<T> view(const std::vector<T>& v, py::handle owner, bool writable = false) {
  py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                   v.data(), owner);
  if (!writable)
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// The values of a 1-D array (any real dtype, converted), checked to have `expected` entries
/// unless expected < 0; `what` names the argument in the InputError.
std::vector<double> to_vector(const py::handle& obj, const char* what, py::ssize_t expected = -1);
std::vector<std::int64_t> to_int_vector(const py::handle& obj, const char* what,
                                        py::ssize_t expected = -1);

py::array_t<double> mat2_array(const core::Mat2& m);
/// A 2x2 array-like into a Mat2 (InputError naming `what` otherwise).
core::Mat2 to_mat2(const py::handle& obj, const char* what);
py::array_t<double> voigt_array(const elasticity::Voigt& c);

/// A JSON value as Python objects (objects keep their key order; null becomes None).
py::object to_python(const io::Json& j);
/// A JSON document with non-finite numbers replaced by null, as the CLI writes it.
py::object to_python_as_written(io::Json j);

}  // namespace granmod::python
