// Laser altimeter (docs/design.md, sensors): the range along its boresight b (unit, in S), from its
// position t_S (from the centre of mass, in S), to the first surface hit on the shape (ray-triangle
// intersection through the BVH), up to max_range; no return when the ray misses or the hit is farther.
//   ray in B: o = R_NB^T (r + R t_S),  d = R_NB^T R b;   z = range + sigma n.
// Jacobian at xi = 0 with respect to xi = [Theta, rho, d_omega, d_v] (the hit face's plane, normal n,
// held fixed: exact inside a face, the surface being piecewise flat): with n_S = R^T R_NB n and
// c = n_S . b,   d range / d Theta = n_S^T (t_S^ + range b^) / c,   d range / d rho = -n_S^T / c.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/sensors/check.hpp"

namespace tse3gnc::sensors {

template <class S>
struct Altimeter {
  Vec3<S> boresight_S = Vec3<S>::UnitZ();  ///< unit direction in S
  Vec3<S> t_S = Vec3<S>::Zero();           ///< position from the centre of mass, in S [m]
  S max_range = S(7000);                   ///< [m]
  S sigma = S(0.1);                        ///< range noise, 1-sigma [m]

  void validate() const {
    check::unit<S>(boresight_S, "altimeter.boresight_S");
    check::finite<S, 3>(t_S, "altimeter.t_S");
    check::positive<S>(max_range, "altimeter.max_range");
    check::positive<S>(sigma, "altimeter.sigma");
  }
};

template <class S>
struct AltimeterReturn {
  bool valid = false;                             ///< a return (the ray hits the surface within max_range)
  S range = std::numeric_limits<S>::quiet_NaN();  ///< [m]
  int face = -1;                                  ///< the mesh face hit
};

/// Noise-free range from state x (no return if none within max_range, or if the input is not finite).
template <class S>
inline AltimeterReturn<S> altimeter_predict(const Altimeter<S>& alt, const geometry::Shape<S>& shape,
                                            const State<S>& x, const Mat3<S>& R_NB) noexcept {
  AltimeterReturn<S> out;
  if (!(x.all_finite() && R_NB.allFinite())) return out;
  const Vec3<S> o = R_NB.transpose() * (x.r + x.R * alt.t_S);
  const Vec3<S> d = R_NB.transpose() * (x.R * alt.boresight_S);
  const geometry::RayHit<S> h = shape.first_hit(o, d, S(0), alt.max_range);
  if (!h.hit()) return out;
  out.valid = true;
  out.range = h.t;
  out.face = h.face;
  return out;
}

/// d range(phi(x, xi)) / d xi at xi = 0 for the return `ret` of altimeter_predict (zero row if none).
template <class S>
inline Eigen::Matrix<S, 1, 12> altimeter_jacobian(const Altimeter<S>& alt, const geometry::Shape<S>& shape,
                                                  const State<S>& x, const Mat3<S>& R_NB,
                                                  const AltimeterReturn<S>& ret) noexcept {
  Eigen::Matrix<S, 1, 12> H = Eigen::Matrix<S, 1, 12>::Zero();
  if (!ret.valid) return H;
  const Vec3<S> n_S = x.R.transpose() * (R_NB * shape.normal(ret.face));
  const S c = n_S.dot(alt.boresight_S);
  if (!(std::abs(c) > S(0))) return H;
  H.template segment<3>(0) =
      (n_S.transpose() * (so3::hat<S>(alt.t_S) + ret.range * so3::hat<S>(alt.boresight_S))) / c;
  H.template segment<3>(3) = -n_S.transpose() / c;
  return H;
}

template <class S>
inline S altimeter_variance(const Altimeter<S>& alt) noexcept {
  return alt.sigma * alt.sigma;
}

/// Simulated return: the true range plus sigma * n (n a standard-normal draw); no return as above.
template <class S>
inline AltimeterReturn<S> altimeter_measure(const Altimeter<S>& alt, const geometry::Shape<S>& shape,
                                            const State<S>& x, const Mat3<S>& R_NB, S n) noexcept {
  AltimeterReturn<S> out = altimeter_predict<S>(alt, shape, x, R_NB);
  if (out.valid) out.range += alt.sigma * n;
  return out;
}

}  // namespace tse3gnc::sensors
