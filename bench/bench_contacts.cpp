// Contact-network extraction (cell list + minimum image) for up to 10^6 disks at area fraction
// 0.84 (issue 2 target: 10^6 disks under 1 s). The packing is a random gas compressed affinely
// to 0.84, so the overlaps are those of a dense random packing without DEM.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/packing/rattlers.hpp"

namespace {

using granmod::packing::Packing;

const Packing& dense_packing(std::size_t n) {
  static std::map<std::size_t, Packing> cache;  // benchmark fixture cache, not library state
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  granmod::packing::GasParameters gas;
  gas.particles = n;
  gas.area_fraction = 0.5;
  gas.seed = 2026;
  Packing p = granmod::packing::random_gas(gas);
  const double scale = std::sqrt(0.5 / 0.84) - 1.0;  // shrink lengths: phi -> 0.84
  granmod::packing::apply_affine_strain(p, granmod::core::Mat2::diag(scale, scale));
  return cache.emplace(n, std::move(p)).first->second;
}

void BM_FindContacts(benchmark::State& state) {
  const Packing& p = dense_packing(static_cast<std::size_t>(state.range(0)));
  std::size_t contacts = 0;
  for (auto _ : state) {
    const auto net = granmod::packing::find_contacts(p);
    contacts = net.size();
    benchmark::DoNotOptimize(net.lx.data());
  }
  const double n = static_cast<double>(p.particles.size());
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["coordination"] = 2.0 * static_cast<double>(contacts) / n;
  // Bytes held per particle: Particles (6 x 8) + ContactNetwork (2x4 + 2x4 + 5x8 per contact).
  state.counters["bytes_per_particle"] =
      48.0 + static_cast<double>(contacts) * (8.0 + 8.0 + 40.0) / n;
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_RemoveRattlers(benchmark::State& state) {
  const Packing& p = dense_packing(static_cast<std::size_t>(state.range(0)));
  const auto net = granmod::packing::find_contacts(p);
  for (auto _ : state) {
    const auto mask = granmod::packing::remove_rattlers(net, 2);
    benchmark::DoNotOptimize(mask.rattlers);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK(BM_FindContacts)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemoveRattlers)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
