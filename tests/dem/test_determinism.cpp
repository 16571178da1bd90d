// Bitwise determinism across thread counts and across checkpoint / resume.
#include <omp.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "granmod/core/error.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/fire.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/dem/run.hpp"

namespace granmod::dem {
namespace {

/// A dense frictional, sheared, servo-controlled system large enough for the threaded loops.
State dense_state() {
  State s = test::gas(4500, 0.5, 21);
  const double f = std::sqrt(0.5 / 0.84) - 1.0;
  deform_cell(s, core::Mat2::diag(f, f), 1.0);
  test::randomise_velocities(s, 1e-3, 1e-3, 3);
  return s;
}

DemParameters dense_params(const State& s) {
  DemParameters p;
  p.law = ContactLaw{1.0, 0.5, 0.4, 0.3, 0.2, false};
  p.dt = default_time_step(s, 1.0);
  p.reorder_every = 2;
  p.skin = 0.1;
  p.cell.stress_servo = true;
  p.cell.target_stress = core::Mat2{-1e-3, 0.0, 0.0, -1e-3};
  p.cell.controlled = {true, true, false};
  p.cell.rate = core::Mat2{0.0, 1e-4, 0.0, 0.0};  // simple shear on the free component
  return p;
}

void expect_identical(const State& a, const State& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(a.id == b.id);
  EXPECT_TRUE(a.x == b.x);
  EXPECT_TRUE(a.y == b.y);
  EXPECT_TRUE(a.vx == b.vx);
  EXPECT_TRUE(a.vy == b.vy);
  EXPECT_TRUE(a.omega == b.omega);
  EXPECT_TRUE(a.rotation == b.rotation);
  EXPECT_TRUE(a.fx == b.fx);
  EXPECT_TRUE(a.torque == b.torque);
  EXPECT_TRUE(a.list.spring == b.list.spring);
  EXPECT_TRUE(a.cell.h() == b.cell.h());
  EXPECT_TRUE(a.stress == b.stress);
}

TEST(Determinism, BitwiseIdenticalForOneAndTwoThreads) {
  State base = dense_state();
  const DemParameters p = dense_params(base);
  State runs[2] = {base, base};
  const int threads[2] = {1, 2};
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(threads[k]);
    ForceWorkspace ws;
    for (int step = 0; step < 60; ++step) verlet_step(runs[k], p, ws);
  }
  omp_set_num_threads(2);
  EXPECT_GT(runs[0].list.builds, 2u);  // rebuilds and reorders happened
  expect_identical(runs[0], runs[1]);
}

// A run beside busy CPUs drops to one thread (RunControl::adapt_threads) with the same result;
// with adapt_threads off (an explicit --threads) it keeps its two.
TEST(Determinism, RunBesideBusyCpusTakesOneThreadWithTheSameResult) {
  State base = dense_state();
  const DemParameters p = dense_params(base);
  omp_set_num_threads(2);
  State runs[2] = {base, base};
  int fewest[2] = {};
  for (int k = 0; k < 2; ++k) {
    ForceWorkspace ws;
    RunControl c;
    c.target_step = 40;
    c.adapt_threads = k == 0;
    c.thread_period = 0.0;
    c.cpu_sampler = [n = 0]() mutable {  // others keep both CPUs busy
      ++n;
      return CpuSample{2.0 * n, 0.0, static_cast<double>(n), 2};
    };
    const RunResult r = run_dem(runs[k], p, c, ws);
    EXPECT_EQ(r.threads, 2);
    fewest[k] = r.fewest_threads;
    EXPECT_EQ(omp_get_max_threads(), 2);  // the caller's count restored
  }
  EXPECT_EQ(fewest[0], 1);
  EXPECT_EQ(fewest[1], 2);
  expect_identical(runs[0], runs[1]);
}

TEST(Determinism, NeighbourListIsIdenticalForOneAndTwoThreads) {
  // the parallel pair search, row sorts and spring carrying of build_list
  State base = dense_state();
  build_list(base, 0.3);
  for (std::size_t k = 0; k < base.list.spring.size(); ++k) {
    base.list.spring[k] = k % 3 == 0 ? 1e-3 * static_cast<double>(k % 7 + 1) : 0.0;
  }
  deform_cell(base, core::Mat2{1e-3, 2e-3, 0.0, -1e-3}, 1.0);  // some pairs enter, some leave
  State built[2] = {base, base};
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    build_list(built[k], 0.3);
  }
  omp_set_num_threads(2);
  const VerletList &a = built[0].list, &b = built[1].list;
  ASSERT_GT(a.size(), 2 * base.size());
  EXPECT_EQ(a.row_start, b.row_start);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.shift_index, b.shift_index);
  EXPECT_EQ(a.shifts, b.shifts);
  EXPECT_EQ(a.spring, b.spring);
  EXPECT_EQ(a.col_start, b.col_start);
  EXPECT_EQ(a.col_pair, b.col_pair);
  EXPECT_EQ(a.pair_i, b.pair_i);
  // the springs of pairs still in the list are carried over
  std::size_t carried = 0;
  for (double v : a.spring) carried += v != 0.0 ? 1 : 0;
  EXPECT_GT(carried, a.size() / 4);
}

/// FIRE from the dense state on one thread and on two (at fixed cell).
std::array<State, 2> fire_on_one_and_two_threads(const DemParameters& p, std::int64_t steps) {
  const State base = dense_state();
  FireParameters f;
  f.max_steps = steps;
  std::array<State, 2> runs = {base, base};
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    ForceWorkspace ws;
    fire_minimise(runs[static_cast<std::size_t>(k)], p, f, ws);
  }
  omp_set_num_threads(2);
  return runs;
}

TEST(Determinism, FireIsIdenticalForOneAndTwoThreads) {
  DemParameters p = dense_params(dense_state());
  p.cell = CellControl{};
  const std::array<State, 2> runs = fire_on_one_and_two_threads(p, 100);
  expect_identical(runs[0], runs[1]);
}

TEST(Determinism, FrictionlessFireIsIdenticalForOneAndTwoThreads) {
  // the frictionless path: rotations skipped, packed records written by FIRE's drift pass
  DemParameters p = dense_params(dense_state());
  p.cell = CellControl{};
  p.law.kt = 0.0;
  p.law.mu = 0.0;
  const std::array<State, 2> runs = fire_on_one_and_two_threads(p, 400);
  EXPECT_GT(runs[0].list.builds, 1u);  // the list was rebuilt during the minimisation
  expect_identical(runs[0], runs[1]);
}

TEST(Determinism, CheckpointResumeIsBitwiseIdentical) {
  State base = dense_state();
  const DemParameters p = dense_params(base);
  const std::string path =
      (std::filesystem::temp_directory_path() / "granmod_test_checkpoint.bin").string();
  // uninterrupted
  State full = base;
  {
    ForceWorkspace ws;
    RunControl c;
    c.target_step = 60;
    run_dem(full, p, c, ws);
  }
  // interrupted at 50 by a stop request, checkpoint written, resumed from the file
  State part = base;
  {
    ForceWorkspace ws;
    RunControl c;
    c.target_step = 60;
    c.checkpoint_path = path;
    c.checkpoint_note = "test";
    c.stop = [&] { return part.step == 25; };
    const RunResult r = run_dem(part, p, c, ws);
    EXPECT_TRUE(r.stopped);
  }
  std::string note;
  State resumed = read_checkpoint(path, &note);
  EXPECT_EQ(note, "test");
  EXPECT_EQ(resumed.step, 25);
  {
    ForceWorkspace ws;
    RunControl c;
    c.target_step = 60;
    run_dem(resumed, p, c, ws);
  }
  expect_identical(full, resumed);
  std::filesystem::remove(path);
}

TEST(Checkpoint, RejectsCorruptedFiles) {
  State s = test::gas(50, 0.5, 1);
  const std::string path =
      (std::filesystem::temp_directory_path() / "granmod_test_checkpoint_bad.bin").string();
  write_checkpoint(path, s, "");
  {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    std::fseek(f, 100, SEEK_SET);
    std::fputc(0x5a, f);
    std::fclose(f);
  }
  EXPECT_THROW(read_checkpoint(path), InputError);
  std::filesystem::resize_file(path, 10);
  EXPECT_THROW(read_checkpoint(path), InputError);
  std::filesystem::remove(path);
  EXPECT_THROW(read_checkpoint(path), InputError);
}

}  // namespace
}  // namespace granmod::dem
