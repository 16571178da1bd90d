#pragma once
// Group averages over equally oriented contacts (the paper's overbars; DESIGN.md section 2):
// equal-width bins of [0, pi), 18 by default. One function for every solution and theory.
#include <cstddef>
#include <span>
#include <vector>

namespace granmod::analysis {

struct GroupAverage {
  std::vector<double> centre;  // bin centres (b + 1/2) pi / bins
  std::vector<double> mean;    // weighted mean of the values in each bin (0 where empty)
  std::vector<double> weight;  // total weight in each bin (the count for unit weights)
  std::size_t bins() const { return centre.size(); }
};

/// Bin of an orientation: theta is folded into [0, pi) first. Throws InputError for a
/// non-finite theta or no bins.
std::size_t orientation_bin(double theta, std::size_t bins);

/// Weighted averages of `values` over the orientation bins of `theta`; `weights` empty means
/// unit weights. Throws InputError for bins == 0 or mismatched lengths.
GroupAverage group_average(std::span<const double> theta, std::span<const double> values,
                           std::size_t bins = 18, std::span<const double> weights = {});

/// Least-squares slope through the origin of y against x over the bins with positive weight,
/// every bin counting once (the paper's fit of bin averages): sum x y / sum x^2.
double bin_slope(const GroupAverage& y, std::span<const double> x);

}  // namespace granmod::analysis
