/* Base inclination beta (Eq 3-8): the foundation tilted so that gravity
 * leans toward -x.  Evidence: the half cycles on the two corners differ
 * (T/4 and peaks).  Start: the beta that gives the linearised inclined-base
 * SRM (Eq 3-9, 3-10) the record's own T/4 asymmetry at its mean half-cycle
 * amplitude, with either sign (which side is the longer one depends on the
 * sign convention of the tilt; both are evaluated). */
#include <math.h>
#include <stdio.h>

#include "effect.h"

int wr_effect_asymmetry_evidence(const wr_residual_features *f, char *buf, size_t n) {
  int points = fabs(f->asym_qp) > 0.01 || fabs(f->asym_peak) > 0.01;
  snprintf(buf, n, "half-cycle asymmetry (pos - neg): T/4 error %+.2f%%, peak error %+.2f%% (record's own T/4 asymmetry %+.2f%%)%s",
           100 * f->asym_qp, 100 * f->asym_peak, 100 * f->data_asym_qp, points ? ": points to it" : ": weak");
  return points;
}

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  double beta[4];
  int nb = wr_effect_beta_starts(d, f, beta);
  for (int k = 0; k < nb; ++k) {
    s->x[s->n++][0] = beta[k];
    s->x[s->n++][0] = -beta[k];
  }
}

/* the twin: a CG offset cg_x = -beta h_cg gives the corners the same
 * slendernesses alpha -+ beta to first order (Eq 3-8..3-10) */
static void to_twin(const wr_model_def *d, const double *v, double *tv) { tv[0] = d->body.cg_x - v[0] * d->body.cg_y; }

const wr_effect_entry wr_effect_inclination = {
    .name = "base inclination",
    .adds = "the foundation tilted by beta (Eq 3-8)",
    .np = 1,
    .ids = {WR_PAR_PAD_INCLINATION},
    .evidence = wr_effect_asymmetry_evidence,
    .start = start,
    .twin = "centre-of-mass offset",
    .to_twin = to_twin,
};
