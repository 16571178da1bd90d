// Elastic moduli by the exact linear response (elasticity::compute_moduli) with the
// fluctuation analysis (analysis::fluctuation_coefficients, check_identities, histograms), and
// by quasi-static DEM (elasticity::dem_moduli). Each result carries its `moduli` object exactly
// as `granmod moduli --json` writes it (DESIGN.md section 3), plus the per-contact arrays.
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/analysis/distributions.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/core/error.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/moduli_json.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "interruption.hpp"
#include "responses.hpp"

namespace granmod::python {

namespace {

struct StaticModuli {
  static constexpr const char* python_name = "StaticModuli";
  elasticity::ModuliResult r;
  analysis::FluctuationCoefficients coefficients;
  io::Json json;  // the `moduli` object of the CLI
};

struct DemModuli {
  static constexpr const char* python_name = "DemModuli";
  elasticity::DemModuliResult r;
  io::Json json;
};

struct Options {
  double kt_over_kn, kn;
  bool prestress;
  std::string solver;
  double eps0, force_tolerance;
  std::size_t bins;
};

template <class Result>
analysis::ContactFluctuations fluctuations_of(const Result& r,
                                              const elasticity::LoadResponse& load) {
  return {r.network.theta, r.network.length, load.fluct_n, load.fluct_t_u, load.fluct_t_w};
}

void check(const Options& o) {
  if (!std::isfinite(o.kt_over_kn) || o.kt_over_kn < 0.0) {
    throw InputError("kt_over_kn must be a non-negative number");
  }
  if (!std::isfinite(o.kn) || !(o.kn > 0.0)) throw InputError("kn must be a positive number");
  if (!std::isfinite(o.eps0) || !(o.eps0 > 0.0)) throw InputError("eps0 must be positive");
  if (o.bins == 0) throw InputError("bins must be positive");
}

// The `moduli` object of `granmod moduli --json` (io::exact_moduli_json).
std::shared_ptr<StaticModuli> static_moduli(const io::PackingData& data, const Options& o) {
  check(o);
  elasticity::ModuliOptions mo;
  mo.kn = o.kn;
  mo.kt = o.kt_over_kn * o.kn;
  mo.prestress = o.prestress;
  mo.solver = elasticity::parse_solver_kind(o.solver);
  const packing::Packing& pk = checked(data);
  py::gil_scoped_release release;
  const packing::ContactNetwork net = packing::find_contacts(pk);
  auto out = std::make_shared<StaticModuli>();
  out->r = elasticity::compute_moduli(pk, net, mo);
  const elasticity::ModuliResult& r = out->r;
  out->coefficients = analysis::fluctuation_coefficients(fluctuations_of(r, r.isotropic),
                                                         fluctuations_of(r, r.shear), 1.0, o.bins);
  const analysis::IdentityCheck id =
      analysis::check_identities(out->coefficients.slope, fluctuations_of(r, r.isotropic),
                                 pk.cell.area(), r.kn, r.kt, r.K, r.G);
  const packing::GeometryStats stats = packing::geometry_stats(pk, net, r.mask, o.bins);
  out->json = io::exact_moduli_json(
      r, out->coefficients, id,
      analysis::fluctuation_histograms(fluctuations_of(r, r.isotropic),
                                       fluctuations_of(r, r.shear)),
      io::info_json(stats, packing::overlap_stress(stats.area, net, o.kn), o.kn), o.eps0,
      pk.particles.id);
  return out;
}

py::dict dem_progress_dict(const elasticity::DemModuliProgress& p) {
  py::dict d;
  d["path"] = p.path;
  d["path_index"] = p.path_index;
  d["paths"] = p.paths;
  d["steps"] = p.steps;
  d["residual"] = p.residual;
  d["tolerance"] = p.tolerance;
  return d;
}

// The `moduli` object of `granmod moduli --method dem --json` (io::dem_moduli_json). Runs
// without the GIL; Ctrl-C (a pending Python signal) and an exception in the progress callback
// stop the relaxation at its next check and are re-raised.
std::shared_ptr<DemModuli> dem_moduli(const io::PackingData& data, const Options& o,
                                      const std::string& relaxation, double damping,
                                      const std::optional<py::function>& progress) {
  check(o);
  if (relaxation != "fire" && relaxation != "damped") {
    throw InputError(fmt::format("relaxation '{}': expected fire or damped", relaxation));
  }
  elasticity::DemModuliOptions d;
  d.kn = o.kn;
  d.kt = o.kt_over_kn * o.kn;
  d.prestress = o.prestress;
  d.eps0 = o.eps0;
  d.force_tolerance = o.force_tolerance;
  d.relaxation =
      relaxation == "damped" ? elasticity::Relaxation::damped : elasticity::Relaxation::fire;
  d.damping = damping;
  d.voigt = true;
  Interruption interruption;
  d.stop = [&] { return interruption.stop(); };
  if (progress) {
    // At most 10 calls a second (each takes the GIL), but always the first and the converged
    // report of every relaxation.
    auto last_call = std::chrono::steady_clock::now();
    d.progress = [&](const elasticity::DemModuliProgress& pr) {
      const auto now = std::chrono::steady_clock::now();
      if (!pr.milestone() && now - last_call < std::chrono::milliseconds(100)) return;
      last_call = now;
      interruption.call(*progress, [&] { return dem_progress_dict(pr); });
    };
  }
  const packing::Packing& pk = checked(data);
  auto out = std::make_shared<DemModuli>();
  {
    py::gil_scoped_release release;
    try {
      out->r = elasticity::dem_moduli(pk, d);
    } catch (const ComputeError&) {
      if (!interruption.pending()) throw;  // else "stopped": raise the Python error below
    }
  }
  interruption.rethrow();
  py::gil_scoped_release release;
  const elasticity::DemModuliResult& r = out->r;
  const packing::ContactNetwork net = packing::find_contacts(pk);
  const packing::GeometryStats stats = packing::geometry_stats(pk, net, r.mask, o.bins);
  const analysis::FluctuationCoefficients f = analysis::fluctuation_coefficients(
      fluctuations_of(r, r.isotropic), fluctuations_of(r, r.shear), 1.0, o.bins);
  out->json = io::dem_moduli_json(
      r, d, f,
      analysis::fluctuation_histograms(fluctuations_of(r, r.isotropic),
                                       fluctuations_of(r, r.shear)),
      io::info_json(stats, packing::overlap_stress(stats.area, net, o.kn), o.kn));
  return out;
}

template <class Result>
void bind_common(py::class_<Result, std::shared_ptr<Result>>& cls) {
  cls.def_property_readonly(
      "K", [](const Result& s) { return s.r.K; },
      "Bulk modulus K = (C11 + C22 + C12 + C21)/4, from sigma11 + sigma22 = 2K (eps11 + eps22) "
      "(docs/theory.md section 3; tension positive).");
  cls.def_property_readonly(
      "G", [](const Result& s) { return s.r.G; },
      "Pure-shear modulus, the paper's G = (C11 + C22 - C12 - C21)/4, from sigma11 - sigma22 = "
      "2G (eps11 - eps22).");
  cls.def_property_readonly(
      "G_avg", [](const Result& s) { return s.json["G_avg"].template get<double>(); },
      "Orientation-averaged shear modulus (4 C33 + C11 + C22 - C12 - C21)/8.");
  cls.def_property_readonly(
      "voigt", [](const Result& s) { return voigt_array(s.r.voigt); },
      "Voigt stiffness C (3x3, components xx, yy, xy, engineering shear).");
  cls.def_property_readonly(
      "method", [](const Result& s) { return s.json["method"].template get<std::string>(); });
  cls.def_property_readonly(
      "fluctuations", [](const Result& s) { return to_python_as_written(s.json["fluctuations"]); },
      "Fluctuation coefficients of the field, as in the CLI's JSON (a dict).");
  cls.def_property_readonly(
      "info", [](const Result& s) { return to_python_as_written(s.json["info"]); },
      "Geometry statistics (the `info` object).");
  cls.def_property_readonly(
      "network", [](const Result& s) { return &s.r.network; },
      py::return_value_policy::reference_internal, "The load-bearing contacts.");
  cls.def_property_readonly(
      "isotropic", [](const Result& s) { return &s.r.isotropic; },
      py::return_value_policy::reference_internal, "Response to E = diag(1, 1).");
  cls.def_property_readonly(
      "shear", [](const Result& s) { return &s.r.shear; },
      py::return_value_policy::reference_internal, "Response to E = diag(1, -1).");
  cls.def_property_readonly(
      "load_bearing", [](py::object s) { return view(s.cast<Result&>().r.mask.load_bearing, s); },
      "Per particle: 1 if it carries load (uint8 view).");
  cls.def_property_readonly(
      "prestress_force", [](py::object s) { return view(s.cast<Result&>().r.prestress_force, s); },
      "f0 per load-bearing contact with prestress (empty without).");
  cls.def_property_readonly(
      "histograms", [](const Result& s) { return to_python_as_written(s.json["histograms"]); },
      "Distributions of the fluctuations over their affine parts.");
  cls.def(
      "to_dict", [](const Result& s) { return to_python_as_written(s.json); },
      "The `moduli` object of `granmod moduli --json` (a dict; null for non-finite numbers).");
  cls.def("__repr__", [](const Result& s) {
    return fmt::format("<granmod.{} K {:.6g} G {:.6g}>", Result::python_name, s.r.K, s.r.G);
  });
}

}  // namespace

void bind_moduli(py::module_& m) {
  py::class_<elasticity::LoadResponse> load(m, "LoadResponse", R"doc(
The response to one unit strain: the exact solution (StaticModuli), or a DEM measurement divided
by eps0 (DemModuli). Per load-bearing contact (the
order of the result's `network`): dn, dt, fluct_n, fluct_t_u, fluct_t_omega, fx, fy; per
particle (zero for rattlers): vx, vy, w. Read-only numpy views.
)doc");
  bind_contact_fields(load);
  using Load = elasticity::LoadResponse;
  load.def_property_readonly(
      "strain", [](const Load& l) { return mat2_array(l.strain); }, "The applied strain E.");
  load.def_property_readonly(
      "vx", [](py::object s) { return view(s.cast<Load&>().vx, s); },
      "Fluctuating translation v_x per particle.");
  load.def_property_readonly(
      "vy", [](py::object s) { return view(s.cast<Load&>().vy, s); },
      "Fluctuating translation v_y per particle.");
  load.def_property_readonly(
      "w", [](py::object s) { return view(s.cast<Load&>().w, s); }, "Rotation per particle.");
  load.def_readonly("residual_force", &Load::residual_force,
                    "Exact route: the largest net force of the solution over the mean contact "
                    "force (round-off). DEM: not measured here (0); see DemModuli.residual.");
  load.def_readonly("residual_moment", &Load::residual_moment,
                    "As residual_force, for the moments.");

  py::class_<StaticModuli, std::shared_ptr<StaticModuli>> st(m, "StaticModuli", R"doc(
Moduli by the exact linear response of the bonded contact network, with the fluctuation field:
`isotropic` (E = diag(1, 1)) and `shear` (E = diag(1, -1)) hold the per-contact responses on
`network`, the load-bearing contacts.
)doc");
  bind_common(st);
  st.def_property_readonly(
      "identities",
      [](const StaticModuli& s) { return to_python_as_written(s.json["identities"]); },
      "Checks K = (1 + beta_n) K^eps and the G identity (analysis::check_identities).");
  st.def_property_readonly("kn", [](const StaticModuli& s) { return s.r.kn; });
  st.def_property_readonly("kt", [](const StaticModuli& s) { return s.r.kt; });
  st.def_property_readonly("prestress", [](const StaticModuli& s) { return s.r.prestress; });
  st.def_property_readonly(
      "zero_modes", [](const StaticModuli& s) { return s.r.mechanisms.modes; },
      "Number of zero modes (mechanisms) of the load-bearing network: information, the moduli "
      "and forces are those of any solution, (v, w) the minimum-norm one (0: rigid).");
  st.def_property_readonly(
      "zero_mode_particles",
      [](const StaticModuli& s) {
        return s.json["zero_mode_particles"].template get<std::vector<std::int64_t>>();
      },
      "Ids of the particles the zero modes move (a list; empty for a rigid network).");

  py::class_<DemModuli, std::shared_ptr<DemModuli>> dm(m, "DemModuli", R"doc(
Moduli by quasi-static DEM: bonded contacts, affine strain eps0 on each loading path, FIRE
relaxation, K and G from the stress increments. The relaxed field of each path (per unit
strain) on the load-bearing contacts of the prepared packing, as for the exact route: it differs
from the exact field by O(eps0) and the FIRE residual.
)doc");
  bind_common(dm);
  dm.def_property_readonly("steps", [](const DemModuli& s) { return s.r.steps; });
  dm.def_property_readonly("residual", [](const DemModuli& s) { return s.r.residual; });
  dm.def_property_readonly("converged", [](const DemModuli& s) { return s.r.converged; });

  const auto opts = [](double kt_over_kn, double kn, bool prestress, std::string solver,
                       double eps0, double force_tolerance, std::size_t bins) {
    return Options{kt_over_kn, kn, prestress, std::move(solver), eps0, force_tolerance, bins};
  };
  m.def(
      "static_moduli",
      [opts](const PackingPtr& p, double kt_over_kn, double kn, bool prestress, std::string solver,
             double eps0, std::size_t bins) {
        return static_moduli(*p,
                             opts(kt_over_kn, kn, prestress, std::move(solver), eps0, 0.0, bins));
      },
      py::arg("packing").none(false), py::arg("kt_over_kn") = 0.5, py::arg("kn") = 1.0,
      py::arg("prestress") = false, py::arg("solver") = "cholmod", py::arg("eps0") = 1e-4,
      py::arg("bins") = 18, "Exact moduli (see granmod.moduli).");
  m.def(
      "dem_moduli",
      [opts](const PackingPtr& p, double kt_over_kn, double kn, bool prestress, double eps0,
             double force_tolerance, std::size_t bins, const std::string& relaxation,
             double damping, std::optional<py::function> progress) {
        return dem_moduli(*p,
                          opts(kt_over_kn, kn, prestress, "cholmod", eps0, force_tolerance, bins),
                          relaxation, damping, progress);
      },
      py::arg("packing").none(false), py::arg("kt_over_kn") = 0.5, py::arg("kn") = 1.0,
      py::arg("prestress") = false, py::arg("eps0") = 1e-4, py::arg("force_tolerance") = 1e-9,
      py::arg("bins") = 18, py::arg("relaxation") = "fire", py::arg("damping") = 0.05,
      py::arg("progress") = py::none(), "Quasi-static DEM moduli (see granmod.moduli).");
}

}  // namespace granmod::python
