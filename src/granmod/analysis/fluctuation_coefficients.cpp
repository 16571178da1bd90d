#include "granmod/analysis/fluctuation_coefficients.hpp"

#include <cmath>
#include <vector>

#include "granmod/core/error.hpp"

namespace granmod::analysis {

namespace {

void check(const ContactFluctuations& f, const char* what) {
  const std::size_t n = f.theta.size();
  if (f.length.size() != n || f.fluct_n.size() != n || f.fluct_t_u.size() != n ||
      f.fluct_t_w.size() != n || (!f.weight.empty() && f.weight.size() != n)) {
    throw InputError(std::string("fluctuation coefficients: the ") + what +
                     " arrays differ in length");
  }
}

double weight_of(const ContactFluctuations& f, std::size_t c) {
  return f.weight.empty() ? 1.0 : f.weight[c];
}

// Least-squares slope through the origin: sum w y x / sum w x^2.
struct Slope {
  double sxy = 0.0, sxx = 0.0;
  void add(double w, double x, double y) {
    sxy += w * x * y;
    sxx += w * x * x;
  }
  double value() const { return sxx > 0.0 ? sxy / sxx : 0.0; }
};

double mean_length(const ContactFluctuations& f) {
  double s = 0.0, w = 0.0;
  for (std::size_t c = 0; c < f.theta.size(); ++c) {
    s += weight_of(f, c) * f.length[c];
    w += weight_of(f, c);
  }
  return w > 0.0 ? s / w : 0.0;
}

}  // namespace

FluctuationCoefficients fluctuation_coefficients(const ContactFluctuations& iso,
                                                 const ContactFluctuations& sh, double eps0,
                                                 std::size_t bins) {
  check(iso, "isotropic");
  check(sh, "shear");
  if (!(eps0 != 0.0) || !std::isfinite(eps0)) {
    throw InputError("fluctuation coefficients: eps0 must be finite and non-zero");
  }
  FluctuationCoefficients out;
  out.bins = bins;

  Slope beta;
  for (std::size_t c = 0; c < iso.theta.size(); ++c) {
    beta.add(weight_of(iso, c), eps0 * iso.length[c], iso.fluct_n[c]);
  }
  Slope an, at, atu, atw;
  const std::size_t ns = sh.theta.size();
  std::vector<double> fluct_t(ns);
  for (std::size_t c = 0; c < ns; ++c) {
    const double w = weight_of(sh, c);
    const double dn = eps0 * sh.length[c] * std::cos(2.0 * sh.theta[c]);
    const double dt = -eps0 * sh.length[c] * std::sin(2.0 * sh.theta[c]);
    fluct_t[c] = sh.fluct_t_u[c] + sh.fluct_t_w[c];
    an.add(w, dn, sh.fluct_n[c]);
    at.add(w, dt, fluct_t[c]);
    atu.add(w, dt, sh.fluct_t_u[c]);
    atw.add(w, dt, sh.fluct_t_w[c]);
  }
  out.slope = {beta.value(), an.value(), at.value(), atu.value(), atw.value()};

  // Group averages, fitted against the paper's affine profiles at the bin centres.
  const GroupAverage gi = group_average(iso.theta, iso.fluct_n, bins, iso.weight);
  const double li = mean_length(iso), ls = mean_length(sh);
  std::vector<double> xi(bins, eps0 * li), xn(bins), xt(bins);
  const GroupAverage gn = group_average(sh.theta, sh.fluct_n, bins, sh.weight);
  for (std::size_t b = 0; b < bins; ++b) {
    xn[b] = eps0 * ls * std::cos(2.0 * gn.centre[b]);
    xt[b] = -eps0 * ls * std::sin(2.0 * gn.centre[b]);
  }
  out.group.beta_n = bin_slope(gi, xi);
  out.group.alpha_n = bin_slope(gn, xn);
  out.group.alpha_t = bin_slope(group_average(sh.theta, fluct_t, bins, sh.weight), xt);
  out.group.alpha_t_u = bin_slope(group_average(sh.theta, sh.fluct_t_u, bins, sh.weight), xt);
  out.group.alpha_t_omega = bin_slope(group_average(sh.theta, sh.fluct_t_w, bins, sh.weight), xt);
  return out;
}

IdentityCheck check_identities(const Coefficients& slope, const ContactFluctuations& contacts,
                               double area, double kn, double kt, double K, double G) {
  if (!(area > 0.0)) throw InputError("identity check: the area must be positive");
  double sl2 = 0.0, sc = 0.0, ss = 0.0;
  for (std::size_t c = 0; c < contacts.theta.size(); ++c) {
    const double w = weight_of(contacts, c);
    const double l2 = contacts.length[c] * contacts.length[c];
    const double c2 = std::cos(2.0 * contacts.theta[c]), s2 = std::sin(2.0 * contacts.theta[c]);
    sl2 += w * l2;
    sc += w * l2 * c2 * c2;
    ss += w * l2 * s2 * s2;
  }
  IdentityCheck r;
  // n_S Gamma mean(l^2) = 2 sum l^2 / S.
  r.K_uniform = kn * sl2 / (4.0 * area);
  r.G_uniform = (kn * sc + kt * ss) / (4.0 * area);
  r.G_uniform_isotropic = sl2 / (8.0 * area) * (kn + kt);
  r.K_from_beta = (1.0 + slope.beta_n) * r.K_uniform;
  r.G_from_alpha = sl2 / (8.0 * area) * (kn * (1.0 + slope.alpha_n) + kt * (1.0 + slope.alpha_t));
  r.G_from_alpha_anisotropic =
      (kn * (1.0 + slope.alpha_n) * sc + kt * (1.0 + slope.alpha_t) * ss) / (4.0 * area);
  auto rel = [](double a, double b) {
    return b != 0.0 ? std::abs(a - b) / std::abs(b) : std::abs(a);
  };
  r.residual_K = rel(r.K_from_beta, K);
  r.residual_G = rel(r.G_from_alpha, G);
  r.residual_G_anisotropic = rel(r.G_from_alpha_anisotropic, G);
  return r;
}

}  // namespace granmod::analysis
