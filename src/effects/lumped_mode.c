/* A flexible mode of a body given by M, I and CG (no geometry, so no beam
 * modes): half the mass at the CG on a spring-dashpot along the body's x
 * axis (the attached-mass element, src/attached.c), a lumped first mode.
 * Evidence and start as attached_mass.c. */
#include "effect.h"

static int applicable(const wr_model_def *d) { return !d->has_geometry && !d->attached.enabled; }

const wr_effect_entry wr_effect_lumped_mode = {
    .name = "flexible mode (lumped)",
    .adds = "half the body's mass at its CG on a spring along the body x axis (frequency, damping)",
    .np = 2,
    .ids = {WR_PAR_ATTACHED_FREQ, WR_PAR_ATTACHED_DAMPING},
    .applicable = applicable,
    .evidence = wr_effect_spectral_evidence,
    .start = wr_effect_frequency_start,
};
