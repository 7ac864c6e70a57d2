// The C interface (cpp/include/tse3gnc/c/tse3gnc.h): a thin adapter from plain C structs to the C++ pieces.
// The loop is sim::FlightLoop (the filter/guidance/control part of sim::ClosedLoop's sample); the simulator
// repeats ClosedLoop's truth/sensor part (sense, propagate_truth) with the same random draws, so that
// test_c_api and the C example reproduce the C++ loop: keep it in step with sim/closed_loop.hpp.
// Compiled with -fno-exceptions -fno-rtti; no allocation (placement new into the caller's buffer).
#include "tse3gnc/c/tse3gnc.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <variant>

#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/dynamics/gravity/point_mass.hpp"
#include "tse3gnc/dynamics/lgvi.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/sim/domain.hpp"
#include "tse3gnc/sim/flight_loop.hpp"
#include "tse3gnc/sim/random.hpp"

#ifndef TSE3GNC_VERSION_STRING
#error "TSE3GNC_VERSION_STRING (and _MAJOR, _MINOR, _PATCH) come from CMakeLists.txt"
#endif

namespace {

using namespace tse3gnc;

/// The fields the C interface offers, those with no heap storage (gravity::Model's variant also holds the
/// spherical-harmonic and polyhedron fields, whose tables live on the heap): the same dispatch as
/// gravity::Model, so the arithmetic is that of the C++ loop on a gravity::Model.
class Field : public gravity::FieldBase<Field, double> {
 public:
  using Variant =
      std::variant<gravity::PointMass<double>, gravity::Degree2<double>, gravity::ExactEllipsoid<double>>;
  Field() = default;
  template <class F>
  Field(const F& f) noexcept : v_(f) {}  // NOLINT: implicit from each field type
  void evaluate(const Vec3<double>& x, double* U, Vec3<double>* a, Mat3<double>* H) const noexcept {
    std::visit([&](const auto& f) { f.evaluate(x, U, a, H); }, v_);
  }
  double mu() const noexcept {
    return std::visit([](const auto& f) { return f.mu(); }, v_);
  }
  bool inside(const Vec3<double>& x) const noexcept {
    return std::visit([&](const auto& f) { return f.inside(x); }, v_);
  }
  bool valid() const noexcept {
    return std::visit([](const auto& f) { return f.valid(); }, v_);
  }
  Vec3<double> coupling_gradient(const Vec3<double>& x, const Mat3<double>& J) const noexcept {
    return std::visit([&](const auto& f) { return Vec3<double>(f.coupling_gradient(x, J)); }, v_);
  }

 private:
  Variant v_{gravity::PointMass<double>()};
};
using Checked = sim::Domain<Field>;
using Model = filter::Tse3Model<double, Checked>;
using Filter = filter::Ukf<Model>;
using V12 = filter::Vec12<double>;
using M12 = filter::Mat12<double>;
constexpr std::uint32_t kLoopMagic = 0x7353e301u, kSimMagic = 0x7353e302u;

bool finite_all(const double* p, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}
Mat3<double> mat3(const double* p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p);
}
Vec3<double> vec3(const double* p) {
  return Vec3<double>(p[0], p[1], p[2]);
}
V12 vec12(const double* p) {
  return Eigen::Map<const V12>(p);
}
bool is_rotation(const Mat3<double>& R) {
  return R.allFinite() && (R.transpose() * R - Mat3<double>::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
         std::abs(R.determinant() - 1) < 1e-9;
}
State<double> to_state(const tse3gnc_state& s) {
  State<double> x;
  x.R = mat3(s.R);
  x.r = vec3(s.r);
  x.omega = vec3(s.omega);
  x.v = vec3(s.v);
  return x;
}
void from_state(const State<double>& x, tse3gnc_state& s) {
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) s.R[3 * a + b] = x.R(a, b);
    s.r[a] = x.r(a);
    s.omega[a] = x.omega(a);
    s.v[a] = x.v(a);
  }
}
const char* check_state(const tse3gnc_state& s, const char* name_R, const char* name) {
  if (!is_rotation(mat3(s.R))) return name_R;
  if (!finite_all(s.r, 3) || !finite_all(s.omega, 3) || !finite_all(s.v, 3)) return name;
  return nullptr;
}
const char* check_body(const tse3gnc_small_body& b) {
  if (!(std::isfinite(b.mu) && b.mu > 0)) return "body.mu";
  if (!std::isfinite(b.spin_rate)) return "body.spin_rate";
  switch (b.field) {
    case TSE3GNC_FIELD_POINT_MASS:
      return nullptr;
    case TSE3GNC_FIELD_DEGREE2:
      if (!std::isfinite(b.c20) || !std::isfinite(b.c22)) return "body.c20/c22";
      if (!(std::isfinite(b.r_ref) && b.r_ref > 0)) return "body.r_ref";
      return nullptr;
    case TSE3GNC_FIELD_ELLIPSOID:
      if (!(finite_all(b.semi_axes, 3) && b.semi_axes[0] >= b.semi_axes[1] &&
            b.semi_axes[1] >= b.semi_axes[2] && b.semi_axes[2] > 0))
        return "body.semi_axes";
      return nullptr;
    default:
      return "body.field";
  }
}
const char* check_spacecraft(const tse3gnc_spacecraft& s) {
  if (!(std::isfinite(s.mass) && s.mass > 0)) return "spacecraft.mass";
  const Mat3<double> J = mat3(s.inertia);
  if (!J.allFinite() || (J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12 * J.cwiseAbs().maxCoeff() ||
      J.llt().info() != Eigen::Success)
    return "spacecraft.inertia";
  return nullptr;
}
const char* check_sigmas(const double* s, const char* name) {
  for (int i = 0; i < 12; ++i)
    if (!(std::isfinite(s[i]) && s[i] >= 0)) return name;
  return nullptr;
}
Field make_field(const tse3gnc_small_body& b) {
  if (b.field == TSE3GNC_FIELD_DEGREE2) return gravity::Degree2<double>(b.mu, b.c20, b.c22, b.r_ref);
  if (b.field == TSE3GNC_FIELD_ELLIPSOID)
    return gravity::ExactEllipsoid<double>(b.mu, b.semi_axes[0], b.semi_axes[1], b.semi_axes[2]);
  return gravity::PointMass<double>(b.mu);
}
RigidBody<double> make_body(const tse3gnc_spacecraft& s) {
  RigidBody<double> rb;
  rb.mass = s.mass;
  rb.J = mat3(s.inertia);
  return rb;
}
M12 diag_sq(const double* s) {
  return vec12(s).cwiseAbs2().asDiagonal();
}

/// Places T in buf (aligned inside it); nullptr if it does not fit.
template <class T>
void* place(void* buf, std::size_t size) {
  if (!buf) return nullptr;
  const std::uintptr_t p = reinterpret_cast<std::uintptr_t>(buf), a = alignof(T);
  const std::uintptr_t q = (p + a - 1) / a * a;
  if (q - p + sizeof(T) > size) return nullptr;
  return reinterpret_cast<void*>(q);
}

}  // namespace

struct tse3gnc_loop {
  using Flight = sim::FlightLoop<double, Field>;
  using Model = Flight::Model;
  static Model make_model(const tse3gnc_config& c) {
    Model m;
    m.body = make_body(c.spacecraft);
    m.field = Checked(make_field(c.body), true);
    m.spin_rate = c.body.spin_rate;
    m.method = c.propagator == TSE3GNC_PROPAGATE_LGVI ? dynamics::Method::lgvi : dynamics::Method::rkmk4;
    m.substeps = c.substeps;
    m.measurement =
        c.measurement == TSE3GNC_MEASURE_SE3_LOG ? filter::Measurement::se3_log : filter::Measurement::pose;
    m.bias = vec12(c.bias);
    return m;
  }
  static control::TrackingGains<double> gains(const tse3gnc_config& c) {
    control::TrackingGains<double> g;
    g.k11 = c.k11;
    g.k12 = c.k12;
    g.k21 = c.k21;
    g.k22 = c.k22;
    g.kappa = c.kappa;
    g.a1 = c.a[0];
    g.a2 = c.a[1];
    g.a3 = c.a[2];
    return g;
  }
  static control::TrackingOptions<double> options(const tse3gnc_config& c) {
    control::TrackingOptions<double> o;
    o.frame = c.translation_frame == TSE3GNC_TRANSLATION_LITERAL ? control::TranslationFrame::literal
              : c.translation_frame == TSE3GNC_TRANSLATION_BODY  ? control::TranslationFrame::body
                                                                 : control::TranslationFrame::inertial;
    o.gravity_compensation = c.gravity_compensation != 0;
    o.feedforward = c.feedforward != 0;
    const double inf = std::numeric_limits<double>::infinity();
    o.max_force = c.max_force > 0 ? c.max_force : inf;
    o.max_torque = c.max_torque > 0 ? c.max_torque : inf;
    return o;
  }
  static guidance::Hover<double> hover(const tse3gnc_config& c) {
    guidance::Hover<double> h;
    h.point = vec3(c.hover_point);
    h.frame = c.hover_frame == TSE3GNC_HOVER_INERTIAL_FRAME ? guidance::PointFrame::inertial
                                                            : guidance::PointFrame::body;
    h.spin_rate = c.body.spin_rate;
    h.attitude = mat3(c.hover_attitude);
    return h;
  }

  explicit tse3gnc_loop(const tse3gnc_config& c) noexcept
      : flight(make_model(c), to_state(c.x0), diag_sq(c.P0_sigma), diag_sq(c.Q_sigma), diag_sq(c.R_sigma),
               hover(c), gains(c), options(c), c.dt, c.gate_probability) {}

  tse3gnc_status step(const double* z, bool have, tse3gnc_output& out) noexcept {
    const Flight::Output o = flight.step(have ? vec12(z) : V12::Zero(), have);
    for (int i = 0; i < 6; ++i) out.wrench[i] = o.wrench(i);
    from_state(flight.estimate(), out.estimate);
    const V12 sig = flight.covariance().diagonal().cwiseMax(0.0).cwiseSqrt();
    for (int i = 0; i < 12; ++i) out.sigma[i] = sig(i);
    for (int a = 0; a < 3; ++a) out.reference_r[a] = o.reference.r(a);
    out.nis = o.nis;
    out.t = o.t;
    out.status = static_cast<int>(o.status);
    return static_cast<tse3gnc_status>(o.status);
  }

  std::uint32_t magic = kLoopMagic;
  Flight flight;
};

struct tse3gnc_sim {
  explicit tse3gnc_sim(const tse3gnc_sim_config& c) noexcept
      : rng(c.seed),
        field(make_field(c.body), true),
        body(make_body(c.spacecraft)),
        x(to_state(c.x0)),
        spin_rate(c.body.spin_rate),
        truth_dt(c.truth_dt),
        dt(c.dt),
        n_truth(static_cast<int>(std::lround(c.dt / c.truth_dt))),
        measurement(c.measurement == TSE3GNC_MEASURE_SE3_LOG ? filter::Measurement::se3_log
                                                             : filter::Measurement::pose),
        process_noise(c.truth_process_noise != 0),
        P0_sigma(vec12(c.P0_sigma)),
        R_sigma(vec12(c.R_sigma)),
        bias(vec12(c.bias)) {
    LQ = vec12(c.Q_sigma).asDiagonal();
  }

  std::uint32_t magic = kSimMagic;
  sim::Rng rng;
  Checked field;
  RigidBody<double> body;
  State<double> x;
  double spin_rate, truth_dt, dt;
  int n_truth;
  filter::Measurement measurement;
  bool process_noise;
  V12 P0_sigma, R_sigma, bias;
  M12 LQ;
  long k = 0;
  bool drew_initial = false;
};

namespace {
/// The loop at p, or nullptr if p is null, misaligned for a loop, or not a loop (no magic): checked in that
/// order, so a stray pointer is never dereferenced as a misaligned loop.
bool aligned_for_loop(const void* p) {
  return p && reinterpret_cast<std::uintptr_t>(p) % alignof(tse3gnc_loop) == 0;
}
tse3gnc_loop* loop_of(void* p) {
  if (!aligned_for_loop(p)) return nullptr;
  auto* l = static_cast<tse3gnc_loop*>(p);
  return l && l->magic == kLoopMagic ? l : nullptr;
}
const tse3gnc_loop* loop_of(const void* p) {
  if (!aligned_for_loop(p)) return nullptr;
  auto* l = static_cast<const tse3gnc_loop*>(p);
  return l && l->magic == kLoopMagic ? l : nullptr;
}
tse3gnc_sim* sim_of(void* p) {
  auto* s = static_cast<tse3gnc_sim*>(p);
  return s && s->magic == kSimMagic ? s : nullptr;
}
void set(tse3gnc_status* out, tse3gnc_status s) {
  if (out) *out = s;
}
}  // namespace

extern "C" {

const char* tse3gnc_version(void) {
  return TSE3GNC_VERSION_STRING;
}
int tse3gnc_version_number(void) {
  return TSE3GNC_VERSION_MAJOR * 10000 + TSE3GNC_VERSION_MINOR * 100 + TSE3GNC_VERSION_PATCH;
}
const char* tse3gnc_status_string(int status) {
  if (status == TSE3GNC_BUFFER_TOO_SMALL) return "buffer_too_small";
  if (status == TSE3GNC_NULL_POINTER) return "null_pointer";
  if (status < 0 || status > 7) return "unknown";
  return to_string(static_cast<Status>(status));
}

void tse3gnc_config_default(tse3gnc_config* cfg) {
  if (!cfg) return;
  std::memset(cfg, 0, sizeof *cfg);
  cfg->body.field = TSE3GNC_FIELD_POINT_MASS;
  cfg->body.mu = 1.0;
  cfg->body.r_ref = 1.0;
  cfg->spacecraft.mass = 1.0;
  cfg->spacecraft.inertia[0] = cfg->spacecraft.inertia[4] = cfg->spacecraft.inertia[8] = 1.0;
  cfg->dt = 0.1;
  cfg->measurement = TSE3GNC_MEASURE_POSE;
  cfg->propagator = TSE3GNC_PROPAGATE_RKMK4;
  cfg->substeps = 1;
  cfg->x0.R[0] = cfg->x0.R[4] = cfg->x0.R[8] = 1.0;
  cfg->hover_attitude[0] = cfg->hover_attitude[4] = cfg->hover_attitude[8] = 1.0;
  for (int i = 0; i < 12; ++i) {
    cfg->P0_sigma[i] = cfg->R_sigma[i] = 1.0;
    cfg->Q_sigma[i] = 1e-3;
  }
  const control::TrackingGains<double> g;
  cfg->k11 = g.k11;
  cfg->k12 = g.k12;
  cfg->k21 = g.k21;
  cfg->k22 = g.k22;
  cfg->kappa = g.kappa;
  cfg->a[0] = g.a1;
  cfg->a[1] = g.a2;
  cfg->a[2] = g.a3;
  cfg->hover_frame = TSE3GNC_HOVER_BODY_FRAME;
  cfg->translation_frame = TSE3GNC_TRANSLATION_INERTIAL;
}

tse3gnc_status tse3gnc_config_check(const tse3gnc_config* c, const char** field) {
  const char* bad = nullptr;
  if (!c) {
    if (field) *field = "cfg";
    return TSE3GNC_NULL_POINTER;
  }
  if (!bad) bad = check_body(c->body);
  if (!bad) bad = check_spacecraft(c->spacecraft);
  if (!bad && !(std::isfinite(c->dt) && c->dt > 0)) bad = "dt";
  if (!bad && c->measurement != TSE3GNC_MEASURE_POSE && c->measurement != TSE3GNC_MEASURE_SE3_LOG)
    bad = "measurement";
  if (!bad && c->propagator != TSE3GNC_PROPAGATE_LGVI && c->propagator != TSE3GNC_PROPAGATE_RKMK4)
    bad = "propagator";
  if (!bad && !(c->substeps >= 1 && c->substeps <= 1000)) bad = "substeps";
  if (!bad) bad = check_state(c->x0, "x0.R", "x0");
  if (!bad) bad = check_sigmas(c->P0_sigma, "P0_sigma");
  if (!bad) bad = check_sigmas(c->Q_sigma, "Q_sigma");
  if (!bad) bad = check_sigmas(c->R_sigma, "R_sigma");
  if (!bad && !finite_all(c->bias, 12)) bad = "bias";
  if (!bad && !(c->gate_probability >= 0 && c->gate_probability < 1)) bad = "gate_probability";
  if (!bad && !finite_all(c->hover_point, 3)) bad = "hover_point";
  if (!bad && c->hover_frame != TSE3GNC_HOVER_BODY_FRAME && c->hover_frame != TSE3GNC_HOVER_INERTIAL_FRAME)
    bad = "hover_frame";
  if (!bad && !is_rotation(mat3(c->hover_attitude))) bad = "hover_attitude";
  if (!bad && !tse3gnc_loop::gains(*c).valid()) bad = "k11, k12, k21, k22, kappa > 0, a1 > a2 > a3 >= 1";
  if (!bad && (c->translation_frame < 0 || c->translation_frame > 2)) bad = "translation_frame";
  if (!bad && (std::isnan(c->max_force) || std::isnan(c->max_torque))) bad = "max_force/max_torque";
  if (field) *field = bad;
  return bad ? TSE3GNC_INVALID_ARGUMENT : TSE3GNC_OK;
}

size_t tse3gnc_loop_size(void) {
  return sizeof(tse3gnc_loop) + alignof(tse3gnc_loop) - 1;
}

tse3gnc_loop* tse3gnc_loop_init(void* buffer, size_t size, const tse3gnc_config* cfg,
                                tse3gnc_status* status) {
  if (!buffer || !cfg) return set(status, TSE3GNC_NULL_POINTER), nullptr;
  if (tse3gnc_config_check(cfg, nullptr) != TSE3GNC_OK) return set(status, TSE3GNC_INVALID_ARGUMENT), nullptr;
  void* p = place<tse3gnc_loop>(buffer, size);
  if (!p) return set(status, TSE3GNC_BUFFER_TOO_SMALL), nullptr;
  set(status, TSE3GNC_OK);
  return new (p) tse3gnc_loop(*cfg);
}

tse3gnc_status tse3gnc_loop_step(tse3gnc_loop* loop, const double z[12], int z_valid, tse3gnc_output* out) {
  tse3gnc_loop* l = loop_of(loop);
  if (!l || !out || (z_valid && !z)) return TSE3GNC_NULL_POINTER;
  return l->step(z, z_valid != 0, *out);
}

tse3gnc_status tse3gnc_loop_covariance(const tse3gnc_loop* loop, double P[144]) {
  const tse3gnc_loop* l = loop_of(loop);
  if (!l || !P) return TSE3GNC_NULL_POINTER;
  Eigen::Map<Eigen::Matrix<double, 12, 12, Eigen::RowMajor>> out(P);
  out = l->flight.covariance();
  return TSE3GNC_OK;
}

tse3gnc_status tse3gnc_loop_error(const tse3gnc_loop* loop, const tse3gnc_state* truth, double e[12],
                                  double* nees) {
  const tse3gnc_loop* l = loop_of(loop);
  if (!l || !truth || !e) return TSE3GNC_NULL_POINTER;
  const V12 err = l->flight.filter().model().lift(l->flight.estimate(), to_state(*truth));
  for (int i = 0; i < 12; ++i) e[i] = err(i);
  if (nees) {
    Eigen::LLT<M12> llt(l->flight.covariance());
    *nees = llt.info() == Eigen::Success ? err.dot(llt.solve(err)) : std::numeric_limits<double>::quiet_NaN();
  }
  return TSE3GNC_OK;
}

size_t tse3gnc_sim_size(void) {
  return sizeof(tse3gnc_sim) + alignof(tse3gnc_sim) - 1;
}

tse3gnc_sim* tse3gnc_sim_init(void* buffer, size_t size, const tse3gnc_sim_config* c,
                              tse3gnc_status* status) {
  if (!buffer || !c) return set(status, TSE3GNC_NULL_POINTER), nullptr;
  const double ratio = c->dt / c->truth_dt;
  const bool ok = !check_body(c->body) && !check_spacecraft(c->spacecraft) && !check_state(c->x0, "", "") &&
                  std::isfinite(c->truth_dt) && c->truth_dt > 0 && std::isfinite(c->dt) && c->dt > 0 &&
                  ratio >= 1 && ratio < 1e6 && std::abs(ratio - std::lround(ratio)) <= 1e-6 * ratio &&
                  (c->measurement == TSE3GNC_MEASURE_POSE || c->measurement == TSE3GNC_MEASURE_SE3_LOG) &&
                  !check_sigmas(c->P0_sigma, "") && !check_sigmas(c->Q_sigma, "") &&
                  !check_sigmas(c->R_sigma, "") && finite_all(c->bias, 12);
  if (!ok) return set(status, TSE3GNC_INVALID_ARGUMENT), nullptr;
  void* p = place<tse3gnc_sim>(buffer, size);
  if (!p) return set(status, TSE3GNC_BUFFER_TOO_SMALL), nullptr;
  set(status, TSE3GNC_OK);
  return new (p) tse3gnc_sim(*c);
}

tse3gnc_status tse3gnc_sim_initial_estimate(tse3gnc_sim* sim, tse3gnc_state* x0_hat) {
  tse3gnc_sim* s = sim_of(sim);
  if (!s || !x0_hat) return TSE3GNC_NULL_POINTER;
  const V12 d0 = s->P0_sigma.cwiseProduct(s->rng.normal_vector<12>());
  from_state(filter::tse3_retract<double>(s->x, d0), *x0_hat);
  return TSE3GNC_OK;
}

int tse3gnc_sim_sense(tse3gnc_sim* sim, double z[12]) {
  tse3gnc_sim* s = sim_of(sim);
  if (!s || !z) return 0;
  const V12 n = s->rng.normal_vector<12>();
  s->rng.uniform();  // the C++ loop's dropout and outlier draws (faults are not simulated here)
  s->rng.uniform();
  const V12 out =
      filter::measure_noisy<double>(s->measurement, s->x, V12(s->R_sigma.cwiseProduct(n)), s->bias);
  for (int i = 0; i < 12; ++i) z[i] = out(i);
  return 1;
}

tse3gnc_status tse3gnc_sim_advance(tse3gnc_sim* sim, const double wrench[6]) {
  tse3gnc_sim* s = sim_of(sim);
  if (!s || !wrench) return TSE3GNC_NULL_POINTER;
  const Vec6<double> u = Eigen::Map<const Vec6<double>>(wrench);
  const double t0 = s->k * s->dt;
  for (int j = 0; j < s->n_truth; ++j) {
    const Status st = dynamics::lgvi_step<double>(s->body, s->field, s->spin_rate, t0 + j * s->truth_dt, u,
                                                  s->truth_dt, s->x);
    if (st != Status::ok) return static_cast<tse3gnc_status>(st);
  }
  if (s->process_noise)
    s->x = filter::tse3_retract<double>(s->x, V12(s->LQ * s->rng.normal_vector<12>()));
  else
    s->rng.normal_vector<12>();  // keep the streams aligned with and without truth noise
  ++s->k;
  return s->x.all_finite() ? TSE3GNC_OK : TSE3GNC_REJECTED;
}

tse3gnc_status tse3gnc_sim_truth(const tse3gnc_sim* sim, tse3gnc_state* x, double* t) {
  const tse3gnc_sim* s = sim_of(const_cast<tse3gnc_sim*>(sim));
  if (!s || !x) return TSE3GNC_NULL_POINTER;
  from_state(s->x, *x);
  if (t) *t = s->k * s->dt;
  return TSE3GNC_OK;
}

}  // extern "C"
