// Ray-triangle intersection (Moller & Trumbore 1997, J. Graphics Tools 2(1), 21-28), two-sided: the ray
// o + t d meets the triangle (v0, v0 + e1, v0 + e2) at t = (e2 . q) / det with q = s x e1, s = o - v0,
// p = d x e2, det = e1 . p, barycentrics u = (s . p) / det, v = (d . q) / det; a hit needs u >= 0,
// v >= 0, u + v <= 1 and t in [t_min, t_max]. Rays parallel to the plane (|det| tiny against |e1||e2||d|)
// miss. Shared by the shape's BVH queries and by the brute-force references in the tests.
#pragma once

#include <cmath>

#include "tse3gnc/conventions.hpp"

namespace tse3gnc::geometry {

/// The parameter t of the hit of o + t d with the triangle, or a negative number when there is none in
/// [t_min, t_max] (t_min >= 0). u, v: the barycentric coordinates of the hit (weights of v1 and v2).
template <class S>
inline S ray_triangle(const Vec3<S>& o, const Vec3<S>& d, const Vec3<S>& v0, const Vec3<S>& e1,
                      const Vec3<S>& e2, S t_min, S t_max, S* u_out = nullptr, S* v_out = nullptr) noexcept {
  const Vec3<S> p = d.cross(e2);
  const S det = e1.dot(p);
  // Relative parallel test: det = |e1| |e2| |d| sin(angle between d and the plane) (up to the shape).
  const S scale = e1.norm() * e2.norm() * d.norm();
  if (!(std::abs(det) > S(1e-14) * scale)) return S(-1);
  const S inv = S(1) / det;
  const Vec3<S> s = o - v0;
  const S u = s.dot(p) * inv;
  if (u < S(0) || u > S(1)) return S(-1);
  const Vec3<S> q = s.cross(e1);
  const S v = d.dot(q) * inv;
  if (v < S(0) || u + v > S(1)) return S(-1);
  const S t = e2.dot(q) * inv;
  if (!(t >= t_min && t <= t_max)) return S(-1);
  if (u_out) *u_out = u;
  if (v_out) *v_out = v;
  return t;
}

}  // namespace tse3gnc::geometry
