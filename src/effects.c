/* The diagnose catalogue: one row per effect (each entry in src/effects/),
 * and the helpers the entries share.  src/effect.h says what an entry is. */
#include "effect.h"
#include "winkrock/rigid.h"

#include <math.h>
#include <string.h>

#include "winkrock/model.h"

extern const wr_effect_entry wr_effect_inclination, wr_effect_cg_offset, wr_effect_pad_left, wr_effect_pad_right,
    wr_effect_flex_mode, wr_effect_viscous, wr_effect_friction, wr_effect_tendon_ea, wr_effect_tendon_prestress,
    wr_effect_sensor_offset, wr_effect_sensor_drift, wr_effect_attached_mass, wr_effect_lumped_mode,
    wr_effect_falling_damping;

static const wr_effect_entry *const CATALOGUE[] = {
    &wr_effect_inclination, &wr_effect_cg_offset,   &wr_effect_pad_left,         &wr_effect_pad_right,
    &wr_effect_flex_mode,   &wr_effect_attached_mass, &wr_effect_lumped_mode, &wr_effect_viscous,
    &wr_effect_falling_damping,     &wr_effect_friction,         &wr_effect_tendon_ea,
    &wr_effect_tendon_prestress, &wr_effect_sensor_offset, &wr_effect_sensor_drift,
};
#define N_ENTRIES ((int)(sizeof CATALOGUE / sizeof CATALOGUE[0]))

int wr_effect_count(void) { return N_ENTRIES; }
const wr_effect_entry *wr_effect_entry_get(int i) { return i >= 0 && i < N_ENTRIES ? CATALOGUE[i] : NULL; }
const char *wr_effect_name(wr_effect_id e) { return e >= 0 && e < N_ENTRIES ? CATALOGUE[e]->name : "?"; }
wr_effect_id wr_effect_lookup(const char *name) {
  for (int i = 0; name && i < N_ENTRIES; ++i)
    if (!strcmp(CATALOGUE[i]->name, name)) return i;
  return -1;
}

wr_effect_id wr_effect_lookup_param(const char *name) {
  int id = name ? wr_param_lookup(name) : -1;
  for (int i = 0; id >= 0 && i < N_ENTRIES; ++i)
    for (int k = 0; k < CATALOGUE[i]->np; ++k)
      if ((int)CATALOGUE[i]->ids[k] == id) return i;
  return -1;
}

static double quarter(double alpha_s, double amp) {
  double r = amp / alpha_s;
  return r > 0 && r < 1 ? acosh(1 / (1 - r)) : NAN;
}

double wr_effect_beta_from_asymmetry(double alpha, double amp, double asym) {
  double a = fabs(asym);
  if (!(alpha > 0) || !(amp > 0) || !(a > 0) || !(amp < alpha)) return 0;
  /* relative asymmetry grows monotonically with beta: bisection on [0, alpha - amp) */
  double lo = 0, hi = 0.999 * (alpha - amp);
  for (int it = 0; it < 60; ++it) {
    double b = 0.5 * (lo + hi), qm = quarter(alpha - b, amp), qp = quarter(alpha + b, amp);
    double s = (qm - qp) / (0.5 * (qm + qp));
    if (!(s < a)) hi = b;
    else lo = b;
  }
  return 0.5 * (lo + hi);
}

/* The inclination whose corners' T/4 differ by the relative asymmetry
 * `asym` at amplitude `amp` in the linearised SRM-CR of the case's strands
 * (Eq 4-11..4-15 with alpha -+ beta, wr_srm_cr_quarter_period): the strand
 * adds F_PT b and its stiffness to the restoring moment, not to the tilt's
 * W h beta, so the free SRM's inversion would be 35% low for System 1 with
 * 5.5 kip.  Bisection (the asymmetry grows with beta); 0 if none fits. */
static double beta_cr_from_asymmetry(const wr_model_def *d, double amp, double asym) {
  wr_rigid_def r = wr_model_rigid_def(d, WR_RIGID_SRM_CR_LINEAR);
  double a = fabs(asym), b_pt = isfinite(r.b_pt) ? r.b_pt : r.R * sin(r.alpha);
  if (!(a > 0) || !(amp > 0) || !(r.alpha > 0)) return 0;
  double lo = 0, hi = 0.999 * r.alpha;
  for (int it = 0; it < 60; ++it) {
    double b = 0.5 * (lo + hi);
    double q1 = wr_srm_cr_quarter_period(r.I_o, r.mass, r.g, r.R, r.alpha - b, r.k_pt, r.f_pt, b_pt, 1, amp);
    double q2 = wr_srm_cr_quarter_period(r.I_o, r.mass, r.g, r.R, r.alpha + b, r.k_pt, r.f_pt, b_pt, 1, amp);
    double sy = (q1 - q2) / (0.5 * (q1 + q2));
    if (!isfinite(sy)) return 0;
    if (!(sy < a)) hi = b;
    else lo = b;
  }
  return lo > 0 && hi < 0.99 * r.alpha ? 0.5 * (lo + hi) : 0;
}

/* Starts for an inclination from the half-cycle asymmetry: the record's own
 * T/4 asymmetry and the model-data T/4 error asymmetry (the declared model
 * is symmetric, so the two agree unless the model's phase has drifted: then
 * the error asymmetry is meaningless, 99% on the bed's controlled-rocking
 * record for a record asymmetry of 5%), each inverted through the free SRM
 * or, with strands, the SRM-CR.  Similar values (within 20%) given once. */
static void add_beta(double *beta, int *n, double b) {
  for (int q = 0; q < *n; ++q)
    if (fabs(b - beta[q]) < 0.2 * beta[q]) return;
  if (*n < 4) beta[(*n)++] = b;
}

int wr_effect_beta_starts(const wr_model_def *d, const wr_residual_features *f, double beta[4]) {
  double alpha = wr_effect_alpha(d);
  double asym[2] = {f->data_asym_qp, f->asym_qp};
  int n = 0;
  for (int k = 0; k < 2; ++k) {
    double b = d->n_tendons > 0 ? beta_cr_from_asymmetry(d, f->amp_mean, asym[k])
                                : wr_effect_beta_from_asymmetry(alpha, f->amp_mean, asym[k]);
    if (b > 0 && b < alpha) add_beta(beta, &n, b);
  }
  /* and fractions of alpha: the inversions do not hold on a flexible pad at
   * small amplitudes (the bed's controlled-rocking record shows 5-7% where
   * the SRM-CR gives 1.8% for its beta), and the asymmetry is read with a
   * fitted sensor offset that the missing lean may have bent (16% on the
   * bed's CG-offset record against 4.6% with the preparation's offset) */
  const double frac[] = {1.0 / 30, 1.0 / 10};
  for (int k = 0; k < 2; ++k) add_beta(beta, &n, frac[k] * alpha);
  return n;
}

double wr_effect_alpha(const wr_model_def *d) {
  return atan2(d->body.half_width - fabs(d->body.cg_x), d->body.cg_y);
}

int wr_effect_has_tendons(const wr_model_def *d) { return d->n_tendons > 0; }
int wr_effect_has_geometry_no_modes(const wr_model_def *d) { return d->has_geometry && d->flex.modes <= 0; }

void wr_effect_decay_starts(wr_effect_start *s, double x0, double scale, double rate) {
  double x = x0 + scale * rate;
  if (x > x0) {
    s->x[s->n++][0] = x;
    s->x[s->n++][0] = x0 + (x - x0) / 3;
    s->x[s->n++][0] = x0 + 3 * (x - x0);
    return;
  }
  /* no decay mismatch to read (the declared fit may have made the pad
   * mimic the loss): decay rates of 0.1, 0.3 and 1 /s */
  const double grid[] = {0.1, 0.3, 1};
  for (int k = 0; k < 3; ++k) s->x[s->n++][0] = x0 + scale * grid[k];
}

void wr_effect_start_nan(wr_effect_start *s, int np) {
  s->n = 0;
  for (int k = 0; k < np && k < WR_EFFECT_MAX_PARAMS; ++k) s->lo[k] = s->hi[k] = NAN;
}
