// The filter contract, one typed suite for every filter on the TSE(3) model (Ukf, Ekf, Iekf): status codes,
// non-finite input rejected with the state untouched, gating as a whole and per group, no heap allocation
// over 1000 steps, NIS NaN when the measurement cannot be evaluated, and the grouped measurement update
// (filter_core.hpp) against the joint one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "filter_fixture.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/ukf.hpp"

namespace {

/// k position fixes r_m = r + n (in N), k groups of 3 rows, each active or not. Its Jacobian in the error
/// coordinates of all three models is [0 R 0 0]: both retractions move r by R rho to first order.
template <int K>
struct PositionFixes {
  static constexpr int M = 3 * K, group = 3;
  using V3 = Eigen::Matrix<double, 3, 1>;
  double sigma = 5.0;
  double gate = 0.0;
  bool on[K];
  PositionFixes() {
    for (bool& b : on) b = true;
  }
  bool active(int g) const noexcept { return on[g]; }
  template <class Mo>
  V3 predict(const Mo&, const State<double>& x, int) const noexcept {
    return x.r;
  }
  template <class Mo>
  V3 residual(const Mo&, const V3& z, const V3& z_hat, int) const noexcept {
    return z - z_hat;
  }
  template <class Mo>
  Eigen::Matrix3d noise(const Mo&, const V3&, int) const noexcept {
    return sigma * sigma * Eigen::Matrix3d::Identity();
  }
  double group_gate() const noexcept { return gate; }
  template <class Mo>
  Eigen::Matrix<double, 3, 12> jacobian(const Mo&, const State<double>& x, int) const noexcept {
    Eigen::Matrix<double, 3, 12> H = Eigen::Matrix<double, 3, 12>::Zero();
    H.block<3, 3>(0, 3) = x.R;
    return H;
  }
};

template <class F>
class FilterContract : public ::testing::Test {
 protected:
  F make() const {
    return F(bennu_model(), bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
             diag_var(0.02, 5, 0.01, 0.05));
  }
  Vec12<double> z_true() const { return filter::measure(Measurement::pose, bennu_x0()); }
};

using Filters = ::testing::Types<filter::Ukf<Model>, filter::Ekf<Model>, filter::Iekf<Model>>;
TYPED_TEST_SUITE(FilterContract, Filters, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(FilterContract, NonFiniteOrInvalidInputIsRejectedWithTheStateUntouched) {
  TypeParam f = this->make();
  ASSERT_EQ(f.predict(Vec6<double>::Zero(), 0.1), Status::ok);
  const auto x = f.state();
  const Mat12<double> P = f.covariance();
  const double t = f.time(), nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  Vec6<double> u_nan = Vec6<double>::Zero();
  u_nan(4) = nan;
  EXPECT_EQ(f.predict(u_nan, 0.1), Status::non_finite_input);
  EXPECT_EQ(f.predict(Vec6<double>::Zero(), nan), Status::non_finite_input);
  EXPECT_EQ(f.predict(Vec6<double>::Zero(), inf), Status::non_finite_input);
  EXPECT_EQ(f.predict(Vec6<double>::Zero(), 0.0), Status::invalid_argument);
  EXPECT_EQ(f.predict(Vec6<double>::Zero(), -1.0), Status::invalid_argument);
  Vec12<double> z = this->z_true();
  z(7) = inf;
  const auto r = f.update(z);
  EXPECT_EQ(r.status, Status::non_finite_input);
  EXPECT_TRUE(std::isnan(r.nis)) << "an unevaluable measurement has NIS NaN, not 0";
  EXPECT_EQ(r.dof, 0);
  // Bit for bit: nothing moved.
  EXPECT_EQ(f.state().R, x.R);
  EXPECT_EQ(f.state().r, x.r);
  EXPECT_EQ(f.state().omega, x.omega);
  EXPECT_EQ(f.state().v, x.v);
  EXPECT_EQ(f.covariance(), P);
  EXPECT_EQ(f.time(), t);
}

TYPED_TEST(FilterContract, AnOutlierIsGatedWithItsNisAndAGoodMeasurementPasses) {
  TypeParam f = this->make();
  ASSERT_EQ(f.predict(Vec6<double>::Zero(), 0.1), Status::ok);
  const double gate = filter::chi2_quantile(0.9999, 12);
  f.set_gate(gate);
  const auto x = f.state();
  const Mat12<double> P = f.covariance();
  Vec12<double> z = filter::measure(Measurement::pose, x);
  z.segment<3>(3) += Vec3<double>(400, -300, 200);  // ~ 20 sigma in position
  const auto bad = f.update(z);
  EXPECT_EQ(bad.status, Status::gated);
  EXPECT_GT(bad.nis, gate);
  EXPECT_TRUE(std::isfinite(bad.nis));
  EXPECT_EQ(bad.dof, 12);
  EXPECT_EQ(f.state().r, x.r);
  EXPECT_EQ(f.covariance(), P);
  const auto good = f.update(filter::measure(Measurement::pose, x));
  EXPECT_TRUE(good.status == Status::ok || good.status == Status::repaired) << to_string(good.status);
  EXPECT_LT(good.nis, gate);
  EXPECT_EQ(good.dof, 12);
}

TYPED_TEST(FilterContract, RejectedStepsKeepTheStateAndResetRepairs) {
  TypeParam f = this->make();
  // A finite but absurd innovation (found by the hypothesis suite): gated, the NIS +inf or large, never NaN.
  f.set_gate(filter::chi2_quantile(0.9999, 12));
  Vec12<double> absurd = this->z_true();
  absurd(4) = 1e308;  // position and velocity rows (an absurd rotation vector gives a NaN residual: rejected)
  absurd(10) = -1e308;
  const auto ra = f.update(absurd);
  EXPECT_EQ(ra.status, Status::gated);
  EXPECT_FALSE(std::isnan(ra.nis));
  // Propagating into the body: rejected, nothing changes (time included).
  State<double> inside = f.state();
  inside.r = Vec3<double>(10, 0, 0);
  f.reset(inside, f.covariance(), 5.0);
  const Mat12<double> P = f.covariance();
  EXPECT_EQ(f.predict(Vec6<double>::Zero(), 0.1), Status::rejected);
  EXPECT_EQ(f.time(), 5.0);
  EXPECT_EQ(f.state().r, inside.r);
  EXPECT_EQ(f.covariance(), P);
  // A non-SPD P is repaired at reset.
  Mat12<double> bad = Mat12<double>::Identity();
  bad(0, 0) = -1;
  f.reset(bennu_x0(), bad, 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat12<double>>(f.covariance()).eigenvalues().minCoeff(), 0.0);
}

/// The same filter on the runtime-selected field (gravity::Model, a std::variant, as the bindings use it),
/// the se3_log measurement with a bias, and 5 LGVI substeps.
template <class F>
struct OnVariantModel;
template <template <class> class Fi, class Mo>
struct OnVariantModel<Fi<Mo>> {
  using VModel = filter::Tse3Model<double, gravity::Model<double>>;
  using type = Fi<VModel>;
  static VModel model() {
    const Model base = bennu_model(Measurement::se3_log);
    VModel vm;
    vm.body = base.body;
    vm.field = gravity::Model<double>(base.field);
    vm.spin_rate = base.spin_rate;
    vm.measurement = Measurement::se3_log;
    vm.substeps = 5;
    vm.method = dynamics::Method::lgvi;
    vm.bias(4) = 1.0;
    return vm;
  }
};

TYPED_TEST(FilterContract, NoHeapAllocationOver1000Steps) {
  using V = OnVariantModel<TypeParam>;
  typename V::type fv(V::model(), bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
                      diag_var(0.02, 5, 0.01, 0.05));
  fv.set_gate(30);
  const Vec12<double> zv = V::model().predict_measurement(bennu_x0());
  TypeParam f = this->make();
  PositionFixes<2> fixes;
  const Vec12<double> z = this->z_true();
  const Eigen::Matrix<double, 6, 1> zf =
      (Eigen::Matrix<double, 6, 1>() << z.segment<3>(3), z.segment<3>(3)).finished();
  const long before = tse3gnc_test::allocations();
  for (int k = 0; k < 1000; ++k) {
    f.predict(Vec6<double>::Zero(), 0.1);
    f.update(z);
    if (k % 10 == 0) f.update(fixes, zf);
    fv.predict(Vec6<double>::Zero(), 0.1);
    fv.update(zv);
  }
  const long after = tse3gnc_test::allocations();
  EXPECT_EQ(after - before, 0);
  auto* p = new std::vector<double>(100);  // the counter counts (so the zero above can fail)
  EXPECT_GT(tse3gnc_test::allocations(), after);
  delete p;
}

TYPED_TEST(FilterContract, GroupsAreGatedOneByOneAndInactiveOnesIgnored) {
  TypeParam f = this->make();
  ASSERT_EQ(f.predict(Vec6<double>::Zero(), 0.1), Status::ok);
  PositionFixes<3> fixes;
  fixes.gate = filter::chi2_quantile(0.9999, 3);
  const Vec3<double> r = f.state().r;
  Eigen::Matrix<double, 9, 1> z;
  z << r + Vec3<double>(1, -2, 0.5), r + Vec3<double>(900, 0, 0), r + Vec3<double>(-1, 1, 2);
  // Group 1 is a gross outlier: dropped on its own; groups 0 and 2 are used.
  TypeParam g = f;
  const auto res = g.update(fixes, z);
  EXPECT_TRUE(res.status == Status::ok || res.status == Status::repaired) << to_string(res.status);
  EXPECT_EQ(res.gated_groups, 1);
  EXPECT_EQ(res.dof, 6);
  EXPECT_NE(g.state().r, r);
  EXPECT_GT(res.residual.template segment<3>(3).norm(), 800) << "a gated group's innovation is reported";
  // The same with group 1 inactive (and NaN in its rows, which an inactive group may hold) gives the same.
  PositionFixes<3> two = fixes;
  two.on[1] = false;
  Eigen::Matrix<double, 9, 1> zn = z;
  zn.segment<3>(3).setConstant(std::numeric_limits<double>::quiet_NaN());
  TypeParam h = f;
  const auto res2 = h.update(two, zn);
  EXPECT_EQ(res2.gated_groups, 0);
  EXPECT_EQ(res2.dof, 6);
  EXPECT_DOUBLE_EQ(res2.nis, res.nis);
  EXPECT_LT((h.state().r - g.state().r).norm(), 1e-9);
  EXPECT_LT((h.covariance() - g.covariance()).norm(), 1e-9 * g.covariance().norm());
  // Every group gated: the update is gated as a whole, state untouched.
  Eigen::Matrix<double, 9, 1> far = z;
  far.segment<3>(0) += Vec3<double>(0, 900, 0);
  far.segment<3>(6) += Vec3<double>(0, 0, 900);
  TypeParam k = f;
  const auto res3 = k.update(fixes, far);
  EXPECT_EQ(res3.status, Status::gated);
  EXPECT_EQ(res3.gated_groups, 3);
  EXPECT_EQ(k.state().r, f.state().r);
  // No group active: nothing to do, NIS NaN with 0 degrees of freedom.
  PositionFixes<3> none;
  for (bool& b : none.on) b = false;
  const auto res4 = k.update(none, z);
  EXPECT_EQ(res4.status, Status::ok);
  EXPECT_EQ(res4.dof, 0);
  EXPECT_TRUE(std::isnan(res4.nis));
}

TYPED_TEST(FilterContract, SequentialGroupsEqualOneJointFixToFirstOrder) {
  // Two fixes of sigma s in sequence carry the information of one fix of sigma s / sqrt(2) (linear,
  // independent); the measurement Jacobian moves with the estimate between them, so equal to first order.
  TypeParam f = this->make();
  ASSERT_EQ(f.predict(Vec6<double>::Zero(), 0.1), Status::ok);
  const Vec3<double> r = f.state().r, d(3, -4, 2);
  PositionFixes<2> two;
  PositionFixes<1> one;
  one.sigma = two.sigma / std::sqrt(2.0);
  Eigen::Matrix<double, 6, 1> z2;
  z2 << r + d, r + d;
  TypeParam a = f, b = f;
  const auto ra = a.update(two, z2);
  const auto rb = b.update(one, Vec3<double>(r + d));
  EXPECT_EQ(ra.dof, 6);
  EXPECT_EQ(rb.dof, 3);
  const Vec12<double> dx = a.model().lift(b.state(), a.state());
  const Vec12<double> sd = b.covariance().diagonal().cwiseSqrt();
  EXPECT_LT(dx.cwiseQuotient(sd).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT(normalized_diff(a.covariance(), b.covariance()), 2e-3);
}

}  // namespace
