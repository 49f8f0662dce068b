/* The diagnose loop on records with an undeclared effect (issue 5, part 5).
 *
 * Records are generated from the model with an effect the case does not
 * declare, sampled at 120 Hz as the thesis's LEDs were, with Gaussian sensor
 * noise sigma = 2e-5 rad (about 1.3e-3 in at the 66 in top: the LED
 * resolution order), an unknown release after 0.3 s of rest, and, for the
 * control, no hidden effect.  System 1 at 3% drift, 2.5 s, N = 8 springs
 * (the truth and the fitted model share the discretisation, so the fitted
 * model can reach the noise floor).
 *
 * Tolerances, and why:
 *  - the control must add nothing: the declared model reaches the noise
 *    level (NRMS <= 2 sigma / theta0), so no effect beats dBIC < -10;
 *  - beta = 0.01 rad must be named first, recovered within 10% and the error
 *    cut at least 10-fold.  The noise alone would allow a far tighter
 *    estimate (sigma / sqrt(n) over ~300 samples); what limits it is the
 *    optimiser's convergence with the base parameters refitted jointly
 *    (pad modulus and release time trade off against beta) -- measured here
 *    at 4%, so 10% leaves margin without hiding a wrong answer (a CG offset
 *    or offset-only explanation gives beta = 0, and an error cut of < 3x). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "winkrock/case.h"
#include "winkrock/diagnose.h"

static wr_model_def declared(void) {
  wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
  d.pad.n_springs = 8;
  d.solver.duration = 2.5;
  return d;
}

static int run(const char *label, wr_param_id hidden, double value, wr_diagnosis *dg) {
  wr_model_def d = declared(), truth = d;
  wr_error e;
  if (hidden < WR_PAR_COUNT) wr_param_set(&truth, NULL, hidden, value, &e);
  wr_synth_opts so = wr_default_synth_opts();
  so.noise = 2e-5;
  so.pre_time = 0.3;
  so.seed = 3;
  wr_table tab;
  if (wr_synth_record(&truth, &so, &tab, &e) != WR_OK) {
    printf("FAIL %s: synthetic record: %s\n", label, e.message);
    return -1;
  }
  wr_record rec;
  wr_record_opts ro = wr_default_record_opts();
  ro.duration = 2.5;
  if (wr_record_from_table(&tab, label, &d, NULL, &ro, &rec, &e) != WR_OK) {
    printf("FAIL %s: record: %s\n", label, e.message);
    wr_table_free(&tab);
    return -1;
  }
  wr_status st = wr_diagnose(&d, &rec, NULL, dg, &e);
  printf("%s: %s (%d runs, %.1f s)\n", label, dg->verdict, dg->runs, dg->seconds);
  wr_diagnosis_write_markdown(dg, &d, "cases/system1_free_3pct.yaml", label, stdout);
  wr_record_free(&rec);
  wr_table_free(&tab);
  return st == WR_OK ? 0 : -1;
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  wr_diagnosis dg;
  /* control: no hidden effect */
  if (run("control", WR_PAR_COUNT, 0, &dg) == 0) {
    CHECK_TRUE(dg.n_kept == 0, "control record: nothing added");
    CHECK_TRUE(strstr(dg.verdict, "noise level") != NULL, "control record: verdict says the noise level is reached");
    CHECK_NEAR(dg.final.after.nrms_theta, 0, 2 * 2e-5 / 0.03, "control: NRMS within 2 sigma/theta0");
  } else {
    CHECK_TRUE(0, "control diagnose ran");
  }
  wr_diagnosis_free(&dg);
  /* hidden base inclination beta = 0.01 rad (the grout pads of Fig 3-11) */
  if (run("beta", WR_PAR_PAD_INCLINATION, 0.01, &dg) == 0) {
    CHECK_TRUE(dg.n_kept >= 1 && dg.kept[0] == WR_EFF_INCLINATION, "hidden beta: base inclination named first");
    double beta = wr_param_get(&dg.final.def, NULL, WR_PAR_PAD_INCLINATION);
    CHECK_REL(beta, 0.01, 0.10, "hidden beta: recovered [rad] (true 0.01)");
    CHECK_TRUE(dg.final.after.nrms_theta * 10 <= dg.declared.after.nrms_theta, "hidden beta: error cut >= 10x");
    printf("     NRMS %.4f -> %.4f\n", dg.declared.after.nrms_theta, dg.final.after.nrms_theta);
  } else {
    CHECK_TRUE(0, "beta diagnose ran");
  }
  wr_diagnosis_free(&dg);
  CHECK_DONE();
}
