// Microseconds per UKF predict + update on the TSE(3) model (12-dimensional state, noise and measurement),
// Bennu's degree-2 field, the Table 2 tumbling state; lgvi and rkmk4, 1 and 5 substeps per 0.1 s step.
// Prints  BENCH filter_<method>_<substeps>[_variant|_se3log] <us> us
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
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

using namespace tse3gnc;

namespace {

constexpr double kPi = 3.14159265358979323846;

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

template <class Field>
void run(const char* name, const Field& field, dynamics::Method method, int substeps,
         filter::Measurement meas = filter::Measurement::pose) {
  filter::Tse3Model<double, Field> m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = field;
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  m.method = method;
  m.substeps = substeps;
  m.measurement = meas;
  // Measurements along the noise-free trajectory, precomputed so that only the filter is timed.
  const int K = 2000;
  std::vector<filter::Vec12<double>> z(K);
  State<double> x = x0();
  Status s;
  for (int i = 0; i < K; ++i) {
    x = m.propagate(x, Vec6<double>::Zero(), filter::Vec12<double>::Zero(), 0.1 * i, 0.1, s);
    z[i] = filter::measure(meas, x);
  }
  filter::Ukf<filter::Tse3Model<double, Field>> f(m, x0(), diag(0.05, 20, 0.02, 0.1),
                                                  diag(1e-3, 0.1, 1e-3, 1e-2), diag(0.02, 5, 0.01, 0.05));
  const auto fresh = f;
  int i = 0;
  const double ns = bench::ns_per_call(
      [&] {
        if (i == K) {
          f = fresh;
          i = 0;
        }
        f.predict(Vec6<double>::Zero(), 0.1);
        bench::keep(f.update(z[i]).nis);
        ++i;
      },
      4000, 7);
  bench::report(name, ns / 1000, "us");
  // Thread CPU time as well: on a shared, loaded machine the wall-clock median includes time spent
  // descheduled.
  timespec c0{}, c1{};
  const int n = 2000;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  for (int k = 0; k < n; ++k) {
    if (i == K) {
      f = fresh;
      i = 0;
    }
    f.predict(Vec6<double>::Zero(), 0.1);
    bench::keep(f.update(z[i]).nis);
    ++i;
  }
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  const double cpu_us = ((c1.tv_sec - c0.tv_sec) * 1e9 + (c1.tv_nsec - c0.tv_nsec)) / 1000.0 / n;
  const std::string cpu_name = std::string(name) + "_cpu";
  bench::report(cpu_name.c_str(), cpu_us, "us");
}

}  // namespace

int main() {
  const gravity::Degree2<double> bennu(5.2, -0.0279809, 0.0051688, 282.5);
  const gravity::Model<double> bennu_v(bennu);
  using dynamics::Method;
  run("filter_rkmk4_1", bennu, Method::rkmk4, 1);  // the default configuration
  run("filter_rkmk4_5", bennu, Method::rkmk4, 5);
  run("filter_lgvi_1", bennu, Method::lgvi, 1);
  run("filter_lgvi_5", bennu, Method::lgvi, 5);
  run("filter_rkmk4_1_variant", bennu_v, Method::rkmk4, 1);  // runtime-selected field (Python's)
  run("filter_rkmk4_1_se3log", bennu, Method::rkmk4, 1, filter::Measurement::se3_log);
  return 0;
}
