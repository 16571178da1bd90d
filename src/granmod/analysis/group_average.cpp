#include "granmod/analysis/group_average.hpp"

#include <cmath>
#include <numbers>

#include "granmod/core/error.hpp"

namespace granmod::analysis {

std::size_t orientation_bin(double theta, std::size_t bins) {
  if (bins == 0) throw InputError("orientation bin: needs at least one bin");
  if (!std::isfinite(theta)) throw InputError("orientation bin: theta is not finite");
  double t = std::fmod(theta, std::numbers::pi);
  if (t < 0.0) t += std::numbers::pi;
  const auto b = static_cast<std::size_t>(t / std::numbers::pi * static_cast<double>(bins));
  return b < bins ? b : bins - 1;
}

GroupAverage group_average(std::span<const double> theta, std::span<const double> values,
                           std::size_t bins, std::span<const double> weights) {
  if (bins == 0) throw InputError("group average needs at least one orientation bin");
  if (values.size() != theta.size() || (!weights.empty() && weights.size() != theta.size())) {
    throw InputError("group average: theta, values and weights differ in length");
  }
  GroupAverage g;
  g.centre.resize(bins);
  g.mean.assign(bins, 0.0);
  g.weight.assign(bins, 0.0);
  for (std::size_t b = 0; b < bins; ++b) {
    g.centre[b] = (static_cast<double>(b) + 0.5) * std::numbers::pi / static_cast<double>(bins);
  }
  for (std::size_t c = 0; c < theta.size(); ++c) {
    const std::size_t b = orientation_bin(theta[c], bins);
    const double w = weights.empty() ? 1.0 : weights[c];
    g.mean[b] += w * values[c];
    g.weight[b] += w;
  }
  for (std::size_t b = 0; b < bins; ++b) {
    if (g.weight[b] > 0.0) g.mean[b] /= g.weight[b];
  }
  return g;
}

double bin_slope(const GroupAverage& y, std::span<const double> x) {
  if (x.size() != y.bins()) throw InputError("bin slope: regressor and bins differ in length");
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t b = 0; b < y.bins(); ++b) {
    if (!(y.weight[b] > 0.0)) continue;
    sxy += x[b] * y.mean[b];
    sxx += x[b] * x[b];
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

}  // namespace granmod::analysis
