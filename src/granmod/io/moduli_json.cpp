#include "granmod/io/moduli_json.hpp"

#include "granmod/elasticity/solver.hpp"
#include "granmod/io/results_json.hpp"

namespace granmod::io {

void add_zero_modes(Json& m, const elasticity::FloppyReport& modes,
                    const std::vector<std::int64_t>& ids) {
  m["zero_modes"] = modes.modes;
  Json moved = Json::array();
  for (std::size_t p : modes.particles) moved.push_back(ids.at(p));
  m["zero_mode_particles"] = std::move(moved);
}

Json exact_moduli_json(const elasticity::ModuliResult& r,
                       const analysis::FluctuationCoefficients& f,
                       const analysis::IdentityCheck& id, const analysis::FluctuationHistograms& h,
                       const Json& info, double eps0, const std::vector<std::int64_t>& ids) {
  Json m;
  m["K"] = r.K;
  m["G"] = r.G;
  m["G_avg"] = r.G_avg;
  m["voigt"] = voigt_json(r.voigt);
  m["kn"] = r.kn;
  m["kt"] = r.kt;
  m["method"] = "static";
  m["sign"] = "tension";
  m["prestress"] = r.prestress;
  if (r.prestress) m["prestress_imbalance"] = r.prestress_imbalance;
  m["fluctuations"] = fluctuations_json(f);
  m["info"] = info;
  m["anisotropy"] = r.anisotropy;
  m["voigt_asymmetry"] = r.voigt_asymmetry;
  m["identities"] = identities_json(id);
  m["histograms"] = histograms_json(h);
  add_zero_modes(m, r.mechanisms, ids);
  m["residuals"] = {{"linear_system", r.solve_residual},
                    {"force", r.residual_force},
                    {"moment", r.residual_moment}};
  m["solver"] = {{"name", elasticity::solver_name(r.solver)},
                 {"unknowns", r.dofs},
                 {"nonzeros_lower", r.nonzeros},
                 {"pivot_ratio", r.pivot_ratio}};
  m["timings_s"] = {{"assemble", r.timings.assemble_s},
                    {"analyse", r.timings.analyse_s},
                    {"factorise", r.timings.factorise_s},
                    {"solve", r.timings.solve_s},
                    {"mechanisms", r.timings.mechanisms_s},
                    {"post", r.timings.post_s},
                    {"total", r.timings.total()}};
  m["eps0"] = eps0;
  return m;
}

Json dem_moduli_json(const elasticity::DemModuliResult& r, const elasticity::DemModuliOptions& d,
                     const analysis::FluctuationCoefficients& f,
                     const analysis::FluctuationHistograms& h, const Json& info) {
  Json m;
  m["K"] = r.K;
  m["G"] = r.G;
  m["G_avg"] = elasticity::shear_modulus_avg(r.voigt);
  m["voigt"] = voigt_json(r.voigt);
  m["kn"] = d.kn;
  m["kt"] = d.kt;
  m["method"] = "dem";
  m["sign"] = "tension";
  m["prestress"] = d.prestress;
  if (d.prestress) m["prestress_imbalance"] = r.prestress_imbalance;
  m["fluctuations"] = fluctuations_json(f);  // of the relaxed DEM field
  m["histograms"] = histograms_json(h);
  m["info"] = info;
  m["anisotropy"] = elasticity::anisotropy(r.voigt);
  m["eps0"] = d.eps0;
  const bool damped = d.relaxation == elasticity::Relaxation::damped;
  m["relaxation"] = damped ? "damped" : "fire";
  Json relaxation = {
      {"steps", r.steps}, {"residual", r.residual}, {"tolerance", d.force_tolerance}};
  if (damped) relaxation["damping"] = d.damping;
  m[damped ? "damped" : "fire"] = std::move(relaxation);
  m["timings_s"] = {{"total", r.seconds}};
  return m;
}

}  // namespace granmod::io
