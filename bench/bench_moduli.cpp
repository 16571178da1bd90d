// Exact K, G and Voigt C (elasticity::compute_moduli) on large contact networks, with the
// assembly, ordering, factorisation, solves and post-processing timed separately (DESIGN.md
// section 4: 50,000 disks under 1 s and 1 GB; near-linear scaling to 10^6).
//
// The network is a jittered triangular lattice with random radii and vacancies, with the disks of
// fewer than 3 contacts removed (Gamma_lb near 4.45, no DEM preparation needed): topologically
// like a dense jammed packing for the solver, but not a prepared packing. Run e.g.
//   bench_moduli --benchmark_filter='Moduli/50000'   (peak memory of that size alone)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "granmod/core/random.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"

namespace {

using namespace granmod;

packing::Packing network(std::size_t target) {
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
  // Drop the particles with fewer than 3 contacts (repeatedly), which could form local
  // mechanisms (chains of 3 two-contact disks): the benchmark needs a rigid network.
  const packing::RattlerMask mask = packing::remove_rattlers(packing::find_contacts(pk), 3);
  packing::Packing out;
  out.cell = pk.cell;
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    if (mask.load_bearing[i]) {
      out.particles.push_back(pk.particles.id[i], pk.particles.radius[i], pk.particles.x[i],
                              pk.particles.y[i]);
    }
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

void Moduli(benchmark::State& state) {
  const packing::Packing pk = network(static_cast<std::size_t>(state.range(0)));
  const packing::ContactNetwork net = packing::find_contacts(pk);
  elasticity::ModuliOptions o;
  o.kn = 1.0;
  o.kt = 0.5;
  o.solver = static_cast<elasticity::SolverKind>(state.range(1));
  elasticity::ModuliTimings t;
  elasticity::ModuliResult r;
  for (auto _ : state) {
    r = elasticity::compute_moduli(pk, net, o);
    benchmark::ClobberMemory();
    t.assemble_s += r.timings.assemble_s;
    t.analyse_s += r.timings.analyse_s;
    t.factorise_s += r.timings.factorise_s;
    t.solve_s += r.timings.solve_s;
    t.post_s += r.timings.post_s;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(pk.particles.size());
  state.counters["gamma_lb"] = 2.0 * static_cast<double>(r.network.size()) /
                               static_cast<double>(r.mask.load_bearing_particles);
  state.counters["dofs"] = static_cast<double>(r.dofs);
  state.counters["nnz_lower"] = static_cast<double>(r.nonzeros);
  state.counters["assemble_s"] = t.assemble_s / it;
  state.counters["analyse_s"] = t.analyse_s / it;
  state.counters["factorise_s"] = t.factorise_s / it;
  state.counters["solve_s"] = t.solve_s / it;
  state.counters["post_s"] = t.post_s / it;
  state.counters["total_s"] = t.total() / it;
  state.counters["K"] = r.K;
  state.counters["G"] = r.G;
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.SetLabel(elasticity::solver_name(o.solver));
}

constexpr auto kCholmod = static_cast<long>(elasticity::SolverKind::cholmod);
constexpr auto kSimplicial = static_cast<long>(elasticity::SolverKind::simplicial_ldlt);

BENCHMARK(Moduli)
    ->Args({10000, kCholmod})
    ->Args({50000, kCholmod})
    ->Args({50000, kSimplicial})
    ->Args({100000, kCholmod})
    ->Args({300000, kCholmod})
    ->Args({1000000, kCholmod})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// The quasi-static DEM route on the same network: K and G with FIRE to the force tolerance
// 10^-range(1); the errors against the exact response tell which tolerance reaches 1e-3.
void DemRoute(benchmark::State& state) {
  const packing::Packing pk = network(static_cast<std::size_t>(state.range(0)));
  elasticity::ModuliOptions o;
  o.kt = 0.5;
  const elasticity::ModuliResult exact = elasticity::compute_moduli(pk, o);
  elasticity::DemModuliOptions d;
  d.kt = 0.5;
  d.force_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  elasticity::DemModuliResult r;
  for (auto _ : state) {
    r = elasticity::dem_moduli(pk, d);
    benchmark::ClobberMemory();
  }
  state.counters["particles"] = static_cast<double>(pk.particles.size());
  state.counters["fire_steps"] = static_cast<double>(r.steps);
  state.counters["K_rel_err"] = std::abs(r.K - exact.K) / exact.K;
  state.counters["G_rel_err"] = std::abs(r.G - exact.G) / exact.G;
  state.counters["exact_total_s"] = exact.timings.total();
  state.counters["dem_s"] = r.seconds;
  state.counters["ratio"] = r.seconds / exact.timings.total();
}

BENCHMARK(DemRoute)
    ->Args({10000, 3})
    ->Args({10000, 4})
    ->Args({10000, 6})
    ->Args({50000, 4})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
