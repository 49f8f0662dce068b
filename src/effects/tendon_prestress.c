/* Tendon prestress F_PT off nominal (losses).  Evidence: as tendon_ea.c.
 * Start: the declared F_PT moved by the difference of the record's and the
 * model's tendon force at the release (both at the same drift), and
 * 0.75 / 1.25 of the declared value. */
#include <math.h>
#include <stdio.h>

#include "effect.h"


static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  double p = d->tendons[0].prestress, dp = f->tendon_release_diff;
  if (isfinite(dp) && p + dp > 0) s->x[s->n++][0] = p + dp;
  s->x[s->n++][0] = 0.75 * p;
  s->x[s->n++][0] = 1.25 * p;
}

const wr_effect_entry wr_effect_tendon_prestress = {
    .name = "tendon prestress",
    .adds = "the strand's prestress F_PT (all strands scaled alike)",
    .np = 1,
    .ids = {WR_PAR_TENDON_PRESTRESS},
    .applicable = wr_effect_has_tendons,
    .evidence = wr_effect_tendon_evidence,
    .start = start,
};
