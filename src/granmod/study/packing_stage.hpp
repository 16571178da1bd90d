#pragma once
// Stage 1 of the study: the packings. Each (Gamma target, seed) is prepared by the DEM protocols
// of preparation::prepare_packing from a random gas, or read back from the cache when a packing
// with the same inputs was prepared before (the cache key hashes every input of the preparation and
// the granmod version).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "granmod/io/json_output.hpp"
#include "granmod/packing/particles.hpp"
#include "granmod/preparation/prepare.hpp"
#include "granmod/study/study_config.hpp"

namespace granmod::study {

struct PreparedPacking {
  std::string tag;  // g<Gamma>_s<seed>
  double gamma_target = 0.0;
  std::uint64_t seed = 0;
  packing::Packing packing;
  std::filesystem::path file;  // the cached packing file
  bool cache_hit = false;
  double seconds = 0.0;  // preparation time (0 on a cache hit)
  io::Json report;       // what the preparation reported (route, friction, residuals...)
};

/// The cache key of a preparation: a 64-bit FNV-1a hash of its inputs, as 16 hex digits.
std::string cache_key(const StudyConfig& config, double gamma_target, std::uint64_t seed);

/// Prepares or loads the packing. `cache_dir` must exist. `stop` (optional) is polled by the
/// preparation; a stopped preparation throws ComputeError and is not cached, nor is one that
/// missed its target (its report says reached = false and why; run_study stops there).
/// `progress` (optional) gets the preparation's progress (preparation::PrepareParameters).
PreparedPacking prepare_or_load(
    const StudyConfig& config, double gamma_target, std::uint64_t seed,
    const std::filesystem::path& cache_dir, const std::function<bool()>& stop = {},
    const std::function<void(const preparation::PrepareProgress&)>& progress = {});

}  // namespace granmod::study
