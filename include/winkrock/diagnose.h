/* winkrock: the diagnose loop (issues 5 and 10; MODEL.md section 6).
 *
 * 1. The declared model.  Fit its uncertain parameters (`base`, by default
 *    pad.modulus, pad.damping_ratio and release.t0; the sensor offset too
 *    when the record ends still rocking) with each pad damping law
 *    (Hunt-Crossley and Kelvin-Voigt: a test does not know its pad's law),
 *    the damping up to 5 x critical and the modulus down to a hundredth of
 *    the declared one, from the declared values, a ten times softer pad and
 *    a heavily damped one; keep the better law.  Choose the spring count:
 *    double N from 16 while theta moves by more than the sensor noise (and
 *    clearly more than the numerical noise) from N to 2N.
 * 2. The residual's features: half-cycle asymmetry of the T/4 and peak
 *    errors, the record's own T/4 asymmetry and mean amplitude, the
 *    residual's spectral peak above the rocking band, the decay mismatch
 *    (peak error small vs large, and the growth rate of the model/data peak
 *    ratio), the T/4 error vs amplitude, mean and trend, the tendon channel
 *    (misfit, swing ratio, force at release), the correlation time.
 * 3. Each catalogue entry (src/effects/, one file each, registered in
 *    src/effects.c) that the case lacks: its evidence, then a joint fit of
 *    its parameters with the physical base parameters and the effects kept
 *    so far, on the whole record, from the starts its evidence implies
 *    (Eq 3-10 for an asymmetry, the spectral peak for a frequency, the decay
 *    rate for a dissipation), each with the base at the current fit's values
 *    and at the declared ones.
 * 4. The three best by the BIC are refined (a longer local search, in
 *    parallel).  Keep the best entry when two tests pass: the BIC change for Gaussian
 *    errors of the known noise level,
 *      dBIC = n (J_after^2 - J_before^2) / sigma_J^2 + k ln n < -10
 *    (sigma_J: sensor, numerical and discretisation noise in quadrature,
 *    over max|theta|), and a held-out test: refitted on each half of the
 *    record and scored on the other, the summed held-out J^2 above the
 *    noise (2 sigma_J^2) falls below holdout_gain (0.3) of the current
 *    model's: real effects remove 90-98% of it, what only soaked up
 *    model-form error 25-55%.  The BIC with known noise
 *    counts model-form error as evidence (any parameter that soaks up a
 *    misfit far above the noise passes it); the held-out test does not,
 *    since what a parameter soaks up on one half does not carry to the
 *    other.  When the best fails the held-out test, the next is tried (three
 *    at most).  Repeat for at most max_effects rounds with the first round's
 *    candidates that passed the BIC.  Effects within 10% of the kept one's
 *    error are reported as not distinguishable from it by this record.  A
 *    final backward check refits without each effect kept after the first
 *    and drops it unless it still passes both tests (the BIC, and the held-out
 *    test against the model without it).
 * 5. The verdict: the noise level reached; effects added (and whether a
 *    residual above the noise remains); or "unexplained": structured
 *    residual that no entry explains on held-out data. */
#ifndef WINKROCK_DIAGNOSE_H
#define WINKROCK_DIAGNOSE_H

#include <stdio.h>

#include "winkrock/fit.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An effect of the catalogue, by its index in the table of src/effects.c
 * (each entry a file of its own under src/effects/). */
typedef int wr_effect_id;
int wr_effect_count(void);
const char *wr_effect_name(wr_effect_id e);
/* -1 if no entry has that name */
wr_effect_id wr_effect_lookup(const char *name);
/* the entry that frees parameter `name` (e.g. "pad.friction"), or -1 */
wr_effect_id wr_effect_lookup_param(const char *name);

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
  double amp_mean;     /* mean |peak| of the record's half cycles [rad] */
  double decay_rate;   /* growth rate of ln(|peak_model| / |peak_data|) over time [1/s] */
  double tendon_swing_ratio;  /* (max - min) of the record's tendon force over the model's [1] */
  double tendon_release_diff; /* record minus model tendon force at the release [F] */
  double friction_demand;     /* the model's friction demand (wr_fit_metrics) [1] */
  double resid_corr_time;     /* the residual's autocorrelation time (first zero of its
                                 autocorrelation) [s] */
  int n_half;                 /* half cycles of the record (its analysis) */
} wr_residual_features;

typedef struct wr_effect_trial {
  wr_effect_id effect;
  int applicable;
  char evidence[256];
  double error_before, error_after; /* NRMS of theta [1] */
  double j_before, j_after;         /* objective J */
  double dbic;
  double dbic_disc; /* the BIC with the discrepancy's level estimated from the
                       residual and n_eff = T / (2 tau_c) independent samples
                       (tau_c: the current model's residual correlation time) */
  int np;
  wr_param_id ids[2];
  double value[2];
  int kept;
  int joint;  /* the values and error after come from the joint refit */
  int dropped;      /* kept, then dropped by the final backward check */
  double dbic_final; /* keeping it vs refitting without it, at the end */
  int round;
  int runs;
  int points;   /* its evidence points to it (the residual shows what it would explain),
                   or its first-round probe with the other pad law did (other_law) */
  int form;     /* the entry's form searched (0 for an entry of one form;
                   the flexible column: 0 one mode, 1 three modes damped
                   stiffness-proportionally) */
  int other_law; /* 1: the first round's probe with the pad law the declared fit did not
                    choose pointed to it (its best start cut that law's J below half of
                    its base's, and by more than with the chosen law) */
  int searched; /* 1: a local search was run; 0: only its start points were evaluated
                   (it did not rank among the screening's best by them, and neither
                   its evidence nor the other-law probe pointed to it) */
  /* held-out check (2-fold over the record's halves: fitted on one half,
   * scored on the other; the sum of both held-out mean squares of J) */
  int cv_done;
  double cv_before, cv_after; /* held-out J^2: the current model, with this effect */
  int cv_pass;
} wr_effect_trial;

#define WR_DIAG_MAX_TRIALS 64
#define WR_DIAG_MAX_KEPT 8

typedef struct wr_diagnose_opts {
  int n_base;
  wr_param_id base[WR_FIT_MAX_PARAMS];
  int max_effects;   /* default 3 */
  int max_evals;     /* per effect fit (default 10 + 8 k) */
  double bic_threshold; /* default -10 */
  int use_channels;
  int try_laws;      /* fit the declared model with each pad damping law and keep the
                        better (default 1): a test does not know the pad's law */
  int window_scan;   /* find the pad's basins (modulus, damping) on the record's first third
                        and start the declared fit, the screening and the refinement from
                        them too (default 1; docs/measured.md) */
  int window_stage;  /* fit each entry its evidence points to on the record's first third
                        first, and search the whole record from there too (default 1;
                        docs/measured.md); it starts from the window scan's basins, so it
                        does nothing without them */
  int springs_auto;  /* choose N so that the model's discretisation error is below half
                        the sensor noise, from 16 doubling to 128 (default 1; 0: the case's N) */
  double holdout_gain; /* keep an effect only if its held-out J^2 above the noise (2 sigma_J^2)
                          is below this fraction of the current model's (default 0.3) */
  int threads;       /* the screening's threads (default: the online cores) */
  int release_fixed_point; /* every fit's runs with wr_fit_extra.release_fixed_point (default 0) */
  int damping_profile; /* the declared fit also searched from the best of a fine ladder of pad
                          damping levels at the declared modulus on the whole record (default 1
                          since the twentieth session, when the whole bed was scored with it;
                          docs/measured.md) */
  int refine_ladder; /* each refined candidate also searched, in the chosen pad law, from the
                        best of a ladder of pad damping levels at the declared modulus (default
                        0: not yet scored on the whole bed; docs/measured.md, twentieth
                        session) */
  int n_search;      /* the screening in two stages: every entry's start points are
                        evaluated, and the n_search best entries by them, and every entry
                        whose evidence points to it, get the local search (default 5; 0 or
                        a negative value: every entry) */
  unsigned long long only; /* nonzero: only the catalogue entries whose bit (1 << entry) is set
                              are tried (wr_effect_lookup_param) */
  /* progress: called with a line of text at each step (NULL: silent; it may be
   * called from the screening's threads, one call at a time) */
  void (*progress)(void *ctx, const char *line);
  void *progress_ctx;
} wr_diagnose_opts;
wr_diagnose_opts wr_default_diagnose_opts(void);

typedef struct wr_diagnosis {
  wr_fit_result declared;  /* the declared model's fit */
  wr_fit_result final;     /* the final joint fit (== declared if nothing kept) */
  wr_residual_features features;
  int n_trials;
  wr_effect_trial trials[WR_DIAG_MAX_TRIALS];
  int n_kept;
  wr_effect_id kept[WR_DIAG_MAX_KEPT];
  char verdict[512];
  int interrupted;          /* the round an interrupt (SIGINT/SIGTERM) stopped, 0: none, -1: after the
                               rounds (the backward check or the final refit).  Nothing is decided on
                               cut-short fits: the effects kept before it stand */
  char ambiguity[256];
  /* the first kept effect's first-order twin (an entry that acts on a record
   * as it does: inclination and CG offset), at the equivalent value, its
   * base refitted: NaN / -1 when the kept effect has none */
  wr_effect_id twin;
  double twin_value, twin_error; /* its value, NRMS of theta */
  double twin_dbic;              /* n (J_twin^2 - J_kept^2) / J_noise^2 [1] */
  double twin_dbic_disc;         /* the discrepancy BIC of the twin against the kept entry [1] */
  int twin_alike;                /* 1: |twin_dbic| or |twin_dbic_disc| within |BIC threshold| (or NaN),
                                    or NRMS within 20%: this record does not tell the two apart */
  int runs;
  double seconds;
  double noise;           /* sensor noise of theta [rad] (record.h) */
  double numerical_noise; /* RMS change of the declared model's theta at a tenth of the tolerances [rad] */
  double sigma_j;         /* theta's noise level (sensor, numerical, discretisation) over max |theta|,
                             NRMS units [1]; the noise level of J is j_floor */
  double j_floor;         /* the J that noise alone leaves: sigma_j with the extra channels'
                             sensor noise (LEDs, tendon) as they enter J [1] */
  double holdout_split;   /* the held-out halves' boundary [s from the release]: the record's
                             midpoint, or the midpoint of its motion when the motion ends before
                             the record's midpoint (then the second half holds nothing to
                             predict) */
  double motion_end;      /* the last sample of theta above max(10 sigma, 2% of its peak) [s] */
  double n_eff;           /* independent samples in the current model's residual: the record's
                             duration over twice its correlation time, at least its number of
                             half cycles (the discrepancy BIC) [1] */
  double discretisation_noise; /* RMS change of theta from N to 2N springs [rad] */
  double tendon_disc;          /* ... of the tendon force [F] (NaN without a tendon channel) */
  double resid_beyond_disc; /* RMS of the declared fit's residual less its least-squares part along
                               the N -> 2N change of theta (structure the model's own
                               discretisation error cannot account for) [rad] */
  double resid_along_disc;  /* RMS of that least-squares part along it [rad] (reported, not used:
                               docs/measured.md, counting the discretisation error only this far) */
  int springs;            /* N used */
  int law;                /* wr_dashpot_law of the declared fit */
  double law_j[3];        /* J of the declared fit per law tried (NaN: not tried) */
  int base_runs;          /* model runs of the declared fit (all laws, spring choice) */
  double base_seconds;
  double noise_nrms;      /* sensor noise over max|theta| [1] */
  double holdout_gain;    /* the held-out criterion used */
  double stop_nrms;       /* no effect is looked for once NRMS(theta) is below this (1.5 x the
                             noise sigma_J: the sensor's with the model's numerical and
                             discretisation error, over max|theta|) */
  int n_search;           /* entries given the local search per round (<= 0: all) */
  double polish_j_before, polish_j_after; /* J of the kept model before and after its refit from
                             the pad's damping ladder (NaN: not run; after = before: no gain) */
  int polish_runs;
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
