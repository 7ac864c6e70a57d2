// The one result type of a measurement update, shared by every filter (docs/design.md section 6).
#pragma once

#include <Eigen/Core>
#include <limits>

#include "tse3gnc/status.hpp"

namespace tse3gnc::filter {

/// Result of Filter::update. M is the measurement's (maximum) number of rows.
template <class S, int M>
struct UpdateResult {
  Status status = Status::ok;
  /// r^T P_zz^-1 r over the rows used (the whole measurement when it was gated as a whole); NaN when the
  /// measurement could not be evaluated (non_finite_input, or rejected before P_zz was factored).
  S nis = std::numeric_limits<S>::quiet_NaN();
  /// Degrees of freedom of `nis`: the rows it sums (active, and not rejected by a per-group gate).
  int dof = 0;
  /// Groups (e.g. landmarks of a camera image) rejected by their own gate; the others were used.
  int gated_groups = 0;
  /// Innovation r = z (-) z_hat (zero on rows the measurement marks inactive).
  Eigen::Matrix<S, M, 1> residual = Eigen::Matrix<S, M, 1>::Zero();
};

}  // namespace tse3gnc::filter
