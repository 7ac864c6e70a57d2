// The closed loop on optical navigation (sim/optical_closed_loop.hpp; docs/benchmarks.md, README "Optical
// navigation"): a hover 1 km above the Bennu v20 surface, the truth on the v20 polyhedron (5,000 faces) with
// a cannonball SRP, 0.5 N / 0.05 N m actuators, the filter on the degree-2 field, control on the estimate.
//   (no argument)      BENCH optical_loop_300s_<filter>_cpu: thread CPU time of one 300 s run per filter, and
//                      of the EKF's run with the degree-2 field on the truth too (the navigation's share: the
//                      polyhedron truth, its field and extended-body coupling, is most of the run)
//   --hover [runs]     HOVER lines: the hover accuracy over `runs` seeds (second half of 120 s) of the
//   optical
//                      loop (EKF, UKF) and of sim::ClosedLoop (UKF) on the same truth with the paper's
//                      full-state sensor and with bennu_realistic's, the filter's Q the same in all
//   --descent [T F a]  DESCENT lines: from the 1 km hover to a point 250 m above the surface (T s, EKF, force
//                      limit F N): landmarks seen and altimeter range against time. a > 0: translational
//                      gains for a critically damped approach whose linear demand stays below a F / m over
//                      the 750 m step (k12 = k22 = sqrt(0.99 K), kappa = 0.01 K, K = a F / (m 750 m)); a = 0:
//                      the hover's gains
//   --sunset [runs]    SUNSET line: the navigation Monte Carlo (EKF) with the Sun behind the body for 60 s
// The mesh is read from $TSE3GNC_DATA_DIR or scenarios/data next to this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <type_traits>
#include <utility>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/sim/optical_closed_loop.hpp"
#include "tse3gnc/sim/optical_monte_carlo.hpp"

using namespace tse3gnc;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMu = 4.892;  // OSIRIS-REx radio science (scenarios/bennu_polyhedron.toml)
using GField = gravity::Model<double>;

std::string data_dir() {
  if (const char* e = std::getenv("TSE3GNC_DATA_DIR")) return e;
  std::string here = __FILE__;  // .../cpp/bench/bench_optical_loop.cpp
  for (int i = 0; i < 3; ++i) here = here.substr(0, here.find_last_of('/'));
  return here + "/scenarios/data";
}

double thread_cpu_s() {
  timespec c{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c);
  return static_cast<double>(c.tv_sec) + 1e-9 * static_cast<double>(c.tv_nsec);
}

/// The state `altitude` above the surface under `dir` (B = N at t = 0), S z looking at the centre, at rest
/// in B.
State<double> hover_state(const geometry::Shape<double>& shape, const Vec3<double>& dir, double altitude,
                          double spin) {
  const Vec3<double> u = dir.normalized();
  const auto h = shape.first_hit(Vec3<double>(u * 1e4), Vec3<double>(-u), 0.0, 1e5);
  State<double> x;
  x.r = u * (1e4 - h.t + altitude);
  const Vec3<double> z = -u;
  const Vec3<double> xa = (Vec3<double>::UnitZ() - z * z.z()).normalized();
  x.R << xa, z.cross(xa), z;
  x.v = x.R.transpose() * Vec3<double>(0, 0, spin).cross(x.r);
  return x;
}

struct Case {
  geometry::Shape<double> shape = geometry::Shape<double>::from_file(data_dir() + "/bennu_v20_spc_5000f.obj");
  sensors::LandmarkMap<double> map = sensors::LandmarkMap<double>::generate(shape, 500, 4);
  sim::ClosedLoopConfig<GField> c;
  sim::OpticalConfig o;
  Vec3<double> dir = Vec3<double>(1, 0.4, 0.3);
  explicit Case(double duration = 300, double altitude = 1000) {
    c.body.mass = 60;
    c.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
    c.truth_body = c.body;
    c.field = gravity::Degree2<double>(kMu, -0.0279809, 0.0051688, 282.5);
    c.truth_field = gravity::Polyhedron<double>::from_mu(shape.mesh(), kMu);
    c.spin_rate = 2 * kPi / (4.296057 * 3600);
    const State<double> h = hover_state(shape, dir, altitude, c.spin_rate);
    c.x0 = h;
    c.duration = duration;
    c.truth_dt = 0.1;  // LGVI at the filter step: the hover's rates are far below 1/dt
    c.filter_dt = 0.1;
    guidance::Hover<double> g;
    g.point = h.r;
    g.spin_rate = c.spin_rate;
    g.attitude = h.R;
    c.guidance = g;
    c.control.gravity_compensation = true;
    c.control.feedforward = true;
    c.control.max_force = 0.5;
    c.control.max_torque = 0.05;
    c.gains.k12 = 0.05;
    c.gains.kappa = 0.0005;
    c.P0_sigma << Vec3<double>::Constant(1e-3), Vec3<double>::Constant(10), Vec3<double>::Constant(1e-5),
        Vec3<double>::Constant(1e-2);
    c.Q_sigma << Vec3<double>::Constant(1e-6), Vec3<double>::Constant(1e-4), Vec3<double>::Constant(1e-6),
        Vec3<double>::Constant(1e-5);
    c.srp = srp::Cannonball<double>(1.5, 1.3);
    const Vec3<double> u = h.r.normalized();
    c.sun_direction_N = (u + 0.58 * u.cross(Vec3<double>::UnitZ()).normalized()).normalized();
    c.sun_distance = 1.1 * srp::kAU;
    o.suite.shape = &shape;
    o.suite.map = &map;
    o.suite.truth_map = &map;
    o.suite.camera.occlusion_tol = 0.05;
    o.suite.spin_rate = c.spin_rate;
    o.suite.tracker_every = 5;
  }
};

struct Acc {
  double track = 0, pos = 0, vel = 0, nees = 0;
  long n = 0;
  int runs = 0, failed = 0;
  void print(const char* what) const {
    std::printf(
        "HOVER %-34s runs=%d failed=%d second-half RMS: hover %.3f m, position error %.3f m, velocity error "
        "%.2e m/s, NEES %.1f\n",
        what, runs, failed, std::sqrt(track / n), std::sqrt(pos / n), std::sqrt(vel / n), nees / n);
    std::fflush(stdout);
  }
};

/// Second-half accumulation of a record whose errors come from states (r in N, v in S).
void add_sample(Acc& a, double track, double nees, const State<double>& xt, const State<double>& xe) {
  a.track += track * track;
  a.nees += nees;
  a.pos += (xt.r - xe.r).squaredNorm() / 3;
  a.vel += (xt.R * xt.v - xe.R * xe.v).squaredNorm() / 3;
  ++a.n;
}

template <class Rec>
void accumulate(Acc& a, const Rec& r, int K) {  // OpticalClosedLoop's record
  for (int i = K / 2; i < K; ++i) add_sample(a, r.track_dist[i], r.nees[i], r.truth[i], r.estimate[i]);
}

/// ClosedLoop's record before issue 13's named arrays (18-wide rows: R row-major, r, omega, v); with them
/// (a `truth` member) it is accumulate's.
template <class Rec, class = void>
struct has_truth : std::false_type {};
template <class Rec>
struct has_truth<Rec, std::void_t<decltype(std::declval<const Rec&>().truth)>> : std::true_type {};

template <class Rec>
void accumulate_flat(Acc& a, const Rec& r, int K) {
  if constexpr (has_truth<Rec>::value) {
    accumulate(a, r, K);
    return;
  } else {
    auto state = [](const std::vector<double>& v, int i) {
      State<double> x;
      x.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&v[18 * i]);
      x.r = Eigen::Map<const Vec3<double>>(&v[18 * i + 9]);
      x.v = Eigen::Map<const Vec3<double>>(&v[18 * i + 15]);
      return x;
    };
    for (int i = K / 2; i < K; ++i)
      add_sample(a, r.track_dist[i], r.nees[i], state(r.true_state, i), state(r.est_state, i));
  }
}

constexpr double kHoverT = 120;

template <template <class> class F>
void optical_hover(const char* what, int runs) {
  Acc a;
  for (int k = 0; k < runs; ++k) {
    Case cs(kHoverT);
    cs.c.seed = 1000 + static_cast<std::uint64_t>(k);
    sim::OpticalClosedLoop<GField, F> loop(cs.c, cs.o);
    loop.advance(loop.steps_total());
    ++a.runs;
    if (loop.termination() != sim::Termination::completed) {
      ++a.failed;
      continue;
    }
    accumulate(a, loop.record(), loop.samples());
  }
  a.print(what);
}

/// sim::ClosedLoop with a full-state sensor of sigmas [theta rad, r m, omega rad/s, v m/s] on the same truth.
void full_state_hover(const char* what, int runs, double th, double r, double w, double v) {
  Acc a;
  for (int k = 0; k < runs; ++k) {
    Case cs(kHoverT);
    cs.c.seed = 1000 + static_cast<std::uint64_t>(k);
    cs.c.R_sigma << Vec3<double>::Constant(th), Vec3<double>::Constant(r), Vec3<double>::Constant(w),
        Vec3<double>::Constant(v);
    cs.c.surface_semi_axes = Vec3<double>(278.3, 263.3, 248.2);
    sim::ClosedLoop<GField> loop(cs.c);
    loop.advance(loop.steps_total());
    ++a.runs;
    if (loop.termination() != sim::Termination::completed) {
      ++a.failed;
      continue;
    }
    accumulate_flat(a, loop.record(), loop.samples());
  }
  a.print(what);
}

template <template <class> class F>
void time300(const char* name, bool degree2_truth = false) {
  Case cs;
  cs.c.seed = 7;
  if (degree2_truth) cs.c.truth_field = cs.c.field;
  const double c0 = thread_cpu_s();
  sim::OpticalClosedLoop<GField, F> loop(cs.c, cs.o);
  loop.advance(loop.steps_total());
  const double c1 = thread_cpu_s();
  bench::keep(loop.record().nees.back());
  if (loop.termination() != sim::Termination::completed) std::printf("# run did not complete\n");
  bench::report((std::string("optical_loop_300s_") + name + "_cpu").c_str(), c1 - c0, "s");
}

void descent(double T, double max_force, double a) {
  Case cs(T);
  cs.c.control.max_force = max_force;
  if (a > 0) {
    const double K = a * max_force / (cs.c.body.mass * 750.0);
    cs.c.gains.k12 = cs.c.gains.k22 = std::sqrt(0.99 * K);
    cs.c.gains.kappa = 0.01 * K;
  }
  const State<double> low = hover_state(cs.shape, cs.dir, 250, cs.c.spin_rate);
  auto& g = std::get<guidance::Hover<double>>(cs.c.guidance);
  g.point = low.r;
  g.attitude = low.R;
  cs.c.seed = 5;
  sim::OpticalClosedLoop<GField, filter::Ekf> loop(cs.c, cs.o);
  loop.advance(loop.steps_total());
  const auto& r = loop.record();
  std::printf(
      "DESCENT termination=%s (1 km -> 250 m above the surface, %.0f s, EKF, %.2f N, gains k12 %.3g k22 "
      "%.3g kappa %.3g)\n",
      sim::to_string(loop.termination()), T, max_force, cs.c.gains.k12, cs.c.gains.k22, cs.c.gains.kappa);
  for (int i = 1; i < loop.samples(); i += static_cast<int>(T / 20 / cs.c.filter_dt / 10) * 10) {
    const int j = i;  // an image and an altimeter epoch (every 10 steps from the first)
    const filter::Vec15<double>& sg = r.sigma[j];
    std::printf(
        "DESCENT t=%5.0f s distance to the 250 m point %.1f m, landmarks seen %.0f used %.0f, altimeter "
        "%.2f m, position error %.3f m, sigma_r %.3f m\n",
        r.t[j], r.track_dist[j], r.landmarks_seen[j], r.landmarks_used[j], r.altimeter_range[j],
        r.r_err_N[j].norm(), std::sqrt(sg.segment<3>(3).squaredNorm() / 3));
  }
  if (loop.termination() != sim::Termination::completed) return;
  Acc acc;
  accumulate(acc, r, loop.samples());
  acc.print("descent, second half (EKF)");
}

void sunset(int runs) {
  using Model = filter::GyroBiasModel<filter::Tse3Model<double, gravity::Degree2<double>>>;
  Case cs;
  filter::Tse3Model<double, gravity::Degree2<double>> base;
  base.body = cs.c.body;
  base.field = gravity::Degree2<double>(kMu, -0.0279809, 0.0051688, 282.5);
  base.spin_rate = cs.c.spin_rate;
  const Model m(base);
  sim::OpticalSuite<double> suite = cs.o.suite;
  suite.tracker_every = 5;
  sim::OpticalMcConfig<double> c;
  c.runs = runs;
  c.x0 = cs.c.x0;
  c.x0.v.setZero();
  c.sun_N = cs.c.sun_direction_N;
  filter::Vec15<double> q, p;
  q << cs.c.Q_sigma, Vec3<double>::Constant(suite.gyro.rrw * std::sqrt(c.dt));
  p << cs.c.P0_sigma, Vec3<double>::Constant(suite.gyro.initial_bias_sigma);
  c.Q = q.cwiseAbs2().asDiagonal();
  c.P0 = p.cwiseAbs2().asDiagonal();
  c.sunset_start = 90;
  c.sunset_end = 150;
  c.duration = 240;
  using F = filter::Ekf<Model>;
  const auto r = sim::optical_monte_carlo<40, F>(
      c, m, suite,
      [](const Model& mo, const filter::BiasedState<double>& x, const filter::Mat15<double>& P0,
         const filter::Mat15<double>& Q) { return F(mo, x, P0, Q, filter::Mat12<double>::Identity()); });
  auto at = [&](double t) { return r.sigma_r[static_cast<size_t>(std::lround(t / c.dt)) - 1]; };
  std::printf(
      "SUNSET EKF runs=%d dark 90-150 s: position sigma %.3f m at 90 s, %.3f m at 150 s, %.3f m at 240 s; "
      "run-avg NEES dark %.2f, after %.2f, whole run %.2f [95%% %.2f, %.2f]; lit images in the dark %ld; "
      "NIS/dof "
      "gyro %.3f tracker %.3f altimeter %.3f camera %.3f; end RMS r %.3f m v %.2e m/s theta %.2e rad b %.2e "
      "rad/s\n",
      runs, at(90), at(150), at(240), r.nees_sunset, r.nees_after, r.mean_nees, r.lo, r.hi,
      r.sunset_images_with_landmarks, r.gyro.per_dof(), r.tracker.per_dof(), r.altimeter.per_dof(),
      r.camera.per_dof(), r.rms_r, r.rms_v, r.rms_theta, r.rms_b);
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 2 ? std::atoi(argv[2]) : 100;
  if (argc > 1 && std::strcmp(argv[1], "--hover") == 0) {
    optical_hover<filter::Ekf>("optical (EKF)", runs);
    full_state_hover("full state, bennu_realistic sigmas", runs, 20 * 4.84813681109536e-6, 1.0,
                     0.005 * kPi / 180, 0.01);
    full_state_hover("full state, the paper's sigmas", runs, 28.65 * kPi / 180, 100.0, 11.5 * kPi / 180,
                     200.0);
    optical_hover<filter::Ukf>("optical (UKF)", runs);
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "--descent") == 0) {
    descent(argc > 2 ? std::atof(argv[2]) : 600, argc > 3 ? std::atof(argv[3]) : 0.5,
            argc > 4 ? std::atof(argv[4]) : 0.0);
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "--sunset") == 0) {
    sunset(runs);
    return 0;
  }
  time300<filter::Ekf>("ekf");
  time300<filter::Iekf>("iekf");
  time300<filter::Ukf>("ukf");
  time300<filter::Ekf>("ekf_degree2_truth", true);
  return 0;
}
