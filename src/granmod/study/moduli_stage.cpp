#include "granmod/study/moduli_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/theory/predictions.hpp"

namespace granmod::study {

std::vector<std::string> moduli_header() {
  return {"gamma_target",
          "seed",
          "kt_over_kn",
          "method",
          "K",
          "G",
          "G_avg",
          "C11",
          "C22",
          "C12",
          "C33",
          "beta_n",
          "alpha_n",
          "alpha_t",
          "alpha_t_u",
          "alpha_t_omega",
          "beta_n_bins",
          "alpha_n_bins",
          "alpha_t_bins",
          "alpha_t_u_bins",
          "alpha_t_omega_bins"};
}

std::vector<std::string> group_average_header() {
  return {"gamma_target", "seed", "kt_over_kn", "method", "load", "bin",      "theta_center",
          "count",        "dn",   "dt",         "dt_u",   "dt_w", "affine_n", "affine_t"};
}

namespace {

/// Per-contact fluctuations of one response (exact or predicted: same member names).
template <class Response>
analysis::ContactFluctuations fluctuations(const packing::ContactNetwork& net, const Response& r) {
  return {net.theta, net.length, r.fluct_n, r.fluct_t_u, r.fluct_t_w, {}};
}

struct Key {
  double gamma;
  std::int64_t seed;
  double kt;
};

/// A moduli.csv row; without coefficients (`f` null) their cells are empty ("not computed"),
/// except for the uniform-strain formulas, whose coefficients are zero by definition.
std::vector<Cell> moduli_row(const Key& k, const std::string& method, double K, double G,
                             std::optional<elasticity::Voigt> c,
                             const analysis::FluctuationCoefficients* f, bool zero_coefficients) {
  std::vector<Cell> row{k.gamma, k.seed, k.kt, method, K, G};
  if (c) {
    row.insert(row.end(), {elasticity::shear_modulus_avg(*c), (*c)[0][0], (*c)[1][1],
                           0.5 * ((*c)[0][1] + (*c)[1][0]), (*c)[2][2]});
  } else {
    row.insert(row.end(), 5, std::monostate{});
  }
  if (f == nullptr && !zero_coefficients) {
    row.insert(row.end(), 10, std::monostate{});
    return row;
  }
  const analysis::Coefficients zero;
  const analysis::Coefficients& s = f ? f->slope : zero;
  const analysis::Coefficients& g = f ? f->group : zero;
  row.insert(row.end(), {s.beta_n, s.alpha_n, s.alpha_t, s.alpha_t_u, s.alpha_t_omega, g.beta_n,
                         g.alpha_n, g.alpha_t, g.alpha_t_u, g.alpha_t_omega});
  return row;
}

/// Group-average rows of one method (both loads), normalised by mean(|l|) (unit loads: a = 1,
/// so the affine parts are +1, +cos 2theta and -sin 2theta as in the paper).
void group_rows(std::vector<std::vector<Cell>>& out, const Key& k, const std::string& method,
                const packing::ContactNetwork& net, const analysis::ContactFluctuations& iso,
                const analysis::ContactFluctuations& shear, std::size_t bins) {
  double mean_l = 0.0;
  for (double l : net.length) mean_l += l;
  mean_l /= static_cast<double>(net.size());
  std::vector<double> fluct_t(net.size()), aff_n_iso(net.size()), aff_n(net.size()),
      aff_t(net.size()), zero(net.size(), 0.0);
  for (const auto& [load, data] : {std::pair{"isotropic", &iso}, std::pair{"shear", &shear}}) {
    const bool is_shear = std::string(load) == "shear";
    for (std::size_t c = 0; c < net.size(); ++c) {
      fluct_t[c] = data->fluct_t_u[c] + data->fluct_t_w[c];
      aff_n[c] = net.length[c] * (is_shear ? std::cos(2.0 * net.theta[c]) : 1.0);
      aff_t[c] = is_shear ? -net.length[c] * std::sin(2.0 * net.theta[c]) : 0.0;
    }
    const auto dn = analysis::group_average(net.theta, data->fluct_n, bins);
    const auto dt = analysis::group_average(net.theta, fluct_t, bins);
    const auto du = analysis::group_average(net.theta, data->fluct_t_u, bins);
    const auto dw = analysis::group_average(net.theta, data->fluct_t_w, bins);
    const auto an = analysis::group_average(net.theta, aff_n, bins);
    const auto at = analysis::group_average(net.theta, aff_t, bins);
    for (std::size_t b = 0; b < bins; ++b) {
      std::vector<Cell> row{k.gamma,
                            k.seed,
                            k.kt,
                            method,
                            std::string(load),
                            static_cast<std::int64_t>(b),
                            dn.centre[b],
                            static_cast<std::int64_t>(dn.weight[b])};
      if (dn.weight[b] > 0) {
        row.insert(row.end(), {dn.mean[b] / mean_l, dt.mean[b] / mean_l, du.mean[b] / mean_l,
                               dw.mean[b] / mean_l, an.mean[b] / mean_l, at.mean[b] / mean_l});
      } else {
        row.insert(row.end(), 6, std::monostate{});
      }
      out.push_back(std::move(row));
    }
  }
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ModuliRows moduli_rows(const StudyConfig& config, const PreparedPacking& prepared,
                       double kt_over_kn, elasticity::ModuliWorkspace* workspace,
                       const std::function<bool()>& stop) {
  const packing::Packing& p = prepared.packing;
  const Key key{prepared.gamma_target, static_cast<std::int64_t>(prepared.seed), kt_over_kn};
  const double kt = kt_over_kn;  // kn = 1
  const std::size_t bins = config.moduli.bins;
  ModuliRows out;

  const auto t0 = std::chrono::steady_clock::now();
  const packing::ContactNetwork contacts = packing::find_contacts(p);
  elasticity::ModuliOptions opt;
  opt.kn = 1.0;
  opt.kt = kt;
  out.exact = elasticity::compute_moduli(p, contacts, opt, workspace);
  const elasticity::ModuliResult& ex = out.exact;
  const packing::ContactNetwork& net = ex.network;
  {
    const auto iso = fluctuations(net, ex.isotropic), shear = fluctuations(net, ex.shear);
    const auto f = analysis::fluctuation_coefficients(iso, shear, 1.0, bins);
    out.moduli.push_back(moduli_row(key, "exact", ex.K, ex.G, ex.voigt, &f, false));
    group_rows(out.group_averages, key, "exact", net, iso, shear, bins);
  }
  out.seconds_exact = since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const theory::TheoryInput in{p, net, 1.0, kt};
  const auto stats = packing::geometry_stats(p, contacts, ex.mask, bins);
  const auto iso_formula = theory::isotropic_uniform_strain(stats, 1.0, kt);
  out.moduli.push_back(moduli_row(key, "uniform_isotropic", iso_formula.K, iso_formula.G,
                                  std::nullopt, nullptr, true));
  std::vector<theory::TheoryResult> results;
  results.push_back(theory::uniform_strain(in));
  results.push_back(theory::particle_fluctuation(in, 0));
  results.push_back(theory::pair_fluctuation(in, 0));
  for (int m : config.theory.shells) results.push_back(theory::particle_fluctuation(in, m));
  for (int m : config.theory.pair_shells) results.push_back(theory::pair_fluctuation(in, m));
  for (const theory::TheoryResult& r : results) {
    const auto iso = fluctuations(net, r.isotropic), shear = fluctuations(net, r.shear);
    const auto f = analysis::fluctuation_coefficients(iso, shear, 1.0, bins);
    out.moduli.push_back(moduli_row(key, r.method, r.K, r.G, r.voigt, &f, false));
    if (r.method == "1pf" || r.method == "pf") {
      group_rows(out.group_averages, key, r.method, net, iso, shear, bins);
    }
  }
  out.seconds_theory = since(t1);

  // Validation by quasi-static DEM (bonded contacts, eps0, FIRE), as the paper measures; the
  // DEM route gives the moduli only, so its coefficient cells stay empty.
  const auto& dem_kts = config.moduli.dem_kt_over_kn;
  if (std::find(dem_kts.begin(), dem_kts.end(), kt_over_kn) != dem_kts.end()) {
    const auto t2 = std::chrono::steady_clock::now();
    elasticity::DemModuliOptions dopt;
    dopt.kn = 1.0;
    dopt.kt = kt;
    dopt.eps0 = config.moduli.eps0;
    dopt.voigt = true;
    dopt.force_tolerance = config.moduli.dem_force_tolerance;
    if (stop) {
      dopt.stop = [&] {
        out.stopped = stop();
        return out.stopped;
      };
    }
    try {
      const elasticity::DemModuliResult d = elasticity::dem_moduli(p, dopt);
      out.moduli.push_back(moduli_row(key, "dem", d.K, d.G, d.voigt, nullptr, false));
    } catch (const ComputeError& e) {  // a failed validation is reported, not fatal
      if (!out.stopped) {
        out.warnings.push_back(fmt::format("DEM validation of {} at kt/kn = {} failed: {}",
                                           prepared.tag, kt_over_kn, e.what()));
      }
    }
    out.seconds_dem = since(t2);
  }
  return out;
}

}  // namespace granmod::study
