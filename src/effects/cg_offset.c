/* Centre-of-mass offset cg_x: the two corners see slendernesses
 * alpha -+ cg_x / h.  Evidence: the half-cycle asymmetry.  Start: the
 * inclination that explains the record's T/4 asymmetry (Eq 3-10) as an
 * offset, cg_x = beta h, either sign. */
#include <math.h>

#include "effect.h"


static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  double beta[4];
  int nb = wr_effect_beta_starts(d, f, beta);
  for (int k = 0; k < nb; ++k) {
    double e = beta[k] * d->body.cg_y;
    if (e > 0.3 * d->body.half_width) e = 0.3 * d->body.half_width;
    s->x[s->n++][0] = d->body.cg_x + e;
    s->x[s->n++][0] = d->body.cg_x - e;
  }
}

/* the twin: the inclination beta = -(cg_x - cg_x0) / h_cg (inclination.c) */
static void to_twin(const wr_model_def *d, const double *v, double *tv) {
  tv[0] = -(v[0] - d->body.cg_x) / d->body.cg_y;
}

const wr_effect_entry wr_effect_cg_offset = {
    .name = "centre-of-mass offset",
    .adds = "the centre of mass off the column axis by cg_x",
    .np = 1,
    .ids = {WR_PAR_CG_X},
    .evidence = wr_effect_asymmetry_evidence,
    .start = start,
    .twin = "base inclination",
    .to_twin = to_twin,
};
