/* winkrock: fitting the model to a record, error metrics, synthetic records
 * (issue 5; MODEL.md section 6).
 *
 * Parameters are named as in the case file (docs/case-format.md), plus the
 * record-side nuisances sensor.offset, sensor.drift and release.t0.  A fit
 * minimises, by nlopt (derivative-free: BOBYQA locally on the unit box of
 * the bounds, log-scaled where the parameter is a scale; optionally a
 * DIRECT-L global stage first), the objective
 *     J = sqrt( NRMS_theta^2 + sum over extra channels of NRMS_c^2 / n_c )
 * where NRMS_theta = RMS(theta_model + offset + drift t - theta_data) /
 * max|theta_data| over the record (the model shifted by release.t0), and
 * NRMS_c is each extra channel's RMS (LED vertical displacements together,
 * the tendon force) over its own range over the whole record (a fold of
 * the record is scored on its samples against the whole record's scales).
 * A model run that fails or overturns scores J = 10 (and is counted).
 *
 * Metrics reported for every fit (wr_fit_metrics): NRMS of theta, the
 * peak-envelope error (RMS over matched peaks of (|peak_model| -
 * |peak_data|) / theta_0), the quarter-period error per half cycle
 * ((T/4_model - T/4_data) / T/4_data: its RMS and its largest), and the RMS
 * of each extra channel in its unit. */
#ifndef WINKROCK_FIT_H
#define WINKROCK_FIT_H

#include "winkrock/model.h"
#include "winkrock/record.h"
#include "winkrock/table.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_param_id {
  WR_PAR_PAD_MODULUS = 0,   /* pad.modulus [F/L^2] */
  WR_PAR_PAD_DAMPING,       /* pad.damping_ratio [1] */
  WR_PAR_PAD_FRICTION,      /* pad.friction [1] */
  WR_PAR_PAD_INCLINATION,   /* pad.inclination [rad] */
  WR_PAR_PAD_LEFT,          /* pad.left_factor [1] */
  WR_PAR_PAD_RIGHT,         /* pad.right_factor [1] */
  WR_PAR_CG_X,              /* body.cg_x [L] */
  WR_PAR_RAYLEIGH,          /* body.rayleigh_alpha [1/s] */
  WR_PAR_TENDON_EA,         /* tendons.ea [F] (tendon 1; the others scale with it) */
  WR_PAR_TENDON_PRESTRESS,  /* tendons.prestress [F] (tendon 1; the others scale) */
  WR_PAR_EI_FACTOR,         /* flexible.ei_factor [1] (adds one mode if none) */
  WR_PAR_MODE_DAMPING,      /* flexible.damping [1] (all modes) */
  WR_PAR_ATTACHED_FREQ,     /* attached.frequency [Hz] (adds the attached mass if none: the
                               heaviest block, or half the mass at the CG of a body given
                               by M, I, CG) */
  WR_PAR_ATTACHED_DAMPING,  /* attached.damping [1] */
  WR_PAR_FALLING,           /* body.falling_damping [F L s] (Eq 3-24 form) */
  WR_PAR_OFFSET,            /* sensor.offset [rad] added to the model's theta */
  WR_PAR_DRIFT,             /* sensor.drift [rad/s] */
  WR_PAR_T0,                /* release.t0 [s]: the model is released at t0 on the record's clock */
  WR_PAR_COUNT
} wr_param_id;

typedef struct wr_param_desc {
  const char *name;  /* as on the command line, e.g. "pad.modulus" */
  char kind;         /* unit kind: 'S' stress, '1' ratio, 'A' angle, 'L' length, 'R' 1/s,
                        'F' force, 'V' rad/s, 'T' s, 'H' Hz, 'D' F L s */
  int log_scale;     /* searched on a log scale */
  const char *what;
} wr_param_desc;

const wr_param_desc *wr_param_describe(wr_param_id id);
/* -1 if unknown */
int wr_param_lookup(const char *name);
/* unit label of a parameter in a unit system */
const char *wr_param_unit(wr_param_id id, const wr_units *u);

/* Record-side nuisance values */
#define WR_PROFILE_T0 1u     /* release.t0 profiled (golden section on the run's series) */
#define WR_PROFILE_OFFSET 2u /* sensor.offset profiled (linear least squares) */
#define WR_PROFILE_DRIFT 4u  /* sensor.drift profiled (linear least squares) */

typedef struct wr_fit_extra {
  double offset; /* [rad] */
  double drift;  /* [rad/s] */
  double t0;     /* [s] */
  /* Nuisances may be profiled out (variable projection): for each model run
   * wr_fit_evaluate finds the t0 in [t0_lo, t0_hi] and the offset/drift that
   * minimise the theta residual, without further runs.  wr_fit profiles
   * every nuisance it is asked to fit, so nlopt only sees the physics (the
   * offset otherwise mimics a base inclination and traps the search). */
  unsigned profile; /* WR_PROFILE_* bits */
  double t0_lo, t0_hi;
  /* A record whose theta came from the top displacement carries the static
   * bending and pad compression of the held column in its release value;
   * wr_fit_evaluate finds this top_bias (top-derived minus body rotation at
   * release) by a one-step run of the same definition and releases the
   * model at the matching body rotation (output only). */
  double top_bias;
  /* The model is released at the record's theta0 less the offset; while a
   * fit profiles the offset, the release follows the best offset so far.
   * release_offset (when finite) is the offset the release used, so that a
   * fitted state evaluates again to the same numbers (NaN: use offset). */
  double release_offset;
  /* release_fixed_point: the release and the profiled offset made consistent
   * (wr_fit_evaluate reruns with the release at the offset just profiled,
   * until they agree to a tenth of the record's noise, at most 3 more runs).
   * Without it J depends on the fit's history (the best offset so far) and a
   * local search sees an inconsistent objective: docs/measured.md, the
   * fourteenth session.  Default 0 (the bed's benchmark is at 0). */
  int release_fixed_point;
} wr_fit_extra;

/* WR_PROFILE_T0 / _OFFSET / _DRIFT for the nuisances wr_fit profiles, 0 for the rest */
unsigned wr_param_profile_bit(wr_param_id id);

double wr_param_get(const wr_model_def *d, const wr_fit_extra *x, wr_param_id id);
wr_status wr_param_set(wr_model_def *d, wr_fit_extra *x, wr_param_id id, double v, wr_error *err);
/* Default search bounds around the declared value (see docs/measured.md). */
void wr_param_bounds(const wr_model_def *d, const wr_record *rec, wr_param_id id, double *lo, double *hi);

#define WR_FIT_MAX_PARAMS 16
#define WR_FIT_MAX_HALF 64
#define WR_FIT_MAX_STARTS 32

typedef struct wr_fit_metrics {
  double objective;     /* J */
  double objective_noise; /* the J^2 the record's sensor noise alone leaves, as a J: theta's
                             noise over max|theta_data|, each extra channel's (rec->led_noise,
                             rec->tendon_noise) over its range, combined as J is; a
                             channel without a noise level (unmeasured or 0) adds 0 */
  double nrms_theta;    /* [1] */
  double rss_theta;     /* sum of squared theta residuals [rad^2] */
  size_t n;             /* samples compared */
  double peak_env;      /* [1] */
  double qp_rms, qp_max;/* [1] */
  int n_qp;
  double qp_err[WR_FIT_MAX_HALF]; /* per half cycle [1] */
  double rms_led;       /* [L]; NaN without LED channels */
  double rms_tendon;    /* [F]; NaN without a tendon channel */
  double nrms_led, nrms_tendon;
  double friction_demand; /* the model's largest ratio of horizontal to vertical base impulse
                           over windows of 20 pad periods after the release: the friction
                           coefficient below which the base slides [1] (NaN without the
                           base force columns) */
  wr_status run_status; /* of the model run */
  wr_fit_extra used;    /* the nuisance values used (profiled ones as found) */
  int runs;             /* model runs this evaluation took (1, more with release_fixed_point) */
} wr_fit_metrics;

typedef struct wr_fit_spec {
  int np;
  wr_param_id ids[WR_FIT_MAX_PARAMS];
  double lo[WR_FIT_MAX_PARAMS], hi[WR_FIT_MAX_PARAMS]; /* NaN: the defaults */
  int global_evals;   /* > 0: a DIRECT-L stage of this many runs before BOBYQA */
  int max_evals;      /* local stage budget (default 20 + 12 np when <= 0) */
  double xtol;        /* on the unit box (default 2e-3) */
  int use_channels;   /* include LED / tendon channels in J (default 1) */
  int release_fixed_point; /* wr_fit_extra.release_fixed_point for every run of the fit (default 0) */
  /* extra start points (values in the order of ids; NaN: the definition's
   * value), each evaluated after the global stage; the local stage starts
   * from the best point seen */
  int n_starts;
  double starts[WR_FIT_MAX_STARTS][WR_FIT_MAX_PARAMS];
  int n_local;        /* local searches from the n_local best start points (default 1; negative:
                         none, the start points are only evaluated and the best kept) */
  int start_group[WR_FIT_MAX_STARTS]; /* > 0: the starts' groups (e.g. the base parameters
                         they share); each further local search prefers the best start of a
                         group not yet searched from, so that the searches explore different
                         basins (0: no group; -1: always searched from, after the best) */
  int forced_max_evals; /* > 0: the budget of the searches from group -1 starts (default max_evals) */
} wr_fit_spec;

typedef struct wr_fit_result {
  int np;
  wr_param_id ids[WR_FIT_MAX_PARAMS];
  double start[WR_FIT_MAX_PARAMS], value[WR_FIT_MAX_PARAMS];
  double lo[WR_FIT_MAX_PARAMS], hi[WR_FIT_MAX_PARAMS];
  int at_bound[WR_FIT_MAX_PARAMS];
  wr_fit_metrics before, after;
  wr_model_def def;   /* the fitted definition */
  wr_fit_extra extra; /* fitted nuisances */
  int runs, failed_runs;
  double seconds;
  int nlopt_code;
  const char *nlopt_name;
} wr_fit_result;

/* Evaluate one definition against a record.  residual (may be NULL) gets
 * t, theta_data, theta_model, residual (= data - model) [, tendon data and model]. */
wr_status wr_fit_evaluate(const wr_model_def *def, const wr_fit_extra *x, const wr_record *rec,
                          int use_channels, wr_fit_metrics *m, wr_table *residual, wr_error *err);

/* Fit.  `extra0` may be NULL (zeros).  Fails only on bad input; a fit whose
 * runs all failed returns WR_ERR_SOLVER with the last run's message. */
wr_status wr_fit(const wr_model_def *def, const wr_fit_extra *extra0, const wr_record *rec,
                 const wr_fit_spec *spec, wr_fit_result *out, wr_error *err);

/* ---- synthetic records (for tests and studies) ------------------------- */
typedef struct wr_synth_opts {
  double rate;        /* samples per second (default 120, the thesis's LEDs) */
  double pre_time;    /* rest at the drift before the release [s] (default 0.25) */
  double noise;       /* theta noise sigma [rad] (default 0) */
  double noise_len;   /* LED noise [L] */
  double noise_force; /* tendon noise [F] */
  double offset;      /* added to theta [rad] */
  double drift;       /* added to theta per second from the first sample [rad/s] */
  unsigned seed;
  int top;            /* write the top displacement 'top [L]' instead of theta */
} wr_synth_opts;
wr_synth_opts wr_default_synth_opts(void);
/* Run `truth` and sample it like an experiment: columns t [s], theta [rad]
 * (or top [L]), the bottom sensors' NAME_dy [L], tendon_force [F] if there
 * are tendons.  out is initialised here; free with wr_table_free. */
wr_status wr_synth_record(const wr_model_def *truth, const wr_synth_opts *o, wr_table *out,
                          wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
