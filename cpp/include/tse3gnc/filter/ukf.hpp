// Unscented Kalman filter on a manifold (UKF-M, Brossard, Barrau and Bonnabel; the paper's [19], Eq. 34-50),
// generic over a model type. DESIGN.md section 6, with the paper's errors corrected:
//  - phi^-1 is whatever the model defines (the TSE(3) model uses V - V_hat, not Eq. 36's V_hat - V);
//  - process-noise sigma points go through f(x_hat, u, w_j) with the state unperturbed (Eq. 40 perturbs both
//    and so counts P twice);
//  - the mean predicted measurement uses w_m0 (Eq. 47 uses W_c, whose weights then sum to about 4) and the
//    j = 0 term of P_zz uses w_c0 (Eq. 48 sums from j = 0 with W_j).
//
// A Model provides
//   using Scalar; using State; using Input; static constexpr int N, Q, M;     (state, noise, measurement
//   dims) State retract(const State& x, const Vec<N>& xi) const;                     phi(x, xi) Vec<N>
//   lift(const State& x_hat, const State& x) const;                     phi^-1(x_hat, x) State
//   propagate(const State& x, const Input& u, const Vec<Q>& w, Scalar t, Scalar dt, Status& s) const; Vec<M>
//   predict_measurement(const State& x) const;                          h(x) Vec<M> residual(const Vec<M>&
//   z_meas, const Vec<M>& z_pred) const;         z_meas (-) z_pred in R^M
// Every method must be noexcept in effect (no throw, no heap allocation) for predict/update to keep theirs.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/covariance.hpp"

namespace tse3gnc::filter {

/// A model may declare `static constexpr bool noise_is_retraction = true` when N == Q and its propagation
/// applies the noise as a retraction of the noise-free result, f(x, u, w) = phi(f(x, u, 0), w). The UKF then
/// adds Q exactly instead of propagating the 2Q noise sigma points (the same number, at half the cost).
template <class M, class = void>
struct noise_is_retraction : std::false_type {};
template <class M>
struct noise_is_retraction<M, std::enable_if_t<M::noise_is_retraction>> : std::bool_constant<M::N == M::Q> {};

/// Weights of one sigma set of dimension n and spread alpha (Eq. 34; DESIGN 6).
template <class S>
struct SigmaWeights {
  S lambda{}, sqrt_n_lambda{}, wj{}, wm0{}, wc0{};
  static SigmaWeights make(int n, S alpha) noexcept {
    SigmaWeights w;
    w.lambda = (alpha * alpha - 1) * S(n);
    w.sqrt_n_lambda = std::sqrt(S(n) + w.lambda);
    w.wj = S(1) / (2 * (S(n) + w.lambda));
    w.wm0 = w.lambda / (w.lambda + S(n));
    w.wc0 = w.wm0 + 3 - alpha * alpha;
    return w;
  }
  /// Coefficient c of the mean term once the sums are expanded, for sigma points y_j (j >= 1, centre 0):
  /// wc0 (0 - ybar)(0 - ybar)^T + wj sum_j (y_j - ybar)(y_j - ybar)^T = wj sum_j y_j y_j^T + c ybar ybar^T,
  /// with ybar = wj sum_j y_j (the centre carries w_m0 times 0). Same algebra as Eq. 44-45 and 48, without
  /// the cancellation of the large weights (|w_c0| ~ 1/alpha^2).
  S mean_term(int n) const noexcept { return wc0 + 2 * S(n) * wj - 2; }
};

/// Result of a measurement update.
template <class S, int M>
struct UpdateResult {
  Status status = Status::ok;
  /// r^T P_zz^-1 r, also for a gated measurement; NaN when the measurement could not be evaluated
  /// (non_finite_input, or rejected before the innovation covariance was factored).
  S nis = std::numeric_limits<S>::quiet_NaN();
  Eigen::Matrix<S, M, 1> residual = Eigen::Matrix<S, M, 1>::Zero();  ///< innovation r = z (-) z_hat
};

template <class S>
struct UkfOptions {
  S alpha_state = S(1e-3);        ///< spread of the state sigma points (propagation, Eq. 38)
  S alpha_noise = S(1e-3);        ///< spread of the process-noise sigma points (Eq. 38)
  S alpha_measurement = S(1e-3);  ///< spread of the update sigma points (Eq. 46)
  S gate = S(0);                  ///< NIS threshold (chi-square gate); <= 0 disables gating
  S eig_floor_rel = S(1e-12);     ///< covariance repair: eigenvalues floored at this times the largest ...
  S eig_floor_abs = S(1e-300);    ///< ... and at least this
};

template <class Model>
class Ukf {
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
  using Result = UpdateResult<S, M>;
  using Options = UkfOptions<S>;

  Ukf(const Model& model, const State& x0, const MatN& P0, const MatQ& Qn, const MatM& Rn,
      const Options& opt = Options{}, S t0 = S(0)) noexcept
      : model_(model), x_(x0), P_(P0), Q_(Qn), R_(Rn), opt_(opt), t_(t0) {
    set_options(opt);
    symmetrize(P_);
    symmetrize(Q_);
    symmetrize(R_);
    repair(P_);
    set_process_noise(Q_);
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
    wd_ = SigmaWeights<S>::make(N, opt_.alpha_state);
    wq_ = SigmaWeights<S>::make(Q, opt_.alpha_noise);
    wu_ = SigmaWeights<S>::make(N, opt_.alpha_measurement);
  }
  void set_gate(S gate) noexcept { opt_.gate = gate; }
  /// Q is used through a square root S_Q (Q = S_Q S_Q^T), computed once; a semi-definite Q is allowed.
  void set_process_noise(const MatQ& Qn) noexcept {
    Q_ = Qn;
    symmetrize(Q_);
    Eigen::SelfAdjointEigenSolver<MatQ> es(Q_);
    LQ_ = es.eigenvectors() * es.eigenvalues().cwiseMax(S(0)).cwiseSqrt().asDiagonal();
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
    repair(P_);
  }

  /// Propagation step (Eq. 37-45, corrected): x_hat+ = f(x_hat, u, 0), P+ = P1 + P2.
  /// Returns ok, repaired (P+ was not PD and was repaired), non_finite_input (u or dt), invalid_argument
  /// (dt <= 0) or rejected (the model failed or produced a non-finite result); the last three keep the
  /// previous state, covariance and time.
  Status predict(const Input& u, S dt) noexcept {
    if (!std::isfinite(dt) || !input_finite(u)) return Status::non_finite_input;
    if (!(dt > S(0))) return Status::invalid_argument;
    Status st = Status::ok;
    const VecQ w0 = VecQ::Zero();
    const State x_pred = model_.propagate(x_, u, w0, t_, dt, st);
    if (st != Status::ok) return Status::rejected;

    // State sigma points: +-sqrt(n + lambda) columns of chol(P) (Eq. 38-39, 41, 44).
    Eigen::LLT<MatN> llt(P_);
    if (llt.info() != Eigen::Success) return Status::rejected;  // cannot happen: P is kept PD
    const MatN L = llt.matrixL();
    VecN sum = VecN::Zero();
    MatN outer = MatN::Zero();
    for (int j = 0; j < N; ++j) {
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const VecN xi = (S(sgn) * wd_.sqrt_n_lambda) * L.col(j);
        const State xs = model_.propagate(model_.retract(x_, xi), u, w0, t_, dt, st);
        if (st != Status::ok) return Status::rejected;
        const VecN e = model_.lift(x_pred, xs);
        sum += e;
        outer.noalias() += e * e.transpose();
      }
    }
    VecN mean = wd_.wj * sum;
    MatN P1 = wd_.wj * outer + wd_.mean_term(N) * (mean * mean.transpose());

    // Noise sigma points through f(x_hat, u, w_j), the state unperturbed (Eq. 40 corrected; 42, 45).
    MatN Pn = P1;
    if constexpr (noise_is_retraction<Model>::value) {
      // f(x, u, w) = phi(f(x, u, 0), w): every noise sigma point lifts back to exactly w_j, so the sums of
      // Eq. 42 and 45 give w_j sum_j w_j w_j^T = Q (mean zero by symmetry) without propagating them.
      Pn += Q_;
    } else {
      VecN sumq = VecN::Zero();
      MatN outerq = MatN::Zero();
      for (int j = 0; j < Q; ++j) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          const VecQ w = (S(sgn) * wq_.sqrt_n_lambda) * LQ_.col(j);
          const State xs = model_.propagate(x_, u, w, t_, dt, st);
          if (st != Status::ok) return Status::rejected;
          const VecN e = model_.lift(x_pred, xs);
          sumq += e;
          outerq.noalias() += e * e.transpose();
        }
      }
      mean = wq_.wj * sumq;
      Pn += wq_.wj * outerq + wq_.mean_term(Q) * (mean * mean.transpose());
    }
    if (!Pn.allFinite()) return Status::rejected;
    symmetrize(Pn);
    const bool repaired = repair(Pn);
    x_ = x_pred;
    P_ = Pn;
    t_ += dt;
    return repaired ? Status::repaired : Status::ok;
  }

  /// Measurement update (Eq. 46-50, corrected). The innovation r and the NIS are returned for every
  /// measurement that could be evaluated, also for a gated one (status gated: state and P unchanged).
  Result update(const VecM& z) noexcept {
    Result res;
    if (!z.allFinite()) {
      res.status = Status::non_finite_input;
      return res;
    }
    Eigen::LLT<MatN> llt(P_);
    if (llt.info() != Eigen::Success) {
      res.status = Status::rejected;
      return res;
    }
    const MatN L = llt.matrixL();
    const VecM z0 = model_.predict_measurement(x_);
    // Sigma points xi_j, measurement deviations y_j = h(phi(x, xi_j)) (-) h(x) formed by the model's residual
    // (on the group for attitude), so that no component wraps.
    VecM ysum = VecM::Zero();
    MatM Pyy = MatM::Zero();
    MatNM Pxy = MatNM::Zero();
    for (int j = 0; j < N; ++j) {
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const VecN xi = (S(sgn) * wu_.sqrt_n_lambda) * L.col(j);
        const VecM y = model_.residual(model_.predict_measurement(model_.retract(x_, xi)), z0);
        ysum += y;
        Pyy.noalias() += y * y.transpose();
        Pxy.noalias() += xi * y.transpose();
      }
    }
    const VecM ybar = wu_.wj * ysum;  // z_hat = z0 (+) ybar: w_m0 on the centre (Eq. 47 corrected)
    MatM Pzz = wu_.wj * Pyy + wu_.mean_term(N) * (ybar * ybar.transpose()) + residual_noise(model_, z0, R_);
    // sum_j xi_j = 0, so sum_j w_j xi_j (y_j - ybar)^T = w_j sum_j xi_j y_j^T.
    const MatNM Pxz = wu_.wj * Pxy;
    symmetrize(Pzz);
    res.residual = model_.residual(z, z0) - ybar;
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
    // K = P_xz P_zz^-1 by a Cholesky solve (P_zz K^T = P_xz^T).
    const MatNM K = lzz.solve(Pxz.transpose()).transpose();
    const State xn = model_.retract(x_, K * res.residual);
    MatN Pn = P_ - K * Pzz * K.transpose();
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
  Eigen::Matrix<S, Q, Q> LQ_;
  Options opt_;
  SigmaWeights<S> wd_{}, wq_{}, wu_{};
  S t_;
};

}  // namespace tse3gnc::filter
