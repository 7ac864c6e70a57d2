// Filter consistency statistics: NEES from a true state, chi-square distribution function, quantiles and
// the acceptance interval of an average over K independent runs (Bar-Shalom, Li, Kirubarajan, sec. 5.4).
// NIS comes with every update (ukf.hpp). Everything here is computed in C++ so that Monte Carlo tests and
// campaigns need no statistics library.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace tse3gnc::filter {

namespace stats_detail {

/// Regularized lower and upper incomplete gamma functions P(a, x), Q(a, x) = 1 - P (a > 0, x >= 0):
/// the power series for x < a + 1 and Lentz's continued fraction otherwise (each converges fast there).
inline void gamma_pq(double a, double x, double& P, double& Q) noexcept {
  if (!(x > 0)) {
    P = 0;
    Q = 1;
    return;
  }
  const double log_front = a * std::log(x) - x - std::lgamma(a);
  constexpr double eps = 1e-17;
  if (x < a + 1) {
    double term = 1.0 / a, sum = term, ap = a;
    for (int n = 0; n < 100000; ++n) {
      ap += 1;
      term *= x / ap;
      sum += term;
      if (std::abs(term) < std::abs(sum) * eps) break;
    }
    P = sum * std::exp(log_front);
    Q = 1 - P;
  } else {
    constexpr double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
      const double an = -i * (i - a);
      b += 2;
      d = an * d + b;
      if (std::abs(d) < tiny) d = tiny;
      c = b + an / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1 / d;
      const double del = d * c;
      h *= del;
      if (std::abs(del - 1) < eps) break;
    }
    Q = std::exp(log_front) * h;
    P = 1 - Q;
  }
}

/// Standard normal quantile: Acklam's rational approximation (1e-9) polished by one Halley step on erfc.
inline double normal_quantile(double p) noexcept {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

}  // namespace stats_detail

/// Chi-square distribution function F(x; k) = P(k/2, x/2).
inline double chi2_cdf(double x, double dof) noexcept {
  double P, Q;
  stats_detail::gamma_pq(dof / 2, x / 2, P, Q);
  return P;
}

/// Chi-square survival function 1 - F(x; k), accurate in the upper tail.
inline double chi2_sf(double x, double dof) noexcept {
  double P, Q;
  stats_detail::gamma_pq(dof / 2, x / 2, P, Q);
  return Q;
}

/// Quantile x with F(x; dof) = p, 0 < p < 1, dof > 0: Wilson-Hilferty start, then safeguarded Newton steps on
/// the regularized gamma function (on the smaller tail, so both tails keep their relative accuracy).
/// NaN for arguments out of range.
inline double chi2_quantile(double p, double dof) noexcept {
  if (!(p > 0 && p < 1 && dof > 0 && std::isfinite(dof))) {
    if (p == 0 && dof > 0) return 0;
    if (p == 1 && dof > 0) return std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double k = dof, h = k / 2;
  const double z = stats_detail::normal_quantile(p);
  const double s = 2 / (9 * k);
  double x = k * std::pow(std::max(1 - s + z * std::sqrt(s), 1e-3), 3);
  // Small dof, lower tail: F ~ (x/2)^h / Gamma(h + 1) is a better start than Wilson-Hilferty there.
  if (p < 0.1 && k < 4) x = std::min(x, 2 * std::exp((std::log(p) + std::lgamma(h + 1)) / h));
  const bool upper = p > 0.5;
  const double target = upper ? 1 - p : p;
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  const double log_norm = -h * std::log(2.0) - std::lgamma(h);
  for (int it = 0; it < 200; ++it) {
    double P, Q;
    stats_detail::gamma_pq(h, x / 2, P, Q);
    const double f = upper ? Q - target : P - target;  // increasing in x for P, decreasing for Q
    const bool below = upper ? f > 0 : f < 0;          // x is below the root
    if (below)
      lo = std::max(lo, x);
    else
      hi = std::min(hi, x);
    const double pdf = std::exp(log_norm + (h - 1) * std::log(x) - x / 2);
    double step = (upper ? -f : f) / pdf;
    double xn = x - step;
    if (!(xn > lo && xn < hi) || !std::isfinite(xn)) xn = std::isfinite(hi) ? (lo + hi) / 2 : 2 * x;
    if (std::abs(xn - x) <= 1e-15 * x) {
      x = xn;
      break;
    }
    x = xn;
  }
  return x;
}

/// Two-sided interval [lo, hi] of probability `level` for the average of `runs` independent chi-square(dof)
/// variables, e.g. the NEES averaged over K Monte Carlo runs: K * average ~ chi-square(K dof).
inline void chi2_interval(double dof, int runs, double level, double& lo, double& hi) noexcept {
  const double kd = dof * runs;
  lo = chi2_quantile((1 - level) / 2, kd) / runs;
  hi = chi2_quantile((1 + level) / 2, kd) / runs;
}

/// Normalized estimation error squared e^T P^-1 e, with e = phi^-1(x_hat, x_true) the model's lift.
/// NaN if P is not positive definite.
template <class Model>
typename Model::Scalar nees(const Model& model, const typename Model::State& x_true,
                            const typename Model::State& x_hat,
                            const Eigen::Matrix<typename Model::Scalar, Model::N, Model::N>& P) noexcept {
  using S = typename Model::Scalar;
  const Eigen::Matrix<S, Model::N, 1> e = model.lift(x_hat, x_true);
  Eigen::LLT<Eigen::Matrix<S, Model::N, Model::N>> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<S>::quiet_NaN();
  return e.dot(llt.solve(e));
}

}  // namespace tse3gnc::filter
