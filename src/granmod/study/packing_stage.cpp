#include "granmod/study/packing_stage.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/core/hash.hpp"
#include "granmod/io/atomic_file.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/io/prepare_json.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/preparation/prepare.hpp"
#include "granmod/version.hpp"

namespace granmod::study {

std::string cache_key(const StudyConfig& c, double gamma_target, std::uint64_t seed) {
  const std::string inputs = fmt::format(
      "granmod {} prepare|N={}|cv={:.17g}|gas={:.17g}|gamma={:.17g}|seed={}|tol={:.17g}|"
      "mu={:.17g}|kt={:.17g}|ftol={:.17g}|steps={}",
      granmod::version, c.packing.particles, c.packing.radius_cv, c.packing.gas_area_fraction,
      gamma_target, seed, c.prepare.tolerance, c.prepare.friction, c.prepare.kt_over_kn,
      c.prepare.force_tolerance, c.prepare.max_steps);
  return fmt::format("{:016x}", core::fnv1a64(inputs));
}

PreparedPacking prepare_or_load(
    const StudyConfig& config, double gamma_target, std::uint64_t seed,
    const std::filesystem::path& cache_dir, const std::function<bool()>& stop,
    const std::function<void(const preparation::PrepareProgress&)>& progress) {
  PreparedPacking out;
  out.tag = fmt::format("g{}_s{}", gamma_target, seed);
  out.gamma_target = gamma_target;
  out.seed = seed;
  const std::string key = cache_key(config, gamma_target, seed);
  out.file = cache_dir / fmt::format("{}-{}.gmp", out.tag, key);
  const std::filesystem::path report_file = cache_dir / fmt::format("{}-{}.json", out.tag, key);
  if (std::filesystem::exists(out.file) && std::filesystem::exists(report_file)) {
    out.packing = io::read_packing_file(out.file).packing;
    std::ifstream in(report_file);
    out.report = io::Json::parse(in, nullptr, false);
    if (out.report.is_discarded()) {
      throw InputError(fmt::format("{}: corrupt cache entry (delete it)", report_file.string()));
    }
    out.cache_hit = true;
    return out;
  }
  const auto t0 = std::chrono::steady_clock::now();
  packing::GasParameters gas;
  gas.particles = config.packing.particles;
  gas.radii.radius_cv = config.packing.radius_cv;
  gas.area_fraction = config.packing.gas_area_fraction;
  gas.seed = seed;
  preparation::PrepareParameters params;
  params.target = gamma_target;
  params.tolerance = config.prepare.tolerance;
  params.friction = config.prepare.friction;
  params.kt_over_kn = config.prepare.kt_over_kn;
  params.force_tolerance = config.prepare.force_tolerance;
  params.max_steps = config.prepare.max_steps;
  // An interrupted preparation goes on from its last trial (bitwise the same packing).
  const std::filesystem::path progress_file =
      cache_dir / fmt::format("{}-{}.progress", out.tag, key);
  params.progress_file = progress_file.string();
  params.keep_progress_file = true;  // removed below, once the packing is stored
  params.stop = stop;
  params.progress = progress;
  const preparation::PrepareResult r =
      preparation::prepare_packing(packing::random_gas(gas), params);
  if (!r.reached && stop && stop()) {
    throw ComputeError(fmt::format(
        "study interrupted while preparing {}; the packings prepared before it are cached in {} "
        "and its progress in {}: the same command continues from them",
        out.tag, cache_dir.string(), progress_file.string()));
  }
  out.packing = r.packing;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.report = io::prepare_report_json(r, gamma_target);
  out.report["prepare_seconds"] = out.seconds;
  io::PackingData data;
  data.packing = out.packing;
  io::write_packing_file(out.file, data, io::PackingFormat::native,
                         fmt::format("granmod study packing {} (cache key {})", out.tag, key));
  // A preparation that missed its target is kept for the tables but not entered in the cache
  // (no report file): the next run prepares it again.
  if (r.reached) {
    io::write_atomically(report_file, [&](std::ostream& os) { os << out.report.dump(1); });
  }
  std::error_code ec;  // stored (or missed for good): nothing to go on from
  std::filesystem::remove(progress_file, ec);
  return out;
}

}  // namespace granmod::study
