// Bindings of the dynamics area: the paper's gravity fields (Eq. 15-16 corrected, docs/design.md section 4),
// the gravity wrench on the extended spacecraft (Eq. 17-20 corrected), the rigid body (Eq. 11-12) and the
// integrators. Numpy in and out, batched over leading dimensions; every argument is validated here and a bad
// one is a ValueError (TypeError for a non-numeric array) naming it.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/rigid_body.hpp"
#include "tse3gnc/dynamics/wrench.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py_detail::Array;
using Model = gravity::Model<double>;
using PM = gravity::PointMass<double>;
using D2 = gravity::Degree2<double>;
using EE = gravity::ExactEllipsoid<double>;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string vec_str(const Vec3<double>& x) {
  std::ostringstream os;
  os.precision(10);
  os << "[" << x(0) << ", " << x(1) << ", " << x(2) << "]";
  return os.str();
}

// ---- where a field is not valid: the message names the domain
// -----------------------------------------------
std::string domain_of(const PM&) {
  return "at the centre of the point mass";
}
std::string domain_of(const D2& f) {
  return "inside the reference sphere (|x| < r_ref = " + fmt(f.r_ref()) +
         " m), where the degree-2 series diverges";
}
std::string domain_of(const EE& f) {
  return "inside the ellipsoid (semi-axes " + fmt(f.a()) + ", " + fmt(f.b()) + ", " + fmt(f.c()) +
         " m), where the exterior closed form does not apply";
}
template <class F>
std::string domain_of(const F&) {
  return "inside the field's domain of invalidity (inside the body or its reference sphere)";
}
std::string domain_of(const Model& m) {
  return std::visit([](const auto& f) { return domain_of(f); }, m.variant());
}

/// The batch index as "[i]" (or "" for a single point).
std::string at_index(const Array& a, py::ssize_t i, int trailing) {
  if (a.ndim() == trailing) return "";
  // Unravel i over the leading dimensions.
  std::vector<py::ssize_t> idx(a.ndim() - trailing);
  for (py::ssize_t k = static_cast<py::ssize_t>(idx.size()) - 1; k >= 0; --k) {
    const py::ssize_t n = a.shape(k);
    if (n <= 0) return "";  // an empty dimension has no index (and no division by zero)
    idx[k] = i % n;
    i /= n;
  }
  std::string s = "[";
  for (size_t k = 0; k < idx.size(); ++k) s += (k ? ", " : "") + std::to_string(idx[k]);
  return s + "]";
}

template <class F>
[[noreturn]] void throw_inside(const F& f, const char* name, const Array& a, py::ssize_t i,
                               const Vec3<double>& x) {
  throw py::value_error(std::string("argument '") + name + "': " + name + at_index(a, i, 1) + " = " +
                        vec_str(x) + " is " + domain_of(f));
}

// ---- batched field evaluation: x of shape (3,) or (..., 3)
// --------------------------------------------------
struct Points {
  Array x;
  py::ssize_t n;
  const double* p;
  Eigen::Map<const Vec3<double>> at(py::ssize_t i) const { return Eigen::Map<const Vec3<double>>(p + 3 * i); }
};

Points points(py::handle obj, const char* name) {
  Points pts{py_detail::to_array(obj, name), 0, nullptr};
  pts.n = py_detail::require_trailing(pts.x, {3}, name);
  py_detail::require_finite(pts.x, name);
  pts.p = pts.x.data();
  return pts;
}

template <class F>
void require_outside(const F& f, const Points& pts, const char* name) {
  for (py::ssize_t i = 0; i < pts.n; ++i)
    if (f.inside(pts.at(i))) throw_inside(f, name, pts.x, i, pts.at(i));
}

template <class F>
py::object potential(const F& f, py::handle x_obj) {
  const Points pts = points(x_obj, "x");
  require_outside(f, pts, "x");
  Array out = py_detail::make_like(pts.x, 1, {});
  double* po = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < pts.n; ++i) po[i] = f.potential(pts.at(i));
  }
  py_detail::require_finite_result(po, pts.n, "x");
  if (pts.x.ndim() == 1) return py::float_(po[0]);
  return std::move(out);
}

template <class F>
Array acceleration(const F& f, py::handle x_obj) {
  const Points pts = points(x_obj, "x");
  require_outside(f, pts, "x");
  Array out = py_detail::make_like(pts.x, 1, {3});
  double* po = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < pts.n; ++i) Eigen::Map<Vec3<double>>(po + 3 * i) = f.acceleration(pts.at(i));
  }
  py_detail::require_finite_result(po, 3 * pts.n, "x");
  return out;
}

template <class F>
Array hessian(const F& f, py::handle x_obj) {
  const Points pts = points(x_obj, "x");
  require_outside(f, pts, "x");
  Array out = py_detail::make_like(pts.x, 1, {3, 3});
  double* po = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < pts.n; ++i) Eigen::Map<RowMat3>(po + 9 * i) = f.hessian(pts.at(i));
  }
  py_detail::require_finite_result(po, 9 * pts.n, "x");
  return out;
}

template <class F>
py::object inside(const F& f, py::handle x_obj) {
  const Points pts = points(x_obj, "x");
  std::vector<py::ssize_t> shape(pts.x.shape(), pts.x.shape() + pts.x.ndim() - 1);
  py::array_t<bool> out(shape);
  bool* po = out.mutable_data();
  for (py::ssize_t i = 0; i < pts.n; ++i) po[i] = f.inside(pts.at(i));
  if (pts.x.ndim() == 1) return py::bool_(po[0]);
  return std::move(out);
}

template <class F, class Cls>
void def_field(Cls& cls) {
  cls.def("potential", &potential<F>, py::arg("x"),
          "Potential U > 0 [m^2/s^2] at x in B: (3,) -> float, (N, 3) -> (N,). ValueError inside the domain.")
      .def("acceleration", &acceleration<F>, py::arg("x"),
           "Acceleration a = +grad U [m/s^2] at x in B: (3,) -> (3,), (N, 3) -> (N, 3).")
      .def("hessian", &hessian<F>, py::arg("x"),
           "Hessian of U [1/s^2] at x in B (the gravity-gradient torque, Eq. 20 generalised): (..., 3) -> "
           "(..., 3, 3).")
      .def("inside", &inside<F>, py::arg("x"),
           "True where the model is not valid at x in B: (3,) -> bool, (N, 3) -> (N,) bool.")
      .def_property_readonly("mu", &F::mu, "GM of the body [m^3/s^2].");
}

// ---- conversion of any bound field to the runtime Model
// -------------------------------------------------------
template <size_t I = 0>
bool to_model_impl(py::handle obj, Model& out) {
  if constexpr (I < std::variant_size_v<gravity::Fields<double>>) {
    using T = std::variant_alternative_t<I, gravity::Fields<double>>;
    if (py::detail::get_type_info(typeid(T)) != nullptr && py::isinstance<T>(obj)) {
      out = Model(obj.cast<const T&>());
      return true;
    }
    return to_model_impl<I + 1>(obj, out);
  }
  return false;
}

Model to_model(py::handle obj, const char* name) {
  Model m;
  if (!to_model_impl(obj, m))
    throw py::type_error(
        std::string("argument '") + name +
        "' must be a gravity field (PointMass, Degree2, ExactEllipsoid, SphericalHarmonics or "
        "Polyhedron), got " +
        std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  return m;
}

// ---- bodies
// -----------------------------------------------------------------------------------------------------
/// J from a (3, 3) matrix or (3,) principal moments, validated with the mass (Eq. 12's I = blockdiag(J, m
/// I3)).
RigidBody<double> make_body(double mass, py::handle inertia, const char* mass_name,
                            const char* inertia_name) {
  RigidBody<double> b;
  b.mass = py_detail::positive(mass, mass_name);
  Array a = py_detail::to_array(inertia, inertia_name);
  if (a.ndim() == 1 && a.shape(0) == 3) {
    py_detail::require_finite(a, inertia_name);
    b.J = Vec3<double>(a.data()[0], a.data()[1], a.data()[2]).asDiagonal();
  } else if (a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3) {
    py_detail::require_finite(a, inertia_name);
    b.J = Eigen::Map<const RowMat3>(a.data());
  } else {
    throw py::value_error(std::string("argument '") + inertia_name +
                          "' must have shape (3, 3) (the inertia matrix) or (3,) (principal moments), got " +
                          py_detail::shape_str(a));
  }
  const dynamics::BodyCheck c = dynamics::check_body(b);
  if (c != dynamics::BodyCheck::ok && c != dynamics::BodyCheck::mass_not_positive)
    throw py::value_error(std::string("argument '") + inertia_name + "': " + dynamics::to_string(c) +
                          " (kg m^2, about the centre of mass)");
  b.J = (b.J + b.J.transpose()).eval() / 2;
  return b;
}

// ---- rotation batches
// -------------------------------------------------------------------------------------------
void require_rotations(const Array& R, py::ssize_t n, const char* name) {
  for (py::ssize_t i = 0; i < n; ++i) {
    const Mat3<double> Ri = Eigen::Map<const RowMat3>(R.data() + 9 * i);
    if (!so3::is_rotation(Ri))
      throw py::value_error(std::string("argument '") + name + "'" + at_index(R, i, 2) +
                            " must be a rotation matrix (R^T R = I and det R = 1 within 1e-6)");
  }
}

std::vector<py::ssize_t> lead_shape(const Array& a, int trailing) {
  return std::vector<py::ssize_t>(a.shape(), a.shape() + (a.ndim() - trailing));
}

py::tuple rigid_body_wrench(py::handle field, py::handle R_obj, py::handle r_obj, double m,
                            py::handle J_obj) {
  const Model f = to_model(field, "field");
  const RigidBody<double> b = make_body(m, J_obj, "m", "J");
  Array R = py_detail::to_array(R_obj, "R");
  const py::ssize_t nR = py_detail::require_trailing(R, {3, 3}, "R");
  py_detail::require_finite(R, "R");
  require_rotations(R, nR, "R");
  const Points pts = points(r_obj, "r");
  // Broadcast: one of R, r may be a single value; otherwise their leading shapes must agree.
  const auto lR = lead_shape(R, 2), lr = lead_shape(pts.x, 1);
  if (nR != 1 && pts.n != 1 && lR != lr)
    throw py::value_error(
        "arguments 'R' and 'r' must have the same leading shape (or one of them none): got " +
        py_detail::shape_str(R) + " and " + py_detail::shape_str(pts.x));
  const bool batch_r = lr.size() > 0, batch_R = lR.size() > 0;
  std::vector<py::ssize_t> lead = (batch_r && (pts.n != 1 || !batch_R)) ? lr : lR;
  // An empty batch on either side gives an empty result (never an index into the other, empty, array).
  if (nR == 0 || pts.n == 0) lead = nR == 0 ? lR : lr;
  const py::ssize_t n = (nR == 0 || pts.n == 0) ? 0 : std::max(nR, pts.n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const py::ssize_t ir = pts.n == 1 ? 0 : i;
    if (f.inside(pts.at(ir))) throw_inside(f, "r", pts.x, ir, pts.at(ir));
  }
  std::vector<py::ssize_t> shape = lead;
  shape.push_back(3);
  Array M(shape), F(shape);
  double *pM = M.mutable_data(), *pF = F.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Mat3<double> Ri = Eigen::Map<const RowMat3>(R.data() + 9 * (nR == 1 ? 0 : i));
      const Vec6<double> w = dynamics::gravity_wrench<double>(f, b, Ri, pts.at(pts.n == 1 ? 0 : i));
      Eigen::Map<Vec3<double>>(pM + 3 * i) = w.head<3>();
      Eigen::Map<Vec3<double>>(pF + 3 * i) = w.tail<3>();
    }
  }
  py_detail::require_finite_result(pM, 3 * n, "r");
  py_detail::require_finite_result(pF, 3 * n, "r");
  return py::make_tuple(M, F);
}

Array point_acceleration(py::handle field, py::handle r_obj, double spin_rate, double t) {
  const Model f = to_model(field, "field");
  py_detail::finite(spin_rate, "spin_rate");
  py_detail::finite(t, "t");
  const Points pts = points(r_obj, "r");
  const Mat3<double> RNB = dynamics::rotation_NB(spin_rate, t);
  for (py::ssize_t i = 0; i < pts.n; ++i)
    if (f.inside(RNB.transpose() * pts.at(i))) throw_inside(f, "r", pts.x, i, pts.at(i));
  Array out = py_detail::make_like(pts.x, 1, {3});
  double* po = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < pts.n; ++i)
      Eigen::Map<Vec3<double>>(po + 3 * i) =
          dynamics::gravity_acceleration_N<double>(f, spin_rate, t, pts.at(i));
  }
  py_detail::require_finite_result(po, 3 * pts.n, "r");
  return out;
}

// ---- propagation
// ----------------------------------------------------------------------------------------------
dynamics::Method parse_method(const std::string& s) {
  if (s == "lgvi") return dynamics::Method::lgvi;
  if (s == "rkmk4") return dynamics::Method::rkmk4;
  throw py::value_error("argument 'method' must be 'lgvi' or 'rkmk4', got '" + s + "'");
}

std::string failure(Status s, const Model& f, dynamics::Method m) {
  switch (s) {
    case Status::inside_body:
      return "the spacecraft entered the gravity model's invalid domain: it is " + domain_of(f);
    case Status::not_converged:
      return std::string(
                 "the LGVI rotation equation has no solution at this step (|omega| dt too large for the "
                 "discrete map: reduce dt or raise substeps)") +
             (m == dynamics::Method::lgvi ? "" : "");
    case Status::non_finite_input:
      return "the state became non-finite";
    default:
      return std::string("the step failed (") + to_string(s) + ")";
  }
}

py::dict propagate(py::handle body_obj, py::handle field, double spin_rate, py::handle R0, py::handle r0,
                   py::handle omega0, py::handle v0, double dt, long steps, const std::string& method,
                   py::handle wrench, int substeps, double t0) {
  if (!py::isinstance<RigidBody<double>>(body_obj))
    throw py::type_error("argument 'body' must be a tse3gnc.dynamics.RigidBody");
  const RigidBody<double> body = body_obj.cast<RigidBody<double>>();
  const Model f = to_model(field, "field");
  py_detail::finite(spin_rate, "spin_rate");
  py_detail::positive(dt, "dt");
  py_detail::finite(t0, "t0");
  if (steps < 0)
    throw py::value_error("argument 'steps' must be an integer >= 0, got " + std::to_string(steps));
  if (substeps < 1)
    throw py::value_error("argument 'substeps' must be an integer >= 1, got " + std::to_string(substeps));
  const dynamics::Method m = parse_method(method);
  State<double> x;
  x.R = py_detail::rotation(R0, "R0");
  x.r = py_detail::vec3(r0, "r0");
  x.omega = py_detail::vec3(omega0, "omega0");
  x.v = py_detail::vec3(v0, "v0");
  if (dynamics::inside_at(f, spin_rate, t0, x.r))
    throw py::value_error("argument 'r0': r0 = " + vec_str(x.r) + " is " + domain_of(f));
  // The control wrench [M; F] in S: none, one held throughout, or one per step.
  Array u;
  bool per_step = false;
  if (!wrench.is_none()) {
    u = py_detail::to_array(wrench, "wrench");
    if (u.ndim() == 1 && u.shape(0) == 6) {
      per_step = false;
    } else if (u.ndim() == 2 && u.shape(0) == steps && u.shape(1) == 6) {
      per_step = true;
    } else {
      throw py::value_error("argument 'wrench' must be None, shape (6,) or (steps, 6) = (" +
                            std::to_string(steps) + ", 6) ([M; F] in S, N m and N), got " +
                            py_detail::shape_str(u));
    }
    py_detail::require_finite(u, "wrench");
  }
  const py::ssize_t n1 = steps + 1;
  Array t(n1), R({n1, py::ssize_t(3), py::ssize_t(3)}), r({n1, py::ssize_t(3)}), w({n1, py::ssize_t(3)}),
      v({n1, py::ssize_t(3)});
  double *pt = t.mutable_data(), *pR = R.mutable_data(), *pr = r.mutable_data(), *pw = w.mutable_data(),
         *pv = v.mutable_data();
  auto store = [&](py::ssize_t k, double tk) {
    pt[k] = tk;
    Eigen::Map<RowMat3>(pR + 9 * k) = x.R;
    Eigen::Map<Vec3<double>>(pr + 3 * k) = x.r;
    Eigen::Map<Vec3<double>>(pw + 3 * k) = x.omega;
    Eigen::Map<Vec3<double>>(pv + 3 * k) = x.v;
  };
  store(0, t0);
  Status status = Status::ok;
  long failed_at = -1;
  {
    py::gil_scoped_release nogil;
    Vec6<double> uk = Vec6<double>::Zero();
    if (!wrench.is_none() && !per_step) uk = Eigen::Map<const Vec6<double>>(u.data());
    for (long k = 0; k < steps; ++k) {
      if (per_step) uk = Eigen::Map<const Vec6<double>>(u.data() + 6 * k);
      const double tk = t0 + static_cast<double>(k) * dt;
      status = dynamics::propagate<double>(m, body, f, spin_rate, tk, uk, dt, substeps, x);
      if (status != Status::ok) {
        failed_at = k;
        break;
      }
      store(k + 1, t0 + static_cast<double>(k + 1) * dt);
    }
  }
  if (status != Status::ok)
    throw py::value_error("propagation failed at step " + std::to_string(failed_at) +
                          " (t = " + fmt(t0 + static_cast<double>(failed_at) * dt) +
                          " s, r = " + vec_str(x.r) + " m): " + failure(status, f, m));
  py::dict out;
  out["t"] = t;
  out["R"] = R;
  out["r"] = r;
  out["omega"] = w;
  out["v"] = v;
  return out;
}

}  // namespace

void bind_dynamics(py::module_ m) {
  // ---- fields
  // -----------------------------------------------------------------------------------------------
  py::class_<PM> pm(m, "PointMass",
                    "Point-mass (or homogeneous sphere) field U = mu/r in the small-body frame B "
                    "(docs/design.md section 4).");
  pm.def(py::init([](double mu) { return PM(py_detail::positive(mu, "mu")); }), py::arg("mu"),
         "mu: GM [m^3/s^2], finite > 0.")
      .def("__repr__", [](const PM& f) { return "PointMass(mu=" + fmt(f.mu()) + ")"; })
      .def(py::pickle([](const PM& f) { return py::make_tuple(f.mu()); },
                      [](py::tuple s) { return PM(s[0].cast<double>()); }));
  def_field<PM>(pm);

  py::class_<D2> d2(
      m, "Degree2",
      "Degree-2 field (the paper's Eq. 15-16, corrected in docs/design.md section 4): U = mu/r + mu R^2/r^3 "
      "[C20 (3 z^2/r^2 - 1)/2 + 3 C22 (x^2 - y^2)/r^2], C20 and C22 dimensionless. Valid outside the "
      "reference sphere |x| >= r_ref.");
  d2.def(py::init([](double mu, double c20, double c22, double r_ref) {
           return D2(py_detail::positive(mu, "mu"), py_detail::finite(c20, "c20"),
                     py_detail::finite(c22, "c22"), py_detail::positive(r_ref, "r_ref"));
         }),
         py::arg("mu"), py::arg("c20"), py::arg("c22"), py::arg("r_ref"),
         "mu [m^3/s^2] > 0; c20, c22 dimensionless (not the paper's printed km^-2 values, see docs/design.md "
         "section 9); "
         "r_ref [m] > 0.")
      .def_static(
          "from_ellipsoid",
          [](double mu, double a, double b, double c) {
            py_detail::positive(mu, "mu");
            py_detail::positive(a, "a");
            py_detail::positive(b, "b");
            py_detail::positive(c, "c");
            if (!(a >= b && b >= c))
              throw py::value_error("arguments 'a', 'b', 'c' must satisfy a >= b >= c > 0");
            const D2 f = D2::from_ellipsoid(mu, a, b, c);
            if (!std::isfinite(f.c20()) || !std::isfinite(f.c22()))
              throw py::value_error("arguments 'a', 'b', 'c' are too large in magnitude: a^2 overflows");
            return f;
          },
          py::arg("mu"), py::arg("a"), py::arg("b"), py::arg("c"),
          "The degree-2 field of a homogeneous ellipsoid with semi-axes a >= b >= c [m] along x, y, z of B: "
          "C20 R^2 = (2c^2 - a^2 - b^2)/10, C22 R^2 = (a^2 - b^2)/20, R = a (Eq. 16 corrected).")
      .def_property_readonly("c20", &D2::c20, "C20 (dimensionless).")
      .def_property_readonly("c22", &D2::c22, "C22 (dimensionless).")
      .def_property_readonly("r_ref", &D2::r_ref, "Reference radius [m].")
      .def("__repr__",
           [](const D2& f) {
             return "Degree2(mu=" + fmt(f.mu()) + ", c20=" + fmt(f.c20()) + ", c22=" + fmt(f.c22()) +
                    ", r_ref=" + fmt(f.r_ref()) + ")";
           })
      .def(py::pickle([](const D2& f) { return py::make_tuple(f.mu(), f.c20(), f.c22(), f.r_ref()); },
                      [](py::tuple s) {
                        return D2(s[0].cast<double>(), s[1].cast<double>(), s[2].cast<double>(),
                                  s[3].cast<double>());
                      }));
  def_field<D2>(d2);

  py::class_<EE> ee(
      m, "ExactEllipsoid",
      "Exterior field of a homogeneous triaxial ellipsoid, semi-axes a, b, c [m] along x, y, z of B, "
      "in closed form with Carlson's R_F and R_D (beyond the paper; docs/design.md section 4).");
  ee.def(py::init([](double mu, double a, double b, double c) {
           return EE(py_detail::positive(mu, "mu"), py_detail::positive(a, "a"), py_detail::positive(b, "b"),
                     py_detail::positive(c, "c"));
         }),
         py::arg("mu"), py::arg("a"), py::arg("b"), py::arg("c"))
      .def_property_readonly("a", &EE::a, "Semi-axis along x [m].")
      .def_property_readonly("b", &EE::b, "Semi-axis along y [m].")
      .def_property_readonly("c", &EE::c, "Semi-axis along z [m].")
      .def("__repr__",
           [](const EE& f) {
             return "ExactEllipsoid(mu=" + fmt(f.mu()) + ", a=" + fmt(f.a()) + ", b=" + fmt(f.b()) +
                    ", c=" + fmt(f.c()) + ")";
           })
      .def(py::pickle([](const EE& f) { return py::make_tuple(f.mu(), f.a(), f.b(), f.c()); },
                      [](py::tuple s) {
                        return EE(s[0].cast<double>(), s[1].cast<double>(), s[2].cast<double>(),
                                  s[3].cast<double>());
                      }));
  def_field<EE>(ee);

  m.def(
      "ellipsoid_coefficients",
      [](double a, double b, double c) {
        py_detail::positive(a, "a");
        py_detail::positive(b, "b");
        py_detail::positive(c, "c");
        if (!(a >= b && b >= c))
          throw py::value_error("arguments 'a', 'b', 'c' must satisfy a >= b >= c > 0");
        double c20, c22, r_ref;
        D2::ellipsoid_coefficients(a, b, c, c20, c22, r_ref);
        if (!std::isfinite(c20) || !std::isfinite(c22))
          throw py::value_error("arguments 'a', 'b', 'c' are too large in magnitude: a^2 overflows");
        return py::make_tuple(c20, c22, r_ref);
      },
      py::arg("a"), py::arg("b"), py::arg("c"),
      "(c20, c22, r_ref) of a homogeneous ellipsoid, semi-axes a >= b >= c [m] (Eq. 16 corrected, "
      "docs/design.md section "
      "4).");

  m.def(
      "rigid_body_wrench", &rigid_body_wrench, py::arg("field"), py::arg("R"), py::arg("r"), py::arg("m"),
      py::arg("J"),
      "Gravity wrench on the extended spacecraft, returned as (M_S, F_S) in the spacecraft frame S [N m, "
      "N].\n"
      "R (..., 3, 3) maps S components to B components, r (..., 3) is the centre of mass in B [m]; one of\n"
      "them may be unbatched. m [kg] > 0, J [kg m^2] (3, 3) or (3,) principal moments, about the centre of\n"
      "mass in S. Force: the corrected Eq. 18 (J_B = R J R^T) plus m grad of the non-central potential;\n"
      "torque: M_S = sum eps_ijk (J H_S)_kj e_i with H_S = R^T Hess(U) R (Eq. 20 for a point mass, plus the\n"
      "C20/C22 torque the paper omits). Both derive from one second-order potential energy.");
  m.def("point_acceleration", &point_acceleration, py::arg("field"), py::arg("r"), py::arg("spin_rate") = 0.0,
        py::arg("t") = 0.0,
        "Gravitational acceleration [m/s^2] of a point at r (..., 3) in N at time t for a body spinning at\n"
        "spin_rate [rad/s] about z (r_B = R_NB(t)^T r, a_N = R_NB(t) a_B); with spin_rate = 0 or t = 0, N = "
        "B.");

  // ---- rigid body and integration
  // -----------------------------------------------------------------------------
  py::class_<RigidBody<double>>(
      m, "RigidBody",
      "Mass and inertia of the spacecraft: I = blockdiag(J, m I3) (Eq. 12), J about the "
      "centre of mass in the spacecraft frame S.")
      .def(
          py::init(
              [](double mass, py::handle inertia) { return make_body(mass, inertia, "mass", "inertia"); }),
          py::arg("mass"), py::arg("inertia"),
          "mass [kg] finite > 0; inertia [kg m^2]: (3, 3) symmetric positive definite with principal moments "
          "obeying the triangle inequality, or (3,) principal moments.")
      .def_property_readonly(
          "mass", [](const RigidBody<double>& b) { return b.mass; }, "Mass [kg].")
      .def_property_readonly(
          "inertia",
          [](const RigidBody<double>& b) {
            Array J({py::ssize_t(3), py::ssize_t(3)});
            Eigen::Map<RowMat3>(J.mutable_data()) = b.J;
            return J;
          },
          "Inertia J [kg m^2], (3, 3) (a copy).")
      .def("__repr__",
           [](const RigidBody<double>& b) {
             return "RigidBody(mass=" + fmt(b.mass) + ", inertia=diag(" + fmt(b.J(0, 0)) + ", " +
                    fmt(b.J(1, 1)) + ", " + fmt(b.J(2, 2)) + ")...)";
           })
      .def(py::pickle(
          [](const RigidBody<double>& b) {
            std::vector<double> J(b.J.data(), b.J.data() + 9);
            return py::make_tuple(b.mass, J);
          },
          [](py::tuple s) {
            RigidBody<double> b;
            b.mass = s[0].cast<double>();
            const auto J = s[1].cast<std::vector<double>>();
            b.J = Eigen::Map<const Mat3<double>>(J.data());
            return b;
          }));

  py::class_<State<double>>(
      m, "State",
      "A state on TSE(3): R (3, 3) S to N, r (3,) in N [m], omega (3,) [rad/s] and v (3,) "
      "[m/s] in S.")
      .def(py::init<>())
      .def_readwrite("R", &State<double>::R)
      .def_readwrite("r", &State<double>::r)
      .def_readwrite("omega", &State<double>::omega)
      .def_readwrite("v", &State<double>::v);
  py::enum_<dynamics::Method>(m, "Method",
                              "Integrator: 'lgvi' (variational) or 'rkmk4' (Runge-Kutta-Munthe-Kaas).")
      .value("lgvi", dynamics::Method::lgvi)
      .value("rkmk4", dynamics::Method::rkmk4);
  m.def(
      "check_body",
      [](double mass, py::handle inertia) -> py::object {
        RigidBody<double> b;
        b.mass = mass;
        Array a = py_detail::to_array(inertia, "inertia");
        if (a.ndim() == 1 && a.shape(0) == 3)
          b.J = Eigen::Map<const Vec3<double>>(a.data()).asDiagonal();
        else if (a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3)
          b.J = Eigen::Map<const RowMat3>(a.data());
        else
          throw py::value_error("argument 'inertia' must have shape (3, 3) or (3,)");
        const dynamics::BodyCheck c = dynamics::check_body(b);
        if (c == dynamics::BodyCheck::ok) return py::none();
        return py::str(dynamics::to_string(c));
      },
      py::arg("mass"), py::arg("inertia"),
      "The mass-property check every caller uses (dynamics::check_body): None if valid, else what is wrong.");

  m.def(
      "twist_rate",
      [](const RigidBody<double>& b, py::handle V, py::handle u) {
        const Vec6<double> Vd =
            dynamics::twist_rate<double>(b, py_detail::vec6(V, "V"), py_detail::vec6(u, "u"));
        if (!Vd.allFinite())
          throw py::value_error("arguments 'V' and 'u' are too large in magnitude: V_dot overflows");
        Array out(py::ssize_t(6));
        Eigen::Map<Vec6<double>>(out.mutable_data()) = Vd;
        return out;
      },
      py::arg("body"), py::arg("V"), py::arg("u"),
      "V_dot from Eq. 11, I V_dot = ad*_V I V + u, with V = [omega; v] and u = [M; F] in S (ad* of Eq. 13).");

  m.def(
      "propagate", &propagate, py::arg("body"), py::arg("field"), py::arg("spin_rate"), py::arg("R0"),
      py::arg("r0"), py::arg("omega0"), py::arg("v0"), py::arg("dt"), py::arg("steps"),
      py::arg("method") = "lgvi", py::arg("wrench") = py::none(), py::arg("substeps") = 1,
      py::arg("t0") = 0.0,
      "Integrate Eq. 11 (g_dot = g V^, I V_dot = ad*_V I V + u_g + u_c) in N for a body spinning at "
      "spin_rate\n"
      "about z. Returns a dict of arrays t (steps+1,), R (steps+1, 3, 3) (S to N), r (steps+1, 3) in N,\n"
      "omega and v (steps+1, 3) in S. method 'lgvi' (Lee-Leok-McClamroch variational integrator, second "
      "order,\n"
      "symplectic) or 'rkmk4' (Runge-Kutta-Munthe-Kaas, fourth order); each output step is `substeps` equal\n"
      "steps; wrench None, [M; F] (6,) held, or (steps, 6) one per step (in S, N m and N).");
}

}  // namespace tse3gnc
