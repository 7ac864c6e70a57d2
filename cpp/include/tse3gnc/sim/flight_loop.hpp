// The flight software's step (issue 17): the navigation filter (UKF on TSE(3)), hover guidance and the
// tracking controller at the filter rate, with no truth in it: given the sensor output (or none), predict
// over the last step with the wrench held, update, take the hover reference from the estimate, optionally
// compensate the modelled gravity wrench, and return the wrench to hold until the next step (never a
// non-finite one). The same sequence as sim::ClosedLoop's sample() with nav = ukf (without its fault
// handling: stale-sensor rejection and gate recovery). Fixed size, no allocation, noexcept; templated on the
// scalar (float for single-precision targets). Used by the C interface (cpp/src/c_api.cpp).
#pragma once

#include <cmath>
#include <limits>

#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/sim/domain.hpp"

namespace tse3gnc::sim {

template <class S, class Field>
class FlightLoop {
 public:
  using Model = filter::Tse3Model<S, Domain<Field>>;
  using Filter = filter::Ukf<Model>;
  using Vec12 = filter::Vec12<S>;
  using Mat12 = filter::Mat12<S>;

  struct Output {
    Vec6<S> wrench = Vec6<S>::Zero();
    Reference<S> reference{};
    S nis = std::numeric_limits<S>::quiet_NaN();  ///< NaN without an update
    S t = S(0);
    Status status = Status::ok;
  };

  /// model: the filter's model (nominal body, field, spin, propagator, measurement, bias); the controller
  /// uses the same body and, for gravity compensation, the same field.
  FlightLoop(const Model& model, const State<S>& x0, const Mat12& P0, const Mat12& Qn, const Mat12& Rn,
             const guidance::Hover<S>& hover, const control::TrackingGains<S>& gains,
             const control::TrackingOptions<S>& options, S dt, S gate_probability = S(0)) noexcept
      : ukf_(model, x0, P0, Qn, Rn), controller_(model.body, gains, options), hover_(hover), dt_(dt) {
    if (gate_probability > S(0) && gate_probability < S(1))
      ukf_.set_gate(S(filter::chi2_quantile(double(gate_probability), 12.0)));
  }

  /// One step at t = k dt (z: the sensor output, used if have).
  Output step(const Vec12& z, bool have) noexcept {
    Output out;
    out.t = S(k_) * dt_;
    if (k_ > 0) out.status = ukf_.predict(u_, dt_);
    if (have) {
      const auto res = ukf_.update(z);
      out.nis = res.nis;
      if (out.status == Status::ok || res.status != Status::ok) out.status = res.status;
    }
    const State<S>& xh = ukf_.state();
    out.reference = hover_.reference(out.t, xh);
    Vec6<S> gw = Vec6<S>::Zero();
    const Model& m = ukf_.model();
    if (controller_.options().gravity_compensation)
      gw = dynamics::gravity_wrench_at<S>(m.field, m.body, m.spin_rate, out.t, xh);
    u_ = controller_.wrench(xh, out.reference, gw);
    if (!u_.allFinite()) u_.setZero();
    out.wrench = u_;
    ++k_;
    return out;
  }

  const Filter& filter() const noexcept { return ukf_; }
  const State<S>& estimate() const noexcept { return ukf_.state(); }
  const Mat12& covariance() const noexcept { return ukf_.covariance(); }
  long steps() const noexcept { return k_; }

 private:
  Filter ukf_;
  control::TrackingController<S> controller_;
  guidance::Hover<S> hover_;
  S dt_;
  Vec6<S> u_ = Vec6<S>::Zero();
  long k_ = 0;
};

}  // namespace tse3gnc::sim
