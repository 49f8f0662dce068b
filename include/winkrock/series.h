/* winkrock: analysis of a rocking time series theta(t).
 *
 * One code path for model output and measured records (MODEL.md section 3):
 * zero crossings are impacts, extremes between crossings are peaks, and
 * each impact gets approach and departure angular velocities, a COR
 * (Eq 3-4 / 2-14) and an impact energy loss dK (Eq 3-15).
 *
 * Definitions used here:
 *  - impact: a sign change of theta.  Crossing time by linear interpolation
 *    between the last sample of one sign and the first of the other; when
 *    samples exactly equal to 0 lie between them, the mean of the first and
 *    last such sample times (the rigid models write two rows with theta = 0
 *    at each impact: before and after the velocity jump).
 *  - peak: the sample of largest |theta| between consecutive crossings (the
 *    first segment starts at the first sample), refined by a parabola
 *    through it and its two neighbours.  A segment after the last crossing
 *    contributes a peak only if its extreme is not the last sample (the
 *    motion turned).
 *  - theta_floor: segments whose |peak| < theta_floor are noise; they are
 *    dropped, and same-sign segments separated only by noise merge into one
 *    half cycle.  A crossing then counts as an impact only between two
 *    retained segments of opposite sign (the first raw crossing after the
 *    earlier one's last retained sample).
 *  - approach velocity: the theta_dot sample of largest magnitude from the
 *    preceding peak to the crossing; departure: from the crossing to the
 *    next peak (or the series end).  Zero samples at the crossing are split
 *    between the two windows (first half to the approach, second half to
 *    the departure; a single one goes to both).  Values are signed.
 *  - cor = (depart/approach)^2, dK = 0.5 I_o (approach^2 - depart^2)
 *    (positive for a loss).
 *  - half cycle: a peak followed by a crossing; quarter_period =
 *    t_zero - t_peak (thesis Fig 3-11, "natural" quarter period).
 */
#ifndef WINKROCK_SERIES_H
#define WINKROCK_SERIES_H

#include <stddef.h>

#include "winkrock/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_impact {
  double t;                  /* crossing time [s] */
  double theta_dot_approach; /* signed [rad/s] */
  double theta_dot_depart;   /* signed [rad/s] */
  double cor;                /* (depart/approach)^2; NaN if approach == 0 */
  double dK;                 /* 0.5 I_o (approach^2 - depart^2) [I_o unit / s^2] */
} wr_impact;

typedef struct wr_half_cycle {
  double t_peak;         /* [s] */
  double theta_peak;     /* signed [rad] */
  double t_zero;         /* the following crossing [s] */
  double quarter_period; /* t_zero - t_peak [s] */
} wr_half_cycle;

typedef struct wr_series_summary {
  size_t n_impacts;
  wr_impact *impacts;
  size_t n_half;        /* one per peak followed by a zero crossing */
  wr_half_cycle *half;
  size_t n_peaks;       /* signed extreme between successive crossings (and the start) */
  double *t_peaks;
  double *theta_peaks;
} wr_series_summary;

/* Analyse n samples.  theta_dot may be NULL: it is then estimated by
 * central differences (one-sided at the ends and next to a sign change of
 * theta, so that no difference straddles an impact; neighbours with equal
 * time are skipped).  I_o (finite, >= 0) scales dK; theta_floor (finite, >= 0)
 * is the noise amplitude below which half cycles are ignored.
 *
 * `out` is overwritten (not freed first) and must be released with
 * wr_series_summary_free, also after an error (it is then empty).
 * Errors: WR_ERR_DATA for n < 3, a non-finite sample or decreasing time
 * (message names the sample index; field "t", "theta" or "theta_dot"),
 * WR_ERR_INPUT for bad I_o / theta_floor / NULL pointers, WR_ERR_NOMEM. */
wr_status wr_series_impacts(const double *t, const double *theta,
                            const double *theta_dot, size_t n, double I_o,
                            double theta_floor, wr_series_summary *out,
                            wr_error *err);

/* The same analysis for a finely sampled series with a finite-duration
 * impact (model output: the Winkler pad's impact lasts ~0.1-1 ms and rings
 * after): the approach (departure) velocity is the value at the crossing of
 * the least-squares line through theta_dot over
 *   [t_c - guard - window, t_c - guard]   ([t_c + guard, t_c + guard + window]),
 * the rigid-body velocity extrapolated from outside the impact, so that it
 * does not depend on where the samples fall within the pulse (the window
 * maxima of wr_series_impacts do: COR 0.93 to 0.99 for one Winkler run
 * written at 1 to 20 kHz).  The impact time (and the end of the half
 * cycle before it, so its quarter period) is the approach branch's
 * crossing: a quadratic through theta over the last 5 guards of the
 * approach window continued to zero (not the chord between the samples
 * across the velocity jump), kept when within a sample spacing of the
 * chord.  Each side is clipped to its half cycle (guard <= 10%, window
 * <= 50% of the time from the peak to the crossing, or from the crossing to
 * the next peak); where either side's window holds fewer than 3 samples the
 * impact keeps wr_series_impacts' values (window maxima, chord crossing) on
 * both sides.  theta_dot is required; guard >= 0 and window > 0 [s].
 * Everything else as wr_series_impacts. */
wr_status wr_series_impacts_fitted(const double *t, const double *theta,
                                   const double *theta_dot, size_t n, double I_o,
                                   double theta_floor, double guard, double window,
                                   wr_series_summary *out, wr_error *err);

/* Free the arrays and zero the counts (safe on a zeroed or freed summary). */
void wr_series_summary_free(wr_series_summary *s);

/* The experiment's neutral axis (thesis Fig 3-37, 4-11): least-squares line
 * through the vertical displacements dy[i] of bottom-edge sensors at
 * horizontal positions x[i], and its zero crossing.  Returns the crossing
 * [L], or NaN when n < 2, the line is flat, or the crossing lies farther
 * than `reach` from the centre of the sensors. */
double wr_led_neutral_axis(const double *x, const double *dy, int n, double reach);

#ifdef __cplusplus
}
#endif
#endif
