/* winkrock: ground motion (issue 14; docs/ground.md).
 *
 * A horizontal and an optional vertical ground acceleration, each a sampled
 * record (a PEER .AT2 file or a CSV of t, a) or an analytic pulse, with a
 * scale, a start time and a sign.  The Winkler model is written in the
 * foundation's frame, which moves with the ground: the body feels the
 * inertial load -m a_g(t) on every mass, i.e. gravity g - a_g(t); the
 * springs, dashpots, friction and tendons see the relative motion. */
#ifndef WINKROCK_GROUND_H
#define WINKROCK_GROUND_H

#include <stddef.h>

#include "winkrock/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { WR_MOTION_NONE = 0, WR_MOTION_SAMPLES, WR_MOTION_PULSE } wr_motion_kind;
typedef enum { WR_PULSE_ONE_SINE = 0, WR_PULSE_ONE_COSINE, WR_PULSE_RICKER, WR_PULSE_MP } wr_pulse_shape;

typedef struct wr_motion_def {
  wr_motion_kind kind;
  /* samples: a[i] at start + i dt [L/s^2] (owned by whoever filled them: a
   * case keeps them until wr_case_free; wr_model_create copies them) */
  const double *a;
  size_t n;
  double dt;
  /* pulse: a_p [L/s^2], f_p [Hz]; one-sine a_p sin(2 pi f_p t'),
   * one-cosine a_p cos(2 pi f_p t') for `cycles` periods from the start;
   * Ricker a_p (1 - 2 u^2) exp(-u^2), u = pi f_p (t' - 1/f_p), over 2/f_p */
  wr_pulse_shape shape;
  double amplitude, frequency, cycles;
  /* Mavroeidis & Papageorgiou (2003, BSSA 93(3), Eq 1): the ground velocity
   *   v = (A/2) [1 + cos(2 pi f_p tau / gamma)] cos(2 pi f_p tau + nu),
   *   tau = t' - gamma / (2 f_p), over 0 <= t' <= gamma / f_p,
   * its derivative the acceleration; A = a_p / (2 pi f_p), so that a_p is the
   * acceleration amplitude of the harmonic inside the envelope (gamma > 1,
   * nu [rad]) */
  double gamma, phase;
  double scale;   /* multiplies the record or pulse (default 1) */
  double start;   /* time of its first sample / its onset [s] (default 0) */
  double sign;    /* +1 or -1 */
  /* or a file, read when the model is created (then a/n/dt are ignored):
   * a PEER .AT2 record (g) or a CSV of t [s], a [g or L/s^2] at uniform steps */
  char path[512];
  int csv;          /* the file is a CSV */
  double to_accel;  /* the file's acceleration unit in L/s^2 (g for .AT2, g or 1 for CSV) */
} wr_motion_def;

typedef struct wr_ground_def {
  wr_motion_def h, v; /* horizontal (foundation x), vertical (up positive) */
} wr_ground_def;

wr_motion_def wr_default_motion_def(void);

/* the ground's acceleration at t [L/s^2] (0 before the start and after the end;
 * samples interpolated linearly) */
double wr_motion_acc(const wr_motion_def *m, double t);
/* the time its last sample or the pulse ends [s] (0 for none) */
double wr_motion_end(const wr_motion_def *m);

/* Read a PEER strong-motion record: 3 header lines, a line with NPTS and DT
 * (both the "NPTS= n, DT= dt SEC" variants), then the accelerations in g.
 * *a (malloc'd, the caller frees) gets the n values in g.  Errors name the
 * file and the line: a missing NPTS or DT, a value that is not a number, a
 * count that differs from NPTS. */
wr_status wr_at2_read(const char *path, double **a, size_t *n, double *dt, wr_error *err);

/* A motion with its samples in memory: *out = *in with a file read (.AT2 or
 * CSV) or the caller's samples copied, in L/s^2, into *owned (the caller
 * frees it; NULL for a pulse or none).  Errors name `field` (".record",
 * ".csv"). */
wr_status wr_motion_load(const wr_motion_def *in, const char *field, wr_motion_def *out, double **owned,
                         wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
