// Single precision (issue 17): the Lie layer against its long-double instantiation (worst relative errors of
// exp, log and the Jacobians, with the float switch points of conventions.hpp), and the Bennu hover flown
// with the flight software in float (sim::FlightLoop<float>: UKF, hover guidance, tracking control, and the
// RK4/LGVI propagation inside the filter) against the same loop in double, on the same truth and sensor
// outputs (the C interface's truth simulator, double). Figures: FIGURE lines, docs/embedded.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "bennu_fixture.hpp"
#include "tse3gnc/c/tse3gnc.h"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/lgvi.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/sim/flight_loop.hpp"

namespace {

using namespace tse3gnc;
using LD = long double;

template <class A, class B>
double rel(const A& f, const B& ref) {
  return static_cast<double>((f.template cast<LD>() - ref).norm() / ref.norm());
}

/// Random rotation vectors with log-uniform angles in [lo, hi] (rounded to float: both precisions see the
/// same input).
Vec3<float> draw(std::mt19937_64& g, double lo, double hi) {
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  Vec3<double> e(n(g), n(g), n(g));
  return (std::exp(u(g)) * e.normalized()).cast<float>();
}

struct Worst {
  double exp = 0, log = 0, jl = 0, jlinv = 0, se3_exp = 0, se3_log = 0, se3_jl = 0, se3_jlinv = 0;
};

Worst measure(double lo, double hi, int n) {
  std::mt19937_64 g(17);
  Worst w;
  for (int k = 0; k < n; ++k) {
    const Vec3<float> th = draw(g, lo, hi);
    const Vec3<LD> thL = th.cast<LD>();
    const Vec3<float> rho = (Vec3<double>::Random() * 100).cast<float>();
    Vec6<float> xi;
    xi << th, rho;
    const Vec6<LD> xiL = xi.cast<LD>();
    w.exp = std::max(w.exp, rel(so3::exp<float>(th), so3::exp<LD>(thL)));
    w.jl = std::max(w.jl, rel(so3::left_jacobian<float>(th), so3::left_jacobian<LD>(thL)));
    w.jlinv = std::max(w.jlinv, rel(so3::left_jacobian_inv<float>(th), so3::left_jacobian_inv<LD>(thL)));
    w.se3_exp = std::max(w.se3_exp, rel(se3::exp<float>(xi).matrix(), se3::exp<LD>(xiL).matrix()));
    w.se3_jl = std::max(w.se3_jl, rel(se3::left_jacobian<float>(xi), se3::left_jacobian<LD>(xiL)));
    w.se3_jlinv =
        std::max(w.se3_jlinv, rel(se3::left_jacobian_inv<float>(xi), se3::left_jacobian_inv<LD>(xiL)));
    // log of a float rotation: the reference is the long-double log of the same (rounded) matrix.
    const Mat3<float> R = so3::exp<float>(th);
    w.log = std::max(w.log, rel(so3::log<float>(R), so3::log<LD>(R.cast<LD>())));
    se3::Pose<float> p = se3::exp<float>(xi);
    se3::Pose<LD> pL;
    pL.R = p.R.cast<LD>();
    pL.t = p.t.cast<LD>();
    w.se3_log = std::max(w.se3_log, rel(se3::log<float>(p), se3::log<LD>(pL)));
  }
  return w;
}

TEST(Float, LieLayerAgainstLongDouble) {
  // Angles from 1e-6 rad to 3 rad, then up to pi (the log's conditioning there is 1/(pi - t)).
  const Worst a = measure(1e-6, 3.0, 20000), b = measure(3.0, 3.14159, 4000);
  std::printf(
      "FIGURE float_lie angles [1e-6, 3] exp %.2e log %.2e Jl %.2e Jlinv %.2e se3_exp %.2e se3_log %.2e "
      "se3_Jl %.2e se3_Jlinv %.2e\n",
      a.exp, a.log, a.jl, a.jlinv, a.se3_exp, a.se3_log, a.se3_jl, a.se3_jlinv);
  std::printf(
      "FIGURE float_lie angles [3, pi] exp %.2e log %.2e Jl %.2e Jlinv %.2e se3_exp %.2e se3_log %.2e "
      "se3_Jl %.2e se3_Jlinv %.2e\n",
      b.exp, b.log, b.jl, b.jlinv, b.se3_exp, b.se3_log, b.se3_jl, b.se3_jlinv);
  // Bounds: the measured worst (docs/embedded.md) with a factor ~3 of margin; float's eps is 6e-8.
  EXPECT_LT(a.exp, 5e-7);
  EXPECT_LT(a.jl, 5e-7);
  EXPECT_LT(a.jlinv, 5e-7);
  EXPECT_LT(a.log, 2e-6);
  EXPECT_LT(a.se3_exp, 1e-6);
  EXPECT_LT(a.se3_jl, 1e-6);
  EXPECT_LT(a.se3_jlinv, 2e-6);
  EXPECT_LT(a.se3_log, 1e-5);
  EXPECT_LT(b.exp, 5e-7);
  EXPECT_LT(b.jl, 5e-7);
  EXPECT_LT(b.log, 1e-4);
}

TEST(Float, SwitchPointsAreChosenForFloat) {
  // With double's switch (t = 0.5) float's closed form of (2t - 3 sin t + t cos t)/(2 t^5) loses ~4e-4; the
  // float switch (3.5) keeps the series there. Worst relative error of the SE(3) Jacobian's Q block near
  // t = 0.5, with the library's float path, is that of the series.
  const Vec3<float> th(0.5f, 0.f, 0.f), rho(1.f, 2.f, 3.f);
  Vec6<float> xi;
  xi << th, rho;
  EXPECT_LT(rel(se3::left_jacobian<float>(xi), se3::left_jacobian<LD>(xi.cast<LD>())), 1e-6);
  const float t2 = 0.25f, h = 0.25f, sinch = std::sin(h) / h, b = sinch * sinch / 2;
  const float c1 = (1 - sinch * std::cos(h)) / t2, c3_closed = (3 * c1 - b) / (2 * t2);
  const LD T = 0.5L, c3 = (2 * T - 3 * std::sin(T) + T * std::cos(T)) / (2 * std::pow(T, 5));
  EXPECT_GT(std::abs(c3_closed - c3) / c3, 1e-5);  // why float switches later
  EXPECT_LT(std::abs(lie_detail::coeff_c3<float>(t2, b, c1) - c3) / c3, 3e-7);
}

template <class S>
using Flight = sim::FlightLoop<S, gravity::Degree2<S>>;

template <class S>
Flight<S> make_flight(const sim::ClosedLoopConfig<gravity::Degree2<double>>& c, const State<double>& x0_hat) {
  typename Flight<S>::Model m;
  m.body.mass = S(c.body.mass);
  m.body.J = c.body.J.cast<S>();
  const auto& d = c.field;
  m.field = sim::Domain<gravity::Degree2<S>>(
      gravity::Degree2<S>(S(d.mu()), S(-0.0279809), S(0.0051688), S(282.5)), true);
  m.spin_rate = S(c.spin_rate);
  State<S> x;
  x.R = x0_hat.R.cast<S>();
  x.r = x0_hat.r.cast<S>();
  x.omega = x0_hat.omega.cast<S>();
  x.v = x0_hat.v.cast<S>();
  auto dsq = [](const filter::Vec12<double>& s) {
    return filter::Mat12<S>(s.cwiseAbs2().cast<S>().asDiagonal());
  };
  const auto& hd = std::get<guidance::Hover<double>>(c.guidance);
  guidance::Hover<S> h;
  h.point = hd.point.cast<S>();
  h.spin_rate = S(hd.spin_rate);
  h.attitude = hd.attitude.cast<S>();
  control::TrackingGains<S> g;
  g.k11 = S(c.gains.k11);
  g.k12 = S(c.gains.k12);
  g.k21 = S(c.gains.k21);
  g.k22 = S(c.gains.k22);
  g.kappa = S(c.gains.kappa);
  return Flight<S>(m, x, dsq(c.P0_sigma), dsq(c.Q_sigma), dsq(c.R_sigma), h, g, control::TrackingOptions<S>{},
                   S(c.filter_dt));
}

struct Figures {
  double pos_err = 0, att_err = 0, track_rms = 0, nees = 0, track_final = 0;
  int nonfinite = 0;
};

/// The Bennu hover with the flight loop in S; truth and sensors in double (C interface simulator).
template <class S>
Figures fly(double duration) {
  const auto c =
      tse3gnc_test::bennu_hover(duration, gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5));
  tse3gnc_sim_config sc{};
  sc.body.field = TSE3GNC_FIELD_DEGREE2;
  sc.body.mu = 5.2;
  sc.body.c20 = -0.0279809;
  sc.body.c22 = 0.0051688;
  sc.body.r_ref = 282.5;
  sc.body.spin_rate = c.spin_rate;
  sc.spacecraft.mass = c.body.mass;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      sc.spacecraft.inertia[3 * a + b] = c.body.J(a, b);
      sc.x0.R[3 * a + b] = c.x0.R(a, b);
    }
    sc.x0.r[a] = c.x0.r(a);
    sc.x0.omega[a] = c.x0.omega(a);
    sc.x0.v[a] = c.x0.v(a);
  }
  sc.truth_dt = c.truth_dt;
  sc.dt = c.filter_dt;
  for (int i = 0; i < 12; ++i) {
    sc.P0_sigma[i] = c.P0_sigma(i);
    sc.Q_sigma[i] = c.Q_sigma(i);
    sc.R_sigma[i] = c.R_sigma(i);
  }
  sc.seed = c.seed;
  std::vector<unsigned char> buf(tse3gnc_sim_size());
  tse3gnc_sim* sim = tse3gnc_sim_init(buf.data(), buf.size(), &sc, nullptr);
  EXPECT_NE(sim, nullptr);
  tse3gnc_state s0;
  tse3gnc_sim_initial_estimate(sim, &s0);
  auto to_state = [](const tse3gnc_state& s) {
    State<double> x;
    x.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.R);
    x.r = Vec3<double>(s.r[0], s.r[1], s.r[2]);
    x.omega = Vec3<double>(s.omega[0], s.omega[1], s.omega[2]);
    x.v = Vec3<double>(s.v[0], s.v[1], s.v[2]);
    return x;
  };
  Flight<S> fl = make_flight<S>(c, to_state(s0));
  const int steps = static_cast<int>(std::floor(duration / c.filter_dt + 1e-9));
  Figures f;
  double track2 = 0, nees = 0;
  int n_track = 0, n_nees = 0;
  for (int k = 0; k <= steps; ++k) {
    double z[12];
    tse3gnc_sim_sense(sim, z);
    const auto out = fl.step(Eigen::Map<const Eigen::Matrix<double, 12, 1>>(z).cast<S>(), true);
    tse3gnc_state ts;
    tse3gnc_sim_truth(sim, &ts, nullptr);
    const State<double> x = to_state(ts);
    const State<S>& xh = fl.estimate();
    State<double> xhd;
    xhd.R = xh.R.template cast<double>();
    xhd.r = xh.r.template cast<double>();
    xhd.omega = xh.omega.template cast<double>();
    xhd.v = xh.v.template cast<double>();
    const filter::Vec12<double> e = filter::tse3_lift<double>(xhd, x);
    const filter::Mat12<double> P = fl.covariance().template cast<double>();
    Eigen::LLT<filter::Mat12<double>> llt(P);
    if (llt.info() == Eigen::Success && out.t >= 20) {
      nees += e.dot(llt.solve(e));
      ++n_nees;
    }
    const double track = (x.r - out.reference.r.template cast<double>()).norm();
    if (out.t >= duration / 2) {
      track2 += track * track;
      ++n_track;
    }
    f.track_final = track;
    f.pos_err = (x.r - xhd.r).norm();
    f.att_err = so3::angle_between<double>(x.R, xhd.R);
    if (!out.wrench.allFinite() || !xh.all_finite()) ++f.nonfinite;
    const Vec6<double> u = out.wrench.template cast<double>();
    if (k < steps) {
      EXPECT_EQ(tse3gnc_sim_advance(sim, u.data()), TSE3GNC_OK);
    }
  }
  f.track_rms = std::sqrt(track2 / std::max(n_track, 1));
  f.nees = nees / std::max(n_nees, 1);
  return f;
}

TEST(Float, BennuHoverFloatAgainstDouble) {
  const double T = 120.0;
  const Figures d = fly<double>(T), f = fly<float>(T);
  for (const auto& [name, x] : {std::pair{"double", d}, std::pair{"float", f}})
    std::printf(
        "FIGURE float_bennu %s T %.0f s pos_err %.3f m att_err %.3e rad track_final %.4f m "
        "track_rms_last_half %.4f m mean_nees %.2f nonfinite %d\n",
        name, T, x.pos_err, x.att_err, x.track_final, x.track_rms, x.nees, x.nonfinite);
  EXPECT_EQ(f.nonfinite, 0);
  // Float flies the hover: its estimate's error is at double's level and the filter stays consistent (mean
  // NEES of 12 dof within a wide band). The tracking errors are printed, not compared: with the paper's
  // noise the two closed loops are driven by different round-off into different noisy paths (measured at
  // 120 s: 57.6 m double, 123.7 m float RMS over the second half), so their difference is not a float limit.
  EXPECT_LT(f.pos_err, 3 * std::max(d.pos_err, 5.0));
  EXPECT_GT(f.nees, 3.0);
  EXPECT_LT(f.nees, 40.0);
}

TEST(Float, EachFilterAndTheTruthStepInstantiate) {
  // EKF and invariant EKF on the float model, and the LGVI truth step in float: a few steps stay finite and
  // follow the double result.
  using FieldF = sim::Domain<gravity::Degree2<float>>;
  using ModelF = filter::Tse3Model<float, FieldF>;
  ModelF m;
  m.field = FieldF(gravity::Degree2<float>(5.2f, -0.0279809f, 0.0051688f, 282.5f), true);
  m.body.mass = 60.f;
  State<float> x0;
  x0.r = Vec3<float>(1500.f, -1000.f, 500.f);
  x0.omega = Vec3<float>(0.01f, -0.02f, 0.03f);
  const filter::Mat12<float> I = filter::Mat12<float>::Identity();
  filter::Ekf<ModelF> ekf(m, x0, I, 1e-4f * I, I);
  filter::Iekf<ModelF> iekf(m, x0, I, 1e-4f * I, I);
  const Vec6<float> u = Vec6<float>::Zero();
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(ekf.predict(u, 0.1f), Status::ok);
    EXPECT_EQ(iekf.predict(u, 0.1f), Status::ok);
    const filter::Vec12<float> z = filter::measure<float>(m.measurement, ekf.state());
    EXPECT_NE(ekf.update(z).status, Status::rejected);
    EXPECT_NE(iekf.update(z).status, Status::rejected);
  }
  EXPECT_TRUE(ekf.state().all_finite());
  EXPECT_LT((ekf.state().r - iekf.state().r).norm(), 1e-2f);
  // LGVI in float vs double over 100 s of drift at 1500 m (1e4 steps).
  State<float> xf = x0;
  State<double> xd;
  xd.r = x0.r.cast<double>();
  xd.omega = x0.omega.cast<double>();
  const gravity::Degree2<double> fd(5.2, -0.0279809, 0.0051688, 282.5);
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(dynamics::lgvi_step<float>(m.body, m.field, 0.f, 0.01f * k, u, 0.01f, xf), Status::ok);
    ASSERT_EQ(dynamics::lgvi_step<double>(RigidBody<double>{60.0, Mat3<double>::Identity()}, fd, 0.0,
                                          0.01 * k, Vec6<double>::Zero(), 0.01, xd),
              Status::ok);
  }
  const double dr = (xf.r.cast<double>() - xd.r).norm();
  std::printf("FIGURE float_lgvi 1e4 steps of 0.01 s at 1.8 km: |r_float - r_double| %.3e m\n", dr);
  EXPECT_LT(dr, 1.0);
}

}  // namespace
