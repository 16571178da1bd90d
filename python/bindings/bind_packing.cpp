// Packings: creation from numpy arrays, the random gas of `granmod generate`, load (LAMMPS data,
// native, a LAMMPS dump's frame) and save of LAMMPS data and native files (io::read_packing_file /
// write_packing_file), the particle arrays as numpy views, and the `info` statistics as the CLI's
// JSON object.
#include <optional>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/version.hpp"

namespace granmod::python {

const packing::Packing& checked(const io::PackingData& data) {
  packing::validate(data.packing, "packing");
  return data.packing;
}

namespace {

// A cell from a 2x2 matrix h (columns are the cell vectors), (lx, ly) or (lx, ly, xy).
core::Cell to_cell(const py::handle& obj) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (a && a.ndim() == 2) return core::Cell(to_mat2(obj, "cell"));
  if (a && a.ndim() == 1 && a.shape(0) == 2) return core::Cell::rectangle(a.at(0), a.at(1));
  if (a && a.ndim() == 1 && a.shape(0) == 3) {
    return core::Cell::triclinic(a.at(0), a.at(1), a.at(2));
  }
  throw InputError("cell: expected a 2x2 matrix h (columns a, b), (lx, ly) or (lx, ly, xy)");
}

py::array_t<double> positions_array(const packing::Particles& p) {
  py::array_t<double> a({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    r(k, 0) = p.x[i];
    r(k, 1) = p.y[i];
  }
  return a;
}

void set_positions(packing::Particles& p, const py::handle& obj) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(1) != 2 || a.shape(0) != static_cast<py::ssize_t>(p.size())) {
    throw InputError(fmt::format("positions: expected an array of shape ({}, 2)", p.size()));
  }
  const auto r = a.unchecked<2>();
  p.clear_low_parts();  // the new centres are plain doubles
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = r(static_cast<py::ssize_t>(i), 0);
    p.y[i] = r(static_cast<py::ssize_t>(i), 1);
  }
}

PackingPtr from_arrays(const py::handle& positions, const py::handle& radii, const py::handle& cell,
                       const py::object& ids, const py::object& density,
                       const py::object& rotation) {
  auto data = std::make_shared<io::PackingData>();
  packing::Packing& pk = data->packing;
  pk.cell = to_cell(cell);
  packing::Particles& p = pk.particles;
  std::vector<double> r = to_vector(radii, "radii");
  const auto n = static_cast<py::ssize_t>(r.size());
  p.resize(r.size());
  p.radius = std::move(r);
  set_positions(p, positions);
  if (ids.is_none()) {
    for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = static_cast<std::int64_t>(i + 1);
  } else {
    p.id = to_int_vector(ids, "ids", n);
  }
  p.density =
      density.is_none() ? std::vector<double>(p.size(), 1.0) : to_vector(density, "density", n);
  p.rotation =
      rotation.is_none() ? std::vector<double>(p.size(), 0.0) : to_vector(rotation, "rotation", n);
  packing::validate(pk, "packing");
  return data;
}

io::PackingFormat save_format(const std::filesystem::path& path, const std::string& format) {
  if (!format.empty()) return io::parse_packing_format(format);
  if (const auto f = io::format_from_extension(path)) return *f;
  throw InputError(fmt::format(
      "{}: cannot tell the format from the extension (.data/.lmp LAMMPS, .gmp/.txt native); "
      "give format='lammps' or 'native'",
      path.string()));
}

PackingPtr generate(std::size_t particles, double radius_cv, std::uint64_t seed,
                    double area_fraction, double mean_diameter,
                    std::optional<std::pair<double, double>> truncate, double aspect_ratio,
                    double density) {
  packing::GasParameters gas;
  gas.particles = particles;
  gas.radii.mean_diameter = mean_diameter;
  gas.radii.radius_cv = radius_cv;
  if (truncate) {
    const auto [lo, hi] = *truncate;
    if (!(lo >= 0.0) || !(hi > lo) || !(hi > 1.0) || !(lo < 1.0)) {
      throw InputError(fmt::format(
          "truncate ({}, {}): expected (MIN, MAX) with 0 <= MIN < 1 < MAX (bounds on R / mean R)",
          lo, hi));
    }
    gas.radii.min_ratio = lo;
    gas.radii.max_ratio = hi;
  }
  gas.area_fraction = area_fraction;
  gas.aspect_ratio = aspect_ratio;
  gas.density = density;
  gas.seed = seed;
  auto data = std::make_shared<io::PackingData>();
  data->packing = packing::random_gas(gas);
  return data;
}

py::object info(const io::PackingData& data, double kn, std::size_t bins) {
  if (!(kn > 0.0)) throw InputError("kn must be a positive number");
  if (bins == 0) throw InputError("bins must be positive");
  const packing::Packing& pk = checked(data);
  // As `granmod info`: rattlers by the kt > 0 rule (fewer than 2 contacts).
  const packing::ContactNetwork net = packing::find_contacts(pk);
  const packing::RattlerMask mask = packing::remove_rattlers(net, 2);
  const packing::GeometryStats stats = packing::geometry_stats(pk, net, mask, bins);
  return to_python_as_written(
      io::info_json(stats, packing::overlap_stress(stats.area, net, kn), kn));
}

}  // namespace

void bind_packing(py::module_& m) {
  py::class_<io::PackingData, PackingPtr> cls(m, "Packing", py::dynamic_attr(), R"doc(
A periodic packing of disks: the cell and the particles (and velocities, when a file had them).

Particle arrays (`ids`, `radii`, `x`, `y`, `rotation`, `density`) are numpy views of the
packing's own memory (no copy; writing to them changes the packing). `positions` (N x 2) and
`cell` (the 2x2 matrix h whose columns are the cell vectors) are copies; assign to them to
change the packing. Units: mean diameter 1, area density 1 unless given.
)doc");
  cls.def(py::init(&from_arrays), py::arg("positions"), py::arg("radii"), py::arg("cell"),
          py::arg("ids") = py::none(), py::arg("density") = py::none(),
          py::arg("rotation") = py::none(),
          R"doc(Packing(positions, radii, cell, ids=None, density=None, rotation=None)

positions: (N, 2) centres; radii: (N,); cell: the 2x2 matrix h (columns are the cell vectors),
(lx, ly) for a rectangle or (lx, ly, xy) for the LAMMPS triclinic form; ids default to 1..N,
density (area density rho) to 1, rotation to 0. Raises InputError (a ValueError) naming the
offending particle.)doc");
  cls.def("__len__", [](const io::PackingData& d) { return d.packing.particles.size(); });
  cls.def_property_readonly(
      "ids",
      [](py::object self) {
        return view(self.cast<io::PackingData&>().packing.particles.id, self, true);
      },
      "Particle ids (int64 view).");
  cls.def_property_readonly(
      "radii",
      [](py::object self) {
        return view(self.cast<io::PackingData&>().packing.particles.radius, self, true);
      },
      "Radii (view).");
  cls.def_property_readonly(
      "x",
      [](py::object self) {
        return view(self.cast<io::PackingData&>().packing.particles.x, self, true);
      },
      "x of the centres (view).");
  cls.def_property_readonly(
      "y",
      [](py::object self) {
        return view(self.cast<io::PackingData&>().packing.particles.y, self, true);
      },
      "y of the centres (view).");
  cls.def_property_readonly(
      "rotation",
      [](py::object self) {
        return view(self.cast<io::PackingData&>().packing.particles.rotation, self, true);
      },
      "Accumulated rotation angles, counter-clockwise positive (view).");
  cls.def_property_readonly(
      "density",
      [](py::object self) {
        return view(self.cast<io::PackingData&>().packing.particles.density, self, true);
      },
      "Area density rho of every disk, m = rho pi R^2 (view).");
  cls.def_property(
      "positions", [](const io::PackingData& d) { return positions_array(d.packing.particles); },
      [](io::PackingData& d, const py::handle& a) { set_positions(d.packing.particles, a); },
      "Centres as an (N, 2) array (a copy; assign to move the particles).");
  cls.def_property(
      "cell", [](const io::PackingData& d) { return mat2_array(d.packing.cell.h()); },
      [](io::PackingData& d, const py::handle& h) { d.packing.cell = to_cell(h); },
      "The cell matrix h (2x2, columns are the cell vectors; a copy). Assign a 2x2 h, (lx, ly) "
      "or (lx, ly, xy).");
  cls.def_property_readonly(
      "velocities",
      [](py::object self) -> py::object {
        const auto& v = self.cast<io::PackingData&>().velocities;
        if (!v) return py::none();
        return py::make_tuple(view(v->vx, self), view(v->vy, self), view(v->omega, self));
      },
      "(vx, vy, omega) views when the file had velocities, else None.");
  cls.def_property_readonly(
      "area", [](const io::PackingData& d) { return d.packing.cell.area(); }, "Cell area det h.");
  cls.def_property_readonly(
      "area_fraction", [](const io::PackingData& d) { return packing::area_fraction(d.packing); },
      "Area of the disks over the cell area.");
  cls.def_property_readonly(
      "mean_diameter",
      [](const io::PackingData& d) { return packing::mean_diameter(d.packing.particles); },
      "Mean of 2R over all particles.");
  cls.def(
      "copy", [](const io::PackingData& d) { return std::make_shared<io::PackingData>(d); },
      "A deep copy.");
  cls.def(
      "validate", [](const io::PackingData& d) { packing::validate(d.packing, "packing"); },
      "Raise InputError unless radii, positions, densities and ids are valid and the cell is "
      "wider than the largest diameter.");
  cls.def(
      "wrap", [](io::PackingData& d) { packing::wrap_positions(d.packing); },
      "Wrap every centre into the cell parallelogram.");
  cls.def(
      "deform",
      [](io::PackingData& d, const py::handle& strain) {
        packing::apply_affine_strain(d.packing, to_mat2(strain, "strain"));
      },
      py::arg("strain"),
      "Apply the affine strain E (2x2) to the cell and every centre: h -> (I + E) h.");
  cls.def(
      "save",
      [](const io::PackingData& d, const std::filesystem::path& path, const std::string& format,
         std::optional<std::string> note) {
        packing::validate(d.packing, path.string().c_str());
        io::write_packing_file(
            path, d, save_format(path, format),
            note ? *note : fmt::format("granmod {} (Python) packing", granmod::version));
      },
      py::arg("path"), py::arg("format") = "", py::arg("note") = py::none(),
      R"doc(Write the packing (atomically). format: "lammps" or "native"; default from the
extension (.data/.lmp LAMMPS data, .gmp/.txt native). note: the LAMMPS title line or the native
comment (default: the granmod version).)doc");
  cls.def("info", &info, py::arg("kn") = 1.0, py::arg("bins") = 18,
          "Geometry statistics as the `info` object of `granmod info --json` (a dict).");
  cls.def("__repr__", [](const io::PackingData& d) {
    const core::Mat2& h = d.packing.cell.h();
    return fmt::format(
        "<granmod.Packing {} disks, cell [[{:.6g}, {:.6g}], [{:.6g}, {:.6g}]], "
        "area fraction {:.4f}>",
        d.packing.particles.size(), h.xx, h.xy, h.yx, h.yy, packing::area_fraction(d.packing));
  });

  m.def(
      "load",
      [](const std::filesystem::path& path, std::int64_t frame) {
        return std::make_shared<io::PackingData>(io::read_packing_file(path, frame));
      },
      py::arg("path"), py::arg("frame") = -1,
      R"doc(Read a packing file: LAMMPS data, native or a LAMMPS dump (told apart by the content).
frame: a dump's frame, 0 the first, negative from the end (-1, the default, the last).)doc");
  m.def("generate", &generate, py::arg("particles"), py::arg("radius_cv") = 0.25,
        py::arg("seed") = 1, py::arg("area_fraction") = 0.5, py::arg("mean_diameter") = 1.0,
        py::arg("truncate") = py::none(), py::arg("aspect_ratio") = 1.0, py::arg("density") = 1.0,
        py::call_guard<py::gil_scoped_release>(),
        R"doc(A random non-overlapping gas of log-normal disks (as `granmod generate`): radii
R = exp(mu + s z) rescaled to the exact mean diameter, placed largest first in a rectangular
cell of aspect ratio ly/lx. Same seed, same packing on any machine. truncate=(MIN, MAX) redraws
radii with R / mean(R) outside [MIN, MAX].)doc");
}

}  // namespace granmod::python
