#pragma once
// CPU-time clocks (POSIX clock_gettime), in seconds: what a timing that must not count the time
// the thread or process was preempted reads (ablate's runs, analyze's cost, the benchmarks).

#include <time.h>

namespace racsim {

/// This thread's CPU time (CLOCK_THREAD_CPUTIME_ID), s.
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The whole process's CPU time, every thread's (CLOCK_PROCESS_CPUTIME_ID), s.
inline double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace racsim
