// Bindings of the closed loop: tse3gnc._core.sim.ClosedLoopConfig (the C++ struct of sim/config.hpp, bound
// field by field), its enums, and ClosedLoop(config), which runs the loop with the filter config.filter.
//
// The configuration is range-checked in one place, sim::first_invalid (sim/config.hpp): ClosedLoop raises
// ValueError("config.<field>[: element k]: expected <form>") for the first offending field, and
// ClosedLoopConfig.first_invalid() returns (field, index, expected) or None for the scenario loader, which
// names the TOML key (python/tse3gnc/scenario.py).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <variant>

#include "bindings.hpp"
#include "common.hpp"
#include "record.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/sim/closed_loop.hpp"
#include "tse3gnc/sim/config.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py_detail::Array;
using py_detail::put_attitude;
using py_detail::rows;
using py_detail::vectors;
using Field = gravity::Model<double>;
using Config = sim::ClosedLoopConfig<Field>;
template <template <class> class F>
using Loop = sim::ClosedLoop<Field, F>;

/// A bound object of one of the alternatives of a variant (the classes bound in the other binding files).
template <class Variant, size_t I = 0>
bool from_py(py::handle h, Variant& out) {
  if constexpr (I == std::variant_size_v<Variant>) {
    return false;
  } else {
    using T = std::variant_alternative_t<I, Variant>;
    if constexpr (std::is_same_v<T, std::monostate>) {
      if (h.is_none()) {
        out = std::monostate{};
        return true;
      }
    } else if (py::isinstance<T>(h)) {
      out = h.cast<T>();
      return true;
    }
    return from_py<Variant, I + 1>(h, out);
  }
}

template <class Variant>
py::object to_py(const Variant& v) {
  return std::visit(
      [](const auto& x) -> py::object {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::monostate>)
          return py::none();
        else
          return py::cast(x);
      },
      v);
}

Field field_arg(py::handle h, const char* name) {
  gravity::Fields<double> v;
  if (!from_py(h, v))
    throw py::type_error(std::string("config.") + name +
                         ": expected a gravity field (tse3gnc.gravity PointMass, Degree2, ExactEllipsoid, "
                         "SphericalHarmonics or Polyhedron)");
  return std::visit([](const auto& f) { return Field(f); }, v);
}

Mat3<double> inertia_arg(py::handle obj) {
  Array a = py_detail::to_array(obj, "inertia");  // refuses a complex array (TypeError)
  if (a.ndim() == 1 && a.shape(0) == 3) return Eigen::Map<const Vec3<double>>(a.data()).asDiagonal();
  if (a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3)
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a.data());
  throw py::value_error("argument 'inertia' must have shape (3, 3) or (3,), got " + py_detail::shape_str(a));
}

std::string invalid_message(const sim::Invalid& e) {
  std::string s = std::string("config.") + e.field;
  if (e.index >= 0) s += "[" + std::to_string(e.index) + "]";
  return s + ": expected " + e.expected;
}

/// The loop with the filter of config.filter, behind one Python class.
class AnyLoop {
 public:
  explicit AnyLoop(const Config& c) {
    if (const sim::Invalid e = sim::first_invalid(c)) throw py::value_error(invalid_message(e));
    switch (c.filter) {
      case sim::FilterType::ukf:
        v_ = std::make_unique<Loop<filter::Ukf>>(c);
        break;
      case sim::FilterType::ekf:
        v_ = std::make_unique<Loop<filter::Ekf>>(c);
        break;
      case sim::FilterType::iekf:
        v_ = std::make_unique<Loop<filter::Iekf>>(c);
        break;
    }
  }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const {
    return std::visit([&](const auto& p) -> decltype(auto) { return fn(*p); }, v_);
  }
  int advance(int n) {
    return std::visit([n](auto& p) { return p->advance(n); }, v_);
  }

 private:
  std::variant<std::unique_ptr<Loop<filter::Ukf>>, std::unique_ptr<Loop<filter::Ekf>>,
               std::unique_ptr<Loop<filter::Iekf>>>
      v_;
};

template <class L>
py::dict results(const L& loop) {
  const auto& r = loop.record();
  const auto n = static_cast<py::ssize_t>(loop.samples());
  py::dict out;
  out["t"] = rows(r.t.data(), n, {});
  using States = std::vector<State<double>>;
  const std::pair<std::string, const States*> states[2] = {{"true", &r.truth}, {"est", &r.estimate}};
  for (const auto& p : states) {
    const std::string& who = p.first;
    const States& xs = *p.second;
    put_attitude(out, who, n, [&](py::ssize_t i) -> const Mat3<double>& { return xs[i].R; });
    out[(who + "_r").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].r; });
    out[(who + "_omega").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].omega; });
    out[(who + "_v").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].v; });
  }
  put_attitude(out, "ref", n, [&](py::ssize_t i) -> const Mat3<double>& { return r.reference[i].R; });
  out["ref_r"] = vectors(n, [&](py::ssize_t i) { return r.reference[i].r; });
  out["ref_v"] = vectors(n, [&](py::ssize_t i) { return r.reference[i].v; });
  out["meas"] = vectors(n, [&](py::ssize_t i) { return r.meas[i]; });
  py::array_t<bool> ok(n);
  for (py::ssize_t i = 0; i < n; ++i) ok.mutable_data()[i] = r.meas_ok[i] != 0;
  out["meas_ok"] = ok;
  out["sigma"] = vectors(n, [&](py::ssize_t i) { return r.sigma[i]; });
  out["err"] = vectors(n, [&](py::ssize_t i) { return r.err[i]; });
  out["err_filter"] = vectors(n, [&](py::ssize_t i) { return r.err_filter[i]; });
  out["nis"] = rows(r.nis.data(), n, {});
  out["nees"] = rows(r.nees.data(), n, {});
  py::array_t<std::int8_t> st(n);  // codes of tse3gnc._core.sim.Status
  for (py::ssize_t i = 0; i < n; ++i) st.mutable_data()[i] = static_cast<std::int8_t>(r.status[i]);
  out["filter_status"] = st;
  out["u"] = vectors(n, [&](py::ssize_t i) { return r.u[i]; });
  out["surface_level"] = rows(r.level.data(), n, {});
  out["track_dist"] = rows(r.track_dist.data(), n, {});
  out["wall_s"] = loop.wall_seconds();
  out["termination"] = loop.termination();
  out["collided"] = loop.collided();
  out["stale_rejected"] = loop.stale_rejected();
  out["gate_recoveries"] = loop.gate_recoveries();
  return out;
}

Array reference_orbit(const Config& c) {
  const auto* o = std::get_if<guidance::Orbit<double>>(&c.guidance);
  if (!o) throw py::value_error("reference_orbit: this run's guidance is not an orbit");
  const int n = 721;
  Array out({static_cast<py::ssize_t>(n), py::ssize_t(3)});
  for (int k = 0; k < n; ++k) {
    const auto p = o->point_at_eccentric(2.0 * M_PI * k / (n - 1));
    for (int a = 0; a < 3; ++a) out.mutable_data()[3 * k + a] = p.r(a);
  }
  return out;
}

void bind_enums(py::module_ m) {
  py::enum_<Status>(m, "Status", "Outcome of a filter or integrator step (tse3gnc::Status, conventions.hpp).")
      .value("ok", Status::ok)
      .value("repaired", Status::repaired)
      .value("rejected", Status::rejected)
      .value("non_finite_input", Status::non_finite_input)
      .value("gated", Status::gated)
      .value("inside_body", Status::inside_body)
      .value("not_converged", Status::not_converged)
      .value("invalid_argument", Status::invalid_argument);
  py::enum_<sim::Nav>(m, "Nav", "What guidance and control see: the filter's estimate or the truth.")
      .value("estimate", sim::Nav::estimate)
      .value("truth", sim::Nav::truth);
  py::enum_<sim::FilterType>(m, "FilterType", "The navigation filter of the loop.")
      .value("ukf", sim::FilterType::ukf)
      .value("ekf", sim::FilterType::ekf)
      .value("iekf", sim::FilterType::iekf);
  py::enum_<filter::Measurement>(m, "Measurement", "The sensor model (filter/measurement.hpp).")
      .value("pose", filter::Measurement::pose)
      .value("se3_log", filter::Measurement::se3_log);
  py::enum_<sim::Termination>(m, "Termination", "Why a run ended.")
      .value("running", sim::Termination::running)
      .value("completed", sim::Termination::completed)
      .value("truth_failed", sim::Termination::truth_failed)
      .value("collision", sim::Termination::collision)
      .value("bad_config", sim::Termination::bad_config);
}

void bind_config(py::module_ m) {
  using F = sim::SensorFaults;
  py::class_<F>(m, "SensorFaults", "Sensor faults at the filter rate; start times < 0 disable a window.")
      .def(py::init<>())
      .def_readwrite("dropout_probability", &F::dropout_probability)
      .def_readwrite("outlier_probability", &F::outlier_probability)
      .def_readwrite("outlier_sigma", &F::outlier_sigma)
      .def_readwrite("stuck_start", &F::stuck_start)
      .def_readwrite("stuck_duration", &F::stuck_duration)
      .def_readwrite("burst_start", &F::burst_start)
      .def_readwrite("burst_duration", &F::burst_duration)
      .def_readwrite("burst_factor", &F::burst_factor);

  // One line per field (sim/config.hpp documents each); SI units throughout.
  py::class_<Config>(m, "ClosedLoopConfig", "The closed-loop configuration (sim/config.hpp), in SI units.")
      .def(py::init<>())
      .def_readwrite("body", &Config::body)
      .def_property(
          "field", [](const Config& c) { return to_py(c.field.variant()); },
          [](Config& c, py::handle f) { c.field = field_arg(f, "field"); })
      .def_readwrite("spin_rate", &Config::spin_rate)
      .def_readwrite("truth_body", &Config::truth_body)
      .def(
          "set_body",
          [](Config& c, double mass, py::handle inertia, bool truth_only) {
            RigidBody<double> b;
            b.mass = mass;
            b.J = inertia_arg(inertia);
            c.truth_body = b;
            if (!truth_only) c.body = b;
          },
          py::arg("mass"), py::arg("inertia"), py::arg("truth_only") = false,
          "Set body and truth_body (truth_only: truth_body) from a mass and a (3, 3) inertia or (3,) "
          "principal "
          "moments, unchecked: first_invalid() and ClosedLoop check them (dynamics::check_body).")
      .def_property(
          "truth_field", [](const Config& c) { return to_py(c.truth_field.variant()); },
          [](Config& c, py::handle f) { c.truth_field = field_arg(f, "truth_field"); })
      .def_readwrite("x0", &Config::x0)
      .def_readwrite("duration", &Config::duration)
      .def_readwrite("truth_dt", &Config::truth_dt)
      .def_readwrite("filter_dt", &Config::filter_dt)
      .def_readwrite("nav", &Config::nav)
      .def_readwrite("filter", &Config::filter)
      .def_readwrite("P0_sigma", &Config::P0_sigma)
      .def_readwrite("Q_sigma", &Config::Q_sigma)
      .def_readwrite("R_sigma", &Config::R_sigma)
      .def_readwrite("bias", &Config::bias)
      .def_readwrite("truth_process_noise", &Config::truth_process_noise)
      .def_readwrite("measurement", &Config::measurement)
      .def_readwrite("method", &Config::method)
      .def_readwrite("substeps", &Config::substeps)
      .def_property(
          "alpha", [](const Config& c) { return c.ukf.alpha_state; },
          [](Config& c, double a) { c.ukf.alpha_state = c.ukf.alpha_noise = c.ukf.alpha_measurement = a; },
          "The UKF's sigma-point spread (state, noise and measurement alike; config.ukf.alpha in errors).")
      .def_readwrite("gate_probability", &Config::gate_probability)
      .def_readwrite("reject_stale", &Config::reject_stale)
      .def_readwrite("gate_recovery_after", &Config::gate_recovery_after)
      .def_readwrite("faults", &Config::faults)
      .def_property(
          "guidance", [](const Config& c) { return to_py(c.guidance); },
          [](Config& c, py::handle g) {
            if (!from_py(g, c.guidance))
              throw py::type_error("config.guidance: expected a tse3gnc._core.control.Hover or Orbit");
          })
      .def_readwrite("gains", &Config::gains)
      .def_readwrite("control", &Config::control)
      .def_property(
          "srp", [](const Config& c) { return to_py(c.srp); },
          [](Config& c, py::handle s) {
            if (!from_py(s, c.srp))
              throw py::type_error("config.srp: expected None, an SrpCannonball or SrpPlates");
          })
      .def_readwrite("sun_direction_N", &Config::sun_direction_N)
      .def_readwrite("sun_distance", &Config::sun_distance)
      .def_readwrite("surface_semi_axes", &Config::surface_semi_axes)
      .def_readwrite("stop_on_collision", &Config::stop_on_collision)
      .def_readwrite("seed", &Config::seed)
      .def(
          "first_invalid",
          [](const Config& c) -> py::object {
            const sim::Invalid e = sim::first_invalid(c);
            if (!e) return py::none();
            return py::make_tuple(e.field, e.index, e.expected);
          },
          "The first out-of-range field as (field, index, expected), index -1 for a scalar; None if valid.")
      .def("__copy__", [](const Config& c) { return Config(c); })
      .def(
          "__deepcopy__", [](const Config& c, py::dict) { return Config(c); }, py::arg("memo"));

  m.def(
      "truth_steps_per_filter_step",
      [](double filter_dt, double truth_dt) { return sim::truth_steps_per_filter_step(filter_dt, truth_dt); },
      py::arg("filter_dt"), py::arg("truth_dt"),
      "round(filter_dt / truth_dt) if that is a whole number >= 1 within 1e-9 (relative), else 0.");
}

}  // namespace

void bind_sim(py::module_ m) {
  bind_enums(m);
  bind_config(m);
  py::class_<AnyLoop>(m, "ClosedLoop", R"doc(
The closed loop of docs/design.md section 8, run in C++: truth (LGVI, extended-body gravity wrench, spinning body),
sensors, the navigation filter config.filter (UKF, EKF or invariant EKF on the same model), guidance and the
tracking controller at the filter rate.

ClosedLoop(config: ClosedLoopConfig) raises ValueError naming the first out-of-range field. advance(n) runs
up to n filter steps without the GIL and returns how many ran; results() returns the recorded arrays: err is
every filter's error in the common TSE(3) frame [log(g_hat^-1 g); V - V_hat]; err_filter, sigma and nees are
in the filter's own error coordinates (the same as err for the UKF and the EKF).
)doc")
      .def(py::init<const Config&>(), py::arg("config"))
      .def_property_readonly(
          "steps_total",
          [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.steps_total(); }); })
      .def_property_readonly(
          "steps_done",
          [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.steps_done(); }); })
      .def_property_readonly("done",
                             [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.done(); }); })
      .def_property_readonly(
          "collided", [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.collided(); }); })
      .def_property_readonly(
          "termination",
          [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.termination(); }); })
      .def_property_readonly(
          "wall_s", [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.wall_seconds(); }); })
      .def_property_readonly(
          "config", [](const AnyLoop& l) { return l.visit([](const auto& x) { return x.config(); }); })
      .def(
          "advance",
          [](AnyLoop& l, int n) {
            if (n < 0) throw py::value_error("argument 'n' must be >= 0");
            py::gil_scoped_release nogil;
            return l.advance(n);
          },
          py::arg("n"))
      .def("results", [](const AnyLoop& l) { return l.visit([](const auto& x) { return results(x); }); })
      .def("reference_orbit", [](const AnyLoop& l) {
        return l.visit([](const auto& x) { return reference_orbit(x.config()); });
      });
}

}  // namespace tse3gnc
