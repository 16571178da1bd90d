// Checkpoints whose checksum is right but whose content is not, the progress figures of a
// resumed state before any step, and the detection of an unstable integration.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "dem_test_support.hpp"
#include "granmod/core/error.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/integrator.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/dem/run.hpp"

using namespace granmod;
using namespace granmod::dem;

namespace {

/// A compressed gas with a neighbour list and forces (overlapping contacts).
State compressed_state() {
  State s = test::gas(300, 0.5, 5);
  const double f = std::sqrt(0.5 / 0.86) - 1.0;
  deform_cell(s, core::Mat2::diag(f, f), 1.0);
  return s;
}

DemParameters params(const State& s) {
  DemParameters p;
  p.law = ContactLaw{1.0, 0.5, 0.4, 0.3, 0.2, false};
  p.dt = default_time_step(s, 1.0);
  p.skin = 0.2;
  return p;
}

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

/// Writes `s` with a right checksum (CheckpointWriter writes whatever it is given).
void write_raw(const std::string& path, const State& s) {
  CheckpointWriter w;
  w.state(s);
  w.str("note");
  w.save(path, "GRANMOD-CHECKPOINT", kCheckpointVersion);
}

State stepped_state() {
  State s = compressed_state();
  const DemParameters p = params(s);
  ForceWorkspace ws;
  for (int k = 0; k < 5; ++k) verlet_step(s, p, ws);
  EXPECT_GT(s.list.size(), 100u);
  return s;
}

}  // namespace

TEST(CheckpointValidation, RefusesBadContentWithARightChecksum) {
  const State good = stepped_state();
  const std::string path = temp_path("granmod_test_bad_checkpoint.bin");
  write_raw(path, good);
  EXPECT_NO_THROW(read_checkpoint(path));
  const std::function<void(State&)> corruptions[] = {
      [](State& s) { s.list.row_start[3] = s.list.row_start[4] + 1; },  // not monotonic
      [](State& s) { s.list.row_start[5] = 1u << 30; },                 // out of range
      [](State& s) { s.list.row_start.front() = 1; },
      [](State& s) { s.list.j[0] = 0; },  // j <= i in row 0
      [](State& s) { s.list.ref_x.pop_back(); },
      [](State& s) { s.list.spring[0] = std::nan(""); },
      [](State& s) { s.fx.pop_back(); },  // a short array
      [](State& s) { s.radius[7] = -0.5; },
      [](State& s) { s.radius[7] = 4e-320; },  // subnormal
      [](State& s) { s.x[2] = 1e300; },
      [](State& s) { s.vy[2] = INFINITY; },
      [](State& s) { s.density[1] = 0.0; },
      [](State& s) { s.id[1] = s.id[0]; },
      [](State& s) { s.step = -4; },
      [](State& s) { s.list.skin = -1.0; },
      [](State& s) { s.list.ref_h = core::Mat2{}; },
      [](State& s) {
        s.list.frozen = true;  // bonded without rest overlaps
        s.list.rest.clear();
      },
      [](State& s) { s = State{}; },  // no particles
  };
  int k = 0;
  for (const auto& corrupt : corruptions) {
    State s = good;
    corrupt(s);
    write_raw(path, s);
    EXPECT_THROW(read_checkpoint(path), InputError) << "corruption " << k;
    ++k;
  }
  std::filesystem::remove(path);
}

TEST(CheckpointValidation, ADirectoryIsAnInputError) {
  try {
    read_checkpoint(std::filesystem::temp_directory_path().string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(RunChecks, ProgressOfAResumedStateBeforeAnyStep) {
  // A resumed state has its forces but the workspace has no pair forces yet (a segfault).
  const State s = stepped_state();
  const std::string path = temp_path("granmod_test_progress_checkpoint.bin");
  write_checkpoint(path, s);
  State resumed = read_checkpoint(path);
  std::filesystem::remove(path);
  const DemParameters p = params(resumed);
  ForceWorkspace empty;
  const RunProgress m = measure_progress(resumed, p, empty);
  State again = s;
  ForceWorkspace ws;
  prepare_forces(again, p, ws);
  const RunProgress want = measure_progress(again, p, ws);
  EXPECT_GT(m.gamma_all, 0.0);
  EXPECT_DOUBLE_EQ(m.gamma_all, want.gamma_all);
  EXPECT_NEAR(m.residual, want.residual, 1e-12 * (1.0 + want.residual));
  EXPECT_DOUBLE_EQ(m.pressure, want.pressure);
  // and a run of 0 steps from it
  RunControl c;
  c.target_step = resumed.step;
  EXPECT_EQ(run_dem(resumed, p, c, empty).steps, 0);
}

TEST(RunChecks, AnExplodingRunIsStopped) {
  // 5000 times the stable step: the kinetic energy explodes while every value stays finite.
  State s = compressed_state();
  DemParameters p = params(s);
  p.dt *= 5000.0;
  ForceWorkspace ws;
  RunControl c;
  c.target_step = 50;
  try {
    run_dem(s, p, c, ws);
    FAIL() << "no error";
  } catch (const ComputeError& e) {
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
  }
}

TEST(RunChecks, AStableRunIsNotStopped) {
  State s = compressed_state();
  test::randomise_velocities(s, 0.05, 0.05, 9);
  const DemParameters p = params(s);
  ForceWorkspace ws;
  RunControl c;
  c.target_step = 2000;
  EXPECT_EQ(run_dem(s, p, c, ws).steps, 2000);
}
