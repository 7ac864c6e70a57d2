// Solar radiation pressure on the spacecraft (docs/design.md section 4, "beyond the paper"), as a wrench
// u = [M; F] in S (moment about the centre of mass first), given R (S to N) and the sun direction in N.
//
// P(d) = P_1AU (1 AU/d)^2 with P_1AU = 4.56e-6 N/m^2. s = unit vector from the spacecraft to the sun.
// - Cannonball: F = -P Cr A s (Cr = 1 absorbing, 2 mirror), M = c_p x F for a centre-of-pressure offset c_p.
// - Flat plates (Montenbruck & Gill, Satellite Orbits, 3.4): a facet with unit outward normal n, area A and
//   specular/diffuse/absorbed fractions rho_s + rho_d + rho_a = 1 is lit when cos t = n.s > 0, and then
//   F = -P A cos t [(1 - rho_s) s + 2 (rho_s cos t + rho_d/3) n],  M = c x F  (c its centroid from the CoM).
// No shadowing (self or by the small body). The step functions are noexcept and allocate nothing.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/invalid_argument.hpp"

namespace tse3gnc::srp {

inline constexpr double kAU = 1.495978707e11;  ///< astronomical unit [m]
inline constexpr double kP1AU = 4.56e-6;       ///< solar radiation pressure at 1 AU [N/m^2]

/// Sun seen from the spacecraft: unit direction in N and distance [m].
template <class S>
struct Sun {
  Vec3<S> dir_N = Vec3<S>::UnitX();
  S distance = S(kAU);
};

/// A sun direction that does not change.
template <class S>
struct FixedSun {
  Sun<S> sun;
  Sun<S> operator()(S /*t*/) const noexcept { return sun; }
};

/// A sun direction turning uniformly in N about `axis` at `rate` [rad/s] (the heliocentric motion of the
/// small body seen in its inertial frame), from dir0_N at t = 0.
template <class S>
struct CircularSun {
  Vec3<S> dir0_N = Vec3<S>::UnitX();
  Vec3<S> axis = Vec3<S>::UnitZ();
  S rate = S(0);
  S distance = S(kAU);
  Sun<S> operator()(S t) const noexcept {
    const Eigen::AngleAxis<S> rot(rate * t, axis.normalized());
    return Sun<S>{rot * dir0_N, distance};
  }
};

template <class S>
inline S pressure(S distance) noexcept {
  const S q = S(kAU) / distance;
  return S(kP1AU) * q * q;
}

/// Spherical spacecraft: F = -P Cr A s.
template <class S>
struct Cannonball {
  Cannonball() = default;
  /// Throws std::invalid_argument on area <= 0 or Cr outside [0, 2].
  Cannonball(S area, S cr, const Vec3<S>& cp_offset_S = Vec3<S>::Zero())
      : area_(area), cr_(cr), cp_(cp_offset_S) {
    if (!(std::isfinite(area) && area > S(0))) raise_invalid_argument("area must be a finite number > 0");
    if (!(std::isfinite(cr) && cr >= S(0) && cr <= S(2))) raise_invalid_argument("cr must be in [0, 2]");
    if (!cp_offset_S.allFinite()) raise_invalid_argument("cp_offset must be finite");
  }
  S area() const noexcept { return area_; }
  S cr() const noexcept { return cr_; }

  /// [M; F] in S, R maps S to N, sun_dir_N from the spacecraft toward the sun (normalized here).
  Vec6<S> wrench(const Mat3<S>& R, const Vec3<S>& sun_dir_N, S distance = S(kAU)) const noexcept {
    const Vec3<S> s = R.transpose() * sun_dir_N.normalized();
    const Vec3<S> F = -pressure(distance) * cr_ * area_ * s;
    Vec6<S> u;
    u << cp_.cross(F), F;
    return u;
  }
  /// With a sun model t -> Sun<S> (FixedSun, CircularSun or any callable).
  template <class SunModel>
  Vec6<S> wrench_at(S t, const Mat3<S>& R, const SunModel& sun) const noexcept {
    const Sun<S> s = sun(t);
    return wrench(R, s.dir_N, s.distance);
  }

 private:
  S area_ = S(1), cr_ = S(1);
  Vec3<S> cp_ = Vec3<S>::Zero();
};

/// One flat facet of the spacecraft, in S.
template <class S>
struct Facet {
  S area = S(0);
  Vec3<S> normal = Vec3<S>::UnitX();   ///< outward unit normal
  Vec3<S> centroid = Vec3<S>::Zero();  ///< from the centre of mass
  S specular = S(0), diffuse = S(0), absorbed = S(1);
};

/// A faceted spacecraft (each facet lit or not on its own; no self-shadowing).
template <class S>
class Plates {
 public:
  Plates() = default;
  /// Validates every facet (throws std::invalid_argument naming the facet): area > 0, normal non-zero
  /// (normalized here), fractions in [0, 1] summing to 1 within 1e-9.
  explicit Plates(std::vector<Facet<S>> facets) : f_(std::move(facets)) {
    for (size_t k = 0; k < f_.size(); ++k) {
      Facet<S>& f = f_[k];
      const std::string id = "facet " + std::to_string(k) + ": ";
      if (!(std::isfinite(f.area) && f.area > S(0))) raise_invalid_argument(id + "area must be > 0");
      if (!f.normal.allFinite() || !(f.normal.norm() > S(0)))
        raise_invalid_argument(id + "normal must be non-zero");
      if (!f.centroid.allFinite()) raise_invalid_argument(id + "centroid must be finite");
      for (S c : {f.specular, f.diffuse, f.absorbed})
        if (!(c >= S(0) && c <= S(1)))
          raise_invalid_argument(id + "specular, diffuse, absorbed must be in [0, 1]");
      if (std::abs(static_cast<double>(f.specular + f.diffuse + f.absorbed) - 1.0) > 1e-9)
        raise_invalid_argument(id + "specular + diffuse + absorbed must be 1");
      f.normal.normalize();
    }
  }
  const std::vector<Facet<S>>& facets() const noexcept { return f_; }

  Vec6<S> wrench(const Mat3<S>& R, const Vec3<S>& sun_dir_N, S distance = S(kAU)) const noexcept {
    const Vec3<S> s = R.transpose() * sun_dir_N.normalized();
    const S P = pressure(distance);
    Vec3<S> F = Vec3<S>::Zero(), M = Vec3<S>::Zero();
    for (const Facet<S>& f : f_) {
      const S c = f.normal.dot(s);
      if (!(c > S(0))) continue;  // facing away: not lit
      const Vec3<S> Fk =
          -P * f.area * c * ((S(1) - f.specular) * s + 2 * (f.specular * c + f.diffuse / 3) * f.normal);
      F += Fk;
      M += f.centroid.cross(Fk);
    }
    Vec6<S> u;
    u << M, F;
    return u;
  }
  template <class SunModel>
  Vec6<S> wrench_at(S t, const Mat3<S>& R, const SunModel& sun) const noexcept {
    const Sun<S> s = sun(t);
    return wrench(R, s.dir_N, s.distance);
  }

 private:
  std::vector<Facet<S>> f_;
};

/// A box of side lengths (lx, ly, lz) centred on the CoM: six facets with the same optical properties.
template <class S>
inline Plates<S> box_plates(S lx, S ly, S lz, S specular, S diffuse) {
  std::vector<Facet<S>> f;
  const Vec3<S> L(lx, ly, lz);
  for (int i = 0; i < 3; ++i)
    for (int sgn : {1, -1}) {
      Facet<S> k;
      k.normal = S(sgn) * Vec3<S>::Unit(i);
      k.centroid = S(sgn) * L(i) / 2 * Vec3<S>::Unit(i);
      k.area = L((i + 1) % 3) * L((i + 2) % 3);
      k.specular = specular, k.diffuse = diffuse, k.absorbed = S(1) - specular - diffuse;
      f.push_back(k);
    }
  return Plates<S>(std::move(f));
}

}  // namespace tse3gnc::srp
