#pragma once
// The pieces of the _granmod extension, one function per bound layer (module.cpp calls them in
// dependency order). A Python `Packing` is an io::PackingData (packing plus optional velocities)
// held by shared_ptr, so arrays viewing it keep it alive.
#include <memory>

#include <pybind11/pybind11.h>

#include "granmod/io/packing_data.hpp"

namespace granmod::python {

namespace py = pybind11;

using PackingPtr = std::shared_ptr<io::PackingData>;

/// Checks a packing before a computation (arrays may have been edited in place from Python).
const packing::Packing& checked(const io::PackingData& data);

void bind_packing(py::module_& m);
void bind_dump(py::module_& m);
void bind_contacts(py::module_& m);
void bind_prepare(py::module_& m);
void bind_moduli(py::module_& m);
void bind_theory(py::module_& m);
void bind_analysis(py::module_& m);
void bind_vtk(py::module_& m);

}  // namespace granmod::python
