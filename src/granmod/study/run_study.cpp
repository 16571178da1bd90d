#include "granmod/study/run_study.hpp"

#include <chrono>
#include <cstdlib>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/io/atomic_file.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/packing/stress.hpp"
#include "granmod/study/moduli_stage.hpp"
#include "granmod/study/packing_stage.hpp"
#include "granmod/study/table.hpp"
#include "granmod/version.hpp"

namespace granmod::study {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

io::Json cell_json(const core::Cell& cell) {
  const core::Mat2& h = cell.h();
  return io::Json::array({io::Json::array({h.xx, h.xy}), io::Json::array({h.yx, h.yy})});
}

std::vector<Cell> packing_row(const PreparedPacking& p, const std::filesystem::path& dir) {
  const auto net = packing::find_contacts(p.packing);
  const auto mask = packing::remove_rattlers(net, 2);
  const auto s = packing::geometry_stats(p.packing, net, mask);
  const auto stress = packing::overlap_stress(s.area, net, 1.0);
  std::error_code ec;
  auto rel = std::filesystem::relative(p.file, dir, ec);
  if (ec || rel.empty()) rel = p.file;
  return {p.tag,
          p.gamma_target,
          static_cast<std::int64_t>(p.seed),
          static_cast<std::int64_t>(s.particles),
          static_cast<std::int64_t>(s.contacts),
          static_cast<std::int64_t>(s.load_bearing_contacts),
          static_cast<std::int64_t>(s.rattlers),
          s.coordination_all,
          s.coordination_load_bearing,
          s.area_fraction,
          stress.pressure(),
          s.mean_diameter,
          s.number_density_load_bearing,
          s.branch_mean_over_diameter,
          s.branch_sq_mean_over_diameter_sq,
          s.fabric_anisotropy,
          rel.generic_string()};
}

/// particles_<tag>.csv and contacts_<tag>.csv: the packing with its forces and the exact
/// fluctuation field under shear (normalised by mean |l|; unit load, a = 1).
void write_picture(const PreparedPacking& p, const elasticity::ModuliResult& exact,
                   const std::filesystem::path& dir) {
  const packing::Particles& parts = p.packing.particles;
  const auto& net = exact.network;
  double mean_l = 0.0;
  for (double l : net.length) mean_l += l;
  mean_l /= static_cast<double>(net.size());
  Table particles({"id", "x", "y", "radius", "rattler", "vx", "vy", "w"});
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const core::Vec2 x = p.packing.cell.wrap(parts.position(i));
    particles.add_row({static_cast<std::int64_t>(i), x.x, x.y, parts.radius[i],
                       static_cast<std::int64_t>(exact.mask.load_bearing[i] ? 0 : 1),
                       exact.shear.vx[i] / mean_l, exact.shear.vy[i] / mean_l, exact.shear.w[i]});
  }
  particles.write(dir / fmt::format("particles_{}.csv", p.tag));
  Table contacts({"p", "q", "x_p", "y_p", "lx", "ly", "fn", "ft"});
  for (std::size_t c = 0; c < net.size(); ++c) {
    const core::Vec2 xp = p.packing.cell.wrap(parts.position(net.p[c]));
    // Prepared-state forces: linear overlap springs, kn = 1 (tangential forces of a frictional
    // preparation are not kept in the packing file).
    contacts.add_row({static_cast<std::int64_t>(net.p[c]), static_cast<std::int64_t>(net.q[c]),
                      xp.x, xp.y, net.lx[c], net.ly[c], net.overlap[c], 0.0});
  }
  contacts.write(dir / fmt::format("contacts_{}.csv", p.tag));
}

// The study's Python stage: the configured folder, $GRANMOD_PYTHON_DIR, the installed copy next
// to the running program (PREFIX/bin/granmod -> PREFIX/share/granmod/python, cmake --install),
// else the source tree it was built from.
std::filesystem::path scripts_dir(const StudyConfig& config) {
  if (!config.report.scripts.empty()) return config.report.scripts;
  if (const char* env = std::getenv("GRANMOD_PYTHON_DIR")) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / "share" / "granmod" / "python";
    if (std::filesystem::exists(installed / "report.py", ec)) return installed;
  }
  return GRANMOD_PYTHON_DIR;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Creates the folder and its missing parents; InputError (not a raw filesystem error) when a
/// file is in the way or it cannot be created.
void make_folder(const std::filesystem::path& dir, const char* what) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw InputError(fmt::format("{} '{}' exists and is not a folder", what, dir.string()));
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw InputError(
        fmt::format("cannot create the {} '{}': {}", what, dir.string(), ec.message()));
  }
}

}  // namespace

StudySummary run_study(const StudyConfig& config, const StudyRun& run) {
  validate_config(config);
  const auto start = Clock::now();
  const std::filesystem::path& dir = run.results_dir;
  make_folder(dir, "results folder");
  const std::filesystem::path cache = config.cache.empty() ? dir / "packings" : config.cache;
  make_folder(cache, "packing cache");

  const std::size_t n_packings = config.packing.gamma_targets.size() * config.packing.seeds.size();
  const std::size_t total =
      n_packings * (1 + config.moduli.kt_over_kn.size()) + (config.report.enabled ? 1 : 0);
  std::size_t done = 0;
  auto interrupted = [&](const std::string& when) {
    return ComputeError(
        fmt::format("study interrupted {}; the packings prepared so far are cached in {}: the same "
                    "command continues from them",
                    when, cache.string()));
  };
  auto report_progress = [&](const std::string& stage) {
    if (run.stop && run.stop()) throw interrupted("before " + stage);
    if (run.progress) run.progress({stage, done, total, since(start), ""});
  };

  io::Json stages = io::Json::array();
  io::Json packings_json = io::Json::array();
  io::Json pictures = io::Json::array();
  Table packings_table({"tag", "gamma_target", "seed", "particles", "contacts",
                        "load_bearing_contacts", "rattlers", "coordination_all",
                        "coordination_load_bearing", "area_fraction", "pressure", "mean_diameter",
                        "number_density_load_bearing", "branch_mean_over_diameter",
                        "branch_sq_mean_over_diameter_sq", "fabric_anisotropy", "packing_file"});
  Table moduli(moduli_header());
  Table groups(group_average_header());
  StudySummary summary;

  for (double gamma : config.packing.gamma_targets) {
    for (std::uint64_t seed : config.packing.seeds) {
      const std::string tag = fmt::format("g{}_s{}", gamma, seed);
      const std::string stage = "prepare " + tag;
      report_progress(stage);
      const auto t0 = Clock::now();
      const auto where = [&](const preparation::PrepareProgress& e) {
        if (!run.progress) return;
        const std::string detail =
            e.relaxing ? fmt::format("trial {} relaxing: residual {:.1e}, {} FIRE steps", e.trial,
                                     e.residual, e.steps)
                       : fmt::format("trial {} done: Gamma_lb {:.4f}, p {:.2e}, {} FIRE steps",
                                     e.trial, e.gamma_lb, e.pressure, e.steps);
        run.progress({stage, done, total, since(start), detail});
      };
      const PreparedPacking p = prepare_or_load(config, gamma, seed, cache, run.stop, where);
      if (!p.report.value("reached", false)) {
        // moduli of a packing off its target would answer another question than the paper's
        throw ComputeError(fmt::format("study: {}: {}; written to {} (not cached)", tag,
                                       p.report.value("message", ""), p.file.string()));
      }
      ++done;
      stages.push_back({{"name", "prepare " + tag},
                        {"seconds", since(t0)},
                        {"detail", p.cache_hit ? "cache hit" : "prepared by DEM"}});
      io::Json entry{{"tag", p.tag},
                     {"gamma_target", gamma},
                     {"seed", seed},
                     {"packing_file", p.file.string()},
                     {"cache_hit", p.cache_hit},
                     {"prepare_seconds", p.report.value("prepare_seconds", 0.0)},
                     {"cell", cell_json(p.packing.cell)}};
      for (const auto& [k, v] : p.report.items()) {
        if (!entry.contains(k)) entry[k] = v;
      }
      packings_json.push_back(std::move(entry));
      packings_table.add_row(packing_row(p, dir));
      summary.cache_hits += p.cache_hit ? 1 : 0;
      ++summary.packings;

      double exact_s = 0.0, theory_s = 0.0, dem_s = 0.0;
      // One symbolic analysis per packing: every kt/kn > 0 has the same matrix pattern.
      elasticity::ModuliWorkspace workspace;
      for (double kt : config.moduli.kt_over_kn) {
        report_progress(fmt::format("moduli {} kt/kn={}", tag, kt));
        ModuliRows rows = moduli_rows(config, p, kt, &workspace, run.stop);
        if (rows.stopped) {
          throw interrupted(fmt::format("in the DEM validation of {} at kt/kn = {}", tag, kt));
        }
        ++done;
        exact_s += rows.seconds_exact;
        theory_s += rows.seconds_theory;
        dem_s += rows.seconds_dem;
        for (auto& r : rows.moduli) moduli.add_row(std::move(r));
        for (auto& r : rows.group_averages) groups.add_row(std::move(r));
        for (auto& w : rows.warnings) summary.warnings.push_back(std::move(w));
        const bool picture = seed == config.packing.seeds.front() &&
                             std::abs(kt - config.report.picture_kt_over_kn) < 1e-12;
        if (picture) {
          write_picture(p, rows.exact, dir);
          pictures.push_back(
              {{"tag", p.tag},
               {"gamma_target", gamma},
               {"seed", seed},
               {"particles_file", fmt::format("particles_{}.csv", p.tag)},
               {"contacts_file", fmt::format("contacts_{}.csv", p.tag)},
               {"cell", cell_json(p.packing.cell)},
               {"field", {{"method", "exact"}, {"load", "shear"}, {"kt_over_kn", kt}}}});
        }
      }
      stages.push_back({{"name", "exact moduli " + tag}, {"seconds", exact_s}});
      stages.push_back({{"name", "theories " + tag}, {"seconds", theory_s}});
      if (!config.moduli.dem_kt_over_kn.empty()) {
        stages.push_back({{"name", "DEM validation " + tag}, {"seconds", dem_s}});
      }
    }
  }

  const auto tw = Clock::now();
  packings_table.write(dir / "packings.csv");
  moduli.write(dir / "moduli.csv");
  groups.write(dir / "group_averages.csv");
  summary.moduli_rows = moduli.rows();
  stages.push_back({{"name", "write tables"}, {"seconds", since(tw)}});
  summary.total_seconds = since(start);

  io::Json doc{{"schema_version", 1},
               {"granmod_version", granmod::version},
               {"git_revision", granmod::git_revision},
               {"force_loops", dem::automatic_loops_name()},
               {"command", run.command},
               {"configuration", config_json(config)},
               {"gamma_targets", config.packing.gamma_targets},
               {"kt_over_kn", config.moduli.kt_over_kn},
               {"seeds", config.packing.seeds},
               {"stages", stages},
               {"total_seconds", summary.total_seconds},
               {"packings", packings_json},
               {"pictures", pictures},
               {"warnings", summary.warnings}};
  io::write_json(dir / "study.json", doc);

  if (config.report.enabled) {
    report_progress("figures and report");
    const auto tr = Clock::now();
    const std::string cmd = fmt::format(
        "MPLBACKEND=Agg {} {} {}", shell_quote(config.report.python),
        shell_quote((scripts_dir(config) / "report.py").string()), shell_quote(dir.string()));
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      throw ComputeError(fmt::format("the report failed (exit status {}): {}", rc, cmd));
    }
    summary.report = dir / "report.md";
    // The report stage is timed after study.json was written: add it and rewrite.
    doc["stages"].push_back({{"name", "figures and report"}, {"seconds", since(tr)}});
    summary.total_seconds = since(start);
    doc["total_seconds"] = summary.total_seconds;
    io::write_json(dir / "study.json", doc);
  }
  return summary;
}

}  // namespace granmod::study
