// Rigid-body equations of motion on TSE(3) (paper Eq. 11 with ad* from Eq. 13, docs/design.md sections 3-4)
// and the validation of a body's mass properties.
//   g_dot = g V^,  I V_dot = ad*_V I V + u,  I = blockdiag(J, m I3),  V = [omega; v],  u = [M; F] (all in S)
// which is J omega_dot = J omega x omega + M and m v_dot = m v x omega + F.
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/lie/se3.hpp"

namespace tse3gnc::dynamics {

/// V_dot from I V_dot = ad*_V I V + u (Eq. 11). J is inverted through a 3x3 solve each call.
template <class S>
inline Vec6<S> twist_rate(const RigidBody<S>& body, const Vec6<S>& V, const Vec6<S>& u_total) noexcept {
  const Vec3<S> w = V.template head<3>(), v = V.template tail<3>();
  const Vec3<S> Jw = body.J * w;
  Vec6<S> out;
  out.template head<3>() = body.J.inverse() * (Jw.cross(w) + u_total.template head<3>());
  out.template tail<3>() = v.cross(w) + u_total.template tail<3>() / body.mass;
  return out;
}

/// The outcome of the mass-property checks, most basic first.
enum class BodyCheck : std::uint8_t {
  ok = 0,
  mass_not_positive,      ///< mass <= 0 or not finite
  inertia_not_finite,     ///< J holds NaN or Inf
  inertia_not_symmetric,  ///< |J - J^T| > 1e-9 (1 + max|J|)
  inertia_not_positive,   ///< an eigenvalue of J <= 0
  triangle_inequality,    ///< principal moments violate J1 + J2 >= J3 (every permutation)
};

inline const char* to_string(BodyCheck c) noexcept {
  switch (c) {
    case BodyCheck::ok:
      return "ok";
    case BodyCheck::mass_not_positive:
      return "mass must be a finite number > 0";
    case BodyCheck::inertia_not_finite:
      return "inertia must be finite";
    case BodyCheck::inertia_not_symmetric:
      return "inertia must be symmetric";
    case BodyCheck::inertia_not_positive:
      return "inertia must be positive definite";
    case BodyCheck::triangle_inequality:
      return "inertia principal moments must satisfy the triangle inequality J1 + J2 >= J3";
  }
  return "unknown";
}

/// Check a body: m > 0 finite, J symmetric positive definite with principal moments obeying the triangle
/// inequality (a physical mass distribution; a small relative slack of 1e-12 for round-off).
template <class S>
inline BodyCheck check_body(const RigidBody<S>& body) noexcept {
  using std::abs;
  if (!std::isfinite(body.mass) || !(body.mass > S(0))) return BodyCheck::mass_not_positive;
  if (!body.J.allFinite()) return BodyCheck::inertia_not_finite;
  const S scale = body.J.cwiseAbs().maxCoeff();
  if ((body.J - body.J.transpose()).cwiseAbs().maxCoeff() > S(1e-9) * (1 + scale))
    return BodyCheck::inertia_not_symmetric;
  const Mat3<S> Js = (body.J + body.J.transpose()) / 2;
  Eigen::SelfAdjointEigenSolver<Mat3<S>> es;
  es.computeDirect(Js, Eigen::EigenvaluesOnly);
  const Vec3<S> l = es.eigenvalues();  // ascending
  // Relative to the largest moment, so that the test does not depend on J's units: computeDirect returns
  // ~1e-17 rather than 0 for the singular diag(0, 1, 1), which an absolute threshold would accept.
  if (!(l(0) > S(1e-12) * l(2))) return BodyCheck::inertia_not_positive;
  if (l(0) + l(1) < l(2) * (1 - S(1e-12))) return BodyCheck::triangle_inequality;
  return BodyCheck::ok;
}

template <class S>
inline bool is_valid(const RigidBody<S>& body) noexcept {
  return check_body(body) == BodyCheck::ok;
}

/// Status form of check_body for the step functions.
template <class S>
inline Status validate(const RigidBody<S>& body) noexcept {
  return is_valid(body) ? Status::ok : Status::invalid_argument;
}

/// Kinetic energy 1/2 omega^T J omega + 1/2 m |v|^2.
template <class S>
inline S kinetic_energy(const RigidBody<S>& body, const State<S>& x) noexcept {
  return (x.omega.dot(body.J * x.omega) + body.mass * x.v.squaredNorm()) / 2;
}

/// Total angular momentum in N about the origin of N: r x m v_N + R J omega.
template <class S>
inline Vec3<S> angular_momentum_N(const RigidBody<S>& body, const State<S>& x) noexcept {
  return x.r.cross(body.mass * (x.R * x.v)) + x.R * (body.J * x.omega);
}

}  // namespace tse3gnc::dynamics
