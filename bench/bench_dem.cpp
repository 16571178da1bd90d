// DEM throughput: particle-steps per second of velocity-Verlet steps (frictional Hooke law with
// history and damping) on a dense packing of 10,000 and 50,000 disks, on 1 and 2 threads, and of
// frictionless FIRE steps (the preparation's minimiser) after a small decompression of it.
// The side-by-side comparison with LAMMPS is bench/lammps/compare_dem.py.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <map>

#include "granmod/dem/fire.hpp"
#include "granmod/dem/forces.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/packing/random_gas.hpp"

namespace {

using namespace granmod;

/// A dense frictionless-jammed packing (phi 0.86, FIRE to 1e-4), cached per size.
const dem::State& dense(std::size_t n) {
  static std::map<std::size_t, dem::State> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  packing::GasParameters g;
  g.particles = n;
  g.area_fraction = 0.5;
  g.seed = 7;
  dem::State s = dem::state_from_packing(packing::random_gas(g));
  const double f = std::sqrt(0.5 / 0.86) - 1.0;
  dem::deform_cell(s, core::Mat2::diag(f, f), 1.0);
  dem::DemParameters p;
  dem::FireParameters fire;
  fire.force_tolerance = 1e-4;
  dem::ForceWorkspace ws;
  dem::fire_minimise(s, p, fire, ws);
  return cache.emplace(n, std::move(s)).first->second;
}

/// Both benchmarks: 10,000 and 50,000 disks, on 1 and 2 threads.
void sizes_and_threads(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {10000, 50000}) {
    for (std::int64_t t : {1, 2}) b->Args({n, t});
  }
  b->Unit(benchmark::kMillisecond)->MinTime(2.0);
}

/// Reports particle-steps (steps x range(0) disks) and the thread count; back to 2 threads.
void report(benchmark::State& bs, std::int64_t steps) {
  bs.SetItemsProcessed(steps * bs.range(0));
  bs.counters["threads"] = static_cast<double>(bs.range(1));
  omp_set_num_threads(2);
}

void BM_VerletStep(benchmark::State& bs) {
  const auto n = static_cast<std::size_t>(bs.range(0));
  omp_set_num_threads(static_cast<int>(bs.range(1)));
  dem::State s = dense(n);
  dem::DemParameters p;
  p.law = dem::ContactLaw{1.0, 0.5, 0.5, 0.0, 0.0, false};
  const double mref = dem::effective_mass(0.5, 0.5);
  p.law.gamma_n = dem::damping_from_ratio(0.1, 1.0, mref);
  p.law.gamma_t = dem::damping_from_ratio(0.1, 0.5, mref);
  p.dt = 0.02;
  p.skin = 0.3;
  dem::ForceWorkspace ws;
  dem::prepare_forces(s, p, ws);
  for (int k = 0; k < 20; ++k) dem::verlet_step(s, p, ws);  // warm up
  for (auto _ : bs) dem::verlet_step(s, p, ws);
  report(bs, static_cast<std::int64_t>(bs.iterations()));
}

BENCHMARK(BM_VerletStep)->Apply(sizes_and_threads);

/// FIRE steps (frictionless, fixed cell) from the dense packing decompressed by 1e-3, 400 steps
/// per iteration (the minimiser never converges in that time).
void BM_FireStep(benchmark::State& bs) {
  const auto n = static_cast<std::size_t>(bs.range(0));
  omp_set_num_threads(static_cast<int>(bs.range(1)));
  dem::State start = dense(n);
  dem::deform_cell(start, core::Mat2::diag(1e-3, 1e-3), 1.0);
  const dem::DemParameters p;
  dem::FireParameters fire;
  fire.force_tolerance = 1e-14;
  fire.max_steps = 400;
  dem::ForceWorkspace ws;
  for (auto _ : bs) {
    bs.PauseTiming();
    dem::State s = start;
    bs.ResumeTiming();
    dem::fire_minimise(s, p, fire, ws);
  }
  report(bs, static_cast<std::int64_t>(bs.iterations()) * fire.max_steps);
}

BENCHMARK(BM_FireStep)->Apply(sizes_and_threads);

}  // namespace

// BENCHMARK_MAIN, with the force loops this CPU runs in the context header.
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("force_loops", granmod::dem::automatic_loops_name());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
