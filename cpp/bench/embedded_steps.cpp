// Embedded resources (issue 17, docs/embedded.md; `make bench-embedded`): each step function behind a
// non-inlined wrapper, so that -fstack-usage reports its frame (everything inlined into it; calls left out
// of line, e.g. libm, are not included), and the distribution of step times over 1e5 steps (median, p99,
// p99.9, max) of the filter step (UKF predict + update) and the controller, in double and in float, on the
// Bennu hover state. Prints "STEP <name> <scalar> median_ns p99_ns p999_ns max_ns" lines.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "../../tests/cpp/bennu_fixture.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/lgvi.hpp"
#include "tse3gnc/sim/flight_loop.hpp"

namespace {

using namespace tse3gnc;
template <class S>
using FieldT = sim::Domain<gravity::Degree2<S>>;
template <class S>
using ModelT = filter::Tse3Model<S, FieldT<S>>;
template <class S>
using UkfT = filter::Ukf<ModelT<S>>;
using Loop = sim::ClosedLoop<gravity::Degree2<double>>;

}  // namespace

// The wrappers (extern, noinline: their -fstack-usage lines are the figures).
#define STEP_FN extern "C" __attribute__((noinline))
STEP_FN int step_ukf_predict_d(UkfT<double>& f, const Vec6<double>& u) {
  return static_cast<int>(f.predict(u, 0.1));
}
STEP_FN int step_ukf_update_d(UkfT<double>& f, const filter::Vec12<double>& z) {
  return static_cast<int>(f.update(z).status);
}
STEP_FN int step_ukf_predict_f(UkfT<float>& f, const Vec6<float>& u) {
  return static_cast<int>(f.predict(u, 0.1f));
}
STEP_FN int step_ukf_update_f(UkfT<float>& f, const filter::Vec12<float>& z) {
  return static_cast<int>(f.update(z).status);
}
STEP_FN void step_controller_d(const control::TrackingController<double>& c, const State<double>& x,
                               const Reference<double>& r, Vec6<double>& u) {
  u = c.wrench(x, r);
}
STEP_FN void step_controller_f(const control::TrackingController<float>& c, const State<float>& x,
                               const Reference<float>& r, Vec6<float>& u) {
  u = c.wrench(x, r);
}
STEP_FN int step_truth_lgvi_d(const RigidBody<double>& b, const FieldT<double>& f, const Vec6<double>& u,
                              State<double>& x) {
  return static_cast<int>(dynamics::lgvi_step<double>(b, f, 2e-4, 0.0, u, 0.01, x));
}
STEP_FN int step_truth_lgvi_f(const RigidBody<float>& b, const FieldT<float>& f, const Vec6<float>& u,
                              State<float>& x) {
  return static_cast<int>(dynamics::lgvi_step<float>(b, f, 2e-4f, 0.f, u, 0.01f, x));
}
STEP_FN int step_closed_loop_advance(Loop& l) {
  return l.advance(1);
}
STEP_FN void step_flight_loop_d(sim::FlightLoop<double, gravity::Degree2<double>>& fl,
                                const filter::Vec12<double>& z, Vec6<double>& u) {
  u = fl.step(z, true).wrench;
}

namespace {

template <class F>
void distribution(const char* name, const char* scalar, long n, F&& f) {
  using clock = std::chrono::steady_clock;
  std::vector<double> ns(static_cast<size_t>(n));
  for (long i = 0; i < n / 100; ++i) f();  // warm-up
  for (long i = 0; i < n; ++i) {
    const auto t0 = clock::now();
    f();
    ns[static_cast<size_t>(i)] = std::chrono::duration<double, std::nano>(clock::now() - t0).count();
  }
  std::sort(ns.begin(), ns.end());
  auto q = [&](double p) {
    return ns[std::min(ns.size() - 1, static_cast<size_t>(p * static_cast<double>(n)))];
  };
  std::printf("STEP %-12s %-6s median %9.0f p99 %9.0f p99.9 %9.0f max %9.0f ns\n", name, scalar, q(0.5),
              q(0.99), q(0.999), ns.back());
}

template <class S>
void run(const char* scalar, long n) {
  const auto c = tse3gnc_test::bennu_hover(10.0, gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5));
  ModelT<S> m;
  m.body.mass = S(c.body.mass);
  m.body.J = c.body.J.cast<S>();
  m.field = FieldT<S>(gravity::Degree2<S>(S(5.2), S(-0.0279809), S(0.0051688), S(282.5)), true);
  m.spin_rate = S(c.spin_rate);
  State<S> x;
  x.R = c.x0.R.cast<S>();
  x.r = Vec3<S>(S(1500), S(-1000), S(500));
  x.omega = Vec3<S>(S(0.01), S(-0.02), S(0.005));
  auto dsq = [](const filter::Vec12<double>& s) {
    return filter::Mat12<S>(s.cwiseAbs2().cast<S>().asDiagonal());
  };
  UkfT<S> ukf(m, x, dsq(c.P0_sigma), dsq(c.Q_sigma), dsq(c.R_sigma));
  const filter::Vec12<S> z = filter::measure<S>(m.measurement, x);
  const Vec6<S> u0 = Vec6<S>::Zero();
  // One filter step = predict + update (the UKF is re-seeded each time so the state stays near the hover).
  distribution("filter_step", scalar, n, [&] {
    ukf.reset(x, dsq(c.P0_sigma), S(0));
    if constexpr (std::is_same_v<S, double>) {
      step_ukf_predict_d(ukf, u0);
      step_ukf_update_d(ukf, z);
    } else {
      step_ukf_predict_f(ukf, u0);
      step_ukf_update_f(ukf, z);
    }
  });
  control::TrackingController<S> ctl(m.body, control::TrackingGains<S>{});
  Reference<S> ref;
  ref.r = Vec3<S>(S(1490), S(-1010), S(505));
  Vec6<S> u;
  distribution("controller", scalar, n, [&] {
    if constexpr (std::is_same_v<S, double>)
      step_controller_d(ctl, x, ref, u);
    else
      step_controller_f(ctl, x, ref, u);
    asm volatile("" : : "r,m"(u) : "memory");
  });
  State<S> xt = x;
  distribution("truth_lgvi", scalar, n / 10, [&] {
    xt = x;
    if constexpr (std::is_same_v<S, double>)
      step_truth_lgvi_d(m.body, m.field, u0, xt);
    else
      step_truth_lgvi_f(m.body, m.field, u0, xt);
  });
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 100000;
  run<double>("double", n);
  run<float>("float", n);
  // The closed loop's advance (10 truth steps + one filter/guidance/control sample) and the C interface's
  // flight step, referenced so that their wrappers (and stack figures) exist.
  Loop l(tse3gnc_test::bennu_hover(20.0, gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5)));
  l.advance(1);
  distribution("loop_advance", "double", std::min<long>(n / 100, l.steps_total() - 2),
               [&] { step_closed_loop_advance(l); });
  std::printf("LOAD %s\n", [] {
    static char buf[128] = "?";
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
      if (!std::fgets(buf, sizeof buf, f)) buf[0] = 0;
      std::fclose(f);
    }
    return buf;
  }());
  (void)&step_flight_loop_d;
  return 0;
}
