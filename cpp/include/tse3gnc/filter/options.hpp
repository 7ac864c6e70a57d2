// The filters' options (docs/design.md section 6): the fields every filter uses, and the UKF's sigma-point
// spreads, which only the UKF has (no filter accepts an option it ignores).
#pragma once

#include <algorithm>
#include <limits>

namespace tse3gnc::filter {

/// Default relative eigenvalue floor of the covariance repair (covariance.hpp): 1e-12 in double; in a
/// lower precision, 100 units of round-off (a correlation matrix closer to singular than that cannot be
/// factored reliably).
template <class S>
constexpr S default_floor_rel() noexcept {
  return std::max(S(1e-12), S(100) * std::numeric_limits<S>::epsilon());
}
/// Absolute floor, for a covariance without a usable diagonal: 1e-300, or the smallest normal number.
template <class S>
constexpr S default_floor_abs() noexcept {
  return std::max(S(1e-300), std::numeric_limits<S>::min());
}

/// Options shared by every filter.
template <class S>
struct FilterOptions {
  /// NIS threshold (chi-square gate) of a measurement taken as a whole; <= 0 disables. A measurement made
  /// of independently gated groups (a camera's landmarks) carries its own per-group threshold.
  S gate = S(0);
  S eig_floor_rel = default_floor_rel<S>();  ///< covariance repair: eigenvalues floored at this times ...
  S eig_floor_abs = default_floor_abs<S>();  ///< ... the largest, and at least this
};

/// The EKF and the invariant EKF have exactly the shared options.
template <class S>
using EkfOptions = FilterOptions<S>;

/// The UKF's options: the shared ones and the spreads of its three sigma-point sets (Eq. 34, 38, 46).
template <class S>
struct UkfOptions : FilterOptions<S> {
  S alpha_state = S(1e-3);        ///< spread of the state sigma points (propagation, Eq. 38)
  S alpha_noise = S(1e-3);        ///< spread of the process-noise sigma points (Eq. 38)
  S alpha_measurement = S(1e-3);  ///< spread of the update sigma points (Eq. 46)
};

}  // namespace tse3gnc::filter
