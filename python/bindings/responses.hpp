#pragma once
// Python classes of the per-contact responses to the unit loads (elasticity::LoadResponse of
// the exact solution, theory::PredictedResponse of a theory): numpy views, no copies.
#include <pybind11/pybind11.h>

#include "convert.hpp"

namespace granmod::python {

/// Binds the per-contact fields every response has (dn, dt, fluctuation parts, forces, stress).
template <class Response>
void bind_contact_fields(py::class_<Response>& cls) {
  cls.def_property_readonly(
      "dn", [](py::object s) { return view(s.cast<Response&>().dn, s); },
      "Normal relative displacement d_n per load-bearing contact.");
  cls.def_property_readonly(
      "dt", [](py::object s) { return view(s.cast<Response&>().dt, s); },
      "Tangential relative displacement d_t.");
  cls.def_property_readonly(
      "fluct_n", [](py::object s) { return view(s.cast<Response&>().fluct_n, s); },
      "Fluctuating part of d_n, d~_n.");
  cls.def_property_readonly(
      "fluct_t_u", [](py::object s) { return view(s.cast<Response&>().fluct_t_u, s); },
      "Fluctuating tangential part from the particle translations, (v^q - v^p).t.");
  cls.def_property_readonly(
      "fluct_t_omega", [](py::object s) { return view(s.cast<Response&>().fluct_t_w, s); },
      "Fluctuating tangential part from the rotations, -(R^q w^q + R^p w^p).");
  cls.def_property_readonly(
      "fx", [](py::object s) { return view(s.cast<Response&>().fx, s); }, "Force on p from q, x.");
  cls.def_property_readonly(
      "fy", [](py::object s) { return view(s.cast<Response&>().fy, s); }, "Force on p from q, y.");
  cls.def_property_readonly(
      "stress", [](const Response& r) { return mat2_array(r.stress.sigma); },
      "Stress increment (symmetric, tension positive), 2x2.");
  cls.def_property_readonly(
      "stress_asymmetry", [](const Response& r) { return r.stress.asymmetry; },
      "Relative antisymmetric part of the raw Love-Weber sum.");
}

}  // namespace granmod::python
