// The reference a guidance law hands to the tracking controller (docs/design.md section 7).
#pragma once

#include "tse3gnc/conventions.hpp"

namespace tse3gnc {

/// Reference state: R the reference attitude (S_ref to N); r, v, a the reference position, inertial velocity
/// and inertial acceleration, all in N; omega and omega_dot the reference body rate and its derivative, in
/// S_ref (so R_dot = R omega^).
template <class S>
struct Reference {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> r = Vec3<S>::Zero();
  Vec3<S> v = Vec3<S>::Zero();
  Vec3<S> a = Vec3<S>::Zero();
  Vec3<S> omega = Vec3<S>::Zero();
  Vec3<S> omega_dot = Vec3<S>::Zero();
};

}  // namespace tse3gnc
