#include "granmod/packing/particles.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::packing {

void Particles::resize(std::size_t n) {
  id.resize(n);
  radius.resize(n);
  x.resize(n);
  y.resize(n);
  rotation.resize(n);
  density.resize(n, 1.0);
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
}

void validate(const Packing& packing, const char* where) {
  const Particles& p = packing.particles;
  const std::size_t n = p.size();
  if (p.id.size() != n || p.x.size() != n || p.y.size() != n || p.rotation.size() != n ||
      p.density.size() != n) {
    throw InputError(fmt::format("{}: particle arrays have inconsistent lengths", where));
  }
  if (n == 0) throw InputError(fmt::format("{}: packing has no particles", where));
  std::unordered_set<std::int64_t> seen;
  seen.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!seen.insert(p.id[i]).second) {
      throw InputError(fmt::format("{}: duplicate particle id {}", where, p.id[i]));
    }
    if (!std::isfinite(p.radius[i]) || !(p.radius[i] > 0.0)) {
      throw InputError(
          fmt::format("{}: particle {} has invalid radius {}", where, p.id[i], p.radius[i]));
    }
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) {
      throw InputError(fmt::format("{}: particle {} has a non-finite position", where, p.id[i]));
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

void wrap_positions(Packing& packing) {
  Particles& p = packing.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.set_position(i, packing.cell.wrap(p.position(i)));
}

void apply_affine_strain(Packing& packing, const core::Mat2& strain) {
  const core::Mat2 map = core::Mat2::identity() + strain;
  packing.cell = core::Cell(map * packing.cell.h());
  Particles& p = packing.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.set_position(i, map * p.position(i));
}

}  // namespace granmod::packing
