/* tse3gnc C interface (issue 17): the flight loop (UKF on TSE(3), hover guidance, geometric tracking
 * controller) for C frameworks (F Prime, cFS, a bare-metal loop), plus a truth simulator for test harnesses.
 *
 * Memory: the caller owns it. tse3gnc_loop_size() bytes of any alignment, then tse3gnc_loop_init() builds
 * the loop inside that buffer; nothing is allocated anywhere (no malloc, no new), nothing throws, and the
 * buffer needs no release (drop it when done). The same for the simulator (tse3gnc_sim_*).
 * Units and frames: SI; N inertial, B small-body fixed (spinning about z at spin_rate), S spacecraft body.
 * A state is R (S to N, row-major 3x3), r (in N), omega and v (in S). A wrench is [M; F] in S.
 * Sensor output z (12): the measurement model's [Theta; r; omega; v] (pose: so(3) log of R and r in N) or
 * the SE(3) log [xi; omega; v] (se3_log). Conventions: docs/design.md. Library: CMake target tse3gnc::c. */
#ifndef TSE3GNC_C_TSE3GNC_H
#define TSE3GNC_C_TSE3GNC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes: 0-7 are the library's Status (conventions.hpp), >= 100 the interface's own. */
typedef enum tse3gnc_status {
  TSE3GNC_OK = 0,
  TSE3GNC_REPAIRED = 1,          /* a covariance was not positive definite and has been repaired */
  TSE3GNC_REJECTED = 2,          /* the step was rejected; the previous state is kept */
  TSE3GNC_NON_FINITE_INPUT = 3,  /* an input held NaN or Inf; the previous state is kept */
  TSE3GNC_GATED = 4,             /* the measurement failed the chi-square gate and was not used */
  TSE3GNC_INSIDE_BODY = 5,       /* the gravity field was evaluated inside the body */
  TSE3GNC_NOT_CONVERGED = 6,     /* an implicit solve hit its iteration bound */
  TSE3GNC_INVALID_ARGUMENT = 7,  /* a parameter is out of range (the message names it) */
  TSE3GNC_BUFFER_TOO_SMALL = 100,
  TSE3GNC_NULL_POINTER = 101
} tse3gnc_status;

typedef struct tse3gnc_state {
  double R[9]; /* rotation S -> N, row-major */
  double r[3]; /* position in N, m */
  double omega[3]; /* angular velocity in S, rad/s */
  double v[3]; /* velocity in S, m/s */
} tse3gnc_state;

enum { TSE3GNC_FIELD_POINT_MASS = 0, TSE3GNC_FIELD_DEGREE2 = 1, TSE3GNC_FIELD_ELLIPSOID = 2 };
enum { TSE3GNC_MEASURE_POSE = 0, TSE3GNC_MEASURE_SE3_LOG = 1 };
enum { TSE3GNC_PROPAGATE_LGVI = 0, TSE3GNC_PROPAGATE_RKMK4 = 1 };
enum { TSE3GNC_HOVER_BODY_FRAME = 0, TSE3GNC_HOVER_INERTIAL_FRAME = 1 };
enum { TSE3GNC_TRANSLATION_INERTIAL = 0, TSE3GNC_TRANSLATION_LITERAL = 1, TSE3GNC_TRANSLATION_BODY = 2 };

/* The small body: its gravity field (in B) and spin. */
typedef struct tse3gnc_small_body {
  int field;            /* TSE3GNC_FIELD_* */
  double mu;            /* GM, m^3/s^2 */
  double c20, c22;      /* degree 2 (unnormalized, dimensionless) */
  double r_ref;         /* degree 2 reference radius, m */
  double semi_axes[3];  /* ellipsoid a >= b >= c, m */
  double spin_rate;     /* rad/s about z */
} tse3gnc_small_body;

/* The spacecraft: mass and inertia J about the centre of mass, in S (row-major, symmetric positive). */
typedef struct tse3gnc_spacecraft {
  double mass;
  double inertia[9];
} tse3gnc_spacecraft;

typedef struct tse3gnc_config {
  tse3gnc_small_body body; /* the nominal models the filter and controller use */
  tse3gnc_spacecraft spacecraft;
  double dt;        /* filter, guidance and control step, s (the wrench is held over it) */
  int measurement;  /* TSE3GNC_MEASURE_* */
  int propagator;   /* TSE3GNC_PROPAGATE_* (filter prediction) */
  int substeps;     /* propagator steps per dt, >= 1 */
  tse3gnc_state x0; /* initial estimate */
  double P0_sigma[12], Q_sigma[12], R_sigma[12]; /* initial, process (per step) and sensor std deviations */
  double bias[12];           /* known sensor bias, modelled by the filter */
  double gate_probability;   /* chi-square gate (0: off) */
  double hover_point[3];     /* in B (body frame) or N */
  int hover_frame;           /* TSE3GNC_HOVER_* */
  double hover_attitude[9];  /* reference attitude S_ref -> N, row-major */
  double k11, k12, k21, k22, kappa; /* tracking gains (positive) */
  double a[3];                      /* Morse weights a1 > a2 > a3 >= 1 */
  int translation_frame;            /* TSE3GNC_TRANSLATION_* */
  int gravity_compensation, feedforward; /* 0/1 */
  double max_force, max_torque;          /* saturation by norm, N and N m (<= 0: none) */
} tse3gnc_config;

typedef struct tse3gnc_output {
  double wrench[6];       /* [M; F] in S, to apply until the next step */
  tse3gnc_state estimate; /* after this step's update */
  double sigma[12];       /* sqrt of the covariance diagonal (filter error coordinates) */
  double reference_r[3];  /* the guidance position, in N */
  double nis;             /* normalized innovation squared of the update (NaN without one) */
  double t;               /* time of this step, s */
  int status;             /* tse3gnc_status of the filter's predict/update */
} tse3gnc_output;

typedef struct tse3gnc_loop tse3gnc_loop;

/* Version: "major.minor.patch" and major * 10000 + minor * 100 + patch. */
const char* tse3gnc_version(void);
int tse3gnc_version_number(void);
const char* tse3gnc_status_string(int status);

/* Defaults: the library's defaults (unit spacecraft, point mass mu = 1, dt = 0.1 s, RK4, pose sensor, unit
 * sigmas, the paper's gains, no saturation); set the fields you need after this call. */
void tse3gnc_config_default(tse3gnc_config* cfg);
/* Checks a configuration; returns TSE3GNC_OK or TSE3GNC_INVALID_ARGUMENT, with the offending field in
 * *field (a static string, or NULL) when field is not NULL. */
tse3gnc_status tse3gnc_config_check(const tse3gnc_config* cfg, const char** field);

/* Bytes the caller provides for one loop (any alignment; the loop aligns itself inside). */
size_t tse3gnc_loop_size(void);
/* Builds a loop in buffer[0, size); returns it, or NULL with *status (if given) saying why. */
tse3gnc_loop* tse3gnc_loop_init(void* buffer, size_t size, const tse3gnc_config* cfg, tse3gnc_status* status);
/* One step at time k dt: predict over the last step with the wrench held (from the second step on), update
 * with z if z_valid, then guidance and control. Returns out->status; on TSE3GNC_NULL_POINTER out is
 * untouched. A non-finite wrench is never commanded (zeros instead). */
tse3gnc_status tse3gnc_loop_step(tse3gnc_loop* loop, const double z[12], int z_valid, tse3gnc_output* out);
/* The filter's covariance (12 x 12, row-major) in its error coordinates. */
tse3gnc_status tse3gnc_loop_covariance(const tse3gnc_loop* loop, double P[144]);
/* For test harnesses: the estimate's error against a true state, in the filter's error coordinates, and its
 * NEES e^T P^-1 e (NaN if P is not positive definite). */
tse3gnc_status tse3gnc_loop_error(const tse3gnc_loop* loop, const tse3gnc_state* truth, double e[12],
                                  double* nees);

/* ---- Truth simulator for test harnesses: the C++ closed loop's truth (LGVI at truth_dt with the true
 * field) and sensor (measurement model + Gaussian noise), with its random streams, so that a C loop of
 * init/initial_estimate/(sense, loop_step, advance)* reproduces sim::ClosedLoop for the same seed. */
typedef struct tse3gnc_sim_config {
  tse3gnc_small_body body; /* the true small body */
  tse3gnc_spacecraft spacecraft;
  tse3gnc_state x0; /* true initial state */
  double truth_dt, dt; /* truth step and sensor (= filter) step, s; dt a multiple of truth_dt */
  int measurement;
  double P0_sigma[12]; /* the initial estimate is drawn from N(x0, P0) */
  double Q_sigma[12];  /* process noise on the truth once per step, if truth_process_noise */
  int truth_process_noise;
  double R_sigma[12], bias[12]; /* sensor noise and bias */
  uint64_t seed;
} tse3gnc_sim_config;

typedef struct tse3gnc_sim tse3gnc_sim;

size_t tse3gnc_sim_size(void);
tse3gnc_sim* tse3gnc_sim_init(void* buffer, size_t size, const tse3gnc_sim_config* cfg, tse3gnc_status* status);
/* The initial estimate x0 (+) N(0, P0) (call once, right after init, as the C++ loop draws it first). */
tse3gnc_status tse3gnc_sim_initial_estimate(tse3gnc_sim* sim, tse3gnc_state* x0_hat);
/* The sensor output at the current time; returns 1 (a measurement), 0 on a null pointer. */
int tse3gnc_sim_sense(tse3gnc_sim* sim, double z[12]);
/* Propagates the truth over dt under the wrench (held); TSE3GNC_OK or why not. */
tse3gnc_status tse3gnc_sim_advance(tse3gnc_sim* sim, const double wrench[6]);
/* The true state and time. */
tse3gnc_status tse3gnc_sim_truth(const tse3gnc_sim* sim, tse3gnc_state* x, double* t);

#ifdef __cplusplus
}
#endif

#endif /* TSE3GNC_C_TSE3GNC_H */
