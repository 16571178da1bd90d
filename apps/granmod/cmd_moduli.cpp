// granmod moduli: the exact elastic moduli of a packing with bonded contacts (elasticity::
// compute_moduli), the fluctuation coefficients (analysis), and optionally JSON (DESIGN.md
// section 3 `moduli` keys), a per-contact CSV table and VTK of the fluctuation field; or, with
// --method dem, the quasi-static DEM measurement (elasticity::dem_moduli), whose relaxed field
// gives the same per-contact table, VTK and fluctuation coefficients.
// Displacements and forces are linear in the strain: tables and VTK are scaled by --eps0.
#include <unistd.h>
#include <cstdint>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "contact_table.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/core/error.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/io/csv.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/moduli_json.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/vtk.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/packing/stress.hpp"
#include "mechanisms_line.hpp"
#include "stop_signal.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

struct ModuliCliOptions {
  std::string packing;
  std::int64_t frame = -1;  // of a LAMMPS dump
  double kt_over_kn = 0.0;
  double kn = 1.0;
  std::string method = "static";
  bool prestress = false;
  std::string solver = "cholmod";
  double eps0 = 1e-4;
  double force_tolerance = 1e-9;
  std::string relaxation = "fire";
  double damping = 0.05;
  std::size_t bins = 18;
  std::string json;
  std::string contacts_csv;
  std::string vtk;
  bool quiet = false;
};

// The DEM route's progress line on a terminal (at most 5 updates a second, and the first and
// the converged report of every relaxation): which relaxation, its steps and residual against
// the tolerance, the time so far.
std::function<void(const elasticity::DemModuliProgress&)> dem_progress_line(bool* printed) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last = start;
  return [=](const elasticity::DemModuliProgress& p) mutable {
    const auto now = clock::now();
    if (!p.milestone() && now - last < std::chrono::milliseconds(200)) return;
    last = now;
    *printed = true;
    fmt::print(stderr, "\r\033[K{} path ({}/{}): step {}  residual {:.2e} (to {:.0e})  {:.0f} s",
               p.path, p.path_index, p.paths, p.steps, p.residual, p.tolerance,
               std::chrono::duration<double>(now - start).count());
    std::fflush(stderr);
  };
}

// The per-contact field of either route: the exact solution (ModuliResult) or the relaxed DEM
// paths (DemModuliResult), both per unit strain on the load-bearing contacts.
struct Field {
  const packing::ContactNetwork& network;
  const packing::RattlerMask& mask;
  const std::vector<double>& prestress_force;  // empty without prestress
  const elasticity::LoadResponse& isotropic;
  const elasticity::LoadResponse& shear;
};

template <class Result>
Field field_of(const Result& r) {
  return {r.network, r.mask, r.prestress_force, r.isotropic, r.shear};
}

analysis::ContactFluctuations fluctuations_of(const packing::ContactNetwork& net,
                                              const elasticity::LoadResponse& load) {
  return {net.theta, net.length, load.fluct_n, load.fluct_t_u, load.fluct_t_w};
}

std::vector<double> vec3(const std::vector<double>& x, const std::vector<double>& y, double s) {
  std::vector<double> out(3 * x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    out[3 * i] = s * x[i];
    out[3 * i + 1] = s * y[i];
  }
  return out;
}

void write_vtk(const std::string& prefix, const std::string& note, const packing::Packing& pk,
               const Field& r, double eps) {
  std::vector<std::int64_t> lb(pk.particles.size());
  for (std::size_t i = 0; i < lb.size(); ++i) lb[i] = r.mask.load_bearing[i];
  std::vector<io::Column> pts;
  pts.push_back(io::Column::integer("load_bearing", std::move(lb)));
  pts.push_back(io::Column::real("v_iso", vec3(r.isotropic.vx, r.isotropic.vy, eps), 3));
  pts.push_back(io::Column::real("w_iso", scaled(r.isotropic.w, eps)));
  pts.push_back(io::Column::real("v_shear", vec3(r.shear.vx, r.shear.vy, eps), 3));
  pts.push_back(io::Column::real("w_shear", scaled(r.shear.w, eps)));
  io::write_particles_vtp(prefix + "_particles.vtp", pk, pts, note);
  std::vector<io::Column> cons;
  cons.push_back(io::Column::real("force_iso", vec3(r.isotropic.fx, r.isotropic.fy, eps), 3));
  cons.push_back(io::Column::real("force_shear", vec3(r.shear.fx, r.shear.fy, eps), 3));
  cons.push_back(io::Column::real("fluct_n_shear", scaled(r.shear.fluct_n, eps)));
  cons.push_back(io::Column::real("fluct_t_omega_shear", scaled(r.shear.fluct_t_w, eps)));
  io::write_contacts_vtp(prefix + "_contacts.vtp", pk, r.network, cons, note);
  io::write_cell_vtp(prefix + "_cell.vtp", pk.cell, note);
}

// The CSV and VTK files either route writes.
void write_field_files(const CLI::App& sub, const ModuliCliOptions& o, const packing::Packing& pk,
                       const Field& f) {
  if (o.contacts_csv.empty() && o.vtk.empty()) return;
  const std::string note = output_note(sub);
  if (!o.contacts_csv.empty()) {
    write_contact_table(o.contacts_csv, note, pk, f.network, f.isotropic, f.shear, o.eps0,
                        f.prestress_force);
    fmt::print("wrote {}\n", o.contacts_csv);
  }
  if (!o.vtk.empty()) {
    write_vtk(o.vtk, note, pk, f, o.eps0);
    fmt::print("wrote {0}_particles.vtp, {0}_contacts.vtp, {0}_cell.vtp\n", o.vtk);
  }
}

// --prestress takes the prepared state for a frictionless equilibrium of its overlap springs;
// a packing prepared with friction is not one (its file does not keep the tangential forces).
void warn_unless_balanced(const ModuliCliOptions& o, double imbalance) {
  if (o.prestress && imbalance > 1e-3) {
    fmt::print(stderr,
               "granmod: warning: {}: --prestress: the prepared normal forces are not in "
               "equilibrium (largest net force {:.2g} of the mean contact force; prepared with "
               "friction?), so the prestressed moduli are not those of a static state\n",
               o.packing, imbalance);
  }
}

// --method dem: the quasi-static DEM route (bonded contacts, affine strain eps0, FIRE or damped
// dynamics).
void run_dem(const CLI::App& sub, const ModuliCliOptions& o, const packing::Packing& pk,
             const packing::ContactNetwork& net) {
  elasticity::DemModuliOptions d;
  d.kn = o.kn;
  d.kt = o.kt_over_kn * o.kn;
  d.prestress = o.prestress;
  d.eps0 = o.eps0;
  d.force_tolerance = o.force_tolerance;
  d.relaxation =
      o.relaxation == "damped" ? elasticity::Relaxation::damped : elasticity::Relaxation::fire;
  d.damping = o.damping;
  d.voigt = true;
  d.stop = install_stop_handlers();  // SIGINT / SIGTERM: "dem moduli: stopped", nothing written
  bool printed = false;
  if (!o.quiet && isatty(fileno(stderr))) d.progress = dem_progress_line(&printed);
  const elasticity::DemModuliResult r = [&] {
    struct EndLine {  // ends the progress line, also before an error message
      const bool& printed;
      ~EndLine() {
        if (printed) std::fputc('\n', stderr);
      }
    } end_line{printed};
    return elasticity::dem_moduli(pk, d);
  }();
  warn_unless_balanced(o, r.prestress_imbalance);
  fmt::print("moduli of {} (quasi-static DEM, eps0 {}{}, kn {}, kt {}, tension positive)\n",
             o.packing, o.eps0, o.prestress ? ", with prestress" : "", d.kn, d.kt);
  fmt::print("  K {:.8g}  G {:.8g}  G_avg {:.8g}\n", r.K, r.G,
             elasticity::shear_modulus_avg(r.voigt));
  const analysis::FluctuationCoefficients f = analysis::fluctuation_coefficients(
      fluctuations_of(r.network, r.isotropic), fluctuations_of(r.network, r.shear), 1.0, o.bins);
  fmt::print("  beta_n {:.6g}  alpha_n {:.6g}  alpha_t {:.6g} (u {:.6g}, omega {:.6g})\n",
             f.slope.beta_n, f.slope.alpha_n, f.slope.alpha_t, f.slope.alpha_t_u,
             f.slope.alpha_t_omega);
  fmt::print("  {} {} steps, residual {:.2g}, {:.3g} s\n", r.steps,
             o.relaxation == "damped" ? "damped velocity-Verlet" : "FIRE", r.residual, r.seconds);
  if (!o.json.empty()) {
    const packing::GeometryStats stats = packing::geometry_stats(pk, net, r.mask, o.bins);
    io::Json doc = io::provenance_json(provenance(sub, std::nullopt, true));
    doc["moduli"] = io::dem_moduli_json(
        r, d, f,
        analysis::fluctuation_histograms(fluctuations_of(r.network, r.isotropic),
                                         fluctuations_of(r.network, r.shear)),
        io::info_json(stats, packing::overlap_stress(stats.area, net, o.kn), o.kn));
    io::write_json(o.json, std::move(doc));
    fmt::print("wrote {}\n", o.json);
  }
  write_field_files(sub, o, pk, field_of(r));
}

void run_moduli(const CLI::App& sub, const ModuliCliOptions& o) {
  if (o.method != "static" && o.method != "dem") {
    throw InputError(fmt::format("--method '{}': expected static or dem", o.method));
  }
  if (!std::isfinite(o.kt_over_kn) || o.kt_over_kn < 0.0) {
    throw InputError("--kt-over-kn must be a non-negative number");
  }
  if (!std::isfinite(o.eps0) || !(o.eps0 > 0.0)) throw InputError("--eps0 must be positive");
  // Options that would be ignored are refused, as the Python API does.
  if (o.method == "static") {
    for (const char* dem_only : {"--force-tolerance", "--relaxation", "--damping"}) {
      if (sub.count(dem_only) > 0) {
        throw InputError(fmt::format("{} applies to --method dem", dem_only));
      }
    }
  } else if (sub.count("--damping") > 0 && o.relaxation != "damped") {
    throw InputError("--damping applies to --relaxation damped");
  }
  io::check_output_paths({{"--json", o.json},
                          {"--contacts-csv", o.contacts_csv},
                          {"--vtk", vtk_file(o.vtk, "particles")},
                          {"--vtk", vtk_file(o.vtk, "contacts")},
                          {"--vtk", vtk_file(o.vtk, "cell")}},
                         {{"the input packing", o.packing}});
  elasticity::ModuliOptions mo;
  mo.kn = o.kn;
  mo.kt = o.kt_over_kn * o.kn;
  mo.prestress = o.prestress;
  mo.solver = elasticity::parse_solver_kind(o.solver);

  const io::PackingData data = read_packing(o.packing, o.frame);
  const packing::Packing& pk = data.packing;
  const packing::ContactNetwork net = packing::find_contacts(pk);
  if (o.method == "dem") {
    run_dem(sub, o, pk, net);
    return;
  }
  const elasticity::ModuliResult r = elasticity::compute_moduli(pk, net, mo);
  warn_unless_balanced(o, r.prestress_imbalance);
  const analysis::FluctuationCoefficients f = analysis::fluctuation_coefficients(
      fluctuations_of(r.network, r.isotropic), fluctuations_of(r.network, r.shear), 1.0, o.bins);
  const analysis::IdentityCheck id = analysis::check_identities(
      f.slope, fluctuations_of(r.network, r.isotropic), pk.cell.area(), r.kn, r.kt, r.K, r.G);

  fmt::print("moduli of {} (exact linear response{}, kn {}, kt {}, tension positive)\n", o.packing,
             r.prestress ? " with prestress" : "", r.kn, r.kt);
  fmt::print("  K {:.8g}  G {:.8g}  G_avg {:.8g}  anisotropy {:.3g}\n", r.K, r.G, r.G_avg,
             r.anisotropy);
  fmt::print("  uniform strain: K^eps {:.8g}  G^eps {:.8g}\n", id.K_uniform, id.G_uniform);
  fmt::print("  beta_n {:.6g}  alpha_n {:.6g}  alpha_t {:.6g} (u {:.6g}, omega {:.6g})\n",
             f.slope.beta_n, f.slope.alpha_n, f.slope.alpha_t, f.slope.alpha_t_u,
             f.slope.alpha_t_omega);
  fmt::print(
      "  load-bearing {} particles ({} rattlers), {} contacts; residual force {:.2g}, moment "
      "{:.2g}\n",
      r.mask.load_bearing_particles, r.mask.rattlers, r.network.size(), r.residual_force,
      r.residual_moment);
  fmt::print("  {} unknowns, {:.3g} s ({} factorisation)\n", r.dofs, r.timings.total(),
             elasticity::solver_name(r.solver));
  print_mechanisms(r.mechanisms, pk.particles.id);
  if (!o.json.empty()) {
    const packing::GeometryStats stats = packing::geometry_stats(pk, net, r.mask, o.bins);
    const io::Json info =
        io::info_json(stats, packing::overlap_stress(stats.area, net, o.kn), o.kn);
    io::Json doc = io::provenance_json(provenance(sub, std::nullopt, true));
    doc["moduli"] = io::exact_moduli_json(
        r, f, id,
        analysis::fluctuation_histograms(fluctuations_of(r.network, r.isotropic),
                                         fluctuations_of(r.network, r.shear)),
        info, o.eps0, pk.particles.id);
    io::write_json(o.json, std::move(doc));
    fmt::print("wrote {}\n", o.json);
  }
  write_field_files(sub, o, pk, field_of(r));
}

}  // namespace

void add_moduli(CLI::App& app) {
  auto opts = std::make_shared<ModuliCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "moduli", "Elastic moduli K, G and the Voigt stiffness of a packing with bonded contacts");
  sub->add_option("packing", opts->packing, "Packing file (LAMMPS data, native or LAMMPS dump)")
      ->required();
  add_frame_option(sub, opts->frame);
  sub->add_option("--kt-over-kn", opts->kt_over_kn, "Tangential over normal contact stiffness")
      ->required()
      ->check(non_negative());
  sub->add_option("--kn", opts->kn, "Normal contact stiffness")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--method", opts->method, "static (exact linear response) or dem")
      ->capture_default_str();
  sub->add_flag("--prestress", opts->prestress,
                "Keep the forces of the prepared state (overlap springs with kn): incremental "
                "Cauchy stress with the geometric stiffness");
  sub->add_option("--solver", opts->solver, "cholmod, simplicial_ldlt or dense")
      ->capture_default_str();
  sub->add_option("--eps0", opts->eps0,
                  "Strain magnitude: of the DEM loading paths, and for the CSV and VTK fields")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--force-tolerance", opts->force_tolerance,
                  "DEM: relaxation residual (max |F| over the mean contact force)")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--relaxation", opts->relaxation,
                  "DEM: fire, or damped (velocity Verlet with a viscous drag, as in the paper)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fire", "damped"}));
  sub->add_option("--damping", opts->damping,
                  "DEM, damped: drag rate in units of sqrt(kn / mean disk mass)")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--bins", opts->bins, "Orientation bins of [0, pi) for the group averages")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--json", opts->json, "Write the results as JSON (`moduli` keys)");
  sub->add_option("--contacts-csv", opts->contacts_csv, "Write the per-contact table as CSV");
  sub->add_option("--vtk", opts->vtk,
                  "Write PREFIX_particles.vtp, PREFIX_contacts.vtp and PREFIX_cell.vtp");
  sub->add_flag("-q,--quiet", opts->quiet, "DEM: no progress line on stderr");
  sub->callback([sub, opts] { naming_the_input(opts->packing, [&] { run_moduli(*sub, *opts); }); });
}

}  // namespace granmod::cli
