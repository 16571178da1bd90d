// The thread count from the CPUs other processes leave free (issue 27).
#include <omp.h>

#include <gtest/gtest.h>

#include "granmod/dem/thread_governor.hpp"

namespace granmod::dem {
namespace {

TEST(ThreadGovernor, ParsesTheUsableCpusOfProcStat) {
  const char* text =
      "cpu  900 90 900 9000 90 9 9 9 0 0\n"
      "cpu0 100 10 100 1000 10 1 1 1 0 0\n"
      "cpu1 200 20 200 2000 20 2 2 2 0 0\n"
      "cpu2 300 30 300 3000 30 3 3 3 50 0\n"
      "intr 12345 1 2\n"
      "ctxt 999\n";
  // busy: user nice system irq softirq steal (not idle, iowait; guest is within user)
  const CpuSample all = parse_proc_stat(text, {}, 100.0);
  EXPECT_EQ(all.cpus, 3);
  EXPECT_DOUBLE_EQ(all.busy, (213.0 + 426.0 + 639.0) / 100.0);
  const CpuSample some = parse_proc_stat(text, {true, false, true}, 100.0);
  EXPECT_EQ(some.cpus, 2);
  EXPECT_DOUBLE_EQ(some.busy, (213.0 + 639.0) / 100.0);
  EXPECT_EQ(parse_proc_stat("", {}, 100.0).cpus, 0);
}

TEST(ThreadGovernor, SamplesThisMachine) {
  const CpuSample s = sample_cpus();
  EXPECT_GE(s.cpus, 1);
  EXPECT_GT(s.busy, 0.0);
  EXPECT_GT(s.own, 0.0);
  EXPECT_GT(s.wall, 0.0);
}

TEST(ThreadGovernor, TakesTheFreeCpusRounded) {
  EXPECT_EQ(choose_threads(2.0, 2, 2), 2);
  EXPECT_EQ(choose_threads(1.6, 2, 2), 2);  // a neighbour using 0.4 CPUs: stay
  EXPECT_EQ(choose_threads(1.4, 2, 2), 1);
  EXPECT_EQ(choose_threads(1.0, 2, 2), 1);
  EXPECT_EQ(choose_threads(0.0, 2, 2), 1);  // never fewer than one
  EXPECT_EQ(choose_threads(1.6, 1, 2), 1);  // up only with a quarter CPU to spare
  EXPECT_EQ(choose_threads(1.8, 1, 2), 2);
  EXPECT_EQ(choose_threads(15.0, 2, 2), 2);  // never more than the cap
  EXPECT_EQ(choose_threads(9.6, 16, 16), 10);
  EXPECT_EQ(choose_threads(12.6, 4, 16), 12);
}

/// A sampler whose other processes use `others` CPUs of 2 (one second per sample).
std::function<CpuSample()> neighbour_using(double others) {
  return [others, k = 0]() mutable {
    ++k;
    return CpuSample{others * k, 0.0, static_cast<double>(k), 2};
  };
}

TEST(ThreadGovernor, FollowsTheLoadAndRestoresTheCap) {
  omp_set_num_threads(2);
  {
    double others = 0.0;
    int k = 0;
    double busy = 0.0;
    ThreadGovernor g(
        true,
        [&] {
          ++k;
          busy += others;
          return CpuSample{busy, 0.0, static_cast<double>(k), 2};
        },
        0.0);
    g.update();
    EXPECT_EQ(g.threads(), 2);
    others = 1.0;  // a neighbour keeps one CPU busy
    g.update();
    EXPECT_EQ(g.threads(), 1);
    EXPECT_EQ(omp_get_max_threads(), 1);
    others = 0.0;
    g.update();
    EXPECT_EQ(g.threads(), 2);
    EXPECT_EQ(g.fewest(), 1);
    others = 2.0;
    g.update();
    EXPECT_EQ(omp_get_max_threads(), 1);
  }
  EXPECT_EQ(omp_get_max_threads(), 2);  // restored
  {
    ThreadGovernor g(false, neighbour_using(2.0), 0.0);  // disabled: an explicit thread count
    g.update();
    g.update();
    EXPECT_EQ(omp_get_max_threads(), 2);
    EXPECT_EQ(g.fewest(), 2);
  }
  {
    ThreadGovernor g(
        true, [] { return CpuSample{}; }, 0.0);  // no /proc/stat
    g.update();
    g.update();
    EXPECT_EQ(omp_get_max_threads(), 2);
  }
}

}  // namespace
}  // namespace granmod::dem
