// The parameter checks of the sensor models, in one place: setup-time code that throws
// std::invalid_argument naming the field and the expected form (the per-step functions assume valid
// parameters and never throw).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/invalid_argument.hpp"

namespace tse3gnc::sensors::check {

template <class S>
inline std::string num(S x) {
  std::ostringstream os;
  os.precision(17);
  os << static_cast<double>(x);
  return os.str();
}

/// A finite number > 0.
template <class S>
inline void positive(S x, const std::string& field) {
  if (!(std::isfinite(static_cast<double>(x)) && x > S(0)))
    raise_invalid_argument(field + " must be a finite number > 0, got " + num(x));
}

/// A finite number >= 0.
template <class S>
inline void non_negative(S x, const std::string& field) {
  if (!(std::isfinite(static_cast<double>(x)) && x >= S(0)))
    raise_invalid_argument(field + " must be a finite number >= 0, got " + num(x));
}

/// An angle in [0, pi] (radians).
template <class S>
inline void angle(S x, const std::string& field) {
  if (!(std::isfinite(static_cast<double>(x)) && x >= S(0) && x <= S(3.14159265358979323846)))
    raise_invalid_argument(field + " must be an angle in [0, pi] rad, got " + num(x));
}

template <class S, int N>
inline void finite(const Eigen::Matrix<S, N, 1>& v, const std::string& field) {
  if (!v.allFinite()) raise_invalid_argument(field + " must be finite (found NaN or Inf)");
}

/// A unit-norm 3-vector (to 1e-9).
template <class S>
inline void unit(const Vec3<S>& v, const std::string& field) {
  finite<S, 3>(v, field);
  if (!(std::abs(v.norm() - S(1)) <= S(1e-9)))
    raise_invalid_argument(field + " must be a unit vector, got norm " + num(v.norm()));
}

/// A rotation matrix: R^T R = I and det R = +1 (to 1e-9).
template <class S>
inline void rotation(const Mat3<S>& R, const std::string& field) {
  if (!R.allFinite()) raise_invalid_argument(field + " must be finite (found NaN or Inf)");
  if (!((R.transpose() * R - Mat3<S>::Identity()).cwiseAbs().maxCoeff() <= S(1e-9) &&
        std::abs(R.determinant() - S(1)) <= S(1e-9)))
    raise_invalid_argument(field + " must be a rotation matrix (R^T R = I, det R = +1)");
}

}  // namespace tse3gnc::sensors::check
