/* The pad stiffer or softer under the right half of the base (s > 0);
 * as pad_left.c, whose twin it is. */
#include "effect.h"


const wr_effect_entry wr_effect_pad_right = {
    .name = "right pad stiffness",
    .adds = "a stiffness factor on the pad under s > 0",
    .np = 1,
    .ids = {WR_PAR_PAD_RIGHT},
    .evidence = wr_effect_asymmetry_evidence,
    .start = wr_effect_pad_side_start,
    .twin = "left pad stiffness",
    .to_twin = wr_effect_pad_side_twin,
    .twin_base = wr_effect_pad_side_twin_base_right,
};
