#pragma once
// The thread count of a run from the CPUs other processes leave free (docs/dem.md, "Threads on
// a shared machine"): every period, the busy CPU time of the CPUs this process may run on
// (/proc/stat) less its own CPU time, over the wall time, is what the others use; the run then
// takes the free CPUs, rounded, between 1 and the cap. Results do not depend on the thread count,
// so it may change between any two steps.
#include <functional>
#include <string_view>
#include <vector>

namespace granmod::dem {

/// Cumulative CPU times, in seconds, at one instant.
struct CpuSample {
  double busy = 0.0;  // of the usable CPUs, all processes (/proc/stat, not idle or iowait)
  double own = 0.0;   // of this process (all its threads)
  double wall = 0.0;  // a monotonic clock
  int cpus = 0;       // usable CPUs; 0: no sample (no /proc/stat)
};

/// busy and cpus from the text of /proc/stat, over the "cpuN" lines with usable[N] true (all
/// of them where usable is empty); USER_HZ ticks per second.
CpuSample parse_proc_stat(std::string_view text, const std::vector<bool>& usable, double ticks);

/// /proc/stat over this process's affinity mask, with its CPU time and the clock.
CpuSample sample_cpus();

/// The thread count for `free` CPUs (not used by other processes), from `current`: rounded, a
/// quarter of a CPU more needed to go up than to stay, between 1 and cap.
int choose_threads(double free, int current, int cap);

/// While enabled, sets omp_set_num_threads from the samples of `sampler` every `period` seconds
/// (the first after 0.03 s if shorter), between 1 and the cap (omp_get_max_threads() on
/// construction), and restores the cap on destruction. Disabled where the cap is 1 or the
/// sampler gives no CPUs.
class ThreadGovernor {
 public:
  explicit ThreadGovernor(bool enabled, std::function<CpuSample()> sampler = sample_cpus,
                          double period = 0.1);
  ~ThreadGovernor();
  ThreadGovernor(const ThreadGovernor&) = delete;
  ThreadGovernor& operator=(const ThreadGovernor&) = delete;

  /// Takes a sample once the period has passed since the last; adjusts the thread count.
  void update();
  int threads() const { return threads_; }
  int cap() const { return cap_; }
  int fewest() const { return fewest_; }  // the fewest threads used so far

 private:
  bool enabled_;
  std::function<CpuSample()> sampler_;
  double period_, next_ = 0.0;  // next_: when the next sample is due (CLOCK_MONOTONIC)
  int cap_, threads_, fewest_;
  CpuSample last_;
};

}  // namespace granmod::dem
