// Unscented Kalman filter on a manifold (UKF-M, Brossard, Barrau and Bonnabel; the paper's [19], Eq. 34-50),
// generic over a model type (the contract: model_contract.hpp). docs/design.md section 6, with the paper's
// errors corrected:
//  - phi^-1 is whatever the model defines (the TSE(3) model uses V - V_hat, not Eq. 36's V_hat - V);
//  - process-noise sigma points go through f(x_hat, u, w_j) with the state unperturbed (Eq. 40 perturbs both
//    and so counts P twice);
//  - the mean predicted measurement uses w_m0 (Eq. 47 uses W_c, whose weights then sum to about 4) and the
//    j = 0 term of P_zz uses w_c0 (Eq. 48 sums from j = 0 with W_j).
// The state, covariance, checks, gate, gain, retraction and repair are the filter core's (filter_core.hpp);
// this file supplies the sigma-point propagation of P and the sigma-point innovation.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/cholesky.hpp"
#include "tse3gnc/filter/covariance.hpp"
#include "tse3gnc/filter/filter_core.hpp"
#include "tse3gnc/filter/options.hpp"

namespace tse3gnc::filter {

/// A model may declare `static constexpr bool noise_is_retraction = true` when N == Q and its propagation
/// applies the noise as a retraction of the noise-free result, f(x, u, w) = phi(f(x, u, 0), w). The UKF then
/// adds Q exactly instead of propagating the 2Q noise sigma points (the same number, at half the cost).
template <class M, class = void>
struct noise_is_retraction : std::false_type {};
template <class M>
struct noise_is_retraction<M, std::enable_if_t<M::noise_is_retraction>> : std::bool_constant<M::N == M::Q> {};

/// Weights of one sigma set of dimension n and spread alpha (Eq. 34; docs/design.md section 6).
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

template <class Model>
class Ukf : public FilterCore<Ukf<Model>, Model, UkfOptions<typename Model::Scalar>> {
  using Core = FilterCore<Ukf<Model>, Model, UkfOptions<typename Model::Scalar>>;
  friend Core;

 public:
  using Core::N;
  using Core::Q;
  using typename Core::MatM;
  using typename Core::MatN;
  using typename Core::MatQ;
  using typename Core::Options;
  using typename Core::S;
  using typename Core::State;
  using typename Core::VecN;
  using typename Core::VecQ;
  static constexpr bool joseph = false;  ///< P = P - K P_zz K^T (filter_core.hpp)

  Ukf(const Model& model, const State& x0, const MatN& P0, const MatQ& Qn, const MatM& Rn,
      const Options& opt = Options{}, S t0 = S(0)) noexcept
      : Core(model, x0, P0, Qn, Rn, opt, t0) {
    options_changed();
    process_noise_changed();
  }

 private:
  using Core::model_;
  using Core::opt_;
  using Core::P_;
  using Core::Q_;
  using Core::t_;
  using Core::x_;

  /// The sigma weights follow the spreads.
  void options_changed() noexcept {
    wd_ = SigmaWeights<S>::make(N, opt_.alpha_state);
    wq_ = SigmaWeights<S>::make(Q, opt_.alpha_noise);
    wu_ = SigmaWeights<S>::make(N, opt_.alpha_measurement);
  }
  /// Q is used through a square root S_Q (Q = S_Q S_Q^T), computed once; a semi-definite Q is allowed.
  void process_noise_changed() noexcept {
    Eigen::SelfAdjointEigenSolver<MatQ> es(Q_);
    LQ_ = es.eigenvectors() * es.eigenvalues().cwiseMax(S(0)).cwiseSqrt().asDiagonal();
  }

  /// P+ = P1 + P2 (Eq. 37-45, corrected): the state sigma points, then the noise sigma points.
  template <class Input>
  Status predicted_covariance(const Input& u, S dt, const State& x_pred, MatN& Pn) const noexcept {
    Status st = Status::ok;
    const VecQ w0 = VecQ::Zero();
    (void)w0;  // used by the scalar paths only
    // State sigma points: +-sqrt(n + lambda) columns of chol(P) (Eq. 38-39, 41, 44).
    MatN L;
    if (!factor(P_, L)) return Status::rejected;  // cannot happen: P is kept PD
    // The 2N points in the order j = 0, 1, ..., each with the sign -, +.
    VecN xi[2 * N];
    for (int j = 0; j < N; ++j) {
      xi[2 * j] = (S(-1) * wd_.sqrt_n_lambda) * L.col(j);
      xi[2 * j + 1] = (S(1) * wd_.sqrt_n_lambda) * L.col(j);
    }
    // Their deviations e_k = phi^-1(x_pred, f(phi(x, xi_k), u, 0)) as the columns of E: the sums of Eq. 44
    // are E 1 and E E^T.
    Eigen::Matrix<S, N, 2 * N> E;
    if constexpr (contract::has_propagate_deviations<Model>::value) {
      // The model forms them all at once (batched, tse3_model.hpp).
      VecN e[2 * N];
      if (model_.propagate_deviations(x_, xi, 2 * N, u, t_, dt, x_pred, e) != Status::ok)
        return Status::rejected;
      for (int k = 0; k < 2 * N; ++k) E.col(k) = e[k];
    } else {
      for (int k = 0; k < 2 * N; ++k) {
        const State xs = model_.propagate(model_.retract(x_, xi[k]), u, w0, t_, dt, st);
        if (st != Status::ok) return Status::rejected;
        E.col(k) = model_.lift(x_pred, xs);
      }
    }
    VecN mean = wd_.wj * E.rowwise().sum();
    MatN P1 = sum_outer<S, N, N, 2 * N>(E, E);  // E E^T (covariance.hpp)
    P1 = wd_.wj * P1 + wd_.mean_term(N) * (mean * mean.transpose());

    // Noise sigma points through f(x_hat, u, w_j), the state unperturbed (Eq. 40 corrected; 42, 45).
    Pn = P1;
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
    return Status::ok;
  }

  /// Innovation of one group by the update sigma points (Eq. 46-48, corrected): xi_j, measurement
  /// deviations y_j = h(phi(x, xi_j)) (-) h(x) formed by the measurement's residual (on the group for
  /// attitude), so that no component wraps.
  template <class Meas, int G>
  bool innovation(const Meas& meas, const State& x, const MatN& P, const Eigen::Matrix<S, G, 1>& z, int g,
                  Innovation<S, N, G>& in) const noexcept {
    using VecG = Eigen::Matrix<S, G, 1>;
    MatN L;
    if (!factor(P, L)) return false;
    const VecG z0 = meas.predict(model_, x, g);
    // The 2N points in the order j = 0, 1, ..., each with the sign -, + (as the prediction's).
    VecN xi[2 * N];
    VecG y[2 * N];
    for (int j = 0; j < N; ++j) {
      xi[2 * j] = (S(-1) * wu_.sqrt_n_lambda) * L.col(j);
      xi[2 * j + 1] = (S(1) * wu_.sqrt_n_lambda) * L.col(j);
    }
    if constexpr (std::is_same_v<Meas, ModelMeasurement<Model>> &&
                  contract::has_measurement_deviations<Model>::value) {
      // The model's own measurement: the model forms the deviations at once (batched, tse3_model.hpp).
      (void)g;
      model_.measurement_deviations(x, xi, 2 * N, z0, y);
    } else {
      for (int k = 0; k < 2 * N; ++k)
        y[k] = meas.residual(model_, meas.predict(model_, model_.retract(x, xi[k]), g), z0, g);
    }
    // The sums of Eq. 47-48 as fixed-size products of the columns X (xi_k) and Y (y_k).
    Eigen::Matrix<S, N, 2 * N> X;
    Eigen::Matrix<S, G, 2 * N> Y;
    for (int k = 0; k < 2 * N; ++k) {
      X.col(k) = xi[k];
      Y.col(k) = y[k];
    }
    const VecG ysum = Y.rowwise().sum();
    const Eigen::Matrix<S, G, G> Pyy = sum_outer<S, G, G, 2 * N>(Y, Y);  // covariance.hpp
    const Eigen::Matrix<S, N, G> Pxy = sum_outer<S, N, G, 2 * N>(X, Y);
    const VecG ybar = wu_.wj * ysum;  // z_hat = z0 (+) ybar: w_m0 on the centre (Eq. 47 corrected)
    in.Pzz = wu_.wj * Pyy + wu_.mean_term(N) * (ybar * ybar.transpose()) + meas.noise(model_, z0, g);
    // sum_j xi_j = 0, so sum_j w_j xi_j (y_j - ybar)^T = w_j sum_j xi_j y_j^T.
    in.Pxz = wu_.wj * Pxy;
    in.r = meas.residual(model_, z, z0, g) - ybar;
    return true;
  }

  /// L = chol(P): the factor the last repair kept when P is P_ (filter_core.hpp), else a new Cholesky.
  bool factor(const MatN& P, MatN& L) const noexcept {
    const MatN* c = Core::cached_chol();
    if (c != nullptr && (&P == &P_ || (P.array() == P_.array()).all())) {
      L = *c;
      return true;
    }
    const Cholesky<S, N> llt(P);  // fixed size (cholesky.hpp)
    if (!llt.ok()) return false;
    L = llt.lower();
    return true;
  }

  Eigen::Matrix<S, Q, Q> LQ_;
  SigmaWeights<S> wd_{}, wq_{}, wu_{};
};

}  // namespace tse3gnc::filter
