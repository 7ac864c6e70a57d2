// Embedding example: propagate a rigid body under a constant body-frame twist V = [omega; v] by
// composing many small exponentials, g_{k+1} = g_k exp(h V), and compare with the closed form.
//
// For a constant twist the exact pose is g(T) = g0 exp(T V) (the flow of g_dot = g V^), and its
// translation is known in closed form for a screw motion: with omega = w e (|e| = 1) and v split into
// its parts along and across the axis, r(T) = v_par T + (axis offset rotated about the screw axis).
// The program checks the stepped result against both and exits non-zero if either disagrees.
#include <cmath>
#include <cstdio>
#include <tse3gnc/lie/se3.hpp>

namespace {

using tse3gnc::Mat3;
using tse3gnc::Vec3;
using tse3gnc::Vec6;
using Pose = tse3gnc::se3::Pose<double>;

// Screw motion in closed form: rotation about axis e through the point c = (e x v)/w, advance along e.
Pose screw_closed_form(const Vec3<double>& omega, const Vec3<double>& v, double T) {
  const double w = omega.norm();
  const Vec3<double> e = omega / w;
  const Vec3<double> v_par = e.dot(v) * e;
  const Vec3<double> c = e.cross(v) / w;  // a point on the screw axis
  const double phi = w * T;
  // Rodrigues with the axis and angle written out (independent of the library's exp).
  const Mat3<double> E = tse3gnc::so3::hat<double>(e);
  const Mat3<double> R = Mat3<double>::Identity() + std::sin(phi) * E + (1 - std::cos(phi)) * E * E;
  Pose g;
  g.R = R;
  g.t = c - R * c + v_par * T;  // x -> R (x - c) + c + v_par T applied to the origin
  return g;
}

}  // namespace

int main() {
  // A tumbling spacecraft drifting at 0.2 m/s: 2.8 rad/s tumble as in the paper's Pan case.
  Vec6<double> V;
  V << 0.3, -1.2, 2.5, 0.2, 0.05, -0.1;  // [omega (rad/s); v (m/s)], body frame
  const double T = 10.0;                 // s
  const int steps = 100000;
  const double h = T / steps;

  Pose g0;
  g0.R = tse3gnc::so3::exp<double>(Vec3<double>(0.1, 0.2, -0.3));
  g0.t = Vec3<double>(100.0, -50.0, 20.0);

  // Many small steps (as an integrator would take) against one exponential of the whole motion.
  const Pose step = tse3gnc::se3::exp<double>(Vec6<double>(h * V));
  Pose g = g0;
  for (int k = 0; k < steps; ++k) g = g * step;
  const Pose g_one = g0 * tse3gnc::se3::exp<double>(Vec6<double>(T * V));
  const Pose g_ref = g0 * screw_closed_form(V.head<3>(), V.tail<3>(), T);

  const double err_steps = (g.matrix() - g_ref.matrix()).cwiseAbs().maxCoeff();
  const double err_one = (g_one.matrix() - g_ref.matrix()).cwiseAbs().maxCoeff();
  const double orth = (g.R.transpose() * g.R - Mat3<double>::Identity()).cwiseAbs().maxCoeff();
  // The log of the end pose relative to the start recovers T V modulo 2 pi of rotation:
  // compare instead exp(log(.)) against the pose itself.
  const Vec6<double> xi = tse3gnc::se3::log<double>(g0.inverse() * g_one);
  const double err_log =
      (tse3gnc::se3::exp<double>(xi).matrix() - (g0.inverse() * g_one).matrix()).cwiseAbs().maxCoeff();

  std::printf("tse3gnc embedding example: constant twist over %.0f s (%.1f rad of rotation)\n", T,
              T * V.head<3>().norm());
  std::printf("  end position        [%.9f, %.9f, %.9f] m\n", g.t(0), g.t(1), g.t(2));
  std::printf("  closed form         [%.9f, %.9f, %.9f] m\n", g_ref.t(0), g_ref.t(1), g_ref.t(2));
  std::printf("  %d steps vs closed form: %.3g (max abs entry)\n", steps, err_steps);
  std::printf("  one exp vs closed form:      %.3g\n", err_one);
  std::printf("  exp(log(g)) vs g:            %.3g\n", err_log);
  std::printf("  |R^T R - I| after the steps: %.3g\n", orth);

  // Tolerances: round-off accumulates ~ sqrt(steps) * 1e-16 * |r| in the stepped product.
  const bool ok = err_steps < 1e-8 && err_one < 1e-12 && err_log < 1e-12 && orth < 1e-10;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
