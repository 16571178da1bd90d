#include "granmod/packing/random_gas.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/core/random.hpp"

namespace granmod::packing {

namespace {

/// Grid of placed disks for overlap checks during placement.
class PlacementGrid {
 public:
  PlacementGrid(const core::Cell& cell, double bin)
      : cell_(cell),
        na_(std::max<long>(1, static_cast<long>(cell.h().xx / bin))),
        nb_(std::max<long>(1, static_cast<long>(cell.h().yy / bin))),
        bins_(static_cast<std::size_t>(na_ * nb_)) {}

  bool overlaps(core::Vec2 x, double r, const Particles& placed) const {
    const auto [ia, ib] = bin_of(x);
    for (long da = -1; da <= 1; ++da) {
      for (long db = -1; db <= 1; ++db) {
        const std::size_t b = index((ia + da + na_) % na_, (ib + db + nb_) % nb_);
        for (std::uint32_t j : bins_[b]) {
          const core::Vec2 d = cell_.minimum_image_fast(placed.position(j) - x).d;
          const double reach = r + placed.radius[j];
          if (core::norm2(d) < reach * reach) return true;
        }
      }
    }
    return false;
  }
  void insert(core::Vec2 x, std::uint32_t j) {
    const auto [ia, ib] = bin_of(x);
    bins_[index(ia, ib)].push_back(j);
  }

 private:
  std::pair<long, long> bin_of(core::Vec2 x) const {
    const core::Vec2 s = cell_.to_fractional(x);
    return {std::min(na_ - 1, static_cast<long>(s.x * static_cast<double>(na_))),
            std::min(nb_ - 1, static_cast<long>(s.y * static_cast<double>(nb_)))};
  }
  std::size_t index(long a, long b) const { return static_cast<std::size_t>(a * nb_ + b); }

  core::Cell cell_;
  long na_, nb_;
  std::vector<std::vector<std::uint32_t>> bins_;
};

}  // namespace

Packing random_gas(const GasParameters& params) {
  if (params.particles < 2) throw InputError("a packing needs at least 2 particles");
  if (!(params.area_fraction > 0.0 && params.area_fraction < 0.7)) {
    throw InputError(
        fmt::format("gas area fraction must lie in (0, 0.7) for random placement, got {}",
                    params.area_fraction));
  }
  if (!(params.aspect_ratio > 0.0) || !std::isfinite(params.aspect_ratio)) {
    throw InputError(fmt::format("aspect ratio must be positive, got {}", params.aspect_ratio));
  }
  if (!(params.density > 0.0) || !std::isfinite(params.density)) {
    throw InputError(fmt::format("density must be positive, got {}", params.density));
  }
  const std::vector<double> radii =
      sample_lognormal_radii(params.particles, params.radii, params.seed);
  double disk_area = 0.0;
  for (double r : radii) disk_area += std::numbers::pi * r * r;
  const double cell_area = disk_area / params.area_fraction;
  if (!(std::isnormal(cell_area) &&
        std::isnormal(disk_area / static_cast<double>(params.particles)))) {
    throw InputError(fmt::format(
        "the cell area of {} disks of mean diameter {:.3g} ({:.3g}) is outside the range of a "
        "double: choose units where the mean diameter is near 1",
        params.particles, params.radii.mean_diameter, cell_area));
  }
  const double lx = std::sqrt(cell_area / params.aspect_ratio);
  const double ly = cell_area / lx;

  Packing packing;
  packing.cell = core::Cell::rectangle(lx, ly);
  const double rmax = *std::max_element(radii.begin(), radii.end());
  if (packing.cell.min_width() <= 4.0 * rmax) {
    throw InputError(fmt::format(
        "too few particles for these radii: the cell (width {:.3g}) must be wider than twice "
        "the largest diameter ({:.3g}); use more particles or a smaller radius CV",
        packing.cell.min_width(), 2.0 * rmax));
  }
  Particles& parts = packing.particles;
  parts.resize(params.particles);
  std::vector<std::uint32_t> order(params.particles);
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return radii[a] > radii[b]; });

  const core::RandomStream stream(params.seed, core::StreamPurpose::placement);
  PlacementGrid grid(packing.cell, 2.0 * rmax);
  Particles placed;  // in placement order, for the grid
  placed.reserve(params.particles);
  for (std::uint32_t i : order) {
    bool done = false;
    for (std::size_t k = 0; k < params.max_attempts && !done; ++k) {
      const core::Vec2 s{stream.uniform(i, 2 * k), stream.uniform(i, 2 * k + 1)};
      const core::Vec2 x = packing.cell.to_cartesian(s);
      if (grid.overlaps(x, radii[i], placed)) continue;
      grid.insert(x, static_cast<std::uint32_t>(placed.size()));
      placed.push_back(static_cast<std::int64_t>(i) + 1, radii[i], x.x, x.y);
      parts.id[i] = static_cast<std::int64_t>(i) + 1;
      parts.radius[i] = radii[i];
      parts.set_position(i, x);
      parts.rotation[i] = 0.0;
      parts.density[i] = params.density;
      done = true;
    }
    if (!done) {
      throw InputError(fmt::format(
          "area fraction {} is too high for random placement: disk {} of {} found no free spot "
          "in {} attempts (use a lower area fraction; preparation compresses the gas anyway)",
          params.area_fraction, placed.size() + 1, params.particles, params.max_attempts));
    }
  }
  return packing;
}

}  // namespace granmod::packing
