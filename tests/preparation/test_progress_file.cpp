// An interrupted preparation goes on from its progress file to the packing an uninterrupted one
// prepares, bit for bit (both routes); a progress file of another preparation, or a damaged one,
// is refused with an error naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "granmod/core/error.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/packing/random_gas.hpp"
#include "granmod/preparation/prepare.hpp"
#include "granmod/preparation/progress_file.hpp"

namespace granmod::preparation {
namespace {

packing::Packing gas(std::size_t n, std::uint64_t seed) {
  packing::GasParameters g;
  g.particles = n;
  g.area_fraction = 0.5;
  g.seed = seed;
  return packing::random_gas(g);
}

std::string temp_file(const char* name) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove(path);
  return path.string();
}

/// Prepares `start` with a stop request after `stop_after` trials; returns the interrupted
/// result (the progress file stays).
PrepareResult interrupted(const packing::Packing& start, PrepareParameters p, int stop_after) {
  int trials = 0;
  p.progress = [&](const PrepareProgress&) { ++trials; };
  p.stop = [&] { return trials >= stop_after; };
  return prepare_packing(start, p);
}

void expect_same_preparation(const PrepareResult& a, const PrepareResult& b) {
  ASSERT_TRUE(a.reached) << a.message;
  ASSERT_TRUE(b.reached) << b.message;
  EXPECT_EQ(a.packing.particles.x, b.packing.particles.x);  // bitwise
  EXPECT_EQ(a.packing.particles.y, b.packing.particles.y);
  EXPECT_EQ(a.packing.particles.x_low, b.packing.particles.x_low);
  EXPECT_EQ(a.packing.particles.y_low, b.packing.particles.y_low);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.friction, b.friction);
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t k = 0; k < a.trials.size(); ++k) {
    EXPECT_EQ(a.trials[k].area_fraction, b.trials[k].area_fraction) << k;
    EXPECT_EQ(a.trials[k].steps, b.trials[k].steps) << k;
    EXPECT_EQ(a.trials[k].stage, b.trials[k].stage) << k;
  }
}

void resume_test(double target, std::size_t n, std::uint64_t seed, int stop_after,
                 const char* file) {
  const packing::Packing start = gas(n, seed);
  PrepareParameters p;
  p.target = target;
  const PrepareResult reference = prepare_packing(start, p);
  p.progress_file = temp_file(file);
  const PrepareResult stopped = interrupted(start, p, stop_after);
  ASSERT_FALSE(stopped.reached);
  EXPECT_NE(stopped.message.find("interrupted"), std::string::npos) << stopped.message;
  ASSERT_TRUE(std::filesystem::exists(p.progress_file));
  const PreparationProgress saved = read_progress_file(p.progress_file);
  // the trials done before the request (the one it cut short is done again)
  EXPECT_EQ(saved.trials.size(), static_cast<std::size_t>(stop_after));
  const PrepareResult resumed = prepare_packing(start, p);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.resumed_trials, saved.trials.size());
  expect_same_preparation(reference, resumed);
  EXPECT_FALSE(std::filesystem::exists(p.progress_file));  // removed on success
}

TEST(ProgressFile, FrictionlessPreparationResumesBitwise) {
  resume_test(4.0, 400, 3, 4, "granmod_progress_frictionless.bin");
}

TEST(ProgressFile, FrictionalPreparationResumesBitwise) {
  resume_test(3.5, 400, 7, 6, "granmod_progress_frictional.bin");
}

/// The parameters of a 300-disk preparation to 4.5, interrupted after 2 trials: `file` holds
/// its progress.
PrepareParameters interrupted_to_4_5(const packing::Packing& start, const char* file) {
  PrepareParameters p;
  p.target = 4.5;
  p.progress_file = temp_file(file);
  interrupted(start, p, 2);
  return p;
}

/// The InputError prepare_packing throws, or "no error".
std::string error_of(const packing::Packing& start, const PrepareParameters& p) {
  try {
    prepare_packing(start, p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ProgressFile, AFileOfAnotherPreparationIsRefused) {
  const packing::Packing start = gas(300, 1);
  const PrepareParameters p = interrupted_to_4_5(start, "granmod_progress_other.bin");
  ASSERT_TRUE(std::filesystem::exists(p.progress_file));
  PrepareParameters q = p;
  q.target = 4.6;
  const std::string what = error_of(start, q);
  EXPECT_NE(what.find(p.progress_file), std::string::npos) << what;
  EXPECT_NE(what.find("target 4.5 there, 4.6 here"), std::string::npos) << what;
  EXPECT_THROW(prepare_packing(gas(300, 2), p), InputError);  // another starting gas
  q = p;
  q.max_steps = 1'000'000;  // the budget is not part of the preparation: it goes on
  EXPECT_TRUE(prepare_packing(start, q).reached);
  std::filesystem::remove(p.progress_file);
}

TEST(ProgressFile, ADamagedFileIsRefused) {
  const packing::Packing start = gas(300, 1);
  const PrepareParameters p = interrupted_to_4_5(start, "granmod_progress_damaged.bin");
  std::string bytes;
  {
    std::ifstream in(p.progress_file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 1000u);
  {
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 1;
    std::ofstream(p.progress_file, std::ios::binary) << flipped;
  }
  std::string what = error_of(start, p);
  EXPECT_NE(what.find("progress file " + p.progress_file + ": checksum mismatch"),
            std::string::npos)
      << what;
  std::ofstream(p.progress_file, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  what = error_of(start, p);
  EXPECT_NE(what.find(p.progress_file), std::string::npos) << what;
  // a run checkpoint is not a progress file
  dem::write_checkpoint(p.progress_file, dem::state_from_packing(start));
  what = error_of(start, p);
  EXPECT_NE(what.find("not a granmod progress file"), std::string::npos) << what;
  std::filesystem::remove(p.progress_file);
}

TEST(ProgressFile, APreparationOutOfTrialsGoesOnWithMore) {
  const packing::Packing start = gas(300, 1);
  PrepareParameters p;
  p.target = 4.0;
  const PrepareResult reference = prepare_packing(start, p);
  ASSERT_GT(reference.trials.size(), 3u);
  p.progress_file = temp_file("granmod_progress_trials.bin");
  PrepareParameters few = p;
  few.max_trials = 2;
  const PrepareResult cut = prepare_packing(start, few);
  EXPECT_FALSE(cut.reached);
  EXPECT_TRUE(cut.resumable);
  ASSERT_TRUE(std::filesystem::exists(p.progress_file));
  expect_same_preparation(reference, prepare_packing(start, p));  // the trial limit is no input
  EXPECT_FALSE(std::filesystem::exists(p.progress_file));
}

}  // namespace
}  // namespace granmod::preparation

namespace granmod::preparation {
namespace {

/// A progress record with one state of particles and a trial.
PreparationProgress small_progress() {
  PreparationProgress g;
  g.fingerprint = "x";
  g.frictionless.s = dem::state_from_packing(gas(50, 3));
  g.frictionless.phi = 0.6;
  g.frictionless.trial = 1;
  g.trials.emplace_back();
  g.law.kn = 1.0;
  return g;
}

}  // namespace

TEST(ProgressFile, RefusesBadContentWithARightChecksum) {
  const std::string path = temp_file("granmod_test_bad_progress.bin");
  write_progress_file(path, small_progress());
  EXPECT_NO_THROW(read_progress_file(path));
  const std::function<void(PreparationProgress&)> corruptions[] = {
      [](PreparationProgress& g) { g.frictionless.trial = -1; },
      [](PreparationProgress& g) { g.frictionless.phi = std::nan(""); },
      [](PreparationProgress& g) { g.steps = -5; },
      [](PreparationProgress& g) { g.law.kn = -1.0; },
      [](PreparationProgress& g) { g.best_law.mu = INFINITY; },
      [](PreparationProgress& g) { g.trials[0].factorisations = -2; },
      [](PreparationProgress& g) { g.frictionless.s.radius[4] = -1.0; },
      [](PreparationProgress& g) { g.frictionless.s.x[4] = 1e300; },
      [](PreparationProgress& g) { g.frictional.s = dem::state_from_packing(gas(60, 4)); },
  };
  int k = 0;
  for (const auto& corrupt : corruptions) {
    PreparationProgress g = small_progress();
    corrupt(g);
    write_progress_file(path, g);
    EXPECT_THROW(read_progress_file(path), InputError) << "corruption " << k;
    ++k;
  }
  std::filesystem::remove(path);
}

}  // namespace granmod::preparation
