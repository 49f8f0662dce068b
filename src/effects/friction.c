/* Friction / sliding: the Coulomb coefficient of the pad's tangential
 * springs (sliding at the impacts when it is low).  Evidence: the peaks
 * mismatch at large amplitudes (a slide at impact takes energy the pad
 * law does not).  Start: 0.15, 0.3 and 0.6 of a typical concrete-grout
 * interface range. */
#include <math.h>
#include <stdio.h>

#include "effect.h"

static int evidence(const wr_residual_features *f, char *buf, size_t n) {
  int points = fabs(f->decay_large) > 0.005;
  snprintf(buf, n, "peak error at large amplitudes %+.2f%% of theta0%s", 100 * f->decay_large, points ? ": points to it" : ": weak");
  return points;
}

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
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
};
