#include "granmod/analysis/distributions.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::analysis {

Histogram ratio_histogram(std::span<const double> values, std::span<const double> affine,
                          std::size_t bins, double lo, double hi, double min_affine) {
  if (values.size() != affine.size()) {
    throw InputError(fmt::format("ratio histogram: {} values for {} affine parts", values.size(),
                                 affine.size()));
  }
  if (bins == 0 || !(hi > lo)) throw InputError("ratio histogram: needs bins > 0 and hi > lo");
  Histogram h;
  h.edges.resize(bins + 1);
  for (std::size_t b = 0; b <= bins; ++b) {
    h.edges[b] = lo + (hi - lo) * static_cast<double>(b) / static_cast<double>(bins);
  }
  h.density.assign(bins, 0.0);
  double sum2 = 0.0;
  for (double a : affine) sum2 += a * a;
  if (affine.empty() || sum2 == 0.0) return h;
  const double cut = min_affine * std::sqrt(sum2 / static_cast<double>(affine.size()));
  const double width = (hi - lo) / static_cast<double>(bins);
  double sum = 0.0;
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (std::abs(affine[c]) < cut) continue;
    const double r = values[c] / affine[c];
    ++h.counted;
    sum += r;
    if (r < lo || r >= hi) {
      ++h.outside;
      continue;
    }
    h.density[std::min(bins - 1, static_cast<std::size_t>((r - lo) / width))] += 1.0;
  }
  if (h.counted > 0) {
    h.mean = sum / static_cast<double>(h.counted);
    for (double& d : h.density) d /= static_cast<double>(h.counted) * width;
  }
  return h;
}

FluctuationHistograms fluctuation_histograms(const ContactFluctuations& isotropic,
                                             const ContactFluctuations& shear, std::size_t bins,
                                             double lo, double hi) {
  const std::size_t ni = isotropic.length.size(), ns = shear.length.size();
  std::vector<double> aff_iso(ni), aff_n(ns), aff_t(ns), dt(ns);
  for (std::size_t c = 0; c < ni; ++c) aff_iso[c] = isotropic.length[c];
  for (std::size_t c = 0; c < ns; ++c) {
    aff_n[c] = shear.length[c] * std::cos(2.0 * shear.theta[c]);
    aff_t[c] = -shear.length[c] * std::sin(2.0 * shear.theta[c]);
    dt[c] = shear.fluct_t_u[c] + shear.fluct_t_w[c];
  }
  return {ratio_histogram(isotropic.fluct_n, aff_iso, bins, lo, hi),
          ratio_histogram(shear.fluct_n, aff_n, bins, lo, hi),
          ratio_histogram(dt, aff_t, bins, lo, hi)};
}

}  // namespace granmod::analysis
