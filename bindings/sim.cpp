// Bindings of the closed loop: tse3gnc._core.sim.ClosedLoop(config: dict).
//
// The configuration is the flat SI dictionary built by tse3gnc.run.sim_config (keys documented there and
// in the README). Each key is validated here too, with errors naming the key.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/gravity/polyhedron.hpp"
#include "tse3gnc/dynamics/gravity/sh_file.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/sim/closed_loop.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py_detail::Array;
using Field = gravity::Model<double>;
using Loop = sim::ClosedLoop<Field>;                    // UKF navigation (the paper's)
using LoopEkf = sim::ClosedLoop<Field, filter::Ekf>;    // Lie-group EKF baseline
using LoopIekf = sim::ClosedLoop<Field, filter::Iekf>;  // invariant EKF baseline
using Config = sim::ClosedLoopConfig<Field>;

std::string key_name(const char* k) {
  return std::string("config['") + k + "']";
}

py::handle need(const py::dict& d, const char* k) {
  if (!d.contains(k)) throw py::value_error(key_name(k) + ": missing");
  return d[k];
}

double get_float(const py::dict& d, const char* k) {
  try {
    const double x = need(d, k).cast<double>();
    if (std::isnan(x)) throw py::value_error(key_name(k) + ": must not be NaN");
    return x;
  } catch (py::cast_error&) {
    throw py::value_error(key_name(k) + ": expected a number");
  }
}

double get_float_or(const py::dict& d, const char* k, double def) {
  return d.contains(k) ? get_float(d, k) : def;
}

double get_positive(const py::dict& d, const char* k) {
  const double x = get_float(d, k);
  if (!(x > 0) || !std::isfinite(x)) throw py::value_error(key_name(k) + ": expected a finite number > 0");
  return x;
}

bool get_bool_or(const py::dict& d, const char* k, bool def) {
  if (!d.contains(k)) return def;
  try {
    return d[k].cast<bool>();
  } catch (py::cast_error&) {
    throw py::value_error(key_name(k) + ": expected true or false");
  }
}

std::string get_str(const py::dict& d, const char* k, const std::string& def = "") {
  if (!d.contains(k)) {
    if (def.empty()) throw py::value_error(key_name(k) + ": missing");
    return def;
  }
  try {
    return d[k].cast<std::string>();
  } catch (py::cast_error&) {
    throw py::value_error(key_name(k) + ": expected a string");
  }
}

template <int N>
Eigen::Matrix<double, N, 1> get_vec(const py::dict& d, const char* k) {
  const std::string name = key_name(k);
  return py_detail::fixed<N, 1>(need(d, k), name.c_str());
}

Mat3<double> get_mat3(const py::dict& d, const char* k) {
  const std::string name = key_name(k);
  return py_detail::mat3(need(d, k), name.c_str());
}

Mat3<double> get_rotation(const py::dict& d, const char* k) {
  const std::string name = key_name(k);
  return py_detail::rotation(need(d, k), name.c_str());
}

RigidBody<double> make_body(double mass, const Mat3<double>& J, const char* what) {
  if (!(mass > 0) || !std::isfinite(mass))
    throw py::value_error(std::string(what) + " mass: expected a finite number > 0");
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-9 * J.cwiseAbs().maxCoeff())
    throw py::value_error(std::string(what) + " inertia: expected a symmetric matrix");
  Eigen::SelfAdjointEigenSolver<Mat3<double>> es(J);
  const Vec3<double> ev = es.eigenvalues();
  if (!(ev(0) > 0))
    throw py::value_error(std::string(what) + " inertia: expected a positive-definite matrix");
  if (ev(0) + ev(1) < ev(2) * (1 - 1e-12))
    throw py::value_error(std::string(what) + " inertia: principal moments violate J1 + J2 >= J3");
  RigidBody<double> b;
  b.mass = mass;
  b.J = J;
  return b;
}

Field make_field(const py::dict& g, double mu_override, double c20_scale, double c22_scale) {
  const std::string model = get_str(g, "model");
  const double mu = std::isfinite(mu_override) ? mu_override : get_positive(g, "mu");
  if (model == "point_mass") return gravity::PointMass<double>(mu);
  if (model == "degree2")
    return gravity::Degree2<double>(mu, c20_scale * get_float(g, "c20"), c22_scale * get_float(g, "c22"),
                                    get_positive(g, "r_ref"));
  if (model == "exact_ellipsoid")
    return gravity::ExactEllipsoid<double>(mu, get_positive(g, "a"), get_positive(g, "b"),
                                           get_positive(g, "c"));
  // File-based fields (issue 9): construction-time I/O; a bad file is a ValueError naming it.
  if (model == "polyhedron" || model == "spherical_harmonics") {
    const std::string path = get_str(g, "file");
    try {
      if (model == "polyhedron") return gravity::load_polyhedron<double>(path, mu);
      return gravity::load_spherical_harmonics<double>(path);  // mu and r_ref from the file
    } catch (const std::exception& e) {
      throw py::value_error(std::string("config['gravity']['file']: ") + e.what());
    }
  }
  throw py::value_error(
      "config['gravity']['model']: expected 'point_mass', 'degree2', 'exact_ellipsoid', "
      "'spherical_harmonics' or "
      "'polyhedron', got '" +
      model + "'");
}

Config make_config(const py::dict& d) {
  Config c;
  c.seed = static_cast<std::uint64_t>(need(d, "seed").cast<long long>());
  c.duration = get_positive(d, "duration");
  c.truth_dt = get_positive(d, "truth_dt");
  c.filter_dt = get_positive(d, "filter_dt");
  const double ratio = c.filter_dt / c.truth_dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio || std::round(ratio) < 1)
    throw py::value_error("config['filter_dt']: expected a whole multiple of config['truth_dt']");
  c.body = make_body(get_positive(d, "mass"), get_mat3(d, "inertia"), "config['mass'/'inertia']:");
  c.spin_rate = get_float(d, "spin_rate");
  if (!py::isinstance<py::dict>(need(d, "gravity")))
    throw py::value_error("config['gravity']: expected a dict");
  const py::dict g = d["gravity"].cast<py::dict>();
  c.field = make_field(g, std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0);
  c.truth_body = c.body;
  c.truth_field = c.field;
  if (d.contains("truth") && !d["truth"].is_none()) {
    const py::dict t = d["truth"].cast<py::dict>();
    const double m = t.contains("mass") ? get_positive(t, "mass") : c.body.mass;
    const Mat3<double> J = t.contains("inertia") ? get_mat3(t, "inertia") : c.body.J;
    c.truth_body = make_body(m, J, "config['truth']:");
    const double mu = t.contains("mu") ? get_positive(t, "mu") : std::numeric_limits<double>::quiet_NaN();
    const double s20 = t.contains("c20") ? get_float(t, "c20") / get_float(g, "c20") : 1.0;
    const double s22 = t.contains("c22") ? get_float(t, "c22") / get_float(g, "c22") : 1.0;
    c.truth_field = make_field(g, mu, s20, s22);
  }
  if (g.contains("a") && g.contains("b") && g.contains("c"))
    c.surface_semi_axes = Vec3<double>(get_positive(g, "a"), get_positive(g, "b"), get_positive(g, "c"));
  c.stop_on_collision = get_bool_or(d, "stop_on_collision", true);
  c.x0.R = get_rotation(d, "R0");
  c.x0.r = get_vec<3>(d, "r0");
  c.x0.omega = get_vec<3>(d, "omega0");
  c.x0.v = get_vec<3>(d, "v0");
  const std::string nav = get_str(d, "nav", "ukf");
  if (nav != "ukf" && nav != "truth") throw py::value_error("config['nav']: expected 'ukf' or 'truth'");
  c.nav = nav == "ukf" ? sim::Nav::ukf : sim::Nav::truth;
  c.P0_sigma = get_vec<12>(d, "P0_sigma");
  c.Q_sigma = get_vec<12>(d, "Q_sigma");
  c.R_sigma = get_vec<12>(d, "R_sigma");
  for (const char* k : {"P0_sigma", "R_sigma"})
    if (!(get_vec<12>(d, k).minCoeff() > 0)) throw py::value_error(key_name(k) + ": expected 12 numbers > 0");
  if (!(c.Q_sigma.minCoeff() >= 0)) throw py::value_error(key_name("Q_sigma") + ": expected 12 numbers >= 0");
  if (d.contains("bias")) c.bias = get_vec<12>(d, "bias");
  c.truth_process_noise = get_bool_or(d, "truth_process_noise", false);
  const std::string meas = get_str(d, "measurement", "pose");
  if (meas != "pose" && meas != "se3_log")
    throw py::value_error("config['measurement']: expected 'pose' or 'se3_log'");
  c.measurement = meas == "pose" ? filter::Measurement::pose : filter::Measurement::se3_log;
  const std::string method = get_str(d, "method", "rkmk4");
  if (method != "rkmk4" && method != "lgvi")
    throw py::value_error("config['method']: expected 'rkmk4' or 'lgvi'");
  c.method = method == "rkmk4" ? dynamics::Method::rkmk4 : dynamics::Method::lgvi;
  c.substeps = d.contains("substeps") ? d["substeps"].cast<int>() : 1;
  if (c.substeps < 1) throw py::value_error("config['substeps']: expected an integer >= 1");
  const double alpha = get_float_or(d, "alpha", 1e-3);
  if (!(alpha > 0)) throw py::value_error("config['alpha']: expected a number > 0");
  c.ukf.alpha_state = c.ukf.alpha_noise = c.ukf.alpha_measurement = alpha;
  c.gate_probability = get_float_or(d, "gate_probability", 0.0);
  c.reject_stale = get_bool_or(d, "reject_stale", true);
  c.gate_recovery_after = d.contains("gate_recovery_after") ? d["gate_recovery_after"].cast<int>() : 300;
  if (c.gate_recovery_after < 0)
    throw py::value_error("config['gate_recovery_after']: expected an integer >= 0");
  if (!(c.gate_probability >= 0 && c.gate_probability < 1))
    throw py::value_error("config['gate_probability']: expected 0 (off) or a number in (0, 1)");
  auto& f = c.faults;
  f.dropout_probability = get_float_or(d, "dropout_probability", 0.0);
  f.outlier_probability = get_float_or(d, "outlier_probability", 0.0);
  f.outlier_sigma = get_float_or(d, "outlier_sigma", 20.0);
  f.stuck_start = get_float_or(d, "stuck_start", -1.0);
  f.stuck_duration = get_float_or(d, "stuck_duration", 0.0);
  f.burst_start = get_float_or(d, "burst_start", -1.0);
  f.burst_duration = get_float_or(d, "burst_duration", 0.0);
  f.burst_factor = get_float_or(d, "burst_factor", 10.0);
  for (double p : {f.dropout_probability, f.outlier_probability})
    if (!(p >= 0 && p < 1))
      throw py::value_error("config['dropout_probability'/'outlier_probability']: expected [0, 1)");

  const Mat3<double> Rref = get_rotation(d, "R_ref");
  const std::string mode = get_str(d, "guidance_mode", "hover");
  if (mode == "hover") {
    guidance::Hover<double> h;
    h.point = get_vec<3>(d, "hover_point");
    const std::string fr = get_str(d, "hover_frame", "body");
    if (fr != "body" && fr != "inertial")
      throw py::value_error("config['hover_frame']: expected 'body' or 'inertial'");
    h.frame = fr == "body" ? guidance::PointFrame::body : guidance::PointFrame::inertial;
    h.spin_rate = c.spin_rate;
    h.attitude = Rref;
    c.guidance = h;
  } else if (mode == "orbit") {
    const auto el = get_vec<6>(d, "orbit");
    guidance::KeplerElements<double> k;
    k.a = el(0);
    k.e = el(1);
    k.i = el(2);
    k.raan = el(3);
    k.argp = el(4);
    k.m0 = el(5);
    const int n = d.contains("orbit_samples") ? d["orbit_samples"].cast<int>() : 3600;
    const std::string sel = get_str(d, "orbit_selection", "sampled");
    if (sel != "sampled" && sel != "continuous")
      throw py::value_error("config['orbit_selection']: expected 'sampled' or 'continuous'");
    guidance::Orbit<double> o(
        c.field.mu(), k, n, sel == "sampled" ? guidance::OrbitMode::sampled : guidance::OrbitMode::continuous,
        Rref);
    if (!o.valid()) throw py::value_error("config['orbit']: expected a > 0 and 0 <= e < 1");
    c.guidance = std::move(o);
  } else {
    throw py::value_error("config['guidance_mode']: expected 'hover' or 'orbit'");
  }

  const auto gains = get_vec<5>(d, "gains");
  const auto a = get_vec<3>(d, "morse_a");
  c.gains.k11 = gains(0);
  c.gains.k12 = gains(1);
  c.gains.k21 = gains(2);
  c.gains.k22 = gains(3);
  c.gains.kappa = gains(4);
  c.gains.a1 = a(0);
  c.gains.a2 = a(1);
  c.gains.a3 = a(2);
  if (!c.gains.valid())
    throw py::value_error(
        "config['gains'/'morse_a']: expected k11, k12, k21, k22, kappa > 0 and a1 > a2 > a3 >= 1");
  const std::string cf = get_str(d, "control_frame", "inertial");
  if (cf == "inertial")
    c.control.frame = control::TranslationFrame::inertial;
  else if (cf == "literal")
    c.control.frame = control::TranslationFrame::literal;
  else if (cf == "body")
    c.control.frame = control::TranslationFrame::body;
  else
    throw py::value_error("config['control_frame']: expected 'inertial', 'literal' or 'body'");
  c.control.gravity_compensation = get_bool_or(d, "gravity_compensation", false);
  c.control.feedforward = get_bool_or(d, "feedforward", false);
  c.control.max_force = get_float_or(d, "max_force", std::numeric_limits<double>::infinity());
  c.control.max_torque = get_float_or(d, "max_torque", std::numeric_limits<double>::infinity());
  if (!(c.control.max_force > 0) || !(c.control.max_torque > 0))
    throw py::value_error("config['max_force'/'max_torque']: expected numbers > 0 (inf: no limit)");
  const std::string sat = get_str(d, "saturation", "norm");
  if (sat != "norm" && sat != "per_axis")
    throw py::value_error("config['saturation']: expected 'norm' or 'per_axis'");
  c.control.saturation = sat == "norm" ? control::Saturation::by_norm : control::Saturation::per_axis;
  const std::string srp_model = get_str(d, "srp_model", "none");
  try {
    if (srp_model == "cannonball") {
      c.srp = srp::Cannonball<double>(get_positive(d, "srp_area"), get_float(d, "srp_cr"));
    } else if (srp_model == "box") {
      const auto L = get_vec<3>(d, "srp_size");
      c.srp = srp::box_plates<double>(L(0), L(1), L(2), get_float(d, "srp_specular"),
                                      get_float(d, "srp_diffuse"));
    } else if (srp_model != "none") {
      throw py::value_error("config['srp_model']: expected 'none', 'cannonball' or 'box'");
    }
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("config['srp_*']: ") + e.what());
  }
  if (srp_model != "none") {
    c.sun_direction_N = get_vec<3>(d, "sun_direction");
    if (!(c.sun_direction_N.norm() > 0))
      throw py::value_error("config['sun_direction']: expected a non-zero vector");
    c.sun_distance = get_positive(d, "sun_distance");
  }
  return c;
}

Array rows(const std::vector<double>& v, int n, std::vector<py::ssize_t> trailing) {
  std::vector<py::ssize_t> shape{n};
  shape.insert(shape.end(), trailing.begin(), trailing.end());
  Array out(shape);
  py::ssize_t w = 1;
  for (auto t : trailing) w *= t;
  std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n * w), out.mutable_data());
  return out;
}

template <class L>
py::dict results(const L& loop) {
  const auto& r = loop.record();
  const int n = loop.samples();
  py::dict out;
  out["t"] = rows(r.t, n, {});
  // States: R (9), r, omega, v.
  for (const auto& [name, src] : {std::pair<const char*, const std::vector<double>*>{"true", &r.true_state},
                                  std::pair<const char*, const std::vector<double>*>{"est", &r.est_state}}) {
    Array R({static_cast<py::ssize_t>(n), py::ssize_t(3), py::ssize_t(3)});
    Array th({static_cast<py::ssize_t>(n), py::ssize_t(3)});
    Array pos({static_cast<py::ssize_t>(n), py::ssize_t(3)});
    Array om({static_cast<py::ssize_t>(n), py::ssize_t(3)});
    Array vel({static_cast<py::ssize_t>(n), py::ssize_t(3)});
    for (int i = 0; i < n; ++i) {
      const double* p = &(*src)[static_cast<size_t>(i) * L::kStateWidth];
      Mat3<double> M;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          M(a, b) = p[3 * a + b];
          R.mutable_data()[9 * i + 3 * a + b] = p[3 * a + b];
        }
      const Vec3<double> t = so3::log<double>(M);
      for (int a = 0; a < 3; ++a) {
        th.mutable_data()[3 * i + a] = t(a);
        pos.mutable_data()[3 * i + a] = p[9 + a];
        om.mutable_data()[3 * i + a] = p[12 + a];
        vel.mutable_data()[3 * i + a] = p[15 + a];
      }
    }
    const std::string s(name);
    out[(s + "_R").c_str()] = R;
    out[(s + "_theta").c_str()] = th;
    out[(s + "_r").c_str()] = pos;
    out[(s + "_omega").c_str()] = om;
    out[(s + "_v").c_str()] = vel;
  }
  Array refR({static_cast<py::ssize_t>(n), py::ssize_t(3), py::ssize_t(3)});
  Array refth({static_cast<py::ssize_t>(n), py::ssize_t(3)});
  Array refr({static_cast<py::ssize_t>(n), py::ssize_t(3)});
  Array refv({static_cast<py::ssize_t>(n), py::ssize_t(3)});
  for (int i = 0; i < n; ++i) {
    const double* p = &r.ref[static_cast<size_t>(i) * L::kRefWidth];
    Mat3<double> M;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        M(a, b) = p[3 * a + b];
        refR.mutable_data()[9 * i + 3 * a + b] = p[3 * a + b];
      }
    const Vec3<double> t = so3::log<double>(M);
    for (int a = 0; a < 3; ++a) {
      refth.mutable_data()[3 * i + a] = t(a);
      refr.mutable_data()[3 * i + a] = p[9 + a];
      refv.mutable_data()[3 * i + a] = p[12 + a];
    }
  }
  out["ref_R"] = refR;
  out["ref_theta"] = refth;
  out["ref_r"] = refr;
  out["ref_v"] = refv;
  out["meas"] = rows(r.meas, n, {12});
  Array ok = rows(r.meas_ok, n, {});
  out["meas_ok"] = ok.attr("astype")("bool");
  out["sigma"] = rows(r.sigma, n, {12});
  out["err"] = rows(r.err, n, {12});
  out["nis"] = rows(r.nis, n, {});
  out["nees"] = rows(r.nees, n, {});
  out["filter_status"] = rows(r.status, n, {}).attr("astype")("int8");
  out["u"] = rows(r.u, n, {6});
  out["surface_level"] = rows(r.level, n, {});
  out["track_dist"] = rows(r.track_dist, n, {});
  out["wall_s"] = loop.wall_seconds();
  out["termination"] = std::string(sim::to_string(loop.termination()));
  out["collided"] = loop.collided();
  out["stale_rejected"] = loop.stale_rejected();
  out["gate_recoveries"] = loop.gate_recoveries();
  return out;
}

template <class L>
void bind_loop(py::module_ m, const char* name, const char* doc) {
  py::class_<L>(m, name, doc)
      .def(py::init([](const py::dict& d) { return std::make_unique<L>(make_config(d)); }), py::arg("config"))
      .def_property_readonly("steps_total", &L::steps_total)
      .def_property_readonly("steps_done", &L::steps_done)
      .def_property_readonly("done", &L::done)
      .def_property_readonly("collided", &L::collided)
      .def_property_readonly("termination",
                             [](const L& l) { return std::string(sim::to_string(l.termination())); })
      .def_property_readonly("wall_s", &L::wall_seconds)
      .def(
          "advance",
          [](L& l, int n) {
            if (n < 0) throw py::value_error("argument 'n' must be >= 0");
            py::gil_scoped_release nogil;
            return l.advance(n);
          },
          py::arg("n"))
      .def("results", &results<L>)
      .def("reference_orbit", [](const L& l) {
        const auto* o = std::get_if<guidance::Orbit<double>>(&l.config().guidance);
        if (!o) throw py::value_error("reference_orbit: this run's guidance is not an orbit");
        const int n = 721;
        Array out({static_cast<py::ssize_t>(n), py::ssize_t(3)});
        for (int k = 0; k < n; ++k) {
          const auto p = o->point_at_eccentric(2.0 * M_PI * k / (n - 1));
          for (int a = 0; a < 3; ++a) out.mutable_data()[3 * k + a] = p.r(a);
        }
        return out;
      });
}

}  // namespace

void bind_sim(py::module_ m) {
  bind_loop<Loop>(m, "ClosedLoop", R"doc(
The closed loop of docs/design.md section 8, run in C++: truth (LGVI, extended-body gravity wrench, spinning body),
sensors, the UKF on TSE(3), guidance and the tracking controller at the filter rate.

ClosedLoop(config: dict) takes the flat SI dictionary of tse3gnc.run.sim_config. advance(n) runs up to n
filter steps without the GIL and returns how many ran; results() returns the recorded arrays.
)doc");
  bind_loop<LoopEkf>(m, "ClosedLoopEkf", R"doc(
The same closed loop with the Lie-group EKF (filter/ekf.hpp, analytic Jacobians) in place of the UKF: the
baseline of issue 9. Same configuration, methods and results as ClosedLoop.
)doc");
  bind_loop<LoopIekf>(m, "ClosedLoopIekf", R"doc(
The same closed loop with the invariant EKF (filter/iekf.hpp: left-invariant SE_2(3) error, invariant pose
residual) in place of the UKF. Same configuration, methods and results as ClosedLoop; the recorded err,
sigma and NEES are in the filter's error coordinates [Theta, rho, d_omega, nu], nu = J^-1 (R_hat^T R v - v_hat).
)doc");
}

}  // namespace tse3gnc
