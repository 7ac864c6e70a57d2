// Microseconds per predict + update of the Lie-group EKF and the invariant EKF against the UKF on the same
// TSE(3) model (Bennu's degree-2 field, the Table 2 tumbling state, 0.1 s steps, pose measurements; rkmk4
// with 1 substep, the default). Also the predict and the update of each on their own. Prints
//   BENCH ekf_<what> <us> us,  BENCH iekf_<what> <us> us,  BENCH ukf_<what> <us> us  (what = step, predict,
//   update; _cpu: thread CPU time)
// GCC 12 with -march=native (AVX-512) reports a false maybe-uninitialized inside Eigen's 12x12 kernels.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

using namespace tse3gnc;

namespace {

constexpr double kPi = 3.14159265358979323846;
using Model = filter::Tse3Model<double, gravity::Degree2<double>>;

State<double> x0() {
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * (kPi / 180));
  x.r = Vec3<double>(1600, -1300, -1000);
  x.v = x.R.transpose() * (std::sqrt(5.2 / x.r.norm()) * Vec3<double>(0.3, 1, 0.1));
  x.omega = Vec3<double>(115, 60, 96) * (kPi / 180);
  return x;
}

filter::Mat12<double> diag(double a, double b, double c, double d) {
  filter::Vec12<double> v;
  v << a, a, a, b, b, b, c, c, c, d, d, d;
  return v.cwiseAbs2().asDiagonal();
}

double cpu_us(timespec c0, timespec c1, int n) {
  return ((c1.tv_sec - c0.tv_sec) * 1e9 + (c1.tv_nsec - c0.tv_nsec)) / 1000.0 / n;
}

template <class Filter>
void run(const std::string& name, const Model& m, const std::vector<filter::Vec12<double>>& z) {
  const int K = static_cast<int>(z.size());
  Filter f(m, x0(), diag(0.05, 20, 0.02, 0.1), diag(1e-3, 0.1, 1e-3, 1e-2), diag(0.02, 5, 0.01, 0.05));
  const Filter fresh = f;
  int i = 0;
  auto step = [&] {
    if (i == K) {
      f = fresh;
      i = 0;
    }
    f.predict(Vec6<double>::Zero(), 0.1);
    bench::keep(f.update(z[i]).nis);
    ++i;
  };
  bench::report((name + "_step").c_str(), bench::ns_per_call(step, 4000, 7) / 1000, "us");
  timespec c0{}, c1{};
  const int n = 2000;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  for (int k = 0; k < n; ++k) step();
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  bench::report((name + "_step_cpu").c_str(), cpu_us(c0, c1, n), "us");
  // The two halves: predict from a fixed estimate, update of a fixed estimate.
  Filter g = fresh;
  g.predict(Vec6<double>::Zero(), 0.1);
  const Filter after_predict = g;
  const double p = bench::ns_per_call(
      [&] {
        Filter h = fresh;
        bench::keep(h.predict(Vec6<double>::Zero(), 0.1));
        bench::keep(h.covariance()(0, 0));
      },
      4000, 7);
  bench::report((name + "_predict").c_str(), p / 1000, "us");
  const double u = bench::ns_per_call(
      [&] {
        Filter h = after_predict;
        bench::keep(h.update(z[0]).nis);
      },
      4000, 7);
  bench::report((name + "_update").c_str(), u / 1000, "us");
}

}  // namespace

int main() {
  Model m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  // Measurements along the noise-free trajectory, precomputed so that only the filter is timed.
  const int K = 2000;
  std::vector<filter::Vec12<double>> z(K);
  State<double> x = x0();
  Status s;
  for (int i = 0; i < K; ++i) {
    x = m.propagate(x, Vec6<double>::Zero(), filter::Vec12<double>::Zero(), 0.1 * i, 0.1, s);
    z[i] = filter::measure(m.measurement, x);
  }
  run<filter::Ekf<Model>>("ekf", m, z);
  run<filter::Iekf<Model>>("iekf", m, z);
  run<filter::Ukf<Model>>("ukf", m, z);
  return 0;
}
