#pragma once
/// @file
/// Clocks for the timings studies report (benchmarks use Google Benchmark instead).

#include <chrono>
#include <ctime>
#include <fstream>
#include <string>

namespace pdmls {

/// CPU time consumed by the calling thread [s].
inline double thread_cpu_seconds() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time consumed by the whole process, every thread [s].
inline double process_cpu_seconds() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Monotonic wall-clock time [s] from an arbitrary origin.
inline double wall_seconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The first `averages` (1 to 3) load averages of /proc/loadavg (over 1, 5 and 15 minutes),
/// separated by spaces, or "unknown": recorded next to timings, which other load distorts.
[[nodiscard]] inline std::string load_average(int averages = 1) {
  std::ifstream in("/proc/loadavg");
  std::string out, value;
  for (int k = 0; k < averages && in >> value; ++k) out += (k > 0 ? " " : "") + value;
  return in && !out.empty() ? out : "unknown";
}

/// Mean thread-CPU time of `work()` [s], repeated until at least `min_total` seconds have
/// been spent (at least once), so that microsecond-scale work is timed above clock resolution.
template <class Work>
double mean_cpu_seconds(Work&& work, double min_total = 0.02) {
  long runs = 0;
  const double start = thread_cpu_seconds();
  double elapsed = 0.0;
  do {
    work();
    ++runs;
    elapsed = thread_cpu_seconds() - start;
  } while (elapsed < min_total);
  return elapsed / static_cast<double>(runs);
}

}  // namespace pdmls
