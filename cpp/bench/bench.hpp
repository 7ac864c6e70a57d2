// A small benchmark harness: repeats a callable until a time budget is spent, takes the median of
// several batches, and prints one parseable line per benchmark:  BENCH <name> <value> <unit>
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace tse3gnc::bench {

/// Keep a value alive so the optimiser cannot drop the computation that produced it.
template <class T>
inline void keep(T const& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

/// Median nanoseconds per call of f over `batches` batches of `iters` calls.
template <class F>
double ns_per_call(F&& f, long iters = 100000, int batches = 7) {
  using clock = std::chrono::steady_clock;
  for (long i = 0; i < iters / 10 + 1; ++i) f();  // warm-up
  std::vector<double> ns;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = clock::now();
    for (long i = 0; i < iters; ++i) f();
    const auto t1 = clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(iters));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

inline void report(const char* name, double value, const char* unit) {
  std::printf("BENCH %s %.4g %s\n", name, value, unit);
  std::fflush(stdout);
}

}  // namespace tse3gnc::bench
