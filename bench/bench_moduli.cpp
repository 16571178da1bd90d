// Exact K, G and Voigt C (elasticity::compute_moduli) on large contact networks, with the
// assembly, ordering, factorisation, solves and post-processing timed separately (DESIGN.md
// section 4: 50,000 disks under 1 s and 1 GB; near-linear scaling to 10^6).
//
// The size N > 0 is a jittered triangular lattice with random radii and vacancies, with the disks
// of fewer than 3 contacts removed (Gamma_lb near 4.45, no DEM preparation needed): topologically
// like a dense jammed packing for the solver, but not a prepared packing; it gives the scaling
// from 10^4 to 10^6. Size 0 is the prepared packing in the file GRANMOD_BENCH_PACKING (e.g. the
// 50,000-disk packing of docs/theory.md, "Performance"). Run e.g.
//   bench_moduli --benchmark_filter='Moduli/50000/'   (peak memory of that size alone)
//   GRANMOD_BENCH_PACKING=p50k.data bench_moduli --benchmark_filter='/0/'
// Moduli arguments: size, ordering (elasticity::Ordering), supernodal, ordering of the particle
// graph (with `given`), particle order (0 as stored, 1 shuffled, 2 Hilbert curve).
// OPENBLAS_NUM_THREADS sets the BLAS threads of the supernodal factorisation.
// Mechanisms: a network with a handful of local zero modes against the same one without them.
// DemToAccuracy: the exact route against the DEM route (FIRE and damped) on the size-0 packing,
// the time of each to K and G within 1e-3 (docs/theory.md section 9, "Time to 1e-3").
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <numeric>
#include <string>

#include "granmod/core/random.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"

namespace {

using namespace granmod;

// Only the particles with keep[i] != 0.
packing::Packing subset(const packing::Packing& pk, const std::vector<std::uint8_t>& keep) {
  packing::Packing out;
  out.cell = pk.cell;
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    if (keep[i]) {
      out.particles.push_back(pk.particles.id[i], pk.particles.radius[i], pk.particles.x[i],
                              pk.particles.y[i]);
    }
  }
  return out;
}

// min_contacts: the particles with fewer contacts are peeled off (repeatedly); 2 leaves local
// mechanisms (chains of two-contact disks), 3 a rigid network.
packing::Packing lattice_network(std::size_t target, int min_contacts = 3) {
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(target))));
  const std::size_t nx = side, ny = side + (side % 2);
  const double h = std::sqrt(3.0) / 2.0;
  packing::Packing pk;
  pk.cell = core::Cell::rectangle(static_cast<double>(nx), static_cast<double>(ny) * h);
  const core::RandomStream rng(2024, core::StreamPurpose::test);
  std::int64_t id = 1;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = j * nx + i;
      if (rng.uniform(k, 0) < 0.03) continue;  // vacancies
      const double x = static_cast<double>(i) + 0.5 * static_cast<double>(j % 2) +
                       0.12 * (2.0 * rng.uniform(k, 1) - 1.0);
      const double y = static_cast<double>(j) * h + 0.12 * (2.0 * rng.uniform(k, 2) - 1.0);
      pk.particles.push_back(id++, 0.5 * (1.08 + 0.08 * (2.0 * rng.uniform(k, 3) - 1.0)), x, y);
    }
  }
  // By default drop the particles with fewer than 3 contacts (repeatedly), which could form
  // local mechanisms (chains of 3 two-contact disks): the scaling needs a rigid network.
  return subset(pk,
                packing::remove_rattlers(packing::find_contacts(pk), min_contacts).load_bearing);
}

// The benchmark packing of `size` (0: the file GRANMOD_BENCH_PACKING), cached.
const packing::Packing& bench_packing(std::size_t size) {
  static std::map<std::size_t, packing::Packing> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  if (cache.size() > 1) cache.clear();  // keep the memory of one large size at a time
  if (size > 0) return cache[size] = lattice_network(size);
  const char* path = std::getenv("GRANMOD_BENCH_PACKING");
  if (!path) throw std::runtime_error("size 0 needs GRANMOD_BENCH_PACKING=file");
  return cache[size] = io::read_packing_file(path).packing;
}

// The packing with its particles permuted: 1 a random shuffle, 2 along the Hilbert curve.
packing::Packing permuted(const packing::Packing& pk, long how) {
  if (how == 0) return pk;
  const std::size_t n = pk.particles.size();
  std::vector<std::uint32_t> ord(n);
  if (how == 1) {
    std::iota(ord.begin(), ord.end(), 0u);
    const core::RandomStream rng(77, core::StreamPurpose::test);
    for (std::size_t i = n - 1; i > 0; --i) {
      const auto j = static_cast<std::size_t>(rng.uniform(i, 0) * static_cast<double>(i + 1));
      std::swap(ord[i], ord[std::min(j, i)]);
    }
  } else {
    dem::State s;  // hilbert_order reads the centres and the cell only
    s.radius = pk.particles.radius;
    s.x = pk.particles.x;
    s.y = pk.particles.y;
    s.cell = pk.cell;
    ord = dem::hilbert_order(s);
  }
  packing::Packing out;
  out.cell = pk.cell;
  for (std::uint32_t k : ord) {
    out.particles.push_back(pk.particles.id[k], pk.particles.radius[k], pk.particles.x[k],
                            pk.particles.y[k]);
  }
  return out;
}

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

elasticity::ModuliOptions moduli_options(const benchmark::State& state) {
  elasticity::ModuliOptions o;
  o.kn = 1.0;
  o.kt = 0.5;
  o.solver = elasticity::SolverKind::cholmod;
  if (state.range(1) < 0) {
    o.solver = elasticity::SolverKind::simplicial_ldlt;
  } else {
    o.solver_settings.ordering = static_cast<elasticity::Ordering>(state.range(1));
  }
  o.solver_settings.supernodal = state.range(2) != 0;
  o.particle_graph_ordering = static_cast<elasticity::Ordering>(state.range(3));
  return o;
}

void report(benchmark::State& state, const packing::Packing& pk, const elasticity::ModuliResult& r,
            const elasticity::ModuliTimings& t, const elasticity::ModuliTimings& cpu, double runs) {
  state.counters["particles"] = static_cast<double>(pk.particles.size());
  state.counters["gamma_lb"] = 2.0 * static_cast<double>(r.network.size()) /
                               static_cast<double>(r.mask.load_bearing_particles);
  state.counters["dofs"] = static_cast<double>(r.dofs);
  state.counters["nnz_lower"] = static_cast<double>(r.nonzeros);
  state.counters["nnz_L"] = r.factor.factor_nonzeros;
  state.counters["GFlop"] = r.factor.flops * 1e-9;
  state.counters["assemble_s"] = t.assemble_s / runs;
  state.counters["analyse_s"] = t.analyse_s / runs;
  state.counters["ordering_s"] = t.ordering_s / runs;
  state.counters["factorise_s"] = t.factorise_s / runs;
  state.counters["rcond_s"] = r.factor.rcond_s;
  state.counters["solve_s"] = t.solve_s / runs;
  state.counters["mechanisms_s"] = t.mechanisms_s / runs;
  state.counters["post_s"] = t.post_s / runs;
  state.counters["total_s"] = t.total() / runs;
  state.counters["cpu_assemble_s"] = cpu.assemble_s / runs;
  state.counters["cpu_analyse_s"] = cpu.analyse_s / runs;
  state.counters["cpu_ordering_s"] = cpu.ordering_s / runs;
  state.counters["cpu_factorise_s"] = cpu.factorise_s / runs;
  state.counters["cpu_solve_s"] = cpu.solve_s / runs;
  state.counters["cpu_post_s"] = cpu.post_s / runs;
  state.counters["cpu_total_s"] = cpu.total() / runs;
  state.counters["K"] = r.K;
  state.counters["G"] = r.G;
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.SetLabel(std::string(elasticity::solver_name(r.solver)) + " " + r.factor.ordering +
                 (r.factor.supernodal ? " supernodal" : " simplicial"));
}

void add(elasticity::ModuliTimings& sum, const elasticity::ModuliTimings& t) {
  sum.assemble_s += t.assemble_s;
  sum.analyse_s += t.analyse_s;
  sum.ordering_s += t.ordering_s;
  sum.factorise_s += t.factorise_s;
  sum.solve_s += t.solve_s;
  sum.mechanisms_s += t.mechanisms_s;
  sum.post_s += t.post_s;
}

// The timed loop: compute_moduli of `pk` at every iteration, the mean timings reported.
elasticity::ModuliResult timed_moduli(benchmark::State& state, const packing::Packing& pk,
                                      const elasticity::ModuliOptions& o) {
  const packing::ContactNetwork net = packing::find_contacts(pk);
  elasticity::ModuliTimings t, cpu;
  elasticity::ModuliResult r;
  for (auto _ : state) {
    r = elasticity::compute_moduli(pk, net, o);
    benchmark::ClobberMemory();
    add(t, r.timings);
    add(cpu, r.cpu_timings);
  }
  report(state, pk, r, t, cpu, static_cast<double>(state.iterations()));
  return r;
}

void Moduli(benchmark::State& state) {
  const packing::Packing pk =
      permuted(bench_packing(static_cast<std::size_t>(state.range(0))), state.range(4));
  timed_moduli(state, pk, moduli_options(state));
}

using elasticity::Ordering;
constexpr long kGiven = static_cast<long>(Ordering::given);
constexpr long kAmd = static_cast<long>(Ordering::amd);
constexpr long kMetis = static_cast<long>(Ordering::metis);
constexpr long kNesdis = static_cast<long>(Ordering::nesdis);
constexpr long kDefault = static_cast<long>(Ordering::cholmod_default);
constexpr long kEigen = -1;  // Eigen's SimplicialLDLT (AMD)

// The default options (particle-graph METIS, supernodal) over the sizes: the scaling table;
// AMD on the matrix for comparison.
BENCHMARK(Moduli)
    ->ArgNames({"N", "ord", "super", "graph", "perm"})
    ->Args({10000, kGiven, 1, kMetis, 0})
    ->Args({50000, kGiven, 1, kMetis, 0})
    ->Args({100000, kGiven, 1, kMetis, 0})
    ->Args({300000, kGiven, 1, kMetis, 0})
    ->Args({1000000, kGiven, 1, kMetis, 0})
    ->Args({10000, kAmd, 1, kMetis, 0})
    ->Args({50000, kAmd, 1, kMetis, 0})
    ->Args({100000, kAmd, 1, kMetis, 0})
    ->Args({300000, kAmd, 1, kMetis, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// The choices, on a given size (the file with 0): orderings of the matrix and of the particle
// graph, supernodal against simplicial, the particle order.
void Choices(benchmark::internal::Benchmark* b) {
  b->ArgNames({"N", "ord", "super", "graph", "perm"});
  for (long n : {0L, 50000L}) {
    for (long ord : {kAmd, kMetis, kNesdis, kDefault}) b->Args({n, ord, 1, kMetis, 0});
    for (long g : {kAmd, kMetis, kNesdis}) b->Args({n, kGiven, 1, g, 0});
    b->Args({n, kGiven, 0, kMetis, 0});
    b->Args({n, kAmd, 0, kMetis, 0});
    b->Args({n, kEigen, 0, kMetis, 0});
    for (long perm : {1L, 2L}) {
      b->Args({n, kAmd, 1, kMetis, perm});
      b->Args({n, kGiven, 1, kMetis, perm});
    }
  }
}
BENCHMARK(Moduli)
    ->Name("Choices")
    ->Apply(Choices)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// A second call on the same network with a workspace (e.g. the next kt/kn of a sweep) skips the
// ordering and the analysis.
void ReusedAnalysis(benchmark::State& state) {
  const packing::Packing& pk = bench_packing(static_cast<std::size_t>(state.range(0)));
  const packing::ContactNetwork net = packing::find_contacts(pk);
  elasticity::ModuliOptions o;
  o.kt = 0.5;
  elasticity::ModuliWorkspace ws;
  elasticity::compute_moduli(pk, net, o, &ws);
  elasticity::ModuliTimings t, cpu;
  elasticity::ModuliResult r;
  double kt = 0.5;
  for (auto _ : state) {
    o.kt = (kt *= 0.9);
    r = elasticity::compute_moduli(pk, net, o, &ws);
    benchmark::ClobberMemory();
    add(t, r.timings);
    add(cpu, r.cpu_timings);
  }
  report(state, pk, r, t, cpu, static_cast<double>(state.iterations()));
  state.counters["reuses"] = static_cast<double>(ws.reuses);
}
BENCHMARK(ReusedAnalysis)
    ->Arg(0)
    ->Arg(50000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// The quasi-static DEM route on the same packing: K and G with FIRE to the force tolerance
// 10^-range(1); the errors against the exact response tell which tolerance reaches 1e-3, and
// `ratio` is the DEM time over the exact route's (both with kt/kn = 0.5; wall clock, and
// `cpu_ratio` of the process CPU times, all threads, steadier on a loaded machine).
void DemRoute(benchmark::State& state) {
  const packing::Packing& pk = bench_packing(static_cast<std::size_t>(state.range(0)));
  elasticity::ModuliOptions o;
  o.kt = 0.5;
  std::clock_t c0 = std::clock();
  const elasticity::ModuliResult exact = elasticity::compute_moduli(pk, o);
  const double exact_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  elasticity::DemModuliOptions d;
  d.kt = 0.5;
  d.force_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  elasticity::DemModuliResult r;
  double dem_cpu = 0.0;
  for (auto _ : state) {
    c0 = std::clock();
    r = elasticity::dem_moduli(pk, d);
    benchmark::ClobberMemory();
    dem_cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  }
  dem_cpu /= static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(pk.particles.size());
  state.counters["force_tol"] = d.force_tolerance;
  state.counters["fire_steps"] = static_cast<double>(r.steps);
  state.counters["K_rel_err"] = std::abs(r.K - exact.K) / exact.K;
  state.counters["G_rel_err"] = std::abs(r.G - exact.G) / exact.G;
  state.counters["exact_total_s"] = exact.timings.total();
  state.counters["exact_cpu_s"] = exact_cpu;
  state.counters["dem_s"] = r.seconds;
  state.counters["dem_cpu_s"] = dem_cpu;
  state.counters["ratio"] = r.seconds / exact.timings.total();
  state.counters["cpu_ratio"] = dem_cpu / exact_cpu;
}

BENCHMARK(DemRoute)
    ->ArgNames({"N", "tol_exp"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({0, 3})
    ->Args({0, 4})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Args({10000, 4})
    ->Args({50000, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// Time to an accuracy, side by side: the exact route against the DEM route (K and G from the
// paper's two loading paths, relaxed by FIRE or, as in the paper, by damped dynamics with the
// default drag) on the same packing and kt/kn = range(0) / 100. The force tolerance is swept
// from 1e-1 down (1, 3 per decade) to the first at which K and G both lie within 1e-3 of the
// exact values; `dem_s` is that single run (each run starts afresh), `ratio` = dem_s / exact_s,
// wall clock around each call on the same threads (exact_s the better of two calls, the
// contact search included in both). range(1): 0 FIRE, 1 damped. `reached` 0: not within 1e-3
// even at 1e-5 (the floor of eps0's geometric nonlinearity).
void DemToAccuracy(benchmark::State& state) {
  const packing::Packing& pk = bench_packing(0);
  const double kt = static_cast<double>(state.range(0)) / 100.0;
  constexpr double kAccuracy = 1e-3;
  using clock = std::chrono::steady_clock;
  auto seconds_since = [](clock::time_point t0) {
    return std::chrono::duration<double>(clock::now() - t0).count();
  };
  elasticity::ModuliOptions o;
  o.kt = kt;
  elasticity::ModuliResult exact;
  double exact_s = 0.0;
  for (int k = 0; k < 2; ++k) {
    const auto t0 = clock::now();
    exact = elasticity::compute_moduli(pk, o);
    const double s = seconds_since(t0);
    exact_s = k == 0 ? s : std::min(exact_s, s);
  }
  elasticity::DemModuliOptions d;
  d.kt = kt;
  d.relaxation =
      state.range(1) != 0 ? elasticity::Relaxation::damped : elasticity::Relaxation::fire;
  elasticity::DemModuliResult r;
  double dem_s = 0.0, k_err = 0.0, g_err = 0.0;
  bool reached = false;
  for (auto _ : state) {
    for (int e = 2; e <= 10 && !reached; ++e) {
      d.force_tolerance = e % 2 == 0 ? std::pow(10.0, -static_cast<double>(e / 2))
                                     : 3.0 * std::pow(10.0, -static_cast<double>((e + 1) / 2));
      const auto t0 = clock::now();
      r = elasticity::dem_moduli(pk, d);
      dem_s = seconds_since(t0);
      k_err = std::abs(r.K - exact.K) / exact.K;
      g_err = std::abs(r.G - exact.G) / exact.G;
      reached = k_err <= kAccuracy && g_err <= kAccuracy;
    }
  }
  state.counters["gamma_lb"] = 2.0 * static_cast<double>(exact.network.size()) /
                               static_cast<double>(exact.mask.load_bearing_particles);
  state.counters["kt_over_kn"] = kt;
  state.counters["reached"] = reached ? 1.0 : 0.0;
  state.counters["force_tol"] = d.force_tolerance;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["K_rel_err"] = k_err;
  state.counters["G_rel_err"] = g_err;
  state.counters["exact_s"] = exact_s;
  state.counters["dem_s"] = dem_s;
  state.counters["ratio"] = dem_s / exact_s;
  state.SetLabel(state.range(1) != 0 ? "damped" : "fire");
}

BENCHMARK(DemToAccuracy)
    ->ArgNames({"kt_pct", "damped"})
    ->ArgsProduct({{5, 50, 100}, {0, 1}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

// A network with a handful of local mechanisms (the lattice network peeled to 2 contacts only:
// chains of two-contact disks) against the same network after removing the particles the modes
// move (rigid), side by side: range(1) = 1 with the mechanisms, 0 without. kt/kn = 0.5.
void Mechanisms(benchmark::State& state) {
  static std::map<std::size_t, std::pair<packing::Packing, packing::Packing>> cache;
  const auto n = static_cast<std::size_t>(state.range(0));
  if (!cache.count(n)) {
    packing::Packing with = lattice_network(n, 2);
    elasticity::ModuliOptions o;
    o.kt = 0.5;
    const elasticity::ModuliResult r = elasticity::compute_moduli(with, o);
    std::vector<std::uint8_t> keep(with.particles.size(), 1);
    for (std::size_t p : r.mechanisms.particles) keep[p] = 0;
    packing::Packing without = subset(with, keep);
    cache[n] = {std::move(with), std::move(without)};
  }
  const packing::Packing& pk = state.range(1) ? cache[n].first : cache[n].second;
  elasticity::ModuliOptions o;
  o.kt = 0.5;
  const elasticity::ModuliResult r = timed_moduli(state, pk, o);
  state.counters["zero_modes"] = static_cast<double>(r.mechanisms.modes);
  state.counters["mode_particles"] = static_cast<double>(r.mechanisms.particles.size());
}
BENCHMARK(Mechanisms)
    ->ArgNames({"N", "mechanisms"})
    ->Args({50000, 0})
    ->Args({50000, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->UseRealTime();

BENCHMARK_MAIN();
