/* Tendon stiffness EA off nominal.  Evidence: the tendon channel misfits,
 * or the T/4 error trends with the amplitude.  Start: EA scaled by the
 * ratio of the record's tendon-force swing to the model's (the swing above
 * the force at rest is about EA/L_u times the elongation). */
#include <math.h>
#include <stdio.h>

#include "effect.h"

int wr_effect_tendon_evidence(const wr_residual_features *f, char *buf, size_t n) {
  int points = (isfinite(f->nrms_tendon) && f->nrms_tendon > 0.05) || fabs(f->qp_trend) > 1;
  snprintf(buf, n, "tendon channel NRMS %.3g (swing ratio data/model %.3g); T/4 error vs amplitude slope %+.3g /rad%s",
           f->nrms_tendon, f->tendon_swing_ratio, f->qp_trend, points ? ": points to it" : ": weak");
  return points;
}

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  double ea = d->tendons[0].ea, r = f->tendon_swing_ratio;
  if (isfinite(r) && r > 0.2 && r < 5) s->x[s->n++][0] = ea * r;
  s->x[s->n++][0] = 0.7 * ea;
  s->x[s->n++][0] = 1.4 * ea;
}

const wr_effect_entry wr_effect_tendon_ea = {
    .name = "tendon stiffness EA",
    .adds = "the strand's axial rigidity EA (all strands scaled alike)",
    .np = 1,
    .ids = {WR_PAR_TENDON_EA},
    .applicable = wr_effect_has_tendons,
    .evidence = wr_effect_tendon_evidence,
    .start = start,
};
