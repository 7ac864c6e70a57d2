// Lie-group benchmarks: ns per call of every function that tse3gnc.lie binds (the C++ per-element cost that
// cpp/bench/bench_python_lie.py compares the batched Python calls with).
// Inputs cycle through a pre-generated array (rotation angles spread over [0, pi), so every branch of the
// small-angle switches is visited in proportion) so the compiler cannot hoist the computation out of the
// loop.
#include <Eigen/StdVector>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <type_traits>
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

/// ns per element of f mapped over a batch, results stored in an array: the C++ counterpart of a batched
/// tse3gnc.lie call (same batch size, the same traffic to memory). Best of many passes.
template <class In, class F>
double batch_ns(const std::vector<In, Eigen::aligned_allocator<In>>& in, F f, int rounds = 100) {
  using Out = std::decay_t<decltype(f(in[0]))>;
  std::vector<Out, Eigen::aligned_allocator<Out>> out(in.size());
  double best = 1e300;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < in.size(); ++k) out[k] = f(in[k]);
    const auto t1 = std::chrono::steady_clock::now();
    tse3gnc::bench::keep(out[in.size() / 2]);
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / in.size());
  }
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
  // Batched, 1e4 elements (as cpp/bench/bench_python_lie.py), results stored: "<name>_batch".
  {
    constexpr std::size_t kB = 10000;
    std::vector<Vec3<double>, Eigen::aligned_allocator<Vec3<double>>> bth(kB);
    std::vector<Vec6<double>, Eigen::aligned_allocator<Vec6<double>>> bxi(kB);
    std::vector<se3::Pose<double>, Eigen::aligned_allocator<se3::Pose<double>>> bg(kB);
    std::vector<Mat3<double>, Eigen::aligned_allocator<Mat3<double>>> bR(kB), bW(kB);
    std::vector<Mat4<double>, Eigen::aligned_allocator<Mat4<double>>> bX(kB);
    for (std::size_t k = 0; k < kB; ++k) {
      const Vec3<double> e = Vec3<double>(n01(rng), n01(rng), n01(rng)).normalized();
      bxi[k] << ang(rng) * e, 10.0 * n01(rng), 10.0 * n01(rng), 10.0 * n01(rng);
      bth[k] = bxi[k].head<3>();
      bg[k] = se3::exp<double>(bxi[k]);
      bR[k] = bg[k].R;
      bW[k] = so3::hat<double>(bth[k]);
      bX[k] = se3::hat<double>(bxi[k]);
    }
    using V3 = Vec3<double>;
    using V6 = Vec6<double>;
    using M3 = Mat3<double>;
    using M4 = Mat4<double>;
    using G = se3::Pose<double>;
    const auto rep = [](const char* name, double ns) {
      const std::string n = std::string(name) + "_batch";
      bench::report(n.c_str(), ns, "ns");
    };
    rep("hat", batch_ns(bth, [](const V3& v) { return so3::hat<double>(v); }));
    rep("vee", batch_ns(bW, [](const M3& m) { return so3::vee<double>(m); }));
    rep("se3_hat", batch_ns(bxi, [](const V6& v) { return se3::hat<double>(v); }));
    rep("se3_vee", batch_ns(bX, [](const M4& m) { return se3::vee<double>(m); }));
    rep("so3_exp", batch_ns(bth, [](const V3& v) { return so3::exp<double>(v); }));
    rep("so3_log", batch_ns(bR, [](const M3& m) { return so3::log<double>(m); }));
    rep("se3_exp", batch_ns(bxi, [](const V6& v) { return se3::exp<double>(v); }));
    rep("se3_log", batch_ns(bg, [](const G& p) { return se3::log<double>(p); }));
    rep("se3_adjoint", batch_ns(bg, [](const G& p) { return se3::adjoint<double>(p); }));
    rep("se3_ad", batch_ns(bxi, [](const V6& v) { return se3::ad<double>(v); }));
    rep("se3_coad", batch_ns(bxi, [](const V6& v) { return se3::coad<double>(v); }));
    rep("so3_left_jacobian", batch_ns(bth, [](const V3& v) { return so3::left_jacobian<double>(v); }));
    rep("so3_right_jacobian", batch_ns(bth, [](const V3& v) { return so3::right_jacobian<double>(v); }));
    rep("so3_left_jacobian_inv",
        batch_ns(bth, [](const V3& v) { return so3::left_jacobian_inv<double>(v); }));
    rep("so3_right_jacobian_inv",
        batch_ns(bth, [](const V3& v) { return so3::right_jacobian_inv<double>(v); }));
    rep("se3_left_jacobian", batch_ns(bxi, [](const V6& v) { return se3::left_jacobian<double>(v); }));
    rep("se3_right_jacobian", batch_ns(bxi, [](const V6& v) { return se3::right_jacobian<double>(v); }));
    rep("se3_left_jacobian_inv",
        batch_ns(bxi, [](const V6& v) { return se3::left_jacobian_inv<double>(v); }));
    rep("se3_right_jacobian_inv",
        batch_ns(bxi, [](const V6& v) { return se3::right_jacobian_inv<double>(v); }));
  }
  // A loop with nothing but the indexing and the keep, to show the harness overhead.
  bench::report("loop_overhead", best_ns([&] { bench::keep(xi[i++ & (kN - 1)]); }, iters), "ns");
  return 0;
}
