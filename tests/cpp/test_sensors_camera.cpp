// The pinhole camera: projection against hand-derived cases (mounting rotation, body spin), visibility of
// landmarks on Bennu against an independent brute-force computation over every face (angles by acos, the
// pixel in N, occlusion by a ray from the camera against each triangle), an occlusion case with two bodies,
// the simulated image (count, truncation, noise from the caller's draws, no allocation) and the Jacobian
// against central finite differences of the retraction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "sensors_fixture.hpp"
#include "test_alloc_counter.hpp"
#include "test_random.hpp"
#include "test_scale.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/sensors/camera.hpp"

using namespace tse3gnc;
using geometry::Shape;
using sensors::Camera;
using sensors::Visibility;
using V3 = Eigen::Vector3d;
using V2 = Eigen::Vector2d;
using tse3gnc_test::bennu5000;
using tse3gnc_test::draw;

namespace {

constexpr double kPi = 3.14159265358979323846;

V3 unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return draw<3>(n, rng).normalized();
}

// The spacecraft attitude that points the camera boresight (C z) at target_N, with a roll.
Mat3<double> look_at(const Camera<double>& cam, const V3& from, const V3& target, double roll) {
  const V3 z_S = cam.R_SC.col(2);
  const Mat3<double> R =
      Eigen::Quaterniond::FromTwoVectors(z_S, (target - from).normalized()).toRotationMatrix();
  return R * so3::exp<double>(Vec3<double>(z_S * roll));
}

// Visibility by a second, independent route: angles with acos, the pixel from the state in N, occlusion by
// a ray from the camera to the landmark against every face (a hit closer than dist - tol hides it).
Visibility brute_visibility(const Camera<double>& cam, const Shape<double>& shape, const State<double>& x,
                            const Mat3<double>& R_NB, const V3& sun_N, const V3& p_B, const V3& n_B) {
  const V3 p_N = R_NB * p_B, n_N = R_NB * n_B, c_N = x.r + x.R * cam.t_S;
  const V3 to_cam = c_N - p_N;
  if (std::acos(std::clamp(n_N.dot(to_cam.normalized()), -1.0, 1.0)) > cam.max_emission)
    return Visibility::emission;
  if (std::acos(std::clamp(n_N.dot(sun_N.normalized()), -1.0, 1.0)) > cam.max_incidence)
    return Visibility::incidence;
  const V3 q = sensors::camera_point(cam, x, p_N);
  if (q(2) <= 0) return Visibility::behind;
  const V2 uv = sensors::camera_predict(cam, x, p_N);
  if (uv(0) < 0 || uv(0) > cam.width || uv(1) < 0 || uv(1) > cam.height) return Visibility::outside_image;
  const V3 c_B = R_NB.transpose() * c_N;
  const double dist = (p_B - c_B).norm();
  const auto hit = tse3gnc_test::brute_first_hit(shape.mesh(), c_B, V3((p_B - c_B) / dist), 0.0, 1e9);
  if (hit.second >= 0 && hit.first < dist - cam.occlusion_tol) return Visibility::occluded;
  return Visibility::visible;
}

Camera<double> navcam() {
  Camera<double> cam;
  cam.fx = 2900, cam.fy = 2950, cam.cx = 511.5, cam.cy = 500.0, cam.width = 1024, cam.height = 1000;
  cam.R_SC = so3::exp<double>(Vec3<double>(0.02, -0.03, 0.4));
  cam.t_S = V3(0.3, -0.2, 0.5);
  cam.validate();
  return cam;
}

}  // namespace

TEST(Camera, ProjectionMatchesHandDerivedCases) {
  Camera<double> cam;
  cam.fx = 1000, cam.fy = 1200, cam.cx = 500, cam.cy = 400, cam.width = 1000, cam.height = 800;
  State<double> x;
  // Camera along S z = N z from 1000 m below the landmark plane: q_C = (10, -20, 1000).
  x.r = V3(0, 0, -1000);
  V2 uv = sensors::camera_predict(cam, x, V3(10, -20, 0));
  EXPECT_NEAR(uv(0), 1000 * 0.01 + 500, 1e-12);
  EXPECT_NEAR(uv(1), 1200 * -0.02 + 400, 1e-12);
  // Mounted to look along -x_S with C x = S y, C y = -S z (R_SC columns), the spacecraft at (1000, 0, 0)
  // in N, and the landmark (5, 0, 3) in B seen after a quarter turn of the body: p_N = (0, 5, 3),
  // d = p_N - r = (-1000, 5, 3), q_C = (d . y_S, -d . z_S, -d . x_S) = (5, -3, 1000).
  cam.R_SC << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  cam.validate();
  x.r = V3(1000, 0, 0);
  const double spin = 1e-3;
  const Mat3<double> R_NB = dynamics::rotation_NB(spin, kPi / 2 / spin);
  const V3 p_N = R_NB * V3(5, 0, 3);
  EXPECT_LT((p_N - V3(0, 5, 3)).norm(), 1e-12);
  EXPECT_LT((sensors::camera_point(cam, x, p_N) - V3(5, -3, 1000)).norm(), 1e-12);
  uv = sensors::camera_predict(cam, x, p_N);
  EXPECT_NEAR(uv(0), 1000 * 0.005 + 500, 1e-12);
  EXPECT_NEAR(uv(1), 1200 * -0.003 + 400, 1e-12);
  // The same through the spacecraft attitude instead of the mounting: R = R_SC, camera along S z.
  Camera<double> plain = cam;
  plain.R_SC.setIdentity();
  x.R = cam.R_SC;
  EXPECT_LT((sensors::camera_predict(plain, x, p_N) - uv).norm(), 1e-12);
}

TEST(Camera, VisibilityEqualsBruteForceOnBennu) {
  const Shape<double>& s = bennu5000();
  const auto map = sensors::LandmarkMap<double>::generate(s, 500, 4);
  Camera<double> cam = navcam();
  cam.max_emission = 85 * kPi / 180;  // wide limits: more landmarks reach the occlusion test
  cam.max_incidence = 88 * kPi / 180;
  cam.occlusion_tol = 0.05;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  const long poses = tse3gnc_test::scaled("poses", 12, 12);  // every outcome needs all 12 poses
  int counts[6] = {0, 0, 0, 0, 0, 0};
  for (long k = 0; k < poses; ++k) {
    State<double> x;
    // Far poses look at the body; near ones (k % 3 == 2, 300-400 m from the centre, just above the surface)
    // look at a random direction, so that landmarks fall behind the camera and nearby relief occludes.
    const bool near = k % 3 == 2;
    x.r = unit(rng) * (near ? 300 + 100 * (u(rng) + 1) / 2 : 450 + 800 * (u(rng) + 1) / 2);
    const V3 target = near ? V3(x.r + 500 * unit(rng)) : V3(60 * u(rng), 60 * u(rng), 60 * u(rng));
    x.R = look_at(cam, x.r, target, kPi * u(rng));
    const Mat3<double> R_NB = dynamics::rotation_NB(4.06e-4, 5000 * (u(rng) + 1));
    const V3 sun_N = (x.r.normalized() + 0.8 * unit(rng)).normalized();  // the Sun behind the spacecraft
    const auto w = sensors::camera_view(cam, x, R_NB, sun_N);
    for (int i = 0; i < map.size(); ++i) {
      const Visibility got = sensors::landmark_visibility(cam, s, w, map.position[i], map.normal[i]);
      const Visibility ref = brute_visibility(cam, s, x, R_NB, sun_N, map.position[i], map.normal[i]);
      ASSERT_EQ(static_cast<int>(got), static_cast<int>(ref)) << "pose " << k << " landmark " << i;
      ++counts[static_cast<int>(got)];
    }
  }
  // Every outcome occurs, so each test is exercised.
  for (int c = 0; c < 6; ++c) EXPECT_GT(counts[c], 0) << "outcome " << c;
  std::printf("visible %d emission %d incidence %d behind %d outside %d occluded %d\n", counts[0], counts[1],
              counts[2], counts[3], counts[4], counts[5]);
}

TEST(Camera, OcclusionByASecondBody) {
  // Two spheres on the x axis; the camera on the axis beyond the near one: the far sphere's landmarks facing
  // the camera are hidden by the near sphere, except those off its silhouette.
  gravity::TriMesh a = gravity::ellipsoid_mesh(15, 15, 15, 3), b = gravity::ellipsoid_mesh(30, 30, 30, 3);
  const int na = static_cast<int>(a.vertices.size());
  for (auto& v : a.vertices) v.x() += 100;
  for (auto& v : b.vertices) a.vertices.push_back(v + V3(-100, 0, 0));
  for (auto f : b.faces) a.faces.push_back({f[0] + na, f[1] + na, f[2] + na});
  const Shape<double> s(a);
  Camera<double> cam;
  cam.fx = cam.fy = 300, cam.max_emission = kPi / 2, cam.max_incidence = kPi;
  State<double> x;
  x.r = V3(1000, 0, 0);
  x.R = look_at(cam, x.r, V3::Zero(), 0.0);
  const auto w = sensors::camera_view<double>(cam, x, Mat3<double>::Identity(), V3(1, 0, 0));
  // A landmark on the far sphere straight behind the near one, and one well off its silhouette.
  EXPECT_EQ(sensors::landmark_visibility(cam, s, w, V3(-70, 0, 0), V3(1, 0, 0)), Visibility::occluded);
  const V3 n_off = V3(0.5, 0, 1).normalized();  // its ray passes 22 m above the near sphere's centre
  EXPECT_EQ(sensors::landmark_visibility(cam, s, w, V3(V3(-100, 0, 0) + 30 * n_off), n_off),
            Visibility::visible);
  EXPECT_EQ(sensors::landmark_visibility(cam, s, w, V3(115, 0, 0), V3(1, 0, 0)), Visibility::visible);
}

TEST(Camera, ImageCountsTruncatesAddsNoiseWithoutAllocating) {
  const Shape<double>& s = bennu5000();
  const auto map = sensors::LandmarkMap<double>::generate(s, 200, 8);
  const Camera<double> cam = navcam();
  State<double> x;
  x.r = V3(800, 300, 200);
  x.R = look_at(cam, x.r, V3::Zero(), 0.3);
  const Mat3<double> R_NB = dynamics::rotation_NB(4.06e-4, 100.0);
  const V3 sun = x.r.normalized();
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  Eigen::Matrix<double, 2, 64> noise;
  for (int j = 63; j >= 0; --j) noise.col(j) = draw<2>(g, rng);
  sensors::CameraImage<double, 64> img;
  const long before = tse3gnc_test::allocations();
  ASSERT_EQ(sensors::camera_image(cam, s, map, x, R_NB, sun, noise, img), Status::ok);
  EXPECT_EQ(tse3gnc_test::allocations(), before);
  const auto w = sensors::camera_view(cam, x, R_NB, sun);
  int seen = 0;
  for (int i = 0; i < map.size(); ++i)
    seen += sensors::landmark_visibility(cam, s, w, map.position[i], map.normal[i]) == Visibility::visible;
  ASSERT_GT(seen, 10);
  EXPECT_EQ(img.candidates, seen);
  EXPECT_EQ(img.count, std::min(seen, 64));
  for (int k = 0; k < img.count; ++k) {
    const V2 ideal = sensors::camera_predict(cam, x, V3(R_NB * map.position[img.index[k]]));
    EXPECT_LT((img.pixel.col(k) - ideal - cam.sigma_px * noise.col(k)).norm(), 1e-9);
    if (k) {
      EXPECT_GT(img.index[k], img.index[k - 1]);
    }
  }
  // Truncation to a smaller maximum keeps the first ones in map order.
  sensors::CameraImage<double, 4> small;
  ASSERT_EQ(
      sensors::camera_image(cam, s, map, x, R_NB, sun, Eigen::Matrix<double, 2, 4>::Zero().eval(), small),
      Status::ok);
  EXPECT_EQ(small.count, 4);
  EXPECT_EQ(small.candidates, seen);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(small.index[k], img.index[k]);
  // The filter's side: stacked predictions and Jacobians of the slots in use.
  Eigen::Matrix<double, 8, 1> z;
  Eigen::Matrix<double, 8, 12> H;
  sensors::camera_predict_image(cam, map, small, x, R_NB, z, H);
  for (int k = 0; k < 4; ++k) {
    const V3 p_N = R_NB * map.position[small.index[k]];
    EXPECT_LT((z.segment<2>(2 * k) - sensors::camera_predict(cam, x, p_N)).norm(), 1e-12);
    EXPECT_LT((H.block<2, 12>(2 * k, 0) - sensors::camera_jacobian(cam, x, p_N)).norm(), 1e-12);
  }
  // Non-finite input: an empty image and a status.
  State<double> bad = x;
  bad.r(1) = NAN;
  EXPECT_EQ(sensors::camera_image(cam, s, map, bad, R_NB, sun, noise, img), Status::non_finite_input);
  EXPECT_EQ(img.count, 0);
}

TEST(Camera, JacobianMatchesCentralDifferences) {
  const Camera<double> cam = navcam();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    State<double> x;
    x.r = unit(rng) * 1000;
    const V3 p_N = unit(rng) * 250;
    x.R = look_at(cam, x.r + x.R * cam.t_S, p_N + V3(20 * u(rng), 20 * u(rng), 20 * u(rng)), kPi * u(rng));
    x.omega = V3(u(rng), u(rng), u(rng)) * 0.01, x.v = V3(u(rng), u(rng), u(rng));
    ASSERT_GT(sensors::camera_point(cam, x, p_N)(2), 0);
    const Eigen::Matrix<double, 2, 12> H = sensors::camera_jacobian(cam, x, p_N);
    Eigen::Matrix<double, 2, 12> fd;
    for (int i = 0; i < 12; ++i) {
      const double h = i < 3 ? 1e-6 : 1e-3;
      filter::Vec12<double> e = filter::Vec12<double>::Zero();
      e(i) = h;
      fd.col(i) = (sensors::camera_predict(cam, filter::tse3_retract(x, e), p_N) -
                   sensors::camera_predict(cam, filter::tse3_retract(x, filter::Vec12<double>(-e)), p_N)) /
                  (2 * h);
    }
    EXPECT_LT((H - fd).cwiseAbs().maxCoeff(), 1e-6 * H.cwiseAbs().maxCoeff()) << H << "\n\n" << fd;
    EXPECT_TRUE(H.rightCols<6>().isZero(0));
  }
}
