// Rate gyro (docs/design.md, sensors): the angular rate in S with white noise (angle random walk, ARW) and a
// bias b that follows a random walk (rate random walk, RRW); the axes are S's.
//   z_k = omega(t_k) + b_k + (N / sqrt(dt)) n_k,      b_{k+1} = b_k + K sqrt(dt) m_k,
// with n, m standard normal, dt the sample interval, N the ARW density [rad/s^0.5] and K the RRW density
// [rad/s^1.5]. (ARW in deg/sqrt(h) is N * 180/pi * 60; RRW in deg/h/sqrt(h) is K * 180/pi * 3600 * 60.)
// The bias is a filter state (augmented after the 12 TSE(3) components, rotation first as everywhere):
// transition F_b = I, process covariance Q_b = K^2 dt I per step of dt; dz/dxi = [0, 0, I, 0],
// dz/db = I; noise covariance (N^2 / dt) I.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/sensors/check.hpp"

namespace tse3gnc::sensors {

template <class S>
struct Gyro {
  S arw = S(1.45e-6);                 ///< angle random walk N [rad/s^0.5] (0.005 deg/sqrt(h))
  S rrw = S(1e-8);                    ///< bias (rate) random walk K [rad/s^1.5]
  S initial_bias_sigma = S(4.85e-6);  ///< 1-sigma of the turn-on bias [rad/s] (1 deg/h), per axis

  void validate() const {
    check::positive<S>(arw, "gyro.arw");
    check::non_negative<S>(rrw, "gyro.rrw");
    check::non_negative<S>(initial_bias_sigma, "gyro.initial_bias_sigma");
  }
};

/// Noise-free prediction: omega + b.
template <class S>
inline Vec3<S> gyro_predict(const State<S>& x, const Vec3<S>& bias) noexcept {
  return x.omega + bias;
}

/// d z / d xi at xi = 0 (xi = [Theta, rho, d_omega, d_v]): [0, 0, I, 0].
template <class S>
inline Eigen::Matrix<S, 3, 12> gyro_jacobian(const State<S>&) noexcept {
  Eigen::Matrix<S, 3, 12> H = Eigen::Matrix<S, 3, 12>::Zero();
  H.template block<3, 3>(0, 6).setIdentity();
  return H;
}

/// d z / d b: I.
template <class S>
inline Mat3<S> gyro_bias_jacobian() noexcept {
  return Mat3<S>::Identity();
}

/// Measurement noise covariance for samples at interval dt (the ARW averaged over dt): (N^2 / dt) I.
template <class S>
inline Mat3<S> gyro_covariance(const Gyro<S>& g, S dt) noexcept {
  return Mat3<S>::Identity() * (g.arw * g.arw / dt);
}

/// Simulated sample with the true bias and standard-normal draws n.
template <class S>
inline Vec3<S> gyro_measure(const Gyro<S>& g, const State<S>& x, const Vec3<S>& bias, const Vec3<S>& n,
                            S dt) noexcept {
  return x.omega + bias + (g.arw / std::sqrt(dt)) * n;
}

/// Bias propagation over dt: b + K sqrt(dt) m (truth, with draws m) ...
template <class S>
inline Vec3<S> gyro_bias_step(const Gyro<S>& g, const Vec3<S>& bias, const Vec3<S>& m, S dt) noexcept {
  return bias + (g.rrw * std::sqrt(dt)) * m;
}

/// ... and its model in the filter: transition F_b = I ...
template <class S>
inline Mat3<S> gyro_bias_transition(const Gyro<S>&, S) noexcept {
  return Mat3<S>::Identity();
}

/// ... and process covariance Q_b = K^2 dt I.
template <class S>
inline Mat3<S> gyro_bias_process_covariance(const Gyro<S>& g, S dt) noexcept {
  return Mat3<S>::Identity() * (g.rrw * g.rrw * dt);
}

}  // namespace tse3gnc::sensors
