// Microseconds per UKF predict + update on the TSE(3) model (12-dimensional state, noise and measurement),
// Bennu's degree-2 field, the Table 2 tumbling state; lgvi and rkmk4, 1 and 5 substeps per 0.1 s step.
// Prints  BENCH filter_<method>_<substeps>[_variant|_se3log] <us> us, and for the default configuration the
// cost breakdown of one step (filter_parts_*): sigma-point generation (chol(P) and the 24 offsets), one
// 12 x 12 Cholesky factorization (chol_eigen: Eigen's LLT; chol_fixed: filter/cholesky.hpp's), the
// propagation of the 24 points (retraction and RKMK4; scalar and, where the model has the hook, batched),
// their mean and covariance (24 lifts and the sums), the propagation and lifts batched together (what the
// UKF uses), the whole predict and the whole update.
// Usage: bench_filter [name-prefix [iteration-scale]]  (e.g. `bench_filter filter_rkmk4_1 0.05` under
// callgrind).
// GCC 12 with -march=native (AVX-512) reports a false maybe-uninitialized inside Eigen's 12x12 kernels.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/cholesky.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

using namespace tse3gnc;

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* g_prefix = "";
double g_scale = 1;

bool selected(const char* name) {
  return std::string(name).rfind(g_prefix, 0) == 0;
}
long iters(long n) {
  return std::max(1L, static_cast<long>(n * g_scale));
}

/// Median thread-CPU nanoseconds per call over `batches` batches (robust to time spent descheduled on a
/// loaded machine, unlike the wall clock).
template <class F>
double cpu_ns_per_call(F&& f, long n, int batches) {
  auto now = [] {
    timespec c{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c);
    return c.tv_sec * 1e9 + c.tv_nsec;
  };
  for (long i = 0; i < n / 10 + 1; ++i) f();
  std::vector<double> ns;
  for (int b = 0; b < batches; ++b) {
    const double t0 = now();
    for (long i = 0; i < n; ++i) f();
    ns.push_back((now() - t0) / static_cast<double>(n));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

template <class M, class = void>
struct has_points : std::false_type {};
template <class M>
struct has_points<M, std::void_t<decltype(std::declval<M&>().batched)>> : std::true_type {};

template <class M>
void set_batched(M& m, bool on) {
  if constexpr (has_points<M>::value) m.batched = on;
  (void)m;
  (void)on;
}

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

/// The parts of one UKF step, timed separately at the filter's state after `warm` steps.
template <class Model, class Filter>
void parts(const char* name, const Model& m0, Filter f, const std::vector<filter::Vec12<double>>& z) {
  using filter::Vec12;
  constexpr int N = 12;
  Model m = m0;
  for (int k = 0; k < 50; ++k) {
    f.predict(Vec6<double>::Zero(), 0.1);
    f.update(z[k]);
  }
  const State<double> x = f.state();
  const filter::Mat12<double> P = f.covariance();
  const double c = std::sqrt(N * 1e-6);  // sqrt(n + lambda) at alpha = 1e-3
  Vec12<double> xi[2 * N];
  State<double> xs[2 * N];
  Status st = Status::ok;
  const Vec6<double> u = Vec6<double>::Zero();
  const std::string base(name);
  auto rep = [&](const char* part, double ns) {
    bench::report((base + "_" + part).c_str(), ns / 1000, "us");
  };
  rep("gen", cpu_ns_per_call(
                 [&] {
                   Eigen::LLT<filter::Mat12<double>> llt(P);
                   const filter::Mat12<double> L = llt.matrixL();
                   for (int j = 0; j < N; ++j) {
                     xi[2 * j] = -c * L.col(j);
                     xi[2 * j + 1] = c * L.col(j);
                   }
                   bench::keep(xi[7](3));
                 },
                 iters(4000), 5));
  // One 12 x 12 Cholesky factorization (three per step: the two repairs' and P_zz's), Eigen's LLT and the
  // filters' fixed-size one (filter/cholesky.hpp).
  rep("chol_eigen", cpu_ns_per_call(
                        [&] {
                          const Eigen::LLT<filter::Mat12<double>> llt(P);
                          bench::keep(llt.matrixLLT()(7, 3));
                        },
                        iters(20000), 5));
  rep("chol_fixed", cpu_ns_per_call(
                        [&] {
                          const filter::Cholesky<double, N> llt(P);
                          bench::keep(llt.lower()(7, 3));
                        },
                        iters(20000), 5));
  rep("prop_scalar", cpu_ns_per_call(
                         [&] {
                           for (int k = 0; k < 2 * N; ++k)
                             xs[k] = m.propagate(m.retract(x, xi[k]), u, Vec12<double>::Zero(), 1.0, 0.1, st);
                           bench::keep(xs[7].r(0));
                         },
                         iters(400), 5));
  if constexpr (has_points<Model>::value) {
    set_batched(m, true);
    rep("prop_batch", cpu_ns_per_call(
                          [&] {
                            m.propagate_points(x, xi, 2 * N, u, 1.0, 0.1, xs);
                            bench::keep(xs[7].r(0));
                          },
                          iters(400), 5));
  }
  const State<double> xp0 = m.propagate(x, u, Vec12<double>::Zero(), 1.0, 0.1, st);
  if constexpr (has_points<Model>::value) {  // propagation and lifts together, as the UKF uses them
    Vec12<double> e[2 * N];
    rep("prop_lift_batch", cpu_ns_per_call(
                               [&] {
                                 m.propagate_deviations(x, xi, 2 * N, u, 1.0, 0.1, xp0, e);
                                 bench::keep(e[7](3));
                               },
                               iters(400), 5));
  }
  const State<double> xp = m.propagate(x, u, Vec12<double>::Zero(), 1.0, 0.1, st);
  rep("meancov", cpu_ns_per_call(
                     [&] {
                       Eigen::Matrix<double, N, 2 * N> E;  // as ukf.hpp: E 1 and E E^T
                       for (int k = 0; k < 2 * N; ++k) E.col(k) = m.lift(xp, xs[k]);
                       const Vec12<double> sum = E.rowwise().sum();
                       filter::Mat12<double> outer;
                       outer.noalias() = E * E.transpose();
                       bench::keep(outer(3, 4) + sum(2));
                     },
                     iters(2000), 5));
  Filter g = f;
  rep("predict", cpu_ns_per_call(
                     [&] {
                       g = f;
                       g.predict(u, 0.1);
                       bench::keep(g.covariance()(3, 3));
                     },
                     iters(400), 5));
  Filter fp = f;
  fp.predict(u, 0.1);
  rep("update", cpu_ns_per_call(
                    [&] {
                      g = fp;
                      bench::keep(g.update(z[50]).nis);
                    },
                    iters(1000), 5));
}

template <class Field>
void run(const char* name, const Field& field, dynamics::Method method, int substeps,
         filter::Measurement meas = filter::Measurement::pose, bool batched = true, bool breakdown = false) {
  if (!selected(name)) return;
  filter::Tse3Model<double, Field> m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = field;
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  m.method = method;
  m.substeps = substeps;
  m.measurement = meas;
  set_batched(m, batched);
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
  if (breakdown) parts((std::string("filter_parts") + (batched ? "" : "_scalar")).c_str(), m, f, z);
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
      iters(4000), 7);
  bench::report(name, ns / 1000, "us");
  // Thread CPU time as well: on a shared, loaded machine the wall-clock median includes time spent
  // descheduled.
  timespec c0{}, c1{};
  const int n = static_cast<int>(iters(2000));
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

int main(int argc, char** argv) {
  if (argc > 1) g_prefix = argv[1];
  if (argc > 2) g_scale = std::atof(argv[2]);
  const gravity::Degree2<double> bennu(5.2, -0.0279809, 0.0051688, 282.5);
  const gravity::Model<double> bennu_v(bennu);
  using dynamics::Method;
  run("filter_rkmk4_1", bennu, Method::rkmk4, 1, filter::Measurement::pose, true, true);  // the default
  if (has_points<filter::Tse3Model<double, gravity::Degree2<double>>>::value)  // the same, unbatched
    run("filter_rkmk4_1_scalar", bennu, Method::rkmk4, 1, filter::Measurement::pose, false, true);
  run("filter_rkmk4_5", bennu, Method::rkmk4, 5);
  run("filter_lgvi_1", bennu, Method::lgvi, 1);
  run("filter_lgvi_5", bennu, Method::lgvi, 5);
  run("filter_rkmk4_1_variant", bennu_v, Method::rkmk4, 1);  // runtime-selected field (Python's)
  run("filter_rkmk4_1_se3log", bennu, Method::rkmk4, 1, filter::Measurement::se3_log);
  return 0;
}
