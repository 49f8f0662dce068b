/* The pad stiffer or softer under the right half of the base (s > 0);
 * as pad_left.c. */
#include "effect.h"


const wr_effect_entry wr_effect_pad_right = {
    .name = "right pad stiffness",
    .adds = "a stiffness factor on the pad under s > 0",
    .np = 1,
    .ids = {WR_PAR_PAD_RIGHT},
    .evidence = wr_effect_asymmetry_evidence,
    .start = wr_effect_pad_side_start,
};
