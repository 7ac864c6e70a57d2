// Helpers shared by the closed loops' results() (bindings/sim.cpp, bindings/optical.cpp): a record's
// per-sample vectors and attitudes as numpy arrays with the sample along the first axis.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "common.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::py_detail {

/// n rows of a contiguous record (trailing shape per row).
inline Array rows(const double* p, py::ssize_t n, std::vector<py::ssize_t> trailing) {
  std::vector<py::ssize_t> shape{n};
  py::ssize_t w = 1;
  for (auto t : trailing) {
    shape.push_back(t);
    w *= t;
  }
  Array out(shape);
  std::copy(p, p + n * w, out.mutable_data());
  return out;
}

/// (n, 3, 3) row-major rotation matrices and their rotation vectors of a record's attitudes.
template <class Get>
void put_attitude(py::dict& out, const std::string& who, py::ssize_t n, Get R_at) {
  Array R({n, py::ssize_t(3), py::ssize_t(3)});
  Array th({n, py::ssize_t(3)});
  for (py::ssize_t i = 0; i < n; ++i) {
    const Mat3<double>& M = R_at(i);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R.mutable_data()[9 * i + 3 * a + b] = M(a, b);
    const Vec3<double> t = so3::log<double>(M);
    for (int a = 0; a < 3; ++a) th.mutable_data()[3 * i + a] = t(a);
  }
  out[(who + "_R").c_str()] = R;
  out[(who + "_theta").c_str()] = th;
}

/// (n, W) array of the fixed-size vectors v_at(i).
template <class Get>
Array vectors(py::ssize_t n, Get v_at) {
  using V = std::decay_t<decltype(v_at(0))>;
  constexpr int W = V::RowsAtCompileTime;
  Array out({n, py::ssize_t(W)});
  for (py::ssize_t i = 0; i < n; ++i)
    for (int k = 0; k < W; ++k) out.mutable_data()[W * i + k] = v_at(i)(k);
  return out;
}

}  // namespace tse3gnc::py_detail
