// Bindings of the filter area (docs/design.md section 6): the TSE(3) model, the three filters on it (Ukf,
// Ekf, Iekf) with one constructor signature in the order of C++, (model, x0, P0, Q, R, options, t0), one
// UpdateResult, the options types, the consistency statistics (NEES, chi-square quantiles and intervals) and
// the measurement models. Every argument is validated here, with errors that name it; the filter steps
// themselves never throw.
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
#include "tse3gnc/filter/ukf.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using namespace py_detail;
using namespace filter_bind;
using Result = filter::UpdateResult<double, 12>;
using UkfOptions = filter::UkfOptions<double>;
using FilterOptions = filter::FilterOptions<double>;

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

/// gate: None (off) or a positive NIS threshold.
double to_gate(py::handle gate) {
  if (gate.is_none()) return 0.0;
  if (!py::isinstance<py::float_>(gate) && !py::isinstance<py::int_>(gate))
    throw py::type_error("argument 'gate' must be None or a number (the NIS threshold)");
  return positive(gate.cast<double>(), "gate");
}

UkfOptions make_ukf_options(py::handle alpha, py::handle gate) {
  UkfOptions opt;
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
  opt.gate = to_gate(gate);
  return opt;
}

py::object gate_of(double g) {
  return g > 0 ? py::object(py::float_(g)) : py::object(py::none());
}

/// One binding for the three filters: the same constructor, methods and properties.
template <class F>
void bind_filter_class(py::module_& m, const char* name, const char* doc) {
  using Opt = typename F::Options;
  py::class_<F> c(m, name, doc);
  c.def(py::init([](const Model& model, py::handle x0, py::handle P0, py::handle Q, py::handle R,
                    py::handle options, double t0) {
          Opt opt{};
          if (!options.is_none()) {
            try {
              opt = py::cast<Opt>(options);
            } catch (py::cast_error&) {
              throw py::type_error(std::string("argument 'options' of ") + py::type_id<F>() + " must be " +
                                   (std::is_same_v<Opt, UkfOptions> ? "a tse3gnc.filter.UkfOptions"
                                                                    : "a tse3gnc.filter.FilterOptions") +
                                   " or None");
            }
          }
          return F(model, to_state(x0, "x0"), cov12(P0, "P0"), cov12(Q, "Q"), cov12(R, "R"), opt,
                   finite(t0, "t0"));
        }),
        py::arg("model"), py::arg("x0"), py::arg("P0"), py::arg("Q"), py::arg("R"),
        py::arg("options") = py::none(), py::arg("t0") = 0.0)
      .def(
          "predict",
          [](F& f, py::handle u, double dt) {
            const Vec6<double> uc = vec6(u, "u");
            positive(dt, "dt");
            return std::string(to_string(f.predict(uc, dt)));
          },
          py::arg("u"), py::arg("dt"),
          "Propagate by dt with the control wrench u = [M; F] (in S) held. Returns the status: 'ok', "
          "'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).")
      .def(
          "update", [](F& f, py::handle z) { return f.update(vec12(z, "z")); }, py::arg("z"),
          "Measurement update with z of shape (12,) (the model's measurement). Returns an UpdateResult.")
      .def_property_readonly("t", &F::time, "filter time (s), from t0 = 0 by default")
      .def_property_readonly(
          "state", [](const F& f) { return from_state(f.state()); }, "estimate (R, r, omega, v)")
      .def_property_readonly(
          "P", [](const F& f) { return from_mat12(f.covariance()); },
          "covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ukf, Ekf), "
          "[Theta, rho, d_omega, nu] (Iekf)")
      .def_property_readonly(
          "model", [](const F& f) -> Model { return Model(f.model()); }, "the filter's Tse3Model (a copy)")
      .def_property_readonly("options", [](const F& f) { return f.options(); })
      .def_property_readonly("gate", [](const F& f) { return gate_of(f.options().gate); })
      .def(
          "measure",
          [](const F& f, py::handle state) {
            Array out(12);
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
  if constexpr (!std::is_same_v<Opt, UkfOptions>) {
    c.def(
        "jacobians",
        [](const F& f, py::handle u, double dt) {
          const Vec6<double> uc = vec6(u, "u");
          positive(dt, "dt");
          Mat12 Fm, G;
          Status ps = Status::ok;
          const State<double> xp = f.model().propagate(f.state(), uc, Vec12::Zero(), f.time(), dt, ps);
          if (ps != Status::ok ||
              ekf_transition(f.model(), f.state(), xp, uc, f.time(), dt, Fm, G) != Status::ok)
            throw py::value_error(
                "the transition could not be evaluated (a stage lies inside the field's domain)");
          return py::make_tuple(from_mat12(Fm), from_mat12(ekf_measurement_jacobian(f.model(), f.state())));
        },
        py::arg("u"), py::arg("dt"),
        "(F, H) at the current estimate and time: the transition over dt with u held and the measurement "
        "Jacobian, both (12, 12) in this filter's error coordinates.");
  }
}

}  // namespace

void bind_filter(pybind11::module_ m) {
  py::class_<Model>(m, "Tse3Model", R"doc(
The TSE(3) model shared by the three filters (filter/tse3_model.hpp): the body, the gravity field, the small
body's spin rate, the measurement model ('pose' or 'se3_log', with an optional constant `bias` (12,) modelled
in h: h(x) = h0(x) (+) bias), and the integrator of the propagation (`method` 'rkmk4' or 'lgvi' over
`substeps` equal substeps, the control wrench held). The error is ordered [Theta, rho, omega, v] as the
retraction phi(x, xi) = (g exp(xi_g^), V + xi_V), phi^-1 = [log(g_hat^-1 g); V - V_hat].
)doc")
      .def(py::init(&make_model), py::arg("body"), py::arg("field"), py::arg("spin_rate"),
           py::arg("measurement") = "pose", py::arg("method") = "rkmk4", py::arg("substeps") = 1,
           py::arg("bias") = py::none())
      .def_property_readonly("measurement", [](const Model& mo) { return to_string(mo.measurement); })
      .def_property_readonly(
          "method", [](const Model& mo) { return mo.method == dynamics::Method::rkmk4 ? "rkmk4" : "lgvi"; })
      .def_property_readonly("substeps", [](const Model& mo) { return mo.substeps; })
      .def_property_readonly("spin_rate", [](const Model& mo) { return mo.spin_rate; })
      .def_property_readonly("bias", [](const Model& mo) {
        Array out(12);
        Eigen::Map<Vec12>(out.mutable_data()) = mo.bias;
        return out;
      });

  py::class_<FilterOptions>(m, "FilterOptions", "Options of Ekf and Iekf: the NIS gate (None: off).")
      .def(py::init([](py::handle gate) {
             FilterOptions o;
             o.gate = to_gate(gate);
             return o;
           }),
           py::arg("gate") = py::none())
      .def_property_readonly("gate", [](const FilterOptions& o) { return gate_of(o.gate); });
  py::class_<UkfOptions>(
      m, "UkfOptions",
      "Options of Ukf: the sigma spreads `alpha` (one, or state, noise, measurement) and the "
      "NIS gate (None: off).")
      .def(py::init(&make_ukf_options), py::arg("alpha") = 1e-3, py::arg("gate") = py::none())
      .def_property_readonly("gate", [](const UkfOptions& o) { return gate_of(o.gate); })
      .def_property_readonly("alpha", [](const UkfOptions& o) {
        return py::make_tuple(o.alpha_state, o.alpha_noise, o.alpha_measurement);
      });

  py::class_<Result>(m, "UpdateResult",
                     "Result of a filter update: status, NIS (with its degrees of freedom) "
                     "and the innovation.")
      .def_property_readonly(
          "status", [](const Result& r) { return std::string(to_string(r.status)); },
          "'ok', 'repaired' (P was repaired to stay SPD), 'gated' (NIS above the gate; not used), "
          "'rejected' or 'non_finite_input' (state and P unchanged)")
      .def_readonly("nis", &Result::nis,
                    "normalized innovation squared r^T P_zz^-1 r (also when gated; NaN if it could not be "
                    "evaluated)")
      .def_readonly("dof", &Result::dof, "degrees of freedom of nis (12 for the full-state measurement)")
      .def_readonly("gated_groups", &Result::gated_groups, "groups rejected by their own gate")
      .def_property_readonly(
          "residual",
          [](const Result& r) {
            Array res(12);
            Eigen::Map<Vec12>(res.mutable_data()) = r.residual;
            return res;
          },
          "innovation r = z (-) z_hat, shape (12,)")
      .def_property_readonly("gated", [](const Result& r) { return r.status == Status::gated; })
      .def("__getitem__",
           [](const Result& r, const std::string& k) -> py::object {
             if (k == "status") return py::str(to_string(r.status));
             if (k == "nis") return py::float_(r.nis);
             if (k == "dof") return py::int_(r.dof);
             if (k == "residual")
               return py::module_::import("numpy").attr("array")(py::cast(r).attr("residual"));
             throw py::key_error(k);
           })
      .def("__repr__", [](const Result& r) {
        return std::string("UpdateResult(status='") + to_string(r.status) +
               "', nis=" + std::to_string(r.nis) + ", dof=" + std::to_string(r.dof) + ")";
      });

  bind_filter_class<filter::Ukf<Model>>(m, "Ukf", R"doc(
Unscented Kalman filter on TSE(3) (UKF-M; the paper's Eq. 34-50 with docs/design.md section 6's corrections):
Ukf(model, x0, P0, Q, R, options=UkfOptions(), t0=0.0). The noise sigma points leave the state unperturbed
(Eq. 40 counts P twice); weights Eq. 34; the mean predicted measurement uses W_m (Eq. 47 corrected), P_zz's
centre term W_c (Eq. 48). Q, R, P0: (12, 12) SPD or (12,) variances.
)doc");
  bind_filter_class<filter::Ekf<Model>>(m, "Ekf", R"doc(
Lie-group extended Kalman filter on TSE(3): Ekf(model, x0, P0, Q, R, options=FilterOptions(), t0=0.0). Same
error coordinates as Ukf; P+ = F P F^T + Q with the analytic transition F (RK4 on the error dynamics along the
RKMK4 stages, gravity gradient included); update with the analytic H and the Joseph-form covariance.
)doc");
  bind_filter_class<filter::Iekf<Model>>(m, "Iekf", R"doc(
Invariant extended Kalman filter (filter/iekf.hpp): Iekf(model, x0, P0, Q, R, options=FilterOptions(),
t0=0.0). The error is the left-invariant error of the extended pose X = (R, r, u), u = R v, with the angular
velocity Euclidean: xi = [Theta, rho, d_omega, nu]; P and nees are in these coordinates. The pose
measurement's position residual is rotated into the predicted body frame (a left-invariant observation).
)doc");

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
        Array out(12);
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
        Array out(12);
        Eigen::Map<Vec12>(out.mutable_data()) =
            filter::residual(to_measurement(measurement), vec12(z_meas, "z_meas"), vec12(z_pred, "z_pred"));
        require_finite_result(out.data(), 12, "z_meas");
        return out;
      },
      py::arg("z_meas"), py::arg("z_pred"), py::arg("measurement") = "pose",
      "z_meas (-) z_pred formed through the group (no wrap at pi).");
}

}  // namespace tse3gnc
