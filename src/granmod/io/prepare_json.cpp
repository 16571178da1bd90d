#include "granmod/io/prepare_json.hpp"

#include "granmod/io/info_json.hpp"

namespace granmod::io {

Json prepare_report_json(const preparation::PrepareResult& r, double target) {
  const dem::EquilibriumReport& e = r.report;
  Json j;
  j["reached"] = r.reached;
  j["message"] = r.message;
  j["target_coordination"] = target;
  j["route"] = preparation::route_name(r.route);
  j["friction"] = r.friction;
  j["kn"] = r.law.kn;
  j["kt"] = r.law.kt;
  j["pressure"] = e.pressure;
  j["stress"] = mat2_json(e.stress);
  j["area_fraction"] = e.geometry.area_fraction;
  j["coordination_all"] = e.geometry.coordination_all;
  j["coordination_load_bearing"] = e.geometry.coordination_load_bearing;
  j["particles"] = e.geometry.particles;
  j["contacts"] = e.geometry.contacts;
  j["rattlers"] = e.geometry.rattlers;
  j["max_force_over_mean_contact_force"] = e.max_force_ratio;
  j["max_moment_over_mean_contact_force"] = e.max_moment_ratio;
  j["kinetic_energy"] = e.kinetic_energy;
  j["sliding_contacts"] = e.sliding_contacts;
  j["fire_steps"] = r.steps;
  j["preconditioned_steps"] = r.preconditioned_steps;
  j["factorisations"] = r.factorisations;
  j["refine_iterations"] = r.refine_iterations;
  j["compensated_centres"] = r.packing.particles.has_low_parts();
  j["seconds"] = r.seconds;
  j["resumed"] = r.resumed;  // went on from a progress file
  j["resumed_trials"] = r.resumed_trials;
  Json trials = Json::array();
  for (const preparation::PrepareTrial& t : r.trials) {
    trials.push_back({{"area_fraction", t.area_fraction},
                      {"coordination_load_bearing", t.gamma_lb},
                      {"pressure", t.pressure},
                      {"friction", t.friction},
                      {"steps", t.steps},
                      {"newton_iterations", t.newton_iterations},
                      {"preconditioned_steps", t.preconditioned_steps},
                      {"factorisations", t.factorisations},
                      {"seconds", t.seconds},
                      {"jammed", t.jammed},
                      {"stage", t.stage},
                      {"residual", t.residual},
                      {"stopped_by", t.stopped_by}});
  }
  j["trials"] = std::move(trials);
  return j;
}

}  // namespace granmod::io
