/* winkrock: the diagnose loop (issue 5; MODEL.md section 6).
 *
 * 1. Fit the declared model (parameters `base`, by default pad.modulus,
 *    pad.damping_ratio and release.t0) to the record.
 * 2. Compute residual features: half-cycle asymmetry of the quarter-period
 *    and peak errors (positive vs negative half cycles), the residual's
 *    spectral peak above the rocking band (relative to the spectrum's
 *    median), decay mismatch vs amplitude (peak error at large vs small
 *    amplitudes), period-vs-amplitude mismatch, mean drift of the residual,
 *    tendon/LED channel misfit.
 * 3. For each effect of the catalogue that the declared model lacks (base
 *    inclination, centre-of-mass offset, softer/stiffer left or right pad,
 *    a flexible column mode, continuous viscous dissipation, friction,
 *    tendon EA or prestress off nominal, sensor offset and drift): state the
 *    evidence, add the effect, refit its parameters from the current best,
 *    record the error after.
 * 4. Keep the effect with the best Bayesian information criterion change
 *    for Gaussian errors of known level sigma,
 *      dBIC = n (J_after^2 - J_before^2) / sigma_J^2 + k ln n
 *    (n samples, k added parameters, J the fit objective of fit.h, sigma_J
 *    the noise in units of J: sensor noise and the model's own numerical
 *    noise -- the declared fit rerun at a tenth of the tolerances -- added
 *    in quadrature, over max|theta|), when dBIC < -10 ("very strong"
 *    evidence on Kass & Raftery's scale); refit the kept set jointly with
 *    the base parameters; repeat (at most max_effects rounds) with the
 *    effects that passed the threshold in the first round.  Screening fits
 *    the effect alone (a DIRECT-L pass, then BOBYQA/Sbplx) from the current
 *    fit; the three best screened candidates are then refitted jointly with
 *    the base parameters from the declared values, since the declared fit
 *    may have bent the base parameters to mimic the missing effect.
 *    Effects whose dBIC is within 10 of the kept one's are reported as not
 *    distinguishable from it by this record.
 *    A final backward check refits without each effect kept after the first
 *    (from the final values) and drops it unless it still beats the
 *    criterion: a later effect may only make up for an earlier joint fit
 *    that had not converged.
 * 5. When nothing is kept, say whether the residual is at the noise level
 *    (nothing to explain) or not (no catalogued effect explains it). */
#ifndef WINKROCK_DIAGNOSE_H
#define WINKROCK_DIAGNOSE_H

#include <stdio.h>

#include "winkrock/fit.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_effect_id {
  WR_EFF_INCLINATION = 0,
  WR_EFF_CG_OFFSET,
  WR_EFF_PAD_LEFT,
  WR_EFF_PAD_RIGHT,
  WR_EFF_FLEX_MODE,
  WR_EFF_VISCOUS,
  WR_EFF_FRICTION,
  WR_EFF_TENDON_EA,
  WR_EFF_TENDON_PRESTRESS,
  WR_EFF_SENSOR,
  WR_EFF_SENSOR_DRIFT,
  WR_EFF_COUNT
} wr_effect_id;

const char *wr_effect_name(wr_effect_id e);

typedef struct wr_residual_features {
  double asym_qp;      /* mean T/4 error of positive minus negative half cycles [1] */
  double asym_peak;    /* same for the peak-envelope error [1] */
  double data_asym_qp; /* the record's own T/4 asymmetry (pos - neg) / mean [1] */
  double spec_freq;    /* residual spectral peak above the rocking band [Hz] */
  double spec_ratio;   /* its power over the median power of that band [1] */
  double decay_large, decay_small; /* mean peak error in the first / last third of the peaks [1] */
  double qp_trend;     /* slope of the T/4 error against the peak amplitude [1/rad] */
  double mean_resid;   /* mean residual over the last third [rad] */
  double trend_resid;  /* least-squares slope of the residual [rad/s] */
  double noise_ratio;  /* RMS residual / sensor noise [1] */
  double nrms_tendon;  /* tendon channel misfit [1] (NaN without one) */
} wr_residual_features;

typedef struct wr_effect_trial {
  wr_effect_id effect;
  int applicable;
  char evidence[256];
  double error_before, error_after; /* NRMS of theta [1] */
  double j_before, j_after;         /* objective J */
  double dbic;
  int np;
  wr_param_id ids[2];
  double value[2];
  int kept;
  int joint;  /* the values and error after come from the joint refit */
  int dropped;      /* kept, then dropped by the final backward check */
  double dbic_final; /* keeping it vs refitting without it, at the end */
  int round;
  int runs;
} wr_effect_trial;

#define WR_DIAG_MAX_TRIALS 64

typedef struct wr_diagnose_opts {
  int n_base;
  wr_param_id base[WR_FIT_MAX_PARAMS];
  int max_effects;   /* default 3 */
  int max_evals;     /* per effect fit (default 10 + 8 k) */
  double bic_threshold; /* default -10 */
  int use_channels;
} wr_diagnose_opts;
wr_diagnose_opts wr_default_diagnose_opts(void);

typedef struct wr_diagnosis {
  wr_fit_result declared;  /* the declared model's fit */
  wr_fit_result final;     /* the final joint fit (== declared if nothing kept) */
  wr_residual_features features;
  int n_trials;
  wr_effect_trial trials[WR_DIAG_MAX_TRIALS];
  int n_kept;
  wr_effect_id kept[WR_EFF_COUNT];
  char verdict[512];
  char ambiguity[256];
  int runs;
  double seconds;
  double noise;           /* sensor noise of theta [rad] (record.h) */
  double numerical_noise; /* RMS change of the declared model's theta at a tenth of the tolerances [rad] */
  double sigma_j;         /* the noise level in units of the objective J [1] */
  wr_table series; /* t, theta_data, theta_declared, theta_final, residual_declared, residual_final */
} wr_diagnosis;

wr_status wr_diagnose(const wr_model_def *def, const wr_record *rec, const wr_diagnose_opts *opts,
                      wr_diagnosis *out, wr_error *err);
void wr_diagnosis_free(wr_diagnosis *d);
void wr_diagnosis_write_markdown(const wr_diagnosis *d, const wr_model_def *def, const char *case_path,
                                 const char *data_path, FILE *f);
void wr_diagnosis_write_json(const wr_diagnosis *d, const wr_model_def *def, const char *case_path,
                             const char *data_path, FILE *f);

#ifdef __cplusplus
}
#endif
#endif
