// LAMMPS data files written and read by granmod: ids kept, the 2D mass convention inverted to
// round-off, image flags, triclinic tilt reduction, rotated cells, velocities.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/lammps_data.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/io/text_reader.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/random_gas.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;

PackingData gas(std::uint64_t seed, std::size_t n, double phi = 0.55) {
  packing::GasParameters g;
  g.particles = n;
  g.seed = seed;
  g.area_fraction = phi;
  PackingData d;
  d.packing = packing::random_gas(g);
  // Varied area densities, so the mass convention is tested per particle.
  for (std::size_t i = 0; i < n; ++i) d.packing.particles.density[i] = 0.5 + 0.25 * double(i % 5);
  return d;
}

// Every pair of centres has the same minimum-image distance in both packings (same particles in
// the same order): the packings are the same up to a rigid motion and lattice translations.
void expect_same_geometry(const packing::Packing& a, const packing::Packing& b, double tol) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_NEAR(a.cell.area(), b.cell.area(), tol * a.cell.area());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    for (std::size_t j = i + 1; j < a.particles.size(); ++j) {
      const double da =
          core::norm(a.cell.minimum_image(a.particles.position(j) - a.particles.position(i)).d);
      const double db =
          core::norm(b.cell.minimum_image(b.particles.position(j) - b.particles.position(i)).d);
      ASSERT_NEAR(da, db, tol * (1.0 + da)) << i << " " << j;
    }
  }
}

void expect_particles_match(const PackingData& a, const PackingData& b) {
  const packing::Particles &pa = a.packing.particles, &pb = b.packing.particles;
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(pa.id, pb.id);
  for (std::size_t i = 0; i < pa.size(); ++i) {
    // The diameter is written and halved again: exact. The density goes through
    // rho2 3/(4r) and back: round-off only.
    EXPECT_EQ(pa.radius[i], pb.radius[i]);
    EXPECT_NEAR(pb.density[i], pa.density[i], 4e-16 * pa.density[i]);
    EXPECT_NEAR(pb.mass(i), pa.density[i] * std::numbers::pi * pa.radius[i] * pa.radius[i],
                1e-15 * pb.mass(i));
  }
}

TEST(LammpsData, OrthogonalRoundTripKeepsIdsMassesAndUnwrappedPositions) {
  ScratchDir dir;
  PackingData a = gas(5, 300);
  const core::Mat2 h = a.packing.cell.h();
  // Unwrapped centres: the writer wraps them and records image flags, the reader unwraps.
  packing::Particles& p = a.packing.particles;
  for (std::size_t i = 0; i < p.size(); i += 3) {
    p.x[i] += double(int(i % 7) - 3) * h.xx;
    p.y[i] -= double(int(i % 5) - 2) * h.yy;
  }
  std::reverse(p.id.begin(), p.id.end());  // ids need not follow the order
  write_lammps_data(dir / "a.data", a);
  const PackingData b = read_lammps_data(dir / "a.data");
  EXPECT_EQ(b.packing.cell.h(), h);
  // The reader sorts by id: compare through the reversed order.
  PackingData a_sorted = a;
  auto& q = a_sorted.packing.particles;
  std::reverse(q.id.begin(), q.id.end());
  std::reverse(q.radius.begin(), q.radius.end());
  std::reverse(q.x.begin(), q.x.end());
  std::reverse(q.y.begin(), q.y.end());
  std::reverse(q.density.begin(), q.density.end());
  expect_particles_match(a_sorted, b);
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_NEAR(b.packing.particles.x[i], q.x[i], 1e-12 * h.xx);
    EXPECT_NEAR(b.packing.particles.y[i], q.y[i], 1e-12 * h.yy);
  }
}

TEST(LammpsData, WriterStoresTheDiscDensityAndSaysSo) {
  ScratchDir dir;
  PackingData a;
  a.packing.cell = core::Cell::rectangle(10.0, 10.0);
  a.packing.particles.push_back(7, 0.6, 1.0, 2.0, 2.0);
  write_lammps_data(dir / "one.data", a);
  const std::string text = test_support::slurp(dir / "one.data");
  EXPECT_NE(text.substr(0, text.find('\n')).find("rho2*3/(4r)"), std::string::npos);
  const std::size_t atoms = text.find("Atoms # sphere");
  ASSERT_NE(atoms, std::string::npos);
  const std::size_t row = text.find("7 1 ", atoms);
  const auto f = split_fields(std::string_view(text).substr(row, text.find('\n', row) - row));
  ASSERT_EQ(f.size(), 10u);
  // LAMMPS mass density (4/3) pi r^3 must equal rho2 pi r^2.
  const double density = *parse_double(f[3]);
  EXPECT_NEAR(density * 4.0 / 3.0 * std::numbers::pi * 0.6 * 0.6 * 0.6,
              2.0 * std::numbers::pi * 0.36, 1e-14);
}

TEST(LammpsData, LargeTiltIsReducedWithoutChangingThePacking) {
  ScratchDir dir;
  PackingData a = gas(9, 120);
  packing::apply_affine_strain(a.packing, core::Mat2{0.0, 1.7, 0.0, 0.0});  // xy = 1.7 lx
  write_lammps_data(dir / "t.data", a);
  const std::string text = test_support::slurp(dir / "t.data");
  const std::size_t tilt = text.find(" xy xz yz");
  ASSERT_NE(tilt, std::string::npos);
  const std::size_t start = text.rfind('\n', tilt) + 1;
  const double xy =
      *parse_double(split_fields(std::string_view(text).substr(start, tilt - start))[0]);
  const double lx = a.packing.cell.h().xx;
  EXPECT_LE(std::abs(xy), 0.5 * lx);
  EXPECT_NEAR(xy, (1.7 - 2.0) * lx, 1e-12 * lx);
  const PackingData b = read_lammps_data(dir / "t.data");
  // Same lattice: h_b = h_a M with M integer.
  const core::Mat2 m = a.packing.cell.h_inverse() * b.packing.cell.h();
  for (double v : {m.xx, m.xy, m.yx, m.yy}) EXPECT_NEAR(v, std::nearbyint(v), 1e-12);
  expect_particles_match(a, b);
  // Unwrapped positions are the original ones (b differs from a by a lattice vector only in
  // the cell description, not in the points).
  for (std::size_t i = 0; i < a.packing.particles.size(); ++i) {
    EXPECT_NEAR(b.packing.particles.x[i], a.packing.particles.x[i], 1e-11 * lx);
    EXPECT_NEAR(b.packing.particles.y[i], a.packing.particles.y[i], 1e-11 * lx);
  }
  EXPECT_EQ(packing::find_contacts(a.packing).size(), packing::find_contacts(b.packing).size());
}

TEST(LammpsData, RotatedCellIsWrittenInLammpsFormWithVelocities) {
  ScratchDir dir;
  PackingData a = gas(3, 60, 0.4);
  // Rotate the whole packing by 0.6 rad: h gets a non-zero yx component.
  const double c = std::cos(0.6), s = std::sin(0.6);
  const core::Mat2 rot{c, -s, s, c};
  packing::apply_affine_strain(a.packing, rot - core::Mat2::identity());
  const std::size_t n = a.packing.particles.size();
  a.velocities.emplace();
  a.velocities->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 v = rot * core::Vec2{0.01 * double(i), 1.0};  // (0.01 i, 1) before rotation
    a.velocities->vx[i] = v.x;
    a.velocities->vy[i] = v.y;
    a.velocities->omega[i] = -0.5 * double(i);
  }
  write_lammps_data(dir / "r.data", a);
  const PackingData b = read_lammps_data(dir / "r.data");
  EXPECT_EQ(b.packing.cell.h().yx, 0.0);
  expect_particles_match(a, b);
  expect_same_geometry(a.packing, b.packing, 1e-12);
  ASSERT_TRUE(b.velocities.has_value());
  const core::Vec2 a0 = a.packing.cell.h().col0();
  const double angle = std::atan2(a0.y, a0.x);  // LAMMPS frame = rotated back by this angle
  for (std::size_t i = 0; i < n; ++i) {
    const double expect_vx = 0.01 * double(i) * std::cos(0.6 - angle) - std::sin(0.6 - angle);
    EXPECT_NEAR(b.velocities->vx[i], expect_vx, 1e-14);
    EXPECT_NEAR(std::hypot(b.velocities->vx[i], b.velocities->vy[i]),
                std::hypot(0.01 * double(i), 1.0), 1e-14);
    EXPECT_EQ(b.velocities->omega[i], a.velocities->omega[i]);
  }
}

TEST(LammpsData, ReadsAnyOrderImageFlagsSevenColumnsAndIgnoredSections) {
  const std::string text =
      "hand-written\n\n3 atoms\n2 atom types\n0 bonds\n\n-1 4 xlo xhi\n0 4 ylo yhi\n"
      "-1 1 zlo zhi\n1.5 0 0 xy xz yz\n\nMasses\n\n1 1\n2 1\n\nAtoms\n\n"
      "3 2 0.5 1.5 0.5 0.5 0 1 -1 0\n"
      "1 1 1.0 0.75 0 1 0\n"
      "2 1 0.8 3 2 2 0 -2 0 7\n\nVelocities\n\n2 0.5 0 0 0 0 1\n1 0 0 0 0 0 0\n"
      "3 0 -1 0 0 0 0\n";
  const PackingData d = parse_lammps_data(text, "hand.data");
  const packing::Particles& p = d.packing.particles;
  EXPECT_EQ(p.id, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(p.radius, (std::vector<double>{0.5, 0.4, 0.25}));
  // Unwrapped: x + ix lx + iy xy, y + iy ly with lx = 5, ly = 4, xy = 1.5.
  EXPECT_DOUBLE_EQ(p.x[0], 0.0);
  EXPECT_DOUBLE_EQ(p.x[1], 2.0 - 10.0);
  EXPECT_DOUBLE_EQ(p.y[1], 2.0);
  EXPECT_DOUBLE_EQ(p.x[2], 0.5 + 5.0 - 1.5);
  EXPECT_DOUBLE_EQ(p.y[2], 0.5 - 4.0);
  EXPECT_DOUBLE_EQ(p.density[0], 0.75 * 4.0 * 0.5 / 3.0);
  ASSERT_TRUE(d.velocities.has_value());
  EXPECT_EQ(d.velocities->vx, (std::vector<double>{0.0, 0.5, 0.0}));
  EXPECT_EQ(d.velocities->vy, (std::vector<double>{0.0, 0.0, -1.0}));
  EXPECT_EQ(d.velocities->omega, (std::vector<double>{0.0, 1.0, 0.0}));
}

TEST(LammpsData, ImageFlagsBeyondTheLammpsRangeAreRefused) {
  ScratchDir dir;
  PackingData a = gas(2, 10, 0.3);
  a.packing.particles.x[3] += 600.0 * a.packing.cell.h().xx;
  EXPECT_THROW(write_lammps_data(dir / "far.data", a), InputError);
  EXPECT_EQ(dir.entries(), 0u);  // nothing left behind
}

// Interoperability: LAMMPS itself reads a rotated, tilted packing written by granmod and writes
// it back with write_data; granmod reads that and finds the same packing.
TEST(LammpsData, LammpsReadsWhatGranmodWrites) {
  if (!std::filesystem::exists("/usr/bin/lmp")) GTEST_SKIP() << "no /usr/bin/lmp";
  ScratchDir dir;
  PackingData a = gas(21, 40, 0.45);
  const double c = std::cos(-0.3), s = std::sin(-0.3);
  packing::apply_affine_strain(a.packing, core::Mat2{c - 1.0 + 0.05, -s + 0.9, s, c - 1.0});
  write_lammps_data(dir / "in.data", a);
  test_support::spit(dir / "in.lmp",
                     "dimension 2\natom_style sphere\nboundary p p p\nread_data in.data\n"
                     "write_data out.data\n");
  const std::string cmd = "cd '" + dir.path().string() +
                          "' && /usr/bin/lmp -in in.lmp -log none -screen none > lmp.out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test_support::slurp(dir / "lmp.out");
  const PackingData b = read_lammps_data(dir / "out.data");
  expect_particles_match(a, b);
  expect_same_geometry(a.packing, b.packing, 1e-12);
}

}  // namespace
}  // namespace granmod::io
