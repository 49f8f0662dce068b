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

/* The twins.  A factor L on the left (declared L0, R0) with the modulus m
 * loads the left springs m L and the right m R0; the right factor
 * R' = R0 L0 / L with the modulus m' = m L / L0 and the left at L0 loads
 * them alike (the springs' dashpots follow their stiffness at the same
 * damping ratio), so the two name one asymmetry, up to the short refit of
 * the base: which side a record calls soft is the modulus's choice.  The
 * bed's right-soft record (right x0.4): the left factor found 2 with the
 * modulus 0.4-0.5 x the right one's. */
void wr_effect_pad_side_twin(const wr_model_def *d, const double *v, double *tv) {
  tv[0] = d->pad.left_factor * d->pad.right_factor / v[0]; /* the same for either side */
}
void wr_effect_pad_side_twin_base_left(const wr_model_def *d0, const double *v, wr_model_def *d) {
  d->pad.modulus *= v[0] / d0->pad.left_factor;
}
void wr_effect_pad_side_twin_base_right(const wr_model_def *d0, const double *v, wr_model_def *d) {
  d->pad.modulus *= v[0] / d0->pad.right_factor;
}

const wr_effect_entry wr_effect_pad_left = {
    .name = "left pad stiffness",
    .adds = "a stiffness factor on the pad under s < 0",
    .np = 1,
    .ids = {WR_PAR_PAD_LEFT},
    .evidence = wr_effect_asymmetry_evidence,
    .start = wr_effect_pad_side_start,
    .twin = "right pad stiffness",
    .to_twin = wr_effect_pad_side_twin,
    .twin_base = wr_effect_pad_side_twin_base_left,
};
