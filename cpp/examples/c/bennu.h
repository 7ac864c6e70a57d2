/* The Bennu hover of the paper's Table 2 (docs/design.md section 9 values; the hover point on the start's side)
 * as tse3gnc C configurations, and the summary figures both example programs print. Pure C99. */
#ifndef TSE3GNC_EXAMPLE_BENNU_H
#define TSE3GNC_EXAMPLE_BENNU_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <tse3gnc/c/tse3gnc.h>

#define BENNU_DURATION 120.0
#define BENNU_DT 0.1
#define BENNU_TRUTH_DT 0.01
#define BENNU_SEED 7u

static const double kPi = 3.14159265358979323846;

/* R = exp(hat(w)) (Rodrigues), row-major. */
static void bennu_rotation(const double w[3], double R[9]) {
  const double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double e[3] = {w[0] / th, w[1] / th, w[2] / th};
  const double s = sin(th), c = 1 - cos(th);
  const double K[9] = {0, -e[2], e[1], e[2], 0, -e[0], -e[1], e[0], 0};
  int i, j, k;
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) {
      double kk = 0;
      for (k = 0; k < 3; ++k) kk += K[3 * i + k] * K[3 * k + j];
      R[3 * i + j] = (i == j ? 1.0 : 0.0) + s * K[3 * i + j] + c * kk;
    }
}

static void bennu_sigmas(double s[12], double th, double r, double w, double v) {
  int i;
  for (i = 0; i < 3; ++i) {
    s[i] = th;
    s[3 + i] = r;
    s[6 + i] = w;
    s[9 + i] = v;
  }
}

static void bennu_common(tse3gnc_small_body* body, tse3gnc_spacecraft* sc) {
  memset(body, 0, sizeof *body);
  body->field = TSE3GNC_FIELD_DEGREE2;
  body->mu = 5.2;
  body->c20 = -0.0279809;
  body->c22 = 0.0051688;
  body->r_ref = 282.5;
  body->spin_rate = 2 * kPi / (4.296 * 3600);
  memset(sc, 0, sizeof *sc);
  sc->mass = 60.0;
  sc->inertia[0] = 4.97;
  sc->inertia[4] = 6.16;
  sc->inertia[8] = 8.37;
}

/* The true initial state: Theta0 = (-30, -25, 18) deg, r0, v0 = sqrt(mu/|r0|) (0.3, 1, 0.1) in N (in S). */
static void bennu_x0(tse3gnc_state* x) {
  const double deg = kPi / 180;
  const double th[3] = {-30 * deg, -25 * deg, 18 * deg};
  const double vn[3] = {0.3, 1, 0.1};
  double vc;
  int i, j;
  memset(x, 0, sizeof *x);
  bennu_rotation(th, x->R);
  x->r[0] = 1600;
  x->r[1] = -1300;
  x->r[2] = -1000;
  vc = sqrt(5.2 / sqrt(x->r[0] * x->r[0] + x->r[1] * x->r[1] + x->r[2] * x->r[2]));
  for (i = 0; i < 3; ++i) { /* v_S = R^T v_N */
    x->v[i] = 0;
    for (j = 0; j < 3; ++j) x->v[i] += x->R[3 * j + i] * vc * vn[j];
  }
  x->omega[0] = 115 * deg;
  x->omega[1] = 60 * deg;
  x->omega[2] = 96 * deg;
}

static void bennu_sim_config(tse3gnc_sim_config* s) {
  const double deg = kPi / 180;
  memset(s, 0, sizeof *s);
  bennu_common(&s->body, &s->spacecraft);
  bennu_x0(&s->x0);
  s->truth_dt = BENNU_TRUTH_DT;
  s->dt = BENNU_DT;
  s->measurement = TSE3GNC_MEASURE_POSE;
  bennu_sigmas(s->R_sigma, 28.65 * deg, 100, 11.5 * deg, 200);
  memcpy(s->P0_sigma, s->R_sigma, sizeof s->P0_sigma);
  bennu_sigmas(s->Q_sigma, 0.0572 * deg, 1, 0.573 * deg, 10);
  s->seed = BENNU_SEED;
}

static void bennu_loop_config(tse3gnc_config* c, const tse3gnc_state* x0_hat) {
  const double deg = kPi / 180;
  const double att[3] = {30 * deg, 20 * deg, 10 * deg};
  tse3gnc_config_default(c);
  bennu_common(&c->body, &c->spacecraft);
  c->dt = BENNU_DT;
  c->x0 = *x0_hat;
  bennu_sigmas(c->R_sigma, 28.65 * deg, 100, 11.5 * deg, 200);
  memcpy(c->P0_sigma, c->R_sigma, sizeof c->P0_sigma);
  bennu_sigmas(c->Q_sigma, 0.0572 * deg, 1, 0.573 * deg, 10);
  c->hover_point[0] = 1500;
  c->hover_point[1] = -1000;
  c->hover_point[2] = 500;
  c->hover_frame = TSE3GNC_HOVER_BODY_FRAME;
  bennu_rotation(att, c->hover_attitude);
  c->kappa = 0.001;
  c->k11 = 0.2;
  c->k12 = 1.0;
  c->k21 = 1.0;
  c->k22 = 0.1;
}

/* The summary figures, accumulated per sample: both programs feed the same quantities. */
#define BENNU_FIGURES 8
static const char* const kFigureNames[BENNU_FIGURES] = {
    "final_position_error_m", "final_attitude_error_deg", "final_tracking_m", "rms_tracking_last_half_m",
    "mean_nees",              "mean_nis",                 "final_force_N",    "final_torque_Nm"};

typedef struct bennu_summary {
  double sum_nees, sum_nis, sum_track2;
  long n_nees, n_nis, n_track;
  double fig[BENNU_FIGURES];
} bennu_summary;

/* One sample: t, the true and estimated positions, the attitude error angle (rad), the tracking distance,
 * NEES, NIS (NaN without an update) and the wrench. */
static void bennu_accumulate(bennu_summary* s, double t, const double r_true[3], const double r_est[3],
                             double att_err, double track, double nees, double nis, const double u[6]) {
  const double d[3] = {r_true[0] - r_est[0], r_true[1] - r_est[1], r_true[2] - r_est[2]};
  if (isfinite(nees)) s->sum_nees += nees, ++s->n_nees;
  if (isfinite(nis)) s->sum_nis += nis, ++s->n_nis;
  if (t >= BENNU_DURATION / 2) s->sum_track2 += track * track, ++s->n_track;
  s->fig[0] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  s->fig[1] = att_err * 180 / kPi;
  s->fig[2] = track;
  s->fig[3] = s->n_track ? sqrt(s->sum_track2 / s->n_track) : 0;
  s->fig[4] = s->n_nees ? s->sum_nees / s->n_nees : 0;
  s->fig[5] = s->n_nis ? s->sum_nis / s->n_nis : 0;
  s->fig[6] = sqrt(u[3] * u[3] + u[4] * u[4] + u[5] * u[5]);
  s->fig[7] = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
}

static void bennu_print(FILE* f, const bennu_summary* s, long samples) {
  int i;
  fprintf(f, "samples %ld\n", samples);
  for (i = 0; i < BENNU_FIGURES; ++i) fprintf(f, "%s %.17g\n", kFigureNames[i], s->fig[i]);
}

#endif /* TSE3GNC_EXAMPLE_BENNU_H */
