// Bindings of the closed loop on optical navigation (sim/optical_closed_loop.hpp): tse3gnc._core.sim.
// OpticalConfig (sim::OpticalConfig with the shape and landmark maps it points to kept alive as Python
// objects) and OpticalClosedLoop(config, optical), which runs the whole loop in C++ with the filter
// config.filter (UKF, EKF or invariant EKF on the gyro-bias model, N = 15).
//
// One check: the loop raises ValueError naming the first invalid field, from sim::first_invalid of the
// closed-loop configuration ("config.<field>: expected ..."), then sim::first_invalid of the optical one
// ("optical.<field>: ...") and the sensors' and the maps' own validate() ("camera.fx ...", "landmarks[3].id
// ..."); OpticalConfig.first_invalid() returns the same as (field, message) for the scenario loader, which
// names the TOML key (python/tse3gnc/optical.py).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "bindings.hpp"
#include "common.hpp"
#include "record.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/sim/optical_closed_loop.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py_detail::Array;
using py_detail::put_attitude;
using py_detail::rows;
using py_detail::vectors;
using Field = gravity::Model<double>;
using Config = sim::ClosedLoopConfig<Field>;
using Shape = geometry::Shape<double>;
using Map = sensors::LandmarkMap<double>;
constexpr int kMax = 40;  // landmarks per image in an update (the loop's fixed maximum)
template <template <class> class F>
using Loop = sim::OpticalClosedLoop<Field, F, kMax>;

/// sim::OpticalConfig with the objects its suite points to (Python objects: they outlive every loop).
struct Optical {
  sim::OpticalConfig c;
  py::object shape = py::none(), landmarks = py::none(), truth_landmarks = py::none();

  /// The configuration with its pointers set (truth_landmarks None: the truth uses the filter's map).
  sim::OpticalConfig resolved(double spin_rate) const {
    sim::OpticalConfig o = c;
    o.suite.shape = shape.is_none() ? nullptr : &shape.cast<const Shape&>();
    o.suite.map = landmarks.is_none() ? nullptr : &landmarks.cast<const Map&>();
    o.suite.truth_map = truth_landmarks.is_none() ? o.suite.map : &truth_landmarks.cast<const Map&>();
    o.suite.spin_rate = spin_rate;
    return o;
  }

  /// (field, message) of the first invalid part, or an empty field: the C++ checks, in this order.
  std::pair<std::string, std::string> first_invalid(double spin_rate) const {
    const sim::OpticalConfig o = resolved(spin_rate);
    if (const char* e = sim::first_invalid(o)) {
      const std::string s(e);
      return {s.substr(0, s.find(':')), s};
    }
    const std::pair<const char*, std::function<void()>> checks[] = {
        {"camera", [&] { o.suite.camera.validate(); }},
        {"altimeter", [&] { o.suite.altimeter.validate(); }},
        {"star_tracker", [&] { o.suite.tracker.validate(); }},
        {"gyro", [&] { o.suite.gyro.validate(); }},
        {"landmarks", [&] { o.suite.map->validate(); }},
        {"truth_landmarks", [&] { o.suite.truth_map->validate(); }},
    };
    for (const auto& [name, check] : checks) {
      try {
        check();
      } catch (const std::invalid_argument& ex) {
        const std::string m = ex.what();
        // the sensors name their own field ("camera.fx ..."); a map names "landmarks[k].<what>"
        const std::string field = m.substr(0, m.find_first_of(" :"));
        return {std::string(name) == "truth_landmarks" ? "truth_" + field : field, m};
      }
    }
    return {};
  }
};

/// The loop with the filter of config.filter, behind one Python class; it keeps its Optical (the shape and
/// maps it points to) alive.
class AnyOpticalLoop {
 public:
  AnyOpticalLoop(const Config& cfg, const Optical& opt) : opt_(opt) {
    if (const sim::Invalid e = sim::first_invalid(cfg)) {
      std::string s = std::string("config.") + e.field;
      if (e.index >= 0) s += "[" + std::to_string(e.index) + "]";
      throw py::value_error(s + ": expected " + e.expected);
    }
    const auto bad = opt.first_invalid(cfg.spin_rate);
    if (!bad.first.empty()) throw py::value_error("optical: " + bad.second);
    const sim::OpticalConfig o = opt.resolved(cfg.spin_rate);
    switch (cfg.filter) {
      case sim::FilterType::ukf:
        v_ = std::make_unique<Loop<filter::Ukf>>(cfg, o);
        break;
      case sim::FilterType::ekf:
        v_ = std::make_unique<Loop<filter::Ekf>>(cfg, o);
        break;
      case sim::FilterType::iekf:
        v_ = std::make_unique<Loop<filter::Iekf>>(cfg, o);
        break;
    }
    cfg_ = cfg;
  }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const {
    return std::visit([&](const auto& p) -> decltype(auto) { return fn(*p); }, v_);
  }
  int advance(int n) {
    return std::visit([n](auto& p) { return p->advance(n); }, v_);
  }
  const Config& config() const { return cfg_; }

 private:
  Optical opt_;  // holds the Python shape and maps
  Config cfg_;
  std::variant<std::unique_ptr<Loop<filter::Ukf>>, std::unique_ptr<Loop<filter::Ekf>>,
               std::unique_ptr<Loop<filter::Iekf>>>
      v_;
};

Array scalars(const std::vector<double>& v, py::ssize_t n) {
  return rows(v.data(), n, {});
}

/// A sensor's degrees of freedom where it updated (NaN elsewhere).
Array dof_where(const std::vector<double>& nis, py::ssize_t n, double dof) {
  Array out(n);
  for (py::ssize_t i = 0; i < n; ++i)
    out.mutable_data()[i] = std::isfinite(nis[i]) ? dof : std::numeric_limits<double>::quiet_NaN();
  return out;
}

template <class L>
py::dict results(const L& loop, const Config& cfg) {
  const auto& r = loop.record();
  const auto n = static_cast<py::ssize_t>(loop.samples());
  py::dict out;
  out["t"] = scalars(r.t, n);
  using States = std::vector<filter::BiasedState<double>>;
  const std::pair<std::string, const States*> states[2] = {{"true", &r.truth}, {"est", &r.estimate}};
  for (const auto& p : states) {
    const std::string& who = p.first;
    const States& xs = *p.second;
    put_attitude(out, who, n, [&](py::ssize_t i) -> const Mat3<double>& { return xs[i].R; });
    out[(who + "_r").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].r; });
    out[(who + "_omega").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].omega; });
    out[(who + "_v").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].v; });
    out[(who + "_bias").c_str()] = vectors(n, [&](py::ssize_t i) { return xs[i].b; });
  }
  // The reference the loop tracked: the guidance is a pure function of (t, navigation state), recomputed
  // here from the recorded state the controller saw (the estimate, or the truth with nav = truth).
  std::vector<Reference<double>> ref(static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    const State<double>& xn = cfg.nav == sim::Nav::truth ? r.truth[i] : r.estimate[i];
    ref[i] = std::visit([&](const auto& g) { return g.reference(r.t[i], xn); }, cfg.guidance);
  }
  put_attitude(out, "ref", n, [&](py::ssize_t i) -> const Mat3<double>& { return ref[i].R; });
  out["ref_r"] = vectors(n, [&](py::ssize_t i) { return ref[i].r; });
  out["ref_v"] = vectors(n, [&](py::ssize_t i) { return ref[i].v; });
  // err: the common TSE(3) frame of every filter; err_filter, sigma, nees: the filter's own coordinates.
  out["err"] =
      vectors(n, [&](py::ssize_t i) { return filter::tse3_lift<double>(r.estimate[i], r.truth[i]); });
  out["err_filter"] =
      vectors(n, [&](py::ssize_t i) { return filter::Vec12<double>(r.err[i].template head<12>()); });
  out["sigma"] =
      vectors(n, [&](py::ssize_t i) { return filter::Vec12<double>(r.sigma[i].template head<12>()); });
  out["bias_err"] = vectors(n, [&](py::ssize_t i) { return Vec3<double>(r.err[i].template tail<3>()); });
  out["bias_sigma"] = vectors(n, [&](py::ssize_t i) { return Vec3<double>(r.sigma[i].template tail<3>()); });
  out["r_err_N"] = vectors(n, [&](py::ssize_t i) { return r.r_err_N[i]; });
  out["v_err_N"] = vectors(n, [&](py::ssize_t i) { return r.v_err_N[i]; });
  out["nees"] = scalars(r.nees, n);
  out["nis_gyro"] = scalars(r.nis_gyro, n);
  out["nis_tracker"] = scalars(r.nis_tracker, n);
  out["nis_camera"] = scalars(r.nis_camera, n);
  out["nis_altimeter"] = scalars(r.nis_altimeter, n);
  out["dof_gyro"] = dof_where(r.nis_gyro, n, 3);
  out["dof_tracker"] = dof_where(r.nis_tracker, n, 3);
  out["dof_camera"] = scalars(r.dof_camera, n);
  out["dof_altimeter"] = dof_where(r.nis_altimeter, n, 1);
  out["landmarks_seen"] = scalars(r.landmarks_seen, n);
  out["landmarks_used"] = scalars(r.landmarks_used, n);
  out["altimeter_range"] = scalars(r.altimeter_range, n);
  py::array_t<std::int8_t> st(n);  // codes of tse3gnc._core.sim.Status
  for (py::ssize_t i = 0; i < n; ++i) st.mutable_data()[i] = static_cast<std::int8_t>(r.status[i]);
  out["filter_status"] = st;
  out["u"] = vectors(n, [&](py::ssize_t i) { return r.u[i]; });
  out["track_dist"] = scalars(r.track_dist, n);
  out["wall_s"] = loop.wall_seconds();
  out["termination"] = loop.termination();
  out["collided"] = loop.collided();
  out["max_landmarks_per_image"] = kMax;
  return out;
}

}  // namespace

void bind_optical(py::module_ m) {
  using O = Optical;
  py::class_<O>(m, "OpticalConfig", R"doc(
The optical part of a closed loop (sim/optical_closed_loop.hpp): the shape for visibility and altimetry,
the filter's landmark map and the truth's (with its map error; None: the same map), the camera, laser
altimeter, star tracker and gyro (tse3gnc._core.sensors), each sensor's rate in filter steps (0 = off),
the per-landmark NIS gate and the Sun-set window [sunset_start, sunset_end) in seconds. The body's spin
rate is the closed loop's (ClosedLoopConfig.spin_rate). first_invalid(spin_rate) runs the C++ checks.
)doc")
      .def(py::init<>())
      .def_property(
          "shape", [](const O& o) { return o.shape; },
          [](O& o, py::object s) {
            if (!s.is_none() && !py::isinstance<Shape>(s))
              throw py::type_error("optical.shape: expected a tse3gnc._core.sensors.Shape or None");
            o.shape = std::move(s);
          })
      .def_property(
          "landmarks", [](const O& o) { return o.landmarks; },
          [](O& o, py::object s) {
            if (!s.is_none() && !py::isinstance<Map>(s))
              throw py::type_error("optical.landmarks: expected a tse3gnc._core.sensors.LandmarkMap or None");
            o.landmarks = std::move(s);
          })
      .def_property(
          "truth_landmarks", [](const O& o) { return o.truth_landmarks; },
          [](O& o, py::object s) {
            if (!s.is_none() && !py::isinstance<Map>(s))
              throw py::type_error(
                  "optical.truth_landmarks: expected a tse3gnc._core.sensors.LandmarkMap or None");
            o.truth_landmarks = std::move(s);
          })
      .def_property(
          "camera", [](const O& o) { return o.c.suite.camera; },
          [](O& o, const sensors::Camera<double>& v) { o.c.suite.camera = v; })
      .def_property(
          "altimeter", [](const O& o) { return o.c.suite.altimeter; },
          [](O& o, const sensors::Altimeter<double>& v) { o.c.suite.altimeter = v; })
      .def_property(
          "star_tracker", [](const O& o) { return o.c.suite.tracker; },
          [](O& o, const sensors::StarTracker<double>& v) { o.c.suite.tracker = v; })
      .def_property(
          "gyro", [](const O& o) { return o.c.suite.gyro; },
          [](O& o, const sensors::Gyro<double>& v) { o.c.suite.gyro = v; })
      .def_property(
          "gyro_every", [](const O& o) { return o.c.suite.gyro_every; },
          [](O& o, int v) { o.c.suite.gyro_every = v; })
      .def_property(
          "tracker_every", [](const O& o) { return o.c.suite.tracker_every; },
          [](O& o, int v) { o.c.suite.tracker_every = v; })
      .def_property(
          "altimeter_every", [](const O& o) { return o.c.suite.altimeter_every; },
          [](O& o, int v) { o.c.suite.altimeter_every = v; })
      .def_property(
          "camera_every", [](const O& o) { return o.c.suite.camera_every; },
          [](O& o, int v) { o.c.suite.camera_every = v; })
      .def_property(
          "landmark_gate", [](const O& o) { return o.c.suite.landmark_gate; },
          [](O& o, double v) { o.c.suite.landmark_gate = v; },
          "Per-landmark NIS gate (2 dof; default the 1 - 1e-3 quantile); <= 0: off.")
      .def_property(
          "sunset_start", [](const O& o) { return o.c.sunset_start; },
          [](O& o, double v) { o.c.sunset_start = v; })
      .def_property(
          "sunset_end", [](const O& o) { return o.c.sunset_end; }, [](O& o, double v) { o.c.sunset_end = v; })
      .def_property_readonly_static("max_landmarks_per_image", [](py::object) { return kMax; })
      .def(
          "first_invalid",
          [](const O& o, double spin_rate) -> py::object {
            const auto bad = o.first_invalid(spin_rate);
            if (bad.first.empty()) return py::none();
            return py::make_tuple(bad.first, bad.second);
          },
          py::arg("spin_rate") = 0.0,
          "The first invalid part as (field, message) (field e.g. 'optical.shape', 'camera.fx',\n"
          "'landmarks[3].id'), None if valid.")
      .def("__copy__", [](const O& o) { return O(o); })
      .def(
          "__deepcopy__", [](const O& o, py::dict) { return O(o); }, py::arg("memo"));

  py::class_<AnyOpticalLoop>(m, "OpticalClosedLoop", R"doc(
The closed loop on optical navigation, run in C++: the truth of ClosedLoop (LGVI, the true field, SRP on the
truth), the camera, laser altimeter, star tracker and gyro simulated from it at their own rates, the filter
config.filter on the gyro-bias model (15 states) updated by them in sequence, guidance and the tracking
controller on the estimate (or the truth with nav = truth).

OpticalClosedLoop(config: ClosedLoopConfig, optical: OpticalConfig) raises ValueError naming the first
invalid field. advance(n) runs up to n filter steps without the GIL; results() returns the record: the
states (true_*, est_*, with the gyro bias), the reference, err (common TSE(3) frame), err_filter, sigma and
bias_err, bias_sigma (the filter's coordinates), nees (15 dof), per sensor nis_* and dof_* (NaN: no
update), landmarks_seen (visible in the image; NaN: no image), landmarks_used (in the update, at most
max_landmarks_per_image), altimeter_range (NaN: no return or not due), u, track_dist.
)doc")
      .def(py::init<const Config&, const Optical&>(), py::arg("config"), py::arg("optical"))
      .def_property_readonly(
          "steps_total",
          [](const AnyOpticalLoop& l) { return l.visit([](const auto& x) { return x.steps_total(); }); })
      .def_property_readonly(
          "done", [](const AnyOpticalLoop& l) { return l.visit([](const auto& x) { return x.done(); }); })
      .def_property_readonly("config", &AnyOpticalLoop::config)
      .def(
          "advance",
          [](AnyOpticalLoop& l, int n) {
            if (n < 0) throw py::value_error("argument 'n' must be >= 0");
            py::gil_scoped_release nogil;
            return l.advance(n);
          },
          py::arg("n"))
      .def("results", [](const AnyOpticalLoop& l) {
        return l.visit([&](const auto& x) { return results(x, l.config()); });
      });
}

}  // namespace tse3gnc
