#pragma once
// The DEM state as plain data (DESIGN.md section 5): particles (structure of arrays), the cell
// and its rate, the Verlet list with the contact springs, the step counter. Steps are functions
// that take a State&; observers get a const State&. Everything that influences the trajectory is
// here, so a checkpoint of a State resumes bitwise (checkpoint.hpp).
//
// Kinematics in a deforming cell: the cell moves with the velocity gradient L (h' = L h). Centre
// velocities v are relative to the affine flow L x (peculiar velocities): a drift moves x by
// v dt and then maps cell and centres by (I + L dt). The relative velocity of a contact gains
// the affine part L l (DESIGN.md section 2: u^q - u^p = E l + v^q - v^p).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmod/core/cell.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::dem {

/// Loops over fewer particles than this run on one thread (the result is the same either way;
/// waking threads for tiny systems only costs time).
inline constexpr std::ptrdiff_t kParallelThreshold = 4096;

/// Half Verlet list with history, rows by particle (CSR): pairs (i, j[k]) for k in
/// [row_start[i], row_start[i+1]), i < j, j ascending. The image of j is x_j + h shift.
struct VerletList {
  std::vector<std::uint32_t> row_start;  // size N + 1
  std::vector<std::uint32_t> j;
  std::vector<std::uint8_t> shift_index;  // into shifts
  std::vector<core::ImageShift> shifts;   // distinct image shifts (h basis)
  std::vector<double> spring;             // tangential spring per pair (0 when apart)
  std::vector<double> rest;               // bonded rest overlaps (empty unless bonded)
  std::vector<double> ref_x, ref_y;       // centres at the last build
  core::Mat2 ref_h;                       // cell at the last build
  double skin = 0.0;
  bool frozen = false;  // bonded: the list never changes
  std::uint64_t builds = 0;
  // Derived from the above (rebuilt with it, index_columns): the first particle of each pair
  // (pair_i[k] = the row of pair k) and its shift index widened (pair_shift[k] = shift_index[k])
  // for the flat pair loop, and the pairs where each particle is the second one, pairs
  // col_pair[k] for k in [col_start[q], col_start[q+1]), ascending.
  std::vector<std::uint32_t> pair_i;
  std::vector<std::int32_t> pair_shift;
  std::vector<std::uint32_t> col_start, col_pair;

  std::size_t size() const { return j.size(); }
};

struct State {
  // particles
  std::vector<std::int64_t> id;
  std::vector<double> radius, density;
  std::vector<double> x, y, rotation;
  std::vector<double> vx, vy, omega;          // peculiar velocities, angular velocities (ccw)
  std::vector<double> fx, fy, torque;         // forces of the last evaluation
  std::vector<double> inv_mass, inv_inertia;  // derived from radius and density
  // cell
  core::Cell cell = core::Cell::rectangle(1.0, 1.0);
  core::Mat2 strain_rate;  // L = h' h^-1
  core::Mat2 stress;       // sym Love-Weber stress of the last evaluation
  // history
  VerletList list;
  std::int64_t step = 0;
  double time = 0.0;
  bool forces_valid = false;  // fx, fy, torque belong to the current positions

  std::size_t size() const { return radius.size(); }
  double mass(std::size_t i) const;
  double inertia(std::size_t i) const { return 0.5 * mass(i) * radius[i] * radius[i]; }
};

/// A state at rest from a packing (no contacts, zero velocities, zero cell rate).
State state_from_packing(const packing::Packing& packing);
/// The packing of a state (positions, radii, rotations, densities, cell; ids kept).
packing::Packing to_packing(const State& state);

/// Recomputes inv_mass and inv_inertia from radius and density.
void refresh_masses(State& state);

/// Half kick of particle i: v += h (F/m - g_b v), w += h (T/I - g_b w) (velocity Verlet with a
/// viscous background g_b). The one definition, for every pass that kicks.
[[gnu::always_inline]] inline void half_kick_one(State& s, std::size_t i, double h, double gb) {
  s.vx[i] += h * (s.fx[i] * s.inv_mass[i] - gb * s.vx[i]);
  s.vy[i] += h * (s.fy[i] * s.inv_mass[i] - gb * s.vy[i]);
  s.omega[i] += h * (s.torque[i] * s.inv_inertia[i] - gb * s.omega[i]);
}

/// True when every centre, velocity and angular velocity is finite (a run that blew up, e.g.
/// with too large a time step, is not).
bool is_finite(const State& state);

/// Kinetic energy (translation + rotation, peculiar velocities).
double kinetic_energy(const State& state);
/// Total linear momentum and angular momentum about the origin (sum m x cross v + I w).
core::Vec2 momentum(const State& state);
double angular_momentum(const State& state);

/// Permutes every per-particle array: new index k holds old particle order[k].
void permute_particles(State& state, const std::vector<std::uint32_t>& order);

}  // namespace granmod::dem
