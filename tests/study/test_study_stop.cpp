// A stop request (SIGINT / SIGTERM in the CLI) ends the study with a clear error, and a
// preparation it interrupts is not cached (the same command continues from what was finished);
// nor is a preparation that misses its target, which ends the study with an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "granmod/core/error.hpp"
#include "granmod/study/run_study.hpp"

namespace granmod::study {
namespace {

StudyConfig tiny() {
  StudyConfig c;
  c.packing.particles = 300;
  c.packing.gamma_targets = {5.0};
  c.moduli.kt_over_kn = {0.5};
  c.moduli.dem_kt_over_kn = {};
  c.report.enabled = false;
  return c;
}

std::string run_with_stop(const std::filesystem::path& dir, int polls_before_stop) {
  StudyRun run;
  run.results_dir = dir;
  int polls = 0;
  run.stop = [&] { return ++polls > polls_before_stop; };
  try {
    run_study(tiny(), run);
  } catch (const ComputeError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyStop, BeforeTheFirstStage) {
  const auto dir = std::filesystem::temp_directory_path() / "granmod_study_stop_before";
  std::filesystem::remove_all(dir);
  const std::string msg = run_with_stop(dir, 0);
  EXPECT_NE(msg.find("study interrupted before prepare g5_s1"), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(dir / "study.json"));
  std::filesystem::remove_all(dir);
}

TEST(StudyStop, InsideAPreparationWhichIsNotCached) {
  const auto dir = std::filesystem::temp_directory_path() / "granmod_study_stop_inside";
  std::filesystem::remove_all(dir);
  const std::string msg = run_with_stop(dir, 1);  // the stage check passes, the preparation stops
  EXPECT_NE(msg.find("study interrupted while preparing g5_s1 (not cached)"), std::string::npos)
      << msg;
  EXPECT_TRUE(std::filesystem::is_empty(dir / "packings"));
  EXPECT_FALSE(std::filesystem::exists(dir / "study.json"));
  std::filesystem::remove_all(dir);
}

TEST(StudyStop, APreparationThatMissesItsTargetEndsTheStudyAndIsNotCached) {
  const auto dir = std::filesystem::temp_directory_path() / "granmod_study_missed";
  std::filesystem::remove_all(dir);
  StudyConfig c = tiny();
  c.prepare.max_steps = 20;  // far too few FIRE steps to reach Gamma_lb = 5
  StudyRun run;
  run.results_dir = dir;
  std::string msg;
  try {
    run_study(c, run);
  } catch (const ComputeError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("study: g5_s1: target Gamma_lb = 5 not reached (FIRE step budget"),
            std::string::npos)
      << msg;
  for (const auto& e : std::filesystem::directory_iterator(dir / "packings")) {
    EXPECT_NE(e.path().extension(), ".json") << e.path();  // no cache entry
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "study.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace granmod::study
