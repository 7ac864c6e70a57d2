// Orbit guidance: a reference Keplerian orbit about the body's mu, in N; the reference is its point closest
// to the spacecraft (the paper's guidance logic) with that point's velocity and Keplerian acceleration.
//
// Two modes:
//   sampled     the closest of n points sampled at construction (uniform in eccentric anomaly), with its
//               velocity: the paper's logic. The reference jumps from sample to sample (spacing 2 pi a / n).
//               The search looks at the samples around the continuous closest point (closest_sample_near);
//               the paper's brute-force search over all n is closest_sample (same answer, tested).
//   continuous  the closest point of the ellipse itself, by Newton steps on the eccentric anomaly E from
//               the anomaly of the spacecraft's projection onto the orbit plane (the right basin for e well
//               below 1).
// Either way a = -mu r/|r|^3 at the reference point, for the controller's optional feed-forward.
// Elements: a > 0, e in [0, 1), i, RAAN, argp (rad), M0 the mean anomaly at t = 0 (only used by
// state_at_time). Perifocal to N: Rz(RAAN) Rx(i) Rz(argp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/guidance/reference.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::guidance {

enum class OrbitMode : std::uint8_t { sampled, continuous };

template <class S>
struct KeplerElements {
  S a = S(1);     ///< semi-major axis, m
  S e = S(0);     ///< eccentricity, [0, 1)
  S i = S(0);     ///< inclination, rad
  S raan = S(0);  ///< right ascension of the ascending node, rad
  S argp = S(0);  ///< argument of periapsis, rad
  S m0 = S(0);    ///< mean anomaly at t = 0, rad
};

/// A point of the orbit: position, velocity and Keplerian acceleration in N, and its eccentric anomaly.
template <class S>
struct OrbitPoint {
  Vec3<S> r, v, a;
  S E;
};

template <class S>
class Orbit {
 public:
  /// Samples are allocated here, once; reference() never allocates.
  Orbit(S mu, const KeplerElements<S>& el, int samples = 3600, OrbitMode mode = OrbitMode::sampled,
        const Mat3<S>& attitude = Mat3<S>::Identity())
      : mu_(mu), el_(el), mode_(mode), attitude_(attitude) {
    using std::sqrt;
    b_ = el.a * sqrt(std::max(S(0), 1 - el.e * el.e));
    n_ = sqrt(mu / (el.a * el.a * el.a));
    Q_ = so3::exp<S>(el.raan * Vec3<S>::UnitZ()) * so3::exp<S>(el.i * Vec3<S>::UnitX()) *
         so3::exp<S>(el.argp * Vec3<S>::UnitZ());
    if (valid() && samples >= 3) {
      samples_.resize(static_cast<size_t>(samples));
      const S two_pi = S(2) * S(M_PI);
      for (int k = 0; k < samples; ++k)
        samples_[static_cast<size_t>(k)] = point_at_eccentric(two_pi * k / samples);
    }
  }

  bool valid() const noexcept {
    return std::isfinite(mu_) && mu_ > 0 && std::isfinite(el_.a) && el_.a > 0 && el_.e >= 0 && el_.e < 1 &&
           std::isfinite(el_.i) && std::isfinite(el_.raan) && std::isfinite(el_.argp) &&
           std::isfinite(el_.m0);
  }

  S mu() const noexcept { return mu_; }
  const KeplerElements<S>& elements() const noexcept { return el_; }
  OrbitMode mode() const noexcept { return mode_; }
  int samples() const noexcept { return static_cast<int>(samples_.size()); }
  const Mat3<S>& attitude() const noexcept { return attitude_; }
  /// Perifocal-to-N rotation.
  const Mat3<S>& perifocal() const noexcept { return Q_; }
  S period() const noexcept { return S(2) * S(M_PI) / n_; }

  /// The orbit point at eccentric anomaly E.
  OrbitPoint<S> point_at_eccentric(S E) const noexcept {
    using std::cos;
    using std::sin;
    const S c = cos(E), s = sin(E);
    const Vec3<S> p(el_.a * (c - el_.e), b_ * s, S(0));
    const S Edot = n_ / (1 - el_.e * c);  // from Kepler's equation M = E - e sin E
    const Vec3<S> pd(-el_.a * s * Edot, b_ * c * Edot, S(0));
    OrbitPoint<S> out;
    out.r = Q_ * p;
    out.v = Q_ * pd;
    const S rn = out.r.norm();
    out.a = -mu_ / (rn * rn * rn) * out.r;
    out.E = E;
    return out;
  }

  /// The point reached at time t from M0 (Kepler's equation solved by Newton's method).
  OrbitPoint<S> state_at_time(S t) const noexcept {
    using std::cos;
    using std::sin;
    const S M = el_.m0 + n_ * t;
    S E = M + el_.e * sin(M);
    for (int k = 0; k < 30; ++k) {
      const S dE = (E - el_.e * sin(E) - M) / (1 - el_.e * cos(E));
      E -= dE;
      if (std::abs(dE) < S(1e-15)) break;
    }
    return point_at_eccentric(E);
  }

  /// Eccentric anomaly of the point of the ellipse closest to r (Newton on d/dE |p(E) - r|^2 = 0).
  S closest_eccentric(const Vec3<S>& r) const noexcept {
    using std::atan2;
    using std::cos;
    using std::sin;
    const Vec3<S> rp = Q_.transpose() * r;
    S E = atan2(rp(1) / b_, rp(0) / el_.a + el_.e);
    for (int k = 0; k < 12; ++k) {
      const S c = cos(E), s = sin(E);
      const S dx = el_.a * (c - el_.e) - rp(0), dy = b_ * s - rp(1);
      const S px = -el_.a * s, py = b_ * c;                           // dp/dE
      const S g = dx * px + dy * py;                                  // half the derivative of the distance^2
      const S gp = px * px + py * py - dx * el_.a * c - dy * b_ * s;  // and its derivative
      S step = gp > 0 ? g / gp : (g > 0 ? S(0.1) : S(-0.1));          // outside the convex basin: a safe step
      if (step > S(0.5)) step = S(0.5);
      if (step < S(-0.5)) step = S(-0.5);
      E -= step;
      if (std::abs(step) < S(1e-13)) break;
    }
    return E;
  }

  /// Distance from r to the (continuous) orbit: the position error used to judge orbit tracking.
  S distance(const Vec3<S>& r) const noexcept {
    return (point_at_eccentric(closest_eccentric(r)).r - r).norm();
  }

  /// Index of the closest sample (brute force, as the paper's logic); -1 if there are no samples.
  int closest_sample(const Vec3<S>& r) const noexcept {
    int best = -1;
    S d2 = std::numeric_limits<S>::infinity();
    for (size_t k = 0; k < samples_.size(); ++k) {
      const S dk = (samples_[k].r - r).squaredNorm();
      if (dk < d2) {
        d2 = dk;
        best = static_cast<int>(k);
      }
    }
    return best;
  }

  /// Index of the closest sample among the few around the continuous closest point (samples are uniform in
  /// E): the same as closest_sample wherever closest_eccentric finds the global minimum, at a cost
  /// independent of n.
  int closest_sample_near(const Vec3<S>& r) const noexcept {
    const int n = samples();
    if (n == 0) return -1;
    const S two_pi = S(2) * S(M_PI);
    S E = std::fmod(closest_eccentric(r), two_pi);
    if (E < 0) E += two_pi;
    const int k0 = static_cast<int>(std::lround(E / two_pi * n));
    int best = -1;
    S d2 = std::numeric_limits<S>::infinity();
    for (int j = -3; j <= 3; ++j) {
      const int k = ((k0 + j) % n + n) % n;
      const S dk = (samples_[static_cast<size_t>(k)].r - r).squaredNorm();
      if (dk < d2) {
        d2 = dk;
        best = k;
      }
    }
    return best;
  }

  const OrbitPoint<S>& sample(int k) const noexcept { return samples_[static_cast<size_t>(k)]; }

  /// The reference: the closest orbit point (sampled or continuous) with its velocity and acceleration.
  Reference<S> reference(S /*t*/, const State<S>& x_hat) const noexcept {
    Reference<S> ref;
    ref.R = attitude_;
    OrbitPoint<S> p;
    if (mode_ == OrbitMode::sampled && !samples_.empty()) {
      p = samples_[static_cast<size_t>(closest_sample_near(x_hat.r))];
    } else {
      p = point_at_eccentric(closest_eccentric(x_hat.r));
    }
    ref.r = p.r;
    ref.v = p.v;
    ref.a = p.a;
    return ref;
  }

 private:
  S mu_;
  KeplerElements<S> el_;
  OrbitMode mode_;
  Mat3<S> attitude_;
  S b_ = S(0), n_ = S(0);
  Mat3<S> Q_ = Mat3<S>::Identity();
  std::vector<OrbitPoint<S>> samples_;
};

}  // namespace tse3gnc::guidance
