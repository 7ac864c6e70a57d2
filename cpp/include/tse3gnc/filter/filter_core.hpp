// The filter core shared by Ukf, Ekf and Iekf (docs/design.md section 6): a CRTP base that owns the state,
// the covariance, the noises, the time and the options, and writes once what every filter does the same:
// the finite-input checks, the propagation of the mean, the measurement update's tail (gate, gain,
// retraction of the correction, covariance correction, repair) and the commit. A filter supplies only what
// differs:
//
// clang-format off
//   Status predicted_covariance(const Input& u, S dt, const State& x_pred, MatN& P_pred) noexcept;
//          // P+ from the current x_, P_ (x_pred = f(x_, u, 0) is already propagated)
//   template <class Meas>
//   bool innovation(const Meas&, const State& x, const MatN& P, const VecG& z, int g, Innovation<G>&);
//          // r = z (-) z_hat, P_zz (noise included) and P_xz of group g at (x, P); false if it cannot
//   static constexpr bool joseph;   // true: P = (I - K H) P (I - K H)^T + K R K^T with the innovation's
//                                   // H and R (linearized filters); false: P = P - K P_zz K^T
// clang-format on
//
// Statuses. predict: ok, repaired (P+ was repaired to stay SPD), non_finite_input (u or dt), invalid_argument
// (dt <= 0) or rejected (the model failed or gave a non-finite result). update: ok, repaired, gated (the
// whole measurement failed its gate), non_finite_input (an active group holds NaN/Inf) or rejected. Every
// status but ok and repaired leaves the state, P and t as they were. No allocation, no throw.
//
// Measurements with groups (model_contract.hpp) are processed one group after the other, each against the
// estimate the previous ones left (for independent groups and a linear model this equals the joint update,
// and the NIS of the joint update is the sum of the groups'); each group is gated on its own, so one bad
// landmark is dropped, not the whole image. Only group-sized matrices are factored.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "tse3gnc/filter/cholesky.hpp"
#include "tse3gnc/filter/covariance.hpp"
#include "tse3gnc/filter/model_contract.hpp"
#include "tse3gnc/filter/model_measurement.hpp"
#include "tse3gnc/filter/options.hpp"
#include "tse3gnc/filter/update_result.hpp"
#include "tse3gnc/status.hpp"

namespace tse3gnc::filter {

/// What a filter computes for one group of rows G of a measurement (filter_core.hpp).
template <class S, int N, int G>
struct Innovation {
  Eigen::Matrix<S, G, 1> r;    ///< innovation z (-) z_hat
  Eigen::Matrix<S, G, G> Pzz;  ///< innovation covariance, measurement noise included
  Eigen::Matrix<S, N, G> Pxz;  ///< cross-covariance of the error and the innovation
  Eigen::Matrix<S, G, N> H;    ///< Jacobian (joseph filters only)
  Eigen::Matrix<S, G, G> Rz;   ///< measurement noise in the residual's coordinates (joseph filters only)
};

template <class Derived, class ModelT, class OptionsT>
class FilterCore {
 public:
  using Model = ModelT;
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
  using Options = OptionsT;
  static_assert(contract::check_model<Model>(), "see the model contract in filter/model_contract.hpp");

  FilterCore(const Model& model, const State& x0, const MatN& P0, const MatQ& Qn, const MatM& Rn,
             const Options& opt, S t0) noexcept
      : model_(model), x_(x0), P_(P0), Q_(Qn), R_(Rn), opt_(opt), t_(t0) {
    symmetrize(P_);
    symmetrize(Q_);
    symmetrize(R_);
    repair_and_factor(P_);
  }

  const State& state() const noexcept { return x_; }
  const MatN& covariance() const noexcept { return P_; }
  S time() const noexcept { return t_; }
  const Model& model() const noexcept { return model_; }
  Model& model() noexcept { return model_; }
  const Options& options() const noexcept { return opt_; }
  const MatQ& process_noise() const noexcept { return Q_; }
  const MatM& measurement_noise() const noexcept { return R_; }

  void set_options(const Options& opt) noexcept {
    opt_ = opt;
    self().options_changed();
  }
  void set_gate(S gate) noexcept { opt_.gate = gate; }
  void set_process_noise(const MatQ& Qn) noexcept {
    Q_ = Qn;
    symmetrize(Q_);
    self().process_noise_changed();
  }
  void set_measurement_noise(const MatM& Rn) noexcept {
    R_ = Rn;
    symmetrize(R_);
  }
  /// Reset the estimate (e.g. re-initialisation); P is symmetrized and repaired if needed.
  void reset(const State& x, const MatN& P, S t) noexcept {
    x_ = x;
    P_ = P;
    t_ = t;
    symmetrize(P_);
    repair_and_factor(P_);
  }
  /// Symmetrize and, if P is not positive definite, floor its eigenvalues. Returns true if it repaired.
  bool repair(MatN& P) const noexcept {
    return repair_covariance<S, N>(P, opt_.eig_floor_rel, opt_.eig_floor_abs);
  }

  /// Propagation: x_hat+ = f(x_hat, u, 0) and the filter's P+ (statuses in the header).
  Status predict(const Input& u, S dt) noexcept {
    if (!std::isfinite(dt) || !detail::input_finite(u)) return Status::non_finite_input;
    if (!(dt > S(0))) return Status::invalid_argument;
    Status st = Status::ok;
    const State x_pred = model_.propagate(x_, u, VecQ::Zero(), t_, dt, st);
    if (st != Status::ok) return Status::rejected;
    MatN Pn;
    if (self().predicted_covariance(u, dt, x_pred, Pn) != Status::ok) return Status::rejected;
    if (!Pn.allFinite()) return Status::rejected;
    symmetrize(Pn);
    const bool repaired = repair_and_factor(Pn);
    x_ = x_pred;
    P_ = Pn;
    t_ += dt;
    return repaired ? Status::repaired : Status::ok;
  }

  /// Update with the model's own measurement z (noise R, gated as a whole by options().gate).
  Result update(const VecM& z) noexcept { return update(ModelMeasurement<Model>{&R_}, z); }

  /// Update with a measurement `meas` (model_contract.hpp) and its rows z: the active groups in sequence.
  /// The innovation and the NIS are returned for every group that could be evaluated, gated ones too.
  template <class Meas>
  UpdateResult<S, Meas::M> update(const Meas& meas, const Eigen::Matrix<S, Meas::M, 1>& z) noexcept {
    static_assert(contract::check_measurement<Meas, Model>(), "see filter/model_contract.hpp");
    constexpr int G = Meas::group, NG = Meas::M / G;
    static_assert(Meas::M % G == 0, "measurement: M must be a multiple of group");
    using VecG = Eigen::Matrix<S, G, 1>;
    using MatG = Eigen::Matrix<S, G, G>;
    using MatNG = Eigen::Matrix<S, N, G>;
    UpdateResult<S, Meas::M> res;
    for (int g = 0; g < NG; ++g)
      if (meas.active(g) && !z.template segment<G>(g * G).allFinite()) {
        res.status = Status::non_finite_input;
        return res;
      }
    const S gate = NG == 1 ? opt_.gate : S(meas.group_gate());
    State x = x_;
    MatN P = P_;
    S nis_used = S(0), nis_all = S(0);
    int dof_used = 0, dof_all = 0;
    for (int g = 0; g < NG; ++g) {
      if (!meas.active(g)) continue;
      Innovation<S, N, G> in;
      const VecG zg = z.template segment<G>(g * G);
      if (!self().innovation(meas, x, P, zg, g, in)) {
        res.status = Status::rejected;
        return res;
      }
      symmetrize(in.Pzz);
      res.residual.template segment<G>(g * G) = in.r;
      if (!in.Pzz.allFinite() || !in.r.allFinite()) {
        res.status = Status::rejected;
        return res;
      }
      const Cholesky<S, G> lzz(in.Pzz);  // fixed size (cholesky.hpp)
      if (!lzz.ok()) {
        res.status = Status::rejected;
        return res;
      }
      const S nis = innovation_nis(lzz, in.r);
      nis_all += nis;
      dof_all += G;
      if (gate > S(0) && !(nis <= gate)) {
        ++res.gated_groups;
        continue;
      }
      // K = P_xz P_zz^-1 by the Cholesky factor P_zz = L L^T: W = L^-1 P_xz^T, K^T = L^-T W (the two
      // triangular solves of lzz.solve, in fixed size: covariance.hpp), and K P_zz K^T = W^T W (no product
      // with P_zz).
      const MatG& Lz = lzz.lower();
      Eigen::Matrix<S, G, N, Eigen::RowMajor> W = in.Pxz.transpose();
      lower_solve_in_place<S, G, N>(Lz, W);
      Eigen::Matrix<S, G, N, Eigen::RowMajor> Kt = W;
      lower_transpose_solve_in_place<S, G, N>(Lz, Kt);
      const MatNG K = Kt.transpose();
      const State xn = model_.retract(x, K * in.r);
      MatN Pn;
      if constexpr (Derived::joseph) {
        // The Joseph form (I - K H) P (I - K H)^T + K R K^T in rank-G products (P_xz = P H^T, and H P =
        // P_xz^T as P is symmetric): (I - K H) P = P - K P_xz^T, (I - K H) P H^T = P_xz - K (H P_xz), so
        //   (I - K H) P (I - K H)^T = P - K P_xz^T - (P_xz - K (H P_xz)) K^T,
        // the same matrix for any gain K, in 3 N^2 G multiplications instead of the 2 N^3 of N x N products.
        const Eigen::Matrix<S, G, G> HPH = in.H * in.Pxz;
        MatNG B = in.Pxz;
        B.noalias() -= K * HPH;
        const MatNG KR = K * in.Rz;
        Pn = P;
        Pn.noalias() -= K * in.Pxz.transpose();
        Pn.noalias() -= B * K.transpose();
        Pn.noalias() += KR * K.transpose();
      } else {
        Pn = P;
        for (int k = 0; k < G; ++k) Pn.noalias() -= W.row(k).transpose() * W.row(k);  // W^T W, rank-1 updates
      }
      if (!Pn.allFinite() || !detail::state_finite(xn)) {
        res.status = Status::rejected;
        return res;
      }
      symmetrize(Pn);
      x = xn;
      P = Pn;
      nis_used += nis;
      dof_used += G;
    }
    res.nis = dof_used > 0 ? nis_used : (dof_all > 0 ? nis_all : std::numeric_limits<S>::quiet_NaN());
    res.dof = dof_used > 0 ? dof_used : dof_all;
    if (dof_used == 0) {
      res.status = res.gated_groups > 0 ? Status::gated : Status::ok;  // gated, or nothing observed
      if (NG == 1) res.gated_groups = 0;  // a single-group measurement is gated as a whole
      return res;
    }
    if (NG == 1) res.gated_groups = 0;
    const bool repaired = repair_and_factor(P);
    x_ = x;
    P_ = P;
    res.status = repaired ? Status::repaired : Status::ok;
    return res;
  }

 protected:
  /// chol(P_), the lower factor, when the last repair factored P_ without changing it (the repair forms it
  /// from its own factorization, covariance.hpp), else nullptr: the filter need not factor P_ again.
  const MatN* cached_chol() const noexcept { return chol_ok_ ? &chol_ : nullptr; }

  // Default hooks (a filter hides them when it caches something derived from the options or Q).
  void options_changed() noexcept {}
  void process_noise_changed() noexcept {}

  Model model_;
  State x_;
  MatN P_;
  MatQ Q_;
  MatM R_;
  Options opt_;
  S t_;

 private:
  MatN chol_;  ///< chol(P_) when chol_ok_ (cached_chol)
  bool chol_ok_ = false;
  /// repair() of the covariance that becomes P_, keeping the factor the repair's check computed.
  bool repair_and_factor(MatN& P) noexcept {
    return repair_covariance<S, N>(P, opt_.eig_floor_rel, opt_.eig_floor_abs, &chol_, &chol_ok_);
  }

  Derived& self() noexcept { return static_cast<Derived&>(*this); }
  const Derived& self() const noexcept { return static_cast<const Derived&>(*this); }
};

}  // namespace tse3gnc::filter
