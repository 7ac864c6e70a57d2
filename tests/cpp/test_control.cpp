// Unit tests of the Morse function and the tracking law (docs/design.md section 7), independent of the
// dynamics headers: the closed-loop identities the backstepping design promises are checked by central
// differences along the flow of the rigid-body equations (Eq. 11) written out here.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_random.hpp"
#include "tse3gnc/control/morse.hpp"
#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/lie/so3.hpp"

using namespace tse3gnc;
using control::TrackingController;
using control::TrackingGains;
using control::TrackingOptions;
using control::TranslationFrame;
using V3 = Vec3<double>;
using M3 = Mat3<double>;

namespace {

std::mt19937_64 rng(12345);
V3 rand_vec(double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  return scale * tse3gnc_test::draw<3>(n, rng);
}
M3 rand_rot() {
  return so3::exp<double>(rand_vec(1.5));
}

const V3 kA(1.2, 1.1, 1.0);

RigidBody<double> spacecraft() {
  RigidBody<double> b;
  b.mass = 60.0;
  b.J = V3(4.97, 6.16, 8.37).asDiagonal();
  b.J(0, 1) = b.J(1, 0) = 0.3;  // off-diagonal terms, so nothing relies on a diagonal J
  return b;
}

TrackingGains<double> table2_gains() {
  TrackingGains<double> g;
  g.kappa = 0.001;
  g.k11 = 0.2;
  g.k12 = 1.0;
  g.k21 = 1.0;
  g.k22 = 0.1;
  g.a1 = 1.2;
  g.a2 = 1.1;
  g.a3 = 1.0;
  return g;
}

// x_dot of Eq. 11 with the control u = [M; F] and an external wrench w_ext (both in S).
struct Deriv {
  V3 r_dot, w_dot, v_dot;
};
Deriv flow(const RigidBody<double>& b, const State<double>& x, const Vec6<double>& u) {
  Deriv d;
  d.r_dot = x.R * x.v;
  d.w_dot = b.J.inverse() * ((b.J * x.omega).cross(x.omega) + u.head<3>());
  d.v_dot = x.v.cross(x.omega) + u.tail<3>() / b.mass;
  return d;
}
State<double> advance(const State<double>& x, const Deriv& d, double h) {
  State<double> y = x;
  y.R = x.R * so3::exp<double>(h * x.omega);
  y.r = x.r + h * d.r_dot;
  y.omega = x.omega + h * d.w_dot;
  y.v = x.v + h * d.v_dot;
  return y;
}

// A moving reference with R_ref(t) = R0 exp(theta(t) n^), theta = w0 t + c t^2 / 2, so omega_ref = theta_dot
// n (in S_ref) and omega_dot_ref = c n, and a hover point fixed in a frame spinning at 4e-4 rad/s.
struct MovingRef {
  M3 R0 = so3::exp<double>(V3(0.3, -0.2, 0.5));
  V3 n = V3(1, 2, -1).normalized();
  double w0 = 0.05, c = 0.01;
  guidance::Hover<double> hover{V3(-1500, 1000, 500), guidance::PointFrame::body, 4e-4, M3::Identity()};
  Reference<double> operator()(double t, const State<double>& x) const {
    Reference<double> ref = hover.reference(t, x);
    ref.R = R0 * so3::exp<double>((w0 * t + c * t * t / 2) * n);
    ref.omega = (w0 + c * t) * n;
    ref.omega_dot = c * n;
    return ref;
  }
};

State<double> random_state() {
  State<double> x;
  x.R = rand_rot();
  x.r = rand_vec(2000);
  x.omega = rand_vec(1.5);
  x.v = rand_vec(1.0);
  return x;
}

// Time derivative of the errors along the closed-loop flow, by central differences (O(h^2)).
template <class RefFn>
void error_rates(const TrackingController<double>& ctl, const RefFn& ref_fn, const State<double>& x, double t,
                 const Vec6<double>& w_ext, Vec6<double>& psi_dot, double& V_dot) {
  const Reference<double> ref = ref_fn(t, x);
  const Vec6<double> u = ctl.wrench(x, ref, w_ext) + w_ext;  // the true wrench includes w_ext
  const Deriv d = flow(ctl.body(), x, u);
  const double h = 1e-5;
  const State<double> xp = advance(x, d, h), xm = advance(x, d, -h);
  const auto ep = ctl.errors(xp, ref_fn(t + h, xp)), em = ctl.errors(xm, ref_fn(t - h, xm));
  psi_dot = (ep.psi - em.psi) / (2 * h);
  V_dot = (ctl.lyapunov(ep) - ctl.lyapunov(em)) / (2 * h);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
TEST(Morse, GradientIsTheRightDerivativeOfThePotential) {
  for (int k = 0; k < 50; ++k) {
    const M3 Q = rand_rot();
    const V3 s = control::morse_gradient<double>(Q, kA);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const V3 d = h * V3::Unit(i);
      const double fd = (control::morse_potential<double>(Q * so3::exp<double>(d), kA) -
                         control::morse_potential<double>(Q * so3::exp<double>(-d), kA)) /
                        (2 * h);
      EXPECT_NEAR(fd, s(i), 1e-9);
    }
  }
}

TEST(Morse, RateMatchesFiniteDifference) {
  for (int k = 0; k < 50; ++k) {
    const M3 Q = rand_rot();
    const V3 w = rand_vec(1.0);
    const double h = 1e-6;
    const V3 fd = (control::morse_gradient<double>(Q * so3::exp<double>(h * w), kA) -
                   control::morse_gradient<double>(Q * so3::exp<double>(-h * w), kA)) /
                  (2 * h);
    EXPECT_LT((fd - control::morse_rate<double>(Q, kA, w)).norm(), 1e-8);
  }
}

TEST(Morse, PotentialAndCriticalPoints) {
  EXPECT_EQ(control::morse_potential<double>(M3::Identity(), kA), 0.0);
  EXPECT_LT(control::morse_gradient<double>(M3::Identity(), kA).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) {
    const M3 Q = so3::exp<double>(M_PI * V3::Unit(i));
    // the three rotations by pi about the principal axes are the other critical points (almost-global)
    EXPECT_LT(control::morse_gradient<double>(Q, kA).norm(), 1e-14);
    // with Phi = 2 (sum a - a_i) there, all above zero
    EXPECT_NEAR(control::morse_potential<double>(Q, kA), 2 * (kA.sum() - kA(i)), 1e-14);
  }
  for (int k = 0; k < 100; ++k) EXPECT_GT(control::morse_potential<double>(rand_rot(), kA), 0.0);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Tracking, GainsValidation) {
  auto g = table2_gains();
  EXPECT_TRUE(g.valid());
  g.a2 = g.a1;
  EXPECT_FALSE(g.valid());
  g = table2_gains();
  g.a3 = 0.9;
  g.a2 = 1.0;
  EXPECT_FALSE(g.valid());
  g = table2_gains();
  g.kappa = 0;
  EXPECT_FALSE(g.valid());
}

TEST(Tracking, ErrorsAreInOneFrame) {
  // The body-frame velocity error is v - R^T v_ref: zero when the inertial velocities agree, whatever R.
  TrackingController<double> ctl(spacecraft(), table2_gains());
  State<double> x = random_state();
  Reference<double> ref;
  ref.R = rand_rot();
  ref.r = rand_vec(100);
  ref.v = x.R * x.v;
  ref.omega = ref.R.transpose() * x.R * x.omega;  // same angular velocity in N
  const auto er = ctl.errors(x, ref);
  EXPECT_LT(er.eps_V.norm(), 1e-12);
  EXPECT_LT(er.e_dot.norm(), 1e-12);
  EXPECT_LT((er.eps_r - (x.r - ref.r)).norm(), 1e-12);
  EXPECT_NEAR(er.attitude_error, so3::angle_between<double>(ref.R, x.R), 1e-12);
}

TEST(Tracking, LiteralFormIsEq56) {
  // clang-format off
  // Eq. 56 written with the 6x6 operators:
  //   u = -I K1 l_dot - ad*_{eps_V} I eps_V - I K2 psi - I kappa [0; eps_R^T e].
  // clang-format on
  TrackingOptions<double> opt;
  opt.frame = TranslationFrame::literal;
  const auto g = table2_gains();
  TrackingController<double> ctl(spacecraft(), g, opt);
  for (int k = 0; k < 20; ++k) {
    const State<double> x = random_state();
    Reference<double> ref;
    ref.R = rand_rot();
    ref.r = rand_vec(500);
    ref.v = rand_vec(1);
    const auto er = ctl.errors(x, ref);
    Mat6<double> I = Mat6<double>::Zero(), K1 = Mat6<double>::Zero(), K2 = Mat6<double>::Zero();
    I.topLeftCorner<3, 3>() = ctl.body().J;
    I.bottomRightCorner<3, 3>() = ctl.body().mass * M3::Identity();
    K1.diagonal() << g.k11, g.k11, g.k11, g.k12, g.k12, g.k12;
    K2.diagonal() << g.k21, g.k21, g.k21, g.k22, g.k22, g.k22;
    Vec6<double> l, l_dot, kap;
    l << er.s, er.eps_r;
    l_dot << er.s_dot, er.eps_V.tail<3>();
    const Vec6<double> psi = er.eps_V + K1 * l;
    kap << V3::Zero(), g.kappa * er.eps_R.transpose() * er.eps_r;
    const Vec6<double> eV = psi - K1 * l;
    const Vec6<double> u = -I * K1 * l_dot - se3::coad<double>(eV) * I * eV - I * K2 * psi - I * kap;
    EXPECT_LT((ctl.wrench(x, ref) - u).norm(), 1e-9 * u.norm());
    EXPECT_LT((er.psi - psi).norm(), 1e-12 * psi.norm());
  }
}

TEST(Tracking, RotationalChannelIsTheSameInEveryFrame) {
  const State<double> x = random_state();
  Reference<double> ref;
  ref.R = rand_rot();
  ref.r = rand_vec(500);
  Vec6<double> u[3];
  for (int f = 0; f < 3; ++f) {
    TrackingOptions<double> opt;
    opt.frame = static_cast<TranslationFrame>(f);
    u[f] = TrackingController<double>(spacecraft(), table2_gains(), opt).wrench(x, ref);
  }
  EXPECT_LT((u[0].head<3>() - u[1].head<3>()).norm(), 1e-12);
  EXPECT_LT((u[0].head<3>() - u[2].head<3>()).norm(), 1e-12);
}

// The backstepping design: psi_w_dot = -k21 psi_w, psi_v_dot = -k22 psi_v - kappa e, and V_dot equals the
// negative-definite design rate, with an external (gravity) wrench compensated and a moving reference
// (spinning hover point, rotating and accelerating attitude) fed forward.
TEST(Tracking, ClosedLoopIdentitiesWithCompensationAndFeedforward) {
  const auto g = table2_gains();
  for (TranslationFrame frame : {TranslationFrame::inertial, TranslationFrame::body}) {
    TrackingOptions<double> opt;
    opt.frame = frame;
    opt.gravity_compensation = true;
    opt.feedforward = true;
    TrackingController<double> ctl(spacecraft(), g, opt);
    MovingRef ref_fn;
    for (int k = 0; k < 30; ++k) {
      const State<double> x = random_state();
      const double t = 100.0 * k;
      Vec6<double> w_ext;
      w_ext << rand_vec(0.01), rand_vec(0.5);
      Vec6<double> psi_dot;
      double V_dot;
      error_rates(ctl, ref_fn, x, t, w_ext, psi_dot, V_dot);
      const auto er = ctl.errors(x, ref_fn(t, x));
      const V3 res_w = psi_dot.head<3>() + g.k21 * er.psi.head<3>();
      const V3 res_v = psi_dot.tail<3>() + g.k22 * er.psi.tail<3>() + g.kappa * er.e_trans;
      EXPECT_LT(res_w.norm(), 1e-6 * (1 + psi_dot.head<3>().norm())) << "frame " << int(frame);
      EXPECT_LT(res_v.norm(), 1e-6 * (1 + psi_dot.tail<3>().norm())) << "frame " << int(frame);
      const double Vd = ctl.lyapunov_rate_design(er);
      EXPECT_LT(Vd, 0.0);
      EXPECT_NEAR(V_dot, Vd, 1e-6 * (1 + std::abs(Vd))) << "frame " << int(frame);
    }
  }
}

// Without the options, the residuals are exactly the uncompensated terms: the reference acceleration and the
// external force (in N for the inertial channel), and the external torque.
TEST(Tracking, ResidualsWithoutOptionsAreTheUncompensatedTerms) {
  const auto g = table2_gains();
  TrackingController<double> ctl(spacecraft(), g);  // inertial, no compensation, no feed-forward
  guidance::Hover<double> hover{V3(-1500, 1000, 500), guidance::PointFrame::body, 4e-4,
                                so3::exp<double>(V3(0.5, 0.3, 0.1))};
  auto ref_fn = [&](double t, const State<double>& x) { return hover.reference(t, x); };
  for (int k = 0; k < 10; ++k) {
    const State<double> x = random_state();
    const double t = 77.0 * k;
    Vec6<double> w_ext;
    w_ext << rand_vec(0.01), rand_vec(0.5);
    Vec6<double> psi_dot;
    double V_dot;
    error_rates(ctl, ref_fn, x, t, w_ext, psi_dot, V_dot);
    const Reference<double> ref = hover.reference(t, x);
    const auto er = ctl.errors(x, ref);
    const V3 res_w = psi_dot.head<3>() + g.k21 * er.psi.head<3>();
    const V3 res_v = psi_dot.tail<3>() + g.k22 * er.psi.tail<3>() + g.kappa * er.eps_r;
    EXPECT_LT((res_w - ctl.body().J.inverse() * w_ext.head<3>()).norm(), 1e-6);
    EXPECT_LT((res_v - (x.R * w_ext.tail<3>() / ctl.body().mass - ref.a)).norm(), 1e-6);
  }
}

TEST(Tracking, LiteralTranslationIsNotABacksteppingInOneFrame) {
  // During a tumble the literal channel's psi_v does not obey psi_v_dot = -k22 psi_v - kappa e: the mixing.
  const auto g = table2_gains();
  TrackingOptions<double> opt;
  opt.frame = TranslationFrame::literal;
  TrackingController<double> ctl(spacecraft(), g, opt);
  guidance::Hover<double> hover{V3(-1500, 1000, 500), guidance::PointFrame::inertial, 0.0, M3::Identity()};
  auto ref_fn = [&](double t, const State<double>& x) { return hover.reference(t, x); };
  State<double> x = random_state();
  x.omega = V3(2.0, 1.0, 1.7);
  Vec6<double> psi_dot;
  double V_dot;
  error_rates(ctl, ref_fn, x, 0.0, Vec6<double>::Zero(), psi_dot, V_dot);
  const auto er = ctl.errors(x, hover.reference(0.0, x));
  const V3 res_v = psi_dot.tail<3>() + g.k22 * er.psi.tail<3>() + g.kappa * er.eps_r;
  EXPECT_GT(res_v.norm(), 1.0);
  // and its rotational channel still is Eq. 56's exact one
  EXPECT_LT((psi_dot.head<3>() + g.k21 * er.psi.head<3>()).norm(), 1e-6);
}

TEST(Tracking, SaturationByNormAndPerAxis) {
  const State<double> x = random_state();
  Reference<double> ref;
  ref.r = rand_vec(3000);
  ref.R = rand_rot();
  TrackingController<double> free_ctl(spacecraft(), table2_gains());
  const Vec6<double> u0 = free_ctl.wrench(x, ref);
  TrackingOptions<double> opt;
  opt.max_force = 0.1 * u0.tail<3>().norm();
  opt.max_torque = 0.1 * u0.head<3>().norm();
  const Vec6<double> u1 = TrackingController<double>(spacecraft(), table2_gains(), opt).wrench(x, ref);
  EXPECT_NEAR(u1.tail<3>().norm(), opt.max_force, 1e-9 * opt.max_force);
  EXPECT_NEAR(u1.head<3>().norm(), opt.max_torque, 1e-9 * opt.max_torque);
  EXPECT_NEAR(u1.tail<3>().normalized().dot(u0.tail<3>().normalized()), 1.0, 1e-12);  // direction kept
  EXPECT_NEAR(u1.head<3>().normalized().dot(u0.head<3>().normalized()), 1.0, 1e-12);
  opt.saturation = control::Saturation::per_axis;
  const Vec6<double> u2 = TrackingController<double>(spacecraft(), table2_gains(), opt).wrench(x, ref);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(u2(3 + i), std::clamp(u0(3 + i), -opt.max_force, opt.max_force), 1e-9);
    EXPECT_NEAR(u2(i), std::clamp(u0(i), -opt.max_torque, opt.max_torque), 1e-9);
  }
}

TEST(Tracking, ZeroErrorGivesZeroWrench) {
  // On the reference (static, no gravity) the law commands nothing.
  TrackingController<double> ctl(spacecraft(), table2_gains());
  State<double> x = random_state();
  x.omega.setZero();
  x.v.setZero();
  Reference<double> ref;
  ref.R = x.R;
  ref.r = x.r;
  EXPECT_LT(ctl.wrench(x, ref).norm(), 1e-12);
  EXPECT_LT(ctl.lyapunov(x, ref), 1e-14);  // round-off of R^T R
}
