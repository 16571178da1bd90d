// A stop request (SIGINT / SIGTERM in the CLI) ends the study with a clear error, and a
// preparation it interrupts is not cached but keeps its progress file, from which the same
// command goes on to the packing an uninterrupted study prepares; a preparation that misses its
// target is not cached either, and ends the study with an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "granmod/core/error.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/preparation/progress_file.hpp"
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

// A stop inside the DEM validation ends the study with the same error (not a failed-validation
// warning), before any result file is written.
TEST(StudyStop, InsideTheDemValidation) {
  const auto dir = std::filesystem::temp_directory_path() / "granmod_study_stop_dem";
  std::filesystem::remove_all(dir);
  StudyConfig c = tiny();
  c.moduli.dem_kt_over_kn = {0.5};
  StudyRun run;
  run.results_dir = dir;
  bool in_moduli = false;
  int polls = 0;
  run.progress = [&](const StudyProgress& p) { in_moduli = p.stage.rfind("moduli ", 0) == 0; };
  run.stop = [&] { return in_moduli && ++polls > 2; };  // two DEM checks, then stop
  std::string msg;
  try {
    run_study(c, run);
  } catch (const ComputeError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("study interrupted in the DEM validation of g5_s1 at kt/kn = 0.5"),
            std::string::npos)
      << msg;
  EXPECT_EQ(polls, 3);
  EXPECT_FALSE(std::filesystem::exists(dir / "study.json"));
  std::filesystem::remove_all(dir);
}

/// The one file of `dir` with the extension `ext`.
std::filesystem::path only_file(const std::filesystem::path& dir, const std::string& ext) {
  std::filesystem::path found;
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ext) {
      found = e.path();
      ++count;
    }
  }
  EXPECT_EQ(count, 1) << dir << " " << ext;
  return found;
}

TEST(StudyStop, InsideAPreparationWhichGoesOnFromItsProgressFile) {
  const auto dir = std::filesystem::temp_directory_path() / "granmod_study_stop_inside";
  const auto fresh = std::filesystem::temp_directory_path() / "granmod_study_stop_fresh";
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(fresh);
  // the stage check passes; the preparation stops once its progress file holds two trials
  std::string msg;
  {
    StudyRun run;
    run.results_dir = dir;
    run.stop = [&] {
      std::error_code ec;
      for (const auto& e : std::filesystem::directory_iterator(dir / "packings", ec)) {
        if (e.path().extension() == ".progress" &&
            preparation::read_progress_file(e.path().string()).trials.size() >= 2) {
          return true;
        }
      }
      return false;
    };
    try {
      run_study(tiny(), run);
    } catch (const ComputeError& e) {
      msg = e.what();
    }
  }
  EXPECT_NE(msg.find("study interrupted while preparing g5_s1"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".progress"), std::string::npos) << msg;
  const auto progress = only_file(dir / "packings", ".progress");
  EXPECT_GE(preparation::read_progress_file(progress.string()).trials.size(), 2u);
  for (const auto& e : std::filesystem::directory_iterator(dir / "packings")) {
    EXPECT_NE(e.path().extension(), ".json") << e.path();  // not cached
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "study.json"));

  StudyRun again;  // the same study, not stopped: it goes on from the progress file
  again.results_dir = dir;
  run_study(tiny(), again);
  EXPECT_FALSE(std::filesystem::exists(progress));  // removed once the target is reached
  StudyRun uninterrupted;
  uninterrupted.results_dir = fresh;
  run_study(tiny(), uninterrupted);
  const auto a = io::read_packing_file(only_file(dir / "packings", ".gmp")).packing.particles;
  const auto b = io::read_packing_file(only_file(fresh / "packings", ".gmp")).packing.particles;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.x, b.x);  // bitwise
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.x_low, b.x_low);
  EXPECT_EQ(a.y_low, b.y_low);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(fresh);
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
