// Hover guidance: a fixed point in B (above the surface of the spinning body) or in N, and a constant
// attitude.
//
// B spins about z at spin_rate: R_NB(t) = exp(spin_rate t e_z^) (docs/design.md section 4). A point p_B fixed
// in B moves in N on a circle: r = R_NB(t) p_B, v = w_b x r, a = w_b x (w_b x r), w_b = spin_rate e_z. The
// paper's hover holds "a desired position in the inertial frame"; over a spinning body the useful hover is
// body-fixed (docs/design.md section 7).
#pragma once

#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/guidance/reference.hpp"

namespace tse3gnc::guidance {

enum class PointFrame : std::uint8_t { body, inertial };

template <class S>
struct Hover {
  Vec3<S> point = Vec3<S>::Zero();  ///< in B (frame = body) or in N (frame = inertial), m
  PointFrame frame = PointFrame::body;
  S spin_rate = S(0);                      ///< the small body's spin about z, rad/s
  Mat3<S> attitude = Mat3<S>::Identity();  ///< constant reference attitude, S_ref to N

  /// The reference at time t (the state is not used: hovering needs no closest-point search).
  Reference<S> reference(S t, const State<S>& /*x_hat*/) const noexcept {
    Reference<S> ref;
    ref.R = attitude;
    if (frame == PointFrame::inertial) {
      ref.r = point;
      return ref;
    }
    using std::cos;
    using std::sin;
    const S c = cos(spin_rate * t), s = sin(spin_rate * t);
    ref.r << c * point(0) - s * point(1), s * point(0) + c * point(1), point(2);
    const Vec3<S> wb(S(0), S(0), spin_rate);
    ref.v = wb.cross(ref.r);
    ref.a = wb.cross(ref.v);
    return ref;
  }
};

}  // namespace tse3gnc::guidance
