// TSE3GNC_TEST_SCALE: a factor in (0, 1] on the iteration counts of the few long Monte Carlo and soak loops
// (runs, steps, simulated duration). Unset, it is 1 and every test runs exactly as written. `make sanitize`
// (and so `make test`) sets it for the sanitizer build, where ASan + UBSan at -O1 run these loops ~10x slower
// than Release and the aim is to execute every code path under the sanitizers, not to repeat the statistics;
// `make cpp-test` (the optimised build) runs them at full scale. Statistical bounds are computed from the
// counts actually used (e.g. the chi-square interval of the run-averaged NEES), and each scaled loop keeps a
// floor that leaves its checks meaningful. A test prints "SCALED ..." when it runs below full scale.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tse3gnc_test {

inline double test_scale() {
  static const double s = [] {
    const char* e = std::getenv("TSE3GNC_TEST_SCALE");
    if (e == nullptr || *e == '\0') return 1.0;
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end == e || *end != '\0' || !(v > 0.0 && v <= 1.0)) {
      std::fprintf(stderr, "TSE3GNC_TEST_SCALE=%s: expected a number in (0, 1]\n", e);
      std::abort();
    }
    return v;
  }();
  return s;
}

/// n scaled by TSE3GNC_TEST_SCALE, never below min_n (nor above n); prints what it did when scaled.
inline long scaled(const char* what, long n, long min_n) {
  const double s = test_scale();
  if (s >= 1.0) return n;
  const long k = std::clamp(std::lround(s * static_cast<double>(n)), std::min(min_n, n), n);
  std::printf("SCALED (TSE3GNC_TEST_SCALE=%g): %s %ld of %ld\n", s, what, k, n);
  return k;
}

/// A simulated duration T [s] scaled likewise, never below min_T; exactly T at full scale.
inline double scaled_duration(const char* what, double T, double min_T) {
  const double s = test_scale();
  if (s >= 1.0) return T;
  const double d = std::clamp(s * T, std::min(min_T, T), T);
  std::printf("SCALED (TSE3GNC_TEST_SCALE=%g): %s %.6g s of %.6g s\n", s, what, d, T);
  return d;
}

}  // namespace tse3gnc_test
