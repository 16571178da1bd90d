#include "granmod/io/results_json.hpp"

namespace granmod::io {

Json voigt_json(const elasticity::Voigt& c) {
  Json rows = Json::array();
  for (const auto& row : c) rows.push_back(Json::array({row[0], row[1], row[2]}));
  return rows;
}

namespace {

Json coefficients_json(const analysis::Coefficients& c) {
  return Json{{"beta_n", c.beta_n},
              {"alpha_n", c.alpha_n},
              {"alpha_t", c.alpha_t},
              {"alpha_t_u", c.alpha_t_u},
              {"alpha_t_omega", c.alpha_t_omega}};
}

}  // namespace

Json fluctuations_json(const analysis::FluctuationCoefficients& f) {
  Json out = coefficients_json(f.slope);
  out["group_average"] = coefficients_json(f.group);
  out["group_average"]["bins"] = f.bins;
  return out;
}

namespace {

Json histogram_json(const analysis::Histogram& h) {
  return Json{{"edges", h.edges},
              {"density", h.density},
              {"counted", h.counted},
              {"outside", h.outside},
              {"mean", h.mean}};
}

}  // namespace

Json histograms_json(const analysis::FluctuationHistograms& h) {
  return Json{{"isotropic_n", histogram_json(h.isotropic_n)},
              {"shear_n", histogram_json(h.shear_n)},
              {"shear_t", histogram_json(h.shear_t)}};
}

Json identities_json(const analysis::IdentityCheck& check) {
  return Json{{"K_uniform", check.K_uniform},
              {"G_uniform", check.G_uniform},
              {"G_uniform_isotropic", check.G_uniform_isotropic},
              {"K_from_beta", check.K_from_beta},
              {"G_from_alpha", check.G_from_alpha},
              {"G_from_alpha_anisotropic", check.G_from_alpha_anisotropic},
              {"residual_K", check.residual_K},
              {"residual_G", check.residual_G},
              {"residual_G_anisotropic", check.residual_G_anisotropic}};
}

}  // namespace granmod::io
