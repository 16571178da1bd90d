// Data files written by LAMMPS itself (tests/data/lammps/in.ortho and in.triclinic, run with
// Debian's lmp 29 Sep 2021): ids, diameters, disc masses (set density/disc: m = rho2 pi r^2),
// unwrapped positions and velocities must be the values set in the LAMMPS inputs.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "granmod/io/packing_file.hpp"

namespace granmod::io {
namespace {

struct Expected {
  std::int64_t id;
  double diameter, rho2, x, y, vx, vy, omega;
};

void check(const PackingData& d, const std::vector<Expected>& expected, const core::Mat2& h) {
  EXPECT_EQ(d.packing.cell.h(), h);
  const packing::Particles& p = d.packing.particles;
  ASSERT_EQ(p.size(), expected.size());
  ASSERT_TRUE(d.velocities.has_value());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Expected& e = expected[i];
    SCOPED_TRACE("atom id " + std::to_string(e.id));
    EXPECT_EQ(p.id[i], e.id);
    EXPECT_DOUBLE_EQ(2.0 * p.radius[i], e.diameter);
    const double r = 0.5 * e.diameter;
    EXPECT_NEAR(p.mass(i), e.rho2 * std::numbers::pi * r * r, 1e-14);
    EXPECT_NEAR(p.density[i], e.rho2, 1e-14);
    EXPECT_NEAR(p.x[i], e.x, 1e-13);
    EXPECT_NEAR(p.y[i], e.y, 1e-13);
    EXPECT_DOUBLE_EQ(d.velocities->vx[i], e.vx);
    EXPECT_DOUBLE_EQ(d.velocities->vy[i], e.vy);
    EXPECT_DOUBLE_EQ(d.velocities->omega[i], e.omega);
  }
}

TEST(LammpsFixture, OrthogonalWriteData) {
  const PackingData d = read_packing_file(GRANMOD_TEST_DATA "/lammps/ortho.data");
  // Centres as created plus the displace_atoms moves (atoms 1 and 4 cross the boundary).
  check(d,
        {{1, 1.0, 2.0, 1.0 - 2.0, 1.0, 0, 0, 0},
         {2, 1.4, 2.0, 3.5, 2.0, 0.25, -0.5, 0},
         {3, 0.8, 2.0, 6.0, 5.0, 0, 0, 1.5},
         {4, 1.2, 0.5, 9.2 + 1.5, 7.1 + 2.0, 0, 0, 0},
         {5, 0.9, 0.5, 0.4, 6.5, 0, 0, 0}},
        core::Mat2::diag(10.0, 8.0));
}

TEST(LammpsFixture, TriclinicWriteData) {
  const PackingData d = read_packing_file(GRANMOD_TEST_DATA "/lammps/triclinic.data");
  check(d,
        {{1, 1.0, 2.0, 1.0 - 2.0, 1.0 - 1.5, 0, 0, 0},
         {2, 1.4, 2.0, 3.5, 2.0, 0, 0, 0},
         {3, 0.8, 2.0, 6.0, 5.0, 0, 0, 0},
         {4, 1.2, 0.5, 11.2 + 1.5, 7.1 + 2.0, 0, 0, 0},
         {5, 0.9, 0.5, 3.4, 6.5, 0, 0, 0},
         {6, 1.1, 0.5, 8.0 + 4.0, 0.5, -1.0, 0.125, 0}},
        core::Mat2{10.0, 3.0, 0.0, 8.0});
}

}  // namespace
}  // namespace granmod::io
