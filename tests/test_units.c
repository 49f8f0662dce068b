/* Unit systems: the same specimen declared in kip-in-s and in N-m-s must give
 * the same motion.  Independent answer: dimensional consistency - angles and
 * times are unit-free, and energies convert by 1 kip*in = 112.98483 J
 * (1 kip = 4448.2216 N, 1 in = 0.0254 m; 1 ksi = 6.8947573e6 Pa).  The two
 * runs use different numbers throughout, so a unit slip anywhere (gravity,
 * weight/mass, pad modulus, tolerance scaling) shows.  Tolerance 2e-5
 * relative: each run is accurate to its own rtol = 1e-8. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "winkrock/case.h"

static const char *kis =
    "units: kip-in-s\n"
    "body:\n"
    "  column: {width: 14, height: 66, depth: 14, weight: 1.18}\n"
    "  blocks:\n"
    "    - {width: 50, height: 12, depth: 50, weight: 2.38, bottom: 36.5}\n"
    "pad: {modulus: 6000, thickness: 1, springs: 64, damping_ratio: 0.05}\n"
    "initial: {drift: 0.03}\n"
    "solver: {rtol: 1.0e-8, duration: 0.7, output_rate: 20000}\n";

/* the same in SI: in -> m (x 0.0254), kip -> N (x 4448.2216), ksi -> Pa */
static const char *si =
    "units: N-m-s\n"
    "body:\n"
    "  column: {width: 0.3556, height: 1.6764, depth: 0.3556, weight: 5248.9015}\n"
    "  blocks:\n"
    "    - {width: 1.27, height: 0.3048, depth: 1.27, weight: 10586.7674, bottom: 0.9271}\n"
    "pad: {modulus: 4.13685438e10, thickness: 0.0254, springs: 64, damping_ratio: 0.05}\n"
    "initial: {drift: 0.03}\n"
    "solver: {rtol: 1.0e-8, duration: 0.7, output_rate: 20000}\n";

typedef struct { double t4, peak2, t_peak2, e_ref, w; } outs;

static outs run(const char *text) {
  outs o = {NAN, NAN, NAN, NAN, NAN};
  wr_case c;
  wr_error err;
  wr_model *m;
  wr_result r;
  if (wr_case_parse_string(text, &c, &err) != WR_OK || wr_model_create(&c.model, &m, &err) != WR_OK) {
    printf("FAIL setup: %s\n", err.message);
    return o;
  }
  if (wr_model_run(m, &r, &err) != WR_OK) printf("run: %s\n", err.message);
  const wr_table *t = &r.series;
  int ct = wr_table_col(t, "theta");
  /* first zero crossing, then the extreme of the next half cycle */
  for (size_t i = 1; i < t->nrows; ++i) {
    double a = wr_table_at(t, i - 1, ct), b = wr_table_at(t, i, ct);
    if (isnan(o.t4) && a * b < 0) {
      double ta = wr_table_at(t, i - 1, 0), tb = wr_table_at(t, i, 0);
      o.t4 = ta + (tb - ta) * a / (a - b);
    }
    if (!isnan(o.t4) && b < 0 && (isnan(o.peak2) || b < o.peak2)) {
      o.peak2 = b;
      o.t_peak2 = wr_table_at(t, i, 0);
    }
  }
  o.e_ref = r.stats.energy_ref;
  o.w = c.model.body.mass * c.model.units.g;
  wr_result_free(&r);
  wr_model_destroy(m);
  return o;
}

int main(void) {
  outs a = run(kis), b = run(si);
  CHECK_REL(b.w, a.w * 4448.2216, 1e-7, "weight: N = kip x 4448.2216");
  CHECK_REL(b.t4, a.t4, 2e-5, "first quarter period [s] the same in both systems");
  CHECK_REL(b.peak2, a.peak2, 2e-5, "second peak [rad] the same in both systems");
  CHECK_REL(b.t_peak2, a.t_peak2, 2e-5, "time of the second peak [s] the same");
  CHECK_REL(b.e_ref, a.e_ref * 112.98483, 2e-5, "released energy: J = kip*in x 112.98483");
  CHECK_DONE();
}
