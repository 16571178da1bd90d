#pragma once
// Geometry statistics of a packing (DESIGN.md section 2 "Coordination" and section 3 `info`).
#include <cstddef>
#include <vector>

#include "granmod/packing/rattlers.hpp"

namespace granmod::packing {

struct GeometryStats {
  std::size_t particles = 0;
  std::size_t contacts = 0;  // every pair with positive overlap
  std::size_t rattlers = 0;  // removed by the rattler rule
  std::size_t load_bearing_particles = 0;
  std::size_t load_bearing_contacts = 0;
  double coordination_all = 0;           // Gamma_all = 2 Nc / N
  double coordination_load_bearing = 0;  // Gamma_lb = 2 Nc_lb / N_lb
  double area = 0;
  double area_fraction = 0;
  double number_density_load_bearing = 0;      // n_S = N_lb / S
  double mean_diameter = 0;                    // over all particles
  double branch_mean_over_diameter = 0;        // mean |l| / mean d, load-bearing contacts
  double branch_sq_mean_over_diameter_sq = 0;  // mean |l|^2 / (mean d)^2
  core::Mat2 fabric;                           // mean n (x) n over load-bearing contacts
  double fabric_anisotropy = 0;                // difference of the fabric's eigenvalues
  std::vector<double> orientation_density;     // E(theta) on equal bins of [0, pi), integral 1
};

/// Stats of `packing` with contacts `net` and rattler mask `mask`, orientation density in
/// `bins` bins.
GeometryStats geometry_stats(const Packing& packing, const ContactNetwork& net,
                             const RattlerMask& mask, std::size_t bins = 18);

/// Contact-orientation density E(theta): a histogram of folded orientations over `bins` equal
/// bins of [0, pi), normalised so that sum E dtheta = 1.
std::vector<double> orientation_density(const std::vector<double>& theta, std::size_t bins);

}  // namespace granmod::packing
