#pragma once
// What a packing file holds: the packing and, optionally, particle velocities.
#include <optional>
#include <vector>

#include "granmod/packing/particles.hpp"

namespace granmod::io {

/// Translational and angular velocities, one entry per particle (same order as Particles).
struct Velocities {
  std::vector<double> vx, vy;
  std::vector<double> omega;  // counter-clockwise positive
  std::size_t size() const { return vx.size(); }
  void resize(std::size_t n) {
    vx.resize(n);
    vy.resize(n);
    omega.resize(n);
  }
};

struct PackingData {
  packing::Packing packing;
  std::optional<Velocities> velocities;
};

}  // namespace granmod::io
