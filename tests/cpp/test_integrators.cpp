// Equations of motion and the two integrators: Eq. 11 against the ad* form, the LGVI's implicit rotation
// solve, convergence orders against a fine RKMK4 reference, SO(3) to round-off and bounded Jacobi-integral
// error over 1e6 steps of the tumbling Bennu case (paper Table 2), angular momentum for a point mass,
// zero allocation and the failure statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "test_alloc_counter.hpp"
#include "test_scale.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/rigid_body.hpp"
#include "tse3gnc/lie/so3.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;
using namespace tse3gnc::dynamics;

namespace {

constexpr double kMu = 5.2;
constexpr double kDeg = M_PI / 180;
const double kSpin = 2 * M_PI / (4.296 * 3600);

RigidBody<double> spacecraft() {
  RigidBody<double> b;
  b.mass = 60.0;
  b.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  return b;
}

Degree2<double> bennu() {
  return Degree2<double>(kMu, -0.0279809, 0.0051688, 282.5);
}  // docs/design.md section 9

/// Table 2 (corrected, docs/design.md section 9): Theta0 a rotation vector, v0 inertial, converted to S.
State<double> table2() {
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * kDeg);
  x.r = Vec3<double>(1600, -1300, -1000);
  x.omega = Vec3<double>(115, 60, 96) * kDeg;
  const Vec3<double> vN = std::sqrt(kMu / x.r.norm()) * Vec3<double>(0.3, 1.0, 0.1);
  x.v = x.R.transpose() * vN;
  return x;
}

template <class Field>
State<double> run(Method m, const Field& f, double spin, State<double> x, double dt, int n) {
  const Vec6<double> u = Vec6<double>::Zero();
  for (int i = 0; i < n; ++i) {
    const Status s = step(m, spacecraft(), f, spin, i * dt, u, dt, x);
    EXPECT_EQ(s, Status::ok);
    if (s != Status::ok) break;
  }
  return x;
}

double state_error(const State<double>& a, const State<double>& b) {
  // attitude angle + angular-rate error (rad, rad/s): the tumbling dominates the error.
  return so3::angle_between<double>(a.R, b.R) + (a.omega - b.omega).norm();
}

}  // namespace

TEST(RigidBodyEom, TwistRateIsEq11) {
  const RigidBody<double> b = spacecraft();
  Vec6<double> V, u;
  V << 0.3, -1.2, 0.7, 0.05, 0.2, -0.1;
  u << 1e-3, -2e-3, 5e-4, 0.1, -0.3, 0.2;
  Mat6<double> I = Mat6<double>::Zero();
  I.topLeftCorner<3, 3>() = b.J;
  I.bottomRightCorner<3, 3>() = b.mass * Mat3<double>::Identity();
  const Vec6<double> ref = I.inverse() * (se3::coad<double>(V) * (I * V) + u);
  EXPECT_LT((twist_rate(b, V, u) - ref).norm(), 1e-15 * ref.norm());
}

TEST(RigidBodyEom, BodyValidation) {
  RigidBody<double> b = spacecraft();
  EXPECT_EQ(check_body(b), BodyCheck::ok);
  EXPECT_EQ(validate(b), Status::ok);
  b.mass = 0;
  EXPECT_EQ(check_body(b), BodyCheck::mass_not_positive);
  b.mass = std::nan("");
  EXPECT_EQ(check_body(b), BodyCheck::mass_not_positive);
  b = spacecraft();
  b.J(0, 1) = 0.5;
  EXPECT_EQ(check_body(b), BodyCheck::inertia_not_symmetric);
  b.J(1, 0) = 0.5;
  EXPECT_EQ(check_body(b), BodyCheck::ok);
  b.J = Vec3<double>(1, 2, -3).asDiagonal();
  EXPECT_EQ(check_body(b), BodyCheck::inertia_not_positive);
  b.J = Vec3<double>(1, 2, 3.5).asDiagonal();
  EXPECT_EQ(check_body(b), BodyCheck::triangle_inequality);
  EXPECT_EQ(validate(b), Status::invalid_argument);
  b.J = Vec3<double>(1, 2, 3).asDiagonal();  // a flat plate: the limit is allowed
  EXPECT_EQ(check_body(b), BodyCheck::ok);
  b.J(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_body(b), BodyCheck::inertia_not_finite);
}

TEST(Lgvi, ImplicitRotationSolvedToRoundOff) {
  Mat3<double> J;
  J << 4.97, 0.3, -0.2, 0.3, 6.16, 0.1, -0.2, 0.1, 8.37;
  const Mat3<double> Jd = J.trace() / 2 * Mat3<double>::Identity() - J;
  for (double scale : {0.0, 1e-9, 1e-3, 0.1, 1.0, 3.0}) {
    const Vec3<double> hPi = scale * Vec3<double>(0.8, -0.5, 0.6);
    Mat3<double> F;
    ASSERT_TRUE(lgvi_solve_rotation<double>(J, hPi, F)) << scale;
    const Mat3<double> res = F * Jd - Jd * F.transpose() - so3::hat<double>(hPi);
    EXPECT_LT(res.norm(), 1e-15 * (1 + hPi.norm()) * J.norm()) << scale;
    EXPECT_LT((F.transpose() * F - Mat3<double>::Identity()).norm(), 4e-16) << scale;
    EXPECT_NEAR(F.determinant(), 1.0, 4e-16);
  }
}

TEST(Lgvi, ConvergenceOrderTwo) {
  const auto f = bennu();
  const State<double> x0 = table2();
  const double T = 2.0;
  const State<double> ref = run(Method::rkmk4, f, kSpin, x0, 2.5e-4, 8000);
  std::vector<double> err;
  for (int n : {100, 200, 400}) err.push_back(state_error(run(Method::lgvi, f, kSpin, x0, T / n, n), ref));
  const double r1 = err[0] / err[1], r2 = err[1] / err[2];
  std::printf("lgvi errors at dt = 0.02, 0.01, 0.005 s: %.3e %.3e %.3e, ratios %.3f %.3f\n", err[0], err[1],
              err[2], r1, r2);
  EXPECT_NEAR(r1, 4.0, 0.4);
  EXPECT_NEAR(r2, 4.0, 0.4);
}

TEST(Rkmk4, ConvergenceOrderFour) {
  const auto f = bennu();
  const State<double> x0 = table2();
  const double T = 2.0;
  const State<double> ref = run(Method::rkmk4, f, kSpin, x0, 2.5e-4, 8000);
  std::vector<double> err;
  for (int n : {50, 100, 200}) err.push_back(state_error(run(Method::rkmk4, f, kSpin, x0, T / n, n), ref));
  const double r1 = err[0] / err[1], r2 = err[1] / err[2];
  std::printf("rkmk4 errors at dt = 0.04, 0.02, 0.01 s: %.3e %.3e %.3e, ratios %.3f %.3f\n", err[0], err[1],
              err[2], r1, r2);
  EXPECT_NEAR(r1, 16.0, 2.5);
  EXPECT_NEAR(r2, 16.0, 2.5);
  // The translational state converges at the same order (RKMK4 moves r along the body-frame screw, so
  // its position error follows the attitude error).
  const double e1 = (run(Method::rkmk4, f, kSpin, x0, T / 50, 50).r - ref.r).norm();
  const double e2 = (run(Method::rkmk4, f, kSpin, x0, T / 100, 100).r - ref.r).norm();
  std::printf("rkmk4 position errors at dt = 0.04, 0.02 s: %.3e %.3e m\n", e1, e2);
  EXPECT_NEAR(e1 / e2, 16.0, 2.5);
  // The LGVI's translation is a Stormer-Verlet step in N: far more accurate than its attitude here.
  EXPECT_LT((run(Method::lgvi, f, kSpin, x0, T / 400, 400).r - ref.r).norm(), 1e-7);
}

template <class S>
struct Drift {
  double max_rel = 0, fitted_change = 0, orth = 0, C0 = 0;
};

/// Run n steps of the Table 2 case and collect the Jacobi-integral error every `every` steps.
template <class S>
Drift<S> jacobi_drift(Method method, S dt, int n, int every) {
  RigidBody<S> b;
  b.mass = S(60);
  b.J = Vec3<S>(S(4.97), S(6.16), S(8.37)).asDiagonal();
  const Degree2<S> f(S(kMu), S(-0.0279809), S(0.0051688), S(282.5));
  const S spin = 2 * S(M_PI) / (S(4.296) * 3600), deg = S(M_PI) / 180;
  State<S> x;
  x.R = so3::exp<S>(Vec3<S>(-30, -25, 18) * deg);
  x.r = Vec3<S>(1600, -1300, -1000);
  x.omega = Vec3<S>(115, 60, 96) * deg;
  x.v = x.R.transpose() * (std::sqrt(S(kMu) / x.r.norm()) * Vec3<S>(S(0.3), S(1), S(0.1)));
  const Vec6<S> u = Vec6<S>::Zero();
  const S C0 = jacobi_integral(f, b, spin, S(0), x);
  std::vector<double> dC;
  Drift<S> out;
  out.C0 = static_cast<double>(C0);
  for (int i = 0; i < n; ++i) {
    const Status st = step(method, b, f, spin, S(i) * dt, u, dt, x);
    EXPECT_EQ(st, Status::ok);
    if (st != Status::ok) break;
    if ((i + 1) % every == 0) {
      const double d =
          static_cast<double>((jacobi_integral(f, b, spin, S(i + 1) * dt, x) - C0) / std::abs(C0));
      dC.push_back(d);
      out.max_rel = std::max(out.max_rel, std::abs(d));
    }
  }
  // Least-squares slope of dC over the run, times the run length: the drift.
  const int m = static_cast<int>(dC.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (int i = 0; i < m; ++i) {
    st += i;
    sy += dC[i];
    stt += double(i) * i;
    sty += i * dC[i];
  }
  out.fitted_change = (m * sty - st * sy) / (m * stt - st * st) * m;
  out.orth = static_cast<double>((x.R.transpose() * x.R - Mat3<S>::Identity()).norm());
  return out;
}

TEST(Lgvi, MillionStepsTumblingBennu) {
  // 1e6 steps of 0.01 s (the truth rate, docs/design.md section 5) of paper Table 2 in the spinning degree-2
  // field: R stays in SO(3) to round-off and the Jacobi integral (the energy is not conserved in a spinning
  // field) keeps a bounded error. Measured: max |dC|/|C| = 3.9e-11 with a slow linear trend of 4e-17 per
  // step, which is round-off (the same run in long double below stays at 1e-15); RKMK4 at the same step
  // drifts 2.8e-6.
  // At TSE3GNC_TEST_SCALE < 1 (the sanitizers), fewer steps (at least 5e4): the bounds hold a fortiori.
  const int n = static_cast<int>(tse3gnc_test::scaled("lgvi steps", 1000000, 50000));
  const Drift<double> d = jacobi_drift<double>(Method::lgvi, 0.01, n, 1000);
  std::printf(
      "lgvi %d steps (dt 0.01 s): |R^T R - I| = %.2e, max |dC|/|C| = %.3e, fitted change over the run "
      "%.2e (C0 = %.6f J)\n",
      n, d.orth, d.max_rel, d.fitted_change, d.C0);
  EXPECT_LE(d.orth, 1e-12);
  EXPECT_LE(d.max_rel, 1e-9);
  EXPECT_LE(std::abs(d.fitted_change), 1e-9);
}

TEST(Lgvi, JacobiErrorIsBoundedBeyondRoundOff) {
  // In long double the round-off trend disappears: the integrator's own error stays at the 1e-15 level even
  // at a ten times larger step, while RKMK4's grows linearly (a non-symplectic method's truncation drift).
  const Drift<long double> l1 = jacobi_drift<long double>(Method::lgvi, 0.1L, 10000, 100);
  const Drift<long double> l2 = jacobi_drift<long double>(Method::lgvi, 0.1L, 40000, 100);
  const Drift<double> r1 = jacobi_drift<double>(Method::rkmk4, 0.1, 10000, 100);
  const Drift<double> r2 = jacobi_drift<double>(Method::rkmk4, 0.1, 40000, 100);
  std::printf(
      "dt 0.1 s: lgvi (long double) max |dC|/|C| %.2e after 1e4 steps, %.2e after 4e4 (fitted change %.2e); "
      "rkmk4 %.2e after 1e4, %.2e after 4e4 (fitted change %.2e)\n",
      l1.max_rel, l2.max_rel, l2.fitted_change, r1.max_rel, r2.max_rel, r2.fitted_change);
  EXPECT_LE(l2.max_rel, 1e-11);
  EXPECT_LT(l2.max_rel, 2 * l1.max_rel);  // bounded: four times longer, not four times larger
  EXPECT_GT(r2.max_rel, 3 * r1.max_rel);  // the contrast: RKMK4 drifts linearly
  EXPECT_GT(r1.max_rel, 1e6 * l1.max_rel);
}

template <class S>
double point_mass_momentum_error(int n) {
  RigidBody<S> b;
  b.mass = S(60);
  b.J = Vec3<S>(S(4.97), S(6.16), S(8.37)).asDiagonal();
  const PointMass<S> f{S(kMu)};
  const S deg = S(M_PI) / 180;
  State<S> x;
  x.R = so3::exp<S>(Vec3<S>(-30, -25, 18) * deg);
  x.r = Vec3<S>(1600, -1300, -1000);
  x.omega = Vec3<S>(115, 60, 96) * deg;
  x.v = x.R.transpose() * (std::sqrt(S(kMu) / x.r.norm()) * Vec3<S>(S(0.3), S(1), S(0.1)));
  const Vec3<S> L0 = angular_momentum_N(b, x);
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(lgvi_step(b, f, S(0), S(i) / 100, Vec6<S>::Zero(), S(0.01), x), Status::ok);
  return static_cast<double>((angular_momentum_N(b, x) - L0).norm() / L0.norm());
}

TEST(Lgvi, PointMassNoSpinConservesMomentumAndEnergy) {
  // The field is invariant under rotations of N, so the discrete map conserves the total angular momentum
  // exactly (discrete Noether): what remains is round-off, as the long-double run shows.
  const RigidBody<double> b = spacecraft();
  const PointMass<double> f(kMu);
  State<double> x = table2();
  const double E0 = total_energy(f, b, 0.0, 0.0, x);
  double max_dE = 0;
  for (int i = 0; i < 100000; ++i) {
    ASSERT_EQ(lgvi_step(b, f, 0.0, i * 0.01, Vec6<double>::Zero(), 0.01, x), Status::ok);
    if (i % 100 == 0) max_dE = std::max(max_dE, std::abs(total_energy(f, b, 0.0, (i + 1) * 0.01, x) - E0));
  }
  const double dL = point_mass_momentum_error<double>(100000);
  const double dL4 = point_mass_momentum_error<double>(10000);
  const double dL_ld = point_mass_momentum_error<long double>(10000);
  std::printf(
      "point mass, no spin, lgvi: |dL|/|L| = %.2e after 1e5 steps, %.2e after 1e4 (long double: %.2e), max "
      "|dE|/|E| = %.2e\n",
      dL, dL4, dL_ld, max_dE / std::abs(E0));
  EXPECT_LT(dL, 1e-10);
  EXPECT_LT(dL_ld, 1e-2 * dL4);  // scales with the precision (2000x): round-off, not the method
  EXPECT_LT(max_dE, 1e-9 * std::abs(E0));
}

TEST(Integrators, ConstantControlTorqueAboutAFixedAxis) {
  // No gravity (mu = 0), isotropic J, torque along omega: a fixed-axis rotation with angle
  // w0 t + M t^2 / (2 J).
  RigidBody<double> b;
  b.mass = 10;
  b.J = 2 * Mat3<double>::Identity();
  const PointMass<double> none(0.0);
  const Vec3<double> axis = Vec3<double>(1, 2, 2) / 3;
  Vec6<double> u;
  u << 0.5 * axis, Vec3<double>::Zero();
  for (Method m : {Method::lgvi, Method::rkmk4}) {
    State<double> x;
    x.r = Vec3<double>(100, 0, 0);
    x.omega = 0.3 * axis;
    x.v = Vec3<double>(0, 1, 0);
    ASSERT_EQ(propagate(m, b, none, 0.0, 0.0, u, 2.0, 200, x), Status::ok);
    const double angle = 0.3 * 2 + 0.5 * 4 / (2 * 2);
    // The LGVI turns by asin(h |Pi|/J) per step (second order); RKMK4 is fourth order.
    const double tol = m == Method::lgvi ? 1e-4 : 1e-10;
    EXPECT_LT((x.R - so3::exp<double>(Vec3<double>(angle * axis))).norm(), tol);
    EXPECT_LT((x.omega - (0.3 + 0.5 * 2 / 2) * axis).norm(), 1e-13);  // momentum kicks are exact here
    // No force: a straight line in N (the LGVI's translation is exact; RKMK4's screw is fourth order).
    EXPECT_LT((x.r - Vec3<double>(100, 2, 0)).norm(), m == Method::lgvi ? 1e-12 : 1e-9);
  }
}

TEST(Integrators, PropagateEqualsRepeatedSteps) {
  const RigidBody<double> b = spacecraft();
  const auto f = bennu();
  const Model<double> model(f);
  const Vec6<double> u = (Vec6<double>() << 1e-3, 0, -1e-3, 0.01, 0.02, -0.01).finished();
  for (Method m : {Method::lgvi, Method::rkmk4}) {
    State<double> x = table2(), y = table2(), z = table2();
    ASSERT_EQ(propagate(m, b, f, kSpin, 10.0, u, 0.5, 5, x), Status::ok);
    ASSERT_EQ(propagate(m, b, model, kSpin, 10.0, u, 0.5, 5, z), Status::ok);
    for (int i = 0; i < 5; ++i) ASSERT_EQ(step(m, b, f, kSpin, 10.0 + i * 0.1, u, 0.1, y), Status::ok);
    EXPECT_LT((x.R - y.R).norm() + (x.r - y.r).norm() + (x.omega - y.omega).norm() + (x.v - y.v).norm(),
              1e-12);
    EXPECT_LT((x.R - z.R).norm() + (x.r - z.r).norm() + (x.omega - z.omega).norm() + (x.v - z.v).norm(),
              1e-12);
  }
}

TEST(Integrators, FailuresLeaveTheStateUnchanged) {
  const RigidBody<double> b = spacecraft();
  const auto f = bennu();
  const ExactEllipsoid<double> ee(kMu, 282.5, 267.5, 254.0);
  const Vec6<double> u = Vec6<double>::Zero();
  auto same = [](const State<double>& a, const State<double>& c) {
    return a.R == c.R && a.r == c.r && a.omega == c.omega && a.v == c.v;
  };
  for (Method m : {Method::lgvi, Method::rkmk4}) {
    const State<double> x0 = table2();
    State<double> x = x0;
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, u, 0.0, x), Status::invalid_argument);
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, u, -0.1, x), Status::invalid_argument);
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, u, std::nan(""), x), Status::invalid_argument);
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, u, INFINITY, x), Status::invalid_argument);
    EXPECT_EQ(propagate(m, b, f, kSpin, 0.0, u, 0.1, 0, x), Status::invalid_argument);
    EXPECT_TRUE(same(x, x0));
    x.v(1) = std::nan("");
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, u, 0.1, x), Status::non_finite_input);
    x = x0;
    Vec6<double> bad = u;
    bad(3) = INFINITY;
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, bad, 0.1, x), Status::non_finite_input);
    EXPECT_TRUE(same(x, x0));
    // Starting inside the reference sphere / the ellipsoid.
    x.r = Vec3<double>(200, 0, 0);
    const State<double> xin = x;
    EXPECT_EQ(step(m, b, f, kSpin, 0.0, u, 0.1, x), Status::inside_body);
    EXPECT_EQ(step(m, b, ee, kSpin, 0.0, u, 0.1, x), Status::inside_body);
    EXPECT_TRUE(same(x, xin));
    // Stepping into the ellipsoid: the step is refused, the state kept.
    x = x0;
    x.r = Vec3<double>(283, 0, 0);
    x.v = x.R.transpose() * Vec3<double>(-100, 0, 0);
    const State<double> xs = x;
    EXPECT_EQ(step(m, b, ee, 0.0, 0.0, u, 0.1, x), Status::inside_body);
    EXPECT_TRUE(same(x, xs));
    // propagate: a failure in a later sub-step also leaves x unchanged.
    x.v = x.R.transpose() * Vec3<double>(-2, 0, 0);
    const State<double> xp = x;
    EXPECT_EQ(propagate(m, b, ee, 0.0, 0.0, u, 1.0, 10, x), Status::inside_body);
    EXPECT_TRUE(same(x, xp));
  }
  // The LGVI rotation equation has no solution once |h Pi| exceeds what the discrete map can turn in a step
  // (for an isotropic body, sin(angle) = |h Pi|/J): not converged, state kept.
  RigidBody<double> sph;
  sph.mass = 1;
  sph.J = Mat3<double>::Identity();
  State<double> x = table2();
  x.omega = Vec3<double>(300, 0, 0);
  const State<double> x0 = x;
  EXPECT_EQ(lgvi_step(sph, f, kSpin, 0.0, u, 0.01, x), Status::not_converged);
  EXPECT_TRUE(same(x, x0));
}

TEST(Integrators, StepsDoNotAllocate) {
  const RigidBody<double> b = spacecraft();
  const auto f = bennu();
  const Model<double> model(ExactEllipsoid<double>(kMu, 282.5, 267.5, 254.0));
  State<double> x = table2();
  const Vec6<double> u = Vec6<double>::Zero();
  const long before = tse3gnc_test::allocations();
  Status s = Status::ok;
  for (int i = 0; i < 100; ++i) {
    s = lgvi_step(b, f, kSpin, i * 0.01, u, 0.01, x);
    s = s == Status::ok ? rkmk4_step(b, model, kSpin, i * 0.01, u, 0.01, x) : s;
    s = s == Status::ok ? propagate(Method::lgvi, b, model, kSpin, i * 0.01, u, 0.01, 2, x) : s;
  }
  const long after = tse3gnc_test::allocations();
  EXPECT_EQ(s, Status::ok);
  EXPECT_EQ(after - before, 0);
}
