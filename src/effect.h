/* A catalogue entry of the diagnose loop: an effect the declared model may
 * lack.  Each entry lives in a file of its own under src/effects/ and is
 * registered in one table (src/effects.c); adding an effect is one file and
 * one row there.  An entry says
 *   - what it adds to the model: the parameters it frees (fit.h names), with
 *     their search bounds (NaN: wr_param_bounds' defaults);
 *   - when it applies to a case (a tendon effect needs tendons);
 *   - its evidence in the residual of the current fit (features of
 *     diagnose.h), as a sentence, and whether that evidence points to it;
 *   - where to start its search from that evidence (Eq 3-10 for an
 *     asymmetry, the residual's spectral peak for a frequency, the decay
 *     mismatch for a dissipation): up to WR_EFFECT_MAX_STARTS points in
 *     parameter values, each evaluated before the local search, which
 *     starts from the best. */
#ifndef WINKROCK_EFFECT_H
#define WINKROCK_EFFECT_H

#include <stddef.h>

#include "winkrock/diagnose.h"

#define WR_EFFECT_MAX_PARAMS 2
#define WR_EFFECT_MAX_STARTS 8
#define WR_EFFECT_MAX_FORMS 2

typedef struct wr_effect_start {
  int n;                                            /* start points given */
  double x[WR_EFFECT_MAX_STARTS][WR_EFFECT_MAX_PARAMS]; /* parameter values */
  double lo[WR_EFFECT_MAX_PARAMS], hi[WR_EFFECT_MAX_PARAMS]; /* search bounds; NaN: the defaults */
} wr_effect_start;

typedef struct wr_effect_entry {
  const char *name; /* as reported (diagnose.md / .json) */
  const char *adds; /* what it adds to the model, one line */
  int np;
  wr_param_id ids[WR_EFFECT_MAX_PARAMS];
  /* NULL: applies to every case */
  int (*applicable)(const wr_model_def *d);
  /* the evidence sentence; returns 1 when it points to this effect */
  int (*evidence)(const wr_residual_features *f, char *buf, size_t n);
  /* start points from the evidence (NULL: the declared values only) */
  void (*start)(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s);
  /* its first-order twin: the entry that acts on a record as this one does
   * (NULL: none), and the twin's values equivalent to values v of this one */
  const char *twin;
  void (*to_twin)(const wr_model_def *d, const double *v, double *tv);
  /* what the equivalence changes in the base besides (NULL: nothing): d is
   * the current definition, v this entry's values, d0 the declared case */
  void (*twin_base)(const wr_model_def *d0, const double *v, wr_model_def *d);
  /* the forms of what it adds (0 or 1: one form, no hook): form(d, k)
   * puts form k into the definition the entry's parameters then go into.
   * The screening evaluates the start points in every form and searches in
   * the one whose best start fits best (diagnose.c, screen) */
  int n_forms;
  void (*form)(wr_model_def *d, int k);
  const char *form_names[WR_EFFECT_MAX_FORMS];
  /* > 1: the entry's search box was set from the current model's pad (its
   * top at what that pad allows), and the refinement that searches from the
   * pad damping ladder at the declared modulus (diagnose's refine_ladder),
   * which moves the pad, widens the box's top by this factor (0: no change) */
  double ladder_hi_scale;
} wr_effect_entry;

/* the registered entries (src/effects.c) */
const wr_effect_entry *wr_effect_entry_get(int i);

/* helpers shared by the entries (src/effects.c) */
/* |beta| that gives the linearised inclined-base SRM (Eq 3-9, 3-10) the
 * relative quarter-period asymmetry `asym` (T/4 of one side minus the
 * other, over their mean) at half-cycle amplitude `amp` for slenderness
 * alpha: T/4_S = acosh(1 / (1 - amp / alpha_S)) / p, alpha_S = alpha -+ beta */
double wr_effect_beta_from_asymmetry(double alpha, double amp, double asym);
/* the body's slenderness alpha and CG height of a definition */
double wr_effect_alpha(const wr_model_def *d);
/* inclination starts (up to 4, positive) from the half-cycle asymmetry (effects.c) */
int wr_effect_beta_starts(const wr_model_def *d, const wr_residual_features *f, double beta[4]);
int wr_effect_has_tendons(const wr_model_def *d);
int wr_effect_has_geometry_no_modes(const wr_model_def *d);
void wr_effect_start_nan(wr_effect_start *s, int np);
/* starts of a dissipation parameter x = x0 + scale x (decay rate): the rate
 * the residual shows, a third and three times it; without one, 0.1, 0.3, 1 /s */
void wr_effect_decay_starts(wr_effect_start *s, double x0, double scale, double rate);
/* fixed-base first-mode frequency [Hz] of the column at EI factor ei (flex_mode.c) */
double wr_effect_flex_frequency(const wr_model_def *d, double ei);
/* evidence sentences shared by entries of one kind */
int wr_effect_asymmetry_evidence(const wr_residual_features *f, char *buf, size_t n); /* inclination.c */
int wr_effect_decay_evidence(const wr_residual_features *f, char *buf, size_t n);     /* viscous.c */
int wr_effect_tendon_evidence(const wr_residual_features *f, char *buf, size_t n);    /* tendon_ea.c */
int wr_effect_spectral_evidence(const wr_residual_features *f, char *buf, size_t n);  /* flex_mode.c */
void wr_effect_frequency_start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f,
                               wr_effect_start *s); /* attached_mass.c */
int wr_effect_sensor_evidence(const wr_residual_features *f, char *buf, size_t n);    /* sensor_offset.c */
/* the pad-side twins (pad_left.c): a factor f on one side with the modulus m
 * is the other side's factor 1/f with the modulus f m (relative to the
 * declared factors) */
void wr_effect_pad_side_twin(const wr_model_def *d, const double *v, double *tv);
void wr_effect_pad_side_twin_base_left(const wr_model_def *d0, const double *v, wr_model_def *d);
void wr_effect_pad_side_twin_base_right(const wr_model_def *d0, const double *v, wr_model_def *d);
void wr_effect_pad_side_start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f,
                              wr_effect_start *s); /* pad_left.c */

#endif
