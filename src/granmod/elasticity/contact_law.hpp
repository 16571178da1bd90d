#pragma once
// The bonded linear contact, written once (DESIGN.md section 2; paper eqns. for Delta and the
// contact constitutive relation). Contact c between p and q, normal n (from p to q), tangent
// t = perp(n). With generalised displacements a = (u^p_x, u^p_y, w^p, u^q_x, u^q_y, w^q):
//   d   = u^q - u^p - (R^q w^q + R^p w^p) t,   d_n = B_n a,   d_t = B_t a,
//   B_n = (-n_x, -n_y, 0, n_x, n_y, 0),        B_t = (-t_x, -t_y, -R^p, t_x, t_y, -R^q),
//   f   = kn d_n n + kt d_t t  (force on p from q),  W_c = 1/2 (kn d_n^2 + kt d_t^2).
// The generalised force on a (force and moment on p, force and moment on q) is -K_c a with
// K_c = kn B_n^T B_n + kt B_t^T B_t. With a prestress f0 (normal force of the prepared state,
// tension positive, so f0 < 0 for overlap springs) the rotation of a loaded contact adds the
// geometric stiffness (f0/|l|) g^T g, g = (-t_x, -t_y, 0, t_x, t_y, 0) (docs/theory.md).
// Under an applied strain E, u^q - u^p = E l + v^q - v^p: the affine part of d is E l.
#include <array>
#include <cstddef>

#include "granmod/core/mat2.hpp"

namespace granmod::elasticity {

using Row6 = std::array<double, 6>;
using Block6 = std::array<std::array<double, 6>, 6>;

/// Geometry of one contact as the linear law needs it.
struct ContactGeometry {
  core::Vec2 n;     // unit normal from p to q
  core::Vec2 l;     // branch vector x^q - x^p (true length)
  double rp = 0.0;  // lever arm of p (its radius)
  double rq = 0.0;  // lever arm of q
  double length = 0.0;
  core::Vec2 t() const { return core::perp(n); }
};

/// Bonded linear springs, with an optional prestress f0 (normal force of the prepared state).
struct BondedLinearLaw {
  double kn = 1.0;
  double kt = 0.0;

  static Row6 normal_row(const ContactGeometry& g) {
    return {-g.n.x, -g.n.y, 0.0, g.n.x, g.n.y, 0.0};
  }
  static Row6 tangential_row(const ContactGeometry& g) {
    const core::Vec2 t = g.t();
    return {-t.x, -t.y, -g.rp, t.x, t.y, -g.rq};
  }
  /// Tangential relative translation of the centres (no rotation): the geometric-stiffness row.
  static Row6 geometric_row(const ContactGeometry& g) {
    const core::Vec2 t = g.t();
    return {-t.x, -t.y, 0.0, t.x, t.y, 0.0};
  }

  /// d_n and d_t of the relative displacement d = du - (R^q w^q + R^p w^p) t, where du is
  /// u^q - u^p (affine plus fluctuation) and wsum_r = R^q w^q + R^p w^p.
  static core::Vec2 relative(const ContactGeometry& g, core::Vec2 du, double wsum_r) {
    return {core::dot(du, g.n), core::dot(du, g.t()) - wsum_r};
  }

  /// Force on p from q for given d_n, d_t, plus the geometric increment (f0/|l|) (t.du) t.
  core::Vec2 force(const ContactGeometry& g, double dn, double dt, double f0 = 0.0,
                   double dut = 0.0) const {
    return (kn * dn) * g.n + (kt * dt + f0 / g.length * dut) * g.t();
  }

  /// 6x6 stiffness block K_c = kn Bn^T Bn + kt Bt^T Bt + (f0/|l|) g^T g.
  Block6 block(const ContactGeometry& g, double f0 = 0.0) const {
    const Row6 bn = normal_row(g), bt = tangential_row(g), bg = geometric_row(g);
    const double kg = f0 / g.length;
    Block6 k{};
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
        k[a][b] = kn * bn[a] * bn[b] + kt * bt[a] * bt[b] + kg * bg[a] * bg[b];
      }
    }
    return k;
  }

  /// Right-hand side of K v = rhs for the applied strain E: minus the generalised force the
  /// affine relative displacement E l produces, i.e. -(kn Bn^T (n.El) + kt Bt^T (t.El)
  /// + (f0/|l|) g^T (t.El)).
  Row6 strain_load(const ContactGeometry& g, const core::Mat2& strain, double f0 = 0.0) const {
    const core::Vec2 el = strain * g.l;
    const double en = core::dot(el, g.n), et = core::dot(el, g.t());
    const Row6 bn = normal_row(g), bt = tangential_row(g), bg = geometric_row(g);
    const double kg = f0 / g.length;
    Row6 r{};
    for (std::size_t i = 0; i < 6; ++i) {
      r[i] = -(kn * bn[i] * en + kt * bt[i] * et + kg * bg[i] * et);
    }
    return r;
  }
};

}  // namespace granmod::elasticity
