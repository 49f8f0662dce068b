/* A flexible column: the column's bending (with its blocks) coupled to the
 * rocking (src/flex.c), its stiffness as the EI factor of the gross section
 * and its damping.  Two forms: (0) the first mode alone with its own modal
 * damping ratio, (1) the first three modes damped stiffness-proportionally
 * (flexible.damping_law: stiffness; zeta_k = zeta_1 omega_k / omega_1, the
 * damping a material's stiffness-proportional loss gives a beam).  The
 * bed's flexible column is three modes of that law: winkrock's one mode
 * rang 2x after each impact (theta 1.58e-3 rad RMS off the bed at its own
 * EI, three stiffness-proportional modes 3.9e-5; tests/bed/flexcheck.py),
 * while test_diagnose's record is winkrock's own one mode at 2%, whose
 * start points in the three-mode form all fit worse than the current model
 * (docs/measured.md): so both forms are screened and the search goes on in
 * the one whose best start fits best.  Needs the body by geometry.
 * Evidence: a peak in the residual's spectrum above the rocking band.
 * Start: the EI factor whose fixed-base first mode sits at that peak, and 2,
 * 4, 8, 16 and 32 times it (a factor 1.4 in frequency apart): the rocking
 * column's coupled frequency lies below its fixed-base one (the corner acts
 * as a pin), so the peak reads low.  And the rigid limit (EI x 100), so that
 * adding the mode can never fit worse than the column without it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "effect.h"
#include "winkrock/modes.h"

/* the EI factor whose first fixed-base mode is at f_hz (EI scales omega^2) */
static double ei_for_frequency(const wr_model_def *d, double f_hz) {
  if (!d->has_geometry || !(f_hz > 0)) return NAN;
  wr_flex_def fx = d->flex;
  if (!(fx.modulus > 0)) fx.modulus = d->units.system == WR_UNITS_KIP_IN_S ? 3825.0 : 3825.0 * 6894757.29;
  if (fx.elements <= 0) fx.elements = 20;
  fx.ei_factor = 1;
  wr_modes m;
  wr_error e;
  memset(&m, 0, sizeof m);
  double ei = NAN;
  if (wr_column_modes(&d->geometry, &fx, 1, &m, &e) == WR_OK && m.n_modes >= 1) {
    double f1 = m.omega[0] / (2 * M_PI);
    ei = (f_hz / f1) * (f_hz / f1);
  }
  wr_modes_free(&m);
  return ei;
}

double wr_effect_flex_frequency(const wr_model_def *d, double ei) {
  double e1 = ei_for_frequency(d, 1.0); /* EI factor of a 1 Hz mode: f = sqrt(ei / e1) Hz */
  return e1 > 0 && ei > 0 ? sqrt(ei / e1) : NAN;
}

int wr_effect_spectral_evidence(const wr_residual_features *f, char *buf, size_t n) {
  int points = f->spec_ratio > 30;
  snprintf(buf, n, "residual spectral peak at %.3g Hz, %.3g x the median power above the rocking band%s", f->spec_freq,
           f->spec_ratio, points ? ": points to it" : ": weak");
  return points;
}

static void start(const wr_model_def *d, const wr_record *rec, const wr_residual_features *f, wr_effect_start *s) {
  wr_effect_start_nan(s, 2);
  double ei = ei_for_frequency(d, f->spec_freq);
  if (!(isfinite(ei) && ei > 1e-3 && ei < 100)) ei = 1;
  const double mult[] = {1, 2, 4, 8, 16, 32};
  for (int k = 0; k < 6; ++k)
    if (ei * mult[k] <= 100) s->x[s->n][0] = ei * mult[k], s->x[s->n][1] = 0.02, s->n++;
  /* the rigid limit (the upper bound): the fit is never worse than without the mode */
  s->x[s->n][0] = 100, s->x[s->n][1] = 0.02, s->n++;
  s->lo[0] = fmax(1e-3, ei / 3), s->hi[0] = 100;
}

static int no_attached(const wr_model_def *d) { return wr_effect_has_geometry_no_modes(d) && !d->attached.enabled; }

/* form k into a definition without modes: the first mode with the defaults
 * of fit.c's parameter setter (column modulus, 20 elements, 2%), then for
 * form 1 three modes under the stiffness-proportional law */
static void form(wr_model_def *d, int k) {
  wr_error e;
  if (d->flex.modes <= 0 && wr_param_set(d, NULL, WR_PAR_EI_FACTOR, 1.0, &e) != WR_OK) return;
  d->flex.modes = k == 1 ? 3 : 1;
  d->flex.damping_law = k == 1 ? WR_MODAL_DAMPING_STIFFNESS : WR_MODAL_DAMPING_RATIOS;
}

const wr_effect_entry wr_effect_flex_mode = {
    .name = "flexible column mode",
    .adds = "the column's bending: its first mode with its own damping ratio, or three modes damped "
            "stiffness-proportionally (EI factor, first-mode damping ratio)",
    .np = 2,
    .ids = {WR_PAR_EI_FACTOR, WR_PAR_MODE_DAMPING},
    .applicable = no_attached,
    .evidence = wr_effect_spectral_evidence,
    .start = start,
    .n_forms = 2,
    .form = form,
    .form_names = {"one mode, its own damping ratio", "three modes, stiffness-proportional damping"},
};
