// Bindings of the lie area: tse3gnc._core.lie (docs/design.md section 3), numpy in and out, batched.
//
// Every function takes one element or a batch with leading dimensions and maps a C++ kernel over the
// batch with raw pointers (numpy's row-major layout, read through row-major Eigen::Map). Per-call
// overhead matters (these are called in Python loops): an exact float64, C-contiguous, aligned ndarray
// is used in place without any conversion, the output is allocated directly through the numpy C API,
// and the GIL is released only for batches large enough to pay for it. Anything else (lists, other
// dtypes, strided views) goes through py_detail::to_array, which raises TypeError naming the argument.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/lie/se3.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py::ssize_t;
using npy = py::detail::npy_api;

template <int R, int C>
using RowMat = Eigen::Matrix<double, R, C, Eigen::RowMajor>;

constexpr ssize_t kReleaseGil = 2048;  // elements: below this the release/acquire costs more than it frees
constexpr double kRotTol = 1e-6;

/// An input viewed as float64 C-contiguous, with the batch size implied by its trailing shape.
struct Input {
  py::object hold;  // a converted copy, if one was needed
  const double* data = nullptr;
  int nd = 0;
  const ssize_t* shape = nullptr;
  ssize_t n = 1;  // number of elements in the batch
};

inline bool usable_as_is(PyObject* p) {
  const auto& api = npy::get();
  if (!api.PyArray_Check_(p)) return false;
  const auto* a = py::detail::array_proxy(p);
  const auto* d = py::detail::array_descriptor_proxy(a->descr);
  constexpr int need = npy::NPY_ARRAY_C_CONTIGUOUS_ | npy::NPY_ARRAY_ALIGNED_;
  return d->type_num == npy::NPY_DOUBLE_ && (d->byteorder == '=' || d->byteorder == '<') &&
         (a->flags & need) == need;
}

std::string shape_of(int nd, const ssize_t* shape) {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < nd; ++i) os << (i ? ", " : "") << shape[i];
  if (nd == 1) os << ",";
  os << ")";
  return os.str();
}

template <std::size_t K>
Input get_input(py::handle obj, const char* name, const std::array<ssize_t, K>& trail) {
  Input in;
  PyObject* p = obj.ptr();
  if (!usable_as_is(p)) {
    in.hold = py_detail::to_array(obj, name);
    p = in.hold.ptr();
  }
  const auto* a = py::detail::array_proxy(p);
  in.data = reinterpret_cast<const double*>(a->data);
  in.nd = a->nd;
  in.shape = a->dimensions;
  bool ok = in.nd >= static_cast<int>(K);
  for (std::size_t i = 0; ok && i < K; ++i) ok = in.shape[in.nd - K + i] == trail[i];
  if (!ok) {
    std::ostringstream os;
    os << "argument '" << name << "' must have shape (";
    for (std::size_t i = 0; i < K; ++i) os << (i ? ", " : "") << trail[i];
    os << (K == 1 ? ",) or a batch (..., " : ") or a batch (..., ");
    for (std::size_t i = 0; i < K; ++i) os << (i ? ", " : "") << trail[i];
    os << "), got " << shape_of(in.nd, in.shape);
    throw py::value_error(os.str());
  }
  for (int i = 0; i < in.nd - static_cast<int>(K); ++i) in.n *= in.shape[i];
  return in;
}

/// A new float64 array with the leading shape of `in` and the given trailing shape.
template <std::size_t K>
py::object new_output(const Input& in, std::size_t in_trail, const std::array<ssize_t, K>& trail) {
  const auto& api = npy::get();
  std::array<ssize_t, 64> dims{};
  const int lead = in.nd - static_cast<int>(in_trail);
  int nd = 0;
  for (; nd < lead; ++nd) dims[nd] = in.shape[nd];
  for (std::size_t i = 0; i < K; ++i) dims[nd++] = trail[i];
  PyObject* descr = api.PyArray_DescrFromType_(npy::NPY_DOUBLE_);  // stolen by NewFromDescr
  PyObject* r =
      api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, nd, dims.data(), nullptr, nullptr, 0, nullptr);
  if (!r) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(r);
}

std::string index_of(const Input& in, std::size_t in_trail, ssize_t flat) {
  const int lead = in.nd - static_cast<int>(in_trail);
  if (lead == 0) return "";
  std::array<ssize_t, 64> idx{};
  for (int i = lead - 1; i >= 0; --i) {
    idx[i] = flat % in.shape[i];
    flat /= in.shape[i];
  }
  return " at index " + shape_of(lead, idx.data());
}

/// x * 0 is 0 for finite x and NaN for Inf or NaN: one branch-free pass instead of N isfinite tests.
template <std::size_t N>
inline bool all_finite(const double* p) {
  double acc = 0.0;
  for (std::size_t i = 0; i < N; ++i) acc += p[i] * 0.0;
  return acc == 0.0;
}

/// Map kernel(const double* in, double* out) -> bool over the batch. The kernel returns false if the
/// element is invalid (e.g. not a rotation); `invalid` then completes the ValueError message.
template <ssize_t... In, ssize_t... Out, class Kernel>
py::object map_batch(py::handle obj, const char* name, std::integer_sequence<ssize_t, In...>,
                     std::integer_sequence<ssize_t, Out...>, const char* invalid, Kernel kernel) {
  constexpr std::array<ssize_t, sizeof...(In)> tin{In...};
  constexpr std::array<ssize_t, sizeof...(Out)> tout{Out...};
  constexpr std::size_t isz = (In * ...), osz = (Out * ...);
  const Input in = get_input(obj, name, tin);
  py::object out = new_output(in, tin.size(), tout);
  double* po = reinterpret_cast<double*>(py::detail::array_proxy(out.ptr())->data);
  const double* pi = in.data;
  const ssize_t n = in.n;
  ssize_t bad = -1;
  bool non_finite = false, overflow = false;
  auto run = [&]() noexcept {
    for (ssize_t i = 0; i < n; ++i) {
      const double* a = pi + i * static_cast<ssize_t>(isz);
      if (!all_finite<isz>(a)) {
        bad = i;
        non_finite = true;
        return;
      }
      if (!kernel(a, po + i * static_cast<ssize_t>(osz))) {
        bad = i;
        return;
      }
      if (!all_finite<osz>(po + i * static_cast<ssize_t>(osz))) {  // finite input, overflowed result
        bad = i;
        overflow = true;
        return;
      }
    }
  };
  if (n >= kReleaseGil) {
    py::gil_scoped_release nogil;
    run();
  } else {
    run();
  }
  if (bad >= 0) {
    const std::string where = index_of(in, tin.size(), bad);
    if (non_finite)
      throw py::value_error(std::string("argument '") + name + "' must be finite (found NaN or Inf" + where +
                            ")");
    if (overflow)
      throw py::value_error(std::string("argument '") + name + "' is too large in magnitude" + where +
                            ": the result overflows");
    throw py::value_error(std::string("argument '") + name + "' must be " + invalid +
                          (where.empty() ? "" : ";") + (where.empty() ? "" : " it is not" + where));
  }
  return out;
}

template <ssize_t... D>
using Dims = std::integer_sequence<ssize_t, D...>;

inline bool is_rotation(const Mat3<double>& R) {
  return (R.transpose() * R - Mat3<double>::Identity()).cwiseAbs().maxCoeff() <= kRotTol &&
         std::abs(R.determinant() - 1.0) <= kRotTol;
}

inline bool is_pose(const double* a, se3::Pose<double>& g) {
  const Eigen::Map<const RowMat<4, 4>> T(a);
  g.R = T.topLeftCorner<3, 3>();
  g.t = T.topRightCorner<3, 1>();
  return std::abs(T(3, 0)) <= kRotTol && std::abs(T(3, 1)) <= kRotTol && std::abs(T(3, 2)) <= kRotTol &&
         std::abs(T(3, 3) - 1.0) <= kRotTol && is_rotation(g.R);
}

inline bool is_skew(const Eigen::Map<const RowMat<3, 3>>& W) {
  const double scale = 1.0 + W.cwiseAbs().maxCoeff();
  return (W + W.transpose()).cwiseAbs().maxCoeff() <= kRotTol * scale;
}

constexpr const char* kRotationForm = "a rotation matrix (R^T R = I and det R = 1 within 1e-6)";
constexpr const char* kPoseForm =
    "a homogeneous transform [[R, t], [0, 0, 0, 1]] (R^T R = I and det R = 1 within 1e-6, bottom row "
    "[0, 0, 0, 1])";

using V3 = Vec3<double>;
using V6 = Vec6<double>;

inline V3 vec3(const double* a) {
  return Eigen::Map<const V3>(a);
}
inline V6 vec6(const double* a) {
  return Eigen::Map<const V6>(a);
}
template <int R, int C, class M>
inline void put(double* o, const M& m) {
  Eigen::Map<RowMat<R, C>>{o} = m;
}

// Shorthands for the common signatures: vector -> matrix.
template <class F>
py::object so3_vec_to_mat3(py::handle x, const char* name, F f) {
  return map_batch(x, name, Dims<3>{}, Dims<3, 3>{}, "", [f](const double* a, double* o) {
    put<3, 3>(o, f(vec3(a)));
    return true;
  });
}
template <class F>
py::object se3_vec_to_mat6(py::handle x, const char* name, F f) {
  return map_batch(x, name, Dims<6>{}, Dims<6, 6>{}, "", [f](const double* a, double* o) {
    put<6, 6>(o, f(vec6(a)));
    return true;
  });
}

const char* const kBatchNote =
    "\n\nAccepts one element or a batch with any leading dimensions and returns a float64 array of the\n"
    "matching shape. Raises ValueError naming the argument for a wrong shape or a non-finite value, and\n"
    "TypeError for a non-numeric input.";

std::string doc(const char* text) {
  return std::string(text) + kBatchNote;
}

}  // namespace

void bind_lie(py::module_ m) {
  // Make `from tse3gnc._core.lie import ...` work: register the submodule under its full name.
  py::module_::import("sys").attr("modules")[m.attr("__name__")] = m;
  m.attr("ROTATION_TOL") = kRotTol;

  m.def(
      "hat",
      [](py::handle w) { return so3_vec_to_mat3(w, "w", [](const V3& v) { return so3::hat<double>(v); }); },
      py::arg("w"),
      doc("hat(w) -> (..., 3, 3)\n\nSkew-symmetric matrix w^ with w^ x = w x x, for w of shape (..., 3).")
          .c_str());
  m.def(
      "vee",
      [](py::handle W) {
        return map_batch(W, "W", Dims<3, 3>{}, Dims<3>{},
                         "skew-symmetric (W + W^T = 0 within 1e-6 (1 + max|W|))",
                         [](const double* a, double* o) {
                           const Eigen::Map<const RowMat<3, 3>> K(a);
                           if (!is_skew(K)) return false;
                           Eigen::Map<V3>{o} = so3::vee<double>(Mat3<double>(K));
                           return true;
                         });
      },
      py::arg("W"),
      doc("vee(W) -> (..., 3)\n\nInverse of hat: the vector w of a skew-symmetric W = w^.").c_str());
  m.def(
      "se3_hat",
      [](py::handle xi) {
        return map_batch(xi, "xi", Dims<6>{}, Dims<4, 4>{}, "", [](const double* a, double* o) {
          put<4, 4>(o, se3::hat<double>(vec6(a)));
          return true;
        });
      },
      py::arg("xi"),
      doc("se3_hat(xi) -> (..., 4, 4)\n\nThe 4x4 matrix xi^ = [[Theta^, rho], [0, 0]] of xi = [Theta; rho]\n"
          "(rotation first).")
          .c_str());
  m.def(
      "se3_vee",
      [](py::handle X) {
        return map_batch(
            X, "X", Dims<4, 4>{}, Dims<6>{}, "a twist matrix [[W, rho], [0, 0]] with W skew-symmetric",
            [](const double* a, double* o) {
              const Eigen::Map<const RowMat<4, 4>> M(a);
              const Eigen::Map<const RowMat<3, 3>, 0, Eigen::OuterStride<4>> K(a, Eigen::OuterStride<4>());
              const Mat3<double> Kc = K;
              const double scale = 1.0 + Kc.cwiseAbs().maxCoeff();
              if ((Kc + Kc.transpose()).cwiseAbs().maxCoeff() > kRotTol * scale ||
                  M.row(3).cwiseAbs().maxCoeff() > kRotTol * scale)
                return false;
              Eigen::Map<V6>{o} = se3::vee<double>(Mat4<double>(M));
              return true;
            });
      },
      py::arg("X"),
      doc("se3_vee(X) -> (..., 6)\n\nInverse of se3_hat: xi = [Theta; rho] of X = [[Theta^, rho], [0, 0]].")
          .c_str());

  m.def(
      "so3_exp",
      [](py::handle theta) {
        return so3_vec_to_mat3(theta, "theta", [](const V3& v) { return so3::exp<double>(v); });
      },
      py::arg("theta"),
      doc("so3_exp(theta) -> (..., 3, 3)\n\nRotation matrix R = exp(Theta^) (paper Eq. 8) of the rotation "
          "vector\n"
          "Theta = angle * axis (Eq. 5), any angle (no wrap needed).")
          .c_str());
  m.def(
      "so3_log",
      [](py::handle R) {
        return map_batch(R, "R", Dims<3, 3>{}, Dims<3>{}, kRotationForm, [](const double* a, double* o) {
          const Mat3<double> M = Eigen::Map<const RowMat<3, 3>>(a);
          if (!is_rotation(M)) return false;
          Eigen::Map<V3>{o} = so3::log<double>(M);
          return true;
        });
      },
      py::arg("R"),
      doc("so3_log(R) -> (..., 3)\n\nRotation vector Theta (paper Eq. 5) with R = exp(Theta^) (Eq. 8), angle "
          "in\n"
          "[0, pi], accurate near 0 and at pi. R must be a rotation within 1e-6 (ValueError otherwise).")
          .c_str());
  m.def(
      "se3_exp",
      [](py::handle xi) {
        return map_batch(xi, "xi", Dims<6>{}, Dims<4, 4>{}, "", [](const double* a, double* o) {
          const se3::Pose<double> g = se3::exp<double>(vec6(a));
          Eigen::Map<RowMat<4, 4>> T(o);
          T.topLeftCorner<3, 3>() = g.R;
          T.topRightCorner<3, 1>() = g.t;
          T.row(3) << 0, 0, 0, 1;
          return true;
        });
      },
      py::arg("xi"),
      doc("se3_exp(xi) -> (..., 4, 4)\n\nHomogeneous transform exp(xi^) of xi = [Theta; rho] (rotation "
          "first):\n"
          "R = exp(Theta^) (paper Eq. 8), t = J_l(Theta) rho.")
          .c_str());
  m.def(
      "se3_log",
      [](py::handle T) {
        return map_batch(T, "T", Dims<4, 4>{}, Dims<6>{}, kPoseForm, [](const double* a, double* o) {
          se3::Pose<double> g;
          if (!is_pose(a, g)) return false;
          Eigen::Map<V6>{o} = se3::log<double>(g);
          return true;
        });
      },
      py::arg("T"),
      doc("se3_log(T) -> (..., 6)\n\nxi = [Theta; rho] with exp(xi^) = T: Theta = log(R) (paper Eq. 5, 8, "
          "angle in\n"
          "[0, pi]) and rho = J_l(Theta)^-1 t (the paper's p = S(Theta)^-1 r, Eq. 25-27). T must be a\n"
          "homogeneous transform with R a rotation within 1e-6 and bottom row [0, 0, 0, 1].")
          .c_str());
  m.def(
      "se3_adjoint",
      [](py::handle T) {
        return map_batch(T, "T", Dims<4, 4>{}, Dims<6, 6>{}, kPoseForm, [](const double* a, double* o) {
          se3::Pose<double> g;
          if (!is_pose(a, g)) return false;
          put<6, 6>(o, se3::adjoint<double>(g));
          return true;
        });
      },
      py::arg("T"),
      doc("se3_adjoint(T) -> (..., 6, 6)\n\nAd_g = [[R, 0], [t^ R, R]] so that Ad_g xi = vee(g xi^ g^-1), in "
          "the\n"
          "[rotation; translation] ordering.")
          .c_str());
  m.def(
      "se3_ad",
      [](py::handle xi) { return se3_vec_to_mat6(xi, "xi", [](const V6& v) { return se3::ad<double>(v); }); },
      py::arg("xi"),
      doc("se3_ad(xi) -> (..., 6, 6)\n\nad_xi = [[Theta^, 0], [rho^, Theta^]] (paper Eq. 13), the Lie "
          "bracket:\n"
          "ad_x y = vee(x^ y^ - y^ x^).")
          .c_str());
  m.def(
      "se3_coad",
      [](py::handle xi) {
        return se3_vec_to_mat6(xi, "xi", [](const V6& v) { return se3::coad<double>(v); });
      },
      py::arg("xi"),
      doc("se3_coad(xi) -> (..., 6, 6)\n\nad*_xi = ad_xi^T = [[-Theta^, -rho^], [0, -Theta^]], the operator "
          "of the\n"
          "equations of motion I V_dot = ad*_V I V + u (paper Eq. 11; Eq. 14's signs are wrong, "
          "docs/design.md section 3).")
          .c_str());

  m.def(
      "so3_left_jacobian",
      [](py::handle theta) {
        return so3_vec_to_mat3(theta, "theta", [](const V3& v) { return so3::left_jacobian<double>(v); });
      },
      py::arg("theta"),
      doc("so3_left_jacobian(theta) -> (..., 3, 3)\n\nJ_l = sum_n (Theta^)^n/(n+1)!, so that exp(Theta + d) "
          "=\n"
          "exp(J_l d) exp(Theta) to first order (rotation vector as in paper Eq. 5, 8).")
          .c_str());
  m.def(
      "so3_right_jacobian",
      [](py::handle theta) {
        return so3_vec_to_mat3(theta, "theta", [](const V3& v) { return so3::right_jacobian<double>(v); });
      },
      py::arg("theta"),
      doc("so3_right_jacobian(theta) -> (..., 3, 3)\n\nJ_r(Theta) = J_l(-Theta), so that exp(Theta + d) =\n"
          "exp(Theta) exp(J_r d) to first order.")
          .c_str());
  m.def(
      "so3_left_jacobian_inv",
      [](py::handle theta) {
        return so3_vec_to_mat3(theta, "theta", [](const V3& v) { return so3::left_jacobian_inv<double>(v); });
      },
      py::arg("theta"),
      doc("so3_left_jacobian_inv(theta) -> (..., 3, 3)\n\nInverse of so3_left_jacobian (singular at angles 2 "
          "pi k, "
          "k != 0).")
          .c_str());
  m.def(
      "so3_right_jacobian_inv",
      [](py::handle theta) {
        return so3_vec_to_mat3(theta, "theta",
                               [](const V3& v) { return so3::right_jacobian_inv<double>(v); });
      },
      py::arg("theta"),
      doc("so3_right_jacobian_inv(theta) -> (..., 3, 3)\n\nInverse of so3_right_jacobian.").c_str());
  m.def(
      "se3_left_jacobian",
      [](py::handle xi) {
        return se3_vec_to_mat6(xi, "xi", [](const V6& v) { return se3::left_jacobian<double>(v); });
      },
      py::arg("xi"),
      doc("se3_left_jacobian(xi) -> (..., 6, 6)\n\nJ_l(xi) = sum_n ad_xi^n/(n+1)! (ad of paper Eq. 13) =\n"
          "[[J_l(Theta), 0], [Q, J_l(Theta)]], so that exp(xi + d) = exp(J_l d) exp(xi) to first order.")
          .c_str());
  m.def(
      "se3_right_jacobian",
      [](py::handle xi) {
        return se3_vec_to_mat6(xi, "xi", [](const V6& v) { return se3::right_jacobian<double>(v); });
      },
      py::arg("xi"),
      doc("se3_right_jacobian(xi) -> (..., 6, 6)\n\nJ_r(xi) = J_l(-xi), so that exp(xi + d) = exp(xi) "
          "exp(J_r d)\n"
          "to first order.")
          .c_str());
  m.def(
      "se3_left_jacobian_inv",
      [](py::handle xi) {
        return se3_vec_to_mat6(xi, "xi", [](const V6& v) { return se3::left_jacobian_inv<double>(v); });
      },
      py::arg("xi"),
      doc("se3_left_jacobian_inv(xi) -> (..., 6, 6)\n\nInverse of se3_left_jacobian.").c_str());
  m.def(
      "se3_right_jacobian_inv",
      [](py::handle xi) {
        return se3_vec_to_mat6(xi, "xi", [](const V6& v) { return se3::right_jacobian_inv<double>(v); });
      },
      py::arg("xi"),
      doc("se3_right_jacobian_inv(xi) -> (..., 6, 6)\n\nInverse of se3_right_jacobian.").c_str());
}

}  // namespace tse3gnc
