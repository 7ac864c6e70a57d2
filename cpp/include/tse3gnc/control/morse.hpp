// The Morse function on SO(3) of the tracking law (paper Eq. 55) and its potential.
//
// With Q = eps_R = R_ref^T R and A = diag(a1 > a2 > a3 >= 1):
//   potential  Phi(Q) = tr(A (I - Q)) = sum_i a_i (1 - e_i^T Q e_i)   >= 0, zero only at Q = I;
//   gradient   s(Q)   = sum_i a_i (Q^T e_i) x e_i,   so Phi(Q exp(d^)) = Phi(Q) + s^T d + O(d^2);
//   rate       s_dot  = (tr(A Q) I - Q^T A) w,       for Q_dot = Q w^ (w the body-frame error rate).
// Phi has four critical points (Q = I and the rotations by pi about e_1, e_2, e_3), which is why the
// closed loop is almost globally, not globally, asymptotically stable. The distinct a_i make them isolated.
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"

namespace tse3gnc::control {

/// A = diag(a) with a = (a1, a2, a3).
template <class S>
inline S morse_potential(const Mat3<S>& Q, const Vec3<S>& a) noexcept {
  return a(0) * (1 - Q(0, 0)) + a(1) * (1 - Q(1, 1)) + a(2) * (1 - Q(2, 2));
}

/// s(Q) = sum_i a_i (Q^T e_i) x e_i (Eq. 55, first line); (Q^T e_i) is the i-th row of Q.
template <class S>
inline Vec3<S> morse_gradient(const Mat3<S>& Q, const Vec3<S>& a) noexcept {
  Vec3<S> s = Vec3<S>::Zero();
  for (int i = 0; i < 3; ++i) s += a(i) * Vec3<S>(Q.row(i).transpose()).cross(Vec3<S>::Unit(i));
  return s;
}

/// s_dot = (tr(A Q) I - Q^T A) w (Eq. 55, second line), w the body-frame rate of Q (Q_dot = Q w^).
template <class S>
inline Vec3<S> morse_rate(const Mat3<S>& Q, const Vec3<S>& a, const Vec3<S>& w) noexcept {
  const S trAQ = a(0) * Q(0, 0) + a(1) * Q(1, 1) + a(2) * Q(2, 2);
  return trAQ * w - Q.transpose() * a.cwiseProduct(w);
}

}  // namespace tse3gnc::control
