// Accuracy of the SO(3)/SE(3) layer against an extended-precision reference (docs/design.md section 3).
//
// The reference is independent of the code under test: generic Eigen arithmetic in long double (64-bit
// mantissa, eps 5.4e-20) on the power series of the matrix exponential (with scaling and squaring), the
// series J_l = sum_n ad^n/(n+1)!, and LU inverses. Nothing from series.hpp is used for the reference.
//
// Relative error: ||A - A_ref|| / ||A_ref|| (Frobenius), per block where blocks have different scales
// (rotation and translation of a pose, Theta and rho of a tangent vector, the Q block of the SE(3)
// Jacobian). Every reference starts from the same double input as the function under test, so input
// rounding does not count; for the logs the input is the double matrix exp(xi) and the reference is xi
// itself, so the error includes the propagation of that matrix's rounding (which is what a user sees).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "test_random.hpp"
#include "tse3gnc/lie/se3.hpp"

namespace {

using ld = long double;
using namespace tse3gnc;
template <int N>
using MatL = Eigen::Matrix<ld, N, N>;

template <int N>
MatL<N> expm_ld(const MatL<N>& A) {
  // Scaling and squaring: ||A / 2^s|| <= 1/4, then 30 Taylor terms (truncation < 1e-40).
  const ld nrm = A.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  while (std::ldexp(1.0L, s) * 0.25L < nrm) ++s;
  const MatL<N> B = A / std::ldexp(1.0L, s);
  MatL<N> term = MatL<N>::Identity(), sum = MatL<N>::Identity();
  for (int n = 1; n <= 30; ++n) {
    term = term * B / static_cast<ld>(n);
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

MatL<4> hat4_ld(const Vec6<double>& xi) {
  MatL<4> X = MatL<4>::Zero();
  X(0, 1) = -static_cast<ld>(xi(2));
  X(0, 2) = xi(1);
  X(1, 0) = xi(2);
  X(1, 2) = -static_cast<ld>(xi(0));
  X(2, 0) = -static_cast<ld>(xi(1));
  X(2, 1) = xi(0);
  for (int i = 0; i < 3; ++i) X(i, 3) = xi(3 + i);
  return X;
}

MatL<3> hat3_ld(ld x, ld y, ld z) {
  MatL<3> K;
  K << 0, -z, y, z, 0, -x, -y, x, 0;
  return K;
}

MatL<6> ad_ld(const Vec6<double>& xi) {
  MatL<6> A = MatL<6>::Zero();
  const MatL<3> W = hat3_ld(xi(0), xi(1), xi(2));
  A.topLeftCorner<3, 3>() = W;
  A.bottomRightCorner<3, 3>() = W;
  A.bottomLeftCorner<3, 3>() = hat3_ld(xi(3), xi(4), xi(5));
  return A;
}

/// J_l = sum_n A^n/(n+1)!, summed until the terms are negligible (|theta| <= pi here: 60 terms).
template <int N>
MatL<N> jac_series_ld(const MatL<N>& A) {
  MatL<N> term = MatL<N>::Identity(), sum = MatL<N>::Identity();
  for (int n = 1; n <= 60; ++n) {
    term = term * A / static_cast<ld>(n + 1);
    sum += term;
  }
  return sum;
}

template <class DA, class DB>
double rel(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& ref) {
  const auto r = ref.template cast<ld>().eval();
  const ld den = r.norm();
  const ld num = (a.template cast<ld>() - r).norm();
  return static_cast<double>(den > 0 ? num / den : num);
}

// Angles: log-spaced from 1e-12 to pi - 1e-9, both sides of every switch point, and pi - 1e-9 itself.
std::vector<double> test_angles() {
  std::vector<double> t;
  const int n = 600;
  const double lo = std::log(1e-12), hi = std::log(M_PI - 1e-9);
  for (int i = 0; i <= n; ++i) t.push_back(std::exp(lo + (hi - lo) * i / n));
  // Switch points of conventions.hpp tol:: (in angle; log_series is on n = sin(t/2): t = 2 asin(1e-8)).
  const double sw[] = {tol::exp_series, tol::jac_series, tol::jacinv_series, 2 * std::asin(tol::log_series)};
  for (double s : sw) {
    double a = s, b = s;
    for (int k = 0; k < 4; ++k) {
      a = std::nextafter(a, 0.0);
      b = std::nextafter(b, 10.0);
      t.push_back(a);
      t.push_back(b);
    }
    for (double f : {1e-12, 1e-9, 1e-6, 1e-3}) {
      t.push_back(s * (1 - f));
      t.push_back(s * (1 + f));
    }
  }
  for (double x : {1e-12, 1e-8, 1e-6, M_PI - 1e-9, M_PI - 1e-6, M_PI - 1e-3}) t.push_back(x);
  return t;
}

struct Worst {
  double err = 0, angle = 0;
  void add(double e, double a) {
    if (e > err) {
      err = e;
      angle = a;
    }
  }
};

// Tangent vectors of angle t: random axes and the coordinate axes, rho random of unit scale.
std::vector<Vec6<double>> cases_at(double t, std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  std::vector<Vec6<double>> out;
  for (int k = 0; k < 5; ++k) {
    Vec3<double> axis;
    if (k < 3)
      axis = Vec3<double>::Unit(k) * (k == 1 ? -1.0 : 1.0);
    else
      axis = tse3gnc_test::draw<3>(n01, rng).normalized();
    Vec6<double> xi;
    xi.head<3>() = t * axis;
    xi.tail<3>() = tse3gnc_test::draw<3>(n01, rng);
    out.push_back(xi);
  }
  return out;
}

void print(const char* name, const Worst& w) {
  std::printf("ACCURACY %-28s max rel err %.3e at angle %.6g\n", name, w.err, w.angle);
}

TEST(LieAccuracy, ExpLogAdjointAgainstLongDouble) {
  std::mt19937_64 rng(20240601);
  Worst so3_exp, so3_log, se3_exp_R, se3_exp_t, se3_log_th, se3_log_rho, adj;
  for (double t : test_angles()) {
    for (const Vec6<double>& xi : cases_at(t, rng)) {
      const Vec3<double> th = xi.head<3>();
      const MatL<4> G = expm_ld<4>(hat4_ld(xi));
      const MatL<3> Rref = G.topLeftCorner<3, 3>();

      const Mat3<double> R = so3::exp<double>(th);
      so3_exp.add(rel(R, Rref), t);
      so3_log.add(rel(so3::log<double>(R), th), t);

      const se3::Pose<double> g = se3::exp<double>(xi);
      se3_exp_R.add(rel(g.R, Rref), t);
      se3_exp_t.add(rel(g.t, Vec3<ld>(G.topRightCorner<3, 1>())), t);
      const Vec6<double> x2 = se3::log<double>(g);
      se3_log_th.add(rel(x2.head<3>(), th), t);
      se3_log_rho.add(rel(x2.tail<3>(), xi.tail<3>()), t);

      // Ad_exp(xi) = exp(ad_xi): evaluate Ad at the double pose and compare with the reference of that pose.
      se3::Pose<double> gd;
      gd.R = Rref.cast<double>();
      gd.t = G.topRightCorner<3, 1>().cast<double>();
      MatL<6> Aref = MatL<6>::Zero();
      const MatL<3> Rl = gd.R.cast<ld>();
      Aref.topLeftCorner<3, 3>() = Rl;
      Aref.bottomRightCorner<3, 3>() = Rl;
      Aref.bottomLeftCorner<3, 3>() = hat3_ld(gd.t(0), gd.t(1), gd.t(2)) * Rl;
      adj.add(rel(se3::adjoint<double>(gd), Aref), t);
      // and the adjoint of exp(xi) against exp(ad_xi), which checks exp and Ad together.
      adj.add(rel(se3::adjoint<double>(g), expm_ld<6>(ad_ld(xi))), t);
    }
  }
  print("so3::exp", so3_exp);
  print("so3::log(exp)", so3_log);
  print("se3::exp R", se3_exp_R);
  print("se3::exp t", se3_exp_t);
  print("se3::log(exp) Theta", se3_log_th);
  print("se3::log(exp) rho", se3_log_rho);
  print("se3::adjoint", adj);
  EXPECT_LE(so3_exp.err, 1e-14);
  EXPECT_LE(so3_log.err, 1e-14);
  EXPECT_LE(se3_exp_R.err, 1e-14);
  EXPECT_LE(se3_exp_t.err, 1e-14);
  EXPECT_LE(se3_log_th.err, 1e-14);
  EXPECT_LE(se3_log_rho.err, 1e-14);
  EXPECT_LE(adj.err, 1e-14);
}

TEST(LieAccuracy, JacobiansAgainstLongDoubleSeries) {
  std::mt19937_64 rng(7);
  Worst so3_jl, so3_jr, so3_jli, so3_jri, se3_jl, se3_jr, se3_q, se3_jli, se3_jri;
  for (double t : test_angles()) {
    for (const Vec6<double>& xi : cases_at(t, rng)) {
      const Vec3<double> th = xi.head<3>();
      const MatL<3> K = hat3_ld(th(0), th(1), th(2));
      const MatL<3> Jl3 = jac_series_ld<3>(K), Jr3 = jac_series_ld<3>(MatL<3>(-K));
      so3_jl.add(rel(so3::left_jacobian<double>(th), Jl3), t);
      so3_jr.add(rel(so3::right_jacobian<double>(th), Jr3), t);
      so3_jli.add(rel(so3::left_jacobian_inv<double>(th), MatL<3>(Jl3.inverse())), t);
      so3_jri.add(rel(so3::right_jacobian_inv<double>(th), MatL<3>(Jr3.inverse())), t);

      const MatL<6> A = ad_ld(xi);
      const MatL<6> Jl6 = jac_series_ld<6>(A), Jr6 = jac_series_ld<6>(MatL<6>(-A));
      const Mat6<double> Jl = se3::left_jacobian<double>(xi);
      se3_jl.add(rel(Jl, Jl6), t);
      se3_q.add(rel(Jl.bottomLeftCorner<3, 3>(), MatL<3>(Jl6.bottomLeftCorner<3, 3>())), t);
      se3_jr.add(rel(se3::right_jacobian<double>(xi), Jr6), t);
      se3_jli.add(rel(se3::left_jacobian_inv<double>(xi), MatL<6>(Jl6.inverse())), t);
      se3_jri.add(rel(se3::right_jacobian_inv<double>(xi), MatL<6>(Jr6.inverse())), t);
    }
  }
  print("so3::left_jacobian", so3_jl);
  print("so3::right_jacobian", so3_jr);
  print("so3::left_jacobian_inv", so3_jli);
  print("so3::right_jacobian_inv", so3_jri);
  print("se3::left_jacobian", se3_jl);
  print("se3::left_jacobian Q block", se3_q);
  print("se3::right_jacobian", se3_jr);
  print("se3::left_jacobian_inv", se3_jli);
  print("se3::right_jacobian_inv", se3_jri);
  for (const Worst* w : {&so3_jl, &so3_jr, &so3_jli, &so3_jri, &se3_jl, &se3_q, &se3_jr, &se3_jli, &se3_jri})
    EXPECT_LE(w->err, 1e-12);
}

// The inline atan2 of the log (series.hpp) against the long-double library atan2, over the whole quadrant
// and at the reduction boundaries tan(pi/16), tan(3 pi/16) (both sides).
TEST(LieAccuracy, InlineAtan2) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> yx;
  for (int i = 0; i < 200000; ++i) {
    const double x = u(rng), y = u(rng);  // drawn x first (see test_random.hpp)
    yx.emplace_back(y, x);
  }
  for (double r : {0.19891236737965800691, 0.66817863791929891999, 1.0, 1e-300, 1e-12, 0.0}) {
    for (double f : {1 - 1e-15, 1.0, 1 + 1e-15}) {
      yx.emplace_back(r * f, 1.0);
      yx.emplace_back(1.0, r * f);
    }
  }
  double worst = 0;
  for (const auto& [y, x] : yx) {
    const ld ref = std::atan2(static_cast<ld>(y), static_cast<ld>(x));
    const double got = lie_detail::atan2_pos(y, x);
    if (ref != 0)
      worst = std::max(worst, static_cast<double>(std::fabs((got - ref) / ref)));
    else
      EXPECT_EQ(got, 0.0);
  }
  std::printf("ACCURACY %-28s max rel err %.3e\n", "lie_detail::atan2_pos", worst);
  EXPECT_LE(worst, 5e-16);  // a few ulps: one division, the offset sum and pi/2 - r
}

}  // namespace
