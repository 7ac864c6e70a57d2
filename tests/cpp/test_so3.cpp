// SO(3) property tests: hat/vee, exp/log round trips (theta = pi exactly included), Jacobians against
// central finite differences, J_l(theta) = J_r(-theta), inverse Jacobians, quaternions, projection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "test_random.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace {

using namespace tse3gnc;
using V3 = Vec3<double>;
using M3 = Mat3<double>;

double maxabs(const M3& A) {
  return A.cwiseAbs().maxCoeff();
}

// Angles for the edge cases: 0, tiny, both sides of every switch in conventions.hpp tol::, near pi, pi.
std::vector<double> edge_angles() {
  std::vector<double> t = {0.0, 1e-12, 1e-8, 1e-6, 1e-3, 0.1, 1.0, 2.0, 3.0, M_PI - 1e-6, M_PI - 1e-9};
  for (double s : {tol::exp_series, tol::jac_series, tol::jacinv_series, 2 * std::asin(tol::log_series)}) {
    t.push_back(std::nextafter(s, 0.0));
    t.push_back(s);
    t.push_back(std::nextafter(s, 1.0));
    t.push_back(s * (1 - 1e-6));
    t.push_back(s * (1 + 1e-6));
  }
  return t;
}

// Unit axes: the coordinate axes (both signs) and random ones (fixed seed).
std::vector<V3> axes(std::mt19937_64& rng, int n_random = 6) {
  std::vector<V3> a = {V3::UnitX(), V3::UnitY(), V3::UnitZ(), -V3::UnitX(), -V3::UnitY(), -V3::UnitZ()};
  std::normal_distribution<double> n01;
  for (int i = 0; i < n_random; ++i) a.push_back(tse3gnc_test::draw<3>(n01, rng).normalized());
  return a;
}

V3 random_vec(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n01;
  return scale * tse3gnc_test::draw<3>(n01, rng);
}

// Rodrigues with angle and axis written out: an independent reference for exp.
M3 rodrigues(const V3& theta) {
  const double t = theta.norm();
  if (t == 0) return M3::Identity();
  const M3 E = so3::hat<double>(V3(theta / t));
  return M3::Identity() + std::sin(t) * E + (1 - std::cos(t)) * E * E;
}

TEST(SO3, HatVee) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const V3 w = random_vec(rng), x = random_vec(rng);
    const M3 K = so3::hat<double>(w);
    EXPECT_LE((K + K.transpose()).norm(), 0.0);
    EXPECT_LE((K * x - w.cross(x)).norm(), 1e-15 * (1 + w.norm() * x.norm()));
    EXPECT_EQ(so3::vee<double>(K), w);
  }
}

TEST(SO3, ExpIsARotationAndMatchesRodrigues) {
  std::mt19937_64 rng(2);
  std::vector<double> t = edge_angles();
  for (double x : {M_PI, 4.0, 7.0, 12.5, 20.0, -20.0}) t.push_back(x);  // large vectors go into exp too
  for (double a : t)
    for (const V3& e : axes(rng)) {
      const V3 th = a * e;
      const M3 R = so3::exp<double>(th);
      EXPECT_LE(maxabs(R.transpose() * R - M3::Identity()), 2e-15) << a;
      EXPECT_NEAR(R.determinant(), 1.0, 2e-15) << a;
      EXPECT_LE(maxabs(R - rodrigues(th)), 1e-15) << a;
      EXPECT_LE((R * th - th).norm(), 1e-15 * (1 + th.norm())) << a;  // the axis is fixed
    }
}

TEST(SO3, ExpOfLargeVectorEqualsWrappedVector) {
  std::mt19937_64 rng(3);
  for (const V3& e : axes(rng)) {
    for (double a : {20.0, 9.0, -13.0}) {
      const double wrapped = std::remainder(a, 2 * M_PI);  // in [-pi, pi]
      EXPECT_LE(maxabs(so3::exp<double>(V3(a * e)) - so3::exp<double>(V3(wrapped * e))), 1e-14);
      const V3 back = so3::log<double>(so3::exp<double>(V3(a * e)));
      EXPECT_LE((back - std::abs(wrapped) * (wrapped < 0 ? -e : e)).norm(), 1e-14) << a;
    }
  }
}

TEST(SO3, LogOfExpIsIdentityBelowPi) {
  std::mt19937_64 rng(4);
  for (double a : edge_angles())
    for (const V3& e : axes(rng)) {
      const V3 th = a * e;
      const V3 back = so3::log<double>(so3::exp<double>(th));
      EXPECT_LE((back - th).norm(), 2e-15 * th.norm()) << a;  // relative (zero stays exactly zero)
    }
  std::uniform_real_distribution<double> u(0, M_PI - 1e-9);
  for (int i = 0; i < 2000; ++i) {
    const V3 axis = random_vec(rng).normalized();  // before the angle (see test_random.hpp)
    const V3 th = u(rng) * axis;
    EXPECT_LE((so3::log<double>(so3::exp<double>(th)) - th).norm(), 2e-15 * th.norm());
  }
}

TEST(SO3, ExpOfLogIsIdentityIncludingPi) {
  std::mt19937_64 rng(5);
  // theta = pi exactly: R = 2 e e^T - I, which exp(pi e) only approximates (sin(pi) != 0 in double).
  for (const V3& e : axes(rng, 20)) {
    const M3 R = 2 * e * e.transpose() - M3::Identity();
    const V3 th = so3::log<double>(R);
    EXPECT_NEAR(th.norm(), M_PI, 1e-15);
    EXPECT_NEAR(std::abs(th.normalized().dot(e)), 1.0, 1e-15);
    EXPECT_LE(maxabs(so3::exp<double>(th) - R), 1e-15);
    // and the rotation matrix built from the quaternion (0, e), exactly pi
    Eigen::Vector4d q(0, e(0), e(1), e(2));
    const M3 Rq = so3::from_quaternion<double>(q);
    EXPECT_LE(maxabs(so3::exp<double>(so3::log<double>(Rq)) - Rq), 1e-15);
  }
  // every rotation: random quaternions, and all edge angles
  std::normal_distribution<double> n01;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector4d q = tse3gnc_test::draw<4>(n01, rng).normalized();
    const M3 R = so3::from_quaternion<double>(q);
    EXPECT_LE(maxabs(so3::exp<double>(so3::log<double>(R)) - R), 2e-15);
    EXPECT_LE(so3::log<double>(R).norm(), M_PI);
  }
  for (double a : edge_angles())
    for (const V3& e : axes(rng)) {
      const M3 R = rodrigues(a * e);
      EXPECT_LE(maxabs(so3::exp<double>(so3::log<double>(R)) - R), 2e-15) << a;
    }
}

TEST(SO3, QuaternionRoundTrip) {
  std::mt19937_64 rng(6);
  for (double a : edge_angles())
    for (const V3& e : axes(rng)) {
      const M3 R = so3::exp<double>(V3(a * e));
      const Eigen::Vector4d q = so3::to_quaternion<double>(R);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
      EXPECT_GE(q(0), 0.0);
      EXPECT_LE(maxabs(so3::from_quaternion<double>(q) - R), 1e-15) << a;
      EXPECT_NEAR(q(0), std::cos(a / 2), 1e-15) << a;  // w = cos(theta/2)
    }
}

// so3::detail::scaled_quaternion selects the column of 4 q q^T with the largest diagonal entry (the first on
// ties) by conditional moves; the same selection written as an index into the 4x4 table must give the same
// bits, for random rotations, near 0 and pi (where two diagonal entries nearly tie) and for exact ties.
TEST(SO3, ScaledQuaternionSelectionIsBitIdenticalToTheIndexedTable) {
  auto indexed = [](const M3& R, double& dk) {
    const double d[4] = {1 + R(0, 0) + R(1, 1) + R(2, 2), 1 + R(0, 0) - R(1, 1) - R(2, 2),
                         1 - R(0, 0) + R(1, 1) - R(2, 2), 1 - R(0, 0) - R(1, 1) + R(2, 2)};
    const double s0 = R(2, 1) - R(1, 2), s1 = R(0, 2) - R(2, 0), s2 = R(1, 0) - R(0, 1);
    const double p0 = R(0, 1) + R(1, 0), p1 = R(0, 2) + R(2, 0), p2 = R(1, 2) + R(2, 1);
    const double col[4][4] = {{d[0], s0, s1, s2}, {s0, d[1], p0, p1}, {s1, p0, d[2], p2}, {s2, p1, p2, d[3]}};
    int k = 0;
    for (int i = 1; i < 4; ++i) k = d[i] > d[k] ? i : k;
    dk = d[k];
    return Eigen::Vector4d(col[k][0], col[k][1], col[k][2], col[k][3]);
  };
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n01;
  // Exact ties of the largest diagonal entries: a quarter turn about a coordinate axis (d_0 = d_k = 2).
  std::vector<M3> Rs = {M3::Identity(), M3(Eigen::Vector3d(1, -1, -1).asDiagonal()),
                        M3(Eigen::Vector3d(-1, -1, 1).asDiagonal())};
  for (int k = 0; k < 3; ++k) {
    M3 R = M3::Zero();
    R(k, k) = 1;
    R((k + 1) % 3, (k + 2) % 3) = -1;
    R((k + 2) % 3, (k + 1) % 3) = 1;
    Rs.push_back(R);
  }
  for (double a : edge_angles())
    for (const V3& e : axes(rng)) Rs.push_back(so3::exp<double>(V3(a * e)));
  for (int i = 0; i < 20000; ++i) Rs.push_back(so3::exp<double>(V3(tse3gnc_test::draw<3>(n01, rng))));
  for (const M3& R : Rs) {
    double dk = 0, dk_ref = 1;
    const Eigen::Vector4d c = so3::detail::scaled_quaternion<double>(R, dk);
    const Eigen::Vector4d c_ref = indexed(R, dk_ref);
    ASSERT_EQ(std::memcmp(&dk, &dk_ref, sizeof dk), 0) << R;
    ASSERT_EQ(std::memcmp(c.data(), c_ref.data(), sizeof(double) * 4), 0) << R;
  }
}

// Central differences of theta -> exp(theta): left, vee(log(exp(theta + h e_i) exp(theta)^T)) / (2h) over
// +-h, must equal J_l e_i; right, vee(log(exp(theta)^T exp(theta + h e_i))) must equal J_r e_i.
M3 fd_jacobian(const V3& th, bool left) {
  const double h = 1e-6;
  const M3 R0 = so3::exp<double>(th);
  M3 J;
  for (int i = 0; i < 3; ++i) {
    const V3 d = h * V3::Unit(i);
    const M3 Rp = so3::exp<double>(V3(th + d)), Rm = so3::exp<double>(V3(th - d));
    const V3 lp = left ? so3::log<double>(Rp * R0.transpose()) : so3::log<double>(R0.transpose() * Rp);
    const V3 lm = left ? so3::log<double>(Rm * R0.transpose()) : so3::log<double>(R0.transpose() * Rm);
    J.col(i) = (lp - lm) / (2 * h);
  }
  return J;
}

TEST(SO3, JacobiansAgainstFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::vector<double> t = edge_angles();
  t.push_back(M_PI);
  t.push_back(20.0);
  for (double a : t)
    for (const V3& e : axes(rng, 3)) {
      const V3 th = a * e;
      EXPECT_LE(maxabs(so3::left_jacobian<double>(th) - fd_jacobian(th, true)), 2e-9) << a;
      EXPECT_LE(maxabs(so3::right_jacobian<double>(th) - fd_jacobian(th, false)), 2e-9) << a;
    }
}

TEST(SO3, JacobianIdentities) {
  std::mt19937_64 rng(8);
  std::vector<double> t = edge_angles();
  t.push_back(M_PI);
  for (double a : t)
    for (const V3& e : axes(rng)) {
      const V3 th = a * e;
      const M3 Jl = so3::left_jacobian<double>(th), Jr = so3::right_jacobian<double>(th);
      EXPECT_EQ(Jl, so3::right_jacobian<double>(V3(-th)));
      EXPECT_EQ(Jr, so3::left_jacobian<double>(V3(-th)));
      EXPECT_LE(maxabs(Jl - so3::exp<double>(th) * Jr), 1e-15) << a;  // J_l = R J_r
      EXPECT_LE((Jl * th - th).norm(), 1e-15 * (1 + a)) << a;         // J theta = theta
      EXPECT_LE(maxabs(Jl * so3::left_jacobian_inv<double>(th) - M3::Identity()), 1e-15) << a;
      EXPECT_LE(maxabs(so3::left_jacobian_inv<double>(th) * Jl - M3::Identity()), 1e-15) << a;
      EXPECT_LE(maxabs(Jr * so3::right_jacobian_inv<double>(th) - M3::Identity()), 1e-15) << a;
      EXPECT_EQ(so3::left_jacobian_inv<double>(th), so3::right_jacobian_inv<double>(V3(-th)));
      // the series definition sum_n K^n/(n+1)!, summed in double
      const M3 K = so3::hat<double>(th);
      M3 term = M3::Identity(), sum = M3::Identity();
      for (int n = 1; n < 40; ++n) {
        term = term * K / double(n + 1);
        sum += term;
      }
      EXPECT_LE(maxabs(Jl - sum), 2e-15) << a;
    }
}

TEST(SO3, ProjectAndAngleBetween) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n01;
  for (int i = 0; i < 200; ++i) {
    const M3 R = so3::exp<double>(random_vec(rng));
    M3 noise;
    for (int k = 0; k < 9; ++k) noise(k) = 1e-6 * n01(rng);
    const M3 P = so3::project<double>(R + noise);
    EXPECT_LE(maxabs(P.transpose() * P - M3::Identity()), 1e-15);
    EXPECT_LE(maxabs(P - R), 1e-5);
    const V3 d = random_vec(rng, 0.5);
    EXPECT_NEAR(so3::angle_between<double>(R, R * so3::exp<double>(d)), d.norm(), 1e-14);
  }
}

TEST(SO3, OtherScalarTypes) {
  // Templated on the scalar: float and long double instantiate and agree with double.
  const Vec3<float> tf(0.3f, -0.2f, 0.9f);
  const Vec3<long double> tl(0.3L, -0.2L, 0.9L);
  EXPECT_LE((so3::log<float>(so3::exp<float>(tf)) - tf).norm(), 1e-6f);
  // long double is x87's 80 bits on x86-64 and IEEE quad on aarch64, but only double on 32-bit ARM.
  const long double tol_ld = std::max(1e-18L, 10 * std::numeric_limits<long double>::epsilon());
  EXPECT_LE((so3::log<long double>(so3::exp<long double>(tl)) - tl).norm(), tol_ld);
  EXPECT_LE((so3::left_jacobian<float>(tf) * so3::left_jacobian_inv<float>(tf) - Mat3<float>::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-6f);
}

}  // namespace
