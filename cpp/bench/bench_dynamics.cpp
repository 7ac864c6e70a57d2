// Dynamics benchmarks: ns per LGVI and RKMK4 step of the tumbling Bennu case (paper Table 2) in the degree-2
// field with the full extended-body force and torque, per gravity-wrench evaluation and per exact-ellipsoid
// field evaluation.
// GCC 12 with -march=native (AVX-512) reports a false uninitialized use inside Eigen's packet kernels (from
// the 16-wide arrays of the polyhedron field that gravity::Model includes).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

#include <cmath>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/propagate.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;
using namespace tse3gnc::dynamics;

namespace {

// Short batches, many of them: the median is robust to the preemption of a shared machine.
constexpr long kIters = 4000;
constexpr int kBatches = 61;

RigidBody<double> spacecraft() {
  RigidBody<double> b;
  b.mass = 60.0;
  b.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  return b;
}

State<double> table2() {
  const double deg = M_PI / 180;
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * deg);
  x.r = Vec3<double>(1600, -1300, -1000);
  x.omega = Vec3<double>(115, 60, 96) * deg;
  x.v = x.R.transpose() * (std::sqrt(5.2 / x.r.norm()) * Vec3<double>(0.3, 1.0, 0.1));
  return x;
}

/// ns per step of `method`, stepping forward (the state evolves, so nothing is loop invariant).
template <class Field>
double ns_per_step(Method method, const Field& f) {
  const RigidBody<double> b = spacecraft();
  const double spin = 2 * M_PI / (4.296 * 3600), dt = 0.01;
  State<double> x = table2();
  double t = 0;
  const Vec6<double> u = Vec6<double>::Zero();
  return bench::ns_per_call(
      [&] {
        const Status s = step(method, b, f, spin, t, u, dt, x);
        t += dt;
        bench::keep(s);
        bench::keep(x.omega(0));
      },
      kIters, kBatches);
}

}  // namespace

int main() {
  const Degree2<double> d2(5.2, -0.0279809, 0.0051688, 282.5);
  const ExactEllipsoid<double> ee(5.2, 282.5, 267.5, 254.0);
  const Model<double> model(d2);
  const RigidBody<double> b = spacecraft();

  bench::report("lgvi_step_degree2", ns_per_step(Method::lgvi, d2), "ns");
  bench::report("rkmk4_step_degree2", ns_per_step(Method::rkmk4, d2), "ns");
  bench::report("lgvi_step_model_degree2", ns_per_step(Method::lgvi, model), "ns");
  bench::report("lgvi_step_exact_ellipsoid", ns_per_step(Method::lgvi, ee), "ns");

  Vec3<double> r(1600, -1300, -1000);
  Mat3<double> R = table2().R;
  const Mat3<double> dR = so3::exp<double>(Vec3<double>(1e-3, -2e-3, 1e-3));
  bench::report("gravity_wrench_degree2",
                bench::ns_per_call(
                    [&] {
                      const Vec6<double> w = gravity_wrench<double>(d2, b, R, r);
                      bench::keep(w);
                      r(0) += 1e-6;
                      R = R * dR;
                    },
                    kIters, kBatches),
                "ns");
  bench::report("gravity_wrench_exact_ellipsoid",
                bench::ns_per_call(
                    [&] {
                      const Vec6<double> w = gravity_wrench<double>(ee, b, R, r);
                      bench::keep(w);
                      r(0) += 1e-6;
                    },
                    kIters, kBatches),
                "ns");
  bench::report("exact_ellipsoid_acceleration_hessian",
                bench::ns_per_call(
                    [&] {
                      Vec3<double> a;
                      Mat3<double> H;
                      ee.evaluate(r, nullptr, &a, &H);
                      bench::keep(a);
                      bench::keep(H);
                      r(1) += 1e-6;
                    },
                    kIters, kBatches),
                "ns");
  bench::report("exact_ellipsoid_potential",
                bench::ns_per_call(
                    [&] {
                      const double U = ee.potential(r);
                      bench::keep(U);
                      r(1) += 1e-6;
                    },
                    kIters, kBatches),
                "ns");
  bench::report("degree2_acceleration_hessian",
                bench::ns_per_call(
                    [&] {
                      Vec3<double> a;
                      Mat3<double> H;
                      d2.evaluate(r, nullptr, &a, &H);
                      bench::keep(a);
                      bench::keep(H);
                      r(1) += 1e-6;
                    },
                    kIters, kBatches),
                "ns");
  return 0;
}
