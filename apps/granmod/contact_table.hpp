#pragma once
// The per-contact table of `granmod moduli --contacts-csv` and `granmod theory --contacts-csv`
// (docs/cli.md): one row per load-bearing contact, the same columns for both, so that a script
// reads the exact, DEM and predicted fields alike: p_id, q_id, theta, length, overlap, [f0_n],
// then for each load (iso, shear) dn, dt, fluct_n, fluct_t_u, fluct_t_omega, fn, ft, each
// multiplied by `scale` (the strain magnitude the values are for). `note` (cli::output_note)
// heads the file as comment lines.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "granmod/core/vec2.hpp"
#include "granmod/io/csv.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::cli {

/// A copy of v with every value multiplied by s (a per-unit-strain field at strain s).
inline std::vector<double> scaled(const std::vector<double>& v, double s) {
  std::vector<double> out(v);
  for (double& x : out) x *= s;
  return out;
}

/// Response: per-contact dn, dt, fluct_n, fluct_t_u, fluct_t_w, fx, fy (elasticity::LoadResponse,
/// theory::PredictedResponse).
template <class Response>
void write_contact_table(const std::string& path, const std::string& note,
                         const packing::Packing& pk, const packing::ContactNetwork& net,
                         const Response& iso, const Response& shear, double scale,
                         const std::vector<double>& prestress_force = {}) {
  const std::size_t nc = net.size();
  std::vector<std::int64_t> pid(nc), qid(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    pid[c] = pk.particles.id[net.p[c]];
    qid[c] = pk.particles.id[net.q[c]];
  }
  std::vector<io::Column> cols;
  cols.push_back(io::Column::integer("p_id", std::move(pid)));
  cols.push_back(io::Column::integer("q_id", std::move(qid)));
  cols.push_back(io::Column::real("theta", net.theta));
  cols.push_back(io::Column::real("length", net.length));
  cols.push_back(io::Column::real("overlap", net.overlap));
  if (!prestress_force.empty()) cols.push_back(io::Column::real("f0_n", prestress_force));
  for (const auto& [tag, load] : {std::pair{"iso", &iso}, std::pair{"shear", &shear}}) {
    const std::string t = tag;
    std::vector<double> fn(nc), ft(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const core::Vec2 f{load->fx[c], load->fy[c]};
      fn[c] = scale * core::dot(f, net.normal(c));
      ft[c] = scale * core::dot(f, net.tangent(c));
    }
    cols.push_back(io::Column::real("dn_" + t, scaled(load->dn, scale)));
    cols.push_back(io::Column::real("dt_" + t, scaled(load->dt, scale)));
    cols.push_back(io::Column::real("fluct_n_" + t, scaled(load->fluct_n, scale)));
    cols.push_back(io::Column::real("fluct_t_u_" + t, scaled(load->fluct_t_u, scale)));
    cols.push_back(io::Column::real("fluct_t_omega_" + t, scaled(load->fluct_t_w, scale)));
    cols.push_back(io::Column::real("fn_" + t, std::move(fn)));
    cols.push_back(io::Column::real("ft_" + t, std::move(ft)));
  }
  io::write_csv(path, cols, note);
}

}  // namespace granmod::cli
