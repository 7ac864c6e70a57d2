// Star tracker and gyro: the noise statistics (the star tracker's larger noise about its boresight, the
// gyro's white noise and bias random walk) from many draws against the stated covariances, the fixed
// misalignment, the group residual through pi, and the Jacobians against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sensors_fixture.hpp"
#include "test_random.hpp"
#include "test_scale.hpp"
#include "tse3gnc/sensors/gyro.hpp"
#include "tse3gnc/sensors/star_tracker.hpp"

using namespace tse3gnc;
using V3 = Eigen::Vector3d;
using tse3gnc_test::draw;

namespace {

constexpr double kArcsec = 4.84813681109536e-6;

State<double> some_state(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(draw<3>(g, rng)));
  x.r = 800 * draw<3>(g, rng);
  x.omega = 0.01 * draw<3>(g, rng);
  x.v = 0.1 * draw<3>(g, rng);
  return x;
}

}  // namespace

TEST(StarTracker, NoiseIsLargerAboutTheBoresightAndMatchesTheCovariance) {
  sensors::StarTracker<double> st;
  st.R_ST = so3::exp<double>(Vec3<double>(0.3, -1.2, 0.5));
  st.sigma_cross = 3 * kArcsec;
  st.sigma_boresight = 25 * kArcsec;
  st.validate();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  const State<double> x = some_state(rng);
  const long n = tse3gnc_test::scaled("draws", 20000, 4000);
  Mat3<double> C_T = Mat3<double>::Zero(), C_S = Mat3<double>::Zero();
  for (long k = 0; k < n; ++k) {
    const Mat3<double> z = sensors::star_tracker_measure(st, x, Vec3<double>(draw<3>(g, rng)));
    const V3 y = sensors::star_tracker_residual(z, sensors::star_tracker_predict(st, x));
    C_T += y * y.transpose();
    // The same error as a rotation vector in S (R^T R_m = exp(e_S^)): about the boresight R_ST e_z.
    const V3 e_S = so3::log<double>(Mat3<double>(x.R.transpose() * z * st.R_ST.transpose()));
    C_S += e_S * e_S.transpose();
  }
  C_T /= static_cast<double>(n), C_S /= static_cast<double>(n);
  const Mat3<double> P = sensors::star_tracker_covariance(st);
  const double rel = 5 * std::sqrt(2.0 / static_cast<double>(n));  // 5 sigma of a sample variance
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(C_T(i, i), P(i, i), rel * P(i, i));
  EXPECT_NEAR(C_T(0, 1), 0, 5 * P(0, 0) / std::sqrt(static_cast<double>(n)));
  const V3 b_S = st.R_ST.col(2);
  EXPECT_NEAR(b_S.dot(C_S * b_S), P(2, 2), rel * P(2, 2));
  // Across the boresight, any unit direction u has u^T C u = sigma_cross^2.
  const V3 across = b_S.cross(V3(1, 2, 3)).normalized();
  EXPECT_NEAR(across.dot(C_S * across), P(0, 0), rel * P(0, 0) + 1e-3 * P(2, 2));
}

TEST(StarTracker, MisalignmentIsTheResidualWithoutNoiseAndTheResidualIsContinuousThroughPi) {
  sensors::StarTracker<double> st;
  st.R_ST = so3::exp<double>(Vec3<double>(0.0, 1.5707963, 0.0));
  st.misalignment = V3(20, -10, 60) * kArcsec;
  std::mt19937_64 rng(4);
  const State<double> x = some_state(rng);
  const V3 y = sensors::star_tracker_residual(sensors::star_tracker_measure(st, x, V3(V3::Zero())),
                                              sensors::star_tracker_predict(st, x));
  EXPECT_LT((y - st.misalignment).norm(), 1e-15);
  // Truth at 179.999 deg about z, predicted at -179.999 deg: 0.002 deg apart, not 360.
  State<double> a = x, b = x;
  const double t = 3.14159265358979323846 - 1.7e-5;
  a.R = so3::exp<double>(Vec3<double>(0, 0, t));
  b.R = so3::exp<double>(Vec3<double>(0, 0, -t));
  st.misalignment.setZero();
  const V3 r = sensors::star_tracker_residual(sensors::star_tracker_measure(st, a, V3(V3::Zero())),
                                              sensors::star_tracker_predict(st, b));
  EXPECT_NEAR(r.norm(), 2 * 1.7e-5, 1e-12);
}

TEST(StarTracker, JacobianMatchesCentralDifferences) {
  sensors::StarTracker<double> st;
  st.R_ST = so3::exp<double>(Vec3<double>(-0.7, 0.2, 2.1));
  std::mt19937_64 rng(9);
  for (int k = 0; k < 10; ++k) {
    const State<double> x = some_state(rng);
    const auto H = sensors::star_tracker_jacobian(st, x);
    const Mat3<double> z0 = sensors::star_tracker_predict(st, x);
    Eigen::Matrix<double, 3, 12> fd;
    for (int i = 0; i < 12; ++i) {
      filter::Vec12<double> e = filter::Vec12<double>::Zero();
      e(i) = 1e-6;
      fd.col(i) =
          (sensors::star_tracker_residual(sensors::star_tracker_predict(st, filter::tse3_retract(x, e)), z0) -
           sensors::star_tracker_residual(
               sensors::star_tracker_predict(st, filter::tse3_retract(x, filter::Vec12<double>(-e))), z0)) /
          2e-6;
    }
    EXPECT_LT((H - fd).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Gyro, WhiteNoiseAndBiasRandomWalkHaveTheStatedVariances) {
  sensors::Gyro<double> gy;
  gy.arw = 2e-5, gy.rrw = 3e-7;
  gy.validate();
  const double dt = 0.1;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  const State<double> x = some_state(rng);
  const long walks = tse3gnc_test::scaled("walks", 4000, 800);
  const int steps = 50;
  double s_noise = 0, s_bias = 0;
  const V3 b0(1e-4, -2e-4, 5e-5);
  for (long w = 0; w < walks; ++w) {
    V3 b = b0;
    for (int k = 0; k < steps; ++k) b = sensors::gyro_bias_step(gy, b, V3(draw<3>(g, rng)), dt);
    s_bias += (b - b0).squaredNorm();
    const V3 z = sensors::gyro_measure(gy, x, b, V3(draw<3>(g, rng)), dt);
    s_noise += (z - sensors::gyro_predict(x, b)).squaredNorm();
  }
  const double m = 3.0 * static_cast<double>(walks), rel = 5 * std::sqrt(2.0 / m);
  const double var_noise = sensors::gyro_covariance(gy, dt)(0, 0);
  EXPECT_DOUBLE_EQ(var_noise, gy.arw * gy.arw / dt);
  EXPECT_NEAR(s_noise / m, var_noise, rel * var_noise);
  // Bias random walk: after `steps` steps of F_b = I, Q_b = K^2 dt I the variance is steps * K^2 dt.
  const double var_bias = steps * sensors::gyro_bias_process_covariance(gy, dt)(0, 0);
  EXPECT_TRUE(sensors::gyro_bias_transition(gy, dt).isIdentity(0));
  EXPECT_DOUBLE_EQ(var_bias, steps * gy.rrw * gy.rrw * dt);
  EXPECT_NEAR(s_bias / m, var_bias, rel * var_bias);
}

TEST(Gyro, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(6);
  const State<double> x = some_state(rng);
  const V3 b(1e-4, 2e-4, -3e-4);
  Eigen::Matrix<double, 3, 12> fd;
  for (int i = 0; i < 12; ++i) {
    filter::Vec12<double> e = filter::Vec12<double>::Zero();
    e(i) = 1e-6;
    fd.col(i) = (sensors::gyro_predict(filter::tse3_retract(x, e), b) -
                 sensors::gyro_predict(filter::tse3_retract(x, filter::Vec12<double>(-e)), b)) /
                2e-6;
  }
  EXPECT_LT((sensors::gyro_jacobian(x) - fd).cwiseAbs().maxCoeff(), 1e-9);
  Mat3<double> fdb;
  for (int i = 0; i < 3; ++i)
    fdb.col(i) = (sensors::gyro_predict(x, V3(b + 1e-6 * V3::Unit(i))) -
                  sensors::gyro_predict(x, V3(b - 1e-6 * V3::Unit(i)))) /
                 2e-6;
  EXPECT_LT((sensors::gyro_bias_jacobian<double>() - fdb).cwiseAbs().maxCoeff(), 1e-9);
  sensors::Gyro<double> bad;
  bad.arw = -1;
  try {
    bad.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro.arw"), std::string::npos);
  }
}
