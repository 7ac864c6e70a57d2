// Constant attitude references: from a rotation vector (Eq. 5, 8) or from Euler angles with a stated
// sequence.
//
// Euler sequences follow scipy.spatial.transform.Rotation.from_euler: three letters from {x, y, z}, no two
// consecutive equal; lower case = extrinsic (rotations about the fixed axes, "xyz": R = Rz(c) Ry(b) Rx(a)),
// upper case = intrinsic (rotations about the moving axes, "XYZ": R = Rx(a) Ry(b) Rz(c)). Angles in rad.
#pragma once

#include <cmath>
#include <limits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::guidance {

/// R = exp(Theta^), Theta = angle * axis (the paper's Tables are read as rotation vectors, docs/design.md
/// section 9).
template <class S>
inline Mat3<S> rotation_from_rotvec(const Vec3<S>& theta) noexcept {
  return so3::exp<S>(theta);
}

namespace detail {
inline int euler_axis(char c) noexcept {
  switch (c) {
    case 'x':
    case 'X':
      return 0;
    case 'y':
    case 'Y':
      return 1;
    case 'z':
    case 'Z':
      return 2;
    default:
      return -1;
  }
}
inline bool is_upper(char c) noexcept {
  return c == 'X' || c == 'Y' || c == 'Z';
}
}  // namespace detail

/// True if seq is a valid sequence: 3 letters of one case from {x,y,z}, no two consecutive axes equal.
inline bool euler_sequence_valid(const char* seq) noexcept {
  if (seq == nullptr) return false;
  for (int i = 0; i < 3; ++i)
    if (seq[i] == '\0' || detail::euler_axis(seq[i]) < 0) return false;
  if (seq[3] != '\0') return false;
  const bool up = detail::is_upper(seq[0]);
  if (detail::is_upper(seq[1]) != up || detail::is_upper(seq[2]) != up) return false;
  return detail::euler_axis(seq[0]) != detail::euler_axis(seq[1]) &&
         detail::euler_axis(seq[1]) != detail::euler_axis(seq[2]);
}

/// Rotation from Euler angles (rad) in the stated sequence; a NaN matrix if the sequence is invalid
/// (check with euler_sequence_valid first; this function never throws).
template <class S>
inline Mat3<S> rotation_from_euler(const Vec3<S>& angles, const char* seq) noexcept {
  if (!euler_sequence_valid(seq)) return Mat3<S>::Constant(std::numeric_limits<S>::quiet_NaN());
  Mat3<S> R = Mat3<S>::Identity();
  const bool intrinsic = detail::is_upper(seq[0]);
  for (int k = 0; k < 3; ++k) {
    const Mat3<S> Rk = so3::exp<S>(angles(k) * Vec3<S>::Unit(detail::euler_axis(seq[k])));
    R = intrinsic ? Mat3<S>(R * Rk) : Mat3<S>(Rk * R);
  }
  return R;
}

}  // namespace tse3gnc::guidance
