// Closed-loop benchmark: the Bennu 300 s case (30 000 LGVI truth steps, 3 000 UKF steps) end to end.
#include <cmath>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/sim/closed_loop.hpp"

using namespace tse3gnc;

int main() {
  using Field = gravity::Model<double>;
  using V12 = filter::Vec12<double>;
  const double d = M_PI / 180.0;
  sim::ClosedLoopConfig<Field> c;
  c.body.mass = 60.0;
  c.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  c.truth_body = c.body;
  c.field = gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5);
  c.truth_field = c.field;
  c.spin_rate = 2 * M_PI / (4.296 * 3600);
  c.surface_semi_axes = Vec3<double>(282.5, 267.5, 254.0);
  c.stop_on_collision = false;  // Table 2 as printed (the path crosses the body: flagged, not stopped)
  c.x0.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * d);
  c.x0.r = Vec3<double>(1600, -1300, -1000);
  c.x0.v = c.x0.R.transpose() * (std::sqrt(5.2 / c.x0.r.norm()) * Vec3<double>(0.3, 1, 0.1));
  c.x0.omega = Vec3<double>(115, 60, 96) * d;
  V12 R, Q;
  R << Vec3<double>::Constant(28.65 * d), Vec3<double>::Constant(100), Vec3<double>::Constant(11.5 * d),
      Vec3<double>::Constant(200);
  Q << Vec3<double>::Constant(0.0572 * d), Vec3<double>::Constant(1), Vec3<double>::Constant(0.573 * d),
      Vec3<double>::Constant(10);
  c.R_sigma = R;
  c.P0_sigma = R;
  c.Q_sigma = Q;
  guidance::Hover<double> h;
  h.point = Vec3<double>(-1500, 1000, 500);
  h.spin_rate = c.spin_rate;
  h.attitude = so3::exp<double>(Vec3<double>(30, 20, 10) * d);
  c.guidance = h;
  c.gains.kappa = 0.001;
  c.gains.k11 = 0.2;
  c.gains.k12 = 1.0;
  c.gains.k21 = 1.0;
  c.gains.k22 = 0.1;
  for (const auto nav : {sim::Nav::estimate, sim::Nav::truth}) {
    double best = 1e9;
    for (int rep = 0; rep < 7; ++rep) {
      c.nav = nav;
      c.seed = static_cast<std::uint64_t>(rep);
      sim::ClosedLoop<Field> loop(c);
      loop.advance(loop.steps_total());
      best = std::min(best, loop.wall_seconds());
      bench::keep(loop.record().estimate.back().r(0));
    }
    bench::report(
        nav == sim::Nav::estimate ? "closed_loop_bennu_300s_ukf" : "closed_loop_bennu_300s_truth_nav",
        best * 1e3, "ms");
  }
  return 0;
}
