// Group averages against a brute-force computation, and the bin-slope fit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granmod/analysis/group_average.hpp"
#include "granmod/core/error.hpp"
#include "granmod/core/random.hpp"

namespace granmod::analysis {
namespace {

TEST(GroupAverage, MatchesBruteForce) {
  const core::RandomStream rng(3, core::StreamPurpose::test);
  const std::size_t n = 2000, bins = 18;
  std::vector<double> theta(n), value(n), weight(n);
  for (std::size_t c = 0; c < n; ++c) {
    // Orientations over (-pi, 2 pi): folding must put theta and theta + pi in the same bin.
    theta[c] = 3.0 * std::numbers::pi * rng.uniform(c, 0) - std::numbers::pi;
    value[c] = rng.normal(c, 2);
    weight[c] = rng.uniform(c, 4);
  }
  const GroupAverage g = group_average(theta, value, bins, weight);
  ASSERT_EQ(g.bins(), bins);
  const double width = std::numbers::pi / bins;
  for (std::size_t b = 0; b < bins; ++b) {
    double s = 0.0, w = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      double t = theta[c];
      while (t < 0.0) t += std::numbers::pi;
      while (t >= std::numbers::pi) t -= std::numbers::pi;
      const double lo = static_cast<double>(b) * width;
      if (t >= lo && t < lo + width) {
        s += weight[c] * value[c];
        w += weight[c];
      }
    }
    EXPECT_NEAR(g.weight[b], w, 1e-12);
    EXPECT_NEAR(g.mean[b], s / w, 1e-12);
    EXPECT_NEAR(g.centre[b], (static_cast<double>(b) + 0.5) * width, 1e-15);
  }
  // Unit weights give plain means and counts.
  const GroupAverage u = group_average(theta, value, 6);
  double total = 0.0;
  for (double w : u.weight) total += w;
  EXPECT_EQ(total, static_cast<double>(n));
}

TEST(GroupAverage, SlopeSkipsEmptyBinsAndFitsThroughOrigin) {
  // Values 2 cos 2theta at three of four bins; the fourth bin is empty.
  std::vector<double> theta, value;
  for (std::size_t b : {0u, 1u, 3u}) {
    const double t = (static_cast<double>(b) + 0.5) * std::numbers::pi / 4;
    theta.push_back(t);
    value.push_back(2.0 * std::sin(2.0 * t) + 1.0);
  }
  const GroupAverage g = group_average(theta, value, 4);
  EXPECT_EQ(g.weight[2], 0.0);
  std::vector<double> x(4);
  for (std::size_t b = 0; b < 4; ++b) x[b] = std::sin(2.0 * g.centre[b]);
  // By hand: x = (s, s, -s) with s = sin(pi/4), y = 2x + 1 on those bins.
  const double s = std::sin(std::numbers::pi / 4);
  const double expect = (s * (2 * s + 1) + s * (2 * s + 1) - s * (-2 * s + 1)) / (3 * s * s);
  EXPECT_NEAR(bin_slope(g, x), expect, 1e-14);
}

TEST(GroupAverage, RejectsBadInput) {
  const std::vector<double> a{0.1, 0.2}, b{1.0};
  EXPECT_THROW(group_average(a, b), InputError);
  EXPECT_THROW(group_average(a, a, 0), InputError);
}

}  // namespace
}  // namespace granmod::analysis
