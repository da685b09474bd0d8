#pragma once
// CPU time of this process (user + system) [s], for the benchmarks: on a shared machine the
// wall time measures the neighbours too.
#include <sys/resource.h>

inline double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
