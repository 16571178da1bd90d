#pragma once
// The `info` object of DESIGN.md section 3: exactly its keys first, in its order (particles,
// contacts, rattlers, load_bearing_contacts, coordination_all, coordination_load_bearing, area,
// area_fraction, pressure, mean_diameter, branch_mean_over_diameter,
// branch_sq_mean_over_diameter_sq), then extras (load_bearing_particles,
// number_density_load_bearing, fabric, fabric_anisotropy, orientation_density, stress,
// stress_asymmetry, kn).
#include "granmod/io/json_output.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/stress.hpp"

namespace granmod::io {

/// `stress` is the overlap-spring stress with normal stiffness `kn` (tension positive);
/// pressure = -tr(sigma)/2, compression positive.
Json info_json(const packing::GeometryStats& stats, const packing::StressSum& stress, double kn);

/// A 2x2 tensor as [[xx, xy], [yx, yy]].
Json mat2_json(const core::Mat2& m);

}  // namespace granmod::io
