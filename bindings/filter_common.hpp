// Argument conversion of the filter bindings (filter.cpp) and of the bindings that use the filter model:
// fields, bodies, covariances, states, measurement and method names, each validated with errors naming the
// argument.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <variant>

#include "common.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/tse3_model.hpp"

namespace tse3gnc::filter_bind {

namespace py = pybind11;
using namespace py_detail;
using Field = gravity::Model<double>;
using Model = filter::Tse3Model<double, Field>;
using Vec12 = filter::Vec12<double>;
using Mat12 = filter::Mat12<double>;
using RowM3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using RowM12 = Eigen::Matrix<double, 12, 12, Eigen::RowMajor>;

template <std::size_t I = 0>
inline bool cast_field(py::handle obj, Field& out) {
  if constexpr (I < std::variant_size_v<gravity::Fields<double>>) {
    using F = std::variant_alternative_t<I, gravity::Fields<double>>;
    try {
      out = Field(py::cast<F>(obj));
      return true;
    } catch (py::cast_error&) {
    }
    return cast_field<I + 1>(obj, out);
  } else {
    return false;
  }
}

inline Field to_field(py::handle obj) {
  try {
    return py::cast<Field>(obj);
  } catch (py::cast_error&) {
  }
  Field f;
  if (!cast_field(obj, f))
    throw py::type_error(
        "argument 'field' must be a tse3gnc.gravity field (PointMass, Degree2, ExactEllipsoid, ...)");
  if (!f.valid()) throw py::value_error("argument 'field' is not a valid gravity field");
  return f;
}

inline RigidBody<double> to_body(py::handle obj) {
  try {
    return py::cast<RigidBody<double>>(obj);
  } catch (py::cast_error&) {
  }
  const char* jn = py::hasattr(obj, "inertia") ? "inertia" : "J";
  if (!py::hasattr(obj, "mass") || !py::hasattr(obj, jn))
    throw py::type_error("argument 'body' must be a tse3gnc.dynamics.RigidBody (with mass and inertia)");
  RigidBody<double> b;
  b.mass = positive(obj.attr("mass").cast<double>(), "body.mass");
  b.J = spd<3>(obj.attr(jn), "body.inertia");
  return b;
}

/// (12, 12) SPD matrix or (12,) positive variances.
inline Mat12 cov12(py::handle obj, const char* name) {
  Array a = to_array(obj, name);
  if (a.ndim() == 1) {
    require_trailing(a, {12}, name, false);
    require_finite(a, name);
    Vec12 d = Eigen::Map<const Vec12>(a.data());
    if (!(d.minCoeff() > 0))
      throw py::value_error(std::string("argument '") + name +
                            "' as a (12,) vector of variances must be > 0");
    return d.asDiagonal();
  }
  if (a.ndim() != 2 || a.shape(0) != 12 || a.shape(1) != 12)
    throw py::value_error(std::string("argument '") + name + "' must have shape (12, 12) or (12,), got " +
                          shape_str(a));
  return spd<12>(a, name);
}

inline State<double> to_state(py::handle obj, const char* name) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) || py::len(obj) != 4)
    throw py::type_error(std::string("argument '") + name + "' must be a tuple (R, r, omega, v)");
  py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  const std::string n(name);
  State<double> x;
  x.R = rotation(s[0], (n + "[0] (R)").c_str());
  x.r = vec3(s[1], (n + "[1] (r)").c_str());
  x.omega = vec3(s[2], (n + "[2] (omega)").c_str());
  x.v = vec3(s[3], (n + "[3] (v)").c_str());
  return x;
}

inline py::tuple from_state(const State<double>& x) {
  Array R({3, 3}), r(3), w(3), v(3);
  Eigen::Map<RowM3>(R.mutable_data()) = x.R;
  Eigen::Map<Vec3<double>>(r.mutable_data()) = x.r;
  Eigen::Map<Vec3<double>>(w.mutable_data()) = x.omega;
  Eigen::Map<Vec3<double>>(v.mutable_data()) = x.v;
  return py::make_tuple(R, r, w, v);
}

inline Array from_mat12(const Mat12& P) {
  Array out({12, 12});
  Eigen::Map<RowM12>(out.mutable_data()) = P;
  return out;
}

inline filter::Measurement to_measurement(const std::string& s) {
  if (s == "pose") return filter::Measurement::pose;
  if (s == "se3_log") return filter::Measurement::se3_log;
  throw py::value_error("argument 'measurement' must be 'pose' or 'se3_log', got '" + s + "'");
}

inline dynamics::Method to_method(const std::string& s) {
  if (s == "rkmk4") return dynamics::Method::rkmk4;
  if (s == "lgvi") return dynamics::Method::lgvi;
  throw py::value_error("argument 'method' must be 'rkmk4' or 'lgvi', got '" + s + "'");
}

inline Vec12 vec12(py::handle obj, const char* name) {
  return fixed<12, 1>(obj, name);
}

}  // namespace tse3gnc::filter_bind
