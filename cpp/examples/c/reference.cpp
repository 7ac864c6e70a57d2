// The C++ closed loop (tse3gnc::sim::ClosedLoop) on the same Bennu hover as main.c, built from the same C
// configuration numbers (bennu.h) by its own mapping to the C++ config; writes the summary figures that
// tse3gnc_c_example compares against (argv[1]). The loop's field type is the one the C configuration
// selects (Degree2), not the runtime-selected gravity::Model: the same arithmetic, and a compile of this
// reference under the sanitizers (embed.c_example) instantiates one field instead of five.
#include <cmath>
#include <cstdio>

extern "C" {
#include "bennu.h"
}

#include <tse3gnc/dynamics/gravity/degree2.hpp>
#include <tse3gnc/sim/closed_loop.hpp>

int main(int argc, char** argv) {
  using namespace tse3gnc;
  using Field = gravity::Degree2<double>;
  tse3gnc_sim_config s;
  bennu_sim_config(&s);
  tse3gnc_state x0;
  bennu_x0(&x0);
  tse3gnc_config c;
  bennu_loop_config(&c, &x0);  // (the initial estimate is drawn inside the C++ loop)
  auto M3 = [](const double* p) { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p); };
  auto V3 = [](const double* p) { return Vec3<double>(p[0], p[1], p[2]); };
  auto V12 = [](const double* p) { return Eigen::Map<const filter::Vec12<double>>(p); };
  sim::ClosedLoopConfig<Field> cfg;
  cfg.body.mass = c.spacecraft.mass;
  cfg.body.J = M3(c.spacecraft.inertia);
  cfg.truth_body = cfg.body;
  if (c.body.field != TSE3GNC_FIELD_DEGREE2) {
    std::fprintf(stderr, "this reference flies the degree-2 field of bennu.h\n");
    return 1;
  }
  cfg.field = Field(c.body.mu, c.body.c20, c.body.c22, c.body.r_ref);
  cfg.truth_field = cfg.field;
  cfg.spin_rate = c.body.spin_rate;
  cfg.x0.R = M3(x0.R);
  cfg.x0.r = V3(x0.r);
  cfg.x0.omega = V3(x0.omega);
  cfg.x0.v = V3(x0.v);
  cfg.duration = BENNU_DURATION;
  cfg.truth_dt = s.truth_dt;
  cfg.filter_dt = c.dt;
  cfg.R_sigma = V12(c.R_sigma);
  cfg.P0_sigma = V12(c.P0_sigma);
  cfg.Q_sigma = V12(c.Q_sigma);
  guidance::Hover<double> h;
  h.point = V3(c.hover_point);
  h.spin_rate = c.body.spin_rate;
  h.attitude = M3(c.hover_attitude);
  cfg.guidance = h;
  cfg.gains.kappa = c.kappa;
  cfg.gains.k11 = c.k11;
  cfg.gains.k12 = c.k12;
  cfg.gains.k21 = c.k21;
  cfg.gains.k22 = c.k22;
  cfg.seed = s.seed;
  sim::ClosedLoop<Field> loop(cfg);
  loop.advance(loop.steps_total());
  if (loop.termination() != sim::Termination::completed) {
    std::fprintf(stderr, "the C++ loop ended early: %s\n", sim::to_string(loop.termination()));
    return 1;
  }
  const auto& r = loop.record();
  bennu_summary sum{};
  for (int i = 0; i < loop.samples(); ++i) {
    const State<double>&xt = r.truth[i], &xe = r.estimate[i];
    const double tr = xt.R.cwiseProduct(xe.R).sum();  // trace(R_true^T R_est)
    const double att = std::acos(std::fmin(1.0, std::fmax(-1.0, (tr - 1) / 2)));
    bennu_accumulate(&sum, r.t[i], xt.r.data(), xe.r.data(), att, r.track_dist[i], r.nees[i], r.nis[i],
                     r.u[i].data());
  }
  std::printf("Bennu hover, %.0f s, C++ closed loop:\n", BENNU_DURATION);
  bennu_print(stdout, &sum, loop.samples());
  if (argc > 1) {
    FILE* f = std::fopen(argv[1], "w");
    if (!f) return 1;
    bennu_print(f, &sum, loop.samples());
    std::fclose(f);
  }
  return 0;
}
