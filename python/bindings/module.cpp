// _granmod: the compiled part of the Python module granmod (python/granmod/ is the Pythonic
// layer on top). Library errors become Python exceptions with the same one-line messages:
// InputError -> granmod.InputError (a ValueError), ComputeError -> granmod.ComputeError (a
// RuntimeError), FloppyNetworkError -> granmod.FloppyNetworkError (a ComputeError).
#include "bindings.hpp"
#include "granmod/core/error.hpp"
#include "granmod/elasticity/floppy.hpp"
#include "granmod/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_granmod, m) {
  using namespace granmod;
  m.doc() = "granmod: micromechanics of 2D granular assemblies (compiled core; use `granmod`)";
  m.attr("__version__") = std::string(granmod::version);
  m.attr("git_revision") = std::string(granmod::git_revision);
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ComputeError> compute_error(m, "ComputeError", PyExc_RuntimeError);
  static py::exception<elasticity::FloppyNetworkError> floppy_error(m, "FloppyNetworkError",
                                                                    compute_error.ptr());
  input_error.attr("__doc__") =
      "Bad input: a malformed file, an invalid parameter, an impossible target.";
  compute_error.attr("__doc__") = "A computation that cannot deliver a correct answer.";
  floppy_error.attr("__doc__") =
      "No static response: an unstable prestressed state, or a load on a zero mode of the "
      "prestressed stiffness.";
  // Translators are tried last-registered first: the most derived type goes last.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const elasticity::FloppyNetworkError& e) {
      floppy_error(e.what());
    } catch (const ComputeError& e) {
      compute_error(e.what());
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });
  python::bind_packing(m);
  python::bind_dump(m);
  python::bind_contacts(m);
  python::bind_prepare(m);
  python::bind_moduli(m);
  python::bind_theory(m);
  python::bind_analysis(m);
  python::bind_vtk(m);
}
