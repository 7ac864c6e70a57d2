// tse3gnc conventions, in one place (docs/design.md section 2).
//
// Units: SI everywhere (m, s, kg, rad, N, N m, m^3/s^2).
// Frames: N  small-body inertial frame (origin at the body's centre of mass, equal to B at t = 0);
//         B  small-body-fixed principal-axis frame (x longest axis, z shortest), spinning about z;
//         S  spacecraft body frame (principal axes of J).
// Pose g = (R, r): R maps S components to N components (v_N = R v_S); r is the position in N.
// Ordering: [rotation; translation] for tangent vectors xi = [Theta; rho], twists V = [omega; v] (both in S),
//           wrenches u = [M; F] (in S), inertia I = blockdiag(J, m I3).
#pragma once

#include <Eigen/Core>

#include "tse3gnc/status.hpp"

namespace tse3gnc {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Mat4 = Eigen::Matrix<S, 4, 4>;
template <class S>
using Mat6 = Eigen::Matrix<S, 6, 6>;

namespace tol {
// Small-angle switch points, one per coefficient family (docs/design.md sections 2-3). Below the switch a
// Taylor series in theta^2 is used, with enough terms that its truncation error is below 1e-20 relative at
// the switch; above it the closed form. At theta = 0.5 the closed forms' cancellation errors are 6e-15
// ((t - sin t)/t^3), 2e-14 and 7e-13 (the second and third Q coefficients, which multiply terms smaller by
// t^2 and t^3) and 1e-14 (the inverse-Jacobian coefficient), measured against mpmath; the functions built
// from them stay within 1e-14 (exp, log) and 1e-12 (Jacobians) relative (tests/cpp/test_lie_accuracy.cpp).
inline constexpr double exp_series = 1e-4;  ///< sin(t)/t, (1-cos t)/t^2: no cancellation, series only near 0
inline constexpr double jac_series = 0.5;   ///< (t - sin t)/t^3 and the SE(3) Q coefficients
inline constexpr double jacinv_series = 0.5;  ///< (1 - (t/2)cot(t/2))/t^2
inline constexpr double log_series = 1e-8;    ///< atan2(n, w)/n in the quaternion log

/// The switch points per scalar type (issue 17). In float the closed forms of the Jacobian coefficients
/// lose ~eps_f/t^2 to cancellation (c3 errs 4e-4 relative at t = 0.5) while the 12-term series in float stays
/// at ~1e-7 up to t = 3.5 (the 1/t^2 coefficient up to 2.8, its radius being 2 pi): float switches there.
/// Measured in tests/cpp/test_float.cpp and docs/embedded.md.
template <class S>
struct series_switch {
  static constexpr double exp = exp_series, jac = jac_series, jacinv = jacinv_series, log = log_series;
};
template <>
struct series_switch<float> {
  static constexpr double exp = exp_series, jac = 3.5, jacinv = 2.8, log = log_series;
};
}  // namespace tol

}  // namespace tse3gnc
