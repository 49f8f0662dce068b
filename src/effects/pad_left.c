/* The pad stiffer or softer under the left half of the base (s < 0).
 * Evidence: the half-cycle asymmetry.  Start: a softer and a stiffer side
 * (x0.5, x2); the local search refines. */
#include "effect.h"


void wr_effect_pad_side_start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f,
                              wr_effect_start *s) {
  wr_effect_start_nan(s, 1);
  s->x[s->n++][0] = 0.5;
  s->x[s->n++][0] = 2.0;
}

const wr_effect_entry wr_effect_pad_left = {
    .name = "left pad stiffness",
    .adds = "a stiffness factor on the pad under s < 0",
    .np = 1,
    .ids = {WR_PAR_PAD_LEFT},
    .evidence = wr_effect_asymmetry_evidence,
    .start = wr_effect_pad_side_start,
};
