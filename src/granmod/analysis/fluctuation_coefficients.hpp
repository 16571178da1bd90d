#pragma once
// Fluctuation coefficients (DESIGN.md section 2; the paper's beta_n, alpha_n, alpha_t,
// alpha_t^u, alpha_t^omega). Inputs are per-contact arrays, so any solution (exact, DEM, every
// theory) is analysed the same way.
//
// Affine parts: the isotropic load E = eps0 I gives Delta_n^eps = eps0 |l|; the shear load
// E = eps0 diag(1, -1) gives Delta_n^eps = eps0 |l| cos 2theta, Delta_t^eps = -eps0 |l| sin 2theta.
// These are the paper's expressions; the coefficients are ratios of fluctuation to affine part
// under the same load, so they are the same whether the load is taken as a tension (granmod's
// convention) or as the paper's compression with eps0 > 0.
//
// Per-contact slopes (least squares through the origin over all contacts, weights w):
//   beta_n = sum w d~_n Delta_n^eps / sum w (Delta_n^eps)^2 (isotropic load), alpha_n likewise
//   under shear, alpha_t, alpha_t^u, alpha_t^w with d~_t, d~_t^u, d~_t^w against Delta_t^eps.
// Since sigma11 + sigma22 = (kn/S) sum d_n |l|, K = (1 + beta_n) K^eps holds to round-off.
// Group-average version (the paper's): bin averages of the fluctuations fitted against
// eps0 lbar (isotropic) and eps0 lbar cos 2theta_b, -eps0 lbar sin 2theta_b (shear) at the
// bin centres, lbar the mean branch length.
#include <cstddef>
#include <span>

#include "granmod/analysis/group_average.hpp"

namespace granmod::analysis {

/// Per-contact data of one solution under one load of magnitude eps0.
struct ContactFluctuations {
  std::span<const double> theta;        // contact orientation
  std::span<const double> length;       // |l|
  std::span<const double> fluct_n;      // d~_n
  std::span<const double> fluct_t_u;    // (v^q - v^p).t
  std::span<const double> fluct_t_w;    // -(R^q w^q + R^p w^p)
  std::span<const double> weight = {};  // empty: 1 per contact (1PF: 1/2 per view)
};

struct Coefficients {
  double beta_n = 0.0, alpha_n = 0.0, alpha_t = 0.0, alpha_t_u = 0.0, alpha_t_omega = 0.0;
};

struct FluctuationCoefficients {
  Coefficients slope;  // per-contact least-squares slopes
  Coefficients group;  // group-average fits
  std::size_t bins = 18;
};

/// `isotropic` under E = eps0 I, `shear` under E = eps0 diag(1, -1) (both may be the same
/// contacts). Throws InputError on mismatched arrays or eps0 == 0.
FluctuationCoefficients fluctuation_coefficients(const ContactFluctuations& isotropic,
                                                 const ContactFluctuations& shear, double eps0,
                                                 std::size_t bins = 18);

/// Checks of the identities K = (1 + beta_n) K^eps and
/// G/kn = (n_S Gamma / 16) mean(l^2) [(1 + alpha_n) + (1 + alpha_t) kt/kn], with the uniform
/// strain moduli from the same per-contact sums.
struct IdentityCheck {
  double K_uniform = 0.0;                 // kn sum w l^2 / (4 S)
  double G_uniform = 0.0;                 // sum w l^2 (kn cos^2 2theta + kt sin^2 2theta) / (4 S)
  double G_uniform_isotropic = 0.0;       // the paper's (n_S Gamma/16) mean(l^2) (kn + kt)
  double K_from_beta = 0.0;               // (1 + beta_n) K_uniform
  double G_from_alpha = 0.0;              // the paper's isotropic alpha form
  double G_from_alpha_anisotropic = 0.0;  // with sum l^2 cos^2 2theta and sum l^2 sin^2 2theta
  double residual_K = 0.0;                // |K - K_from_beta| / |K|
  double residual_G = 0.0;  // |G - G_from_alpha| / |G| (the sample's anisotropy shows here)
  double residual_G_anisotropic = 0.0;  // round-off for the per-contact slopes
};

/// `contacts` supplies theta, length and weight (the fluctuation arrays are not used).
IdentityCheck check_identities(const Coefficients& slope, const ContactFluctuations& contacts,
                               double area, double kn, double kt, double K, double G);

}  // namespace granmod::analysis
