// Bindings of the control area: the tracking controller (Eq. 51-56) and the hover/orbit guidance.
// Arrays in and out; the wrench, the Lyapunov function and the references are batched over leading axes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/guidance/attitude.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/orbit.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using namespace py_detail;
using D = double;
using RowM3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// A batch of fixed-size items: the array, its item count, and a reader for item k (broadcasting an
// unbatched input against the batch).
struct Batch {
  Array a;
  py::ssize_t n = 1;
  bool batched = false;
  int size = 3;
};

Batch batch(py::handle obj, const char* name, std::vector<py::ssize_t> trailing) {
  Batch b;
  b.a = to_array(obj, name);
  b.n = require_trailing(b.a, trailing, name);
  b.batched = b.a.ndim() > static_cast<py::ssize_t>(trailing.size());
  b.size = 1;
  for (auto t : trailing) b.size *= static_cast<int>(t);
  require_finite(b.a, name);
  return b;
}
Vec3<D> v3(const Batch& b, py::ssize_t k) {
  return Eigen::Map<const Vec3<D>>(b.a.data() + (b.batched ? k : 0) * 3);
}
Mat3<D> m3(const Batch& b, py::ssize_t k) {
  return Eigen::Map<const RowM3>(b.a.data() + (b.batched ? k : 0) * 9);
}
Vec6<D> v6(const Batch& b, py::ssize_t k) {
  return Eigen::Map<const Vec6<D>>(b.a.data() + (b.batched ? k : 0) * 6);
}

// Common batch size of several inputs; unbatched ones broadcast. Returns the leading-shape source.
const Batch* common(std::initializer_list<const Batch*> bs, py::ssize_t& n) {
  const Batch* lead = nullptr;
  n = 1;
  for (const Batch* b : bs) {
    if (!b->batched) continue;
    if (lead && b->n != n)
      throw py::value_error("batched arguments must share their leading shape (got " + std::to_string(n) +
                            " and " + std::to_string(b->n) + " items)");
    if (!lead) lead = b, n = b->n;
  }
  return lead;
}

Array out_like(const Batch* lead, py::ssize_t drop, std::vector<py::ssize_t> trailing) {
  if (!lead) return Array(trailing);
  return make_like(lead->a, drop, trailing);
}

void check_rotation(const Mat3<D>& R, const char* name) {
  if (!so3::is_rotation(R))
    throw py::value_error(std::string("argument '") + name +
                          "' must hold rotation matrices (R^T R = I and det R = 1 within 1e-6)");
}

struct StateRefBatch {
  Batch R, r, w, v, Rr, rr, vr, ar, wr, wdr;
  py::ssize_t n = 1;
  const Batch* lead = nullptr;
  int lead_drop = 0;
  StateRefBatch(py::handle R_, py::handle r_, py::handle w_, py::handle v_, py::handle Rr_, py::handle rr_,
                py::handle vr_, py::handle ar_, py::handle wr_, py::handle wdr_)
      : R(batch(R_, "R", {3, 3})),
        r(batch(r_, "r", {3})),
        w(batch(w_, "omega", {3})),
        v(batch(v_, "v", {3})),
        Rr(batch(Rr_, "ref_R", {3, 3})),
        rr(batch(rr_, "ref_r", {3})),
        vr(batch(vr_, "ref_v", {3})),
        ar(batch(ar_, "ref_a", {3})),
        wr(batch(wr_, "ref_omega", {3})),
        wdr(batch(wdr_, "ref_omega_dot", {3})) {
    lead = common({&R, &r, &w, &v, &Rr, &rr, &vr, &ar, &wr, &wdr}, n);
    lead_drop = (lead == &R || lead == &Rr) ? 2 : 1;
  }
  State<D> state(py::ssize_t k) const {
    State<D> x;
    x.R = m3(R, k);
    x.r = v3(r, k);
    x.omega = v3(w, k);
    x.v = v3(v, k);
    check_rotation(x.R, "R");
    return x;
  }
  Reference<D> ref(py::ssize_t k) const {
    Reference<D> f;
    f.R = m3(Rr, k);
    f.r = v3(rr, k);
    f.v = v3(vr, k);
    f.a = v3(ar, k);
    f.omega = v3(wr, k);
    f.omega_dot = v3(wdr, k);
    check_rotation(f.R, "ref_R");
    return f;
  }
};

control::TrackingController<D> make_controller(double mass, py::handle inertia, std::pair<double, double> k1,
                                               std::pair<double, double> k2, double kappa,
                                               std::tuple<double, double, double> a, const std::string& frame,
                                               bool gravity_compensation, bool feedforward,
                                               py::object max_force, py::object max_torque,
                                               const std::string& saturation) {
  RigidBody<D> body;
  body.mass = positive(mass, "mass");
  body.J = spd<3>(inertia, "inertia");
  control::TrackingGains<D> g;
  g.k11 = positive(k1.first, "k1[0] (k11)");
  g.k12 = positive(k1.second, "k1[1] (k12)");
  g.k21 = positive(k2.first, "k2[0] (k21)");
  g.k22 = positive(k2.second, "k2[1] (k22)");
  g.kappa = positive(kappa, "kappa");
  g.a1 = finite(std::get<0>(a), "a[0]");
  g.a2 = finite(std::get<1>(a), "a[1]");
  g.a3 = finite(std::get<2>(a), "a[2]");
  if (!(g.a1 > g.a2 && g.a2 > g.a3 && g.a3 >= 1))
    throw py::value_error("argument 'a' must satisfy a1 > a2 > a3 >= 1 (Eq. 55), got (" +
                          std::to_string(g.a1) + ", " + std::to_string(g.a2) + ", " + std::to_string(g.a3) +
                          ")");
  control::TrackingOptions<D> o;
  if (frame == "inertial")
    o.frame = control::TranslationFrame::inertial;
  else if (frame == "literal")
    o.frame = control::TranslationFrame::literal;
  else if (frame == "body")
    o.frame = control::TranslationFrame::body;
  else
    throw py::value_error("argument 'frame' must be 'inertial', 'literal' or 'body', got '" + frame + "'");
  o.gravity_compensation = gravity_compensation;
  o.feedforward = feedforward;
  if (!max_force.is_none()) o.max_force = positive(max_force.cast<double>(), "max_force");
  if (!max_torque.is_none()) o.max_torque = positive(max_torque.cast<double>(), "max_torque");
  if (saturation == "norm")
    o.saturation = control::Saturation::by_norm;
  else if (saturation == "per_axis")
    o.saturation = control::Saturation::per_axis;
  else
    throw py::value_error("argument 'saturation' must be 'norm' or 'per_axis', got '" + saturation + "'");
  return control::TrackingController<D>(body, g, o);
}

Mat3<D> attitude_arg(py::handle attitude) {
  if (attitude.is_none()) return Mat3<D>::Identity();
  return rotation(attitude, "attitude");
}

py::dict reference_dict(const Batch* lead, int drop, py::ssize_t n,
                        const std::function<Reference<D>(py::ssize_t)>& f) {
  Array R = out_like(lead, drop, {3, 3}), r = out_like(lead, drop, {3}), v = out_like(lead, drop, {3}),
        a = out_like(lead, drop, {3}), w = out_like(lead, drop, {3}), wd = out_like(lead, drop, {3});
  double *pR = R.mutable_data(), *pr = r.mutable_data(), *pv = v.mutable_data(), *pa = a.mutable_data(),
         *pw = w.mutable_data(), *pwd = wd.mutable_data();
  for (py::ssize_t k = 0; k < n; ++k) {
    const Reference<D> ref = f(k);
    Eigen::Map<RowM3>(pR + 9 * k) = ref.R;
    Eigen::Map<Vec3<D>>(pr + 3 * k) = ref.r;
    Eigen::Map<Vec3<D>>(pv + 3 * k) = ref.v;
    Eigen::Map<Vec3<D>>(pa + 3 * k) = ref.a;
    Eigen::Map<Vec3<D>>(pw + 3 * k) = ref.omega;
    Eigen::Map<Vec3<D>>(pwd + 3 * k) = ref.omega_dot;
  }
  py::dict d;
  d["R"] = R;
  d["r"] = r;
  d["v"] = v;
  d["a"] = a;
  d["omega"] = w;
  d["omega_dot"] = wd;
  return d;
}

}  // namespace

void bind_control(pybind11::module_ m) {
  py::enum_<control::TranslationFrame>(m, "TranslationFrame", "Frame of the translational tracking law.")
      .value("inertial", control::TranslationFrame::inertial)
      .value("literal", control::TranslationFrame::literal)
      .value("body", control::TranslationFrame::body);
  py::enum_<control::Saturation>(m, "Saturation", "Force and torque limits: by norm or per axis.")
      .value("norm", control::Saturation::by_norm)
      .value("per_axis", control::Saturation::per_axis);
  using Gains = control::TrackingGains<D>;
  py::class_<Gains>(m, "TrackingGains",
                    "Gains k11, k12, k21, k22, kappa > 0 and Morse weights a1 > a2 > a3 >= 1.")
      .def(py::init<>())
      .def_readwrite("k11", &Gains::k11)
      .def_readwrite("k12", &Gains::k12)
      .def_readwrite("k21", &Gains::k21)
      .def_readwrite("k22", &Gains::k22)
      .def_readwrite("kappa", &Gains::kappa)
      .def_readwrite("a1", &Gains::a1)
      .def_readwrite("a2", &Gains::a2)
      .def_readwrite("a3", &Gains::a3)
      .def("valid", &Gains::valid);
  using Opts = control::TrackingOptions<D>;
  py::class_<Opts>(m, "TrackingOptions", "Options of the tracking law (frame, compensation, limits).")
      .def(py::init<>())
      .def_readwrite("frame", &Opts::frame)
      .def_readwrite("gravity_compensation", &Opts::gravity_compensation)
      .def_readwrite("feedforward", &Opts::feedforward)
      .def_readwrite("max_force", &Opts::max_force)
      .def_readwrite("max_torque", &Opts::max_torque)
      .def_readwrite("saturation", &Opts::saturation);

  using Ctl = control::TrackingController<D>;
  py::class_<Ctl>(m, "TrackingController",
                  "Geometric tracking controller on TSE(3) (paper Eq. 51-56, docs/design.md section 7).")
      .def(py::init(&make_controller), py::arg("mass"), py::arg("inertia"), py::arg("k1"), py::arg("k2"),
           py::arg("kappa"), py::arg("a"), py::arg("frame") = "inertial",
           py::arg("gravity_compensation") = false, py::arg("feedforward") = false,
           py::arg("max_force") = py::none(), py::arg("max_torque") = py::none(),
           py::arg("saturation") = "norm")
      .def(
          "wrench",
          [](const Ctl& c, py::handle R, py::handle r, py::handle w, py::handle v, py::handle Rr,
             py::handle rr, py::handle vr, py::handle ar, py::handle wr, py::handle wdr, py::handle gw) {
            StateRefBatch b(R, r, w, v, Rr, rr, vr, ar, wr, wdr);
            Batch g = batch(gw, "gravity_wrench", {6});
            py::ssize_t n;
            const Batch* lead =
                common({&b.R, &b.r, &b.w, &b.v, &b.Rr, &b.rr, &b.vr, &b.ar, &b.wr, &b.wdr, &g}, n);
            const int drop = (lead == &b.R || lead == &b.Rr) ? 2 : 1;
            Array out = out_like(lead, drop, {6});
            double* p = out.mutable_data();
            for (py::ssize_t k = 0; k < n; ++k)
              Eigen::Map<Vec6<D>>(p + 6 * k) = c.wrench(b.state(k), b.ref(k), v6(g, k));
            // Finite but huge inputs (|omega| ~ 1e156) overflow: never return a silent NaN (issue 8).
            py_detail::require_finite_result(p, 6 * n, "state");
            return out;
          },
          py::arg("R"), py::arg("r"), py::arg("omega"), py::arg("v"), py::arg("ref_R"), py::arg("ref_r"),
          py::arg("ref_v"), py::arg("ref_a"), py::arg("ref_omega"), py::arg("ref_omega_dot"),
          py::arg("gravity_wrench"), "u_c = [M; F] in S (Eq. 56), batched over leading axes.")
      .def(
          "lyapunov",
          [](const Ctl& c, py::handle R, py::handle r, py::handle w, py::handle v, py::handle Rr,
             py::handle rr, py::handle vr, py::handle ar, py::handle wr, py::handle wdr) {
            StateRefBatch b(R, r, w, v, Rr, rr, vr, ar, wr, wdr);
            Array out = out_like(b.lead, b.lead_drop, {});
            double* p = out.mutable_data();
            for (py::ssize_t k = 0; k < b.n; ++k) p[k] = c.lyapunov(b.state(k), b.ref(k));
            return out;
          },
          py::arg("R"), py::arg("r"), py::arg("omega"), py::arg("v"), py::arg("ref_R"), py::arg("ref_r"),
          py::arg("ref_v"), py::arg("ref_a"), py::arg("ref_omega"), py::arg("ref_omega_dot"))
      .def(
          "errors",
          [](const Ctl& c, py::handle R, py::handle r, py::handle w, py::handle v, py::handle Rr,
             py::handle rr, py::handle vr, py::handle ar, py::handle wr, py::handle wdr) {
            StateRefBatch b(R, r, w, v, Rr, rr, vr, ar, wr, wdr);
            if (b.lead) throw py::value_error("errors() takes one state and one reference (no batch)");
            const auto e = c.errors(b.state(0), b.ref(0));
            py::dict d;
            d["eps_R"] = Array({3, 3}, RowM3(e.eps_R).data());
            d["eps_r"] = Array(3, e.eps_r.data());
            d["eps_V"] = Array(6, e.eps_V.data());
            d["e_dot"] = Array(3, e.e_dot.data());
            d["s"] = Array(3, e.s.data());
            d["s_dot"] = Array(3, e.s_dot.data());
            d["psi"] = Array(6, e.psi.data());
            d["e_trans"] = Array(3, e.e_trans.data());
            d["attitude_error"] = e.attitude_error;
            d["position_error"] = e.position_error;
            d["lyapunov"] = c.lyapunov(e);
            d["lyapunov_rate_design"] = c.lyapunov_rate_design(e);
            return d;
          },
          py::arg("R"), py::arg("r"), py::arg("omega"), py::arg("v"), py::arg("ref_R"), py::arg("ref_r"),
          py::arg("ref_v"), py::arg("ref_a"), py::arg("ref_omega"), py::arg("ref_omega_dot"))
      .def_property_readonly("mass", [](const Ctl& c) { return c.body().mass; })
      .def_property_readonly("inertia", [](const Ctl& c) {
        return Array({3, 3}, RowM3(c.body().J).data());
      });

  m.def(
      "morse",
      [](py::handle eps_R, py::handle a) {
        const Mat3<D> Q = rotation(eps_R, "eps_R");
        const Vec3<D> av = vec3(a, "a");
        // Phi = tr(A (I - Q)) <= 2 (a1 + a2 + a3): positive weights (a Morse function with its minimum at
        // I) bounded so that Phi and s stay finite.
        for (int i = 0; i < 3; ++i)
          if (!(av(i) > 0 && av(i) <= 1e300))
            throw py::value_error("argument 'a' must be 3 positive weights, each at most 1e300, got a[" +
                                  std::to_string(i) + "] = " + std::to_string(av(i)));
        const Vec3<D> s = control::morse_gradient<D>(Q, av);
        return py::make_tuple(control::morse_potential<D>(Q, av), Array(3, s.data()));
      },
      py::arg("eps_R"), py::arg("a"),
      "(Phi, s): Morse potential tr(A(I - eps_R)) and its gradient s (Eq. 55).");

  m.def(
      "rotation_from_rotvec",
      [](py::handle th) {
        const Mat3<D> R = guidance::rotation_from_rotvec<D>(vec3(th, "rotvec"));
        return Array({3, 3}, RowM3(R).data());
      },
      py::arg("rotvec"));
  m.def(
      "rotation_from_euler",
      [](py::handle ang, const std::string& seq) {
        if (!guidance::euler_sequence_valid(seq.c_str()))
          throw py::value_error(
              "argument 'sequence' must be 3 letters from x, y, z, all lower case (extrinsic) or "
              "all upper case (intrinsic), no two consecutive equal; got '" +
              seq + "'");
        const Mat3<D> R = guidance::rotation_from_euler<D>(vec3(ang, "angles"), seq.c_str());
        return Array({3, 3}, RowM3(R).data());
      },
      py::arg("angles"), py::arg("sequence"));

  using Hover = guidance::Hover<D>;
  py::class_<Hover>(m, "Hover", "Hover guidance: a point fixed in B (spinning about z) or in N.")
      .def(py::init([](py::handle point, const std::string& frame, double spin_rate, py::handle attitude) {
             Hover h;
             h.point = vec3(point, "point");
             if (frame == "body")
               h.frame = guidance::PointFrame::body;
             else if (frame == "inertial")
               h.frame = guidance::PointFrame::inertial;
             else
               throw py::value_error("argument 'frame' must be 'body' or 'inertial', got '" + frame + "'");
             h.spin_rate = finite(spin_rate, "spin_rate");
             h.attitude = attitude_arg(attitude);
             return h;
           }),
           py::arg("point"), py::arg("frame") = "body", py::arg("spin_rate") = 0.0,
           py::arg("attitude") = py::none())
      .def(
          "reference",
          [](const Hover& h, py::handle t) {
            Batch tb;
            tb.a = to_array(t, "t");
            require_finite(tb.a, "t");
            tb.n = tb.a.size();
            tb.batched = tb.a.ndim() > 0;
            const double* pt = tb.a.data();
            return reference_dict(tb.batched ? &tb : nullptr, 0, tb.n, [&](py::ssize_t k) {
              return h.reference(pt[tb.batched ? k : 0], State<D>());
            });
          },
          py::arg("t"), "Reference at time(s) t: dict of R, r, v, a, omega, omega_dot (batched over t).");

  using Orbit = guidance::Orbit<D>;
  py::class_<Orbit>(m, "Orbit", "Orbit guidance: the closest point of a Keplerian reference orbit.")
      .def(py::init([](double mu, double a, double e, double i, double raan, double argp, double m0,
                       int samples, const std::string& mode, py::handle attitude) {
             guidance::KeplerElements<D> el;
             positive(mu, "mu");
             el.a = positive(a, "a");
             el.e = finite(e, "e");
             if (!(e >= 0 && e < 1))
               throw py::value_error("argument 'e' must be in [0, 1), got " + std::to_string(e));
             el.i = finite(i, "i");
             el.raan = finite(raan, "raan");
             el.argp = finite(argp, "argp");
             el.m0 = finite(m0, "m0");
             guidance::OrbitMode md;
             if (mode == "sampled")
               md = guidance::OrbitMode::sampled;
             else if (mode == "continuous")
               md = guidance::OrbitMode::continuous;
             else
               throw py::value_error("argument 'mode' must be 'sampled' or 'continuous', got '" + mode + "'");
             if (samples < 3) throw py::value_error("argument 'samples' must be an integer >= 3");
             return Orbit(mu, el, samples, md, attitude_arg(attitude));
           }),
           py::arg("mu"), py::arg("a"), py::arg("e"), py::arg("i"), py::arg("raan"), py::arg("argp"),
           py::arg("m0"), py::arg("samples") = 3600, py::arg("mode") = "sampled",
           py::arg("attitude") = py::none())
      .def(
          "reference",
          [](const Orbit& o, double t, py::handle r) {
            Batch rb = batch(r, "r", {3});
            return reference_dict(rb.batched ? &rb : nullptr, 1, rb.n, [&](py::ssize_t k) {
              State<D> x;
              x.r = v3(rb, k);
              return o.reference(t, x);
            });
          },
          py::arg("t"), py::arg("r"), "Reference for position(s) r (..., 3) in N: dict of arrays.")
      .def(
          "distance",
          [](const Orbit& o, py::handle r) {
            Batch rb = batch(r, "r", {3});
            Array out = out_like(rb.batched ? &rb : nullptr, 1, {});
            double* p = out.mutable_data();
            for (py::ssize_t k = 0; k < rb.n; ++k) p[k] = o.distance(v3(rb, k));
            return out;
          },
          py::arg("r"), "Distance from r (..., 3) to the orbit (its closest point), m.")
      .def(
          "state_at_time",
          [](const Orbit& o, double t) {
            const auto p = o.state_at_time(t);
            return py::make_tuple(Array(3, p.r.data()), Array(3, p.v.data()));
          },
          py::arg("t"), "(r, v) in N reached at time t from the mean anomaly m0 (Kepler's equation).")
      .def_property_readonly("period", &Orbit::period)
      .def_property_readonly("samples", &Orbit::samples)
      .def_property_readonly("mu", &Orbit::mu);
}

}  // namespace tse3gnc
