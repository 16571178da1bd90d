#include "granmod/packing/particles.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

#include "granmod/core/compensated.hpp"
#include "granmod/core/error.hpp"

namespace granmod::packing {

void Particles::resize(std::size_t n) {
  id.resize(n);
  radius.resize(n);
  x.resize(n);
  y.resize(n);
  rotation.resize(n);
  density.resize(n, 1.0);
  if (has_low_parts()) {
    x_low.resize(n, 0.0);
    y_low.resize(n, 0.0);
  }
}

void Particles::reserve(std::size_t n) {
  id.reserve(n);
  radius.reserve(n);
  x.reserve(n);
  y.reserve(n);
  rotation.reserve(n);
  density.reserve(n);
}

void Particles::push_back(std::int64_t pid, double r, double px, double py, double rho) {
  id.push_back(pid);
  radius.push_back(r);
  x.push_back(px);
  y.push_back(py);
  rotation.push_back(0.0);
  density.push_back(rho);
  if (has_low_parts()) {
    x_low.push_back(0.0);
    y_low.push_back(0.0);
  }
}

void Particles::add_low_parts() {
  if (has_low_parts() || empty()) return;
  x_low.assign(size(), 0.0);
  y_low.assign(size(), 0.0);
}

void Particles::clear_low_parts() {
  x_low.clear();
  y_low.clear();
}

void Particles::round_low_parts_to_long_double() {
  for (std::size_t i = 0; i < x_low.size(); ++i) {
    const core::TwoSum rx = core::round_to_long_double(x[i], x_low[i]);
    const core::TwoSum ry = core::round_to_long_double(y[i], y_low[i]);
    x[i] = rx.sum;
    x_low[i] = rx.error;
    y[i] = ry.sum;
    y_low[i] = ry.error;
  }
}

void Particles::displace(std::size_t i, core::Vec2 d) {
  if (!has_low_parts()) {
    x[i] += d.x;
    y[i] += d.y;
    return;
  }
  const core::TwoSum sx = core::compensated_add(x[i], x_low[i], d.x);
  const core::TwoSum sy = core::compensated_add(y[i], y_low[i], d.y);
  x[i] = sx.sum;
  x_low[i] = sx.error;
  y[i] = sy.sum;
  y_low[i] = sy.error;
}

void validate(const Packing& packing, const char* where) {
  const Particles& p = packing.particles;
  const std::size_t n = p.size();
  if (p.id.size() != n || p.x.size() != n || p.y.size() != n || p.rotation.size() != n ||
      p.density.size() != n) {
    throw InputError(fmt::format("{}: particle arrays have inconsistent lengths", where));
  }
  if (p.has_low_parts() && (p.x_low.size() != n || p.y_low.size() != n)) {
    throw InputError(fmt::format("{}: low parts of the centres have the wrong length", where));
  }
  if (n == 0) throw InputError(fmt::format("{}: packing has no particles", where));
  std::unordered_set<std::int64_t> seen;
  seen.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!seen.insert(p.id[i]).second) {
      throw InputError(fmt::format("{}: duplicate particle id {}", where, p.id[i]));
    }
    // a normal double: a subnormal radius has no reciprocal mass, time step or overlap scale
    if (!std::isnormal(p.radius[i]) || !(p.radius[i] > 0.0)) {
      throw InputError(
          fmt::format("{}: particle {} has invalid radius {}", where, p.id[i], p.radius[i]));
    }
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) ||
        (p.has_low_parts() && !(std::isfinite(p.x_low[i]) && std::isfinite(p.y_low[i])))) {
      throw InputError(fmt::format("{}: particle {} has a non-finite position", where, p.id[i]));
    }
    const core::Vec2 f = packing.cell.to_fractional({p.x[i], p.y[i]});
    if (!(std::fabs(f.x) < kMaxCellLengths && std::fabs(f.y) < kMaxCellLengths)) {
      throw InputError(fmt::format(
          "{}: particle {} has its centre ({}, {}) 2^52 cell lengths or more from the origin (no "
          "digits left for its place in the cell)",
          where, p.id[i], p.x[i], p.y[i]));
    }
    if (!std::isfinite(p.rotation[i])) {
      throw InputError(fmt::format("{}: particle {} has a non-finite rotation", where, p.id[i]));
    }
    if (!std::isfinite(p.density[i]) || !(p.density[i] > 0.0)) {
      throw InputError(
          fmt::format("{}: particle {} has invalid density {}", where, p.id[i], p.density[i]));
    }
  }
  const double dmax = 2.0 * max_radius(p);
  const double width = packing.cell.min_width();
  if (width <= dmax) {
    throw InputError(
        fmt::format("{}: cell is smaller than the largest particle (width {} <= diameter {})",
                    where, width, dmax));
  }
  check_distinct_centres(packing, where);
}

void check_distinct_centres(const Packing& packing, const char* where) {
  // Two disks on the same centre (e.g. a repeated row) leave their contact normal undefined.
  // The wrapped fractional centres are binned on a grid of kTol of the cell's sides (far below
  // any physical overlap); each disk is compared with the disks of its own and the 8
  // neighbouring bins, periodically.
  constexpr double kTol = 1e-12;
  constexpr std::int64_t kBins = 1'000'000'000'000;  // 1 / kTol
  const Particles& p = packing.particles;
  const std::size_t n = p.size();
  std::unordered_multimap<std::uint64_t, std::uint32_t> grid;
  grid.reserve(n);
  auto key = [](std::int64_t bx, std::int64_t by) {
    bx = ((bx % kBins) + kBins) % kBins;
    by = ((by % kBins) + kBins) % kBins;
    return static_cast<std::uint64_t>(bx) * 1'000'003u ^ static_cast<std::uint64_t>(by);
  };
  std::vector<core::Vec2> s(n);
  auto periodic_gap = [](double a, double b) {
    const double d = std::abs(a - b);
    return std::min(d, 1.0 - d);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 f = packing.cell.to_fractional({p.x[i], p.y[i]});
    s[i] = {f.x - std::floor(f.x), f.y - std::floor(f.y)};
    const auto bx = static_cast<std::int64_t>(s[i].x * static_cast<double>(kBins));
    const auto by = static_cast<std::int64_t>(s[i].y * static_cast<double>(kBins));
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto [lo, hi] = grid.equal_range(key(bx + dx, by + dy));
        for (auto it = lo; it != hi; ++it) {
          const std::uint32_t j = it->second;
          if (periodic_gap(s[i].x, s[j].x) <= kTol && periodic_gap(s[i].y, s[j].y) <= kTol) {
            throw InputError(fmt::format("{}: particles {} and {} have the same centre ({}, {})",
                                         where, p.id[j], p.id[i], p.x[i], p.y[i]));
          }
        }
      }
    }
    grid.emplace(key(bx, by), static_cast<std::uint32_t>(i));
  }
}

double total_particle_area(const Particles& particles) {
  double a = 0.0;
  for (double r : particles.radius) a += r * r;
  return std::numbers::pi * a;
}

double area_fraction(const Packing& packing) {
  return total_particle_area(packing.particles) / packing.cell.area();
}

double mean_diameter(const Particles& particles) {
  if (particles.empty()) return 0.0;
  double s = 0.0;
  for (double r : particles.radius) s += 2.0 * r;
  return s / static_cast<double>(particles.size());
}

double max_radius(const Particles& particles) {
  double m = 0.0;
  for (double r : particles.radius) m = std::max(m, r);
  return m;
}

core::Vec2 branch_vector(const Packing& packing, std::size_t i, std::size_t j, core::ImageShift s) {
  const Particles& p = packing.particles;
  const core::Vec2 sv = packing.cell.shift_vector(s);
  if (!p.has_low_parts()) return p.position(j) + sv - p.position(i);
  return {core::compensated_branch(p.x[j], p.x_low[j], sv.x, p.x[i], p.x_low[i]),
          core::compensated_branch(p.y[j], p.y_low[j], sv.y, p.y[i], p.y_low[i])};
}

void wrap_positions(Packing& packing) {
  Particles& p = packing.particles;
  const core::Cell& cell = packing.cell;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const core::Vec2 x = p.position(i);
    const core::Vec2 w = cell.wrap(x);
    if (!p.has_low_parts()) {
      p.set_position(i, w);
      continue;
    }
    // The whole cell vectors the wrap moved by, applied exactly (the centre keeps its digits).
    const core::Vec2 n = cell.to_fractional(w - x);
    const core::ImageShift shift{static_cast<int>(std::lround(n.x)),
                                 static_cast<int>(std::lround(n.y))};
    if (shift.na != 0 || shift.nb != 0) p.displace(i, cell.shift_vector(shift));
  }
}

void apply_affine_strain(Packing& packing, const core::Mat2& strain) {
  const core::Mat2 map = core::Mat2::identity() + strain;
  packing.cell = core::Cell(map * packing.cell.h());
  Particles& p = packing.particles;
  p.clear_low_parts();
  for (std::size_t i = 0; i < p.size(); ++i) p.set_position(i, map * p.position(i));
}

}  // namespace granmod::packing
