#pragma once
// O(N) cell-list neighbour search in a periodic, possibly strongly tilted cell.
//
// Bins are parallelograms of the cell's reduced basis (see core::Cell): n_a = floor(w_a / r_c)
// bins along each reduced direction, where w_a is the perpendicular width. A pair closer than
// r_c differs by at most one bin in each direction, so the 3x3 stencil of (bin, wrap) neighbours
// finds it; with fewer than 3 bins the stencil's entries are still distinct (bin, image) pairs,
// so every periodic image within r_c is found exactly once. Requires r_c < min_width / 2, which
// makes the image within r_c unique.
//
// Pairs are reported when |d| < R_i + R_j + gap (radius-aware: contacts, Verlet lists with a
// skin); the bins use r_c = 2 max(R) + gap. A plain distance search is R = 0, gap = cutoff.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmod/core/cell.hpp"

namespace granmod::packing {

class CellList {
 public:
  /// Bins disks (x[i], y[i]) of radius[i] for pairs with |d| < R_i + R_j + gap. Throws
  /// InputError if the cell is narrower than twice the bin cutoff 2 max(R) + gap.
  CellList(const core::Cell& cell, const std::vector<double>& x, const std::vector<double>& y,
           const std::vector<double>& radius, double gap);
  /// Points, for pairs closer than `cutoff`.
  CellList(const core::Cell& cell, const std::vector<double>& x, const std::vector<double>& y,
           double cutoff);

  /// Calls f(i, j, d, shift) once for every unordered pair i < j with |d| < R_i + R_j + gap,
  /// where d = x_j + h shift - x_i is the minimum image. Deterministic order.
  template <class F>
  void for_each_pair(F&& f) const {
    for_each_pair_in_rows(0, na_, f);
  }
  /// The same for the pairs whose first bin lies in rows [row_begin, row_end) of the n_a rows
  /// (bins_a()): disjoint row ranges give disjoint pairs, e.g. for a parallel search.
  template <class F>
  void for_each_pair_in_rows(std::size_t row_begin, std::size_t row_end, F&& f) const;

  std::size_t bins_a() const { return na_; }
  std::size_t bins_b() const { return nb_; }

 private:
  void build(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<double>* radius, double cutoff);

  core::Cell cell_;
  double gap_;
  std::size_t na_ = 1, nb_ = 1;
  std::vector<std::uint32_t> start_;  // bin b holds order_[start_[b] .. start_[b+1])
  std::vector<std::uint32_t> order_;  // particle indices sorted by bin
  std::vector<double> wx_, wy_;       // wrapped positions, in sorted order
  std::vector<double> wr_;            // radii (0 for a point search), in sorted order
  // Reduced-basis shift taking x_i to its wrapped copy, in 64 bits (a centre may lie billions
  // of cell lengths out; only the differences of a pair are small).
  struct WrapCount {
    std::int64_t a = 0, b = 0;
  };
  std::vector<WrapCount> wrap_count_;
};

template <class F>
void CellList::for_each_pair_in_rows(std::size_t row_begin, std::size_t row_end, F&& f) const {
  const core::Mat2& r = cell_.reduced();
  const long na = static_cast<long>(na_), nb = static_cast<long>(nb_);
  for (long ia = static_cast<long>(row_begin); ia < static_cast<long>(std::min(row_end, na_));
       ++ia) {
    for (long ib = 0; ib < nb; ++ib) {
      const std::size_t bin = static_cast<std::size_t>(ia * nb + ib);
      for (int da = -1; da <= 1; ++da) {
        long ja = ia + da;
        int wa = 0;
        if (ja < 0) {
          ja += na;
          wa = -1;
        } else if (ja >= na) {
          ja -= na;
          wa = 1;
        }
        for (int db = -1; db <= 1; ++db) {
          long jb = ib + db;
          int wb = 0;
          if (jb < 0) {
            jb += nb;
            wb = -1;
          } else if (jb >= nb) {
            jb -= nb;
            wb = 1;
          }
          const std::size_t other = static_cast<std::size_t>(ja * nb + jb);
          const core::Vec2 image = r * core::Vec2{double(wa), double(wb)};
          for (std::uint32_t s = start_[bin]; s < start_[bin + 1]; ++s) {
            const double xi = wx_[s] - image.x, yi = wy_[s] - image.y;
            const double reach_i = wr_[s] + gap_;
            // Bins are contiguous in slot order, so keeping slot t > s visits every unordered
            // pair (and every distinct periodic image of it) exactly once.
            const std::uint32_t first = std::max(start_[other], s + 1);
            for (std::uint32_t t = first; t < start_[other + 1]; ++t) {
              const double dx = wx_[t] - xi, dy = wy_[t] - yi;
              const double reach = reach_i + wr_[t];
              if (dx * dx + dy * dy >= reach * reach) continue;
              // x_j + R(sj) - (x_i + R(si)) + R(image): shifts from wrapping and the image,
              // in the reduced basis R, then in the h basis (small: the pair is close).
              const WrapCount si = wrap_count_[s], sj = wrap_count_[t];
              const core::ImageShift st = cell_.reduced_to_h(static_cast<int>(sj.a - si.a + wa),
                                                             static_cast<int>(sj.b - si.b + wb));
              const std::uint32_t i = order_[s], j = order_[t];
              if (i < j) {
                f(i, j, core::Vec2{dx, dy}, st);
              } else {
                f(j, i, core::Vec2{-dx, -dy}, core::ImageShift{-st.na, -st.nb});
              }
            }
          }
        }
      }
    }
  }
}

}  // namespace granmod::packing
