// granmod run: a plain DEM run of a packing for N steps (velocity Verlet, dem::run_dem), with the
// contact law, time step, damping and cell strain rate from the command line or a TOML file,
// the final state, an optional trajectory (VTK series or LAMMPS dump every K steps),
// checkpoints with exact resume, a progress line and the steps per second at the end.
#include <omp.h>
#include <unistd.h>
#include <cstdint>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "cli_common.hpp"
#include "granmod/core/error.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/dem/run.hpp"
#include "granmod/io/json_output.hpp"
#include "granmod/io/lammps_dump.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/text_reader.hpp"
#include "granmod/io/time_series.hpp"
#include "granmod/io/vtk.hpp"
#include "stop_signal.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

/// The physical parameters of a run; the TOML keys are the field names.
struct RunSettings {
  double kn = 1.0;
  double kt = 0.5;
  double friction = 0.5;
  double damping = 0.1;       // damping ratio (normal and tangential)
  double restitution = -1.0;  // > 0: overrides damping
  double gamma_n = -1.0;      // >= 0: damping per unit effective mass, overrides both
  double gamma_t = -1.0;
  double dt = 0.0;  // 0: 0.1 sqrt(m_min / kn)
  double background_damping = 0.0;
  double skin = 0.3;
  std::int64_t reorder_every = 20;
  std::vector<double> strain_rate{0.0, 0.0, 0.0, 0.0};  // L: xx, xy, yx, yy
  double pressure = -1.0;  // >= 0: isotropic pressure servo to this target
  double servo_gain = 1.0;
  double max_rate = 1e-3;
  bool bonded = false;
  bool keep_prestress = false;
  bool servo_gain_given = false;  // by the user (--servo-gain or --config), not a note

  std::string to_toml() const {
    return fmt::format(
        "kn = {:.17g}\nkt = {:.17g}\nfriction = {:.17g}\ndamping = {:.17g}\nrestitution = "
        "{:.17g}\ngamma_n = {:.17g}\ngamma_t = {:.17g}\ndt = {:.17g}\nbackground_damping = "
        "{:.17g}\nskin = {:.17g}\nreorder_every = "
        "{}\nstrain_rate = [{:.17g}, {:.17g}, {:.17g}, {:.17g}]\npressure = {:.17g}\nservo_gain "
        "= {:.17g}\nmax_rate = {:.17g}\nbonded = {}\nkeep_prestress = {}\n",
        kn, kt, friction, damping, restitution, gamma_n, gamma_t, dt, background_damping, skin,
        reorder_every, strain_rate[0], strain_rate[1], strain_rate[2], strain_rate[3], pressure,
        servo_gain, max_rate, bonded, keep_prestress);
  }

  /// Merges the keys of a TOML table. A user's file (`from_user`) is checked the way the
  /// options are; a checkpoint's note holds resolved values (e.g. pressure = -1: no servo).
  void merge_toml(const std::string& text, const std::string& where, bool from_user) {
    toml::table t;
    try {
      t = toml::parse(text, where);
    } catch (const toml::parse_error& e) {
      throw InputError(fmt::format("{}:{}: {}", where, e.source().begin.line, e.description()));
    }
    for (const auto& [key, value] : t) {
      static const char* known[] = {
          "kn",       "kt",         "friction",           "damping", "restitution",   "gamma_n",
          "gamma_t",  "dt",         "background_damping", "skin",    "reorder_every", "strain_rate",
          "pressure", "servo_gain", "max_rate",           "bonded",  "keep_prestress"};
      bool ok = false;
      for (const char* k : known) ok = ok || key.str() == k;
      if (!ok) {
        throw InputError(fmt::format("{}: unknown key '{}'", where, io::excerpt(key.str())));
      }
    }
    const auto bad = [&](const char* key, const char* what) {
      throw InputError(fmt::format("{}: {} must be {}", where, key, what));
    };
    // A number (TOML integer or float), else an error naming the key; nullopt when absent.
    const auto number = [&](const char* key) -> std::optional<double> {
      const toml::node* node = t.get(key);
      if (node == nullptr) return std::nullopt;
      if (!node->is_integer() && !node->is_floating_point()) bad(key, "a number");
      return node->value<double>();
    };
    if (from_user) {  // the rules of the options (cli_common.hpp)
      const std::pair<const char*, CLI::Validator> rules[] = {
          {"kn", positive()},
          {"dt", positive()},
          {"skin", positive()},
          {"servo_gain", positive()},
          {"max_rate", positive()},
          {"kt", non_negative()},
          {"friction", non_negative()},
          {"damping", unit_interval_closed_open()},
          {"gamma_n", non_negative()},
          {"gamma_t", non_negative()},
          {"background_damping", non_negative()},
          {"pressure", non_negative()},
          {"restitution", unit_interval_open_closed()}};
      for (const auto& [key, rule] : rules) {
        const auto x = number(key);
        if (!x) continue;
        std::string value = fmt::format("{}", *x);
        const std::string error = rule(value);
        if (!error.empty()) {
          throw InputError(fmt::format("{}: {} = {} {}", where, key, *x, error));
        }
      }
    }
    const auto num = [&](const char* key, double& v) {
      if (const auto x = number(key)) v = *x;
    };
    const auto flag = [&](const char* key, bool& v) {
      const toml::node* node = t.get(key);
      if (node == nullptr) return;
      if (!node->is_boolean()) bad(key, "true or false");
      v = node->as_boolean()->get();
    };
    num("kn", kn);
    num("kt", kt);
    num("friction", friction);
    num("damping", damping);
    num("restitution", restitution);
    num("gamma_n", gamma_n);
    num("gamma_t", gamma_t);
    num("dt", dt);
    num("background_damping", background_damping);
    num("skin", skin);
    if (const toml::node* node = t.get("reorder_every")) {
      // (a note of an older run may hold 0: no reordering)
      if (!node->is_integer() || node->as_integer()->get() < (from_user ? 1 : 0)) {
        bad("reorder_every", "an integer >= 1");
      }
      reorder_every = node->as_integer()->get();
    }
    num("pressure", pressure);
    num("servo_gain", servo_gain);
    servo_gain_given = servo_gain_given || (from_user && t.get("servo_gain") != nullptr);
    num("max_rate", max_rate);
    flag("bonded", bonded);
    flag("keep_prestress", keep_prestress);
    if (t.get("strain_rate") != nullptr) {
      const toml::array* a = t["strain_rate"].as_array();
      if (a == nullptr || a->size() != 4) bad("strain_rate", "an array of 4 finite numbers");
      for (std::size_t k = 0; k < 4; ++k) {
        const toml::node& x = (*a)[k];
        if ((!x.is_integer() && !x.is_floating_point()) || !std::isfinite(*x.value<double>())) {
          bad("strain_rate", "an array of 4 finite numbers");
        }
        strain_rate[k] = *x.value<double>();
      }
    }
  }
};

struct RunOptions {
  std::string packing;
  std::int64_t frame = -1;  // of a LAMMPS dump
  std::string resume;
  std::string config;
  std::int64_t steps = 0;
  RunSettings s;
  std::string output;
  std::string format;
  std::string trajectory;
  std::string json;
  std::int64_t every = 0;
  std::string checkpoint;
  std::int64_t checkpoint_every = 0;
  double checkpoint_minutes = 0.0;
  int threads = 0;
  bool quiet = false;
};

// The settings a run ran with, as JSON (the keys of --config and of the checkpoint's note).
io::Json settings_json(const RunSettings& s) {
  return {{"kn", s.kn},
          {"kt", s.kt},
          {"friction", s.friction},
          {"damping", s.damping},
          {"restitution", s.restitution > 0.0 ? io::Json(s.restitution) : io::Json(nullptr)},
          {"gamma_n", s.gamma_n},
          {"gamma_t", s.gamma_t},
          {"dt", s.dt},
          {"background_damping", s.background_damping},
          {"skin", s.skin},
          {"reorder_every", s.reorder_every},
          {"strain_rate", s.strain_rate},
          {"pressure", s.pressure >= 0.0 ? io::Json(s.pressure) : io::Json(nullptr)},
          {"servo_gain", s.servo_gain},
          {"max_rate", s.max_rate},
          {"bonded", s.bonded},
          {"keep_prestress", s.keep_prestress}};
}

dem::DemParameters resolve(const RunSettings& s, const dem::State& state) {
  if (!(s.kn > 0.0) || !(s.kt >= 0.0) || !(s.friction >= 0.0) || !(s.damping >= 0.0) ||
      !(s.damping < 1.0)) {
    throw InputError("need kn > 0, kt >= 0, friction >= 0 and 0 <= damping < 1");
  }
  dem::DemParameters p;
  p.law.kn = s.kn;
  p.law.kt = s.kt;
  p.law.mu = s.friction;
  p.law.bonded = s.bonded;
  // damping ratio exact for two disks of the mean diameter (and mean density)
  double d = 0.0, rho = 0.0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    d += 2.0 * state.radius[i] / static_cast<double>(state.size());
    rho += state.density[i] / static_cast<double>(state.size());
  }
  const double mref = dem::effective_mass(0.5 * d, 0.5 * d, rho);
  const double zeta = s.restitution > 0.0 ? dem::ratio_from_restitution(s.restitution) : s.damping;
  p.law.gamma_n = dem::damping_from_ratio(zeta, s.kn, mref);
  p.law.gamma_t = s.kt > 0.0 ? dem::damping_from_ratio(zeta, s.kt, mref) : 0.0;
  if (s.gamma_n >= 0.0) p.law.gamma_n = s.gamma_n;
  if (s.gamma_t >= 0.0) p.law.gamma_t = s.gamma_t;
  p.dt = s.dt > 0.0 ? s.dt : dem::default_time_step(state, s.kn);
  p.background_damping = s.background_damping;
  p.skin = s.skin;
  p.reorder_every = static_cast<std::uint64_t>(std::max<std::int64_t>(0, s.reorder_every));
  p.cell.rate = core::Mat2{s.strain_rate[0], s.strain_rate[1], s.strain_rate[2], s.strain_rate[3]};
  if (s.pressure >= 0.0) {
    p.cell.pressure_servo = true;
    p.cell.target_pressure = s.pressure;
    p.cell.gain = s.servo_gain;
    p.cell.max_rate = s.max_rate;
  }
  return p;
}

/// Trajectory writer: VTK (.pvd / .series index plus one .vtp per frame) or LAMMPS dump.
class Trajectory {
 public:
  /// `resumed`: the start state of a resumed run; an existing trajectory is continued after
  /// its frames up to that state, so that it ends as the uninterrupted run's.
  Trajectory(const std::string& path, std::string note, const dem::State* resumed)
      : path_(path), note_(std::move(note)) {
    const std::string ext = std::filesystem::path(path).extension().string();
    vtk_ = ext == ".pvd" || ext == ".series";
    if (!vtk_ && ext != ".dump" && ext != ".lammpstrj") {
      throw InputError(fmt::format(
          "--trajectory {}: use .pvd or .series (VTK) or .dump / .lammpstrj (LAMMPS dump)", path));
    }
    std::error_code ec;
    continued_ = resumed != nullptr && std::filesystem::exists(path, ec);
    if (!vtk_) {
      dump_ = continued_ ? std::make_unique<io::DumpTrajectory>(path, resumed->step)
                         : std::make_unique<io::DumpTrajectory>(path);
    } else if (continued_) {
      for (io::TimeSeriesEntry& e : io::read_time_series(path)) {
        if (e.time <= resumed->time) entries_.push_back(std::move(e));
      }
    }
  }
  /// Whether it continues an existing trajectory (else its first frame is the start state).
  bool continued() const { return continued_; }
  void add(const dem::State& s) {
    const packing::Packing pk = dem::to_packing(s);
    if (vtk_) {
      const std::filesystem::path base(path_);
      const std::string name =
          fmt::format("{}_{:09d}.vtp", base.stem().string(), static_cast<long long>(s.step));
      std::vector<io::Column> cols;
      std::vector<double> v(3 * s.size(), 0.0), f(3 * s.size(), 0.0);
      for (std::size_t i = 0; i < s.size(); ++i) {
        v[3 * i] = s.vx[i];
        v[3 * i + 1] = s.vy[i];
        f[3 * i] = s.fx[i];
        f[3 * i + 1] = s.fy[i];
      }
      cols.push_back(io::Column::real("velocity", std::move(v), 3));
      cols.push_back(io::Column::real("force", std::move(f), 3));
      cols.push_back(io::Column::real("omega", s.omega));
      cols.push_back(io::Column::real("rotation", s.rotation));
      io::write_particles_vtp(base.parent_path() / name, pk, cols, note_);
      entries_.push_back({s.time, name});
      if (base.extension() == ".pvd") {
        io::write_pvd(base, entries_, note_);
      } else {
        io::write_series(base, entries_);
      }
    } else {
      io::DumpVectors vec;
      vec.vx = s.vx;
      vec.vy = s.vy;
      vec.omega = s.omega;
      vec.fx = s.fx;
      vec.fy = s.fy;
      dump_->append(s.step, pk, vec);
    }
  }
  void close() {
    if (dump_) dump_->close();
  }
  void close_after_error() noexcept {
    try {
      close();
    } catch (...) {  // the error being handled is the one to report
    }
  }

 private:
  std::string path_;
  std::string note_;  // the provenance of every VTK frame and of the .pvd
  bool vtk_ = false;
  bool continued_ = false;
  std::unique_ptr<io::DumpTrajectory> dump_;
  std::vector<io::TimeSeriesEntry> entries_;
};

void run_run(const CLI::App& sub, RunOptions o) {
  // --resume CK --checkpoint CK rewrites the checkpoint it starts from, by design.
  const bool in_place =
      !o.resume.empty() && !o.checkpoint.empty() && io::same_file(o.resume, o.checkpoint);
  io::check_output_paths({{"-o", o.output},
                          {"--trajectory", o.trajectory},
                          {"--checkpoint", o.checkpoint},
                          {"--json", o.json}},
                         {{"the input packing", o.packing},
                          {"--resume", in_place ? std::string() : o.resume},
                          {"--config", o.config}});
  const io::PackingFormat format = output_format(o.output, o.format);
  if (o.packing.empty() == o.resume.empty()) {
    throw InputError("give either a PACKING file or --resume CHECKPOINT");
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  // Settings: defaults < checkpoint < --config < explicit options.
  RunSettings s;
  dem::State state;
  if (!o.resume.empty()) {
    std::string note;
    state = dem::read_checkpoint(o.resume, &note);
    s.merge_toml(note, o.resume, false);
  } else {
    const io::PackingData data = read_packing(o.packing, o.frame);
    state = dem::state_from_packing(data.packing);
    if (data.velocities) {
      state.vx = data.velocities->vx;
      state.vy = data.velocities->vy;
      state.omega = data.velocities->omega;
    }
  }
  if (!o.config.empty()) s.merge_toml(io::read_text_file(o.config), o.config, true);
  for (const CLI::Option* opt : sub.get_options()) {
    if (opt->count() == 0) continue;
    const std::string name = opt->get_name(false, true);
    // the validators have checked the text (a finite, normal number)
    auto val = [&] { return io::parse_double(opt->as<std::string>()).value_or(0.0); };
    if (name == "--kn") s.kn = val();
    if (name == "--kt") s.kt = val();
    if (name == "--friction") s.friction = val();
    if (name == "--damping") s.damping = val();
    if (name == "--restitution") s.restitution = val();
    if (name == "--damping" || name == "--restitution") s.gamma_n = s.gamma_t = -1.0;
    if (name == "--dt") s.dt = val();
    if (name == "--background-damping") s.background_damping = val();
    if (name == "--skin") s.skin = val();
    if (name == "--pressure") s.pressure = val();
    if (name == "--servo-gain") s.servo_gain = val();
    if (name == "--servo-gain") s.servo_gain_given = true;
    if (name == "--bonded") s.bonded = true;
    if (name == "--keep-prestress") s.keep_prestress = true;
    if (name == "--strain-rate") s.strain_rate = o.s.strain_rate;
  }
  // Options that would be ignored (from the command line or the --config file).
  if (s.keep_prestress && !s.bonded) throw InputError("--keep-prestress needs --bonded");
  if (!(s.pressure >= 0.0) && s.servo_gain_given) {
    throw InputError("--servo-gain needs --pressure (the servo's target)");
  }
  const dem::DemParameters p = resolve(s, state);
  if (s.bonded && !state.list.frozen) {
    dem::build_list(state, p.skin);
    dem::freeze_bonds(state, s.keep_prestress);
  }
  if (o.steps > std::numeric_limits<std::int64_t>::max() - state.step) {
    throw InputError(
        fmt::format("--steps {}: the checkpoint is at step {}, and step {} + {} is "
                    "beyond the largest step count (2^63 - 1)",
                    o.steps, state.step, state.step, o.steps));
  }

  std::optional<Trajectory> traj;
  if (!o.trajectory.empty()) {
    traj.emplace(o.trajectory, output_note(sub), o.resume.empty() ? nullptr : &state);
  }
  dem::RunControl c;
  c.target_step = state.step + o.steps;
  c.stop = install_stop_handlers();
  c.adapt_threads = o.threads <= 0;  // an explicit --threads is kept, busy CPUs or not
  c.checkpoint_path = o.checkpoint;
  c.checkpoint_every_steps = o.checkpoint_every;
  c.checkpoint_every_seconds = 60.0 * o.checkpoint_minutes;
  // The checkpoint keeps the resolved values (dt, damping), so a resume never re-derives them.
  RunSettings resolved = s;
  resolved.dt = p.dt;
  resolved.gamma_n = p.law.gamma_n;
  resolved.gamma_t = p.law.gamma_t;
  c.checkpoint_note = resolved.to_toml();
  if (traj) {
    c.observe_every = o.every > 0 ? o.every : std::max<std::int64_t>(1, o.steps / 100);
    c.observer = [&](const dem::State& st) { traj->add(st); };
  }
  const bool live = !o.quiet && isatty(fileno(stderr));
  if (live) {
    c.progress = [](const dem::RunProgress& pr) {
      fmt::print(stderr,
                 "\r\033[Kstep {} / {}  p {:.4e}  Gamma_all {:.3f}  residual {:.2e}  KE {:.3e}  "
                 "{:.0f} steps/s  ETA {:.0f} s",
                 pr.step, pr.target_step, pr.pressure, pr.gamma_all, pr.residual, pr.kinetic_energy,
                 pr.steps_per_second, pr.eta_seconds);
      std::fflush(stderr);
    };
  }
  dem::ForceWorkspace ws;
  if (traj && !state.forces_valid) dem::prepare_forces(state, p, ws);
  if (traj && !traj->continued()) traj->add(state);
  dem::RunResult r;
  try {
    r = dem::run_dem(state, p, c, ws);
  } catch (...) {  // e.g. unstable: the frames written before are kept (docs/cli.md)
    if (traj) traj->close_after_error();
    throw;
  }
  if (live) fmt::print(stderr, "\n");
  if (traj) traj->close();

  if (!r.stopped) {  // an interrupted run leaves -o as it was (its state is in the checkpoint)
    io::PackingData data;
    data.packing = dem::to_packing(state);
    data.velocities = io::Velocities{state.vx, state.vy, state.omega};
    io::write_packing_file(
        o.output, data, format,
        file_note(sub, fmt::format("run: step {}, time {:.6g}", state.step, state.time), format));
  }
  const dem::RunProgress m = dem::measure_progress(state, p, ws);
  fmt::print("{} {} steps (now at step {}, time {:.6g}, dt {:.4g})\n",
             r.stopped ? "stopped after" : "ran", r.steps, state.step, state.time, p.dt);
  fmt::print("  pressure {:.6g}, Gamma_all {:.4f}, residual {:.2e}, kinetic energy {:.4e}\n",
             m.pressure, m.gamma_all, m.residual, m.kinetic_energy);
  fmt::print("  {:.1f} s, {:.1f} steps/s, {:.3g} particle-steps/s ({} threads{})\n", r.seconds,
             r.steps_per_second, r.steps_per_second * static_cast<double>(state.size()), r.threads,
             r.fewest_threads < r.threads
                 ? fmt::format(", {} while other processes kept the CPUs busy", r.fewest_threads)
                 : std::string());
  if (!o.json.empty()) {
    // The run's summary with the settings it ran with (dt and damping resolved), so that a
    // resumed run, whose command line holds none of them, records them too.
    io::Json doc = io::provenance_json(provenance(sub, std::nullopt, true));
    doc["run"] = {
        {"steps", r.steps},
        {"step", state.step},
        {"time", state.time},
        {"stopped", r.stopped},
        {"resumed_from", o.resume.empty() ? io::Json(nullptr) : io::Json(o.resume)},
        {"particles", state.size()},
        {"pressure", m.pressure},
        {"coordination_all", m.gamma_all},
        {"max_force_over_mean_contact_force", m.residual},
        {"kinetic_energy", m.kinetic_energy},
        {"seconds", r.seconds},
        {"steps_per_second", r.steps_per_second},
        {"particle_steps_per_second", r.steps_per_second * static_cast<double>(state.size())},
        {"threads", r.threads},
        {"fewest_threads", r.fewest_threads},
        {"checkpoints", r.checkpoints},
        {"settings", settings_json(resolved)}};
    io::write_json(o.json, std::move(doc));
  }
  std::vector<std::string> wrote;
  for (const std::string& f :
       {r.stopped ? std::string() : o.output, o.trajectory,
        r.checkpoints > 0 ? "checkpoint " + o.checkpoint : std::string(), o.json}) {
    if (!f.empty()) wrote.push_back(f);
  }
  if (!wrote.empty()) fmt::print("wrote {}\n", fmt::join(wrote, ", "));
  if (r.stopped) {
    throw ComputeError(
        o.checkpoint.empty()
            ? fmt::format("interrupted at step {} (no --checkpoint given: the state is not saved; "
                          "-o {} left as it was)",
                          state.step, o.output)
            : fmt::format("interrupted at step {} (-o {} left as it was); resume with --resume {}",
                          state.step, o.output, o.checkpoint));
  }
}

}  // namespace

void add_run(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Plain DEM run of a packing for N steps");
  sub->add_option("packing", o->packing, "Packing file (LAMMPS data, native or LAMMPS dump)");
  add_frame_option(sub, o->frame);
  sub->add_option("--resume", o->resume, "Continue from a checkpoint (bitwise exact)");
  sub->add_option("--steps", o->steps, "Number of steps")->required()->check(step_count());
  sub->add_option("--config", o->config,
                  "TOML file with kn, kt, friction, damping, restitution, dt, "
                  "background_damping, skin, strain_rate, pressure, servo_gain, bonded, ...");
  sub->add_option("--kn", o->s.kn, "Normal stiffness")->capture_default_str()->check(positive());
  sub->add_option("--kt", o->s.kt, "Tangential stiffness")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--friction", o->s.friction, "Coulomb friction coefficient")
      ->capture_default_str()
      ->check(non_negative());
  CLI::Option* damping =
      sub->add_option("--damping", o->s.damping, "Damping ratio, normal and tangential, in [0, 1)")
          ->capture_default_str()
          ->check(unit_interval_closed_open());
  sub->add_option("--restitution", o->s.restitution, "Normal restitution (instead of --damping)")
      ->check(unit_interval_open_closed())
      ->excludes(damping);
  sub->add_option("--dt", o->s.dt, "Time step (default 0.1 sqrt(m_min/kn))")->check(positive());
  sub->add_option("--background-damping", o->s.background_damping,
                  "Viscous drag on velocities (1/time)")
      ->check(non_negative());
  sub->add_option("--skin", o->s.skin, "Verlet skin")->capture_default_str()->check(positive());
  sub->add_option("--strain-rate", o->s.strain_rate,
                  "Cell velocity gradient L as 4 numbers xx xy yx yy (e.g. simple shear 0 r 0 0)")
      ->expected(4)
      ->check(finite_number());
  sub->add_option("--pressure", o->s.pressure, "Isotropic pressure servo target")
      ->check(non_negative());
  sub->add_option("--servo-gain", o->s.servo_gain, "Servo gain (rate per relative stress error)")
      ->check(positive());
  sub->add_flag("--bonded", o->s.bonded, "Bond the current contacts (no loss, no sliding)");
  sub->add_flag("--keep-prestress", o->s.keep_prestress,
                "Bonded: keep the present forces (default: bonds start unloaded)");
  CLI::Option* trajectory =
      sub->add_option("--trajectory", o->trajectory,
                      "Trajectory: .pvd/.series (VTK) or .dump/.lammpstrj (LAMMPS dump)");
  sub->add_option("--every", o->every, "Trajectory frame every K steps (default steps/100)")
      ->check(step_count(1))
      ->needs(trajectory);
  sub->add_option("--json", o->json,
                  "Write the run's summary and resolved settings as JSON (with the provenance)");
  sub->add_option("--checkpoint", o->checkpoint, "Checkpoint file (written at the end too)");
  sub->add_option("--checkpoint-every", o->checkpoint_every, "Checkpoint every K steps")
      ->check(step_count(1));
  sub->add_option("--checkpoint-minutes", o->checkpoint_minutes, "Checkpoint every M minutes")
      ->check(positive());
  sub->add_option("--threads", o->threads,
                  "OpenMP threads, kept when the CPUs are busy (default: up to "
                  "OMP_NUM_THREADS, fewer while other processes keep the CPUs busy)")
      ->check(at_least_one());
  sub->add_option("--format", o->format, "Output format: lammps or native")
      ->check(CLI::IsMember({"lammps", "native"}));
  sub->add_flag("-q,--quiet", o->quiet, "No progress line on stderr");
  sub->add_option("-o,--output", o->output, "Final state (packing with velocities)")->required();
  sub->callback([sub, o] { run_run(*sub, *o); });
}

}  // namespace granmod::cli
