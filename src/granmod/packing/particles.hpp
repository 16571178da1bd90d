#pragma once
// Particles as a structure of arrays (DESIGN.md section 1). Disks of unit thickness:
// mass m = rho pi R^2, moment of inertia I = m R^2 / 2 (DESIGN.md section 2).
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "granmod/core/cell.hpp"

namespace granmod::packing {

struct Particles {
  std::vector<std::int64_t> id;  // user-visible ids (kept through file round trips)
  std::vector<double> radius;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> rotation;  // accumulated rotation angle, counter-clockwise positive
  std::vector<double> density;   // area density rho (mass per unit area)

  std::size_t size() const { return radius.size(); }
  bool empty() const { return radius.empty(); }
  void resize(std::size_t n);
  void reserve(std::size_t n);
  /// Appends one particle; rotation 0.
  void push_back(std::int64_t pid, double r, double px, double py, double rho = 1.0);

  core::Vec2 position(std::size_t i) const { return {x[i], y[i]}; }
  void set_position(std::size_t i, core::Vec2 p) {
    x[i] = p.x;
    y[i] = p.y;
  }
  double mass(std::size_t i) const { return density[i] * std::numbers::pi * radius[i] * radius[i]; }
  double inertia(std::size_t i) const { return 0.5 * mass(i) * radius[i] * radius[i]; }
};

/// A periodic packing: the cell and its particles.
struct Packing {
  core::Cell cell = core::Cell::rectangle(1.0, 1.0);
  Particles particles;
};

/// Checks radii (finite, positive), positions (finite), densities (finite, positive), ids
/// (unique) and that the cell is wider than the largest diameter. Throws InputError naming the
/// offending particle id; `where` prefixes the message (e.g. a file name).
void validate(const Packing& packing, const char* where);

double total_particle_area(const Particles& particles);
double area_fraction(const Packing& packing);
double mean_diameter(const Particles& particles);
double max_radius(const Particles& particles);

/// Wraps every centre into the cell parallelogram.
void wrap_positions(Packing& packing);
/// Applies the affine strain E to the cell and to every centre (DESIGN.md section 2).
void apply_affine_strain(Packing& packing, const core::Mat2& strain);

}  // namespace granmod::packing
