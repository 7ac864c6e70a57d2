// Bindings of the filter area: the UKF on TSE(3) (the paper's Eq. 34-50, corrected as in DESIGN.md 6), the
// consistency statistics (NEES, chi-square quantiles and intervals) and the measurement models. Every
// argument is validated here, with errors that name it; the filter steps themselves never throw.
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
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using namespace py_detail;
using namespace filter_bind;
using Filter = filter::Ukf<Model>;

struct PyResult {
  std::string status;
  double nis;
  Array residual;
};

Filter make_filter(py::handle body, py::handle field, double spin_rate, py::handle Q, py::handle R,
                   py::handle x0, py::handle P0, const std::string& measurement, py::handle alpha,
                   const std::string& method, int substeps, py::handle gate, py::handle bias, double t0) {
  Model m;
  m.body = to_body(body);
  m.field = to_field(field);
  m.spin_rate = finite(spin_rate, "spin_rate");
  m.measurement = to_measurement(measurement);
  m.method = to_method(method);
  if (substeps < 1) throw py::value_error("argument 'substeps' must be an integer >= 1");
  m.substeps = substeps;
  if (!bias.is_none()) m.bias = vec12(bias, "bias");
  filter::UkfOptions<double> opt;
  Array a = to_array(alpha, "alpha");
  require_finite(a, "alpha");
  if (a.ndim() == 0 || (a.ndim() == 1 && a.shape(0) == 1)) {
    opt.alpha_state = opt.alpha_noise = opt.alpha_measurement = a.data()[0];
  } else if (a.ndim() == 1 && a.shape(0) == 3) {
    opt.alpha_state = a.data()[0];
    opt.alpha_noise = a.data()[1];
    opt.alpha_measurement = a.data()[2];
  } else {
    throw py::value_error(
        "argument 'alpha' must be a number or 3 numbers (state, noise, measurement), got shape " +
        shape_str(a));
  }
  for (double al : {opt.alpha_state, opt.alpha_noise, opt.alpha_measurement})
    if (!(al > 0 && al <= 1)) throw py::value_error("argument 'alpha' must lie in (0, 1]");
  if (!gate.is_none()) {
    if (!py::isinstance<py::float_>(gate) && !py::isinstance<py::int_>(gate))
      throw py::type_error("argument 'gate' must be None or a number (the NIS threshold)");
    opt.gate = positive(gate.cast<double>(), "gate");
  }
  const State<double> x = to_state(x0, "x0");
  return Filter(m, x, cov12(P0, "P0"), cov12(Q, "Q"), cov12(R, "R"), opt, finite(t0, "t0"));
}

}  // namespace

void bind_filter(pybind11::module_ m) {
  py::class_<PyResult>(m, "UpdateResult", "Result of Ukf.update: status, NIS and the innovation (Eq. 48-50).")
      .def_readonly("status", &PyResult::status,
                    "'ok', 'repaired' (P was repaired to stay SPD), 'gated' (NIS above the gate; not used), "
                    "'rejected' or 'non_finite_input' (state and P unchanged)")
      .def_readonly(
          "nis", &PyResult::nis,
          "normalized innovation squared r^T P_zz^-1 r (also when gated; NaN if rejected before it)")
      .def_readonly("residual", &PyResult::residual, "innovation r = z (-) z_hat, shape (12,)")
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

  py::class_<Filter>(m, "Ukf", R"doc(
Unscented Kalman filter on TSE(3) (UKF-M; the paper's Eq. 34-50 with DESIGN.md 6's corrections).

State x = (R, r, omega, v); its 12-dimensional error is ordered [Theta, rho, omega, v] as the retraction
phi(x, xi) = (g exp(xi_g^), V + xi_V) (Eq. 35) with phi^-1 = [log(g_hat^-1 g); V - V_hat] (Eq. 36 corrected).
Propagation: the dynamics' integrator (`method`, `substeps` equal substeps) with the control wrench u = [M; F]
held, then process noise (g exp(eta_g^), V + eta_V), eta ~ N(0, Q) per filter step (Eq. 21, 32); the noise
sigma points leave the state unperturbed (Eq. 40 counts P twice). Weights Eq. 34; the mean predicted
measurement uses W_m (Eq. 47 corrected), P_zz's centre term W_c (Eq. 48).
Measurements (12-vectors): 'pose' [rotation vector of R_m; r (N); omega; v] with the attitude residual
log(R_pred^T R_m) formed on the group; 'se3_log' [log_SE3(g_m); V_m] (Eq. 25-27) with the residual
log(exp(xi_pred)^-1 exp(xi_m)). Neither wraps at pi. `bias` (12,) is a constant measurement bias modelled in
h (Eq. 29): h(x) = h0(x) (+) bias. `gate`: NIS threshold (e.g. chi2_quantile(0.9999, 12)); None disables.
`alpha`: one spread or (state, noise, measurement). Q, R, P0: (12, 12) SPD or (12,) variances.
)doc")
      .def(py::init(&make_filter), py::arg("body"), py::arg("field"), py::arg("spin_rate"), py::arg("Q"),
           py::arg("R"), py::arg("x0"), py::arg("P0"), py::arg("measurement") = "pose",
           py::arg("alpha") = 1e-3, py::arg("method") = "rkmk4", py::arg("substeps") = 1,
           py::arg("gate") = py::none(), py::arg("bias") = py::none(), py::arg("t0") = 0.0)
      .def(
          "predict",
          [](Filter& f, py::handle u, double dt) {
            const Vec6<double> uc = vec6(u, "u");
            positive(dt, "dt");
            return std::string(to_string(f.predict(uc, dt)));
          },
          py::arg("u"), py::arg("dt"),
          "Propagate by dt with the control wrench u = [M; F] (in S) held (Eq. 37-45). Returns the status: "
          "'ok', "
          "'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).")
      .def(
          "update",
          [](Filter& f, py::handle z) {
            const Vec12 zz = vec12(z, "z");
            const auto r = f.update(zz);
            Array res({12});
            Eigen::Map<Vec12>(res.mutable_data()) = r.residual;
            return PyResult{to_string(r.status), r.nis, res};
          },
          py::arg("z"), "Measurement update with z of shape (12,) (Eq. 46-50). Returns an UpdateResult.")
      .def_property_readonly("t", &Filter::time, "filter time (s), from t0 = 0 by default")
      .def_property_readonly(
          "state", [](const Filter& f) { return from_state(f.state()); }, "estimate (R, r, omega, v)")
      .def_property_readonly(
          "P", [](const Filter& f) { return from_mat12(f.covariance()); },
          "covariance (12, 12) of the error [Theta, rho, omega, v]")
      .def_property_readonly("measurement", [](const Filter& f) { return to_string(f.model().measurement); })
      .def_property_readonly(
          "method",
          [](const Filter& f) { return f.model().method == dynamics::Method::rkmk4 ? "rkmk4" : "lgvi"; })
      .def_property_readonly("substeps", [](const Filter& f) { return f.model().substeps; })
      .def_property_readonly("gate",
                             [](const Filter& f) -> py::object {
                               return f.options().gate > 0 ? py::object(py::float_(f.options().gate))
                                                           : py::object(py::none());
                             })
      .def(
          "measure",
          [](const Filter& f, py::handle state) {
            Array out({12});
            Eigen::Map<Vec12>(out.mutable_data()) = f.model().predict_measurement(to_state(state, "state"));
            return out;
          },
          py::arg("state"),
          "h(x) of this filter's measurement model (with its bias) for a state (R, r, omega, v)")
      .def(
          "nees",
          [](const Filter& f, py::handle true_state) {
            return filter::nees(f.model(), to_state(true_state, "true_state"), f.state(), f.covariance());
          },
          py::arg("true_state"), "NEES of the current estimate against a true state (R, r, omega, v)");

  m.def(
      "nees",
      [](py::handle true_state, py::handle est_state, py::handle P) {
        const Model model;
        const double e = filter::nees(model, to_state(true_state, "true_state"),
                                      to_state(est_state, "est_state"), cov12(P, "P"));
        if (!std::isfinite(e))
          throw py::value_error(
              "arguments 'true_state', 'est_state', 'P' are too large in magnitude: NEES overflows");
        return e;
      },
      py::arg("true_state"), py::arg("est_state"), py::arg("P"),
      "Normalized estimation error squared e^T P^-1 e with e = phi^-1(x_hat, x_true) = [log(g_hat^-1 g); V - "
      "V_hat] (Eq. 36 corrected). States are tuples (R, r, omega, v); P is (12, 12).");

  m.def(
      "chi2_quantile",
      [](py::handle p, double dof) {
        positive(dof, "dof");
        Array a = to_array(p, "p");
        Array out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
        for (py::ssize_t i = 0; i < a.size(); ++i) {
          const double pi = a.data()[i];
          if (!(pi >= 0 && pi <= 1)) throw py::value_error("argument 'p' must lie in [0, 1]");
          out.mutable_data()[i] = filter::chi2_quantile(pi, dof);
          if (std::isnan(out.data()[i]))  // +inf at p = 1 is exact; NaN (e.g. p = 5e-324) is not
            throw py::value_error("argument 'p' is too close to 0 for this dof: the quantile underflows");
        }
        return out;
      },
      py::arg("p"), py::arg("dof"),
      "Chi-square quantile (inverse distribution function), elementwise over p; computed in C++ "
      "(Wilson-Hilferty "
      "start, Newton steps on the regularized incomplete gamma function).");
  m.def(
      "chi2_cdf",
      [](py::handle x, double dof) {
        positive(dof, "dof");
        Array a = to_array(x, "x");
        Array out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
        for (py::ssize_t i = 0; i < a.size(); ++i) {
          const double xi = a.data()[i];
          if (std::isnan(xi)) throw py::value_error("argument 'x' must not be NaN");
          // The limits exactly (the series would give inf/inf = NaN at +inf).
          out.mutable_data()[i] = std::isinf(xi) ? (xi > 0 ? 1.0 : 0.0) : filter::chi2_cdf(xi, dof);
          if (!std::isfinite(out.data()[i]))
            throw py::value_error("argument 'dof' is too small: the distribution function is not finite");
        }
        return out;
      },
      py::arg("x"), py::arg("dof"), "Chi-square distribution function, elementwise over x.");
  m.def(
      "chi2_interval",
      [](double dof, int runs, double level) {
        positive(dof, "dof");
        if (runs < 1) throw py::value_error("argument 'runs' must be an integer >= 1");
        if (!(level > 0 && level < 1)) throw py::value_error("argument 'level' must lie in (0, 1)");
        double lo, hi;
        filter::chi2_interval(dof, runs, level, lo, hi);
        return py::make_tuple(lo, hi);
      },
      py::arg("dof"), py::arg("runs"), py::arg("level") = 0.95,
      "Two-sided interval (lo, hi) of probability `level` for the average of `runs` independent "
      "chi-square(dof) "
      "values (e.g. the NEES averaged over Monte Carlo runs: runs * average ~ chi-square(runs dof)).");
  m.def(
      "measure",
      [](py::handle state, const std::string& measurement, py::handle noise, py::handle bias) {
        const auto kind = to_measurement(measurement);
        const State<double> x = to_state(state, "state");
        const Vec12 zeta = noise.is_none() ? Vec12::Zero().eval() : vec12(noise, "noise");
        const Vec12 b = bias.is_none() ? Vec12::Zero().eval() : vec12(bias, "bias");
        Array out({12});
        Eigen::Map<Vec12>(out.mutable_data()) = filter::measure_noisy(kind, x, zeta, b);
        require_finite_result(out.data(), 12, "noise");
        return out;
      },
      py::arg("state"), py::arg("measurement") = "pose", py::arg("noise") = py::none(),
      py::arg("bias") = py::none(),
      "A measurement z (12,) of a state (R, r, omega, v): h(x) (+) bias (+) noise, the perturbations on the "
      "right "
      "(R exp(zeta_Theta^) for 'pose', g exp(zeta_g^) for 'se3_log'; additive elsewhere).");
  m.def(
      "residual",
      [](py::handle z_meas, py::handle z_pred, const std::string& measurement) {
        Array out({12});
        Eigen::Map<Vec12>(out.mutable_data()) =
            filter::residual(to_measurement(measurement), vec12(z_meas, "z_meas"), vec12(z_pred, "z_pred"));
        require_finite_result(out.data(), 12, "z_meas");
        return out;
      },
      py::arg("z_meas"), py::arg("z_pred"), py::arg("measurement") = "pose",
      "z_meas (-) z_pred formed through the group (no wrap at pi).");
}

}  // namespace tse3gnc
