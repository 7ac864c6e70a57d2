// Shared fixture of the filter tests (test_ekf.cpp, test_iekf.cpp): the Bennu model of the paper's Table 2,
// random states, covariance sampling, scaled comparisons of Jacobians, central differences of a model's
// propagation in its own retraction coordinates, and a Monte Carlo NEES/NIS run. Header-only, one copy per
// test executable (everything is in an unnamed namespace).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "test_alloc_counter.hpp"
#include "test_scale.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/tse3_model.hpp"

namespace {

using namespace tse3gnc;
using filter::Mat12;
using filter::Measurement;
using filter::Vec12;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

using Field = gravity::Degree2<double>;
using Model = filter::Tse3Model<double, Field>;

[[maybe_unused]] Model bennu_model(Measurement meas = Measurement::pose) {
  Model m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = Field(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  m.measurement = meas;
  return m;
}

/// The paper's Table 2 initial state: the 2.8 rad/s tumble at ~2.3 km.
[[maybe_unused]] State<double> bennu_x0() {
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * kDeg);
  x.r = Vec3<double>(1600, -1300, -1000);
  const Vec3<double> vN = std::sqrt(5.2 / x.r.norm()) * Vec3<double>(0.3, 1, 0.1);
  x.v = x.R.transpose() * vN;
  x.omega = Vec3<double>(115, 60, 96) * kDeg;
  return x;
}

[[maybe_unused]] State<double> random_state(std::mt19937_64& rng, double rate, double radius) {
  std::normal_distribution<double> n01;
  auto v3 = [&] { return Vec3<double>(n01(rng), n01(rng), n01(rng)); };
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(v3().normalized() * (3.0 * std::uniform_real_distribution<>()(rng))));
  x.r = radius * v3().normalized();
  x.omega = rate * v3().normalized();
  x.v = 0.05 * v3();
  return x;
}

[[maybe_unused]] Mat12<double> diag_var(double s_th, double s_r, double s_w, double s_v) {
  Vec12<double> d;
  d << Vec3<double>::Constant(s_th), Vec3<double>::Constant(s_r), Vec3<double>::Constant(s_w),
      Vec3<double>::Constant(s_v);
  return d.cwiseAbs2().asDiagonal();
}

[[maybe_unused]] Vec12<double> sample(std::mt19937_64& rng, const Mat12<double>& C) {
  std::normal_distribution<double> n01;
  Vec12<double> e;
  for (int i = 0; i < 12; ++i) e(i) = n01(rng);
  return Eigen::LLT<Mat12<double>>(C).matrixL() * e;
}

/// max over 3x3 blocks of |A - B|_block / max(|B|_block, floor): every block on its own scale, so a small
/// block (the gravity torque's dependence on position) is checked as strictly as the identity.
template <int R, int C>
double block_rel(const Eigen::Matrix<double, R, C>& A, const Eigen::Matrix<double, R, C>& B, double floor) {
  double worst = 0;
  for (int i = 0; i < R; i += 3)
    for (int j = 0; j < C; j += 3) {
      const double ref = std::max(B.template block<3, 3>(i, j).cwiseAbs().maxCoeff(), floor);
      const double err = (A.template block<3, 3>(i, j) - B.template block<3, 3>(i, j)).cwiseAbs().maxCoeff();
      worst = std::max(worst, err / ref);
    }
  return worst;
}

/// max |D^-1 (A - B) D| / max |D^-1 B D|: the relative difference of the Jacobians in coordinates scaled by
/// typical errors D (so that no block is dwarfed by units). Blocks near zero sit below the differences'
/// resolution here; the small physical terms are checked on their own by the wrench-Jacobian test.
const Vec12<double> kScale = (Vec12<double>() << Vec3<double>::Constant(0.05), Vec3<double>::Constant(20),
                              Vec3<double>::Constant(0.02), Vec3<double>::Constant(0.1))
                                 .finished();
[[maybe_unused]] double scaled_rel(const Mat12<double>& A, const Mat12<double>& B) {
  const Mat12<double> Di = kScale.cwiseInverse().asDiagonal(), D = kScale.asDiagonal();
  return (Di * (A - B) * D).cwiseAbs().maxCoeff() / (Di * B * D).cwiseAbs().maxCoeff();
}

/// Normalized difference max |D^-1 (A - B) D^-1| with D = sqrt(diag(B)).
[[maybe_unused]] double normalized_diff(const Mat12<double>& A, const Mat12<double>& B) {
  const Vec12<double> d = B.diagonal().cwiseSqrt().cwiseInverse();
  return (d.asDiagonal() * (A - B) * d.asDiagonal()).cwiseAbs().maxCoeff();
}

/// Central differences of the model's noise-free propagation in retraction coordinates, with steps eps_i
/// per coordinate: F_fd(:, i) = [phi^-1(x+, f(phi(x, +eps e_i))) - phi^-1(x+, f(phi(x, -eps e_i)))] / 2 eps.
template <class M>
Mat12<double> fd_transition(const M& m, const State<double>& x, const Vec6<double>& u, double t, double dt,
                            const Vec12<double>& eps) {
  Status s;
  const State<double> xp = m.propagate(x, u, Vec12<double>::Zero(), t, dt, s);
  Mat12<double> F;
  for (int i = 0; i < 12; ++i) {
    const Vec12<double> d = eps(i) * Vec12<double>::Unit(i);
    const State<double> a = m.propagate(m.retract(x, d), u, Vec12<double>::Zero(), t, dt, s);
    const State<double> b = m.propagate(m.retract(x, Vec12<double>(-d)), u, Vec12<double>::Zero(), t, dt, s);
    F.col(i) = (m.lift(xp, a) - m.lift(xp, b)) / (2 * eps(i));
  }
  return F;
}

// Coordinate steps: 1e-5 rad, 1e-2 m at ~km, 1e-6 rad/s, 1e-5 m/s (truncation ~eps^2 |f''|, round-off
// ~1e-16 |x| / eps; both ~1e-9 relative here).
const Vec12<double> kEps = (Vec12<double>() << Vec3<double>::Constant(1e-5), Vec3<double>::Constant(1e-2),
                            Vec3<double>::Constant(1e-6), Vec3<double>::Constant(1e-5))
                               .finished();

struct Mc {
  double mean_nees = 0, mean_nis = 0, lo = 0, hi = 0, frac_inside = 0;
  long not_ok = 0;
};

/// Truth: the model's dynamics with 4 RK4 substeps per filter step plus process noise ~ N(0, Q) on the right
/// (the filter's noise model); the 2.8 rad/s tumble; 10 Hz pose measurements with noise ~ N(0, R). The NEES
/// is taken in each filter's own error coordinates (its model's lift), which its P describes.
template <class Filter>
Mc run_mc(int runs, double duration, const Mat12<double>& P0, const Mat12<double>& Qn,
          const Mat12<double>& Rn, std::uint64_t seed) {
  const double dt = 0.1;
  const int steps = static_cast<int>(std::lround(duration / dt));
  Model truth = bennu_model();
  truth.substeps = 4;
  std::mt19937_64 rng(seed);
  std::vector<double> nees_sum(steps, 0.0);
  double nis_sum = 0;
  long nis_n = 0;
  Mc out;
  for (int k = 0; k < runs; ++k) {
    Filter f(bennu_model(), bennu_x0(), P0, Qn, Rn);
    State<double> xt = f.model().retract(bennu_x0(), sample(rng, P0));
    for (int i = 0; i < steps; ++i) {
      Status s;
      xt = truth.propagate(xt, Vec6<double>::Zero(), sample(rng, Qn), f.time(), dt, s);
      if (f.predict(Vec6<double>::Zero(), dt) != Status::ok) ++out.not_ok;
      const auto r = f.update(filter::measure_noisy(Measurement::pose, xt, sample(rng, Rn)));
      if (r.status != Status::ok) ++out.not_ok;
      nis_sum += r.nis;
      ++nis_n;
      nees_sum[i] += filter::nees(f.model(), xt, f.state(), f.covariance());
    }
  }
  filter::chi2_interval(12, runs, 0.95, out.lo, out.hi);
  long inside = 0;
  for (int i = 0; i < steps; ++i) {
    const double a = nees_sum[i] / runs;
    out.mean_nees += a / steps;
    inside += (a >= out.lo && a <= out.hi) ? 1 : 0;
  }
  out.frac_inside = static_cast<double>(inside) / steps;
  out.mean_nis = nis_sum / nis_n;
  return out;
}

/// Heap allocations made by n predict + update steps of a filter (0 is the contract).
template <class Filter>
long allocations_over_steps(Filter& f, const Vec12<double>& z, int n = 10) {
  const long before = tse3gnc_test::allocations();
  for (int i = 0; i < n; ++i) {
    f.predict(Vec6<double>::Zero(), 0.1);
    f.update(z);
  }
  return tse3gnc_test::allocations() - before;
}

/// The gentle-noise Monte Carlo check shared by the filters (per 0.1 s step): process [1e-3 rad, 0.1 m,
/// 1e-3 rad/s, 1e-2 m/s], measurement [0.02 rad, 5 m, 0.01 rad/s, 0.05 m/s], initial [0.05 rad, 20 m,
/// 0.02 rad/s, 0.1 m/s]; 100 runs of 30 s (at TSE3GNC_TEST_SCALE < 1, fewer runs, at least 20: the
/// intervals are those of the runs made). Time-averaged NEES and NIS inside their 95 % intervals, most
/// steps inside, and every step ok.
template <class Filter>
void expect_consistent_gentle(const char* name) {
  const Mat12<double> Qn = diag_var(1e-3, 0.1, 1e-3, 1e-2), Rn = diag_var(0.02, 5, 0.01, 0.05),
                      P0 = diag_var(0.05, 20, 0.02, 0.1);
  const int runs = static_cast<int>(tse3gnc_test::scaled("gentle Monte Carlo runs", 100, 20));
  const Mc r = run_mc<Filter>(runs, 30, P0, Qn, Rn, 21);
  std::printf("%s MC (%d runs, 30 s): time-avg NEES %.3f, NIS %.3f, [95%% %.3f, %.3f], steps inside %.1f%%\n",
              name, runs, r.mean_nees, r.mean_nis, r.lo, r.hi, 100 * r.frac_inside);
  EXPECT_GT(r.mean_nees, r.lo);
  EXPECT_LT(r.mean_nees, r.hi);
  EXPECT_GT(r.mean_nis, r.lo);
  EXPECT_LT(r.mean_nis, r.hi);
  EXPECT_GT(r.frac_inside, 0.8);
  EXPECT_EQ(r.not_ok, 0);
}

}  // namespace
