#pragma once
// Distributions of the fluctuating relative displacements normalised by their affine parts
// (issue 5): d~_n / Delta_n^eps under the isotropic load, and d~_n / Delta_n^eps and
// d~_t / Delta_t^eps under the shear load (affine parts as in fluctuation_coefficients.hpp). A
// ratio is only taken where the affine part exceeds `min_affine` times its root mean square, so
// that contacts near the zeros of cos 2theta or sin 2theta do not flood the tails.
#include <cstddef>
#include <span>
#include <vector>

#include "granmod/analysis/fluctuation_coefficients.hpp"

namespace granmod::analysis {

struct Histogram {
  std::vector<double> edges;    // bins + 1 edges
  std::vector<double> density;  // probability density of the ratios inside [lo, hi]
  std::size_t counted = 0;      // contacts whose ratio was taken
  std::size_t outside = 0;      // of which outside [lo, hi]
  double mean = 0.0;            // mean ratio over the counted contacts
};

/// Histogram of values[c] / affine[c] over the contacts with |affine| >= min_affine * rms(affine).
Histogram ratio_histogram(std::span<const double> values, std::span<const double> affine,
                          std::size_t bins, double lo, double hi, double min_affine = 0.2);

struct FluctuationHistograms {
  Histogram isotropic_n, shear_n, shear_t;
};

/// The three distributions for one solution (unit loads), on `bins` bins of [lo, hi].
FluctuationHistograms fluctuation_histograms(const ContactFluctuations& isotropic,
                                             const ContactFluctuations& shear,
                                             std::size_t bins = 60, double lo = -3.0,
                                             double hi = 3.0);

}  // namespace granmod::analysis
