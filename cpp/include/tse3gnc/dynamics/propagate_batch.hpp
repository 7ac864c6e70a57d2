// Propagation of W states at once (the UKF's sigma points, filter/ukf.hpp): the states are gathered into one
// State<Pack<W>> (structure of arrays, simd/pack.hpp) and advanced by the same rkmk4_step template the
// scalar path uses, so the dynamics stay written once and each lane gives the scalar result. Available
// for the RKMK4 integrator and the fields that have a pack form (Degree2; a runtime-selected Model when it
// holds one); otherwise batch_available() is false and the caller takes the scalar path.
#pragma once

#include <type_traits>

#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/rkmk4.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/simd/pack.hpp"

namespace tse3gnc::gravity {
template <class S>
class Model;  // gravity/model.hpp (not included here: a caller with a Model has it)
}  // namespace tse3gnc::gravity

namespace tse3gnc::dynamics {

namespace detail {

/// The spin rotation of the step, lane by lane (the scalar SpinPair per lane; one sincos when the lanes
/// share the time, as a batch of sigma points does).
template <int W>
struct SpinPair<simd::Pack<W>> {
  using P = simd::Pack<W>;
  P c0, s0, c1, s1, cd, sd;
  SpinPair(const P& spin_rate, const P& t, const P& h) noexcept {
    bool same = true;
    for (int i = 1; i < W; ++i)
      same = same && spin_rate.v[i] == spin_rate.v[0] && t.v[i] == t.v[0] && h.v[i] == h.v[0];
    for (int i = 0; i < W; ++i) {
      if (same && i > 0) {
        c0.v[i] = c0.v[0], s0.v[i] = s0.v[0], c1.v[i] = c1.v[0], s1.v[i] = s1.v[0];
        cd.v[i] = cd.v[0], sd.v[i] = sd.v[0];
        continue;
      }
      const SpinPair<double> sp(spin_rate.v[i], t.v[i], h.v[i]);
      c0.v[i] = sp.c0, s0.v[i] = sp.s0, c1.v[i] = sp.c1, s1.v[i] = sp.s1, cd.v[i] = sp.cd, sd.v[i] = sp.sd;
    }
  }
};

}  // namespace detail

/// The pack form of a field, when it has one: a Degree2 field with its coefficients in every lane (the
/// constructor forms the same products as the double one's, so every lane holds the double field).
template <int W, class Field>
struct BatchField {
  static constexpr bool exists = false;
};
template <int W>
struct BatchField<W, gravity::Degree2<double>> {
  static constexpr bool exists = true;
  using P = simd::Pack<W>;
  using Type = gravity::Degree2<P>;
  static bool make(const gravity::Degree2<double>& f, Type& out) noexcept {
    out = Type(P(f.mu()), P(f.c20()), P(f.c22()), P(f.r_ref()));
    return true;
  }
};
/// A runtime-selected field (Python's): batched when it holds a Degree2 field.
template <int W, class S>
struct BatchField<W, gravity::Model<S>> {
  static constexpr bool exists = std::is_same_v<S, double>;
  using Type = gravity::Degree2<simd::Pack<W>>;
  static bool make(const gravity::Model<S>& f, Type& out) noexcept {
    const auto* d2 = f.template get_if<gravity::Degree2<S>>();
    return d2 != nullptr && BatchField<W, gravity::Degree2<double>>::make(*d2, out);
  }
};

/// A field and a body in pack form, made once per filter (or per call) and reused for every batch.
template <int W, class Field>
struct BatchDynamics {
  using P = simd::Pack<W>;
  typename BatchField<W, Field>::Type field{};
  RigidBody<P> body{};
  bool ok = false;

  /// Build the pack forms; ok is false if the method or the field has no batched path.
  void make(Method method, const RigidBody<double>& b, const Field& f) noexcept {
    ok = method == Method::rkmk4 && BatchField<W, Field>::make(f, field);
    body.mass = P(b.mass);
    body.J = b.J.template cast<P>();
  }
};

/// Gather W states into one pack state and scatter it back.
template <int W>
inline State<simd::Pack<W>> gather(const State<double> (&x)[W]) noexcept {
  State<simd::Pack<W>> p;
  for (int i = 0; i < W; ++i) {
    simd::set_lane(p.R, i, x[i].R);
    simd::set_lane(p.r, i, x[i].r);
    simd::set_lane(p.omega, i, x[i].omega);
    simd::set_lane(p.v, i, x[i].v);
  }
  return p;
}
template <int W>
inline void scatter(const State<simd::Pack<W>>& p, State<double> (&x)[W]) noexcept {
  for (int i = 0; i < W; ++i) {
    x[i].R = simd::lane(p.R, i);
    x[i].r = simd::lane(p.r, i);
    x[i].omega = simd::lane(p.omega, i);
    x[i].v = simd::lane(p.v, i);
  }
}

/// As propagate() (RKMK4, `substeps` equal steps, u_c held) for W states packed in x; the status is ok only
/// if every lane succeeded, and on failure x is unchanged.
// (Not [[gnu::flatten]]: inlining the whole step made it 1.5x slower with GCC 12, measured.)
template <int W, class Field>
inline Status propagate_batch(const BatchDynamics<W, Field>& d, double spin_rate, double t,
                              const Vec6<double>& u_c, double dt, int substeps,
                              State<simd::Pack<W>>& x) noexcept {
  using P = simd::Pack<W>;
  if (!d.ok || substeps < 1) return Status::invalid_argument;
  const double h = dt / static_cast<double>(substeps);  // as propagate()
  const Vec6<P> u = u_c.template cast<P>();
  State<P> y = x;
  for (int i = 0; i < substeps; ++i) {
    const Status s =
        rkmk4_step<P>(d.body, d.field, P(spin_rate), P(t + static_cast<double>(i) * h), u, P(h), y);
    if (s != Status::ok) return s;
  }
  x = y;
  return Status::ok;
}

}  // namespace tse3gnc::dynamics
