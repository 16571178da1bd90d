// Cost of the homogenisation theories (issue 5 targets: 1PF and PF under 0.5 s each on 50,000
// disks; shell(m) for m = 1..4). The network is a jittered, 10% vacant triangular lattice of
// 50,176 sites (Gamma_lb about 4.8): a disordered network without a DEM preparation. Set
// GRANMOD_BENCH_PACKING=file to time a prepared packing instead.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "granmod/io/packing_file.hpp"
#include "granmod/theory/predictions.hpp"
#include "random_networks.hpp"

namespace {

using namespace granmod;

struct Fixture {
  packing::Packing packing;
  packing::ContactNetwork network;
};

const Fixture& fixture() {
  static const std::unique_ptr<Fixture> f = [] {
    auto out = std::make_unique<Fixture>();
    if (const char* path = std::getenv("GRANMOD_BENCH_PACKING")) {
      out->packing = io::read_packing_file(path).packing;
    } else {
      out->packing = test_support::jittered_lattice(1, 224, 224, 0.06, 0.08, 0.1);
    }
    out->network = theory::load_bearing_network(packing::find_contacts(out->packing), 0.5);
    return out;
  }();
  return *f;
}

void report(benchmark::State& state, const theory::TheoryResult& r) {
  state.counters["particles"] = static_cast<double>(fixture().packing.particles.size());
  state.counters["contacts"] = static_cast<double>(fixture().network.size());
  state.counters["G"] = r.G;
  state.counters["mean_members"] = r.mean_members;
}

void BM_Uniform(benchmark::State& state) {
  const Fixture& f = fixture();
  theory::TheoryResult r;
  for (auto _ : state) r = theory::uniform_strain({f.packing, f.network, 1.0, 0.5});
  report(state, r);
}

void BM_ParticleShell(benchmark::State& state) {
  const Fixture& f = fixture();
  theory::TheoryResult r;
  for (auto _ : state) {
    r = theory::particle_fluctuation({f.packing, f.network, 1.0, 0.5},
                                     static_cast<int>(state.range(0)));
  }
  report(state, r);
}

void BM_PairShell(benchmark::State& state) {
  const Fixture& f = fixture();
  theory::TheoryResult r;
  for (auto _ : state) {
    r = theory::pair_fluctuation({f.packing, f.network, 1.0, 0.5},
                                 static_cast<int>(state.range(0)));
  }
  report(state, r);
}

}  // namespace

BENCHMARK(BM_Uniform)->Unit(benchmark::kMillisecond)->UseRealTime();
// m = 0 is 1PF / PF.
BENCHMARK(BM_ParticleShell)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PairShell)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
