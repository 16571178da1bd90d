// The analysis layer on numpy arrays: group averages over equally oriented contacts
// (analysis::group_average, bin_slope), the fluctuation coefficients of any per-contact field
// (analysis::fluctuation_coefficients, returned with the CLI's JSON keys), the contact
// orientation density, and the ratio histograms.
#include <optional>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/analysis/distributions.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/analysis/group_average.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/results_json.hpp"
#include "granmod/packing/geometry_stats.hpp"

namespace granmod::python {

namespace {

py::array_t<double> array_of(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::dict group_average_dict(const analysis::GroupAverage& g) {
  py::dict d;
  d["centre"] = array_of(g.centre);
  d["mean"] = array_of(g.mean);
  d["weight"] = array_of(g.weight);
  return d;
}

std::vector<double> optional_vector(const py::object& obj, const char* what, py::ssize_t n) {
  return obj.is_none() ? std::vector<double>{} : to_vector(obj, what, n);
}

/// The five per-contact arrays of one load, kept alive while the spans are used.
struct LoadArrays {
  std::vector<double> n, t_u, t_w;
};

LoadArrays load_arrays(const py::handle& obj, const char* what, py::ssize_t count) {
  if (!py::isinstance<py::sequence>(obj) || py::len(obj) != 3) {
    throw InputError(std::string(what) +
                     ": expected (fluct_n, fluct_t_u, fluct_t_omega), three arrays");
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(obj);
  const std::string w = what;
  return {to_vector(seq[0], (w + "[0] (fluct_n)").c_str(), count),
          to_vector(seq[1], (w + "[1] (fluct_t_u)").c_str(), count),
          to_vector(seq[2], (w + "[2] (fluct_t_omega)").c_str(), count)};
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "group_average",
      [](const py::handle& theta, const py::handle& values, std::size_t bins,
         const py::object& weights) {
        const std::vector<double> th = to_vector(theta, "theta");
        const auto n = static_cast<py::ssize_t>(th.size());
        const std::vector<double> v = to_vector(values, "values", n);
        const std::vector<double> w = optional_vector(weights, "weights", n);
        return group_average_dict(analysis::group_average(th, v, bins, w));
      },
      py::arg("theta"), py::arg("values"), py::arg("bins") = 18, py::arg("weights") = py::none(),
      R"doc(Weighted averages of `values` over equal orientation bins of [0, pi) (the paper's
overbars). Returns {"centre", "mean", "weight"} arrays (mean 0 in empty bins).)doc");
  m.def(
      "bin_slope",
      [](const py::handle& centre, const py::handle& mean, const py::handle& weight,
         const py::handle& x) {
        analysis::GroupAverage g;
        g.centre = to_vector(centre, "centre");
        const auto n = static_cast<py::ssize_t>(g.centre.size());
        g.mean = to_vector(mean, "mean", n);
        g.weight = to_vector(weight, "weight", n);
        return analysis::bin_slope(g, to_vector(x, "x", n));
      },
      py::arg("centre"), py::arg("mean"), py::arg("weight"), py::arg("x"),
      "Least-squares slope through the origin of the bin means against x over the bins with "
      "positive weight, every bin counting once.");
  m.def("orientation_bin", &analysis::orientation_bin, py::arg("theta"), py::arg("bins") = 18,
        "The orientation bin of theta (folded into [0, pi) first).");
  m.def(
      "orientation_density",
      [](const py::handle& theta, std::size_t bins) {
        if (bins == 0) throw InputError("bins must be positive");
        return array_of(packing::orientation_density(to_vector(theta, "theta"), bins));
      },
      py::arg("theta"), py::arg("bins") = 18,
      "Contact-orientation density E(theta) on equal bins of [0, pi), integral 1.");
  m.def(
      "fluctuation_coefficients",
      [](const py::handle& theta, const py::handle& length, const py::handle& isotropic,
         const py::handle& shear, double eps0, std::size_t bins, const py::object& weights) {
        const std::vector<double> th = to_vector(theta, "theta");
        const auto n = static_cast<py::ssize_t>(th.size());
        const std::vector<double> len = to_vector(length, "length", n);
        const std::vector<double> w = optional_vector(weights, "weights", n);
        const LoadArrays iso = load_arrays(isotropic, "isotropic", n);
        const LoadArrays sh = load_arrays(shear, "shear", n);
        const analysis::ContactFluctuations a{th, len, iso.n, iso.t_u, iso.t_w, w};
        const analysis::ContactFluctuations b{th, len, sh.n, sh.t_u, sh.t_w, w};
        return to_python_as_written(
            io::fluctuations_json(analysis::fluctuation_coefficients(a, b, eps0, bins)));
      },
      py::arg("theta"), py::arg("length"), py::arg("isotropic"), py::arg("shear"),
      py::arg("eps0") = 1.0, py::arg("bins") = 18, py::arg("weights") = py::none(),
      R"doc(beta_n (isotropic load) and alpha_n, alpha_t, alpha_t_u, alpha_t_omega (shear load)
of per-contact fluctuations, as per-contact slopes and as group-average fits (`group_average`),
with the keys of the CLI's JSON. isotropic and shear: (fluct_n, fluct_t_u, fluct_t_omega)
under E = eps0 I and E = eps0 diag(1, -1).)doc");
  m.def(
      "ratio_histogram",
      [](const py::handle& values, const py::handle& affine, std::size_t bins, double lo, double hi,
         double min_affine) {
        const std::vector<double> v = to_vector(values, "values");
        const std::vector<double> a =
            to_vector(affine, "affine", static_cast<py::ssize_t>(v.size()));
        const analysis::Histogram h = analysis::ratio_histogram(v, a, bins, lo, hi, min_affine);
        py::dict d;
        d["edges"] = array_of(h.edges);
        d["density"] = array_of(h.density);
        d["counted"] = h.counted;
        d["outside"] = h.outside;
        d["mean"] = h.mean;
        return d;
      },
      py::arg("values"), py::arg("affine"), py::arg("bins") = 60, py::arg("lo") = -3.0,
      py::arg("hi") = 3.0, py::arg("min_affine") = 0.2,
      "Histogram of values / affine over the contacts with |affine| >= min_affine rms(affine).");
}

}  // namespace granmod::python
