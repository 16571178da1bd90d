#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "granmod/core/cell.hpp"
#include "granmod/core/error.hpp"
#include "granmod/core/random.hpp"

using namespace granmod::core;

namespace {

/// Shortest image by enumerating a wide range of lattice vectors of h itself.
Vec2 brute_force_image(const Cell& cell, Vec2 d, int range) {
  Vec2 best = d;
  double best2 = std::numeric_limits<double>::infinity();
  for (int a = -range; a <= range; ++a) {
    for (int b = -range; b <= range; ++b) {
      const Vec2 c = d + cell.shift_vector({a, b});
      if (norm2(c) < best2) {
        best2 = norm2(c);
        best = c;
      }
    }
  }
  return best;
}

/// A random cell with tilt up to +-max_tilt cell lengths and aspect ratio in [0.3, 3].
Cell random_cell(const RandomStream& rng, std::uint64_t k, double max_tilt) {
  const double lx = 1.0 + 9.0 * rng.uniform(k, 0);
  const double ly = lx * (0.3 + 2.7 * rng.uniform(k, 1));
  const double tilt = (2.0 * rng.uniform(k, 2) - 1.0) * max_tilt * lx;
  // a not along x; |tilt * skew| < lx ly / 2 keeps det h > 0
  const double skew = (2.0 * rng.uniform(k, 3) - 1.0) * 0.5 * lx * ly / (std::abs(tilt) + lx);
  return Cell(Mat2{lx, tilt, skew, ly});
}

}  // namespace

TEST(Cell, RejectsDegenerateMatrices) {
  EXPECT_THROW(Cell(Mat2{1.0, 2.0, 0.5, 1.0}), granmod::InputError);  // det < 0
  EXPECT_THROW(Cell(Mat2{1.0, 1.0, 1.0, 1.0}), granmod::InputError);  // det = 0
  EXPECT_THROW(Cell(Mat2{std::nan(""), 0, 0, 1}), granmod::InputError);
  // Found by fuzzing a dump box: the reduction would step by 2e11 cell vectors (beyond int).
  EXPECT_THROW(Cell::triclinic(3.8e14, 30.7, 0.5), granmod::InputError);
  EXPECT_NO_THROW(Cell::triclinic(1e4, 1.0, 0.3));
  EXPECT_NO_THROW(Cell::triclinic(1.0, 1.0, 5e4));
}

TEST(Cell, ReducedBasisSpansTheSameLattice) {
  const RandomStream rng(7, StreamPurpose::test);
  for (std::uint64_t k = 0; k < 500; ++k) {
    const Cell cell = random_cell(rng, k, 12.0);
    EXPECT_NEAR(cell.reduced().det(), cell.area(), 1e-9 * cell.area());
    // The reduced vectors are lattice vectors of h.
    const Vec2 s0 = cell.to_fractional(cell.reduced().col0());
    const Vec2 s1 = cell.to_fractional(cell.reduced().col1());
    for (double s : {s0.x, s0.y, s1.x, s1.y}) EXPECT_NEAR(s, std::round(s), 1e-7);
    // Gauss-reduced: |a| <= |b| and |a.b| <= |a|^2 / 2.
    const Vec2 a = cell.reduced().col0(), b = cell.reduced().col1();
    EXPECT_LE(norm2(a), norm2(b) * (1 + 1e-12));
    EXPECT_LE(std::abs(dot(a, b)), 0.5 * norm2(a) * (1 + 1e-12));
  }
}

TEST(Cell, MinimumImageMatchesBruteForceOnTiltedCells) {
  const RandomStream rng(11, StreamPurpose::test);
  int checked = 0;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    const Cell cell = random_cell(rng, k, k % 3 == 0 ? 10.0 : 0.6);
    const Vec2 d =
        cell.to_cartesian({8.0 * rng.uniform(k, 10) - 4.0, 8.0 * rng.uniform(k, 11) - 4.0});
    const MinimumImage mi = cell.minimum_image(d);
    const Vec2 brute = brute_force_image(cell, d, 40);
    ASSERT_NEAR(norm(mi.d), norm(brute), 1e-9 * (1 + norm(d))) << "cell " << k;
    // The reported shift reproduces the image.
    const Vec2 again = d + cell.shift_vector(mi.shift);
    ASSERT_NEAR(again.x, mi.d.x, 1e-8 * (1 + norm(d)));
    ASSERT_NEAR(again.y, mi.d.y, 1e-8 * (1 + norm(d)));
    ++checked;
  }
  EXPECT_EQ(checked, 3000);
}

TEST(Cell, WrapStaysInsideAndIsPeriodic) {
  const Cell cell(Mat2{4.0, 3.0, 0.0, 2.0});
  const RandomStream rng(3, StreamPurpose::test);
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const Vec2 x{100.0 * rng.uniform(k, 0) - 50.0, 100.0 * rng.uniform(k, 1) - 50.0};
    const Vec2 w = cell.wrap(x);
    const Vec2 s = cell.to_fractional(w);
    EXPECT_GE(s.x, 0.0);
    EXPECT_LT(s.x, 1.0);
    EXPECT_GE(s.y, 0.0);
    EXPECT_LT(s.y, 1.0);
    EXPECT_NEAR(norm(cell.minimum_image(w - x).d), 0.0, 1e-10);
  }
}

TEST(Cell, AffineDeformation) {
  const Cell cell = Cell::triclinic(10.0, 8.0, 2.0);
  const Mat2 e{0.01, 0.02, 0.0, -0.01};
  const Cell d = cell.deformed(e);
  const Mat2 expected = (Mat2::identity() + e) * cell.h();
  EXPECT_EQ(d.h(), expected);
  EXPECT_NEAR(d.area(), cell.area() * (Mat2::identity() + e).det(), 1e-12);
}
