#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/lattice.hpp"
#include "granmod/packing/stress.hpp"

using namespace granmod;
using namespace granmod::packing;

TEST(GeometryStats, TriangularLattice) {
  const auto p = triangular_lattice(12, 10, 1.0, 1e-3);
  const auto net = find_contacts(p);
  const auto mask = remove_rattlers(net);
  const auto s = geometry_stats(p, net, mask, 4);
  EXPECT_EQ(s.contacts, 3u * 120u);
  EXPECT_DOUBLE_EQ(s.coordination_all, 6.0);
  EXPECT_DOUBLE_EQ(s.coordination_load_bearing, 6.0);
  EXPECT_EQ(s.rattlers, 0u);
  EXPECT_NEAR(s.branch_mean_over_diameter, 1.0 - 1e-3, 1e-12);
  EXPECT_NEAR(s.branch_sq_mean_over_diameter_sq, (1.0 - 1e-3) * (1.0 - 1e-3), 1e-12);
  EXPECT_NEAR(s.fabric.xx, 0.5, 1e-12);  // isotropic fabric
  EXPECT_NEAR(s.fabric.yy, 0.5, 1e-12);
  EXPECT_NEAR(s.fabric.xy, 0.0, 1e-12);
  EXPECT_NEAR(s.fabric_anisotropy, 0.0, 1e-12);
  // Orientations 0, 60, 120 degrees in bins of 45 degrees: one third in each of the first 3.
  const double w = std::numbers::pi / 4.0;
  EXPECT_NEAR(s.orientation_density[0] * w, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.orientation_density[1] * w, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.orientation_density[2] * w, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.orientation_density[3], 0.0, 1e-12);
  const double phi = 120 * std::numbers::pi * 0.25 / p.cell.area();
  EXPECT_NEAR(s.area_fraction, phi, 1e-12);
  EXPECT_NEAR(s.number_density_load_bearing, 120.0 / p.cell.area(), 1e-12);
}

TEST(GeometryStats, OverlapPressureOfTheLattice) {
  // Each contact carries kn * delta; p = (1 / 2S) sum_c f_c |l_c| = 3 N kn delta a / (2 S).
  const double delta = 1e-3, a = 1.0 - delta;
  const auto p = triangular_lattice(8, 8, 1.0, delta);
  const auto net = find_contacts(p);
  const auto s = overlap_stress(p.cell.area(), net, 2.0);
  EXPECT_NEAR(s.pressure(), 3.0 * 64 * 2.0 * delta * a / (2.0 * p.cell.area()), 1e-14);
  EXPECT_NEAR(s.sigma.xx, s.sigma.yy, 1e-14);  // isotropic
  EXPECT_NEAR(s.sigma.xy, 0.0, 1e-14);
  EXPECT_LT(s.sigma.xx, 0.0);  // tension positive: compression is negative
  EXPECT_NEAR(s.asymmetry, 0.0, 1e-14);
}

TEST(GeometryStats, OverlapForceImbalance) {
  // The compressed lattice is a frictionless equilibrium: every disk has six equal, opposite
  // pairs of contacts. A vacancy leaves each of its six neighbours one contact force short.
  const auto p = triangular_lattice(8, 8, 1.0, 1e-3);
  EXPECT_LT(overlap_force_imbalance(find_contacts(p)), 1e-10);
  Packing vacancy;
  vacancy.cell = p.cell;
  for (std::size_t i = 1; i < p.particles.size(); ++i) {
    vacancy.particles.push_back(p.particles.id[i], p.particles.radius[i], p.particles.x[i],
                                p.particles.y[i]);
  }
  EXPECT_NEAR(overlap_force_imbalance(find_contacts(vacancy)), 1.0, 1e-9);
  EXPECT_EQ(overlap_force_imbalance(ContactNetwork{}), 0.0);  // no contacts
}
