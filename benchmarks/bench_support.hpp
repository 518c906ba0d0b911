#pragma once
// Small measuring helpers shared by the benchmarks: the CPU clock, medians, peak RSS and the
// machine's load (benchmarks report it, since other jobs on a shared machine skew wall times).
// Wall times: qaview::Stopwatch (qaview/core/stopwatch.hpp).
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "qaview/core/stopwatch.hpp"

namespace qaview::bench {

/// Process CPU seconds (all threads).
inline double cpu_now() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

/// Median (mean of the middle two for an even count); 0 for no values.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Peak resident set size of this process, MiB.
inline double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

/// One-minute load average, or -1 when unknown.
inline double load_average() {
  double l[3] = {0, 0, 0};
  return getloadavg(l, 3) > 0 ? l[0] : -1;
}

}  // namespace qaview::bench
