#pragma once
// Log-normal particle radii (the paper uses log-normal radii to prevent crystallisation).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granmod::packing {

struct RadiusDistribution {
  double mean_diameter = 1.0;  // target mean of 2R over the sample
  double radius_cv = 0.25;     // coefficient of variation of R (std / mean)
  double min_ratio = 0.0;      // optional truncation: R / mean(R) >= min_ratio
  double max_ratio = 0.0;      // optional truncation: R / mean(R) <= max_ratio (0: none)
};

/// Samples n radii: R = exp(mu + s z) with s^2 = ln(1 + cv^2), mu = ln(mean R) - s^2 / 2 and z
/// standard normal (Box-Muller on Philox, stream (seed, radii), draw k of particle i). Truncated
/// values are redrawn. The sample is then rescaled so that its mean diameter is exactly
/// mean_diameter. Throws InputError on invalid parameters.
std::vector<double> sample_lognormal_radii(std::size_t n, const RadiusDistribution& dist,
                                           std::uint64_t seed);

}  // namespace granmod::packing
