// Extended Kalman filter on a manifold (Lie-group EKF), generic over the same models as the UKF (ukf.hpp),
// with the same public interface so that the two are interchangeable (DESIGN.md 6, "Beyond").
//   predict: x_hat+ = f(x_hat, u, 0),  P+ = F P F^T + G Q G^T
//   update:  r = z (-) h(x_hat),  S = H P H^T + R,  K = P H^T S^-1,  x_hat = phi(x_hat, K r),
//            P = (I - K H) P (I - K H)^T + K R K^T (Joseph form: symmetric PSD by construction).
// F, G and H are the Jacobians in the retraction coordinates of phi (the error xi = phi^-1(x_hat, x)). A
// model provides them through two functions found by argument-dependent lookup:
//   Status ekf_transition(const Model&, const State& x, const Input& u, Scalar t, Scalar dt,
//                         Mat<N,N>& F, Mat<N,Q>& G);        // d phi^-1(f(x), f(phi(x, xi), u, w)) / d(xi, w)
//   Mat<M,N> ekf_measurement_jacobian(const Model&, const State& x);  // d [h(phi(x, xi)) (-) h(x)] / d xi
// The TSE(3) model's analytic ones are in tse3_jacobians.hpp (included here). Same statuses, gating, NIS
// and covariance repair as the UKF; fixed-size Eigen types, no heap allocation, no exceptions.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/covariance.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"
#include "tse3gnc/filter/ukf.hpp"  // UpdateResult (shared result type)

namespace tse3gnc::filter {

template <class S>
struct EkfOptions {
  S gate = S(0);                ///< NIS threshold (chi-square gate); <= 0 disables gating
  S eig_floor_rel = S(1e-12);   ///< covariance repair: eigenvalues floored at this times the largest ...
  S eig_floor_abs = S(1e-300);  ///< ... and at least this
};

template <class Model>
class Ekf {
 public:
  using S = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  static constexpr int N = Model::N, Q = Model::Q, M = Model::M;
  using VecN = Eigen::Matrix<S, N, 1>;
  using VecQ = Eigen::Matrix<S, Q, 1>;
  using VecM = Eigen::Matrix<S, M, 1>;
  using MatN = Eigen::Matrix<S, N, N>;
  using MatQ = Eigen::Matrix<S, Q, Q>;
  using MatM = Eigen::Matrix<S, M, M>;
  using MatNM = Eigen::Matrix<S, N, M>;
  using MatNQ = Eigen::Matrix<S, N, Q>;
  using MatMN = Eigen::Matrix<S, M, N>;
  using Result = UpdateResult<S, M>;
  using Options = EkfOptions<S>;

  Ekf(const Model& model, const State& x0, const MatN& P0, const MatQ& Qn, const MatM& Rn,
      const Options& opt = Options{}, S t0 = S(0)) noexcept
      : model_(model), x_(x0), P_(P0), Q_(Qn), R_(Rn), opt_(opt), t_(t0) {
    symmetrize(P_);
    symmetrize(Q_);
    symmetrize(R_);
    repair(P_);
  }

  const State& state() const noexcept { return x_; }
  const MatN& covariance() const noexcept { return P_; }
  S time() const noexcept { return t_; }
  const Model& model() const noexcept { return model_; }
  Model& model() noexcept { return model_; }
  const Options& options() const noexcept { return opt_; }
  const MatQ& process_noise() const noexcept { return Q_; }
  const MatM& measurement_noise() const noexcept { return R_; }

  void set_options(const Options& opt) noexcept { opt_ = opt; }
  void set_gate(S gate) noexcept { opt_.gate = gate; }
  void set_process_noise(const MatQ& Qn) noexcept {
    Q_ = Qn;
    symmetrize(Q_);
  }
  void set_measurement_noise(const MatM& Rn) noexcept {
    R_ = Rn;
    symmetrize(R_);
  }
  void reset(const State& x, const MatN& P, S t) noexcept {
    x_ = x;
    P_ = P;
    t_ = t;
    symmetrize(P_);
    repair(P_);
  }

  /// Propagation: x_hat+ = f(x_hat, u, 0), P+ = F P F^T + G Q G^T. Statuses as Ukf::predict: ok, repaired,
  /// non_finite_input, invalid_argument (dt <= 0) or rejected (the model or its Jacobian failed); the last
  /// three keep the previous state, covariance and time.
  Status predict(const Input& u, S dt) noexcept {
    if (!std::isfinite(dt) || !input_finite(u)) return Status::non_finite_input;
    if (!(dt > S(0))) return Status::invalid_argument;
    Status st = Status::ok;
    const State x_pred = model_.propagate(x_, u, VecQ::Zero(), t_, dt, st);
    if (st != Status::ok) return Status::rejected;
    MatN F;
    MatNQ G;
    if (ekf_transition(model_, x_, u, t_, dt, F, G) != Status::ok) return Status::rejected;
    MatN Pn = F * P_ * F.transpose();
    Pn.noalias() += G * Q_ * G.transpose();
    if (!Pn.allFinite()) return Status::rejected;
    symmetrize(Pn);
    const bool repaired = repair(Pn);
    x_ = x_pred;
    P_ = Pn;
    t_ += dt;
    return repaired ? Status::repaired : Status::ok;
  }

  /// Measurement update. The innovation r and the NIS are returned for every measurement that could be
  /// evaluated, also for a gated one (status gated: state and P unchanged).
  Result update(const VecM& z) noexcept {
    Result res;
    if (!z.allFinite()) {
      res.status = Status::non_finite_input;
      return res;
    }
    const VecM z0 = model_.predict_measurement(x_);
    const MatMN H = ekf_measurement_jacobian(model_, x_);
    const MatNM PHt = P_ * H.transpose();
    const MatM Rz = residual_noise(model_, z0, R_);  // R in the residual's coordinates
    MatM Pzz = H * PHt + Rz;
    symmetrize(Pzz);
    res.residual = model_.residual(z, z0);
    if (!Pzz.allFinite() || !res.residual.allFinite()) {
      res.status = Status::rejected;
      return res;
    }
    Eigen::LLT<MatM> lzz(Pzz);
    if (lzz.info() != Eigen::Success) {
      res.status = Status::rejected;
      return res;
    }
    res.nis = innovation_nis(lzz, res.residual);
    if (opt_.gate > S(0) && !(res.nis <= opt_.gate)) {
      res.status = Status::gated;
      return res;
    }
    const MatNM K = lzz.solve(PHt.transpose()).transpose();  // P_zz K^T = (P H^T)^T
    const State xn = model_.retract(x_, K * res.residual);
    MatN IKH = MatN::Identity();
    IKH.noalias() -= K * H;
    MatN Pn = IKH * P_ * IKH.transpose();
    Pn.noalias() += K * Rz * K.transpose();
    if (!Pn.allFinite() || !state_finite(xn)) {
      res.status = Status::rejected;
      return res;
    }
    symmetrize(Pn);
    const bool repaired = repair(Pn);
    x_ = xn;
    P_ = Pn;
    res.status = repaired ? Status::repaired : Status::ok;
    return res;
  }

  /// Symmetrize and, if P is not positive definite, floor its eigenvalues. Returns true if it repaired.
  bool repair(MatN& P) const noexcept {
    return repair_covariance<S, N>(P, opt_.eig_floor_rel, opt_.eig_floor_abs);
  }

 private:
  template <class U>
  static bool input_finite(const U& u) noexcept {
    return detail::input_finite(u);
  }
  static bool state_finite(const State& x) noexcept { return detail::state_finite(x); }

  Model model_;
  State x_;
  MatN P_;
  MatQ Q_;
  MatM R_;
  Options opt_;
  S t_;
};

}  // namespace tse3gnc::filter
