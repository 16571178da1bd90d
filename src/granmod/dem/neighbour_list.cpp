#include "granmod/dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/packing/cell_list.hpp"

namespace granmod::dem {

namespace {

struct CarriedSpring {
  std::uint32_t a, b;
  double spring;
  friend bool operator<(const CarriedSpring& u, const CarriedSpring& v) {
    return std::tie(u.a, u.b) < std::tie(v.a, v.b);
  }
};

/// Springs of the old list that are non-zero, with indices mapped through new_index.
std::vector<CarriedSpring> carried_springs(const VerletList& list,
                                           const std::vector<std::uint32_t>* new_index) {
  std::vector<CarriedSpring> out;
  if (list.row_start.empty()) return out;
  const std::size_t n = list.row_start.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      if (list.spring[k] == 0.0) continue;
      std::uint32_t a = static_cast<std::uint32_t>(i), b = list.j[k];
      if (new_index) {
        a = (*new_index)[a];
        b = (*new_index)[b];
      }
      if (a > b) std::swap(a, b);
      out.push_back({a, b, list.spring[k]});
    }
  }
  // Without a new numbering the rows come in order with j ascending: sorted already.
  if (!std::is_sorted(out.begin(), out.end())) std::sort(out.begin(), out.end());
  return out;
}

double max_radius(const State& s) {
  double m = 0.0;
  for (double r : s.radius) m = std::max(m, r);
  return m;
}

void wrap_centred(State& s) {
  const core::Mat2& h = s.cell.h();
  const core::Mat2& hi = s.cell.h_inverse();
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    core::Vec2 f = hi * core::Vec2{s.x[i], s.y[i]};
    f.x -= std::floor(f.x + 0.5);
    f.y -= std::floor(f.y + 0.5);
    const core::Vec2 w = h * f;
    s.x[i] = w.x;
    s.y[i] = w.y;
  }
}

constexpr std::size_t kSearchChunks = 64;  // chunks of bin rows of the pair search

void build_with_map(State& s, double skin, const std::vector<std::uint32_t>* new_index) {
  VerletList& list = s.list;
  if (list.frozen) return;
  if (!(skin >= 0.0) || !std::isfinite(skin)) {
    throw InputError(fmt::format("neighbour list: invalid skin {}", skin));
  }
  const std::vector<CarriedSpring> carried = carried_springs(list, new_index);
  wrap_centred(s);
  const std::size_t n = s.size();
  const double rmax = max_radius(s);
  const packing::CellList cells(s.cell, s.x, s.y, 2.0 * rmax + skin);

  struct Raw {
    std::uint32_t i, j;
    core::ImageShift shift;
  };
  // The search in fixed chunks of bin rows, concatenated in order: the same pairs in the same
  // order as one serial sweep, for any thread count.
  const double* r = s.radius.data();
  const std::size_t rows = cells.bins_a();
  const std::size_t chunks = std::min<std::size_t>(rows, kSearchChunks);
  const std::size_t rows_per_chunk = (rows + chunks - 1) / chunks;
  std::vector<std::vector<Raw>> found(chunks);
  const auto nc = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel for schedule(dynamic) if (static_cast <std::ptrdiff_t>(n) > kParallelThreshold)
  for (std::ptrdiff_t c = 0; c < nc; ++c) {
    std::vector<Raw>& out = found[static_cast<std::size_t>(c)];
    out.reserve(4 * n / chunks + 16);
    const std::size_t first = static_cast<std::size_t>(c) * rows_per_chunk;
    cells.for_each_pair_in_rows(
        first, first + rows_per_chunk,
        [&](std::uint32_t i, std::uint32_t j, core::Vec2 d, core::ImageShift sh) {
          const double reach = r[i] + r[j] + skin;
          if (core::norm2(d) < reach * reach) out.push_back({i, j, sh});
        });
  }

  // CSR by i (a counting sort over the chunks in order), j ascending within a row.
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const std::vector<Raw>& f : found) {
    for (const Raw& p : f) ++start[p.i + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  std::vector<Raw> sorted(start[n]);
  for (const std::vector<Raw>& f : found) {
    for (const Raw& p : f) sorted[fill[p.i]++] = p;
  }
  const auto rows_n = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (rows_n > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < rows_n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::sort(sorted.begin() + start[i], sorted.begin() + start[i + 1],
              [](const Raw& a, const Raw& b) { return a.j < b.j; });
  }

  list.row_start = std::move(start);
  list.j.resize(sorted.size());
  list.shift_index.resize(sorted.size());
  list.spring.assign(sorted.size(), 0.0);
  list.rest.clear();
  list.shifts.clear();
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    list.j[k] = sorted[k].j;
    const auto it = std::find(list.shifts.begin(), list.shifts.end(), sorted[k].shift);
    if (it == list.shifts.end()) {
      if (list.shifts.size() >= 255) throw ComputeError("neighbour list: too many image shifts");
      list.shifts.push_back(sorted[k].shift);
      list.shift_index[k] = static_cast<std::uint8_t>(list.shifts.size() - 1);
    } else {
      list.shift_index[k] = static_cast<std::uint8_t>(it - list.shifts.begin());
    }
  }
  const auto nk = static_cast<std::ptrdiff_t>(carried.size());
#pragma omp parallel for schedule(static) if (nk > kParallelThreshold)
  for (std::ptrdiff_t q = 0; q < nk; ++q) {
    const CarriedSpring& c = carried[static_cast<std::size_t>(q)];
    const auto first = list.j.begin() + list.row_start[c.a];
    const auto last = list.j.begin() + list.row_start[c.a + 1];
    const auto it = std::lower_bound(first, last, c.b);
    if (it != last && *it == c.b) {
      list.spring[static_cast<std::size_t>(it - list.j.begin())] = c.spring;
    }
  }
  index_columns(list, n);
  list.ref_x = s.x;
  list.ref_y = s.y;
  list.ref_h = s.cell.h();
  list.skin = skin;
  ++list.builds;
}

/// 2D Hilbert index of (x, y) on a 2^order grid (Hamilton's iterative form).
std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int order) {
  std::uint64_t d = 0;
  for (std::uint32_t s = 1u << (order - 1); s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) > 0 ? 1u : 0u;
    const std::uint32_t ry = (y & s) > 0 ? 1u : 0u;
    d += static_cast<std::uint64_t>(s) * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace

void index_columns(VerletList& list, std::size_t n) {
  list.col_start.assign(n + 1, 0);
  for (std::uint32_t q : list.j) ++list.col_start[q + 1];
  std::partial_sum(list.col_start.begin(), list.col_start.end(), list.col_start.begin());
  std::vector<std::uint32_t> fill(list.col_start.begin(), list.col_start.end() - 1);
  list.col_pair.resize(list.j.size());
  for (std::size_t k = 0; k < list.j.size(); ++k) {
    list.col_pair[fill[list.j[k]]++] = static_cast<std::uint32_t>(k);
  }
  list.pair_i.resize(list.j.size());
  const auto rows = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (rows > kParallelThreshold)
  for (std::ptrdiff_t ii = 0; ii < rows; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      list.pair_i[k] = static_cast<std::uint32_t>(i);
    }
  }
  list.pair_shift.assign(list.shift_index.begin(), list.shift_index.end());
}

void build_list(State& state, double skin) {
  build_with_map(state, skin, nullptr);
}

RebuildCheck rebuild_check(const State& s) {
  const VerletList& list = s.list;
  RebuildCheck c;
  c.decided = true;
  if (list.frozen) return c;
  c.rebuild = true;
  if (list.row_start.size() != s.size() + 1) return c;
  c.a = s.cell.h() * list.ref_h.inverse();
  const core::Mat2 e = c.a - core::Mat2::identity();
  const double affine = std::sqrt(e.xx * e.xx + e.xy * e.xy + e.yx * e.yx + e.yy * e.yy) *
                        (2.0 * max_radius(s) + list.skin);
  if (affine >= list.skin) return c;
  const double allowed = 0.5 * (list.skin - affine);
  c.allowed2 = allowed * allowed;
  c.ref_x = list.ref_x.data();
  c.ref_y = list.ref_y.data();
  c.decided = false;
  c.rebuild = false;
  return c;
}

bool needs_rebuild(const State& s) {
  const RebuildCheck c = rebuild_check(s);
  if (c.decided) return c.rebuild;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (c.moved(s.x[i], s.y[i], i)) return true;
  }
  return false;
}

std::vector<std::uint32_t> hilbert_order(const State& s) {
  const int order = 16;
  const double scale = static_cast<double>(1u << order);
  const core::Mat2& hi = s.cell.h_inverse();
  std::vector<std::uint64_t> key(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    core::Vec2 f = hi * core::Vec2{s.x[i], s.y[i]};
    f.x -= std::floor(f.x);
    f.y -= std::floor(f.y);
    const auto gx = static_cast<std::uint32_t>(std::min(scale - 1.0, f.x * scale));
    const auto gy = static_cast<std::uint32_t>(std::min(scale - 1.0, f.y * scale));
    key[i] = hilbert_index(gx, gy, order);
  }
  std::vector<std::uint32_t> ord(s.size());
  std::iota(ord.begin(), ord.end(), 0u);
  std::stable_sort(ord.begin(), ord.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return ord;
}

void reorder_particles(State& s) {
  if (s.list.frozen) return;
  const std::vector<std::uint32_t> ord = hilbert_order(s);
  std::vector<std::uint32_t> new_index(ord.size());
  for (std::size_t k = 0; k < ord.size(); ++k) new_index[ord[k]] = static_cast<std::uint32_t>(k);
  permute_particles(s, ord);
  const double skin = s.list.skin;
  build_with_map(s, skin, &new_index);
}

void freeze_bonds(State& s, bool keep_prestress) {
  VerletList& list = s.list;
  if (list.row_start.size() != s.size() + 1) build_list(s, 0.0);
  const std::size_t n = s.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  std::vector<std::uint32_t> j;
  std::vector<std::uint8_t> sh;
  std::vector<double> spring, rest;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t q = list.j[k];
      const core::Vec2 sv = s.cell.shift_vector(list.shifts[list.shift_index[k]]);
      const double dx = s.x[q] + sv.x - s.x[i], dy = s.y[q] + sv.y - s.y[i];
      const double overlap = s.radius[i] + s.radius[q] - std::sqrt(dx * dx + dy * dy);
      if (!(overlap > 0.0)) continue;
      j.push_back(q);
      sh.push_back(list.shift_index[k]);
      spring.push_back(keep_prestress ? list.spring[k] : 0.0);
      rest.push_back(keep_prestress ? 0.0 : overlap);
    }
    start[i + 1] = static_cast<std::uint32_t>(j.size());
  }
  list.row_start = std::move(start);
  list.j = std::move(j);
  list.shift_index = std::move(sh);
  list.spring = std::move(spring);
  list.rest = std::move(rest);
  list.frozen = true;
  ++list.builds;
  index_columns(list, n);
  s.forces_valid = false;
}

}  // namespace granmod::dem
