// The homogenisation theories (theory::uniform_strain, particle_fluctuation,
// pair_fluctuation; shell and pair-shell extensions) and the exact response for comparison,
// each analysed as `granmod theory --json` does: one object per method with K, G, G_avg, voigt,
// fluctuations, identities, histograms and the method's extras (DESIGN.md section 3).
#include <chrono>
#include <utility>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/analysis/distributions.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/core/error.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/moduli_json.hpp"
#include "granmod/io/results_json.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/theory/predictions.hpp"
#include "responses.hpp"

namespace granmod::python {

namespace {

using Response = theory::PredictedResponse;

/// One method's result: the response on the load-bearing network and its JSON object.
struct TheoryMethod {
  std::string key;  // uniform, 1pf, pf, shell_M, pair_shell_M, exact
  double K = 0, G = 0, G_avg = 0;
  elasticity::Voigt voigt{};
  Response isotropic, shear;
  std::shared_ptr<packing::ContactNetwork> network;
  io::Json json;
};

Response as_predicted(const elasticity::LoadResponse& l) {
  return {l.dn, l.dt, l.fluct_n, l.fluct_t_u, l.fluct_t_w, l.fx, l.fy, l.stress};
}

analysis::ContactFluctuations contact_data(const packing::ContactNetwork& net, const Response& r) {
  return {net.theta, net.length, r.fluct_n, r.fluct_t_u, r.fluct_t_w, {}};
}

// As cmd_theory.cpp's analyse() and its JSON object per method.
void analyse(TheoryMethod& m, double area, double kn, double kt, std::size_t bins) {
  const auto iso = contact_data(*m.network, m.isotropic);
  const auto shear = contact_data(*m.network, m.shear);
  const auto coefficients = analysis::fluctuation_coefficients(iso, shear, 1.0, bins);
  const auto identities =
      analysis::check_identities(coefficients.slope, shear, area, kn, kt, m.K, m.G);
  m.json =
      io::Json{{"K", m.K},
               {"G", m.G},
               {"G_avg", m.G_avg},
               {"voigt", io::voigt_json(m.voigt)},
               {"fluctuations", io::fluctuations_json(coefficients)},
               {"identities", io::identities_json(identities)},
               {"histograms", io::histograms_json(analysis::fluctuation_histograms(iso, shear))}};
}

/// methods: (kind, shells) with kind uniform, 1pf, pf, shell, pair_shell or exact.
py::tuple run_theory(const PackingPtr& data,
                     const std::vector<std::pair<std::string, int>>& methods, double kt_over_kn,
                     double kn, std::size_t bins) {
  if (!std::isfinite(kn) || !(kn > 0.0)) throw InputError("kn must be a positive number");
  if (!std::isfinite(kt_over_kn) || !(kt_over_kn >= 0.0)) {
    throw InputError("kt_over_kn must be a non-negative number");
  }
  if (bins == 0) throw InputError("bins must be positive");
  if (methods.empty()) throw InputError("methods: no method given");
  for (const auto& [kind, shells] : methods) {
    const bool shelled = kind == "shell" || kind == "pair_shell";
    if (!shelled && kind != "uniform" && kind != "1pf" && kind != "pf" && kind != "exact") {
      throw InputError(fmt::format(
          "methods: unknown method '{}' (use uniform, 1pf, pf, shell_M, pair_shell_M, exact)",
          kind));
    }
    if (shelled && (shells < 1 || shells > 20)) {
      throw InputError(
          fmt::format("methods: '{}_{}': shell counts must satisfy 1 <= M <= 20", kind, shells));
    }
  }
  const packing::Packing& pk = checked(*data);
  std::vector<std::shared_ptr<TheoryMethod>> out;
  io::Json info;
  {
    py::gil_scoped_release release;
    const double kt = kn * kt_over_kn;
    const packing::ContactNetwork contacts = packing::find_contacts(pk);
    auto net =
        std::make_shared<packing::ContactNetwork>(theory::load_bearing_network(contacts, kt));
    const packing::RattlerMask mask = packing::remove_rattlers(contacts, kt > 0.0 ? 2 : 3);
    const packing::GeometryStats stats = packing::geometry_stats(pk, contacts, mask, bins);
    const theory::TheoryInput in{pk, *net, kn, kt};
    const double area = pk.cell.area();
    for (const auto& [kind, shells] : methods) {
      const auto t0 = std::chrono::steady_clock::now();
      auto m = std::make_shared<TheoryMethod>();
      if (kind == "exact") {
        elasticity::ModuliOptions mo;
        mo.kn = kn;
        mo.kt = kt;
        const auto r = elasticity::compute_moduli(pk, contacts, mo);
        *m = {"exact",
              r.K,
              r.G,
              r.G_avg,
              r.voigt,
              as_predicted(r.isotropic),
              as_predicted(r.shear),
              std::make_shared<packing::ContactNetwork>(r.network),
              {}};
        analyse(*m, area, kn, kt, bins);
        io::add_zero_modes(m->json, r.mechanisms, pk.particles.id);
      } else {
        theory::TheoryResult r = kind == "uniform" ? theory::uniform_strain(in)
                                 : (kind == "1pf" || kind == "shell")
                                     ? theory::particle_fluctuation(in, shells)
                                     : theory::pair_fluctuation(in, shells);
        *m = {r.method,           r.K, r.G, r.G_avg, r.voigt, std::move(r.isotropic),
              std::move(r.shear), net, {}};
        analyse(*m, area, kn, kt, bins);
        m->json["local_systems"] = r.local_systems;
        m->json["singular_systems"] = r.singular_systems;
        m->json["whole_network_systems"] = r.whole_network_systems;
        m->json["mean_subassembly_particles"] = r.mean_members;
        m->json["asymmetry"] = m->shear.stress.asymmetry;
        if (kind == "uniform") {
          const auto iso = theory::isotropic_uniform_strain(stats, kn, kt);
          m->json["isotropic_formula"] = {{"K", iso.K}, {"G", iso.G}};
        }
      }
      m->json["seconds"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out.push_back(std::move(m));
    }
    info = io::info_json(stats, packing::overlap_stress(area, contacts, kn), kn);
  }
  py::list results;
  for (auto& m : out) results.append(py::cast(m));
  return py::make_tuple(results, to_python_as_written(info));
}

}  // namespace

void bind_theory(py::module_& m) {
  py::class_<Response> resp(m, "PredictedResponse", R"doc(
The response a theory predicts at every load-bearing contact to one unit strain: dn, dt,
fluct_n, fluct_t_u, fluct_t_omega, fx, fy (read-only numpy views) and the stress increment.
)doc");
  bind_contact_fields(resp);

  py::class_<TheoryMethod, std::shared_ptr<TheoryMethod>> cls(m, "TheoryResult", R"doc(
One method's prediction: K, G, G_avg, voigt (3x3), fluctuations (the CLI's JSON keys), the
per-contact responses `isotropic` (E = diag(1, 1)) and `shear` (E = diag(1, -1)) on `network`.
)doc");
  cls.def_readonly("key", &TheoryMethod::key, "uniform, 1pf, pf, shell_M, pair_shell_M or exact.");
  cls.def_readonly("K", &TheoryMethod::K);
  cls.def_readonly("G", &TheoryMethod::G);
  cls.def_readonly("G_avg", &TheoryMethod::G_avg);
  cls.def_property_readonly(
      "voigt", [](const TheoryMethod& t) { return voigt_array(t.voigt); }, "Voigt stiffness C.");
  cls.def_property_readonly(
      "fluctuations",
      [](const TheoryMethod& t) { return to_python_as_written(t.json["fluctuations"]); },
      "beta_n, alpha_n, alpha_t, alpha_t_u, alpha_t_omega and group_average (a dict).");
  cls.def_property_readonly("identities", [](const TheoryMethod& t) {
    return to_python_as_written(t.json["identities"]);
  });
  cls.def_property_readonly("histograms", [](const TheoryMethod& t) {
    return to_python_as_written(t.json["histograms"]);
  });
  cls.def_property_readonly(
      "isotropic", [](const TheoryMethod& t) { return &t.isotropic; },
      py::return_value_policy::reference_internal, "Predicted response to E = diag(1, 1).");
  cls.def_property_readonly(
      "shear", [](const TheoryMethod& t) { return &t.shear; },
      py::return_value_policy::reference_internal, "Predicted response to E = diag(1, -1).");
  cls.def_property_readonly(
      "network", [](const TheoryMethod& t) { return t.network; }, "The load-bearing contacts.");
  cls.def(
      "to_dict", [](const TheoryMethod& t) { return to_python_as_written(t.json); },
      "The method's object under `theory` in `granmod theory --json`.");
  cls.def("__repr__", [](const TheoryMethod& t) {
    return fmt::format("<granmod.TheoryResult {} K {:.6g} G {:.6g}>", t.key, t.K, t.G);
  });

  m.def("theory", &run_theory, py::arg("packing").none(false), py::arg("methods"),
        py::arg("kt_over_kn") = 0.5, py::arg("kn") = 1.0, py::arg("bins") = 18,
        "Low level (see granmod.theory): methods as (kind, shells) pairs; returns "
        "([TheoryResult], info dict).");
}

}  // namespace granmod::python
