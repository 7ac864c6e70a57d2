// Solar radiation pressure against hand-computed cases: cannonball, a plate facing the sun, a plate at 45
// deg, a plate facing away, a cube whose torques cancel, a lever-arm torque, attitude and distance
// dependence, and a time-varying sun.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tse3gnc/dynamics/srp.hpp"

using namespace tse3gnc;
using namespace tse3gnc::srp;
using V3 = Vec3<double>;
using M3 = Mat3<double>;

namespace {
const double P = 4.56e-6;  // N/m^2 at 1 AU
const M3 I3 = M3::Identity();

Plates<double> one_plate(double area, V3 n, V3 c, double s, double d) {
  Facet<double> f;
  f.area = area, f.normal = n, f.centroid = c, f.specular = s, f.diffuse = d, f.absorbed = 1 - s - d;
  return Plates<double>({f});
}
}  // namespace

TEST(Srp, Cannonball) {
  const Cannonball<double> cb(4.0, 1.3);
  const Vec6<double> u = cb.wrench(I3, V3(0, 0, 2));  // direction is normalized
  // F = -P Cr A s = -4.56e-6 * 1.3 * 4 e_z = -2.3712e-5 e_z.
  EXPECT_NEAR(u(5), -2.3712e-5, 1e-20);
  EXPECT_LT(u.head<5>().norm(), 1e-25);
  // (1 AU / 2 AU)^2 = 1/4.
  EXPECT_NEAR(cb.wrench(I3, V3(0, 0, 1), 2 * kAU)(5), -2.3712e-5 / 4, 1e-20);
  // Offset centre of pressure: M = c x F = (0.1, 0, 0) x (0, 0, -f) = (0, 0.1 f, 0).
  const Cannonball<double> off(4.0, 1.3, V3(0.1, 0, 0));
  EXPECT_NEAR(off.wrench(I3, V3(0, 0, 1))(1), 0.1 * 2.3712e-5, 1e-21);
  std::printf("FIGURE srp_cannonball A=4 Cr=1.3 F_z %.6g N\n", u(5));
  EXPECT_THROW(Cannonball<double>(-1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Cannonball<double>(1.0, 2.5), std::invalid_argument);
}

TEST(Srp, PlateFacingSun) {
  // Absorbing: F = -P A s. Mirror: -2 P A s. Diffuse: -(1 + 2/3) P A s.
  const V3 s = V3::UnitX();
  EXPECT_NEAR(one_plate(2, s, V3::Zero(), 0, 0).wrench(I3, s)(3), -2 * P, 1e-20);
  EXPECT_NEAR(one_plate(2, s, V3::Zero(), 1, 0).wrench(I3, s)(3), -4 * P, 1e-20);
  EXPECT_NEAR(one_plate(2, s, V3::Zero(), 0, 1).wrench(I3, s)(3), -2 * P * (1 + 2.0 / 3), 1e-20);
  const Vec6<double> u = one_plate(2, s, V3::Zero(), 0.5, 0.3).wrench(I3, s);
  // (1 - 0.5) + 2 (0.5 + 0.1) = 1.7: F = -1.7 * 2 * P = -1.5504e-5.
  EXPECT_NEAR(u(3), -1.5504e-5, 1e-20);
  EXPECT_NEAR(u(4), 0, 1e-25);
  std::printf("FIGURE srp_plate_facing A=2 rs=0.5 rd=0.3 F_x %.6g N\n", u(3));
  // Facing away: no force.
  EXPECT_EQ(one_plate(2, -s, V3::Zero(), 0.5, 0.3).wrench(I3, s).norm(), 0.0);
}

TEST(Srp, PlateAt45Degrees) {
  const double c = std::sqrt(0.5);
  const Vec6<double> u = one_plate(2, V3(c, c, 0), V3::Zero(), 0.5, 0.3).wrench(I3, V3::UnitX());
  // F = -P A c [(1 - rs) s + 2 (rs c + rd/3) n], rs c + rd/3 = 0.353553 + 0.1 = 0.453553:
  // F_x = -P 2 c [0.5 + 2 * 0.453553 * c] = -P 2 c (0.5 + 0.641421) = -P * 1.614214 = -7.36081e-6,
  // F_y = -P 2 c [2 * 0.453553 * c] = -P * 0.907107 = -4.13641e-6.
  EXPECT_NEAR(u(3), -7.360814e-6, 1e-11);
  EXPECT_NEAR(u(4), -4.136407e-6, 1e-11);
  EXPECT_NEAR(u(5), 0, 1e-25);
  std::printf("FIGURE srp_plate_45deg F %.6g %.6g N\n", u(3), u(4));
}

TEST(Srp, CubeTorquesCancelAndLeverArm) {
  const Plates<double> cube = box_plates(1.0, 1.0, 1.0, 0.3, 0.2);
  for (const V3& s : {V3(1, 1, 1), V3(1, -2, 0.5), V3(0, 0, -1)}) {
    const Vec6<double> u = cube.wrench(I3, s);
    EXPECT_LT(u.head<3>().norm(), 1e-22) << s.transpose();  // symmetric body: torques cancel
  }
  // Along the diagonal three faces are lit equally and the force is along the sun line.
  const Vec6<double> ud = cube.wrench(I3, V3(1, 1, 1));
  EXPECT_LT(ud.tail<3>().cross(V3(1, 1, 1).normalized()).norm(), 1e-15 * ud.tail<3>().norm());
  // Sun along -z: only the bottom face is lit: F = -P (1 + rs + 2 rd/3) s with s = -e_z.
  EXPECT_NEAR(cube.wrench(I3, V3(0, 0, -1))(5), P * (1 + 0.3 + 2 * 0.2 / 3), 1e-20);
  // Lever arm: plate at (0, 1, 0) facing the sun along x: F = -k e_x, M = (0, 1, 0) x F = (0, 0, k).
  const double k = 1.5 * P * (1 + 0.5 + 2 * 0.3 / 3);
  const Vec6<double> u = one_plate(1.5, V3::UnitX(), V3(0, 1, 0), 0.5, 0.3).wrench(I3, V3::UnitX());
  EXPECT_NEAR(u(2), k, 1e-20);
  EXPECT_NEAR(u(0), 0, 1e-25);
  EXPECT_NEAR(u(1), 0, 1e-25);
  EXPECT_NEAR(u(3), -k, 1e-20);
  std::printf("FIGURE srp_lever_arm M_z %.6g N m (expected %.6g)\n", u(2), k);
}

TEST(Srp, AttitudeAndTimeDependence) {
  // R maps S to N; a 90 deg turn about z takes x_S to y_N, so a sun along y_N lights the +x_S plate fully.
  M3 R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Plates<double> p = one_plate(1.0, V3::UnitX(), V3::Zero(), 0, 0);
  EXPECT_NEAR(p.wrench(R, V3::UnitY())(3), -P, 1e-20);
  EXPECT_EQ(p.wrench(R, V3::UnitX()).norm(), 0.0);  // edge-on
  // A sun turning about z at rate w: along x_N at t = 0, along y_N at t = pi/(2w).
  const double w = 2e-7;
  const CircularSun<double> sun{V3::UnitX(), V3::UnitZ(), w, kAU};
  EXPECT_NEAR(p.wrench_at(0.0, R, sun)(3), 0.0, 1e-21);
  EXPECT_NEAR(p.wrench_at(3.14159265358979 / (2 * w), R, sun)(3), -P, 1e-18);
  const FixedSun<double> fixed{{V3::UnitY(), 3 * kAU}};
  EXPECT_NEAR(p.wrench_at(123.0, R, fixed)(3), -P / 9, 1e-20);
}

TEST(Srp, FacetValidation) {
  Facet<double> f;
  f.area = 1, f.specular = 0.5, f.diffuse = 0.5, f.absorbed = 0.5;
  EXPECT_THROW(Plates<double>({f}), std::invalid_argument);
  f.absorbed = 0;
  EXPECT_NO_THROW(Plates<double>({f}));
  f.normal = V3::Zero();
  EXPECT_THROW(Plates<double>({f}), std::invalid_argument);
}
