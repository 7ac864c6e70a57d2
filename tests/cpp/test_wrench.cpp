// The gravity wrench on the extended spacecraft: force and torque as the derivatives of the second-order
// potential energy (finite differences), against a brute-force sum over point masses, the paper's Eq. 18
// and Eq. 20 for a point-mass field, and the rotating-frame wrapper.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/lie/so3.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;
using namespace tse3gnc::dynamics;

namespace {

constexpr double kMu = 5.2;
constexpr double kA = 282.5, kB = 267.5, kC = 254.0;

RigidBody<double> spacecraft(double scale = 1.0) {
  RigidBody<double> b;
  b.mass = 60.0;
  b.J = scale * Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  return b;
}

const Mat3<double> kR = so3::exp<double>(Vec3<double>(0.4, -0.9, 0.3));

// Six masses m/6 at +-d_k e_k (in S) reproduce m and J: int rho_k^2 dm = (tr J)/2 - J_kk = 2 (m/6) d_k^2.
std::array<Vec3<double>, 6> six_points(const RigidBody<double>& b) {
  std::array<Vec3<double>, 6> p;
  for (int k = 0; k < 3; ++k) {
    const double s = b.J.trace() / 2 - b.J(k, k);
    const double d = std::sqrt(3 * s / b.mass);
    p[2 * k] = d * Vec3<double>::Unit(k);
    p[2 * k + 1] = -d * Vec3<double>::Unit(k);
  }
  return p;
}

template <class Field>
Vec6<double> brute_force(const Field& f, const RigidBody<double>& b, const Mat3<double>& R,
                         const Vec3<double>& r) {
  Vec3<double> F = Vec3<double>::Zero(), M = Vec3<double>::Zero();
  for (const auto& rho : six_points(b)) {
    const Vec3<double> dF = (b.mass / 6) * f.acceleration(Vec3<double>(r + R * rho));  // in B
    F += dF;
    M += rho.cross(R.transpose() * dF);  // in S, about the centre of mass
  }
  Vec6<double> w;
  w << M, R.transpose() * F;
  return w;
}

template <class Field>
void check_energy_derivatives(const Field& f, const RigidBody<double>& b, const Vec3<double>& r) {
  // Only the inertia-dependent part V_J = V + m U = 1/2 tr(H J_B) - tr(H) tr(J)/4 is differenced (V_J is 1e-7
  // of V, so differencing V itself would drown it in round-off).
  auto VJ = [&](const Mat3<double>& R, const Vec3<double>& x) {
    const Mat3<double> H = f.hessian(x);
    return (H.cwiseProduct(R * b.J * R.transpose())).sum() / 2 - H.trace() * b.J.trace() / 4;
  };
  EXPECT_NEAR(gravity_potential_energy<double>(f, b, kR, r), VJ(kR, r) - b.mass * f.potential(r),
              1e-15 * b.mass * f.potential(r));
  const Vec6<double> w = gravity_wrench<double>(f, b, kR, r);
  // Force: F_B - m a = -grad_x V_J.
  const Vec3<double> FJ = kR * w.tail<3>() - b.mass * f.acceleration(r);
  const double h = 1e-4 * r.norm();
  Vec3<double> FJ_fd, M_fd;
  for (int i = 0; i < 3; ++i) {
    Vec3<double> d = Vec3<double>::Zero();
    d(i) = h;
    FJ_fd(i) = -(VJ(kR, r + d) - VJ(kR, r - d)) / (2 * h);
    // Torque: M_S = -dV/dTheta for R -> R exp(Theta^).
    const double e = 1e-4;
    Vec3<double> th = Vec3<double>::Zero();
    th(i) = e;
    M_fd(i) = -(VJ(kR * so3::exp<double>(th), r) - VJ(kR * so3::exp<double>(Vec3<double>(-th)), r)) / (2 * e);
  }
  EXPECT_LT((FJ - FJ_fd).norm(), 1e-6 * FJ.norm()) << r.transpose();
  EXPECT_LT((w.head<3>() - M_fd).norm(), 1e-7 * w.head<3>().norm()) << r.transpose();
}

}  // namespace

TEST(Wrench, ForceAndTorqueAreEnergyDerivatives) {
  const PointMass<double> pm(kMu);
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const ExactEllipsoid<double> ee(kMu, kA, kB, kC);
  for (const Vec3<double>& r : {Vec3<double>(400, -300, 250), Vec3<double>(1600, -1300, -1000),
                                Vec3<double>(-300, 50, 20), Vec3<double>(10, 20, 600)}) {
    check_energy_derivatives(pm, spacecraft(), r);
    check_energy_derivatives(d2, spacecraft(), r);
    check_energy_derivatives(ee, spacecraft(), r);
    check_energy_derivatives(Model<double>(ee), spacecraft(), r);
  }
}

TEST(Wrench, NonCentralCouplingIsInTheForce) {
  // The force term -1/2 grad tr(H_nc J_B) (tiny for the real spacecraft) is what makes the force the
  // gradient of the same energy as the torque: for a large body close to the field it is visible, and
  // removing it breaks the finite-difference agreement.
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const RigidBody<double> big = spacecraft(1e6);
  const Vec3<double> r(300, -150, 100);
  check_energy_derivatives(d2, big, r);
  const Vec3<double> coupling = -d2.coupling_gradient(r, kR * big.J * kR.transpose()) / 2;
  const Vec3<double> FJ =
      kR * gravity_wrench<double>(d2, big, kR, r).tail<3>() - big.mass * d2.acceleration(r);
  EXPECT_GT(coupling.norm(), 1e-2 * FJ.norm());
}

TEST(Wrench, AgainstSixPointMasses) {
  // Six masses on the principal axes have the same m and J and no odd moments, so the second-order model
  // and the brute-force sum differ by the fourth moments: relative (d/r)^2 for the torque and (d/r)^4 for the
  // force, d ~ 0.3 m; at r >= 1 km that is ~1e-7 and ~1e-14.
  const RigidBody<double> b = spacecraft();
  const PointMass<double> pm(kMu);
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const ExactEllipsoid<double> ee(kMu, kA, kB, kC);
  double worst_F = 0, worst_M = 0, worst_FJ = 0;
  for (const Vec3<double>& r :
       {Vec3<double>(1000, 0, 0), Vec3<double>(0, 0, -1000), Vec3<double>(600, -700, 400),
        Vec3<double>(1600, -1300, -1000), Vec3<double>(-5000, 2000, 1000)}) {
    auto check = [&](const auto& f) {
      const Vec6<double> w = gravity_wrench<double>(f, b, kR, r);
      const Vec6<double> bf = brute_force(f, b, kR, r);
      const double eF = (w.tail<3>() - bf.tail<3>()).norm() / bf.tail<3>().norm();
      const double eM = (w.head<3>() - bf.head<3>()).norm() / bf.head<3>().norm();
      // The inertia-dependent part of the force alone (1e-7 of the force), to 1e-5.
      const Vec3<double> ma = b.mass * (kR.transpose() * f.acceleration(r));
      const double eFJ = (w.tail<3>() - bf.tail<3>()).norm() / (bf.tail<3>() - ma).norm();
      EXPECT_LE(eF, 1e-8) << r.transpose();
      EXPECT_LE(eM, 1e-5) << r.transpose();
      EXPECT_LE(eFJ, 1e-5) << r.transpose();
      worst_F = std::max(worst_F, eF);
      worst_M = std::max(worst_M, eM);
      worst_FJ = std::max(worst_FJ, eFJ);
    };
    check(pm);
    check(d2);
    check(ee);
  }
  std::printf("six point masses, r >= 1 km: max rel force %.2e, torque %.2e, inertia part of force %.2e\n",
              worst_F, worst_M, worst_FJ);
}

TEST(Wrench, PointMassReducesToEq18AndEq20) {
  const RigidBody<double> b = spacecraft();
  const PointMass<double> pm(kMu);
  const Vec3<double> r(1600, -1300, -1000);
  const Vec6<double> w = gravity_wrench<double>(pm, b, kR, r);
  // Eq. 20: M = 3 mu/r^5 (R^T r) x J (R^T r).
  const Vec3<double> s = kR.transpose() * r;
  const double rn = r.norm();
  const Vec3<double> M20 = 3 * kMu / std::pow(rn, 5) * s.cross(b.J * s);
  EXPECT_LT((w.head<3>() - M20).norm(), 1e-13 * M20.norm());
  // Eq. 18 corrected (J_N = R J R^T where the paper writes J), F_S = R^T F_N.
  const Mat3<double> JN = kR * b.J * kR.transpose();
  const Vec3<double> F18 =
      -(b.mass * kMu / std::pow(rn, 3)) *
      (r + 3 / (b.mass * rn * rn) * (JN * r + 0.5 * (b.J.trace() - 5 * r.dot(JN * r) / (rn * rn)) * r));
  EXPECT_LT((w.tail<3>() - kR.transpose() * F18).norm(), 1e-15 * F18.norm());
}

TEST(Wrench, DegreeTwoTorqueIsNotNegligible) {
  // The paper's Eq. 20 omits the C20/C22 torque; the Hessian form includes it. At Bennu its median over
  // attitudes and directions is 1 % of the point-mass torque at 1 km, 0.25 % at 2 km (docs/design.md
  // section 4); here at 560 m it must exceed 0.03 %.
  const RigidBody<double> b = spacecraft();
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const Vec3<double> r(400, -300, 250);
  const Vec3<double> M = gravity_wrench<double>(d2, b, kR, r).head<3>();
  const Vec3<double> M20 = gravity_wrench<double>(PointMass<double>(kMu), b, kR, r).head<3>();
  EXPECT_GT((M - M20).norm(), 3e-4 * M20.norm());
}

TEST(Wrench, RotatingFieldWrapper) {
  const RigidBody<double> b = spacecraft();
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const double spin = 2 * M_PI / (4.296 * 3600), t = 1234.5;
  State<double> x;
  x.R = kR;
  x.r = Vec3<double>(1600, -1300, -1000);
  const Mat3<double> RNB = rotation_NB(spin, t);
  EXPECT_LT((RNB - so3::exp<double>(Vec3<double>(0, 0, spin * t))).norm(), 1e-15);
  const Vec6<double> w = gravity_wrench_at(d2, b, spin, t, x);
  const Vec6<double> w_ref = gravity_wrench<double>(d2, b, RNB.transpose() * x.R, RNB.transpose() * x.r);
  EXPECT_EQ(w, w_ref);
  const Vec3<double> aN = gravity_acceleration_N(d2, spin, t, x.r);
  EXPECT_LT((aN - RNB * d2.acceleration(Vec3<double>(RNB.transpose() * x.r))).norm(), 1e-18);
  // The whole configuration rotated with the body leaves the wrench in S unchanged.
  State<double> y = x;
  const Mat3<double> Q = rotation_NB(spin, 100.0);
  y.R = Q * x.R;
  y.r = Q * x.r;
  EXPECT_LT((gravity_wrench_at(d2, b, spin, t + 100.0, y) - w).norm(), 1e-12 * w.norm());
  EXPECT_TRUE(inside_at(d2, spin, t, Vec3<double>(100, 0, 0)));
}
