#include "convert.hpp"

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::python {

namespace {

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

template <class T>
std::vector<T> to_vector_of(const py::handle& obj, const char* what, py::ssize_t expected) {
  py::array_t<T, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw InputError(fmt::format("{}: expected an array of numbers", what));
  if (a.ndim() != 1) {
    throw InputError(fmt::format("{}: expected a 1-D array, got shape {}", what, shape_of(a)));
  }
  if (expected >= 0 && a.shape(0) != expected) {
    throw InputError(fmt::format("{}: expected {} values, got {}", what, expected, a.shape(0)));
  }
  return std::vector<T>(a.data(), a.data() + a.shape(0));
}

}  // namespace

std::vector<double> to_vector(const py::handle& obj, const char* what, py::ssize_t expected) {
  return to_vector_of<double>(obj, what, expected);
}

std::vector<std::int64_t> to_int_vector(const py::handle& obj, const char* what,
                                        py::ssize_t expected) {
  return to_vector_of<std::int64_t>(obj, what, expected);
}

py::array_t<double> mat2_array(const core::Mat2& m) {
  py::array_t<double> a({2, 2});
  auto r = a.mutable_unchecked<2>();
  r(0, 0) = m.xx;
  r(0, 1) = m.xy;
  r(1, 0) = m.yx;
  r(1, 1) = m.yy;
  return a;
}

core::Mat2 to_mat2(const py::handle& obj, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || a.shape(0) != 2 || a.shape(1) != 2) {
    throw InputError(fmt::format("{}: expected a 2x2 array", what));
  }
  const auto r = a.unchecked<2>();
  return {r(0, 0), r(0, 1), r(1, 0), r(1, 1)};
}

py::array_t<double> voigt_array(const elasticity::Voigt& c) {
  py::array_t<double> a({3, 3});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 3; ++i) {
    for (py::ssize_t j = 0; j < 3; ++j) {
      r(i, j) = c[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
  }
  return a;
}

py::object to_python(const io::Json& j) {
  switch (j.type()) {
    case io::Json::value_t::null:
    case io::Json::value_t::discarded:
      return py::none();
    case io::Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case io::Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case io::Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case io::Json::value_t::number_float:
      return py::float_(j.get<double>());
    case io::Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case io::Json::value_t::array: {
      py::list out;
      for (const io::Json& v : j) out.append(to_python(v));
      return out;
    }
    case io::Json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    case io::Json::value_t::binary:
      break;
  }
  throw ComputeError("JSON value of an unsupported type");
}

py::object to_python_as_written(io::Json j) {
  io::replace_non_finite(j);
  return to_python(j);
}

}  // namespace granmod::python
