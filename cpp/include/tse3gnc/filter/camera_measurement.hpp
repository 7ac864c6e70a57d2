// A camera image of surface landmarks as a measurement of the filter core (model_contract.hpp; docs/
// design.md, "Optical navigation"): M = 2 Max rows [u0 v0 u1 v1 ...] (pixels), one group of 2 rows per
// landmark slot, the first image.count slots active (a fixed maximum, masked: no allocation). Each landmark
// is gated on its own (chi-square with 2 degrees of freedom, `gate`), so one bad match is dropped and the
// others are used. The prediction is the pinhole projection of the filter's map point (sensors/camera.hpp,
// the map without the truth's map error), the residual is z - z_hat, the noise sigma_px^2 I2, and the
// Jacobian the camera's (2 x 12, TSE(3) coordinates, zero in the bias) mapped to the model's coordinates
// (sensor_jacobian.hpp).
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/sensor_jacobian.hpp"
#include "tse3gnc/sensors/camera.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"

namespace tse3gnc::filter {

template <class S, int Max>
struct CameraMeasurement {
  static constexpr int M = 2 * Max, group = 2;
  using Vec2 = Eigen::Matrix<S, 2, 1>;

  const sensors::Camera<S>* camera = nullptr;
  const sensors::LandmarkMap<S>* map = nullptr;  ///< the filter's map (nominal)
  const sensors::CameraImage<S, Max>* image = nullptr;
  Mat3<S> R_NB = Mat3<S>::Identity();  ///< body attitude at the image time
  /// NIS threshold of one landmark (2 dof); <= 0: off. Default: the 1 - 1e-3 quantile (13.8).
  S gate = S(13.815510557964274);

  /// The rows z of the image (its pixels, slot by slot).
  static Eigen::Matrix<S, M, 1> rows(const sensors::CameraImage<S, Max>& img) noexcept {
    return Eigen::Map<const Eigen::Matrix<S, M, 1>>(img.pixel.data());
  }

  bool active(int g) const noexcept { return g < image->count; }
  Vec3<S> landmark_N(int g) const noexcept {
    return R_NB * map->position[static_cast<size_t>(image->index[static_cast<size_t>(g)])];
  }
  template <class Mo>
  Vec2 predict(const Mo&, const typename Mo::State& x, int g) const noexcept {
    return sensors::camera_predict<S>(*camera, x, landmark_N(g));
  }
  template <class Mo>
  Vec2 residual(const Mo&, const Vec2& z, const Vec2& z_hat, int) const noexcept {
    return z - z_hat;
  }
  template <class Mo>
  Eigen::Matrix<S, 2, 2> noise(const Mo&, const Vec2&, int) const noexcept {
    return sensors::camera_covariance<S>(*camera);
  }
  S group_gate() const noexcept { return gate; }
  template <class Mo>
  Eigen::Matrix<S, 2, Mo::N> jacobian(const Mo& m, const typename Mo::State& x, int g) const noexcept {
    return model_jacobian<Mo, 2>(m, x, sensors::camera_jacobian<S>(*camera, x, landmark_N(g)));
  }
};

}  // namespace tse3gnc::filter
