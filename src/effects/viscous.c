/* Continuous viscous dissipation: mass-proportional (Rayleigh ALPHA)
 * damping of the body, as the thesis FE had (section 3.6).  Evidence: the
 * model's peaks decay slower than the record's.  Start: a mass-proportional
 * damping force -alpha M v drains the rocking energy at about alpha E (the
 * kinetic energy averages half of it), so the amplitude ratio
 * |model|/|data| grows as exp(alpha t / 2): alpha = 2 x the fitted growth
 * rate of ln(|peak_model| / |peak_data|), with a third and three times that. */
#include <math.h>
#include <stdio.h>

#include "effect.h"

int wr_effect_decay_evidence(const wr_residual_features *f, char *buf, size_t n) {
  int points = f->decay_rate > 0 && f->decay_small - f->decay_large > 0.005;
  snprintf(buf, n, "peak error at small amplitudes %+.2f%% vs large %+.2f%% of theta0; model/data peak ratio grows at %+.3g /s%s",
           100 * f->decay_small, 100 * f->decay_large, f->decay_rate,
           points ? ": the model decays too slowly: points to it" : ": weak");
  return points;
}

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  wr_effect_decay_starts(s, d->body.rayleigh_alpha, 2, f->decay_rate);
}

const wr_effect_entry wr_effect_viscous = {
    .name = "continuous viscous dissipation",
    .adds = "mass-proportional damping of the body (Rayleigh ALPHA)",
    .np = 1,
    .ids = {WR_PAR_RAYLEIGH},
    .evidence = wr_effect_decay_evidence,
    .start = start,
};
