#include "granmod/dem/thread_governor.hpp"

#include <omp.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

namespace granmod::dem {

namespace {

/// Seconds to the first sample (3 ticks of /proc/stat per CPU at USER_HZ = 100).
constexpr double kFirstPeriod = 0.03;

double clock_seconds(clockid_t id) {
  timespec t{};
  clock_gettime(id, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The CPUs of this process's affinity mask (empty: all).
std::vector<bool> usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return {};
  std::vector<bool> usable(CPU_SETSIZE);
  for (std::size_t c = 0; c < usable.size(); ++c) usable[c] = CPU_ISSET(c, &set);
  return usable;
}

}  // namespace

CpuSample parse_proc_stat(std::string_view text, const std::vector<bool>& usable, double ticks) {
  CpuSample s;
  double busy_ticks = 0.0;
  while (!text.empty()) {
    const std::size_t eol = std::min(text.find('\n'), text.size());
    std::string_view line = text.substr(0, eol);
    text.remove_prefix(std::min(eol + 1, text.size()));
    // "cpuN user nice system idle iowait irq softirq steal ..." (not the "cpu" total)
    if (line.size() < 4 || line.substr(0, 3) != "cpu" || line[3] < '0' || line[3] > '9') continue;
    std::size_t cpu = 0;
    const char* p = line.data() + 3;
    const char* end = line.data() + line.size();
    const auto r = std::from_chars(p, end, cpu);
    if (r.ec != std::errc()) continue;
    if (!usable.empty() && (cpu >= usable.size() || !usable[cpu])) continue;
    p = r.ptr;
    double fields[8] = {};
    for (double& f : fields) {
      while (p < end && *p == ' ') ++p;
      unsigned long long v = 0;
      const auto q = std::from_chars(p, end, v);
      if (q.ec != std::errc()) break;
      f = static_cast<double>(v);
      p = q.ptr;
    }
    // user nice system [idle iowait] irq softirq steal (guest time is within user)
    busy_ticks += fields[0] + fields[1] + fields[2] + fields[5] + fields[6] + fields[7];
    ++s.cpus;
  }
  s.busy = busy_ticks / ticks;
  return s;
}

CpuSample sample_cpus() {
  static const std::vector<bool> usable = usable_cpus();
  static const double ticks = [] {
    const long t = sysconf(_SC_CLK_TCK);
    return t > 0 ? static_cast<double>(t) : 100.0;
  }();
  std::ifstream f("/proc/stat");
  const std::string text{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  CpuSample s = parse_proc_stat(text, usable, ticks);
  s.own = clock_seconds(CLOCK_PROCESS_CPUTIME_ID);
  s.wall = clock_seconds(CLOCK_MONOTONIC);
  return s;
}

int choose_threads(double free, int current, int cap) {
  int want = static_cast<int>(std::floor(free + 0.5));
  if (want > current) want = std::max(current, static_cast<int>(std::floor(free + 0.25)));
  return std::clamp(want, 1, std::max(1, cap));
}

ThreadGovernor::ThreadGovernor(bool enabled, std::function<CpuSample()> sampler, double period)
    : enabled_(enabled),
      sampler_(sampler ? std::move(sampler) : sample_cpus),
      period_(period),
      cap_(omp_get_max_threads()),
      threads_(cap_),
      fewest_(cap_) {
  if (enabled_ && cap_ > 1) last_ = sampler_();
  // the first sample early: until then a run beside a busy neighbour crawls on spinning threads
  next_ = clock_seconds(CLOCK_MONOTONIC) + std::min(period_, kFirstPeriod);
  enabled_ = enabled_ && cap_ > 1 && last_.cpus > 0;
}

ThreadGovernor::~ThreadGovernor() {
  if (threads_ != cap_) omp_set_num_threads(cap_);
}

void ThreadGovernor::update() {
  if (!enabled_) return;
  const double t_now = clock_seconds(CLOCK_MONOTONIC);
  if (t_now < next_) return;  // cheap: /proc/stat is read once a period
  next_ = t_now + period_;
  const CpuSample now = sampler_();
  const double wall = now.wall - last_.wall;
  if (!(wall > 0.0)) return;
  if (now.cpus != last_.cpus) {  // a CPU went on- or offline: start again
    last_ = now;
    return;
  }
  const double others = std::max(0.0, (now.busy - last_.busy) - (now.own - last_.own)) / wall;
  last_ = now;
  const int t = choose_threads(static_cast<double>(now.cpus) - others, threads_, cap_);
  if (t == threads_) return;
  threads_ = t;
  fewest_ = std::min(fewest_, t);
  omp_set_num_threads(t);
}

}  // namespace granmod::dem
