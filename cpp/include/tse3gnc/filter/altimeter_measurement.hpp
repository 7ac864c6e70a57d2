// A laser-altimeter return as a measurement of the filter core (model_contract.hpp; docs/design.md,
// "Optical navigation"): one row, the range [m]; inactive when the sensor had no return or the estimate's
// ray misses the shape (nothing to predict). The prediction casts the ray against the shape's BVH
// (sensors/altimeter.hpp) at the state it is given: the UKF's sigma points each cast their own ray, so the
// unscented update sees the surface's slope and its edges as they are (31 casts of ~1 us on the Bennu
// meshes per update, against a 10 Hz budget). A sigma point whose ray misses (past the limb, or through a
// gap between faces at round-off) is given the range to the plane of the face the estimate's ray hits, the
// continuation of the surface the estimate sees, instead of no value. The EKF's Jacobian is the altimeter's
// (the hit face's plane held fixed; exact inside a face), mapped to the model's coordinates
// (sensor_jacobian.hpp). A single-group measurement: the filter's `gate` option applies (filter_core.hpp).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/sensor_jacobian.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/sensors/altimeter.hpp"

namespace tse3gnc::filter {

template <class S>
struct AltimeterMeasurement {
  static constexpr int M = 1, group = 1;
  using Vec1 = Eigen::Matrix<S, 1, 1>;

  const sensors::Altimeter<S>* altimeter = nullptr;
  const geometry::Shape<S>* shape = nullptr;
  Mat3<S> R_NB = Mat3<S>::Identity();
  bool valid = false;  ///< a return, and the estimate's ray hits the shape
  int face = -1;       ///< the face the estimate's ray hits (the fallback plane of sigma points that miss)

  /// The measurement of the return z (z.valid: there was one) at the filter's estimate x_hat.
  template <class StateT>
  static AltimeterMeasurement make(const sensors::Altimeter<S>& alt, const geometry::Shape<S>& shape,
                                   const Mat3<S>& R_NB, const StateT& x_hat,
                                   const sensors::AltimeterReturn<S>& z) noexcept {
    AltimeterMeasurement m;
    m.altimeter = &alt;
    m.shape = &shape;
    m.R_NB = R_NB;
    const sensors::AltimeterReturn<S> h = sensors::altimeter_predict<S>(alt, shape, x_hat, R_NB);
    m.valid = z.valid && std::isfinite(z.range) && h.valid;
    m.face = h.face;
    return m;
  }

  /// The ray cast at x, or the range to the fallback plane (face) if it misses.
  sensors::AltimeterReturn<S> cast(const tse3gnc::State<S>& x) const noexcept {
    sensors::AltimeterReturn<S> h = sensors::altimeter_predict<S>(*altimeter, *shape, x, R_NB);
    if (h.valid || face < 0) return h;
    const Vec3<S> o = R_NB.transpose() * (x.r + x.R * altimeter->t_S);
    const Vec3<S> d = R_NB.transpose() * (x.R * altimeter->boresight_S);
    const Vec3<S>& n = shape->normal(face);
    h.range = n.dot(shape->vertex(face, 0) - o) / n.dot(d);
    h.face = face;
    h.valid = std::isfinite(h.range);
    return h;
  }

  bool active(int) const noexcept { return valid; }
  template <class Mo>
  Vec1 predict(const Mo&, const typename Mo::State& x, int) const noexcept {
    return Vec1(cast(x).range);
  }
  template <class Mo>
  Vec1 residual(const Mo&, const Vec1& z, const Vec1& z_hat, int) const noexcept {
    return z - z_hat;
  }
  template <class Mo>
  Eigen::Matrix<S, 1, 1> noise(const Mo&, const Vec1&, int) const noexcept {
    return Eigen::Matrix<S, 1, 1>(sensors::altimeter_variance<S>(*altimeter));
  }
  static constexpr S group_gate() noexcept { return S(0); }  ///< one group: the filter's gate applies
  template <class Mo>
  Eigen::Matrix<S, 1, Mo::N> jacobian(const Mo& m, const typename Mo::State& x, int) const noexcept {
    return model_jacobian<Mo, 1>(m, x, sensors::altimeter_jacobian<S>(*altimeter, *shape, x, R_NB, cast(x)));
  }
};

}  // namespace tse3gnc::filter
