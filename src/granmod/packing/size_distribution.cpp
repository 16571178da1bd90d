#include "granmod/packing/size_distribution.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/core/random.hpp"

namespace granmod::packing {

std::vector<double> sample_lognormal_radii(std::size_t n, const RadiusDistribution& dist,
                                           std::uint64_t seed) {
  if (!(dist.mean_diameter > 0.0) || !std::isfinite(dist.mean_diameter)) {
    throw InputError(fmt::format("mean diameter must be positive, got {}", dist.mean_diameter));
  }
  if (!(dist.radius_cv >= 0.0) || !std::isfinite(dist.radius_cv)) {
    throw InputError(fmt::format("radius CV must be non-negative, got {}", dist.radius_cv));
  }
  const bool truncate_high = dist.max_ratio > 0.0;
  if (dist.min_ratio < 0.0 || (truncate_high && dist.max_ratio <= dist.min_ratio) ||
      dist.min_ratio >= 1.0 || (truncate_high && dist.max_ratio <= 1.0)) {
    throw InputError(fmt::format("invalid truncation range [{}, {}] of R / mean(R)", dist.min_ratio,
                                 dist.max_ratio));
  }
  const double s2 = std::log1p(dist.radius_cv * dist.radius_cv);
  const double s = std::sqrt(s2);
  const double mean_r = 0.5 * dist.mean_diameter;
  const double mu = std::log(mean_r) - 0.5 * s2;
  const core::RandomStream stream(seed, core::StreamPurpose::radii);

  constexpr std::uint64_t kMaxDraws = 100000;
  std::vector<double> radii(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double r = 0.0;
    std::uint64_t k = 0;
    for (; k < kMaxDraws; ++k) {
      r = std::exp(mu + s * stream.normal(i, k));
      const double ratio = r / mean_r;
      if (ratio >= dist.min_ratio && (!truncate_high || ratio <= dist.max_ratio)) break;
    }
    if (k == kMaxDraws) {
      throw InputError("truncation range of the radius distribution is too narrow to sample");
    }
    radii[i] = r;
    sum += 2.0 * r;
  }
  if (n > 0) {
    const double scale = dist.mean_diameter * static_cast<double>(n) / sum;
    for (double& r : radii) r *= scale;
  }
  return radii;
}

}  // namespace granmod::packing
