#pragma once
// The DEM contact law, written once (DESIGN.md sections 2 and 5): a linear spring-dashpot in the
// normal direction, an incremental tangential spring with a Coulomb limit, and a bonded mode.
//
// Conventions (DESIGN.md section 2): n points from p to q, t = (-n_y, n_x); the relative
// velocity of q's contact point with respect to p's is v = v^q - v^p - (R^q w^q + R^p w^p) t
// (plus the affine flow L l in a deforming cell), v_n = v.n, v_t = v.t. The force on p is
// f = f_n n + f_t t with
//   f_n = -kn (delta - delta_0) + m_eff gamma_n v_n,   f_t = kt s + m_eff gamma_t v_t,
// where delta = R^p + R^q - |l| is the overlap, delta_0 the bond's rest overlap (0 unbonded) and
// s the tangential spring. In 2D the tangential plane of a contact is the line along t, so the
// spring is one scalar in the contact frame: keeping it as the coefficient of t *is* the rotation
// of the history with the contact (LAMMPS's projection step is exact here). The spring grows by
// s += v_t dt each step (the increment is the tangential relative displacement). Unbonded, the
// contact is lost when delta <= 0 (the spring is reset), and |f_t| <= mu max(-f_n, 0): when the
// trial force exceeds it the contact slides, f_t is set to the limit and the spring to the value
// that gives it, s = (f_t - m_eff gamma_t v_t) / kt (as LAMMPS gran/hooke/history). mu = 0 is
// frictionless: no tangential force at all. Bonded: no loss, no sliding, tension allowed, so
// f = kn d_n n + kt d_t t of DESIGN.md section 2 (plus damping).
//
// Damping: gamma_n, gamma_t are per unit effective mass (1/time), m_eff = m^p m^q / (m^p + m^q),
// the LAMMPS gran/hooke convention. A damping ratio zeta or restitution e is converted exactly for
// a pair of effective mass m_ref (see damping_from_ratio / damping_from_restitution).
#include <cmath>
#include <numbers>

namespace granmod::dem {

struct ContactLaw {
  double kn = 1.0;       // normal stiffness (force / length)
  double kt = 0.0;       // tangential stiffness
  double mu = 0.0;       // Coulomb friction coefficient (0: frictionless)
  double gamma_n = 0.0;  // normal damping per unit effective mass (1/time)
  double gamma_t = 0.0;  // tangential damping per unit effective mass (1/time)
  bool bonded = false;   // fixed contacts: no loss, no sliding, tension allowed

  bool frictional() const { return bonded ? kt > 0.0 : (mu > 0.0 && kt > 0.0); }
};

/// What one contact sees at one step.
struct PairInput {
  double overlap = 0.0;       // delta = R^p + R^q - |l|
  double rest_overlap = 0.0;  // delta_0 (bonded mode)
  double vn = 0.0;            // normal relative velocity (negative when approaching)
  double vt = 0.0;            // tangential relative velocity
  double spring = 0.0;        // tangential spring s before this step
  double meff = 0.0;          // effective mass
  double dt = 0.0;            // time since the last evaluation (spring increment vt dt)
};

struct PairOutput {
  double fn = 0.0;      // normal force on p along n (negative: repulsive)
  double ft = 0.0;      // tangential force on p along t; torque on p is R^p ft, on q R^q ft
  double spring = 0.0;  // updated tangential spring
  bool sliding = false;
};

/// Evaluates the law for one contact in touch (overlap > 0, or any overlap when bonded), for a
/// law known to be frictional or not and bonded or not (law.frictional(), law.bonded).
/// Branch-free (the Coulomb limit is a select), so a loop over contacts vectorises.
template <bool Frictional, bool Bonded>
inline PairOutput evaluate_as(const ContactLaw& law, const PairInput& in) {
  PairOutput out;
  out.fn = -law.kn * (in.overlap - in.rest_overlap) + in.meff * law.gamma_n * in.vn;
  if constexpr (Frictional) {
    double s = in.spring + in.vt * in.dt;
    const double damp_t = in.meff * law.gamma_t * in.vt;
    double ft = law.kt * s + damp_t;
    if constexpr (!Bonded) {
      const double limit = out.fn < 0.0 ? -law.mu * out.fn : 0.0;  // mu max(-fn, 0)
      const double capped = std::copysign(limit, ft);
      out.sliding = std::fabs(ft) > limit;
      s = out.sliding ? (capped - damp_t) / law.kt : s;
      ft = out.sliding ? capped : ft;
    }
    out.ft = ft;
    out.spring = s;
  }
  return out;
}

/// The same for any law.
inline PairOutput evaluate(const ContactLaw& law, const PairInput& in) {
  if (!law.frictional()) return evaluate_as<false, false>(law, in);
  return law.bonded ? evaluate_as<true, true>(law, in) : evaluate_as<true, false>(law, in);
}

/// gamma for damping ratio zeta of a pair of effective mass m_ref and stiffness k:
/// c = 2 zeta sqrt(k m_ref), gamma = c / m_ref.
inline double damping_from_ratio(double zeta, double k, double m_ref) {
  return 2.0 * zeta * std::sqrt(k / m_ref);
}

/// Damping ratio giving normal restitution e for the linear spring-dashpot (contact ends when
/// delta returns to 0): e = exp(-pi zeta / sqrt(1 - zeta^2)).
inline double ratio_from_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

inline double damping_from_restitution(double e, double k, double m_ref) {
  return damping_from_ratio(ratio_from_restitution(e), k, m_ref);
}

/// Effective mass of two disks of the given radii and area density (m = rho pi R^2).
inline double effective_mass(double r1, double r2, double rho = 1.0) {
  const double m1 = rho * std::numbers::pi * r1 * r1, m2 = rho * std::numbers::pi * r2 * r2;
  return m1 * m2 / (m1 + m2);
}

}  // namespace granmod::dem
