#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granmod/analysis/distributions.hpp"
#include "granmod/core/error.hpp"

using namespace granmod::analysis;

TEST(Distributions, SyntheticFieldPeaksAtItsRatios) {
  // Contacts at every orientation with fluctuations -0.43, -0.72 and -0.22 times (inside bins, away
  // from their edges) their affine parts.
  const std::size_t n = 3600;
  std::vector<double> theta(n), length(n, 1.1), iso_n(n), sh_n(n), sh_tu(n), sh_tw(n), zero(n);
  for (std::size_t c = 0; c < n; ++c) {
    theta[c] = std::numbers::pi * (static_cast<double>(c) + 0.5) / static_cast<double>(n);
    iso_n[c] = -0.43 * length[c];
    sh_n[c] = -0.72 * length[c] * std::cos(2 * theta[c]);
    sh_tu[c] = 0.08 * -length[c] * std::sin(2 * theta[c]);  // alpha_t^u = 0.08
    sh_tw[c] = -0.3 * -length[c] * std::sin(2 * theta[c]);  // alpha_t^w = -0.3
  }
  const ContactFluctuations iso{theta, length, iso_n, zero, zero, {}};
  const ContactFluctuations shear{theta, length, sh_n, sh_tu, sh_tw, {}};
  const auto h = fluctuation_histograms(iso, shear, 60, -3.0, 3.0);
  const auto peak = [](const Histogram& x) {
    std::size_t best = 0;
    for (std::size_t b = 1; b < x.density.size(); ++b) {
      if (x.density[b] > x.density[best]) best = b;
    }
    return 0.5 * (x.edges[best] + x.edges[best + 1]);
  };
  EXPECT_NEAR(peak(h.isotropic_n), -0.43, 0.05);
  EXPECT_NEAR(peak(h.shear_n), -0.72, 0.05);
  EXPECT_NEAR(peak(h.shear_t), -0.22, 0.05);
  EXPECT_NEAR(h.shear_t.mean, -0.22, 1e-12);
  EXPECT_EQ(h.isotropic_n.counted, n);
  // Near the zeros of cos 2theta the ratio is not taken.
  EXPECT_LT(h.shear_n.counted, n);
  EXPECT_GT(h.shear_n.counted, n / 2);
  double integral = 0.0;
  for (double d : h.shear_n.density) integral += d * 0.1;
  EXPECT_NEAR(integral, 1.0, 1e-12);  // nothing outside [-3, 3]
}

TEST(Distributions, RejectsBadInput) {
  const std::vector<double> a{1.0, 2.0}, b{1.0};
  EXPECT_THROW(ratio_histogram(a, b, 10, -1, 1), granmod::InputError);
  EXPECT_THROW(ratio_histogram(a, a, 0, -1, 1), granmod::InputError);
  EXPECT_THROW(ratio_histogram(a, a, 10, 1, -1), granmod::InputError);
}
