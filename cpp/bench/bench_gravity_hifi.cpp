// Benchmarks of the high-fidelity environment: polyhedron gravity (1280 faces, Bennu's ellipsoid), spherical
// harmonics (degree 4 and 16) and SRP plates, each with potential + acceleration + Hessian where they apply.
#include <time.h>

#include <random>
#include <vector>

#include <algorithm>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/dynamics/gravity/polyhedron.hpp"
#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"
#include "tse3gnc/dynamics/srp.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;

namespace {
// Thread CPU time per call [ns], median of batches: robust when the machine is shared (wall time counts the
// time the thread waits for a core).
template <class F>
double cpu_ns_per_call(F&& f, long iters, int batches = 7) {
  auto now = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
  };
  std::vector<double> ns;
  for (long i = 0; i < iters / 10 + 1; ++i) f();
  for (int b = 0; b < batches; ++b) {
    const double t0 = now();
    for (long i = 0; i < iters; ++i) f();
    ns.push_back((now() - t0) / static_cast<double>(iters));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}
}  // namespace

int main() {
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::vector<Vec3<double>> pts(64);
  for (auto& x : pts) {
    x = Vec3<double>(g(rng), g(rng), g(rng));
    x *= 282.5 * (1.1 + std::abs(g(rng))) / x.norm();
  }
  size_t i = 0;
  {
    const auto p = Polyhedron<double>::from_mu(ellipsoid_mesh(282.5, 267.5, 254.0, 3), 5.2);
    double U;
    Vec3<double> a;
    Mat3<double> H;
    const double ns = bench::ns_per_call(
        [&] {
          p.evaluate(pts[i++ & 63], &U, &a, &H);
          bench::keep(U), bench::keep(a), bench::keep(H);
        },
        2000, 7);
    bench::report("polyhedron_1280_faces_U_a_H", ns / 1e3, "us/point");
    const double cpu = cpu_ns_per_call(
        [&] {
          p.evaluate(pts[i++ & 63], &U, &a, &H);
          bench::keep(U), bench::keep(a), bench::keep(H);
        },
        2000, 7);
    bench::report("polyhedron_1280_faces_U_a_H_cputime", cpu / 1e3, "us/point");
    const double ns_in = bench::ns_per_call([&] { bench::keep(p.inside(pts[i++ & 63])); }, 2000, 7);
    bench::report("polyhedron_1280_faces_inside", ns_in / 1e3, "us/point");
  }
  for (int N : {4, 16}) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(N + 1, N + 1), S = C;
    C(0, 0) = 1;
    for (int n = 2; n <= N; ++n)
      for (int m = 0; m <= n; ++m) C(n, m) = 1e-3 * g(rng), S(n, m) = m ? 1e-3 * g(rng) : 0.0;
    const SphericalHarmonics<double, 16> sh(5.2, 282.5, C, S, true);
    double U;
    Vec3<double> a;
    Mat3<double> H;
    const double ns = bench::ns_per_call(
        [&] {
          sh.evaluate(pts[i++ & 63], &U, &a, &H);
          bench::keep(U), bench::keep(a), bench::keep(H);
        },
        100000, 7);
    bench::report(N == 4 ? "spherical_harmonics_deg4_U_a_H" : "spherical_harmonics_deg16_U_a_H", ns,
                  "ns/point");
    const double cpu = cpu_ns_per_call(
        [&] {
          sh.evaluate(pts[i++ & 63], &U, &a, &H);
          bench::keep(U), bench::keep(a), bench::keep(H);
        },
        100000, 7);
    bench::report(
        N == 4 ? "spherical_harmonics_deg4_U_a_H_cputime" : "spherical_harmonics_deg16_U_a_H_cputime", cpu,
        "ns/point");
  }
  return 0;
}
