// Bindings of the filter baselines on the same TSE(3) model as the UKF: the Lie-group EKF (filter/ekf.hpp,
// analytic Jacobians in filter/tse3_jacobians.hpp), with the constructor and methods of tse3gnc.filter.Ukf
// (alpha is accepted and ignored, so that the two are interchangeable). Arguments are validated here with
// errors naming them (the helpers follow bindings/filter.cpp); the filter steps never throw.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <variant>

#include "bindings.hpp"
#include "common.hpp"
#include "filter_common.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/tse3_model.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using namespace py_detail;
using namespace filter_bind;
using EkfFilter = filter::Ekf<Model>;
using IekfFilter = filter::Iekf<Model>;

struct PyResult {
  std::string status;
  double nis;
  Array residual;
};

Model make_model(py::handle body, py::handle field, double spin_rate, const std::string& measurement,
                 const std::string& method, int substeps, py::handle bias) {
  Model m;
  m.body = to_body(body);
  m.field = to_field(field);
  m.spin_rate = finite(spin_rate, "spin_rate");
  m.measurement = to_measurement(measurement);
  m.method = to_method(method);
  if (substeps < 1) throw py::value_error("argument 'substeps' must be an integer >= 1");
  m.substeps = substeps;
  if (!bias.is_none()) m.bias = vec12(bias, "bias");
  return m;
}

template <class F>
F make_baseline(py::handle body, py::handle field, double spin_rate, py::handle Q, py::handle R,
                py::handle x0, py::handle P0, const std::string& measurement, py::handle alpha,
                const std::string& method, int substeps, py::handle gate, py::handle bias, double t0) {
  const Model m = make_model(body, field, spin_rate, measurement, method, substeps, bias);
  // alpha (the UKF's sigma spread) is validated like the Ukf's and otherwise unused.
  Array a = to_array(alpha, "alpha");
  require_finite(a, "alpha");
  if (!(a.ndim() == 0 || (a.ndim() == 1 && (a.shape(0) == 1 || a.shape(0) == 3))))
    throw py::value_error(
        "argument 'alpha' must be a number or 3 numbers (state, noise, measurement), got shape " +
        shape_str(a));
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!(a.data()[i] > 0 && a.data()[i] <= 1)) throw py::value_error("argument 'alpha' must lie in (0, 1]");
  filter::EkfOptions<double> opt;
  if (!gate.is_none()) opt.gate = positive(gate.cast<double>(), "gate");
  const State<double> x = to_state(x0, "x0");
  return F(m, x, cov12(P0, "P0"), cov12(Q, "Q"), cov12(R, "R"), opt, finite(t0, "t0"));
}

/// The methods shared by the baselines (the same as tse3gnc.filter.Ukf's).
template <class F, class Cls>
void bind_common(Cls& c) {
  c.def(
       "predict",
       [](F& f, py::handle u, double dt) {
         const Vec6<double> uc = vec6(u, "u");
         positive(dt, "dt");
         return std::string(to_string(f.predict(uc, dt)));
       },
       py::arg("u"), py::arg("dt"),
       "Propagate by dt with the control wrench u = [M; F] (in S) held: x+ = f(x, u, 0), P+ = F P F^T + Q. "
       "Returns 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).")
      .def(
          "update",
          [](F& f, py::handle z) {
            const Vec12 zz = vec12(z, "z");
            const auto r = f.update(zz);
            Array res({12});
            Eigen::Map<Vec12>(res.mutable_data()) = r.residual;
            return PyResult{to_string(r.status), r.nis, res};
          },
          py::arg("z"),
          "Measurement update with z of shape (12,): r = z (-) h(x), K = P H^T (H P H^T + R)^-1, "
          "x = phi(x, K r), Joseph-form P. Returns an UpdateResult.")
      .def_property_readonly("t", &F::time, "filter time (s), from t0 = 0 by default")
      .def_property_readonly(
          "state", [](const F& f) { return from_state(f.state()); }, "estimate (R, r, omega, v)")
      .def_property_readonly(
          "P", [](const F& f) { return from_mat12(f.covariance()); },
          "covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ekf), "
          "[Theta, rho, d_omega, nu] (Iekf)")
      .def_property_readonly("measurement", [](const F& f) { return to_string(f.model().measurement); })
      .def_property_readonly(
          "method", [](const F& f) { return f.model().method == dynamics::Method::rkmk4 ? "rkmk4" : "lgvi"; })
      .def_property_readonly("substeps", [](const F& f) { return f.model().substeps; })
      .def_property_readonly("gate",
                             [](const F& f) -> py::object {
                               return f.options().gate > 0 ? py::object(py::float_(f.options().gate))
                                                           : py::object(py::none());
                             })
      .def(
          "measure",
          [](const F& f, py::handle state) {
            Array out({12});
            Eigen::Map<Vec12>(out.mutable_data()) = f.model().predict_measurement(to_state(state, "state"));
            return out;
          },
          py::arg("state"),
          "h(x) of this filter's measurement model (with its bias) for a state (R, r, omega, v)")
      .def(
          "nees",
          [](const F& f, py::handle true_state) {
            return filter::nees(f.model(), to_state(true_state, "true_state"), f.state(), f.covariance());
          },
          py::arg("true_state"), "NEES of the current estimate against a true state (R, r, omega, v)");
}

/// jacobians(u, dt): (F, H) of the filter's model (ekf_transition, ekf_measurement_jacobian by ADL).
template <class F, class Cls>
void bind_jacobians(Cls& c) {
  c.def(
      "jacobians",
      [](const F& f, py::handle u, double dt) {
        const Vec6<double> uc = vec6(u, "u");
        positive(dt, "dt");
        Mat12 Fm, G;
        if (ekf_transition(f.model(), f.state(), uc, f.time(), dt, Fm, G) != Status::ok)
          throw py::value_error(
              "the transition could not be evaluated (a stage lies inside the field's domain)");
        return py::make_tuple(from_mat12(Fm), from_mat12(ekf_measurement_jacobian(f.model(), f.state())));
      },
      py::arg("u"), py::arg("dt"),
      "(F, H) at the current estimate and time: the transition over dt with u held and the measurement "
      "Jacobian, both (12, 12) in this filter's error coordinates.");
}

}  // namespace

void bind_filter_baselines(pybind11::module_ m) {
  py::class_<PyResult>(
      m, "BaselineUpdateResult",
      "Result of Ekf.update and Iekf.update: status, NIS and the innovation (the fields of UpdateResult).")
      .def_readonly("status", &PyResult::status,
                    "'ok', 'repaired' (P was repaired to stay SPD), 'gated' (NIS above the gate; not used), "
                    "'rejected' or 'non_finite_input' (state and P unchanged)")
      .def_readonly(
          "nis", &PyResult::nis,
          "normalized innovation squared r^T (H P H^T + R)^-1 r (also when gated; NaN if rejected before it)")
      .def_readonly("residual", &PyResult::residual, "innovation r = z (-) h(x_hat), shape (12,)")
      .def_property_readonly("gated", [](const PyResult& r) { return r.status == "gated"; })
      .def("__getitem__",
           [](const PyResult& r, const std::string& k) -> py::object {
             if (k == "status") return py::str(r.status);
             if (k == "nis") return py::float_(r.nis);
             if (k == "residual") return r.residual;
             throw py::key_error(k);
           })
      .def("__repr__", [](const PyResult& r) {
        return "UpdateResult(status='" + r.status + "', nis=" + std::to_string(r.nis) + ")";
      });

  py::class_<EkfFilter> ekf(m, "Ekf", R"doc(
Lie-group extended Kalman filter on TSE(3), on the same model as Ukf (the paper's Eq. 11, 21, 25-36).

Same state, error coordinates [Theta, rho, omega, v] of the retraction phi(x, xi) = (g exp(xi_g^), V + xi_V)
(Eq. 35-36 corrected), propagation (`method`, `substeps`), process noise on the right per filter step (Eq. 21)
and measurement models ('pose', 'se3_log', with `bias`) as Ukf. Propagation P+ = F P F^T + Q with the analytic
transition F (RK4 on the error dynamics along the RKMK4 stages: -ad_V, Euler's J^-1((J w)^ - w^ J), v x w, and
the gravity wrench's dependence on attitude and position including the gravity gradient); update with the
analytic H (blockdiag(I, R, I, I) for 'pose', I for 'se3_log', corrected for a bias) and Joseph-form P.
`alpha` is accepted for interchangeability with Ukf and ignored. `gate`: NIS threshold; None disables.
)doc");
  ekf.def(py::init(&make_baseline<EkfFilter>), py::arg("body"), py::arg("field"), py::arg("spin_rate"),
          py::arg("Q"), py::arg("R"), py::arg("x0"), py::arg("P0"), py::arg("measurement") = "pose",
          py::arg("alpha") = 1e-3, py::arg("method") = "rkmk4", py::arg("substeps") = 1,
          py::arg("gate") = py::none(), py::arg("bias") = py::none(), py::arg("t0") = 0.0);
  bind_common<EkfFilter>(ekf);
  bind_jacobians<EkfFilter>(ekf);

  py::class_<IekfFilter> iekf(m, "Iekf", R"doc(
Invariant extended Kalman filter on the TSE(3) model (filter/iekf.hpp), with the constructor and methods of
Ekf and Ukf (`alpha` accepted and ignored).

The error is the left-invariant error of the extended pose X = (R, r, u), u = R v, with the angular velocity
Euclidean: xi = [Theta, rho, d_omega, nu] of phi(x, xi) = X exp_SE2(3)([Theta, rho, nu]), omega + d_omega.
P (and `nees`) are in these coordinates. The pose measurement's position residual is rotated into the
predicted body frame (a left-invariant observation: H = [I 0] on the pose rows without a bias), its noise
rotated with it. Same dynamics, process noise (in the TSE(3) sense of Ukf and Ekf) and measurement models.
The kinematics are invariant; gravity and Euler's equation make the transition depend on the estimate.
)doc");
  iekf.def(py::init(&make_baseline<IekfFilter>), py::arg("body"), py::arg("field"), py::arg("spin_rate"),
           py::arg("Q"), py::arg("R"), py::arg("x0"), py::arg("P0"), py::arg("measurement") = "pose",
           py::arg("alpha") = 1e-3, py::arg("method") = "rkmk4", py::arg("substeps") = 1,
           py::arg("gate") = py::none(), py::arg("bias") = py::none(), py::arg("t0") = 0.0);
  bind_common<IekfFilter>(iekf);
  bind_jacobians<IekfFilter>(iekf);
}

}  // namespace tse3gnc
