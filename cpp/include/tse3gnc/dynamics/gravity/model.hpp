// Runtime selection of a gravity field (Python, scenario files): a std::variant over the field types with
// the same interface as each field. To add a field type: include its header and append it to Fields.
#pragma once

#include <type_traits>
#include <utility>
#include <variant>

#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/dynamics/gravity/point_mass.hpp"
#include "tse3gnc/dynamics/gravity/polyhedron.hpp"
#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"

namespace tse3gnc::gravity {

template <class S>
using Fields =
    std::variant<PointMass<S>, Degree2<S>, ExactEllipsoid<S>, SphericalHarmonics<S>, Polyhedron<S>>;

template <class S>
class Model : public FieldBase<Model<S>, S> {
 public:
  using Variant = Fields<S>;

  Model() = default;
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, Model>>>
  Model(F&& field) noexcept : v_(std::forward<F>(field)) {}  // NOLINT: implicit from any field type

  const Variant& variant() const noexcept { return v_; }
  template <class F>
  const F* get_if() const noexcept {
    return std::get_if<F>(&v_);
  }

  void evaluate(const Vec3<S>& x_B, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept {
    std::visit([&](const auto& f) { f.evaluate(x_B, U, a, H); }, v_);
  }
  S mu() const noexcept {
    return std::visit([](const auto& f) { return f.mu(); }, v_);
  }
  bool inside(const Vec3<S>& x_B) const noexcept {
    return std::visit([&](const auto& f) { return f.inside(x_B); }, v_);
  }
  bool valid() const noexcept {
    return std::visit([](const auto& f) { return f.valid(); }, v_);
  }
  Vec3<S> coupling_gradient(const Vec3<S>& x_B, const Mat3<S>& J_B) const noexcept {
    return std::visit([&](const auto& f) { return Vec3<S>(f.coupling_gradient(x_B, J_B)); }, v_);
  }
  bool wrench_terms(const Vec3<S>& x_B, const Mat3<S>& J_B, Vec3<S>& a, Mat3<S>& H,
                    Vec3<S>& cg) const noexcept {
    return std::visit([&](const auto& f) { return gravity::wrench_terms(f, x_B, J_B, a, H, cg); }, v_);
  }

 private:
  Variant v_{PointMass<S>()};
};

}  // namespace tse3gnc::gravity
