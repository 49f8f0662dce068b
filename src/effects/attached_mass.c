/* An attached mass on a flexible connection (src/attached.c): the heaviest
 * block of the geometry sways along the body's x axis on its fixings (the
 * block of Systems 2 and 3 is held by threaded bars, thesis A.5) rather than
 * with a bending column.  Evidence: a peak in the residual's spectrum above
 * the rocking band.  Start: the connection's frequency at that peak, and at
 * 0.7 and 1.5 times it (the coupled frequency differs from the connection's
 * own), 3% damping; and the stiff limit (200 Hz), so that the mass on its
 * connection never fits worse than the rigid body. */
#include <math.h>

#include "effect.h"

static int applicable(const wr_model_def *d) {
  return d->has_geometry && d->geometry.n_blocks > 0 && d->flex.modes <= 0 && !d->attached.enabled;
}

void wr_effect_frequency_start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f,
                               wr_effect_start *s) {
  wr_effect_start_nan(s, 2);
  double f0 = f->spec_freq > 1 && f->spec_freq < 200 ? f->spec_freq : 10;
  const double mult[] = {1, 0.7, 1.5};
  for (int k = 0; k < 3; ++k) s->x[s->n][0] = f0 * mult[k], s->x[s->n][1] = 0.03, s->n++;
  /* the stiff limit (the upper bound): never worse than the rigid connection */
  s->x[s->n][0] = 200, s->x[s->n][1] = 0.03, s->n++;
}

const wr_effect_entry wr_effect_attached_mass = {
    .name = "attached mass on a flexible connection",
    .adds = "the heaviest block swaying on its connection (frequency, damping)",
    .np = 2,
    .ids = {WR_PAR_ATTACHED_FREQ, WR_PAR_ATTACHED_DAMPING},
    .applicable = applicable,
    .evidence = wr_effect_spectral_evidence,
    .start = wr_effect_frequency_start,
};
