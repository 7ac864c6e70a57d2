// SE(3) property tests: group axioms, Ad(g) xi^ = g xi^ g^-1, ad as the Lie bracket, ad* = ad^T,
// exp/log round trips (theta = pi exactly included), Jacobians against central finite differences and
// against the series sum_n ad^n/(n+1)!, J_l(xi) = J_r(-xi), inverse Jacobians; random and edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "test_random.hpp"
#include "tse3gnc/lie/se3.hpp"

namespace {

using namespace tse3gnc;
using V3 = Vec3<double>;
using V6 = Vec6<double>;
using M3 = Mat3<double>;
using M4 = Mat4<double>;
using M6 = Mat6<double>;
using Pose = se3::Pose<double>;

template <class D>
double maxabs(const Eigen::MatrixBase<D>& A) {
  return A.cwiseAbs().maxCoeff();
}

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

V3 random_vec(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n01;
  return scale * tse3gnc_test::draw<3>(n01, rng);
}

// Tangent vectors at angle a: coordinate axes and random axes, rho random (unit scale).
std::vector<V6> tangents(double a, std::mt19937_64& rng, int n_random = 4) {
  std::vector<V6> out;
  for (int k = 0; k < 3 + n_random; ++k) {
    const V3 e = k < 3 ? V3(V3::Unit(k)) : V3(random_vec(rng).normalized());
    V6 xi;
    xi << a * e, random_vec(rng);
    out.push_back(xi);
  }
  return out;
}

Pose random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, M_PI);
  Pose g;
  const V3 axis = random_vec(rng).normalized();  // before the angle (see test_random.hpp)
  g.R = so3::exp<double>(V3(u(rng) * axis));
  g.t = random_vec(rng, 10.0);
  return g;
}

M4 mat(const Pose& g) {
  return g.matrix();
}

TEST(SE3, GroupAxioms) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 500; ++i) {
    const Pose a = random_pose(rng), b = random_pose(rng), c = random_pose(rng);
    const Pose e = Pose::identity();
    EXPECT_LE(maxabs(mat(a * e) - mat(a)), 0.0);
    EXPECT_LE(maxabs(mat(e * a) - mat(a)), 0.0);
    const double tol = 2e-15 * (1 + a.t.norm());  // translation round-off scales with |t|
    EXPECT_LE(maxabs(mat(a * a.inverse()) - M4::Identity()), tol);
    EXPECT_LE(maxabs(mat(a.inverse() * a) - M4::Identity()), tol);
    EXPECT_LE(maxabs(mat((a * b) * c) - mat(a * (b * c))), 1e-13);
    EXPECT_LE(maxabs(mat(a * b) - mat(a) * mat(b)), 1e-13);         // matches 4x4 matrix product
    EXPECT_LE(maxabs(mat(a.inverse()) - mat(a).inverse()), 1e-13);  // and the matrix inverse
    const V3 p = random_vec(rng);
    EXPECT_LE((a.act(p) - (mat(a) * p.homogeneous()).head<3>()).norm(), 1e-13);
    EXPECT_LE((a.act(b.act(p)) - (a * b).act(p)).norm(), 1e-13);
    EXPECT_LE(maxabs(mat(Pose::from_matrix(mat(a))) - mat(a)), 0.0);
  }
}

TEST(SE3, HatVee) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 100; ++i) {
    V6 xi;
    xi << random_vec(rng), random_vec(rng);
    EXPECT_EQ(se3::vee<double>(se3::hat<double>(xi)), xi);
    const M4 X = se3::hat<double>(xi);
    EXPECT_EQ(X.row(3), Eigen::RowVector4d::Zero());
    const V3 p = random_vec(rng);  // xi^ [p; 1] = Theta x p + rho
    EXPECT_LE(((X * p.homogeneous()).head<3>() - (xi.head<3>().cross(p) + xi.tail<3>())).norm(), 1e-14);
  }
}

TEST(SE3, AdjointConjugatesTheHat) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 300; ++i) {
    const Pose g = random_pose(rng), h = random_pose(rng);
    V6 xi;
    xi << random_vec(rng), random_vec(rng);
    const M6 A = se3::adjoint<double>(g);
    const V6 lhs = A * xi;
    const V6 rhs = se3::vee<double>(mat(g) * se3::hat<double>(xi) * mat(g.inverse()));
    EXPECT_LE((lhs - rhs).norm(), 1e-13 * (1 + xi.norm()));
    EXPECT_LE(maxabs(se3::adjoint<double>(g * h) - A * se3::adjoint<double>(h)), 1e-12);
    EXPECT_LE(maxabs(se3::adjoint<double>(g.inverse()) * A - M6::Identity()), 1e-13);
    // g exp(xi) g^-1 = exp(Ad_g xi)
    EXPECT_LE(maxabs(mat(g * se3::exp<double>(xi) * g.inverse()) - mat(se3::exp<double>(lhs))), 1e-12);
  }
}

TEST(SE3, AdIsTheLieBracketAndCoadItsTranspose) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 300; ++i) {
    V6 x, y, z;
    x << random_vec(rng), random_vec(rng);
    y << random_vec(rng), random_vec(rng);
    z << random_vec(rng), random_vec(rng);
    const M4 X = se3::hat<double>(x), Y = se3::hat<double>(y);
    EXPECT_LE((se3::ad<double>(x) * y - se3::vee<double>(X * Y - Y * X)).norm(),
              1e-14 * (1 + x.norm() * y.norm()));
    // antisymmetry and the Jacobi identity
    EXPECT_LE((se3::ad<double>(x) * y + se3::ad<double>(y) * x).norm(), 1e-14 * x.norm() * y.norm());
    const V6 jac = se3::ad<double>(x) * (se3::ad<double>(y) * z) +
                   se3::ad<double>(y) * (se3::ad<double>(z) * x) +
                   se3::ad<double>(z) * (se3::ad<double>(x) * y);
    EXPECT_LE(jac.norm(), 1e-13 * (1 + x.norm() * y.norm() * z.norm()));
    EXPECT_EQ(se3::coad<double>(x), M6(se3::ad<double>(x).transpose()));
    EXPECT_LE((se3::coad_apply<double>(x, y) - se3::coad<double>(x) * y).norm(),
              1e-14 * (1 + x.norm() * y.norm()));
    // ad*_V (I V) in Euler form (docs/design.md section 3): [J w x w; m v x w] for I = blockdiag(J, m I)
    const M3 J = M3(V3(4.97, 6.16, 8.37).asDiagonal());
    const double m = 60.0;
    V6 IV;
    IV << J * x.head<3>(), m * x.tail<3>();
    V6 euler;
    euler << (J * x.head<3>()).cross(x.head<3>()), m * x.tail<3>().cross(x.head<3>());
    EXPECT_LE((se3::coad_apply<double>(x, IV) - euler).norm(), 1e-12 * (1 + IV.norm() * x.norm()));
    // d/ds Ad_exp(s x) = ad_x Ad_exp(s x) at s = 0 (central difference)
    const double h = 1e-6;
    const M6 dAd = (se3::adjoint<double>(se3::exp<double>(V6(h * x))) -
                    se3::adjoint<double>(se3::exp<double>(V6(-h * x)))) /
                   (2 * h);
    EXPECT_LE(maxabs(dAd - se3::ad<double>(x)), 1e-8 * (1 + x.squaredNorm()));
  }
}

TEST(SE3, ExpMatchesSeriesAndOneParameterSubgroup) {
  std::mt19937_64 rng(15);
  std::vector<double> t = edge_angles();
  for (double x : {M_PI, 20.0}) t.push_back(x);
  for (double a : t)
    for (const V6& xi : tangents(a, rng)) {
      const Pose g = se3::exp<double>(xi);
      EXPECT_LE(maxabs(g.R.transpose() * g.R - M3::Identity()), 2e-15) << a;
      EXPECT_LE(maxabs(g.R - so3::exp<double>(V3(xi.head<3>()))), 0.0) << a;
      // translation = J_l(Theta) rho
      EXPECT_LE((g.t - so3::left_jacobian<double>(V3(xi.head<3>())) * xi.tail<3>()).norm(), 1e-14 * (1 + a))
          << a;
      // exp(xi) = exp(xi/2)^2 and exp(-xi) = exp(xi)^-1
      const Pose half = se3::exp<double>(V6(xi / 2));
      EXPECT_LE(maxabs(mat(half * half) - mat(g)), 1e-13 * (1 + a)) << a;
      EXPECT_LE(maxabs(mat(se3::exp<double>(V6(-xi))) - mat(g.inverse())), 1e-13 * (1 + a)) << a;
      if (a <= M_PI) {
        // the 4x4 matrix exponential by its power series (double, scaled by 2^-4 and squared back)
        const M4 X = se3::hat<double>(xi) / 16.0;
        M4 term = M4::Identity(), E = M4::Identity();
        for (int n = 1; n < 25; ++n) {
          term = term * X / double(n);
          E += term;
        }
        for (int k = 0; k < 4; ++k) E = E * E;
        EXPECT_LE(maxabs(E - mat(g)), 1e-14) << a;
      }
    }
}

TEST(SE3, LogOfExpIsIdentityBelowPi) {
  std::mt19937_64 rng(16);
  for (double a : edge_angles())
    for (const V6& xi : tangents(a, rng)) {
      const V6 back = se3::log<double>(se3::exp<double>(xi));
      EXPECT_LE((back.head<3>() - xi.head<3>()).norm(), 2e-15 * a) << a;
      EXPECT_LE((back.tail<3>() - xi.tail<3>()).norm(), 4e-15 * xi.tail<3>().norm()) << a;
    }
  std::uniform_real_distribution<double> u(0, M_PI - 1e-9);
  for (int i = 0; i < 2000; ++i) {
    V6 xi;
    const V3 axis = random_vec(rng).normalized();  // before the angle (see test_random.hpp)
    const double angle = u(rng);
    xi << angle * axis, random_vec(rng, 100.0);
    EXPECT_LE((se3::log<double>(se3::exp<double>(xi)) - xi).norm(), 4e-15 * xi.norm());
  }
}

TEST(SE3, ExpOfLogIsIdentityIncludingPi) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n01;
  // theta = pi exactly: R = 2 e e^T - I
  for (int k = 0; k < 23; ++k) {
    const V3 e = k < 3 ? V3(V3::Unit(k)) : V3(random_vec(rng).normalized());
    Pose g;
    g.R = 2 * e * e.transpose() - M3::Identity();
    g.t = random_vec(rng, 10.0);
    const V6 xi = se3::log<double>(g);
    EXPECT_NEAR(xi.head<3>().norm(), M_PI, 1e-15);
    EXPECT_LE(maxabs(mat(se3::exp<double>(xi)) - mat(g)), 2e-15 * (1 + g.t.norm()));
  }
  for (int i = 0; i < 2000; ++i) {
    Pose g;
    g.R = so3::from_quaternion<double>(tse3gnc_test::draw<4>(n01, rng).normalized());
    g.t = random_vec(rng, 10.0);
    EXPECT_LE(maxabs(mat(se3::exp<double>(se3::log<double>(g))) - mat(g)), 1e-13);
  }
}

// Central differences: left, vee(log(exp(xi + h e_i) exp(xi)^-1)) over +-h must equal J_l e_i;
// right, vee(log(exp(xi)^-1 exp(xi + h e_i))) must equal J_r e_i.
M6 fd_jacobian(const V6& xi, bool left) {
  const double h = 1e-6;
  const Pose g0 = se3::exp<double>(xi), g0i = g0.inverse();
  M6 J;
  for (int i = 0; i < 6; ++i) {
    const V6 d = h * V6::Unit(i);
    const Pose gp = se3::exp<double>(V6(xi + d)), gm = se3::exp<double>(V6(xi - d));
    const V6 lp = left ? se3::log<double>(gp * g0i) : se3::log<double>(g0i * gp);
    const V6 lm = left ? se3::log<double>(gm * g0i) : se3::log<double>(g0i * gm);
    J.col(i) = (lp - lm) / (2 * h);
  }
  return J;
}

M6 series_jacobian(const V6& xi) {
  const M6 A = se3::ad<double>(xi);
  M6 term = M6::Identity(), sum = M6::Identity();
  for (int n = 1; n < 60; ++n) {
    term = term * A / double(n + 1);
    sum += term;
  }
  return sum;
}

TEST(SE3, JacobiansAgainstFiniteDifferencesAndSeries) {
  std::mt19937_64 rng(18);
  std::vector<double> t = edge_angles();
  t.push_back(M_PI);
  for (double a : t)
    for (const V6& xi : tangents(a, rng, 2)) {
      const M6 Jl = se3::left_jacobian<double>(xi), Jr = se3::right_jacobian<double>(xi);
      EXPECT_LE(maxabs(Jl - fd_jacobian(xi, true)), 5e-9) << a;
      EXPECT_LE(maxabs(Jr - fd_jacobian(xi, false)), 5e-9) << a;
      EXPECT_LE(maxabs(Jl - series_jacobian(xi)), 1e-14) << a;
    }
  // 20 rad: the series needs more terms there, finite differences are fine
  for (const V6& xi : tangents(20.0, rng, 3)) {
    EXPECT_LE(maxabs(se3::left_jacobian<double>(xi) - fd_jacobian(xi, true)), 5e-8);
    EXPECT_LE(maxabs(se3::right_jacobian<double>(xi) - fd_jacobian(xi, false)), 5e-8);
  }
}

TEST(SE3, JacobianIdentities) {
  std::mt19937_64 rng(19);
  std::vector<double> t = edge_angles();
  t.push_back(M_PI);
  for (double a : t)
    for (const V6& xi : tangents(a, rng)) {
      const M6 Jl = se3::left_jacobian<double>(xi), Jr = se3::right_jacobian<double>(xi);
      EXPECT_EQ(Jl, se3::right_jacobian<double>(V6(-xi)));
      EXPECT_EQ(Jr, se3::left_jacobian<double>(V6(-xi)));
      EXPECT_EQ(se3::left_jacobian_inv<double>(xi), se3::right_jacobian_inv<double>(V6(-xi)));
      EXPECT_LE(maxabs(Jl - se3::adjoint<double>(se3::exp<double>(xi)) * Jr), 1e-14) << a;  // J_l = Ad J_r
      EXPECT_LE((Jl * xi - xi).norm(), 1e-14 * (1 + xi.norm())) << a;
      EXPECT_LE(maxabs(Jl * se3::left_jacobian_inv<double>(xi) - M6::Identity()), 1e-14) << a;
      EXPECT_LE(maxabs(se3::left_jacobian_inv<double>(xi) * Jl - M6::Identity()), 1e-14) << a;
      EXPECT_LE(maxabs(Jr * se3::right_jacobian_inv<double>(xi) - M6::Identity()), 1e-14) << a;
      EXPECT_LE(maxabs(Jl.topLeftCorner<3, 3>() - so3::left_jacobian<double>(V3(xi.head<3>()))), 0.0);
      EXPECT_LE(maxabs(Jl.topRightCorner<3, 3>()), 0.0);
    }
}

}  // namespace
