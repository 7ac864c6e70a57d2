/* A pure C program that flies the Bennu hover through the tse3gnc C interface: the truth simulator gives
 * the sensor outputs, the flight loop (UKF + hover guidance + tracking control) the wrench, in buffers this
 * program owns (static storage: no malloc). It prints the summary figures and, given the C++ closed loop's
 * figures for the same inputs (the file written by tse3gnc_cpp_reference), checks that they agree to
 * round-off (relative 1e-9) and exits non-zero otherwise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bennu.h"

/* Storage for the loop and the simulator, suitably sized at compile time would need the C++ types; a
 * generous static arena, checked against tse3gnc_loop_size() at run time, stands in for a linker section. */
static unsigned char g_loop_buf[1 << 16];
static unsigned char g_sim_buf[1 << 14];

/* Attitude error angle between two rotations (row-major): acos((trace(A^T B) - 1) / 2), clamped. */
static double angle_between(const double A[9], const double B[9]) {
  double tr = 0, c;
  int i;
  for (i = 0; i < 9; ++i) tr += A[i] * B[i];
  c = (tr - 1) / 2;
  c = c > 1 ? 1 : (c < -1 ? -1 : c);
  return acos(c);
}

static int compare(const char* path, const bennu_summary* s, long samples) {
  FILE* f = fopen(path, "r");
  char name[64];
  double ref;
  long n_ref = -1;
  int i, bad = 0, seen = 0;
  if (!f) {
    fprintf(stderr, "cannot open the reference figures '%s'\n", path);
    return 1;
  }
  if (fscanf(f, "samples %ld\n", &n_ref) != 1 || n_ref != samples) {
    fprintf(stderr, "reference: samples %ld, C loop %ld\n", n_ref, samples);
    bad = 1;
  }
  while (fscanf(f, "%63s %lf\n", name, &ref) == 2)
    for (i = 0; i < BENNU_FIGURES; ++i)
      if (strcmp(name, kFigureNames[i]) == 0) {
        const double d = fabs(s->fig[i] - ref), tol = 1e-9 * fabs(ref) + 1e-12;
        printf("  %-26s C %.17g  C++ %.17g  diff %.3g%s\n", name, s->fig[i], ref, d, d <= tol ? "" : "  MISMATCH");
        bad |= !(d <= tol);
        ++seen;
      }
  fclose(f);
  if (seen != BENNU_FIGURES) {
    fprintf(stderr, "reference: %d of %d figures\n", seen, BENNU_FIGURES);
    bad = 1;
  }
  return bad;
}

int main(int argc, char** argv) {
  tse3gnc_sim_config sc;
  tse3gnc_config cfg;
  tse3gnc_state x0_hat, truth;
  tse3gnc_status st;
  tse3gnc_output out;
  bennu_summary sum;
  const char* field = NULL;
  double z[12], e[12], nees, t;
  long k, steps = (long)floor(BENNU_DURATION / BENNU_DT + 1e-9), samples = 0;
  tse3gnc_sim* sim;
  tse3gnc_loop* loop;

  printf("tse3gnc %s (C interface): loop %lu bytes, simulator %lu bytes\n", tse3gnc_version(),
         (unsigned long)tse3gnc_loop_size(), (unsigned long)tse3gnc_sim_size());
  if (tse3gnc_loop_size() > sizeof g_loop_buf || tse3gnc_sim_size() > sizeof g_sim_buf) {
    fprintf(stderr, "static buffers too small\n");
    return 1;
  }
  bennu_sim_config(&sc);
  sim = tse3gnc_sim_init(g_sim_buf, sizeof g_sim_buf, &sc, &st);
  if (!sim) {
    fprintf(stderr, "sim init: %s\n", tse3gnc_status_string(st));
    return 1;
  }
  tse3gnc_sim_initial_estimate(sim, &x0_hat);
  bennu_loop_config(&cfg, &x0_hat);
  if (tse3gnc_config_check(&cfg, &field) != TSE3GNC_OK) {
    fprintf(stderr, "config: bad field %s\n", field ? field : "?");
    return 1;
  }
  loop = tse3gnc_loop_init(g_loop_buf, sizeof g_loop_buf, &cfg, &st);
  if (!loop) {
    fprintf(stderr, "loop init: %s\n", tse3gnc_status_string(st));
    return 1;
  }
  memset(&sum, 0, sizeof sum);
  for (k = 0; k <= steps; ++k) {
    const int have = tse3gnc_sim_sense(sim, z);
    tse3gnc_loop_step(loop, z, have, &out);
    tse3gnc_sim_truth(sim, &truth, &t);
    tse3gnc_loop_error(loop, &truth, e, &nees);
    {
      const double d[3] = {truth.r[0] - out.reference_r[0], truth.r[1] - out.reference_r[1],
                           truth.r[2] - out.reference_r[2]};
      bennu_accumulate(&sum, out.t, truth.r, out.estimate.r, angle_between(truth.R, out.estimate.R),
                       sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), nees, out.nis, out.wrench);
    }
    ++samples;
    if (k < steps && (st = tse3gnc_sim_advance(sim, out.wrench)) != TSE3GNC_OK) {
      fprintf(stderr, "truth failed at t = %g: %s\n", t, tse3gnc_status_string(st));
      return 1;
    }
  }
  printf("Bennu hover, %.0f s at %.0f Hz, through the C interface:\n", BENNU_DURATION, 1 / BENNU_DT);
  bennu_print(stdout, &sum, samples);
  if (argc > 1) {
    const int bad = compare(argv[1], &sum, samples);
    printf("%s\n", bad ? "FAILED: the C loop differs from the C++ loop" : "OK: equal to the C++ loop");
    return bad;
  }
  return 0;
}
