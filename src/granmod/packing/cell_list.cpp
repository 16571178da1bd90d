#include "granmod/packing/cell_list.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::packing {

namespace {
constexpr double kMaxWrap = 4503599627370496.0;  // 2^52, as packing::kMaxCellLengths
}  // namespace

CellList::CellList(const core::Cell& cell, const std::vector<double>& x,
                   const std::vector<double>& y, const std::vector<double>& radius, double gap)
    : cell_(cell), gap_(gap) {
  if (!(gap >= 0.0)) throw InputError(fmt::format("neighbour search: invalid gap {}", gap));
  double rmax = 0.0;
  for (double r : radius) rmax = std::max(rmax, r);
  build(x, y, &radius, 2.0 * rmax + gap);
}

CellList::CellList(const core::Cell& cell, const std::vector<double>& x,
                   const std::vector<double>& y, double cutoff)
    : cell_(cell), gap_(cutoff) {
  build(x, y, nullptr, cutoff);
}

void CellList::build(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>* radius, double cutoff) {
  const core::Cell& cell = cell_;
  if (!(cutoff > 0.0) || !std::isfinite(cutoff)) {
    throw InputError(fmt::format("neighbour search: invalid cutoff {}", cutoff));
  }
  if (2.0 * cutoff >= cell.min_width()) {
    throw InputError(fmt::format(
        "neighbour search: cell too small for the contact range (cell width {} must exceed "
        "twice the cutoff {}; use more particles)",
        cell.min_width(), cutoff));
  }
  const auto widths = cell.reduced_widths();
  na_ = static_cast<std::size_t>(std::max(1.0, std::floor(widths[0] / cutoff)));
  nb_ = static_cast<std::size_t>(std::max(1.0, std::floor(widths[1] / cutoff)));
  // Keep the bin count bounded for very sparse systems.
  const std::size_t n = x.size();
  const std::size_t max_bins = 4 * n + 16;
  while (na_ * nb_ > max_bins) {
    if (na_ >= nb_) {
      na_ = (na_ + 1) / 2;
    } else {
      nb_ = (nb_ + 1) / 2;
    }
  }

  const core::Mat2& rinv = cell.reduced_inverse();
  const core::Mat2& r = cell.reduced();
  std::vector<std::uint32_t> bin_of(n);
  std::vector<core::Vec2> wrapped(n);
  std::vector<WrapCount> shift(n);
  start_.assign(na_ * nb_ + 1, 0);
  const double fa = static_cast<double>(na_), fb = static_cast<double>(nb_);
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 s = rinv * core::Vec2{x[i], y[i]};
    // the wrap counts in 64 bits: centres far from the origin (2^31 cell lengths and more)
    if (!(std::fabs(s.x) < kMaxWrap && std::fabs(s.y) < kMaxWrap)) {
      const bool finite = std::isfinite(s.x) && std::isfinite(s.y);
      throw InputError(
          fmt::format("neighbour search: centre ({}, {}) {}", x[i], y[i],
                      finite ? "is 2^52 cell lengths or more from the origin" : "is not finite"));
    }
    double ka = std::floor(s.x), kb = std::floor(s.y);
    core::Vec2 sw{s.x - ka, s.y - kb};
    if (sw.x >= 1.0) {
      sw.x = 0.0;
      ka += 1.0;
    }
    if (sw.y >= 1.0) {
      sw.y = 0.0;
      kb += 1.0;
    }
    wrapped[i] = r * sw;
    shift[i] = {-static_cast<std::int64_t>(ka), -static_cast<std::int64_t>(kb)};
    const auto ba = std::min(na_ - 1, static_cast<std::size_t>(sw.x * fa));
    const auto bb = std::min(nb_ - 1, static_cast<std::size_t>(sw.y * fb));
    bin_of[i] = static_cast<std::uint32_t>(ba * nb_ + bb);
    ++start_[bin_of[i] + 1];
  }
  for (std::size_t b = 0; b < na_ * nb_; ++b) start_[b + 1] += start_[b];
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  order_.resize(n);
  wx_.resize(n);
  wy_.resize(n);
  wrap_count_.resize(n);
  wr_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t slot = fill[bin_of[i]]++;
    order_[slot] = static_cast<std::uint32_t>(i);
    wx_[slot] = wrapped[i].x;
    wy_[slot] = wrapped[i].y;
    wrap_count_[slot] = shift[i];
    if (radius != nullptr) wr_[slot] = (*radius)[i];
  }
}

}  // namespace granmod::packing
