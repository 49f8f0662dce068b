/* winkrock: the data-side analysis of a rocking record (issue 5).
 *
 * Works on a prepared wr_record (include/winkrock/record.h): a measured
 * record or a model's own output read the same way.  It runs the one
 * impact / peak / quarter-period extraction of series.h and adds the
 * thesis's data-side models:
 *
 *  - base forces from kinematics, Housner's assumptions (rigid body, no
 *    sliding, no bouncing), thesis Eq 3-17..3-19, with S(theta) = sign(theta):
 *      Fh = M (S R th'^2 sin(alpha - |th|) + R th'' cos(alpha - |th|))
 *      Fv = M (g - R th'^2 cos(alpha - |th|) + S R th'' sin(alpha - |th|))
 *      Ftot = sqrt(Fh^2 + Fv^2)
 *    with the smoothed velocity and the raw second-difference acceleration
 *    (the thesis left the acceleration unfiltered so as not to flatten the
 *    impulsive peaks, section 3.7.2); the series' theta_ddot column is that
 *    raw acceleration.
 *    (Fh as printed is the force on the foundation: minus the body's
 *    M x_cg''; the Winkler model's Fh column is the force on the body.)
 *  - per impact, the peak Ftot of its first phase (from the approach-velocity
 *    sample to the crossing, one sample either side), Fig 3-30;
 *  - the slopes s1 (Ftot = s1 |th'_approach|, Eq 3-21) and s2 (dK = s2 Ftot,
 *    Eq 3-22): least squares through the origin over the impacts that follow
 *    a peak above `slope_theta_min` (the thesis ignored the scattered
 *    window theta <= 0.5%), and the velocity-dependent COR of Eq 3-23,
 *    r = 1 - 2 s1 s2 / (I_o |th'|), at each impact;
 *  - the equivalent viscous damping of the decay, Eq 2-17
 *    xi = ln(theta_0/theta_n) / (pi n) over n half cycles (one impact each),
 *    per half cycle and over the record, and the constant COR that makes
 *    SRM's peak decay (Eq 2-19, theta normalised by alpha)
 *      theta_n/alpha = 1 - sqrt(1 - r^n (1 - (1 - theta_0/alpha)^2))
 *    reach the last peak: r = ((1-(1-th_n/a)^2) / (1-(1-th_0/a)^2))^(1/n);
 *  - the neutral axis from the bottom-edge LEDs (Fig 3-37): the zero of the
 *    least-squares line through their vertical displacements. */
#ifndef WINKROCK_ANALYZE_H
#define WINKROCK_ANALYZE_H

#include "winkrock/model.h"
#include "winkrock/record.h"
#include "winkrock/series.h"
#include "winkrock/table.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_analysis {
  wr_series_summary sum; /* impacts, half cycles, peaks (series.h) */
  wr_table series;       /* t, theta, theta_dot, theta_ddot, Fh, Fv, Ftot [, na_led][, tendon] */
  wr_table impacts;      /* per impact: t, approach, depart, cor, dK, Ft_impact, cor_eq323, theta_before */
  wr_table half;         /* per half cycle: t_peak, theta_peak, t_zero, quarter_period, xi */
  double theta_floor;    /* noise floor used for the half cycles [rad] */
  double s1;             /* Eq 3-21 [F s/rad]; NaN with fewer than 2 impacts above the window */
  double s2;             /* Eq 3-22 [L] (energy per force) */
  int n_slope;           /* impacts used for s1, s2 */
  double xi;             /* Eq 2-17 over all half cycles; NaN with < 2 peaks */
  double cor_decay;      /* Eq 2-19 inverted: the constant COR of SRM with this decay */
  double cor_mean;       /* mean of the per-impact COR */
  double I_o, R, alpha, mass;
} wr_analysis;

typedef struct wr_analyze_opts {
  double slope_theta_min; /* [rad], default 0.005 (thesis section 3.7.2) */
  double theta_floor;     /* [rad]; <= 0: max(1% of |theta0|, 4 noise sigma) */
} wr_analyze_opts;
wr_analyze_opts wr_default_analyze_opts(void);

/* `out` must be released with wr_analysis_free, also after an error. */
wr_status wr_analyze(const wr_record *rec, const wr_model_def *def, const wr_analyze_opts *opts,
                     wr_analysis *out, wr_error *err);
void wr_analysis_free(wr_analysis *a);

#ifdef __cplusplus
}
#endif
#endif
