// granmod info: a readable description of a packing (contacts, rattlers, coordination, area
// fraction, overlap-spring pressure, branch statistics, fabric), optionally as JSON and VTK.
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/vtk.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/packing/stress.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

struct InfoOptions {
  std::string packing;
  std::int64_t frame = -1;  // of a LAMMPS dump
  std::string json;
  double kn = 1.0;
  std::size_t bins = 18;
  std::string vtk;
};

void print_description(const std::string& file, const io::PackingData& data,
                       const packing::GeometryStats& s, const packing::StressSum& stress,
                       double kn) {
  const core::Mat2& h = data.packing.cell.h();
  fmt::print("packing {}\n", file);
  fmt::print("  cell h = [[{:.6g}, {:.6g}], [{:.6g}, {:.6g}]], area {:.6g}\n", h.xx, h.xy, h.yx,
             h.yy, s.area);
  fmt::print("  particles {}, mean diameter {:.6g}, area fraction {:.6g}{}\n", s.particles,
             s.mean_diameter, s.area_fraction, data.velocities ? ", with velocities" : "");
  fmt::print("  contacts {} (every pair with positive overlap), rattlers {}\n", s.contacts,
             s.rattlers);
  fmt::print("  load-bearing: {} particles, {} contacts\n", s.load_bearing_particles,
             s.load_bearing_contacts);
  fmt::print("  coordination Gamma_all {:.6g}, Gamma_lb {:.6g}, n_S (load-bearing) {:.6g}\n",
             s.coordination_all, s.coordination_load_bearing, s.number_density_load_bearing);
  fmt::print(
      "  pressure {:.6g} (overlap springs, kn = {}, compression positive), stress "
      "asymmetry {:.3g}\n",
      stress.pressure() + 0.0, kn, stress.asymmetry);
  fmt::print("  branch length: mean(l)/mean(d) {:.6g}, mean(l^2)/mean(d)^2 {:.6g}\n",
             s.branch_mean_over_diameter, s.branch_sq_mean_over_diameter_sq);
  const core::Mat2& f = s.fabric;
  fmt::print("  fabric <n n> = [[{:.4f}, {:.4f}], [{:.4f}, {:.4f}]], anisotropy {:.4f}\n", f.xx,
             f.xy, f.yx, f.yy, s.fabric_anisotropy);
  if (!s.orientation_density.empty() && s.load_bearing_contacts > 0) {
    fmt::print("  orientation density E(theta) x pi, {} bins of [0, pi):",
               s.orientation_density.size());
    for (double e : s.orientation_density) fmt::print(" {:.2f}", e * std::numbers::pi);
    fmt::print("\n");
  }
}

std::vector<io::Column> particle_fields(const io::PackingData& data,
                                        const packing::ContactNetwork& net,
                                        const packing::RattlerMask& mask) {
  const std::size_t n = data.packing.particles.size();
  std::vector<std::int64_t> z(n, 0), lb(n, 0);
  for (std::size_t c = 0; c < net.size(); ++c) {
    ++z[net.p[c]];
    ++z[net.q[c]];
  }
  for (std::size_t i = 0; i < n; ++i) lb[i] = mask.load_bearing[i];
  std::vector<io::Column> fields;
  fields.push_back(io::Column::integer("contacts", std::move(z)));
  fields.push_back(io::Column::integer("load_bearing", std::move(lb)));
  fields.push_back(io::Column::real("rotation", data.packing.particles.rotation));
  if (data.velocities) {
    std::vector<double> v(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      v[3 * i] = data.velocities->vx[i];
      v[3 * i + 1] = data.velocities->vy[i];
    }
    fields.push_back(io::Column::real("velocity", std::move(v), 3));
    fields.push_back(io::Column::real("omega", data.velocities->omega));
  }
  return fields;
}

std::vector<io::Column> contact_fields(const packing::ContactNetwork& net,
                                       const packing::RattlerMask& mask, double kn) {
  const std::size_t nc = net.size();
  std::vector<double> fn(nc), normal(3 * nc, 0.0);
  std::vector<std::int64_t> kept(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    fn[c] = kn * net.overlap[c];
    normal[3 * c] = net.normal(c).x;
    normal[3 * c + 1] = net.normal(c).y;
    kept[c] = mask.contact_kept[c];
  }
  return {io::Column::real("fn", std::move(fn)),
          io::Column::real("overlap", net.overlap),
          io::Column::real("length", net.length),
          io::Column::real("theta", net.theta),
          io::Column::real("normal", std::move(normal), 3),
          io::Column::integer("load_bearing", std::move(kept))};
}

void run_info(const CLI::App& sub, const InfoOptions& o) {
  if (!std::isfinite(o.kn) || !(o.kn > 0.0)) throw InputError("--kn must be a positive number");
  io::check_output_paths({{"--json", o.json},
                          {"--vtk", vtk_file(o.vtk, "particles")},
                          {"--vtk", vtk_file(o.vtk, "contacts")},
                          {"--vtk", vtk_file(o.vtk, "cell")}},
                         {{"the input packing", o.packing}});
  const io::PackingData data = read_packing(o.packing, o.frame);
  const packing::ContactNetwork net = packing::find_contacts(data.packing);
  const packing::RattlerMask mask = packing::remove_rattlers(net, 2);
  const packing::GeometryStats stats = packing::geometry_stats(data.packing, net, mask, o.bins);
  const packing::StressSum stress = packing::overlap_stress(stats.area, net, o.kn);
  print_description(o.packing, data, stats, stress, o.kn);
  if (!o.json.empty()) {
    io::Json doc = io::provenance_json(provenance(sub, std::nullopt, true));
    doc["info"] = io::info_json(stats, stress, o.kn);
    io::write_json(o.json, std::move(doc));
    fmt::print("wrote {}\n", o.json);
  }
  if (!o.vtk.empty()) {
    const std::string note = output_note(sub);
    io::write_particles_vtp(o.vtk + "_particles.vtp", data.packing,
                            particle_fields(data, net, mask), note);
    io::write_contacts_vtp(o.vtk + "_contacts.vtp", data.packing, net,
                           contact_fields(net, mask, o.kn), note);
    io::write_cell_vtp(o.vtk + "_cell.vtp", data.packing.cell, note);
    fmt::print("wrote {0}_particles.vtp, {0}_contacts.vtp, {0}_cell.vtp\n", o.vtk);
  }
}

}  // namespace

void add_info(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand(
      "info", "Describe a packing: contacts, rattlers, coordination, pressure, fabric");
  sub->add_option("packing", opts->packing, "Packing file (LAMMPS data, native or LAMMPS dump)")
      ->required();
  add_frame_option(sub, opts->frame);
  sub->add_option("--json", opts->json, "Write the description as JSON (`info` keys)");
  sub->add_option("--kn", opts->kn, "Normal spring stiffness for the overlap pressure")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--bins", opts->bins, "Orientation bins of [0, pi)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--vtk", opts->vtk,
                  "Write PREFIX_particles.vtp, PREFIX_contacts.vtp and PREFIX_cell.vtp");
  sub->callback([sub, opts] { run_info(*sub, *opts); });
}

}  // namespace granmod::cli
