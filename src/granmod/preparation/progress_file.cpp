#include "granmod/preparation/progress_file.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/core/hash.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/version.hpp"

namespace granmod::preparation {

namespace {

constexpr char kMagic[] = "GRANMOD-PREPARATION";
constexpr std::int32_t kVersion = 1;

/// A double that must be finite.
double real(dem::CheckpointReader& r, const char* what) {
  const auto v = r.pod<double>();
  if (!std::isfinite(v)) r.fail(fmt::format("{} is not finite", what));
  return v;
}

/// A counter that must not be negative.
template <class T>
T count(dem::CheckpointReader& r, const char* what) {
  const auto v = r.pod<T>();
  if (v < 0) r.fail(fmt::format("{} is negative", what));
  return v;
}

/// A flag byte that must be 0 or 1.
bool flag(dem::CheckpointReader& r, const char* what) {
  const auto v = r.pod<std::uint8_t>();
  if (v > 1) r.fail(fmt::format("{} is not a flag", what));
  return v != 0;
}

void write_trial(dem::CheckpointWriter& w, const PrepareTrial& t) {
  w.pod(t.area_fraction);
  w.pod(t.gamma_lb);
  w.pod(t.pressure);
  w.pod(t.friction);
  w.pod(t.steps);
  w.pod(t.newton_iterations);
  w.pod(t.preconditioned_steps);
  w.pod(t.factorisations);
  w.pod(t.seconds);
  w.pod(static_cast<std::uint8_t>(t.jammed));
  w.str(t.stage);
  w.pod(t.residual);
  w.str(t.stopped_by);
}

PrepareTrial read_trial(dem::CheckpointReader& r) {
  PrepareTrial t;
  t.area_fraction = real(r, "trial area fraction");
  t.gamma_lb = real(r, "trial Gamma_lb");
  t.pressure = real(r, "trial pressure");
  t.friction = real(r, "trial friction");
  t.steps = count<std::int64_t>(r, "trial steps");
  t.newton_iterations = count<int>(r, "trial Newton iterations");
  t.preconditioned_steps = count<std::int64_t>(r, "trial preconditioned steps");
  t.factorisations = count<int>(r, "trial factorisations");
  t.seconds = real(r, "trial seconds");
  t.jammed = flag(r, "trial jammed");
  t.stage = r.str();
  t.residual = r.pod<double>();  // may be nan (not measured)
  t.stopped_by = r.str();
  return t;
}

void write_pair(dem::CheckpointWriter& w, const std::optional<std::pair<double, double>>& p) {
  w.pod(static_cast<std::uint8_t>(p.has_value()));
  if (p) {
    w.pod(p->first);
    w.pod(p->second);
  }
}

std::optional<std::pair<double, double>> read_pair(dem::CheckpointReader& r) {
  if (!flag(r, "pair flag")) return std::nullopt;
  const double a = real(r, "trial pair");
  const double b = real(r, "trial pair");
  return std::make_pair(a, b);
}

void write_law(dem::CheckpointWriter& w, const dem::ContactLaw& l) {
  w.pod(l.kn);
  w.pod(l.kt);
  w.pod(l.mu);
  w.pod(l.gamma_n);
  w.pod(l.gamma_t);
  w.pod(static_cast<std::uint8_t>(l.bonded));
}

dem::ContactLaw read_law(dem::CheckpointReader& r) {
  dem::ContactLaw l;
  l.kn = real(r, "contact law kn");
  l.kt = real(r, "contact law kt");
  l.mu = real(r, "contact law friction");
  l.gamma_n = real(r, "contact law gamma_n");
  l.gamma_t = real(r, "contact law gamma_t");
  l.bonded = flag(r, "contact law bonded");
  if (l.kn < 0.0 || l.kt < 0.0 || l.mu < 0.0 || l.gamma_n < 0.0 || l.gamma_t < 0.0) {
    r.fail("negative contact law parameter");
  }
  return l;
}

void write_optional_state(dem::CheckpointWriter& w, const std::optional<dem::State>& s) {
  w.pod(static_cast<std::uint8_t>(s.has_value()));
  if (s) w.state(*s);
}

std::optional<dem::State> read_optional_state(dem::CheckpointReader& r) {
  if (!flag(r, "state flag")) return std::nullopt;
  return r.state();
}

}  // namespace

std::string preparation_fingerprint(const PrepareParameters& p, const packing::Packing& start) {
  const packing::Particles& q = start.particles;
  std::uint64_t sum = core::kFnvOffsetBasis;
  sum = core::fnv1a64(q.id, sum);
  for (const std::vector<double>* v : {&q.radius, &q.density, &q.x, &q.y, &q.x_low, &q.y_low}) {
    sum = core::fnv1a64(*v, sum);
  }
  const core::Mat2 h = start.cell.h();
  sum = core::fnv1a64(std::vector<double>{h.xx, h.xy, h.yx, h.yy}, sum);
  return fmt::format(
      "target={}\ntolerance={}\nroute={}\nfriction={}\nkn={}\n"
      "kt_over_kn={}\nstart_area_fraction={}\nforce_tolerance={}\n"
      "trial_tolerance={}\nnewton_polish={}\nnewton_start={}\nrelaxation={}\n"
      "precondition_from={}\nrefine_from={}\nskin={}\n"
      "trial_steps={}\nparticles={}\nstarting packing checksum={:016x}\n"
      "granmod version={}\ngit revision={}\nforce loops={}\n",
      p.target, p.tolerance, route_name(p.route), p.friction, p.kn, p.kt_over_kn,
      p.start_area_fraction, p.force_tolerance, p.trial_tolerance, p.newton_polish ? 1 : 0,
      p.newton_start, p.preconditioned ? "preconditioned" : "fire", p.precondition_from,
      p.refine_from, p.skin, p.trial_steps, q.size(), sum, granmod::version, granmod::git_revision,
      dem::automatic_loops_name());
}

void check_fingerprint(const std::string& path, const std::string& stored,
                       const std::string& wanted) {
  if (stored == wanted) return;
  std::istringstream a(stored), b(wanted);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la));
    const bool gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) break;
    if (la != lb || ga != gb) {
      const std::string name = (ga ? la : lb).substr(0, (ga ? la : lb).find('='));
      const auto value = [](const std::string& line) {
        const std::size_t e = line.find('=');
        return e == std::string::npos ? std::string("(none)") : line.substr(e + 1);
      };
      throw InputError(fmt::format(
          "progress file {}: written by another preparation ({} {} there, {} here); remove it "
          "or give the same parameters",
          path, name, ga ? value(la) : "(none)", gb ? value(lb) : "(none)"));
    }
  }
}

void write_progress_file(const std::string& path, const PreparationProgress& g) {
  dem::CheckpointWriter w;
  w.str(g.fingerprint);
  w.pod(static_cast<std::int32_t>(g.route));
  const FrictionlessSearch& a = g.frictionless;
  w.state(a.s);
  w.pod(a.phi);
  w.pod(a.trial);
  write_pair(w, a.prev);
  w.pod(static_cast<std::uint8_t>(a.jammed.has_value()));
  if (a.jammed) {
    w.state(a.jammed->first);
    w.pod(a.jammed->second);
  }
  const FrictionalSearch& b = g.frictional;
  w.pod(static_cast<std::uint8_t>(b.pre_compressed));
  w.state(b.pre);
  w.pod(b.mu);
  w.pod(b.attempt);
  w.pod(static_cast<std::uint8_t>(b.attempt_started));
  w.state(b.s);
  w.state(b.below);
  w.pod(b.phi);
  w.pod(b.phi_below);
  w.pod(b.step);
  write_pair(w, b.prev);
  w.pod(b.trial);
  write_optional_state(w, g.best);
  w.pod(g.best_miss);
  write_law(w, g.best_law);
  write_law(w, g.law);
  w.pod(g.steps);
  w.pod(g.seconds);
  w.pod(g.friction);
  w.pod(static_cast<std::uint64_t>(g.trials.size()));
  for (const PrepareTrial& t : g.trials) write_trial(w, t);
  w.pod(g.newton_iterations);
  w.pod(g.refine_iterations);
  w.pod(g.factorisations);
  w.pod(g.preconditioned_steps);
  w.save(path, kMagic, kVersion);
}

PreparationProgress read_progress_file(const std::string& path) {
  dem::CheckpointReader r(path, kMagic, kVersion, "progress file");
  PreparationProgress g;
  g.fingerprint = r.str();
  const auto route = r.pod<std::int32_t>();
  if (route != static_cast<std::int32_t>(Route::frictionless) &&
      route != static_cast<std::int32_t>(Route::frictional)) {
    r.fail("bad route");
  }
  g.route = static_cast<Route>(route);
  FrictionlessSearch& a = g.frictionless;
  a.s = r.state();
  a.phi = real(r, "area fraction");
  a.trial = count<int>(r, "trial");
  a.prev = read_pair(r);
  if (flag(r, "jammed flag")) {
    dem::State s = r.state();
    const double phi = real(r, "jammed area fraction");
    a.jammed = std::make_pair(std::move(s), phi);
  }
  FrictionalSearch& b = g.frictional;
  b.pre_compressed = flag(r, "pre-compressed flag");
  b.pre = r.state();
  b.mu = real(r, "friction");
  b.attempt = count<int>(r, "attempt");
  b.attempt_started = flag(r, "attempt flag");
  b.s = r.state();
  b.below = r.state();
  b.phi = real(r, "area fraction");
  b.phi_below = real(r, "area fraction below");
  b.step = real(r, "area fraction step");
  b.prev = read_pair(r);
  b.trial = count<int>(r, "trial");
  g.best = read_optional_state(r);
  g.best_miss = real(r, "best miss");
  g.best_law = read_law(r);
  g.law = read_law(r);
  g.steps = count<std::int64_t>(r, "steps");
  g.seconds = real(r, "seconds");
  g.friction = real(r, "friction");
  const auto trials = r.pod<std::uint64_t>();
  if (trials > 100000) r.fail("bad trial count");
  for (std::uint64_t k = 0; k < trials; ++k) g.trials.push_back(read_trial(r));
  g.newton_iterations = count<int>(r, "Newton iterations");
  g.refine_iterations = count<int>(r, "refinement iterations");
  g.factorisations = count<int>(r, "factorisations");
  g.preconditioned_steps = count<std::int64_t>(r, "preconditioned steps");
  // the states of one preparation hold the same particles (or none: an unused search)
  std::size_t n = 0;
  for (const dem::State* s : {&a.s, &b.pre, &b.s, &b.below, g.best ? &*g.best : nullptr,
                              a.jammed ? &a.jammed->first : nullptr}) {
    if (s == nullptr || s->size() == 0) continue;
    if (n != 0 && s->size() != n) r.fail("states of different particle counts");
    n = s->size();
  }
  r.finish();
  return g;
}

}  // namespace granmod::preparation
