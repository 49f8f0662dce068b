/* winkrock: measured free-vibration records (issue 5, MODEL.md section 6).
 *
 * A record is a table of channels sampled at common times: time, the top
 * horizontal displacement or the rotation, optional bottom-edge LED vertical
 * displacements and a tendon force.  It is read from CSV (header
 * "name [unit]", as winkrock itself writes) or from a MATLAB .mat file
 * (libmatio: one numeric vector per channel), converted to the case's unit
 * system, then prepared for analysis:
 *
 *  1. release: records start at rest at the imposed drift.  The noise level
 *     sigma is the median absolute deviation of the first-differences of the
 *     leading quiet stretch; the motion starts where theta leaves the rest
 *     value by more than 6 sigma (and 2% of it).  Released from rest, theta
 *     first moves as theta0 + 1/2 a (t - t_r)^2, so sqrt|theta - theta0| is
 *     linear in t; a least-squares line through it over the samples until
 *     theta has moved 15% of theta0 puts t_r at its zero.  Times are shifted
 *     so that t = 0 is the release.
 *  2. offset: a rocking column comes to rest upright, so the mean of the
 *     record's quiet tail (the last 5% of samples, when their spread is below
 *     2% of the release amplitude) is a sensor offset and is subtracted; when
 *     that spread is also below 5 sigma the tail is at rest (offset_at_rest)
 *     and the offset known to the noise, otherwise diagnose keeps fitting it.
 *  3. rotation from top displacement: rigid rotation about the corner the
 *     column rocks on, u = -H sin(theta) - sign(theta) b (1 - cos(theta))
 *     (the model's top_disp of a rigid column on a rigid base), inverted by
 *     Newton's method.
 *  4. velocity and acceleration: Savitzky-Golay least-squares polynomials
 *     (order 2 or 3 over a centred window of 2m+1 samples, one-sided at the
 *     ends), the smoothing differentiator the thesis used for its phase
 *     diagrams (section 3.6.2).
 *
 * Errors name the file, the line or the column (WR_ERR_IO unreadable,
 * WR_ERR_DATA malformed: missing column, NaN, non-monotonic time, a gap of
 * more than 3 sampling intervals, unknown unit). */
#ifndef WINKROCK_RECORD_H
#define WINKROCK_RECORD_H

#include <stddef.h>

#include "winkrock/model.h"
#include "winkrock/table.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_RECORD_MAX_LEDS 16

/* Which channel is which.  Names are matched case-insensitively against the
 * column names without their unit; NULL/empty entries take the defaults:
 * time "t" or "time"; theta "theta" or "rotation"; top "top", "top_disp",
 * "top_dx" or "u_top"; tendon "tendon_force", "tendon1_force" or "F_PT".
 * LEDs: every column called NAME_dy whose NAME is a case sensor marked
 * `bottom: true` (its x gives the position). */
typedef struct wr_record_map {
  const char *time;
  const char *theta;
  const char *top;
  const char *tendon;
} wr_record_map;

typedef struct wr_record_opts {
  int detect_release;  /* find the release and shift t (default 1) */
  int remove_offset;   /* subtract the quiet tail's mean (default 1) */
  int sg_half_window;  /* m: window 2m+1 samples (default 3) */
  int sg_order;        /* 2 or 3 (default 2) */
  double duration;     /* keep at most this long after release [s]; <= 0: all */
} wr_record_opts;
wr_record_opts wr_default_record_opts(void);

typedef struct wr_record {
  size_t n;
  double *t;          /* [s] from release */
  double *theta;      /* [rad] */
  double *theta_dot;  /* [rad/s], Savitzky-Golay */
  double *theta_ddot; /* [rad/s^2], Savitzky-Golay */
  double *tendon;     /* [F] or NULL */
  int n_leds;
  double led_x[WR_RECORD_MAX_LEDS];     /* body-frame positions [L] */
  char led_name[WR_RECORD_MAX_LEDS][24];
  double *led_dy[WR_RECORD_MAX_LEDS];   /* vertical displacement from rest [L] */
  /* what preparation found */
  double t_release_raw;  /* release instant on the file's clock [s] */
  double offset;         /* subtracted from theta [rad] */
  int offset_removed;    /* the quiet tail gave the offset (else it is unknown: 0 was used) */
  int offset_at_rest;    /* ... and that tail was at rest to the sensor's noise (spread < 5
                            sigma); a tail still rocking by a fraction of a milliradian gives
                            a biased mean, which diagnose treats as an unknown offset */
  double noise;          /* sigma of theta's sample noise [rad] */
  double tendon_noise;   /* sigma of the tendon channel's sample noise over the rest before
                            the release [F] (NaN: no channel or no rest) */
  double led_noise;      /* sigma of the LED channels' sample noise, pooled over their first
                            differences in the rest before the release [L] (NaN: no LEDs or
                            no rest) */
  double rest_drift;     /* slope of theta over the rest before the release [rad/s] */
  int noise_from_tail;   /* the noise pools the rest before the release with the record's quiet
                            tail (else it is the rest's alone) */
  double theta0;         /* theta at release [rad] */
  double dt;             /* median sampling interval [s] */
  int from_top;          /* theta came from the top displacement */
  char source[256];
  /* Which samples a fit scores (not owned; NULL: all).  A copy of a record
   * with a mask is a fold of it: the held-out checks of diagnose fit on one
   * fold and score on the other (wr_record_fold). */
  const unsigned char *mask;
} wr_record;

/* Read a record (CSV, or .mat by its extension) and prepare it.  `def` gives
 * the unit system, H, b and the LED positions.  `out` must be freed with
 * wr_record_free, also after an error. */
wr_status wr_record_read(const char *path, const wr_model_def *def, const wr_record_map *map,
                         const wr_record_opts *opts, wr_record *out, wr_error *err);

/* The same from an in-memory table (columns "name" with units; used for
 * model output and by the tests). */
wr_status wr_record_from_table(const wr_table *tab, const char *label, const wr_model_def *def,
                               const wr_record_map *map, const wr_record_opts *opts,
                               wr_record *out, wr_error *err);

void wr_record_free(wr_record *r);

/* A fold of a record: a shallow copy (it shares the samples) whose mask is
 * `mask` (n entries, 1 = scored).  Free nothing: the original owns the data. */
wr_record wr_record_fold(const wr_record *rec, const unsigned char *mask);

/* Savitzky-Golay derivative of order `deriv` (0, 1, 2) of y sampled at
 * uniform spacing dt: least-squares polynomial of `order` over 2m+1 points
 * (one-sided windows at the ends).  Exact for polynomials of degree <= order.
 * Returns WR_ERR_INPUT for bad arguments (n < 2m+1, order >= 2m+1). */
wr_status wr_savgol(const double *y, size_t n, double dt, int m, int order, int deriv,
                    double *out, wr_error *err);

/* theta of a rigid column whose point at body-frame height y_s (on the
 * axis) moved horizontally by u, rocking on corners at +-b. */
double wr_theta_from_top(double u, double y_s, double b);

/* Unit factor to the case's system: value_in_case = value * factor.  Knows
 * s, ms; rad, deg, mrad; in, mm, cm, m, ft; kip, lb, lbf, N, kN; "1", "" (no
 * unit).  Returns 0 for an unknown or mismatched dimension. kind: 'T' time,
 * 'A' angle, 'L' length, 'F' force. */
int wr_unit_factor(const char *unit, char kind, wr_unit_system sys, double *factor);

/* A CSV file (libcsv) as a table: a header "name [unit]" per column, '#'
 * comment lines and blank lines skipped.  Errors name the file and line. */
wr_status wr_csv_read_table(const char *path, wr_table *tab, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
