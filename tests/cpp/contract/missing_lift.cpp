// Compile-fail check (ctest filter.contract.*): a model without `lift` must not compile, and the error must
// name the missing member (filter/model_contract.hpp).
#include <Eigen/Core>

#include "tse3gnc/filter/ukf.hpp"

struct NoLift {
  using Scalar = double;
  using State = Eigen::Vector2d;
  using Input = Eigen::Vector2d;
  static constexpr int N = 2, Q = 2, M = 2;
  State retract(const State& x, const Eigen::Vector2d& xi) const noexcept { return x + xi; }
  State propagate(const State& x, const Input&, const Eigen::Vector2d&, double, double,
                  tse3gnc::Status&) const noexcept {
    return x;
  }
  Eigen::Vector2d predict_measurement(const State& x) const noexcept { return x; }
  Eigen::Vector2d residual(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const noexcept {
    return a - b;
  }
};

int main() {
  tse3gnc::filter::Ukf<NoLift> f(NoLift{}, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity(),
                                 Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity());
  return f.predict(Eigen::Vector2d::Zero(), 0.1) == tse3gnc::Status::ok ? 0 : 1;
}
