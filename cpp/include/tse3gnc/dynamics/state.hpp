// The state on TSE(3) and the rigid body, shared by dynamics, filter, control and simulation.
#pragma once

#include "tse3gnc/conventions.hpp"

namespace tse3gnc {

/// x = (g, V) in TSE(3): R maps S to N, r is the centre of mass in N, omega and v are in S
/// (r_dot = R v, R_dot = R omega^). docs/design.md section 2.
template <class S>
struct State {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> r = Vec3<S>::Zero();
  Vec3<S> omega = Vec3<S>::Zero();
  Vec3<S> v = Vec3<S>::Zero();

  Vec6<S> twist() const noexcept {
    Vec6<S> V;
    V << omega, v;
    return V;
  }
  bool all_finite() const noexcept {
    return R.allFinite() && r.allFinite() && omega.allFinite() && v.allFinite();
  }
};

/// Mass m and inertia J (about the centre of mass, in S): I = blockdiag(J, m I3) (Eq. 11).
template <class S>
struct RigidBody {
  S mass = S(1);
  Mat3<S> J = Mat3<S>::Identity();
};

}  // namespace tse3gnc
