// The contact network (packing::find_contacts, DESIGN.md section 2): pairs, image shifts,
// branch vectors, normals, orientations and the overlap-spring forces as numpy arrays, and the
// rattler rule (packing::remove_rattlers).
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/core/error.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/theory/predictions.hpp"

namespace granmod::python {

namespace {

using Network = packing::ContactNetwork;

template <class F>
py::array_t<double> per_contact_vectors(const Network& net, F&& value) {
  py::array_t<double> a({static_cast<py::ssize_t>(net.size()), py::ssize_t{2}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t c = 0; c < net.size(); ++c) {
    const core::Vec2 v = value(c);
    r(static_cast<py::ssize_t>(c), 0) = v.x;
    r(static_cast<py::ssize_t>(c), 1) = v.y;
  }
  return a;
}

py::array_t<bool> bool_array(const std::vector<std::uint8_t>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  auto r = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) r(static_cast<py::ssize_t>(i)) = v[i] != 0;
  return a;
}

void check_kn(double kn) {
  if (!std::isfinite(kn) || !(kn > 0.0)) throw InputError("kn must be a positive number");
}

}  // namespace

void bind_contacts(py::module_& m) {
  py::class_<Network, std::shared_ptr<Network>> cls(m, "ContactNetwork", R"doc(
Contacts as arrays, ordered by (p, q) with p < q (indices into the packing's particle arrays;
`packing.ids[net.p]` gives ids). l = x_q + h shift - x_p is the branch vector (true length,
overlap included), n = l/|l|, t = (-n_y, n_x), theta in [0, pi). 1-D arrays are read-only views.
)doc");
  cls.def("__len__", &Network::size);
  cls.def_readonly("num_particles", &Network::num_particles);
  cls.def_property_readonly(
      "p", [](py::object s) { return view(s.cast<Network&>().p, s); }, "First particle (index).");
  cls.def_property_readonly(
      "q", [](py::object s) { return view(s.cast<Network&>().q, s); }, "Second particle (index).");
  cls.def_property_readonly(
      "pairs",
      [](const Network& n) {
        py::array_t<std::int64_t> a({static_cast<py::ssize_t>(n.size()), py::ssize_t{2}});
        auto r = a.mutable_unchecked<2>();
        for (std::size_t c = 0; c < n.size(); ++c) {
          r(static_cast<py::ssize_t>(c), 0) = n.p[c];
          r(static_cast<py::ssize_t>(c), 1) = n.q[c];
        }
        return a;
      },
      "(M, 2) particle indices (p, q), a copy.");
  cls.def_property_readonly(
      "shift",
      [](const Network& n) {
        py::array_t<std::int64_t> a({static_cast<py::ssize_t>(n.size()), py::ssize_t{2}});
        auto r = a.mutable_unchecked<2>();
        for (std::size_t c = 0; c < n.size(); ++c) {
          r(static_cast<py::ssize_t>(c), 0) = n.shift[c].na;
          r(static_cast<py::ssize_t>(c), 1) = n.shift[c].nb;
        }
        return a;
      },
      "(M, 2) integer image shifts in units of the cell vectors, a copy.");
  cls.def_property_readonly(
      "lx", [](py::object s) { return view(s.cast<Network&>().lx, s); }, "Branch vector, x.");
  cls.def_property_readonly(
      "ly", [](py::object s) { return view(s.cast<Network&>().ly, s); }, "Branch vector, y.");
  cls.def_property_readonly(
      "length", [](py::object s) { return view(s.cast<Network&>().length, s); }, "|l|.");
  cls.def_property_readonly(
      "overlap", [](py::object s) { return view(s.cast<Network&>().overlap, s); },
      "R_p + R_q - |l| (positive for touching disks).");
  cls.def_property_readonly(
      "theta", [](py::object s) { return view(s.cast<Network&>().theta, s); },
      "Orientation of l folded into [0, pi).");
  cls.def_property_readonly(
      "branch",
      [](const Network& n) {
        return per_contact_vectors(n, [&](std::size_t c) { return n.branch(c); });
      },
      "(M, 2) branch vectors l, a copy.");
  cls.def_property_readonly(
      "normals",
      [](const Network& n) {
        return per_contact_vectors(n, [&](std::size_t c) { return n.normal(c); });
      },
      "(M, 2) unit normals n = l/|l| (from p to q).");
  cls.def_property_readonly(
      "tangents",
      [](const Network& n) {
        return per_contact_vectors(n, [&](std::size_t c) { return n.tangent(c); });
      },
      "(M, 2) unit tangents t = (-n_y, n_x).");
  cls.def(
      "normal_forces",
      [](const Network& n, double kn) {
        check_kn(kn);
        py::array_t<double> a(static_cast<py::ssize_t>(n.size()));
        auto r = a.mutable_unchecked<1>();
        for (std::size_t c = 0; c < n.size(); ++c)
          r(static_cast<py::ssize_t>(c)) = kn * n.overlap[c];
        return a;
      },
      py::arg("kn") = 1.0,
      "Normal force magnitudes kn * overlap of linear repulsive springs, compression positive "
      "(the `fn` column of `granmod info --vtk`).");
  cls.def(
      "forces",
      [](const Network& n, double kn) {
        check_kn(kn);
        return per_contact_vectors(
            n, [&](std::size_t c) { return (-kn * n.overlap[c]) * n.normal(c); });
      },
      py::arg("kn") = 1.0,
      "(M, 2) forces on p from q of linear repulsive springs, f = -kn overlap n (the forces of "
      "the Love-Weber stress sum, tension positive).");
  cls.def("__repr__", [](const Network& n) {
    return fmt::format("<granmod.ContactNetwork {} contacts among {} particles>", n.size(),
                       n.num_particles);
  });

  m.def(
      "contacts",
      [](const PackingPtr& data, bool load_bearing, double kt_over_kn) {
        const packing::Packing& pk = checked(*data);
        py::gil_scoped_release release;
        auto net = std::make_shared<Network>(packing::find_contacts(pk));
        if (load_bearing) {
          if (!(kt_over_kn >= 0.0)) throw InputError("kt_over_kn must be non-negative");
          *net = theory::load_bearing_network(*net, kt_over_kn);
        }
        return net;
      },
      py::arg("packing").none(false), py::arg("load_bearing") = false, py::arg("kt_over_kn") = 0.5,
      R"doc(Every pair with positive overlap (O(N) cell list). With load_bearing=True only the
contacts between load-bearing particles, rattlers removed repeatedly (fewer than 2 contacts
when kt_over_kn > 0, fewer than 3 when kt_over_kn = 0), as the moduli and theories use.)doc");
  m.def(
      "remove_rattlers",
      [](const Network& net, int min_contacts) {
        if (min_contacts < 0) throw InputError("min_contacts must be non-negative");
        const packing::RattlerMask mask = packing::remove_rattlers(net, min_contacts);
        py::dict out;
        out["load_bearing"] = bool_array(mask.load_bearing);
        out["contact_kept"] = bool_array(mask.contact_kept);
        out["rattlers"] = mask.rattlers;
        out["load_bearing_particles"] = mask.load_bearing_particles;
        out["load_bearing_contacts"] = mask.load_bearing_contacts;
        return out;
      },
      py::arg("network").none(false), py::arg("min_contacts") = 2,
      "The repeated rattler rule: per-particle and per-contact boolean masks and the counts.");
}

}  // namespace granmod::python
