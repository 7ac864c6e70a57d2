// The shape's BVH ray queries against brute force over every face (Bennu v20, 5000 faces), the tessellated
// ellipsoid against the analytic one, the laser altimeter (range against brute force, max range, no
// return, noise, Jacobian against central differences), the landmark map (on the surface, spread, seeded,
// file round trip, map error) and bad input that must name the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "sensors_fixture.hpp"
#include "test_alloc_counter.hpp"
#include "test_random.hpp"
#include "test_scale.hpp"
#include "tse3gnc/sensors/altimeter.hpp"
#include "tse3gnc/sensors/camera.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"

using namespace tse3gnc;
using geometry::Shape;
using V3 = Eigen::Vector3d;
using tse3gnc_test::bennu5000;
using tse3gnc_test::brute_first_hit;
using tse3gnc_test::draw;

namespace {

V3 unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return draw<3>(n, rng).normalized();
}

// A rotation R (S to N) with R b_S = target_N.
Mat3<double> pointing(const V3& b_S, const V3& target_N) {
  return Eigen::Quaterniond::FromTwoVectors(b_S, target_N).toRotationMatrix();
}

template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Shape, FirstHitAndAnyHitEqualBruteForce) {
  const Shape<double>& s = bennu5000();
  EXPECT_EQ(s.face_count(), 5000);
  EXPECT_LT(s.depth(), Shape<double>::kStackSize);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const long n = tse3gnc_test::scaled("rays", 400, 60);
  int hits = 0, misses = 0;
  for (long k = 0; k < n; ++k) {
    // From outside (300-2000 m) toward a point near the body, or from a surface point outward (k odd).
    V3 o, d;
    if (k % 2 == 0) {
      o = unit(rng) * (300 + 1700 * u(rng));
      d = (unit(rng) * 320 * u(rng) - o).normalized();
    } else {
      const int f = static_cast<int>(u(rng) * s.face_count()) % s.face_count();
      o = s.centroid(f);
      d = (s.normal(f) + 1.5 * unit(rng)).normalized();
    }
    const double t_min = k % 2 == 0 ? 0.0 : 1e-3;
    const auto ref = brute_first_hit(s.mesh(), o, d, t_min, 1e9);
    const auto h = s.first_hit(o, d, t_min, 1e9);
    ASSERT_EQ(h.hit(), ref.second >= 0) << "ray " << k;
    if (h.hit()) {
      ++hits;
      EXPECT_NEAR(h.t, ref.first, 1e-9 * (1 + ref.first)) << "ray " << k;
      // The same face unless the ray passes through a shared edge (then the same t).
      if (h.face != ref.second) {
        EXPECT_NEAR(h.t, ref.first, 1e-9) << "ray " << k;
      }
      // any_hit on the segment just before and just after the first hit.
      EXPECT_FALSE(s.any_hit(o, d, t_min, ref.first * (1 - 1e-9) - 1e-9)) << "ray " << k;
      EXPECT_TRUE(s.any_hit(o, d, t_min, ref.first * (1 + 1e-9) + 1e-9)) << "ray " << k;
    } else {
      ++misses;
      EXPECT_FALSE(s.any_hit(o, d, t_min, 1e9));
    }
  }
  EXPECT_GT(hits, n / 4);
  EXPECT_GT(misses, 0);
}

TEST(Shape, QueriesDoNotAllocateAndRejectNonFiniteRays) {
  const Shape<double>& s = bennu5000();
  const V3 o(900, 100, -50), d = -o.normalized();
  const long before = tse3gnc_test::allocations();
  const auto h = s.first_hit(o, d);
  const bool any = s.any_hit(o, d, 0.0, 1e4);
  EXPECT_EQ(tse3gnc_test::allocations(), before);
  EXPECT_TRUE(h.hit() && any);
  EXPECT_FALSE(s.first_hit(V3(NAN, 0, 0), d).hit());
  EXPECT_FALSE(s.first_hit(o, V3::Zero()).hit());
  EXPECT_FALSE(s.any_hit(o, V3(0, INFINITY, 0), 0.0, 1e4));
}

TEST(Shape, TessellatedEllipsoidAgreesWithTheAnalyticOne) {
  const double a = 282.5, b = 267.5, c = 254.0;
  const Shape<double> s = Shape<double>::ellipsoid(a, b, c, 4);
  EXPECT_EQ(s.face_count(), 5120);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 50; ++k) {
    const V3 o = unit(rng) * 1500, d = (unit(rng) * 100 - o).normalized();
    // |D (o + t d)|^2 = 1 with D = diag(1/a, 1/b, 1/c): the nearer root.
    const V3 D(1 / a, 1 / b, 1 / c);
    const V3 po = o.cwiseProduct(D), pd = d.cwiseProduct(D);
    const double A = pd.squaredNorm(), B = po.dot(pd), C = po.squaredNorm() - 1, disc = B * B - A * C;
    ASSERT_GT(disc, 0);
    const double t = (-B - std::sqrt(disc)) / A;
    const auto h = s.first_hit(o, d);
    ASSERT_TRUE(h.hit());
    // Vertices on the surface, so the facets lie inside: the mesh range is longer by < the chord sag.
    EXPECT_GE(h.t, t - 1e-9);
    EXPECT_LT(h.t - t, 1.0);
  }
}

TEST(Altimeter, RangeEqualsBruteForceWithMaxRangeAndNoise) {
  const Shape<double>& s = bennu5000();
  sensors::Altimeter<double> alt;
  alt.boresight_S = V3(0.2, -0.1, 1).normalized();
  alt.t_S = V3(0.5, -0.3, 0.8);
  alt.max_range = 3000;
  alt.sigma = 0.1;
  alt.validate();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double spin = 2 * 3.14159265358979323846 / (4.296057 * 3600);
  int returns = 0, none = 0;
  for (int k = 0; k < 60; ++k) {
    State<double> x;
    x.r = unit(rng) * (600 + 1500 * (u(rng) + 1) / 2);
    // Boresight toward the body's centre, within +-0.3 rad (some rays miss), and a random roll.
    const V3 zs = (-x.r.normalized() + 0.3 * V3(u(rng), u(rng), u(rng))).normalized();
    x.R = pointing(alt.boresight_S, zs) * so3::exp<double>(Vec3<double>(alt.boresight_S * 3 * u(rng)));
    const double t = 1000 * (u(rng) + 1);
    const Mat3<double> R_NB = dynamics::rotation_NB(spin, t);
    const auto ret = sensors::altimeter_predict(alt, s, x, R_NB);
    // Reference: the ray built here in B, cast against every face.
    const V3 o = R_NB.transpose() * (x.r + x.R * alt.t_S), d = R_NB.transpose() * x.R * alt.boresight_S;
    const auto ref = brute_first_hit(s.mesh(), o, d, 0.0, 1e9);
    const bool expect = ref.second >= 0 && ref.first <= alt.max_range;
    ASSERT_EQ(ret.valid, expect) << k;
    if (expect) {
      ++returns;
      EXPECT_NEAR(ret.range, ref.first, 1e-9 * ref.first);
      const auto m = sensors::altimeter_measure(alt, s, x, R_NB, 1.7);
      EXPECT_TRUE(m.valid);
      EXPECT_NEAR(m.range - ret.range, 0.17, 1e-9);
    } else {
      ++none;
      EXPECT_TRUE(std::isnan(ret.range));
      EXPECT_FALSE(sensors::altimeter_measure(alt, s, x, R_NB, 0.3).valid);
      EXPECT_TRUE(sensors::altimeter_jacobian(alt, s, x, R_NB, ret).isZero(0));
    }
  }
  EXPECT_GT(returns, 10);
  EXPECT_GT(none, 3);
  // A hit beyond max_range is no return.
  State<double> far;
  far.r = V3(0, 0, 3300);                                                // the top of Bennu is at z < 250 m
  far.R = so3::exp<double>(Vec3<double>(3.14159265358979323846, 0, 0));  // S z along -N z
  alt.boresight_S = V3::UnitZ();
  alt.t_S.setZero();
  EXPECT_FALSE(sensors::altimeter_predict<double>(alt, s, far, Mat3<double>::Identity()).valid);
  alt.max_range = 3100;
  EXPECT_TRUE(sensors::altimeter_predict<double>(alt, s, far, Mat3<double>::Identity()).valid);
}

TEST(Altimeter, JacobianMatchesCentralDifferences) {
  const Shape<double>& s = bennu5000();
  sensors::Altimeter<double> alt;
  alt.boresight_S = V3(0.1, 0.2, 1).normalized();
  alt.t_S = V3(1.0, -0.5, 0.7);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Mat3<double> R_NB = dynamics::rotation_NB(4e-4, 321.0);
  int checked = 0;
  for (int k = 0; k < 40 && checked < 12; ++k) {
    State<double> x;
    x.r = unit(rng) * 900;
    const V3 zs = (-x.r.normalized() + 0.1 * V3(u(rng), u(rng), u(rng))).normalized();
    x.R = pointing(alt.boresight_S, zs);
    x.omega = V3(0.01, -0.02, 0.005), x.v = V3(0.1, 0.2, -0.3);
    const auto ret = sensors::altimeter_predict(alt, s, x, R_NB);
    ASSERT_TRUE(ret.valid);
    const Eigen::Matrix<double, 1, 12> H = sensors::altimeter_jacobian(alt, s, x, R_NB, ret);
    Eigen::Matrix<double, 1, 12> fd;
    bool same_face = true;
    const double h = 1e-6;
    for (int i = 0; i < 12; ++i) {
      filter::Vec12<double> e = filter::Vec12<double>::Zero();
      e(i) = h;
      const auto p = sensors::altimeter_predict(alt, s, filter::tse3_retract(x, e), R_NB);
      const auto m =
          sensors::altimeter_predict(alt, s, filter::tse3_retract(x, filter::Vec12<double>(-e)), R_NB);
      same_face = same_face && p.face == ret.face && m.face == ret.face;
      fd(i) = (p.range - m.range) / (2 * h);
    }
    if (!same_face) continue;  // the perturbed rays cross an edge: the range is not differentiable there
    ++checked;
    EXPECT_LT((H - fd).cwiseAbs().maxCoeff(), 1e-5 * (1 + H.cwiseAbs().maxCoeff())) << H << "\n" << fd;
    EXPECT_TRUE(H.segment<6>(6).isZero(0));
  }
  EXPECT_GE(checked, 8);
}

TEST(LandmarkMap, GeneratedOnTheSurfaceSpreadAndSeeded) {
  const Shape<double>& s = bennu5000();
  const int n = 300;
  const auto map = sensors::LandmarkMap<double>::generate(s, n, 42);
  map.validate();
  ASSERT_EQ(map.size(), n);
  double area = 0;
  for (int f = 0; f < s.face_count(); ++f) area += s.area(f);
  double dmin = 1e300;
  for (int i = 0; i < n; ++i) {
    // On the surface: a ray from 1 m outside along -normal hits at 1 m, on a face with that normal.
    const V3 p = map.position[i], nn = map.normal[i];
    const auto ref = brute_first_hit(s.mesh(), V3(p + nn), V3(-nn), 0.0, 1e9);
    ASSERT_GE(ref.second, 0);
    EXPECT_NEAR(ref.first, 1.0, 1e-6) << i;
    for (int j = 0; j < i; ++j) dmin = std::min(dmin, (map.position[j] - p).norm());
  }
  // Even spread: a hexagonal packing of n points on the area A has spacing sqrt(2 A / (sqrt(3) n)); random
  // placement would give a minimum distance far below it.
  const double spacing = std::sqrt(2 * area / (std::sqrt(3.0) * n));
  EXPECT_GT(dmin, 0.5 * spacing) << "spacing " << spacing;
  const auto again = sensors::LandmarkMap<double>::generate(s, n, 42);
  const auto other = sensors::LandmarkMap<double>::generate(s, n, 43);
  EXPECT_EQ(again.position[n - 1], map.position[n - 1]);
  EXPECT_NE(other.position[1], map.position[1]);
}

TEST(LandmarkMap, FileRoundTripAndMapError) {
  const auto map = sensors::LandmarkMap<double>::generate(bennu5000(), 50, 1);
  const std::string path = testing::TempDir() + "landmarks_roundtrip.txt";
  map.write(path);
  const auto back = sensors::LandmarkMap<double>::read(path);
  ASSERT_EQ(back.size(), 50);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(back.id[i], map.id[i]);
    EXPECT_EQ(back.position[i], map.position[i]);
    EXPECT_LT((back.normal[i] - map.normal[i]).norm(), 1e-15);
  }
  // Map error: displacements with the given sigma per axis, normals and ids kept.
  const auto big = sensors::LandmarkMap<double>::generate(bennu5000(), 400, 2);
  const auto truth = big.perturbed(2.0, 9);
  double s2 = 0, mean = 0;
  for (int i = 0; i < big.size(); ++i) {
    const V3 e = truth.position[i] - big.position[i];
    s2 += e.squaredNorm(), mean += e.sum();
    EXPECT_EQ(truth.normal[i], big.normal[i]);
  }
  const double var = s2 / (3 * big.size());
  EXPECT_NEAR(var, 4.0, 4.0 * 5 * std::sqrt(2.0 / (3 * big.size())));  // 5 sigma of the sample variance
  EXPECT_LT(std::abs(mean / (3 * big.size())), 5 * 2.0 / std::sqrt(3.0 * big.size()));
}

TEST(BadInput, ErrorsNameTheField) {
  const std::string dir = testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + name) << text;
    return dir + name;
  };
  using Map = sensors::LandmarkMap<double>;
  std::string e =
      error_of([&] { Map::read(write("lm_nan.txt", "# ok\n1 0 0 300 0 0 1\n2 0 nan 300 0 0 1\n")); });
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'y'"), std::string::npos) << e;
  e = error_of(
      [&] { Map::read(write("lm_dup.txt", "1 0 0 300 0 0 1\n2 0 1 300 0 0 1\n1, 5, 0, 300, 0, 0, 1\n")); });
  EXPECT_NE(e.find("duplicate id 1 (first on line 1)"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  e = error_of([&] { Map::read(write("lm_short.txt", "1 0 0 300 0 0\n")); });
  EXPECT_NE(e.find("expected 7 fields"), std::string::npos) << e;
  e = error_of([&] { Map::read(write("lm_zero.txt", "1 0 0 300 0 0 0\n")); });
  EXPECT_NE(e.find("normal must not be zero"), std::string::npos) << e;
  e = error_of([&] { Map::read(write("lm_empty.txt", "# nothing\n\n")); });
  EXPECT_NE(e.find("no landmarks"), std::string::npos) << e;
  e = error_of([&] { Map::read(write("lm_id.txt", "x1 0 0 300 0 0 1\n")); });
  EXPECT_NE(e.find("field 'id'"), std::string::npos) << e;
  Map m;
  m.id = {3, 3};
  m.position = {V3(1, 0, 0), V3(0, 1, 0)};
  m.normal = {V3(1, 0, 0), V3(0, 1, 0)};
  e = error_of([&] { m.validate(); });
  EXPECT_NE(e.find("landmarks[1].id: duplicate id 3"), std::string::npos) << e;
  m.id = {3, 4};
  m.position[1](2) = NAN;
  e = error_of([&] { m.validate(); });
  EXPECT_NE(e.find("landmarks[1].position"), std::string::npos) << e;
  e = error_of([&] { Map::generate(bennu5000(), 0, 1); });
  EXPECT_NE(e.find("landmarks.count"), std::string::npos) << e;
  // Empty mesh, from arrays or from a file.
  e = error_of([&] { Shape<double>(gravity::TriMesh{}); });
  EXPECT_NE(e.find("mesh: no faces (empty mesh)"), std::string::npos) << e;
  e = error_of([&] { Shape<double>::from_file(write("empty.obj", "# no faces\nv 0 0 0\n")); });
  EXPECT_NE(e.find("no faces (empty mesh)"), std::string::npos) << e;
  // Camera, altimeter and ellipsoid parameters.
  sensors::Camera<double> cam;
  cam.fx = 0;
  e = error_of([&] { cam.validate(); });
  EXPECT_NE(e.find("camera.fx (focal length, px) must be a finite number > 0, got 0"), std::string::npos)
      << e;
  cam.fx = 1000, cam.width = 0;
  e = error_of([&] { cam.validate(); });
  EXPECT_NE(e.find("camera.width"), std::string::npos) << e;
  cam.width = 100, cam.R_SC(0, 0) = 2;
  e = error_of([&] { cam.validate(); });
  EXPECT_NE(e.find("camera.R_SC must be a rotation"), std::string::npos) << e;
  sensors::Altimeter<double> alt;
  alt.boresight_S = V3(1, 1, 0);
  e = error_of([&] { alt.validate(); });
  EXPECT_NE(e.find("altimeter.boresight_S must be a unit vector"), std::string::npos) << e;
  e = error_of([&] { Shape<double>::ellipsoid(1, -1, 1); });
  EXPECT_NE(e.find("semi-axis b"), std::string::npos) << e;
}
