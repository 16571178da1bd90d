// The native packing format: bit-exact round trip of every double, any cell orientation.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/native_format.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/packing/random_gas.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b,
                      const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(bits(a[i]), bits(b[i])) << what << "[" << i << "]";
}

void expect_bit_exact(const PackingData& a, const PackingData& b) {
  const core::Mat2 &ha = a.packing.cell.h(), &hb = b.packing.cell.h();
  EXPECT_EQ(bits(ha.xx), bits(hb.xx));
  EXPECT_EQ(bits(ha.xy), bits(hb.xy));
  EXPECT_EQ(bits(ha.yx), bits(hb.yx));
  EXPECT_EQ(bits(ha.yy), bits(hb.yy));
  const packing::Particles &pa = a.packing.particles, &pb = b.packing.particles;
  EXPECT_EQ(pa.id, pb.id);
  expect_same_bits(pa.radius, pb.radius, "radius");
  expect_same_bits(pa.x, pb.x, "x");
  expect_same_bits(pa.y, pb.y, "y");
  expect_same_bits(pa.rotation, pb.rotation, "rotation");
  expect_same_bits(pa.density, pb.density, "density");
  ASSERT_EQ(a.velocities.has_value(), b.velocities.has_value());
  if (a.velocities) {
    expect_same_bits(a.velocities->vx, b.velocities->vx, "vx");
    expect_same_bits(a.velocities->vy, b.velocities->vy, "vy");
    expect_same_bits(a.velocities->omega, b.velocities->omega, "omega");
  }
}

// A rotated, tilted cell (not of the LAMMPS form) and awkward doubles: -0, subnormals, values
// that need 17 significant digits, huge and tiny magnitudes, unsorted ids up to 2^63 - 1.
PackingData unusual_packing() {
  PackingData d;
  d.packing.cell = core::Cell(core::Mat2{7.3000000000000007, 5.9, -0.4, 6.9});
  const double tiny = std::numeric_limits<double>::denorm_min();
  packing::Particles& p = d.packing.particles;
  p.push_back(42, 0.1, 1.0 / 3.0, -0.0, 1e-300);
  p.push_back(9223372036854775807, 0.30000000000000004, -1e15, 2.5e-310, 1e300);
  p.push_back(3, std::nextafter(0.5, 1.0), 123456789.123456789, -4.9406564584124654e-324,
              2.0 / 3.0);
  p.rotation = {-0.0, tiny, 1e308};
  d.velocities.emplace();
  d.velocities->vx = {-0.0, 1e-310, 3.14159265358979323};
  d.velocities->vy = {tiny, -tiny, 0.1 + 0.2};
  d.velocities->omega = {-1e-17, 2.718281828459045, -0.0};
  return d;
}

TEST(NativeFormat, RoundTripIsBitExactForUnusualValues) {
  ScratchDir dir;
  const PackingData a = unusual_packing();
  write_native_packing(dir / "p.gmp", a, "two comment\nlines");
  const PackingData b = read_native_packing(dir / "p.gmp");
  expect_bit_exact(a, b);
  // The same through the format-detecting reader.
  expect_bit_exact(a, read_packing_file(dir / "p.gmp"));
  EXPECT_EQ(detect_packing_format(test_support::slurp(dir / "p.gmp")), PackingFormat::native);
}

TEST(NativeFormat, RoundTripIsBitExactForAGas) {
  ScratchDir dir;
  packing::GasParameters g;
  g.particles = 400;
  g.seed = 11;
  g.aspect_ratio = 1.7;
  PackingData a;
  a.packing = packing::random_gas(g);
  // Shear the cell strongly and move some centres out of the box: still exact.
  packing::apply_affine_strain(a.packing, core::Mat2{0.01, 0.8, 0.0, -0.02});
  for (std::size_t i = 0; i < a.packing.particles.size(); i += 7) a.packing.particles.x[i] += 123.0;
  write_native_packing(dir / "gas.txt", a);
  const PackingData b = read_native_packing(dir / "gas.txt");
  expect_bit_exact(a, b);
  EXPECT_FALSE(b.velocities.has_value());
}

TEST(NativeFormat, RewritingGivesIdenticalBytes) {
  ScratchDir dir;
  const PackingData a = unusual_packing();
  write_native_packing(dir / "a.gmp", a);
  write_native_packing(dir / "b.gmp", read_native_packing(dir / "a.gmp"));
  EXPECT_EQ(test_support::slurp(dir / "a.gmp"), test_support::slurp(dir / "b.gmp"));
}

TEST(NativeFormat, FirstLineIsVersioned) {
  ScratchDir dir;
  write_native_packing(dir / "a.gmp", unusual_packing());
  const std::string text = test_support::slurp(dir / "a.gmp");
  EXPECT_EQ(text.substr(0, text.find('\n')), "granmod-packing 1");
  std::string v2 = text;
  v2.replace(0, 17, "granmod-packing 2");
  try {
    parse_native_packing(v2, "v2.gmp");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "v2.gmp:1: unsupported format version '2' (this build reads version 1)");
  }
}

}  // namespace
}  // namespace granmod::io
