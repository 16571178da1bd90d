#include "granmod/dem/state.hpp"

#include <algorithm>
#include <cmath>

#include <numbers>

namespace granmod::dem {

double State::mass(std::size_t i) const {
  return density[i] * std::numbers::pi * radius[i] * radius[i];
}

State state_from_packing(const packing::Packing& packing) {
  const packing::Particles& p = packing.particles;
  State s;
  const std::size_t n = p.size();
  s.id = p.id;
  s.radius = p.radius;
  s.density = p.density;
  s.x = p.x;
  s.y = p.y;
  s.rotation = p.rotation;
  s.vx.assign(n, 0.0);
  s.vy.assign(n, 0.0);
  s.omega.assign(n, 0.0);
  s.fx.assign(n, 0.0);
  s.fy.assign(n, 0.0);
  s.torque.assign(n, 0.0);
  s.cell = packing.cell;
  refresh_masses(s);
  return s;
}

packing::Packing to_packing(const State& state) {
  packing::Packing out;
  out.cell = state.cell;
  packing::Particles& p = out.particles;
  p.id = state.id;
  p.radius = state.radius;
  p.density = state.density;
  p.x = state.x;
  p.y = state.y;
  p.rotation = state.rotation;
  return out;
}

void refresh_masses(State& s) {
  const std::size_t n = s.size();
  s.inv_mass.resize(n);
  s.inv_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.inv_mass[i] = 1.0 / s.mass(i);
    s.inv_inertia[i] = 1.0 / s.inertia(i);
  }
}

bool is_finite(const State& s) {
  const auto all_finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  return all_finite(s.x) && all_finite(s.y) && all_finite(s.vx) && all_finite(s.vy) &&
         all_finite(s.omega);
}

double kinetic_energy(const State& s) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e += 0.5 * s.mass(i) * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) +
         0.5 * s.inertia(i) * s.omega[i] * s.omega[i];
  }
  return e;
}

core::Vec2 momentum(const State& s) {
  core::Vec2 p;
  for (std::size_t i = 0; i < s.size(); ++i) p += s.mass(i) * core::Vec2{s.vx[i], s.vy[i]};
  return p;
}

double angular_momentum(const State& s) {
  double l = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    l += s.mass(i) * (s.x[i] * s.vy[i] - s.y[i] * s.vx[i]) + s.inertia(i) * s.omega[i];
  }
  return l;
}

namespace {

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

}  // namespace

void permute_particles(State& s, const std::vector<std::uint32_t>& order) {
  permute(s.id, order);
  permute(s.radius, order);
  permute(s.density, order);
  permute(s.x, order);
  permute(s.y, order);
  permute(s.rotation, order);
  permute(s.vx, order);
  permute(s.vy, order);
  permute(s.omega, order);
  permute(s.fx, order);
  permute(s.fy, order);
  permute(s.torque, order);
  permute(s.inv_mass, order);
  permute(s.inv_inertia, order);
  permute(s.list.ref_x, order);
  permute(s.list.ref_y, order);
}

}  // namespace granmod::dem
