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
  // Low-order parts of the centres (core/compensated.hpp): the centre is (x + x_low, y + y_low).
  // Empty for plain double centres. Near jamming at large N a static state needs more digits
  // than a double holds (docs/dem.md, "Limits"); the precise polish of frictionless equilibria
  // (preparation/newton_relax.hpp) writes them and the data files keep them (21 digits).
  std::vector<double> x_low, y_low;

  std::size_t size() const { return radius.size(); }
  bool empty() const { return radius.empty(); }
  void resize(std::size_t n);
  void reserve(std::size_t n);
  /// Appends one particle; rotation 0.
  void push_back(std::int64_t pid, double r, double px, double py, double rho = 1.0);

  bool has_low_parts() const { return !x_low.empty(); }
  /// Zero low parts (if there are none yet), so that the centres can be moved compensated.
  void add_low_parts();
  void clear_low_parts();
  /// Moves centre i by d, compensated when there are low parts.
  void displace(std::size_t i, core::Vec2 d);
  /// Every compensated centre rounded to long double precision (core::round_to_long_double),
  /// the precision the text formats keep.
  void round_low_parts_to_long_double();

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

/// Centres are at most this many cell lengths (fractional coordinates) from the origin: beyond,
/// a double holds no digit of the place in the cell.
inline constexpr double kMaxCellLengths = 4503599627370496.0;  // 2^52

/// Checks radii (normal positive doubles), positions (finite, fewer than kMaxCellLengths cell
/// lengths from the origin), densities (finite, positive), ids (unique), that the cell is wider
/// than the largest diameter and that no two centres coincide.
/// Throws InputError naming the offending particle id; `where` prefixes the message (e.g. a
/// file name).
void validate(const Packing& packing, const char* where);
/// Throws InputError when two centres coincide (within 1e-12 of the cell's sides, periodically).
void check_distinct_centres(const Packing& packing, const char* where);

double total_particle_area(const Particles& particles);
double area_fraction(const Packing& packing);
double mean_diameter(const Particles& particles);
double max_radius(const Particles& particles);

/// Branch vector x_j + h s - x_i (DESIGN.md section 2), from the compensated centres when the
/// particles have low parts (then exact to ~ulp(|l|)).
core::Vec2 branch_vector(const Packing& packing, std::size_t i, std::size_t j, core::ImageShift s);

/// Wraps every centre into the cell parallelogram (by whole cell vectors, compensated when
/// there are low parts).
void wrap_positions(Packing& packing);
/// Applies the affine strain E to the cell and to every centre (DESIGN.md section 2). The
/// mapped centres are plain doubles (low parts dropped).
void apply_affine_strain(Packing& packing, const core::Mat2& strain);

}  // namespace granmod::packing
