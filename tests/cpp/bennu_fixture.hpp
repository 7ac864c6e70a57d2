// The Bennu hover of the paper's Table 2 (docs/design.md section 9 values, hover point on the start's side),
// as a closed-loop configuration for the embedded-build tests (test_no_exceptions, test_float, the C
// interface test). The same numbers as test_closed_loop.cpp's bennu().
#pragma once

#include <cmath>

#include "tse3gnc/sim/closed_loop.hpp"

namespace tse3gnc_test {

inline tse3gnc::filter::Vec12<double> bennu_sigma(double th, double r, double w, double v) {
  tse3gnc::filter::Vec12<double> s;
  s << tse3gnc::Vec3<double>::Constant(th), tse3gnc::Vec3<double>::Constant(r),
      tse3gnc::Vec3<double>::Constant(w), tse3gnc::Vec3<double>::Constant(v);
  return s;
}

template <class Field>
tse3gnc::sim::ClosedLoopConfig<Field> bennu_hover(double duration, const Field& field) {
  using namespace tse3gnc;
  constexpr double kDeg = M_PI / 180.0;
  sim::ClosedLoopConfig<Field> c;
  c.body.mass = 60.0;
  c.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  c.truth_body = c.body;
  c.field = field;
  c.truth_field = c.field;
  c.spin_rate = 2 * M_PI / (4.296 * 3600);
  c.surface_semi_axes = Vec3<double>(282.5, 267.5, 254.0);
  c.x0.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * kDeg);
  c.x0.r = Vec3<double>(1600, -1300, -1000);
  c.x0.v = c.x0.R.transpose() * (std::sqrt(5.2 / c.x0.r.norm()) * Vec3<double>(0.3, 1, 0.1));
  c.x0.omega = Vec3<double>(115, 60, 96) * kDeg;
  c.duration = duration;
  c.R_sigma = bennu_sigma(28.65 * kDeg, 100, 11.5 * kDeg, 200);
  c.P0_sigma = c.R_sigma;
  c.Q_sigma = bennu_sigma(0.0572 * kDeg, 1, 0.573 * kDeg, 10);
  guidance::Hover<double> h;
  h.point = Vec3<double>(1500, -1000, 500);
  h.spin_rate = c.spin_rate;
  h.attitude = so3::exp<double>(Vec3<double>(30, 20, 10) * kDeg);
  c.guidance = h;
  c.gains.kappa = 0.001;
  c.gains.k11 = 0.2;
  c.gains.k12 = 1.0;
  c.gains.k21 = 1.0;
  c.gains.k22 = 0.1;
  c.seed = 7;
  return c;
}

}  // namespace tse3gnc_test
