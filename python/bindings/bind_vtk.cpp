// VTK XML PolyData output (io::write_particles_vtp, write_contacts_vtp, write_cell_vtp; layout
// in docs/formats.md) with per-particle or per-contact fields given as numpy arrays.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/vtk.hpp"

namespace granmod::python {

namespace {

// {name: array}: 1-D arrays are scalar fields (int64 when integer or boolean), (n, 2) and
// (n, 3) arrays vectors (z = 0 added for 2 components).
std::vector<io::Column> columns(const py::dict& fields, std::size_t items, const char* what) {
  std::vector<io::Column> out;
  for (const auto& [key, value] : fields) {
    const std::string name = py::str(key);
    const py::array a = py::array::ensure(value);
    const std::string where = fmt::format("{} field '{}'", what, name);
    if (!a) throw InputError(where + ": expected an array");
    const bool integer =
        a.dtype().kind() == 'i' || a.dtype().kind() == 'u' || a.dtype().kind() == 'b';
    if (a.ndim() == 1 && integer) {
      out.push_back(io::Column::integer(name, to_int_vector(a, where.c_str())));
    } else if (a.ndim() == 1) {
      out.push_back(io::Column::real(name, to_vector(a, where.c_str())));
    } else if (a.ndim() == 2 && (a.shape(1) == 2 || a.shape(1) == 3)) {
      const auto r = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
      const auto v = r.unchecked<2>();
      std::vector<double> flat(3 * static_cast<std::size_t>(a.shape(0)), 0.0);
      for (py::ssize_t i = 0; i < a.shape(0); ++i) {
        for (py::ssize_t k = 0; k < a.shape(1); ++k)
          flat[static_cast<std::size_t>(3 * i + k)] = v(i, k);
      }
      out.push_back(io::Column::real(name, std::move(flat), 3));
    } else {
      throw InputError(where + ": expected shape (n,), (n, 2) or (n, 3)");
    }
  }
  io::check_columns(out, items, what);
  return out;
}

}  // namespace

void bind_vtk(py::module_& m) {
  m.def(
      "write_particles_vtp",
      [](const std::filesystem::path& path, const PackingPtr& p, const py::dict& fields) {
        const packing::Packing& pk = checked(*p);
        const auto cols = columns(fields, pk.particles.size(), "particle");
        py::gil_scoped_release release;
        io::write_particles_vtp(path, pk, cols);
      },
      py::arg("path"), py::arg("packing").none(false), py::arg("fields") = py::dict(),
      "One vertex per particle (centre wrapped into the cell) with `radius`, `id` and the given "
      "per-particle fields {name: array}.");
  m.def(
      "write_contacts_vtp",
      [](const std::filesystem::path& path, const PackingPtr& p, const packing::ContactNetwork& net,
         const py::dict& fields) {
        const packing::Packing& pk = checked(*p);
        if (net.num_particles != pk.particles.size()) {
          throw InputError(
              "contact network does not belong to this packing (particle count differs)");
        }
        const auto cols = columns(fields, net.size(), "contact");
        py::gil_scoped_release release;
        io::write_contacts_vtp(path, pk, net, cols);
      },
      py::arg("path"), py::arg("packing").none(false), py::arg("network").none(false),
      py::arg("fields") = py::dict(),
      "One line per contact (ghost end points where a branch vector leaves the cell) with the "
      "given per-contact fields {name: array}.");
  m.def(
      "write_cell_vtp",
      [](const std::filesystem::path& path, const PackingPtr& p) {
        io::write_cell_vtp(path, p->packing.cell);
      },
      py::arg("path"), py::arg("packing").none(false), "The cell parallelogram as one polygon.");
}

}  // namespace granmod::python
