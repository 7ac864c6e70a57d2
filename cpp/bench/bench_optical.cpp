// Optical navigation (docs/design.md, "Optical navigation"; docs/benchmarks.md): the filter core's update
// with a 40-landmark camera image for the EKF, the invariant EKF and the UKF on the gyro-bias model, the
// other sensors' updates, and a 300 s navigation run (truth propagation, the four sensors at their rates,
// the EKF; no controller) on the Bennu v20 5,000-face mesh, 1 km above the surface. Prints
//   BENCH <filter>_camera40_update <us> us (wall, median) and _cpu (thread CPU), ...
// With --sweep: the accuracy of the EKF over a Monte Carlo against the pixel noise, the landmark count and
// the altitude (SWEEP lines; docs/benchmarks.md and README "Optical navigation").
// The mesh is read from $TSE3GNC_DATA_DIR or scenarios/data next to this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/sim/optical_monte_carlo.hpp"

using namespace tse3gnc;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMax = 40;
using Model = filter::GyroBiasModel<filter::Tse3Model<double, gravity::Degree2<double>>>;
using BState = filter::BiasedState<double>;
using Mat15 = filter::Mat15<double>;

std::string data_dir() {
  if (const char* e = std::getenv("TSE3GNC_DATA_DIR")) return e;
  std::string here = __FILE__;  // .../cpp/bench/bench_optical.cpp
  for (int i = 0; i < 3; ++i) here = here.substr(0, here.find_last_of('/'));
  return here + "/scenarios/data";
}

Model bennu() {
  filter::Tse3Model<double, gravity::Degree2<double>> m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  return Model(m);
}

Mat15 diag15(double th, double r, double w, double v, double b) {
  filter::Vec15<double> d;
  d << Vec3<double>::Constant(th), Vec3<double>::Constant(r), Vec3<double>::Constant(w),
      Vec3<double>::Constant(v), Vec3<double>::Constant(b);
  return d.cwiseAbs2().asDiagonal();
}

/// The hover 1 km (altitude) above the surface under `dir`, the camera (S z) looking at the centre.
State<double> hover(const geometry::Shape<double>& shape, const Vec3<double>& dir, double altitude) {
  const Vec3<double> u = dir.normalized();
  const auto h = shape.first_hit(Vec3<double>(u * 1e4), Vec3<double>(-u), 0.0, 1e5);
  State<double> x;
  x.r = u * (1e4 - h.t + altitude);
  const Vec3<double> z = -u;
  Vec3<double> xa = (Vec3<double>::UnitZ() - z * z.z()).normalized();
  x.R << xa, z.cross(xa), z;
  return x;
}

double cpu_us(timespec c0, timespec c1, long n) {
  return ((c1.tv_sec - c0.tv_sec) * 1e9 + (c1.tv_nsec - c0.tv_nsec)) / 1000.0 / static_cast<double>(n);
}

template <class F>
double cpu_per_call(F&& f, long n) {
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  for (long i = 0; i < n; ++i) f();
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  return cpu_us(c0, c1, n);
}

struct Setup {
  geometry::Shape<double> shape = geometry::Shape<double>::from_file(data_dir() + "/bennu_v20_spc_5000f.obj");
  sensors::LandmarkMap<double> map;
  sim::OpticalSuite<double> suite;
  sim::OpticalMcConfig<double> c;
  explicit Setup(int landmarks = 500, double altitude = 1000, double sigma_px = 0.5)
      : map(sensors::LandmarkMap<double>::generate(shape, landmarks, 4)) {
    suite.shape = &shape;
    suite.map = &map;
    suite.truth_map = &map;
    suite.camera.occlusion_tol = 0.05;
    suite.camera.sigma_px = sigma_px;
    suite.spin_rate = bennu().spin_rate;
    suite.gyro_every = 1;
    suite.tracker_every = 5;
    suite.altimeter_every = 10;
    suite.camera_every = 10;
    c.x0 = hover(shape, Vec3<double>(1, 0.4, 0.3), altitude);
    const Vec3<double> u = c.x0.r.normalized();
    c.sun_N = (u + 0.58 * u.cross(Vec3<double>::UnitZ()).normalized()).normalized();
    c.Q = diag15(1e-6, 1e-4, 1e-6, 1e-5, suite.gyro.rrw * std::sqrt(c.dt));
    c.P0 = diag15(1e-3, 10, 1e-5, 1e-2, suite.gyro.initial_bias_sigma);
  }
};

template <class F>
struct Make {
  F operator()(const Model& m, const BState& x, const Mat15& P0, const Mat15& Q) const {
    return F(m, x, P0, Q, filter::Mat12<double>::Identity());
  }
};

template <class F>
void updates(const char* name, Setup& s) {
  const Model m = bennu();
  const BState x(s.c.x0, Vec3<double>(2e-6, -1e-6, 3e-6));
  const Mat15 P = diag15(1e-4, 2, 1e-6, 1e-3, 1e-6);
  const F f(m, x, P, s.c.Q, filter::Mat12<double>::Identity());
  // An image with kMax landmarks: a wider camera and a denser map than the hover's so that 40 are in view.
  sensors::Camera<double> cam = s.suite.camera;
  const Mat3<double> R_NB = Mat3<double>::Identity();
  sensors::CameraImage<double, kMax> img;
  sensors::camera_image<double, kMax>(cam, s.shape, s.map, x, R_NB, s.c.sun_N,
                                      Eigen::Matrix<double, 2, kMax>::Zero(), img);
  if (img.count < kMax) std::printf("# only %d landmarks in view (of %d)\n", img.count, kMax);
  const filter::CameraMeasurement<double, kMax> cm{&cam, &s.map, &img, R_NB};
  const auto z = cm.rows(img);
  const std::string n = name;
  auto cam_update = [&] {
    F g = f;
    bench::keep(g.update(cm, z).nis);
  };
  bench::report((n + "_camera" + std::to_string(img.count) + "_update").c_str(),
                bench::ns_per_call(cam_update, 300, 7) / 1000, "us");
  bench::report((n + "_camera" + std::to_string(img.count) + "_update_cpu").c_str(),
                cpu_per_call(cam_update, 500), "us");
  const auto ret = sensors::altimeter_predict(s.suite.altimeter, s.shape, x, R_NB);
  const auto am = filter::AltimeterMeasurement<double>::make(s.suite.altimeter, s.shape, R_NB, x, ret);
  auto alt_update = [&] {
    F g = f;
    bench::keep(g.update(am, Eigen::Matrix<double, 1, 1>(ret.range + 0.1)).nis);
  };
  bench::report((n + "_altimeter_update_cpu").c_str(), cpu_per_call(alt_update, 2000), "us");
  const filter::StarTrackerMeasurement<double> sm{&s.suite.tracker};
  const Vec3<double> zs = sm.rows(Mat3<double>(x.R * so3::exp<double>(Vec3<double>(1e-5, 0, 0))));
  auto st_update = [&] {
    F g = f;
    bench::keep(g.update(sm, zs).nis);
  };
  bench::report((n + "_star_tracker_update_cpu").c_str(), cpu_per_call(st_update, 2000), "us");
  const filter::GyroMeasurement<double> gm{&s.suite.gyro, 0.1};
  auto gyro_update = [&] {
    F g = f;
    bench::keep(g.update(gm, Vec3<double>(1e-6, 0, 0)).nis);
  };
  bench::report((n + "_gyro_update_cpu").c_str(), cpu_per_call(gyro_update, 2000), "us");
  auto predict = [&] {
    F g = f;
    bench::keep(g.predict(Vec6<double>::Zero(), 0.1));
  };
  bench::report((n + "_predict_cpu").c_str(), cpu_per_call(predict, 2000), "us");
}

void run300(Setup& s) {
  sim::OpticalMcConfig<double> c = s.c;
  c.runs = 1;
  c.duration = 300;
  const Model m = bennu();
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  const auto r =
      sim::optical_monte_carlo<kMax, filter::Ekf<Model>>(c, m, s.suite, Make<filter::Ekf<Model>>{});
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  bench::keep(r.mean_nees);
  bench::report("optical_nav_300s_ekf_cpu", cpu_us(c0, c1, 1) / 1e6, "s");
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  const auto u =
      sim::optical_monte_carlo<kMax, filter::Ukf<Model>>(c, m, s.suite, Make<filter::Ukf<Model>>{});
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  bench::keep(u.mean_nees);
  bench::report("optical_nav_300s_ukf_cpu", cpu_us(c0, c1, 1) / 1e6, "s");
}

void sweep_point(const char* what, double value, Setup& s, int runs, double duration) {
  sim::OpticalMcConfig<double> c = s.c;
  c.runs = runs;
  c.duration = duration;
  const Model m = bennu();
  const auto r =
      sim::optical_monte_carlo<kMax, filter::Ekf<Model>>(c, m, s.suite, Make<filter::Ekf<Model>>{});
  std::printf(
      "SWEEP %s=%g runs=%d T=%.0fs landmarks/image=%.1f rms_r=%.3f m (sigma %.3f) rms_v=%.2e m/s (%.2e) "
      "rms_theta=%.2e rad rms_b=%.2e rad/s (%.2e) NEES=%.2f [%.2f, %.2f] NIS/dof cam=%.3f alt=%.3f st=%.3f "
      "gyro=%.3f\n",
      what, value, runs, duration, r.mean_landmarks, r.rms_r, r.sig_r, r.rms_v, r.sig_v, r.rms_theta, r.rms_b,
      r.sig_b, r.mean_nees, r.lo, r.hi, r.camera.per_dof(), r.altimeter.per_dof(), r.tracker.per_dof(),
      r.gyro.per_dof());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--sweep") == 0) {
    const int runs = argc > 2 ? std::atoi(argv[2]) : 50;
    const double T = argc > 3 ? std::atof(argv[3]) : 120;
    for (double px : {0.25, 0.5, 1.0, 2.0}) {
      Setup s(500, 1000, px);
      sweep_point("sigma_px", px, s, runs, T);
    }
    for (int n : {50, 150, 500, 1500}) {
      Setup s(n, 1000, 0.5);
      sweep_point("landmarks", n, s, runs, T);
    }
    for (double alt : {250.0, 500.0, 1000.0, 2000.0}) {
      Setup s(500, alt, 0.5);
      sweep_point("altitude_m", alt, s, runs, T);
    }
    return 0;
  }
  Setup dense(1500, 1000, 0.5);
  updates<filter::Ekf<Model>>("optical_ekf", dense);
  updates<filter::Iekf<Model>>("optical_iekf", dense);
  updates<filter::Ukf<Model>>("optical_ukf", dense);
  Setup s;
  run300(s);
  return 0;
}
