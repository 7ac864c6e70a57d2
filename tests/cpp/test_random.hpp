// Random test vectors drawn in a fixed order on every compiler. The order in which a call's arguments (and
// the operands of an overloaded operator) are evaluated is unspecified: GCC evaluates them last first, clang
// first to last, so V3(n(rng), n(rng), n(rng)) or `u(rng) * random_vec(rng)` gave each compiler different
// test cases. draw<N> fills the components last first, the order GCC used when the tests' tolerances were
// set, so the cases are those on every compiler; call sites sequence any other draws explicitly.
#pragma once

#include <Eigen/Core>

namespace tse3gnc_test {

template <int N, class Dist, class Rng>
Eigen::Matrix<double, N, 1> draw(Dist& dist, Rng& rng) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = N - 1; i >= 0; --i) v(i) = dist(rng);
  return v;
}

}  // namespace tse3gnc_test
