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
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <type_traits>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/simd/pack.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py::ssize_t;
using npy = py::detail::npy_api;

template <int R, int C>
using RowMat = Eigen::Matrix<double, R, C, Eigen::RowMajor>;

constexpr ssize_t kReleaseGil = 2048;  // elements: below this the release/acquire costs more than it frees
constexpr double kRotTol = so3::kRotationTol;  // the one rotation tolerance (so3.hpp)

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

/// Index of the first Inf or NaN among p[0, m), or m. An integer test of the exponent bits (all ones for Inf
/// and NaN), OR-reduced over blocks of 256 values: integer OR is associative, so the compiler vectorises it
/// (a floating-point sum would be one long dependency chain); the first bad block is then searched.
inline ssize_t first_non_finite(const double* p, ssize_t m) {
  constexpr std::uint64_t kExp = 0x7ff0000000000000ULL;
  constexpr ssize_t kBlock = 256;
  for (ssize_t b = 0; b < m; b += kBlock) {
    const ssize_t e = std::min(m, b + kBlock);
    std::uint64_t bad = 0;
    for (ssize_t i = b; i < e; ++i) {
      std::uint64_t u;
      std::memcpy(&u, p + i, sizeof u);
      bad |= static_cast<std::uint64_t>((u & kExp) == kExp);
    }
    if (bad != 0)
      for (ssize_t i = b; i < e; ++i)
        if (!std::isfinite(p[i])) return i;
  }
  return m;
}

/// Map kernel(const double* in, double* out) -> bool over the batch. The kernel returns false if the
/// element is invalid (e.g. not a rotation); `invalid` then completes the ValueError message. Three passes,
/// so that the kernel loop carries no per-element finiteness tests: the inputs are checked for Inf/NaN, the
/// kernel maps the elements before the first non-finite one (stopping at the first invalid one), and the
/// outputs computed are checked for overflow. The error reported is that of the first failing element, as
/// in one element-by-element pass (for one element: non-finite input, then invalid, then overflow).
/// The SIMD packs give the double kernel's result bit for bit where the compiler does not fuse a * b + c
/// (the default module, no -march): with FMA contraction it may fuse differently in the two paths, and a
/// batch must equal its elements, so the pack kernels are used only without it. GCC says so with
/// __FP_FAST_FMA; Clang (-ffp-contract=on: a * b + c within an expression) defines only __FMA__.
#if defined(__FP_FAST_FMA) || defined(__FMA__)
constexpr bool kPackExact = false;
#else
constexpr bool kPackExact = true;
#endif

/// With a pack_kernel(in, out) (and the element test valid(in) the kernel makes), runs of simd::kLanes valid
/// elements are mapped by it, the lanes of a SIMD pack (simd/pack.hpp) each giving the kernel's result.
template <ssize_t... In, ssize_t... Out, class Kernel, class PackKernel = std::nullptr_t,
          class Valid = std::nullptr_t>
py::object map_batch(py::handle obj, const char* name, std::integer_sequence<ssize_t, In...>,
                     std::integer_sequence<ssize_t, Out...>, const char* invalid, Kernel kernel,
                     PackKernel pack_kernel = nullptr, Valid valid = nullptr) {
  (void)pack_kernel;
  (void)valid;
  constexpr std::array<ssize_t, sizeof...(In)> tin{In...};
  constexpr std::array<ssize_t, sizeof...(Out)> tout{Out...};
  constexpr ssize_t isz = (In * ...), osz = (Out * ...);
  const Input in = get_input(obj, name, tin);
  py::object out = new_output(in, tin.size(), tout);
  double* po = reinterpret_cast<double*>(py::detail::array_proxy(out.ptr())->data);
  const double* pi = in.data;
  const ssize_t n = in.n;
  ssize_t bad = -1;
  bool non_finite = false, overflow = false;
  auto run = [&]() noexcept {
    const ssize_t nf = first_non_finite(pi, n * isz) / isz;  // elements [0, nf) have finite inputs
    ssize_t k = 0;
    if constexpr (!std::is_same_v<PackKernel, std::nullptr_t> && kPackExact) {
      // simd::kLanes valid elements at a time; a block with an invalid element goes one by one below.
      constexpr ssize_t W = simd::kLanes;
      for (; k + W <= nf; k += W) {
        bool ok = true;
        for (ssize_t i = 0; i < W; ++i) ok = ok && valid(pi + (k + i) * isz);
        if (!ok) break;
        pack_kernel(pi + k * isz, po + k * osz);
      }
    }
    for (; k < nf; ++k)
      if (!kernel(pi + k * isz, po + k * osz)) break;
    const ssize_t ov = first_non_finite(po, k * osz) / osz;  // finite input, overflowed result
    if (ov < k) {
      bad = ov;
      overflow = true;
    } else if (k < nf) {
      bad = k;
    } else if (nf < n) {
      bad = nf;
      non_finite = true;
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

/// 1 if |x| <= kRotTol, else 0 (also for NaN): an int, so that checks combine with & and no branch.
inline int within_tol(double x) {
  return std::abs(x) <= kRotTol;
}

/// so3::is_rotation's criterion and tolerance (so3.hpp), for the row-major 3x3 block at a with row stride Ld
/// (the batched bindings check every element, so it reads the array in place): R^T R = I and det R = 1; the
/// six distinct entries of the symmetric R^T R and the determinant, combined without branches (a NaN fails
/// every comparison).
template <int Ld>
inline bool is_rotation(const double* a) {
  const double r00 = a[0], r01 = a[1], r02 = a[2];
  const double r10 = a[Ld], r11 = a[Ld + 1], r12 = a[Ld + 2];
  const double r20 = a[2 * Ld], r21 = a[2 * Ld + 1], r22 = a[2 * Ld + 2];
  const double g00 = r00 * r00 + r10 * r10 + r20 * r20 - 1, g11 = r01 * r01 + r11 * r11 + r21 * r21 - 1;
  const double g22 = r02 * r02 + r12 * r12 + r22 * r22 - 1, g01 = r00 * r01 + r10 * r11 + r20 * r21;
  const double g02 = r00 * r02 + r10 * r12 + r20 * r22, g12 = r01 * r02 + r11 * r12 + r21 * r22;
  const double det =
      r00 * (r11 * r22 - r21 * r12) - r10 * (r01 * r22 - r21 * r02) + r20 * (r01 * r12 - r11 * r02);
  return within_tol(g00) & within_tol(g11) & within_tol(g22) & within_tol(g01) & within_tol(g02) &
         within_tol(g12) & within_tol(det - 1);
}

inline bool is_pose(const double* a) {
  return int(is_rotation<4>(a)) & within_tol(a[12]) & within_tol(a[13]) & within_tol(a[14]) &
         within_tol(a[15] - 1.0);
}

/// Views of the rotation and translation blocks of a row-major 4x4 array, read in place by the kernels.
using RotView = Eigen::Map<const RowMat<3, 3>, 0, Eigen::OuterStride<4>>;
using TransView = Eigen::Map<const Vec3<double>, 0, Eigen::InnerStride<4>>;
inline se3::Pose<double> pose_of(const double* a) {
  se3::Pose<double> g;
  g.R = RotView(a, Eigen::OuterStride<4>());
  g.t = TransView(a + 3, Eigen::InnerStride<4>());
  return g;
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
          if (!is_rotation<3>(a)) return false;
          const Mat3<double> M = Eigen::Map<const RowMat<3, 3>>(a);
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
        return map_batch(
            T, "T", Dims<4, 4>{}, Dims<6>{}, kPoseForm,
            [](const double* a, double* o) {
              if (!is_pose(a)) return false;
              Eigen::Map<V6>{o} = se3::log_rt<double>(RotView(a, Eigen::OuterStride<4>()),
                                                      TransView(a + 3, Eigen::InnerStride<4>()));
              return true;
            },
            [](const double* a, double* o) {  // simd::kLanes poses across the lanes of a pack
              using P = simd::Pack<simd::kLanes>;
              Mat3<P> R;
              Vec3<P> t;
              for (int l = 0; l < simd::kLanes; ++l)
                for (int i = 0; i < 3; ++i) {
                  for (int j = 0; j < 3; ++j) R(i, j).v[l] = a[16 * l + 4 * i + j];
                  t(i).v[l] = a[16 * l + 4 * i + 3];
                }
              const Vec6<P> xi = se3::log_rt<P>(R, t);
              for (int l = 0; l < simd::kLanes; ++l)
                for (int i = 0; i < 6; ++i) o[6 * l + i] = xi(i).v[l];
            },
            [](const double* a) { return is_pose(a); });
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
          if (!is_pose(a)) return false;
          put<6, 6>(o, se3::adjoint<double>(pose_of(a)));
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
