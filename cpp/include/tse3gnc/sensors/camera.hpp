// Pinhole camera on surface landmarks (docs/design.md, sensors). Frames: C the camera frame (x right, y
// down, z the boresight), mounted by R_SC (C to S) at t_S from the centre of mass (in S). A landmark at p
// (in N: p_N = R_NB(t) p_B) is seen at
//   q_C = R_SC^T (R^T (p_N - r) - t_S),    u = fx q_x / q_z + cx,   v = fy q_y / q_z + cy   [pixels],
// the image spanning [0, width] x [0, height]. Seen means: q_z > 0 and (u, v) inside the image; the
// emission angle (between the outward normal and the direction to the camera) <= max_emission; the
// incidence angle (between the normal and the Sun direction) <= max_incidence; and no face between the
// landmark and the camera (a ray cast through the shape's BVH, ignoring hits within occlusion_tol of the
// landmark, so that a map point slightly below the facets, e.g. with a map error, is not hidden by its own
// face: keep occlusion_tol above ~3 x the map error applied to the truth).
// Jacobian with respect to the filter error xi = [Theta, rho, d_omega, d_v] of phi(x, xi) = (g exp(xi_g^),
// V + xi_V) at xi = 0: with d = R^T (p_N - r), d q_C = R_SC^T (d^ Theta - rho), and
// d(u, v)/d q_C = [fx/q_z, 0, -fx q_x/q_z^2; 0, fy/q_z, -fy q_y/q_z^2].
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/invalid_argument.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/sensors/check.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"

namespace tse3gnc::sensors {

template <class S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

template <class S>
struct Camera {
  S fx = S(2900), fy = S(2900);             ///< focal length [px] (20 deg field of view on 1024 px)
  S cx = S(511.5), cy = S(511.5);           ///< principal point [px]
  int width = 1024, height = 1024;          ///< resolution [px]
  Mat3<S> R_SC = Mat3<S>::Identity();       ///< mounting: camera frame C to S
  Vec3<S> t_S = Vec3<S>::Zero();            ///< camera position from the centre of mass, in S [m]
  S sigma_px = S(0.5);                      ///< pixel noise, 1-sigma per coordinate
  S max_emission = S(1.2217304763960306);   ///< [rad] (70 deg)
  S max_incidence = S(1.3962634015954636);  ///< [rad] (80 deg)
  S occlusion_tol = S(0.5);                 ///< [m], > 0

  void validate() const {
    check::positive<S>(fx, "camera.fx (focal length, px)");
    check::positive<S>(fy, "camera.fy (focal length, px)");
    if (width < 1) raise_invalid_argument("camera.width must be >= 1 px, got " + std::to_string(width));
    if (height < 1) raise_invalid_argument("camera.height must be >= 1 px, got " + std::to_string(height));
    if (!(std::isfinite(static_cast<double>(cx)) && std::isfinite(static_cast<double>(cy))))
      raise_invalid_argument("camera.cx, camera.cy (principal point) must be finite");
    check::rotation<S>(R_SC, "camera.R_SC");
    check::finite<S, 3>(t_S, "camera.t_S");
    check::positive<S>(sigma_px, "camera.sigma_px");
    check::angle<S>(max_emission, "camera.max_emission");
    check::angle<S>(max_incidence, "camera.max_incidence");
    check::positive<S>(occlusion_tol, "camera.occlusion_tol");
  }
};

/// Why a landmark is or is not seen (the first test it fails, in this order).
enum class Visibility : std::uint8_t { visible = 0, emission, incidence, behind, outside_image, occluded };

/// The camera's pose and the Sun in B for one image (computed once per image).
template <class S>
struct CameraView {
  Mat3<S> R_BC;   ///< C to B
  Vec3<S> c_B;    ///< camera position in B
  Vec3<S> sun_B;  ///< unit Sun direction in B
  S cos_emission, cos_incidence;
};

template <class S>
inline CameraView<S> camera_view(const Camera<S>& cam, const State<S>& x, const Mat3<S>& R_NB,
                                 const Vec3<S>& sun_N) noexcept {
  CameraView<S> w;
  w.R_BC = R_NB.transpose() * x.R * cam.R_SC;
  w.c_B = R_NB.transpose() * (x.r + x.R * cam.t_S);
  w.sun_B = R_NB.transpose() * sun_N.normalized();
  w.cos_emission = std::cos(cam.max_emission);
  w.cos_incidence = std::cos(cam.max_incidence);
  return w;
}

/// Pixel of a point q_C in front of the camera (q_z > 0 is the caller's condition).
template <class S>
inline Vec2<S> camera_project(const Camera<S>& cam, const Vec3<S>& q_C) noexcept {
  return Vec2<S>(cam.fx * q_C(0) / q_C(2) + cam.cx, cam.fy * q_C(1) / q_C(2) + cam.cy);
}

template <class S>
inline bool camera_in_image(const Camera<S>& cam, const Vec2<S>& uv) noexcept {
  return uv(0) >= S(0) && uv(0) <= S(cam.width) && uv(1) >= S(0) && uv(1) <= S(cam.height);
}

/// The landmark p_N (in N) in camera coordinates.
template <class S>
inline Vec3<S> camera_point(const Camera<S>& cam, const State<S>& x, const Vec3<S>& p_N) noexcept {
  return cam.R_SC.transpose() * (x.R.transpose() * (p_N - x.r) - cam.t_S);
}

/// Noise-free prediction h(x) of the pixel of the landmark p_N (in N; p_N = R_NB(t) p_B).
template <class S>
inline Vec2<S> camera_predict(const Camera<S>& cam, const State<S>& x, const Vec3<S>& p_N) noexcept {
  return camera_project<S>(cam, camera_point<S>(cam, x, p_N));
}

/// d h(phi(x, xi)) / d xi at xi = 0 (2 x 12; zero in d_omega, d_v).
template <class S>
inline Eigen::Matrix<S, 2, 12> camera_jacobian(const Camera<S>& cam, const State<S>& x,
                                               const Vec3<S>& p_N) noexcept {
  const Vec3<S> d = x.R.transpose() * (p_N - x.r);
  const Vec3<S> q = cam.R_SC.transpose() * (d - cam.t_S);
  const S iz = S(1) / q(2);
  Eigen::Matrix<S, 2, 3> P;
  P << cam.fx * iz, S(0), -cam.fx * q(0) * iz * iz, S(0), cam.fy * iz, -cam.fy * q(1) * iz * iz;
  const Eigen::Matrix<S, 2, 3> PR = P * cam.R_SC.transpose();
  Eigen::Matrix<S, 2, 12> H = Eigen::Matrix<S, 2, 12>::Zero();
  H.template block<2, 3>(0, 0) = PR * so3::hat<S>(d);
  H.template block<2, 3>(0, 3) = -PR;
  return H;
}

/// Pixel noise covariance per landmark: sigma_px^2 I2.
template <class S>
inline Eigen::Matrix<S, 2, 2> camera_covariance(const Camera<S>& cam) noexcept {
  return Eigen::Matrix<S, 2, 2>::Identity() * (cam.sigma_px * cam.sigma_px);
}

/// Whether the landmark (p_B, outward unit n_B, in B) is seen; its noise-free pixel in *uv when it projects.
template <class S>
inline Visibility landmark_visibility(const Camera<S>& cam, const geometry::Shape<S>& shape,
                                      const CameraView<S>& w, const Vec3<S>& p_B, const Vec3<S>& n_B,
                                      Vec2<S>* uv = nullptr) noexcept {
  const Vec3<S> to_cam = w.c_B - p_B;
  const S dist = to_cam.norm();
  if (!(n_B.dot(to_cam) >= w.cos_emission * dist)) return Visibility::emission;
  if (!(n_B.dot(w.sun_B) >= w.cos_incidence)) return Visibility::incidence;
  const Vec3<S> q = w.R_BC.transpose() * (-to_cam);
  if (!(q(2) > S(0))) return Visibility::behind;
  const Vec2<S> px = camera_project<S>(cam, q);
  if (uv) *uv = px;
  if (!camera_in_image<S>(cam, px)) return Visibility::outside_image;
  if (shape.any_hit(p_B, Vec3<S>(to_cam / dist), cam.occlusion_tol, dist)) return Visibility::occluded;
  return Visibility::visible;
}

/// One image: the landmarks seen (at most Max, in map order) with their measured pixels.
template <class S, int Max>
struct CameraImage {
  int count = 0;                 ///< landmarks reported (the first `count` slots are valid)
  int candidates = 0;            ///< landmarks seen (count = min(candidates, Max))
  std::array<int, Max> index{};  ///< map indices of the landmarks reported
  Eigen::Matrix<S, 2, Max> pixel = Eigen::Matrix<S, 2, Max>::Zero();  ///< measured pixels [px]
};

/// Simulate an image of the true state: visibility and pixels from `truth` (the map with its error), pixel
/// noise sigma_px * noise.col(slot) from the caller's standard-normal draws. Status::non_finite_input (and
/// an empty image) if the state, R_NB or the Sun direction is not finite.
template <class S, int Max>
inline Status camera_image(const Camera<S>& cam, const geometry::Shape<S>& shape, const LandmarkMap<S>& truth,
                           const State<S>& x, const Mat3<S>& R_NB, const Vec3<S>& sun_N,
                           const Eigen::Matrix<S, 2, Max>& noise, CameraImage<S, Max>& img) noexcept {
  img.count = 0;
  img.candidates = 0;
  if (!(x.all_finite() && R_NB.allFinite() && sun_N.allFinite() && sun_N.norm() > S(0)))
    return Status::non_finite_input;
  const CameraView<S> w = camera_view<S>(cam, x, R_NB, sun_N);
  const int n = truth.size();
  for (int k = 0; k < n; ++k) {
    Vec2<S> uv;
    const size_t kk = static_cast<size_t>(k);
    if (landmark_visibility<S>(cam, shape, w, truth.position[kk], truth.normal[kk], &uv) !=
        Visibility::visible)
      continue;
    if (img.count < Max) {
      img.index[static_cast<size_t>(img.count)] = k;
      img.pixel.col(img.count) = uv + cam.sigma_px * noise.col(img.count);
      ++img.count;
    }
    ++img.candidates;
  }
  return Status::ok;
}

/// The filter's side of an image: predicted pixels z (2 per landmark, [u0 v0 u1 v1 ...]) and the stacked
/// Jacobian H (rows 2k, 2k+1 for slot k) of the first img.count slots, from the filter's map; the rest
/// is zeroed.
template <class S, int Max>
inline void camera_predict_image(const Camera<S>& cam, const LandmarkMap<S>& map,
                                 const CameraImage<S, Max>& img, const State<S>& x, const Mat3<S>& R_NB,
                                 Eigen::Matrix<S, 2 * Max, 1>& z, Eigen::Matrix<S, 2 * Max, 12>& H) noexcept {
  z.setZero();
  H.setZero();
  for (int k = 0; k < img.count; ++k) {
    const Vec3<S> p_N = R_NB * map.position[static_cast<size_t>(img.index[static_cast<size_t>(k)])];
    z.template segment<2>(2 * k) = camera_predict<S>(cam, x, p_N);
    H.template block<2, 12>(2 * k, 0) = camera_jacobian<S>(cam, x, p_N);
  }
}

}  // namespace tse3gnc::sensors
