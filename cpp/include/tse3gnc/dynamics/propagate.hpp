// Integrator selection and multi-step propagation (docs/design.md section 4).
#pragma once

#include "tse3gnc/dynamics/lgvi.hpp"
#include "tse3gnc/dynamics/rkmk4.hpp"

namespace tse3gnc::dynamics {

enum class Method { lgvi, rkmk4 };

/// One step of the chosen method; on failure x is unchanged.
template <class S, class Field>
inline Status step(Method method, const RigidBody<S>& body, const Field& f, detail::nd<S> spin_rate,
                   detail::nd<S> t, const detail::nd<Vec6<S>>& u_c, detail::nd<S> dt, State<S>& x) noexcept {
  switch (method) {
    case Method::lgvi:
      return lgvi_step<S>(body, f, spin_rate, t, u_c, dt, x);
    case Method::rkmk4:
      return rkmk4_step<S>(body, f, spin_rate, t, u_c, dt, x);
  }
  return Status::invalid_argument;
}

/// Advance by dt in `substeps` equal steps (u_c held); on failure x is unchanged.
template <class S, class Field>
inline Status propagate(Method method, const RigidBody<S>& body, const Field& f, detail::nd<S> spin_rate,
                        detail::nd<S> t, const detail::nd<Vec6<S>>& u_c, detail::nd<S> dt, int substeps,
                        State<S>& x) noexcept {
  if (substeps < 1) return Status::invalid_argument;
  const S h = dt / static_cast<S>(substeps);
  State<S> y = x;
  for (int i = 0; i < substeps; ++i) {
    const Status s = step<S>(method, body, f, spin_rate, t + static_cast<S>(i) * h, u_c, h, y);
    if (s != Status::ok) return s;
  }
  x = y;
  return Status::ok;
}

}  // namespace tse3gnc::dynamics
