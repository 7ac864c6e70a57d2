// tse3gnc::Status: the one outcome type of every step function (docs/design.md section 2). Step functions
// never throw and never allocate; they report what happened with one of these codes, and a step that did
// not succeed leaves its state as it was.
#pragma once

#include <cstdint>

namespace tse3gnc {

/// Outcome of a step function: step functions never throw, they report.
enum class Status : std::uint8_t {
  ok = 0,
  repaired,          ///< a covariance was not positive definite and has been repaired
  rejected,          ///< the step was rejected; the previous state is kept
  non_finite_input,  ///< an input held NaN or Inf; the previous state is kept
  gated,             ///< a measurement failed the chi-square gate and was not used
  inside_body,       ///< a gravity field was evaluated inside its domain of validity
  not_converged,     ///< an implicit solve hit its iteration bound
  invalid_argument,  ///< a parameter is out of range (e.g. dt <= 0)
};

inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::repaired:
      return "repaired";
    case Status::rejected:
      return "rejected";
    case Status::non_finite_input:
      return "non_finite_input";
    case Status::gated:
      return "gated";
    case Status::inside_body:
      return "inside_body";
    case Status::not_converged:
      return "not_converged";
    case Status::invalid_argument:
      return "invalid_argument";
  }
  return "unknown";
}

}  // namespace tse3gnc
