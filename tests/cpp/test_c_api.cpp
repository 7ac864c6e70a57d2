// The C interface (tse3gnc/c/tse3gnc.h, library tse3gnc::c) against the C++ closed loop: the same Bennu hover
// run sample by sample through tse3gnc_sim_* + tse3gnc_loop_step reproduces sim::ClosedLoop's record; init
// and steps allocate nothing (test_alloc_counter.hpp); bad configurations and buffers are reported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bennu_fixture.hpp"
#include "test_alloc_counter.hpp"
#include "tse3gnc/c/tse3gnc.h"
#include "tse3gnc/dynamics/gravity/model.hpp"

namespace {

using namespace tse3gnc;
using Field = gravity::Model<double>;
using Cfg = sim::ClosedLoopConfig<Field>;

void put_state(const State<double>& x, tse3gnc_state& s) {
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) s.R[3 * a + b] = x.R(a, b);
    s.r[a] = x.r(a);
    s.omega[a] = x.omega(a);
    s.v[a] = x.v(a);
  }
}

/// The C configurations of a Bennu closed-loop configuration (degree-2 field, hover guidance).
void to_c(const Cfg& c, const gravity::Degree2<double>& d2, tse3gnc_sim_config& s, tse3gnc_config& l) {
  std::memset(&s, 0, sizeof s);
  s.body.field = TSE3GNC_FIELD_DEGREE2;
  s.body.mu = d2.mu();
  s.body.c20 = -0.0279809;
  s.body.c22 = 0.0051688;
  s.body.r_ref = 282.5;
  s.body.spin_rate = c.spin_rate;
  s.spacecraft.mass = c.body.mass;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) s.spacecraft.inertia[3 * a + b] = c.body.J(a, b);
  put_state(c.x0, s.x0);
  s.truth_dt = c.truth_dt;
  s.dt = c.filter_dt;
  for (int i = 0; i < 12; ++i) {
    s.P0_sigma[i] = c.P0_sigma(i);
    s.Q_sigma[i] = c.Q_sigma(i);
    s.R_sigma[i] = c.R_sigma(i);
  }
  s.seed = c.seed;
  tse3gnc_config_default(&l);
  l.body = s.body;
  l.spacecraft = s.spacecraft;
  l.dt = c.filter_dt;
  std::memcpy(l.P0_sigma, s.P0_sigma, sizeof l.P0_sigma);
  std::memcpy(l.Q_sigma, s.Q_sigma, sizeof l.Q_sigma);
  std::memcpy(l.R_sigma, s.R_sigma, sizeof l.R_sigma);
  const auto& h = std::get<guidance::Hover<double>>(c.guidance);
  for (int a = 0; a < 3; ++a) {
    l.hover_point[a] = h.point(a);
    for (int b = 0; b < 3; ++b) l.hover_attitude[3 * a + b] = h.attitude(a, b);
  }
  l.k11 = c.gains.k11;
  l.k12 = c.gains.k12;
  l.k21 = c.gains.k21;
  l.k22 = c.gains.k22;
  l.kappa = c.gains.kappa;
}

TEST(CApi, ReproducesTheCppClosedLoopWithoutAllocating) {
  const gravity::Degree2<double> d2(5.2, -0.0279809, 0.0051688, 282.5);
  const Cfg cfg = tse3gnc_test::bennu_hover(30.0, Field(d2));
  sim::ClosedLoop<Field> cpp(cfg);
  cpp.advance(cpp.steps_total());
  ASSERT_EQ(cpp.termination(), sim::Termination::completed);
  const auto& rec = cpp.record();

  tse3gnc_sim_config sc;
  tse3gnc_config lc;
  to_c(cfg, d2, sc, lc);
  std::vector<unsigned char> loop_buf(tse3gnc_loop_size() + 3), sim_buf(tse3gnc_sim_size() + 5);
  const long before = tse3gnc_test::allocations();
  tse3gnc_status st;
  // Odd offsets: the interface aligns inside the buffer.
  tse3gnc_sim* sim = tse3gnc_sim_init(sim_buf.data() + 5, sim_buf.size() - 5, &sc, &st);
  ASSERT_NE(sim, nullptr) << tse3gnc_status_string(st);
  ASSERT_EQ(tse3gnc_sim_initial_estimate(sim, &lc.x0), TSE3GNC_OK);
  tse3gnc_loop* loop = tse3gnc_loop_init(loop_buf.data() + 3, loop_buf.size() - 3, &lc, &st);
  ASSERT_NE(loop, nullptr) << tse3gnc_status_string(st);
  double max_x = 0, max_u = 0, max_nees = 0;
  tse3gnc_output out;
  tse3gnc_state truth;
  double z[12], e[12], nees, t;
  for (int k = 0; k < cpp.samples(); ++k) {
    const int have = tse3gnc_sim_sense(sim, z);
    tse3gnc_loop_step(loop, z, have, &out);
    tse3gnc_sim_truth(sim, &truth, &t);
    tse3gnc_loop_error(loop, &truth, e, &nees);
    const double* xe = &rec.est_state[18 * k];
    for (int i = 0; i < 9; ++i) max_x = std::max(max_x, std::abs(out.estimate.R[i] - xe[i]));
    for (int i = 0; i < 3; ++i) {
      max_x = std::max(max_x, std::abs(out.estimate.r[i] - xe[9 + i]) / 1e3);
      max_x = std::max(max_x, std::abs(out.estimate.omega[i] - xe[12 + i]));
      max_x = std::max(max_x, std::abs(out.estimate.v[i] - xe[15 + i]));
    }
    for (int i = 0; i < 6; ++i) max_u = std::max(max_u, std::abs(out.wrench[i] - rec.u[6 * k + i]));
    max_nees = std::max(max_nees, std::abs(nees - rec.nees[k]) / rec.nees[k]);
    EXPECT_EQ(out.t, rec.t[k]);
    if (k + 1 < cpp.samples()) {
      ASSERT_EQ(tse3gnc_sim_advance(sim, out.wrench), TSE3GNC_OK);
    }
  }
  EXPECT_EQ(tse3gnc_test::allocations() - before, 0);  // init, steps, sensing and truth: no heap
  std::printf("FIGURE c_api_vs_cpp samples %d max_state %.3g max_wrench %.3g max_rel_nees %.3g\n",
              cpp.samples(), max_x, max_u, max_nees);
  EXPECT_LE(max_x, 1e-12);
  EXPECT_LE(max_u, 1e-12);
  EXPECT_LE(max_nees, 1e-9);
  // The covariance: the C++ filter's, row-major, and its diagonal is the reported sigma squared.
  double P[144];
  ASSERT_EQ(tse3gnc_loop_covariance(loop, P), TSE3GNC_OK);
  const auto& Pc = cpp.filter().covariance();
  for (int a = 0; a < 12; ++a) {
    EXPECT_NEAR(std::sqrt(P[13 * a]), out.sigma[a], 1e-12 * out.sigma[a]);
    for (int b = 0; b < 12; ++b) {
      EXPECT_NEAR(P[12 * a + b], Pc(a, b), 1e-9 * std::sqrt(Pc(a, a) * Pc(b, b)));
    }
  }
}

TEST(CApi, ReportsBadInput) {
  tse3gnc_config c;
  tse3gnc_config_default(&c);
  const char* field = nullptr;
  EXPECT_EQ(tse3gnc_config_check(&c, &field), TSE3GNC_OK);
  EXPECT_EQ(field, nullptr);
  c.dt = -1;
  EXPECT_EQ(tse3gnc_config_check(&c, &field), TSE3GNC_INVALID_ARGUMENT);
  EXPECT_STREQ(field, "dt");
  tse3gnc_config_default(&c);
  c.spacecraft.inertia[1] = 0.5;  // not symmetric
  EXPECT_EQ(tse3gnc_config_check(&c, &field), TSE3GNC_INVALID_ARGUMENT);
  EXPECT_STREQ(field, "spacecraft.inertia");
  tse3gnc_config_default(&c);
  c.hover_attitude[0] = 2;
  tse3gnc_config_check(&c, &field);
  EXPECT_STREQ(field, "hover_attitude");
  tse3gnc_config_default(&c);
  c.a[2] = 0.5;
  tse3gnc_config_check(&c, &field);
  EXPECT_NE(std::strstr(field, "a1 > a2 > a3 >= 1"), nullptr);
  tse3gnc_config_default(&c);
  c.R_sigma[4] = NAN;
  tse3gnc_config_check(&c, &field);
  EXPECT_STREQ(field, "R_sigma");
  tse3gnc_config_default(&c);
  c.body.field = 9;
  tse3gnc_config_check(&c, &field);
  EXPECT_STREQ(field, "body.field");

  tse3gnc_config_default(&c);
  std::vector<unsigned char> buf(tse3gnc_loop_size());
  tse3gnc_status st = TSE3GNC_OK;
  EXPECT_EQ(tse3gnc_loop_init(buf.data(), 16, &c, &st), nullptr);
  EXPECT_EQ(st, TSE3GNC_BUFFER_TOO_SMALL);
  EXPECT_EQ(tse3gnc_loop_init(nullptr, buf.size(), &c, &st), nullptr);
  EXPECT_EQ(st, TSE3GNC_NULL_POINTER);
  c.dt = 0;
  EXPECT_EQ(tse3gnc_loop_init(buf.data(), buf.size(), &c, &st), nullptr);
  EXPECT_EQ(st, TSE3GNC_INVALID_ARGUMENT);
  tse3gnc_config_default(&c);
  tse3gnc_loop* loop = tse3gnc_loop_init(buf.data(), buf.size(), &c, &st);
  ASSERT_NE(loop, nullptr);
  tse3gnc_output out;
  EXPECT_EQ(tse3gnc_loop_step(loop, nullptr, 1, &out), TSE3GNC_NULL_POINTER);
  EXPECT_EQ(tse3gnc_loop_step(reinterpret_cast<tse3gnc_loop*>(buf.data() + 1), nullptr, 0, &out),
            TSE3GNC_NULL_POINTER);  // not a loop
  double z[12] = {0};
  z[3] = NAN;
  EXPECT_EQ(tse3gnc_loop_step(loop, z, 1, &out), TSE3GNC_NON_FINITE_INPUT);
  EXPECT_STREQ(tse3gnc_status_string(out.status), "non_finite_input");
  for (double w : out.wrench) EXPECT_TRUE(std::isfinite(w));
  // The version is the CMake project's.
  char v[32];
  const int n = tse3gnc_version_number();
  std::snprintf(v, sizeof v, "%d.%d.%d", n / 10000, n / 100 % 100, n % 100);
  EXPECT_STREQ(tse3gnc_version(), v);
}

}  // namespace
