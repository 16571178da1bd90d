// Centres with low parts (packing::Particles::x_low) through the text formats: written with 21
// digits and read back into hi + lo, in LAMMPS data and native files; plain doubles stay plain.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "granmod/core/compensated.hpp"
#include "granmod/io/coordinate_text.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/packing/random_gas.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;

// What survives of lo: the 64-bit mantissa of the long double that carries hi + lo.
double carried(double hi) {
  return std::ldexp(std::fabs(hi), -std::numeric_limits<long double>::digits + 1);
}

TEST(CompensatedCentres, CoordinateTextRoundTrip) {
  const double hi = 137.58347843799456, lo = -3.3e-15;
  const std::string text = format_coordinate(hi, lo);
  EXPECT_GT(text.size(), 20u);
  const auto back = parse_coordinate(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->sum, hi);
  EXPECT_NEAR(back->error, lo, carried(hi));
  // A double as fmt writes it (up to 17 digits) is read as that double exactly, lo = 0.
  for (const double v : {0.1, 137.58347843799456, -2.0e-300, 1.0 / 3.0}) {
    const auto plain = parse_coordinate(format_coordinate(v, 0.0));
    ASSERT_TRUE(plain);
    EXPECT_EQ(plain->sum, v);
    EXPECT_EQ(plain->error, 0.0);
  }
  EXPECT_FALSE(parse_coordinate("1.2.3"));
  EXPECT_FALSE(parse_coordinate("12 3"));
}

class CompensatedFiles : public ::testing::TestWithParam<PackingFormat> {};

TEST_P(CompensatedFiles, LowPartsSurviveTheFile) {
  ScratchDir dir;
  packing::GasParameters g;
  g.particles = 200;
  g.seed = 5;
  PackingData d;
  d.packing = packing::random_gas(g);
  packing::Particles& p = d.packing.particles;
  p.add_low_parts();
  for (std::size_t i = 0; i < p.size(); ++i) {
    // a sub-ulp displacement: only the low part sees it
    const double tiny = 1e-3 * std::ldexp(1.0, std::ilogb(p.x[i] + 1.0) - 52);
    p.displace(i, {tiny * double(i % 7), -tiny * double(i % 5)});
  }
  // Half of them held to long double precision, as the refinement of granmod prepare leaves
  // them: those must come back bit for bit.
  packing::Particles held = p;
  held.round_low_parts_to_long_double();
  for (std::size_t i = 0; i < p.size(); i += 2) {
    p.x[i] = held.x[i];
    p.x_low[i] = held.x_low[i];
    p.y[i] = held.y[i];
    p.y_low[i] = held.y_low[i];
  }
  const auto file = dir / "low.data";
  write_packing_file(file, d, GetParam());
  const PackingData back = read_packing_file(file);
  const packing::Particles& q = back.packing.particles;
  ASSERT_TRUE(q.has_low_parts());
  ASSERT_EQ(q.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    // the exact difference of the two centres, (hi + lo) - (hi' + lo')
    const double dx = core::compensated_branch(p.x[i], p.x_low[i], 0.0, q.x[i], q.x_low[i]);
    const double dy = core::compensated_branch(p.y[i], p.y_low[i], 0.0, q.y[i], q.y_low[i]);
    ASSERT_LE(std::fabs(dx), carried(p.x[i]) + 1e-300) << "particle " << i;
    ASSERT_LE(std::fabs(dy), carried(p.y[i]) + 1e-300) << "particle " << i;
    if (i % 2 == 0) {  // (inside the cell: LAMMPS image flags 0)
      ASSERT_EQ(q.x[i], p.x[i]);
      ASSERT_EQ(q.x_low[i], p.x_low[i]);
      ASSERT_EQ(q.y[i], p.y[i]);
      ASSERT_EQ(q.y_low[i], p.y_low[i]);
    }
  }
  // the same packing without low parts is written and read as plain doubles, bit for bit
  PackingData plain = d;
  plain.packing.particles.clear_low_parts();
  write_packing_file(file, plain, GetParam());
  const PackingData again = read_packing_file(file);
  EXPECT_FALSE(again.packing.particles.has_low_parts());
  EXPECT_EQ(again.packing.particles.x, plain.packing.particles.x);
  EXPECT_EQ(again.packing.particles.y, plain.packing.particles.y);
}

INSTANTIATE_TEST_SUITE_P(Formats, CompensatedFiles,
                         ::testing::Values(PackingFormat::lammps_data, PackingFormat::native));

}  // namespace
}  // namespace granmod::io
