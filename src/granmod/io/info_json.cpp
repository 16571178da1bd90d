#include "granmod/io/info_json.hpp"

namespace granmod::io {

Json mat2_json(const core::Mat2& m) {
  return Json::array({{m.xx, m.xy}, {m.yx, m.yy}});
}

Json info_json(const packing::GeometryStats& s, const packing::StressSum& stress, double kn) {
  Json j = Json::object();
  j["particles"] = s.particles;
  j["contacts"] = s.contacts;
  j["rattlers"] = s.rattlers;
  j["load_bearing_contacts"] = s.load_bearing_contacts;
  j["coordination_all"] = s.coordination_all;
  j["coordination_load_bearing"] = s.coordination_load_bearing;
  j["area"] = s.area;
  j["area_fraction"] = s.area_fraction;
  j["pressure"] = stress.pressure() + 0.0;  // + 0.0 turns -0 into 0
  j["mean_diameter"] = s.mean_diameter;
  // Means over the load-bearing contacts: undefined (null) without any, e.g. for a gas.
  const bool contacts = s.load_bearing_contacts > 0;
  auto defined = [contacts](const auto& v) { return contacts ? Json(v) : Json(nullptr); };
  j["branch_mean_over_diameter"] = defined(s.branch_mean_over_diameter);
  j["branch_sq_mean_over_diameter_sq"] = defined(s.branch_sq_mean_over_diameter_sq);
  // Extras (DESIGN.md: more keys may be added).
  j["load_bearing_particles"] = s.load_bearing_particles;
  j["number_density_load_bearing"] = s.number_density_load_bearing;
  j["fabric"] = contacts ? mat2_json(s.fabric) : Json(nullptr);
  j["fabric_anisotropy"] = defined(s.fabric_anisotropy);
  j["orientation_density"] = defined(s.orientation_density);
  j["stress"] = mat2_json(stress.sigma);
  j["stress_asymmetry"] = stress.asymmetry;
  j["kn"] = kn;
  return j;
}

}  // namespace granmod::io
