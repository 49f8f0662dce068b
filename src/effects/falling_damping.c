/* Dissipation while falling (MFRM form, Eq 3-24; src/falling.c): a
 * rotational dashpot acting while the body falls toward the upright, where
 * the thesis's MFRM puts the continuous loss, beside Rayleigh ALPHA's loss
 * everywhere.  Evidence: the model's peaks decay slower than the record's.
 * Start: a moment -c theta_dot drains the rocking energy at c <theta_dot^2>;
 * acting half the time, the amplitude decays as exp(-c t / (4 I_o)), so
 * c = 4 I_o x the growth rate of ln(|peak_model| / |peak_data|), with a
 * third and three times that. */
#include <math.h>

#include "effect.h"

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  double b = d->body.half_width;
  double io = d->body.inertia_cg + d->body.mass * (b * b + d->body.cg_y * d->body.cg_y);
  wr_effect_decay_starts(s, d->body.falling_damping, 4 * io, f->decay_rate);
}

const wr_effect_entry wr_effect_falling_damping = {
    .name = "dissipation while falling (MFRM)",
    .adds = "a rotational dashpot acting while the body falls toward the upright (Eq 3-24)",
    .np = 1,
    .ids = {WR_PAR_FALLING},
    .evidence = wr_effect_decay_evidence,
    .start = start,
};
