// The batched sigma-point propagation (simd/pack.hpp, dynamics/propagate_batch.hpp, the Tse3Model's
// propagate_points hook used by ukf.hpp) against the scalar path it replaces: lane for lane the same
// states, the same filter (state and P) over 1000 steps, per-lane branches (small-angle series in some
// lanes, closed forms in others), failures of one lane, the runtime-selected field, no heap allocation;
// at 4 lanes (simd::kLanes) and at 8 (the lane count is the model's template parameter; 8 fills an AVX-512
// register), both in every build.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "filter_fixture.hpp"
#include "test_scale.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/ukf.hpp"

namespace {

/// max_i |a_i - b_i| / max(max_i |b_i|, tiny) over the entries of the rotation, position, rate and velocity.
double state_rel(const State<double>& a, const State<double>& b) {
  auto rel = [](const auto& x, const auto& y) {
    return (x - y).cwiseAbs().maxCoeff() / std::max(y.cwiseAbs().maxCoeff(), 1e-300);
  };
  return std::max({rel(a.R, b.R), rel(a.r, b.r), rel(a.omega, b.omega), rel(a.v, b.v)});
}

/// 24 sigma-point offsets of the UKF's size (alpha 1e-3 on the default P0) and some large ones.
void offsets(std::mt19937_64& rng, double scale, Vec12<double>* xi, int n) {
  const Mat12<double> P = diag_var(0.05, 20, 0.02, 0.1);
  for (int k = 0; k < n; ++k) xi[k] = scale * sample(rng, P);
}

TEST(UkfBatch, LanesGiveTheScalarStates) {
  std::mt19937_64 rng(1);
  Model m = bennu_model();
  for (int trial = 0; trial < 20; ++trial) {
    const State<double> x = trial == 0 ? bennu_x0() : random_state(rng, 3.0, 2000);
    Vec12<double> xi[24];
    offsets(rng, trial % 2 == 0 ? 3.5e-3 : 1.0, xi, 24);
    State<double> yb[24], ys[24];
    m.batched = true;
    const Status sb = m.propagate_points(x, xi, 24, Vec6<double>(0.01, 0, 0, 0, 0.1, 0), 12.3, 0.1, yb);
    m.batched = false;
    const Status ss = m.propagate_points(x, xi, 24, Vec6<double>(0.01, 0, 0, 0, 0.1, 0), 12.3, 0.1, ys);
    ASSERT_EQ(sb, Status::ok);
    ASSERT_EQ(ss, Status::ok);
    double worst = 0;
    for (int k = 0; k < 24; ++k) worst = std::max(worst, state_rel(yb[k], ys[k]));
    EXPECT_LE(worst, 1e-14) << "trial " << trial;
    // And the scalar path is the model's propagate() of the retracted point.
    Status st = Status::ok;
    const State<double> y5 = m.propagate(m.retract(x, xi[5]), Vec6<double>(0.01, 0, 0, 0, 0.1, 0),
                                         Vec12<double>::Zero(), 12.3, 0.1, st);
    EXPECT_EQ(state_rel(ys[5], y5), 0.0);
  }
}

TEST(UkfBatch, PerLaneBranchesAndOddCounts) {
  // A body at rest with sigma points that rotate in some lanes only: the small-angle series of exp and
  // its coefficients are taken lane by lane, as the scalar path takes them point by point. An odd count
  // leaves a partial last pack.
  Model m = bennu_model();
  m.substeps = 3;
  State<double> x = bennu_x0();
  x.omega.setZero();
  Vec12<double> xi[7];
  for (int k = 0; k < 7; ++k) {
    xi[k].setZero();
    xi[k](3 + k % 3) = 0.5 * (k + 1);                         // a position offset
    if (k % 2 == 1) xi[k](k % 3) = std::pow(10.0, -2.0 * k);  // 1e-2 ... 1e-10 rad
    if (k == 3) xi[k](6) = 0.7;                               // a rate: the stages rotate
  }
  State<double> yb[7], ys[7];
  m.batched = true;
  ASSERT_EQ(m.propagate_points(x, xi, 7, Vec6<double>::Zero(), 0.0, 0.1, yb), Status::ok);
  m.batched = false;
  ASSERT_EQ(m.propagate_points(x, xi, 7, Vec6<double>::Zero(), 0.0, 0.1, ys), Status::ok);
  for (int k = 0; k < 7; ++k) EXPECT_LE(state_rel(yb[k], ys[k]), 1e-14) << k;
}

TEST(UkfBatch, OneFailingLaneFailsTheBatch) {
  Model m = bennu_model();
  State<double> x = bennu_x0();
  Vec12<double> xi[8];
  for (auto& e : xi) e.setZero();
  xi[6].segment<3>(3) = -0.95 * (x.R.transpose() * x.r);  // r + R rho = 0.05 r: inside Bennu's sphere
  State<double> y[8];
  m.batched = true;
  EXPECT_EQ(m.propagate_points(x, xi, 8, Vec6<double>::Zero(), 0.0, 0.1, y), Status::inside_body);
  m.batched = false;
  EXPECT_EQ(m.propagate_points(x, xi, 8, Vec6<double>::Zero(), 0.0, 0.1, y), Status::inside_body);
}

/// Run the batched and the scalar filter side by side over `steps` steps of the same measurements of a
/// noisy truth; returns the largest relative differences of the state and of P (|dP|_max / |P|_max).
/// dP is the larger of |dP|_max / |P|_max, the normalized max |D^-1 dP D^-1| (D = sqrt(diag P)) and the
/// fixture's block-scaled relative difference: every entry of P is compared on its own scale too.
template <class F, int W>
void side_by_side(const filter::Tse3Model<double, F, W>& model, int steps, double& dx, double& dP) {
  using M = filter::Tse3Model<double, F, W>;
  std::mt19937_64 rng(7);
  const Mat12<double> P0 = diag_var(0.05, 20, 0.02, 0.1), Qn = diag_var(1e-3, 0.1, 1e-3, 1e-2),
                      Rn = diag_var(0.02, 5, 0.01, 0.05);
  M mb = model, ms = model;
  mb.batched = true;
  ms.batched = false;
  filter::Ukf<M> fb(mb, bennu_x0(), P0, Qn, Rn), fs(ms, bennu_x0(), P0, Qn, Rn);
  State<double> xt = mb.retract(bennu_x0(), sample(rng, P0));
  dx = dP = 0;
  for (int k = 0; k < steps; ++k) {
    Status st = Status::ok;
    xt = mb.propagate(xt, Vec6<double>::Zero(), sample(rng, Qn), 0.1 * k, 0.1, st);
    ASSERT_EQ(st, Status::ok);
    const Vec12<double> z = filter::measure_noisy(Measurement::pose, xt, sample(rng, Rn));
    const Status pb = fb.predict(Vec6<double>::Zero(), 0.1), ps = fs.predict(Vec6<double>::Zero(), 0.1);
    ASSERT_EQ(pb, ps);
    ASSERT_EQ(fb.update(z).status, fs.update(z).status);
    dx = std::max(dx, state_rel(fb.state(), fs.state()));
    const Mat12<double>&Pb = fb.covariance(), &Ps = fs.covariance();
    dP = std::max({dP, (Pb - Ps).cwiseAbs().maxCoeff() / Ps.cwiseAbs().maxCoeff(), normalized_diff(Pb, Ps),
                   scaled_rel(Pb, Ps)});
  }
}

TEST(UkfBatch, FilterEqualsTheScalarFilterOver1000Steps) {
  double dx = 0, dP = 0;
  side_by_side(bennu_model(), 1000, dx, dP);
  std::printf("batched vs scalar UKF, 1000 steps: state %.3g, P %.3g (relative)\n", dx, dP);
  EXPECT_LE(dx, 1e-12);
  EXPECT_LE(dP, 1e-12);
}

/// The fixture's model with packs of W lanes.
template <int W>
filter::Tse3Model<double, Field, W> with_lanes(const Model& m) {
  filter::Tse3Model<double, Field, W> out;
  out.body = m.body;
  out.field = m.field;
  out.spin_rate = m.spin_rate;
  out.method = m.method;
  out.substeps = m.substeps;
  out.measurement = m.measurement;
  return out;
}

TEST(UkfBatch, EightLanesGiveTheScalarStatesAndFilter) {
  // 24 points (3 packs) and 7 (one partial pack), propagated and measured, then the whole filter.
  std::mt19937_64 rng(3);
  auto m8 = with_lanes<8>(bennu_model());
  for (int trial = 0; trial < 6; ++trial) {
    const State<double> x = trial == 0 ? bennu_x0() : random_state(rng, 3.0, 2000);
    Vec12<double> xi[24];
    offsets(rng, trial % 2 == 0 ? 3.5e-3 : 1.0, xi, 24);
    for (int count : {24, 7}) {
      State<double> yb[24], ys[24];
      Vec12<double> zb[24], zs[24];
      const Vec12<double> z0 = m8.predict_measurement(x);
      m8.batched = true;
      ASSERT_EQ(m8.propagate_points(x, xi, count, Vec6<double>(0, 0.01, 0, 0.1, 0, 0), 4.5, 0.1, yb),
                Status::ok);
      m8.measurement_deviations(x, xi, count, z0, zb);
      m8.batched = false;
      ASSERT_EQ(m8.propagate_points(x, xi, count, Vec6<double>(0, 0.01, 0, 0.1, 0, 0), 4.5, 0.1, ys),
                Status::ok);
      m8.measurement_deviations(x, xi, count, z0, zs);
      double worst = 0;
      for (int k = 0; k < count; ++k) worst = std::max(worst, state_rel(yb[k], ys[k]));
      EXPECT_LE(worst, 1e-14) << "trial " << trial << ", " << count << " points";
      for (int k = 0; k < count; ++k) EXPECT_EQ(zb[k], zs[k]) << "trial " << trial << ", point " << k;
    }
  }
  double dx = 0, dP = 0;
  const long steps = tse3gnc_test::scaled("8-lane filter steps", 1000, 200);  // test_scale.hpp (ASan)
  side_by_side(m8, static_cast<int>(steps), dx, dP);
  std::printf("batched (8 lanes) vs scalar UKF, %ld steps: state %.3g, P %.3g (relative)\n", steps, dx, dP);
  EXPECT_LE(dx, 1e-12);
  EXPECT_LE(dP, 1e-12);
}

TEST(UkfBatch, RuntimeSelectedFieldIsBatchedToo) {
  filter::Tse3Model<double, gravity::Model<double>> m;
  const Model b = bennu_model();
  m.body = b.body;
  m.field = b.field;
  m.spin_rate = b.spin_rate;
  double dx = 0, dP = 0;
  side_by_side(m, 200, dx, dP);
  EXPECT_LE(dx, 1e-12);
  EXPECT_LE(dP, 1e-12);
  // It does take the batched path: the pack form exists for a Model holding a Degree2 field, not for
  // another field (which then takes the scalar path).
  dynamics::BatchDynamics<simd::kLanes, gravity::Model<double>> d;
  d.make(dynamics::Method::rkmk4, m.body, m.field);
  EXPECT_TRUE(d.ok);
  d.make(dynamics::Method::lgvi, m.body, m.field);
  EXPECT_FALSE(d.ok);
  d.make(dynamics::Method::rkmk4, m.body, gravity::Model<double>(gravity::PointMass<double>(5.2)));
  EXPECT_FALSE(d.ok);
}

/// Lanes of sinc_cosc of W-lane packs that differ from the double function, lane by lane (a pack holds
/// lanes in the series range, the closed form and past the reduction's range).
template <int W>
int sinc_cosc_differences(std::mt19937_64& rng) {
  using P = simd::Pack<W>;
  std::uniform_real_distribution<double> u(0, 1);
  int differ = 0;
  for (int i = 0; i < 4000; ++i) {
    P t2;
    for (int l = 0; l < W; ++l) {
      const double r = u(rng);
      t2.v[l] = i % 3 == 0 && r < 0.3 ? 1e-8 * r : (i % 7 == 0 && r > 0.9 ? 1e11 * r : 20 * r);
    }
    P a, b;
    lie_detail::sinc_cosc<P>(t2, a, b);
    for (int l = 0; l < W; ++l) {
      double as, bs;
      lie_detail::sinc_cosc<double>(t2.v[l], as, bs);
      differ += !(as == a.v[l] && bs == b.v[l]);
    }
  }
  return differ;
}

TEST(UkfBatch, SinCosAccurateAndLaneExact) {
  // lie_detail::sin_cos against long double sin/cos (an independent reference): within 1.5 ulp (the
  // reduction's rounding, 0.5 ulp of y, is not carried into the kernels; 0.74 ulp measured on |x| <= pi/4,
  // 1.48 ulp at most up to 6e4; at most 1 ulp from glibc), and sinc_cosc of a pack
  // against the double function lane by lane, with lanes in the series range, the closed form and past
  // the reduction's range mixed in one pack.
  std::mt19937_64 rng(11);
  double worst = 0;
  for (double range : {0.1, 1.0, 10.0, 1000.0, 60000.0}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 20000; ++i) {
      const double x = u(rng);
      double s, c;
      lie_detail::sin_cos(x, s, c);
      const long double ls = std::sin(static_cast<long double>(x)),
                        lc = std::cos(static_cast<long double>(x));
      // In units of the spacing of doubles at the result (1 ulp).
      worst = std::max(
          {worst,
           static_cast<double>(std::fabs(s - ls) /
                               (std::nextafter(std::fabs(double(ls)), 1e300) - std::fabs(double(ls)))),
           static_cast<double>(std::fabs(c - lc) /
                               (std::nextafter(std::fabs(double(lc)), 1e300) - std::fabs(double(lc))))});
    }
  }
  EXPECT_LE(worst, 1.5);
  EXPECT_EQ(sinc_cosc_differences<4>(rng), 0);
  EXPECT_EQ(sinc_cosc_differences<8>(rng), 0);
}

/// so3::log and se3::log of W-lane packs (the vectorised log_parts, simd/pack.hpp) against the double
/// functions, lane by lane and bit for bit: the number of differing lanes of `lanes` tried.
template <int W>
int pack_log_differences(int& lanes) {
  using P = simd::Pack<W>;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  int differ = 0;
  lanes = 0;
  for (int i = 0; i < 3000; ++i) {
    Mat3<P> R;
    Vec3<P> t;
    for (int l = 0; l < W; ++l) {
      Vec3<double> axis(g(rng), g(rng), g(rng));
      axis.normalize();
      const double r = u(rng);
      const double angle = i % 5 == 0 ? 1e-9 * r : (i % 5 == 1 ? 3.14159265358979 - 1e-6 * r : 3.2 * r);
      simd::set_lane(R, l, so3::exp<double>(Vec3<double>(angle * axis)));
      simd::set_lane(t, l, Vec3<double>(g(rng), 100 * g(rng), g(rng)));
    }
    const Vec3<P> w = so3::log<P>(R);
    const Vec6<P> xi = se3::log<P>(se3::Pose<P>{R, t});
    for (int l = 0; l < W; ++l, ++lanes) {
      const Mat3<double> Rl = simd::lane(R, l);
      differ += !(so3::log<double>(Rl) == simd::lane(w, l));
      differ += !(se3::log<double>(se3::Pose<double>{Rl, simd::lane(t, l)}) == simd::lane(xi, l));
    }
  }
  return differ;
}

TEST(UkfBatch, PackLogIsLaneExact) {
  // Random rotations, angles near 0 (the series lanes send the pack to the double path), near pi (every
  // column of Shepperd's selection) and rotations a quarter turn apart; 4 and 8 lanes.
  int lanes = 0;
  EXPECT_EQ(pack_log_differences<4>(lanes), 0) << "of " << lanes << " lanes";
  EXPECT_EQ(pack_log_differences<8>(lanes), 0) << "of " << lanes << " lanes";
}

TEST(UkfBatch, NoHeapAllocation) {
  const Mat12<double> P0 = diag_var(0.05, 20, 0.02, 0.1), Qn = diag_var(1e-3, 0.1, 1e-3, 1e-2),
                      Rn = diag_var(0.02, 5, 0.01, 0.05);
  filter::Ukf<Model> f(bennu_model(), bennu_x0(), P0, Qn, Rn);
  const Vec12<double> z = filter::measure(Measurement::pose, bennu_x0());
  EXPECT_EQ(allocations_over_steps(f, z, 20), 0);
  filter::Ukf<filter::Tse3Model<double, Field, 8>> f8(with_lanes<8>(bennu_model()), bennu_x0(), P0, Qn, Rn);
  EXPECT_EQ(allocations_over_steps(f8, z, 20), 0);
}

}  // namespace
