#pragma once
// The Love-Weber stress sum, written once for every layer (DESIGN.md section 2):
// sigma = (1/S) sum_c f^c (x) l^c, with f^c the force on p from q and l^c = x^q - x^p.
// Tension positive. The raw sum can have a small antisymmetric part; callers report sym(sigma)
// and the relative size of the antisymmetric part.
#include <span>
#include <vector>

#include "granmod/packing/contact_network.hpp"

namespace granmod::packing {

struct StressSum {
  core::Mat2 raw;        // (1/S) sum f (x) l
  core::Mat2 sigma;      // symmetric part, tension positive
  double asymmetry = 0;  // |sigma_xy - sigma_yx| / 2 over the Frobenius norm of sigma
  /// Pressure, compression positive: -tr(sigma)/2 (as LAMMPS reports it).
  double pressure() const { return -0.5 * sigma.trace(); }
};

StressSum love_weber_stress(double area, const ContactNetwork& net, std::span<const double> fx,
                            std::span<const double> fy);

/// Stress of linear repulsive normal springs, f = -kn overlap n on p (e.g. for `granmod info`).
StressSum overlap_stress(double area, const ContactNetwork& net, double kn);

/// The net force of those springs on each particle (-kn overlap n on p, +kn overlap n on q).
std::vector<core::Vec2> overlap_net_forces(const ContactNetwork& net, double kn);

/// Equilibrium of those springs: the largest net force on a particle of `net` over the mean
/// contact force (kn cancels). 0 for a frictionless equilibrium; far from 0 for a packing
/// prepared with friction, whose tangential forces a packing file does not keep.
double overlap_force_imbalance(const ContactNetwork& net);

}  // namespace granmod::packing
