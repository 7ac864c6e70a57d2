// Lie-group benchmarks: ns per call of every function that tse3gnc.lie binds (the C++ per-element cost that
// cpp/bench/bench_python_lie.py compares the batched Python calls with).
// Inputs cycle through a pre-generated array (rotation angles spread over [0, pi), so every branch of the
// small-angle switches is visited in proportion) so the compiler cannot hoist the computation out of the
// loop.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bench.hpp"
#include "tse3gnc/lie/se3.hpp"

namespace {

using namespace tse3gnc;
constexpr std::size_t kN = 1024;  // power of two: the index wraps with a mask

// The machine is shared (2 cores): a timing window long enough to be preempted measures the other
// load. So: many short windows (7 batches of 2048 calls, median, via bench::ns_per_call) and the best.
template <class F>
double best_ns(F&& f, long /*iters*/, int rounds = 200) {
  double best = 1e300;
  for (int r = 0; r < rounds; ++r) best = std::min(best, tse3gnc::bench::ns_per_call(f, 2048, 7));
  return best;
}

}  // namespace

int main() {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> ang(0.0, M_PI);
  std::vector<Vec6<double>> xi(kN);
  std::vector<se3::Pose<double>> g(kN);
  std::vector<Mat3<double>> R(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const Vec3<double> e = Vec3<double>(n01(rng), n01(rng), n01(rng)).normalized();
    xi[i] << ang(rng) * e, 10.0 * n01(rng), 10.0 * n01(rng), 10.0 * n01(rng);
    g[i] = se3::exp<double>(xi[i]);
    R[i] = g[i].R;
  }
  std::vector<Mat3<double>> W(kN);
  std::vector<Mat4<double>> X(kN);
  for (std::size_t k = 0; k < kN; ++k) {
    W[k] = so3::hat<double>(xi[k].head<3>());
    X[k] = se3::hat<double>(xi[k]);
  }
  std::size_t i = 0;
  const long iters = 1000000;
  const auto th = [&] { return Vec3<double>(xi[i++ & (kN - 1)].head<3>()); };

  bench::report("se3_exp", best_ns([&] { bench::keep(se3::exp<double>(xi[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_log", best_ns([&] { bench::keep(se3::log<double>(g[i++ & (kN - 1)])); }, iters), "ns");
  bench::report(
      "so3_exp",
      best_ns([&] { bench::keep(so3::exp<double>(Vec3<double>(xi[i++ & (kN - 1)].head<3>()))); }, iters),
      "ns");
  bench::report("so3_log", best_ns([&] { bench::keep(so3::log<double>(R[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_left_jacobian",
                best_ns([&] { bench::keep(se3::left_jacobian<double>(xi[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_left_jacobian_inv",
                best_ns([&] { bench::keep(se3::left_jacobian_inv<double>(xi[i++ & (kN - 1)])); }, iters),
                "ns");
  bench::report("se3_adjoint", best_ns([&] { bench::keep(se3::adjoint<double>(g[i++ & (kN - 1)])); }, iters),
                "ns");
  bench::report("hat", best_ns([&] { bench::keep(so3::hat<double>(th())); }, iters), "ns");
  bench::report("vee", best_ns([&] { bench::keep(so3::vee<double>(W[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_hat", best_ns([&] { bench::keep(se3::hat<double>(xi[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_vee", best_ns([&] { bench::keep(se3::vee<double>(X[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_ad", best_ns([&] { bench::keep(se3::ad<double>(xi[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_coad", best_ns([&] { bench::keep(se3::coad<double>(xi[i++ & (kN - 1)])); }, iters),
                "ns");
  bench::report("so3_left_jacobian", best_ns([&] { bench::keep(so3::left_jacobian<double>(th())); }, iters),
                "ns");
  bench::report("so3_right_jacobian", best_ns([&] { bench::keep(so3::right_jacobian<double>(th())); }, iters),
                "ns");
  bench::report("so3_left_jacobian_inv",
                best_ns([&] { bench::keep(so3::left_jacobian_inv<double>(th())); }, iters), "ns");
  bench::report("so3_right_jacobian_inv",
                best_ns([&] { bench::keep(so3::right_jacobian_inv<double>(th())); }, iters), "ns");
  bench::report("se3_right_jacobian",
                best_ns([&] { bench::keep(se3::right_jacobian<double>(xi[i++ & (kN - 1)])); }, iters), "ns");
  bench::report("se3_right_jacobian_inv",
                best_ns([&] { bench::keep(se3::right_jacobian_inv<double>(xi[i++ & (kN - 1)])); }, iters),
                "ns");
  // A loop with nothing but the indexing and the keep, to show the harness overhead.
  bench::report("loop_overhead", best_ns([&] { bench::keep(xi[i++ & (kN - 1)]); }, iters), "ns");
  return 0;
}
