// Shared fixture of the optical-navigation filter tests (test_optical_filter.cpp): a hover 1 km above the
// Bennu v20 surface (5,000-face mesh) with the camera (boresight = S's z) looking at the body's centre, the
// Sun behind the spacecraft, a 500-landmark map, the altimeter co-aligned with the camera, a star tracker
// and a gyro; and one simulated epoch of every sensor from a true state. Header-only (unnamed namespace),
// with the model of filter_fixture.hpp (Bennu's degree-2 field) and the mesh of sensors_fixture.hpp.
#pragma once

#include <Eigen/Core>
#include <random>

#include "sensors_fixture.hpp"
#include "test_alloc_counter.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/altimeter_measurement.hpp"
#include "tse3gnc/filter/camera_measurement.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/gyro_bias_model.hpp"
#include "tse3gnc/filter/gyro_measurement.hpp"
#include "tse3gnc/filter/star_tracker_measurement.hpp"

namespace {

using namespace tse3gnc;
using filter::Mat12;
using filter::Vec12;

constexpr double kPi = 3.14159265358979323846;
using Field = gravity::Degree2<double>;
using Model = filter::Tse3Model<double, Field>;

/// Bennu's degree-2 field and the paper's spacecraft (filter_fixture.hpp's model).
inline Model bennu_model() {
  Model m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = Field(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  return m;
}

constexpr int kMaxLandmarks = 40;
using BModel = filter::GyroBiasModel<Model>;
using BState = filter::BiasedState<double>;
using filter::Mat15;
using filter::Vec15;
using Image = sensors::CameraImage<double, kMaxLandmarks>;

/// The attitude whose S z axis (the camera's boresight) points from r at `target`, S x as close to N z as
/// the boresight allows.
inline Mat3<double> look_at(const Vec3<double>& r, const Vec3<double>& target) {
  const Vec3<double> z = (target - r).normalized();
  Vec3<double> x = Vec3<double>::UnitZ() - z * z.z();
  if (x.norm() < 1e-6) x = Vec3<double>::UnitX() - z * z.x();
  x.normalize();
  Mat3<double> R;
  R << x, z.cross(x), z;
  return R;
}

/// The sensors of the hover (sensors/ defaults: a 20 deg, 1024 px navigation camera with 0.5 px noise, a
/// 10 cm altimeter, a 5 / 40 arcsec star tracker, a 0.005 deg/sqrt(h) gyro with a 1 deg/h turn-on bias).
struct Suite {
  const geometry::Shape<double>* shape = &tse3gnc_test::bennu5000();
  sensors::LandmarkMap<double> map = sensors::LandmarkMap<double>::generate(*shape, 500, 4);
  sensors::Camera<double> camera{};
  sensors::Altimeter<double> altimeter{};
  sensors::StarTracker<double> tracker{};
  sensors::Gyro<double> gyro{};
  double spin_rate = bennu_model().spin_rate;
  Suite() { camera.occlusion_tol = 0.05; }
};

/// The hover state: 1 km above the surface point under the direction `dir`, looking at the centre, at rest
/// in N (to the accuracy of the hover; the tests drift freely, gravity moving it ~5 mm in 60 s).
inline State<double> hover_state(const Suite& s, const Vec3<double>& dir, double altitude = 1000) {
  const Vec3<double> u = dir.normalized();
  const geometry::RayHit<double> h = s.shape->first_hit(Vec3<double>(u * 1e4), Vec3<double>(-u), 0.0, 1e5);
  State<double> x;
  x.r = u * (1e4 - h.t + altitude);
  x.R = look_at(x.r, Vec3<double>::Zero());
  return x;
}

/// The Sun direction (in N) 30 deg off the spacecraft's direction from the centre (lit landmarks in view).
inline Vec3<double> sun_behind(const State<double>& x) {
  const Vec3<double> u = x.r.normalized();
  return (u + 0.58 * u.cross(Vec3<double>::UnitZ()).normalized()).normalized();
}

inline Mat15<double> diag15(double th, double r, double w, double v, double b) {
  Vec15<double> d;
  d << Vec3<double>::Constant(th), Vec3<double>::Constant(r), Vec3<double>::Constant(w),
      Vec3<double>::Constant(v), Vec3<double>::Constant(b);
  return d.cwiseAbs2().asDiagonal();
}

template <int N>
inline Eigen::Matrix<double, N, 1> normal_draws(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, N, 1> e;
  for (int i = 0; i < N; ++i) e(i) = n01(rng);
  return e;
}

template <int N>
inline Eigen::Matrix<double, N, 1> sample_n(std::mt19937_64& rng, const Eigen::Matrix<double, N, N>& C) {
  return Eigen::LLT<Eigen::Matrix<double, N, N>>(C).matrixL() * normal_draws<N>(rng);
}

}  // namespace
