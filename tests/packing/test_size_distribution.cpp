#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "granmod/core/error.hpp"
#include "granmod/packing/size_distribution.hpp"

using namespace granmod::packing;

TEST(LogNormalRadii, MeanAndCoefficientOfVariation) {
  RadiusDistribution dist;
  dist.mean_diameter = 2.0;
  dist.radius_cv = 0.25;
  const auto r = sample_lognormal_radii(100000, dist, 5);
  double s = 0, s2 = 0, slog = 0;
  for (double v : r) {
    s += v;
    s2 += v * v;
    slog += std::log(v);
  }
  const double n = static_cast<double>(r.size());
  const double mean = s / n;
  const double cv = std::sqrt(s2 / n - mean * mean) / mean;
  EXPECT_NEAR(2.0 * mean, 2.0, 1e-12);  // rescaled exactly to the mean diameter
  EXPECT_NEAR(cv, 0.25, 0.005);
  // Log-normal: mean of ln R is ln(mean R) - s^2 / 2.
  const double sigma2 = std::log1p(0.0625);
  EXPECT_NEAR(slog / n, std::log(mean) - 0.5 * sigma2, 0.003);
}

TEST(LogNormalRadii, SameSeedSameRadiiAndTruncation) {
  RadiusDistribution dist;
  dist.min_ratio = 0.7;
  dist.max_ratio = 1.4;
  const auto a = sample_lognormal_radii(5000, dist, 9);
  const auto b = sample_lognormal_radii(5000, dist, 9);
  EXPECT_EQ(a, b);
  const auto c = sample_lognormal_radii(5000, dist, 10);
  EXPECT_NE(a, c);
  const double mean = 0.5;
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  // Truncation applies before the (small) rescaling to the exact mean.
  EXPECT_GT(*lo, 0.69 * mean);
  EXPECT_LT(*hi, 1.41 * mean);
}

TEST(LogNormalRadii, MonodisperseAndInvalid) {
  RadiusDistribution dist;
  dist.radius_cv = 0.0;
  for (double r : sample_lognormal_radii(10, dist, 1)) EXPECT_DOUBLE_EQ(r, 0.5);
  dist.radius_cv = -0.1;
  EXPECT_THROW(sample_lognormal_radii(10, dist, 1), granmod::InputError);
  dist.radius_cv = 0.2;
  dist.mean_diameter = 0.0;
  EXPECT_THROW(sample_lognormal_radii(10, dist, 1), granmod::InputError);
}
