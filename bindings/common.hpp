// Shared helpers of the pybind11 bindings: argument conversion and validation with errors that name the
// argument and the expected form, and batched (..., k) / (..., k, k) array plumbing.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::py_detail {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string shape_str(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) os << ",";
  os << ")";
  return os.str();
}

inline std::string trailing_str(const std::vector<py::ssize_t>& t, bool batch) {
  std::ostringstream os;
  os << "(";
  if (batch) os << "..., ";
  for (size_t i = 0; i < t.size(); ++i) os << (i ? ", " : "") << t[i];
  if (!batch && t.size() == 1) os << ",";
  os << ")";
  return os.str();
}

/// Convert to a C-contiguous float64 array; TypeError naming the argument if impossible.
inline Array to_array(py::handle obj, const char* name) {
  if (obj.is_none())
    throw py::type_error(std::string("argument '") + name + "' must be an array of numbers, got None");
  try {
    py::array raw = py::array::ensure(obj);
    if (!raw) throw py::type_error("");  // ensure() cleared numpy's error (e.g. a ragged list)
    if (raw.dtype().kind() == 'O' || raw.dtype().kind() == 'U' || raw.dtype().kind() == 'S' ||
        raw.dtype().kind() == 'c')
      throw py::type_error("");
    return Array::ensure(raw);
  } catch (py::error_already_set&) {
    throw py::type_error(std::string("argument '") + name + "' must be an array of real numbers");
  } catch (py::type_error&) {
    throw py::type_error(std::string("argument '") + name + "' must be an array of real numbers");
  }
}

/// A finite input can still overflow (|x| ~ 1e155 squares to inf): never return a silent NaN/Inf (issue 8).
inline void require_finite_result(const double* p, py::ssize_t n, const char* name) {
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i]))
      throw py::value_error(std::string("argument '") + name +
                            "' is too large in magnitude: the result is not finite (overflow)");
}

inline void require_finite(const Array& a, const char* name) {
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(p[i]))
      throw py::value_error(std::string("argument '") + name + "' must be finite (found NaN or Inf)");
}

/// Validate a trailing shape; return the number of leading elements (1 for an unbatched input).
inline py::ssize_t require_trailing(const Array& a, const std::vector<py::ssize_t>& trailing,
                                    const char* name, bool allow_batch = true) {
  const auto k = static_cast<py::ssize_t>(trailing.size());
  bool ok = a.ndim() >= k && (allow_batch || a.ndim() == k);
  for (py::ssize_t i = 0; ok && i < k; ++i) ok = a.shape(a.ndim() - k + i) == trailing[i];
  if (!ok)
    throw py::value_error(std::string("argument '") + name + "' must have shape " +
                          trailing_str(trailing, allow_batch) + ", got " + shape_str(a));
  py::ssize_t n = 1;
  for (py::ssize_t i = 0; i < a.ndim() - k; ++i) n *= a.shape(i);
  return n;
}

/// A new array with the leading shape of `like` (its last `drop` dims removed) and a new trailing shape.
inline Array make_like(const Array& like, py::ssize_t drop, const std::vector<py::ssize_t>& trailing) {
  std::vector<py::ssize_t> shape(like.shape(), like.shape() + (like.ndim() - drop));
  shape.insert(shape.end(), trailing.begin(), trailing.end());
  return Array(shape);
}

template <int R, int C>
using Fixed = Eigen::Matrix<double, R, C, (C == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

/// One fixed-size, finite value (no batch), e.g. a 3-vector or a 3x3 matrix.
template <int R, int C>
inline Eigen::Matrix<double, R, C> fixed(py::handle obj, const char* name) {
  Array a = to_array(obj, name);
  if (C == 1)
    require_trailing(a, {R}, name, false);
  else
    require_trailing(a, {R, C}, name, false);
  require_finite(a, name);
  return Eigen::Map<const Fixed<R, C>>(a.data());
}

inline Vec3<double> vec3(py::handle obj, const char* name) {
  return fixed<3, 1>(obj, name);
}
inline Vec6<double> vec6(py::handle obj, const char* name) {
  return fixed<6, 1>(obj, name);
}
inline Mat3<double> mat3(py::handle obj, const char* name) {
  return fixed<3, 3>(obj, name);
}

/// The one rotation check (so3::is_rotation, kRotationTol = 1e-6). A matrix accepted within 1e-6 that is not
/// orthonormal to round-off is replaced by its polar factor, so that states built from it stay on SO(3) to
/// 1e-15 rather than carrying the caller's 1e-6.
inline Mat3<double> rotation(py::handle obj, const char* name) {
  Mat3<double> R = mat3(obj, name);
  if (!so3::is_rotation(R))
    throw py::value_error(std::string("argument '") + name +
                          "' must be a rotation matrix (R^T R = I and det R = 1 within 1e-6)");
  if ((R.transpose() * R - Mat3<double>::Identity()).cwiseAbs().maxCoeff() > 1e-13)
    return so3::project<double>(R);
  return R;
}

inline double positive(double x, const char* name) {
  if (!std::isfinite(x) || !(x > 0))
    throw py::value_error(std::string("argument '") + name + "' must be a finite number > 0, got " +
                          std::to_string(x));
  return x;
}

inline double finite(double x, const char* name) {
  if (!std::isfinite(x)) throw py::value_error(std::string("argument '") + name + "' must be finite");
  return x;
}

/// Symmetric positive-definite check for an n x n matrix (Cholesky), with an error naming the argument.
template <int N>
inline Eigen::Matrix<double, N, N> spd(py::handle obj, const char* name) {
  Eigen::Matrix<double, N, N> M = fixed<N, N>(obj, name);
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + M.cwiseAbs().maxCoeff()))
    throw py::value_error(std::string("argument '") + name + "' must be symmetric");
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(M);
  if (llt.info() != Eigen::Success)
    throw py::value_error(std::string("argument '") + name + "' must be positive definite");
  return M;
}

}  // namespace tse3gnc::py_detail
