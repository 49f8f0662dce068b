/* Friction / sliding: the Coulomb coefficient of the pad's tangential
 * springs (sliding at the impacts when it is low).  Evidence: the peaks
 * mismatch at large amplitudes (a slide at impact takes energy the pad
 * law does not).  Start: just below the current model's friction demand
 * d (its largest horizontal / vertical base impulse ratio over 20 pad
 * periods, wr_fit_metrics): 0.995, 0.985,
 * 0.97 and 0.94 d.  Above the demand the base never slides and J is flat in
 * mu; the slide grows so steeply below it that a record which still rocks
 * lies within a few per cent of it (the bed's friction record: the declared
 * fit demands 0.142; with its base, mu = 0.1406 gives NRMS 0.0070 against
 * 0.048, 0.1377 stops the rocking, NRMS 0.10, and nothing from 0.15 to 0.6
 * moves J).  The search box is [0.7 d, 1.02 d] then (above it nothing
 * slides: J there is J at 1.02 d), so that the local search's steps
 * (a tenth of the box) and its tolerance are fine enough for a slide that
 * changes over a few thousandths of mu.  Without a demand: 0.15, 0.3 and
 * 0.6 in the default box.  The demand is the current pad's: the refinement
 * that moves the pad to the declared modulus (diagnose --refine-ladder)
 * widens the box's top to 1.1 d (ladder_hi_scale; the blind friction
 * record of seed 20261225: the declared fit's soft pad, 60 ksi, demands
 * 0.136, and the bed's 6000 ksi pad slides at the true mu 0.1433, above
 * 1.02 d, where the search stopped at 0.1389). */
#include <math.h>
#include <stdio.h>

#include "effect.h"

static int evidence(const wr_residual_features *f, char *buf, size_t n) {
  int points = fabs(f->decay_large) > 0.005;
  snprintf(buf, n, "peak error at large amplitudes %+.2f%% of theta0%s; the model's friction demand |Fh|/Fv %.3f",
           100 * f->decay_large, points ? ": points to it" : ": weak", f->friction_demand);
  return points;
}

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  double dm = f->friction_demand;
  if (isfinite(dm) && dm > 0.02) {
    const double r[4] = {0.995, 0.985, 0.97, 0.94};
    for (int k = 0; k < 4; ++k) s->x[s->n++][0] = r[k] * dm;
    s->lo[0] = 0.7 * dm, s->hi[0] = 1.02 * dm;
    return;
  }
  s->x[s->n++][0] = 0.15;
  s->x[s->n++][0] = 0.3;
  s->x[s->n++][0] = 0.6;
}

const wr_effect_entry wr_effect_friction = {
    .name = "friction / sliding",
    .adds = "the friction coefficient of the pad (sliding at impacts)",
    .np = 1,
    .ids = {WR_PAR_PAD_FRICTION},
    .evidence = evidence,
    .start = start,
    .ladder_hi_scale = 1.1 / 1.02,
};
