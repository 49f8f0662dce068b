/* The diagnose loop on records with an undeclared effect (issue 5, part 5).
 *
 * Each record is generated from the model with an effect the case does not
 * declare and sampled like the thesis's LED records: 120 Hz, Gaussian sensor
 * noise sigma = 2e-5 rad on theta (about 1.3e-3 in at the 66 in top, the
 * order of the LED resolution), a sensor offset of 3e-4 rad, and an unknown
 * release after 0.3 s of rest.  2.5 s of record, N = 8 springs (16 for the
 * tendon-EA record, see main): the truth and
 * the fitted model share the discretisation, so a correct model reaches the
 * noise floor.  The record ends still rocking, so its offset is unknown to
 * the preparation and is fitted (profiled) with the release time.
 *
 * Tolerances, and why:
 *  - control (no hidden effect): nothing added, and the declared fit at the
 *    noise floor, NRMS <= 2 sigma / theta0 (white noise gives sigma/theta0;
 *    the factor 2 leaves room for the model's numerical noise and a
 *    non-converged last digit of the optimiser);
 *  - a hidden effect must be the first one kept, its value recovered within
 *    the stated tolerance, the error cut by the stated factor.  The noise
 *    alone would allow a far tighter estimate (sigma / sqrt(n) over ~300
 *    samples); what limits the recovery is the optimiser's convergence with
 *    the base parameters refitted jointly (pad modulus and damping trade off
 *    against the effect).  Measured (two-stage screening): beta 0.7% off,
 *    the EI factor of the flexible mode 9% off, tendon EA 0.0% off; the
 *    tolerances (5%, 15%, 5%) leave margin without admitting a wrong answer
 *    (an offset-only or a pad-factor explanation leaves the parameter at
 *    its declared value, 100% off).  The inclination's first-order twin, a
 *    CG offset, is accepted only at the equivalent value -beta h_cg (5%).
 *    Seen before the twin refit (diagnose.c, twin_check): the CG offset
 *    named, -0.397 in for -0.394 in, the inclination's own search stopped
 *    at NRMS 0.0013 to the offset's 0.0009; the twin refit from the
 *    equivalent value now names the inclination.
 *  - the final fit at the noise floor, NRMS <= 2 sigma / theta0 as for the
 *    control, and the error cut: at least 10x for beta and the tendon, 3x
 *    for the flexible mode.  Since issue 10 the declared fit may choose the
 *    pad's law and damping up to 5x critical, and on the flexible-mode record
 *    it mimics the mode to NRMS 0.0033 (5.5x the noise, was 0.046): a 5x cut
 *    would have to go below the noise, so the noise floor is the test there
 *    (3x is issue 10's goal).  Measured: beta 35x, flexible mode 4.7x to the
 *    noise floor, tendon 26x. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "winkrock/diagnose.h"

/* springs of the record and of the diagnosis (8; the tendon-EA record 16, see main) */
static int g_springs = 8;

static int run(const char *label, const char *case_path, wr_param_id hidden, double value, int top,
               wr_diagnosis *dg, wr_model_def *declared) {
  wr_model_def d = load_case_def(case_path);
  d.pad.n_springs = g_springs;
  d.solver.duration = 2.5;
  wr_model_def truth = d;
  wr_error e;
  if (hidden < WR_PAR_COUNT && wr_param_set(&truth, NULL, hidden, value, &e) != WR_OK) {
    printf("FAIL %s: %s\n", label, e.message);
    return -1;
  }
  wr_synth_opts so = wr_default_synth_opts();
  so.noise = 2e-5;
  so.offset = 3e-4;
  so.pre_time = 0.3;
  so.seed = 3;
  so.top = top;
  so.noise_force = 0.01; /* kip, the tendon channel */
  wr_table tab;
  if (wr_synth_record(&truth, &so, &tab, &e) != WR_OK) {
    printf("FAIL %s: synthetic record: %s\n", label, e.message);
    return -1;
  }
  wr_record rec;
  wr_record_opts ro = wr_default_record_opts();
  ro.duration = 2.5;
  wr_status st = wr_record_from_table(&tab, label, &d, NULL, &ro, &rec, &e);
  wr_table_free(&tab);
  if (st != WR_OK) {
    printf("FAIL %s: record: %s\n", label, e.message);
    return -1;
  }
  wr_diagnose_opts o = wr_default_diagnose_opts();
  o.springs_auto = 0; /* the truth's N: the fitted model can reach the noise floor */
  st = wr_diagnose(&d, &rec, &o, dg, &e);
  printf("\n== %s: %s (%d runs, %.1f s)\n", label, dg->verdict, dg->runs, dg->seconds);
  wr_diagnosis_write_markdown(dg, &d, case_path, label, stdout);
  wr_record_free(&rec);
  *declared = d;
  return st == WR_OK ? 0 : -1;
}

/* twin: an entry that acts on the record as the hidden one does to first
 * order, with twin_scale times the hidden value (-1 if none) */
static void hidden_case2(const char *label, const char *case_path, wr_param_id p, double value, int top,
                         const char *want_name, double rel_tol, double cut, const char *twin_name, wr_param_id twin_p,
                         double twin_scale);

static void hidden_case(const char *label, const char *case_path, wr_param_id p, double value, int top,
                        const char *want_name, double rel_tol, double cut) {
  hidden_case2(label, case_path, p, value, top, want_name, rel_tol, cut, NULL, WR_PAR_COUNT, 0);
}

static void hidden_case2(const char *label, const char *case_path, wr_param_id p, double value, int top,
                         const char *want_name, double rel_tol, double cut, const char *twin_name, wr_param_id twin_p,
                         double twin_scale) {
  wr_effect_id want = wr_effect_lookup(want_name);
  wr_effect_id twin = twin_name ? wr_effect_lookup(twin_name) : -1;
  wr_diagnosis dg;
  wr_model_def d;
  char what[160];
  if (run(label, case_path, p, value, top, &dg, &d) != 0) {
    snprintf(what, sizeof what, "%s: diagnose ran", label);
    CHECK_TRUE(0, what);
    wr_diagnosis_free(&dg);
    return;
  }
  if (twin >= 0 && dg.n_kept >= 1 && dg.kept[0] == twin) {
    snprintf(what, sizeof what, "%s: '%s' named first, as its first-order twin '%s'", label, wr_effect_name(want),
             wr_effect_name(twin));
    CHECK_TRUE(1, what);
    snprintf(what, sizeof what, "%s: %s recovered as the twin's equivalent (true %g x %g)", label,
             wr_param_describe(twin_p)->name, value, twin_scale);
    CHECK_REL(wr_param_get(&dg.final.def, &dg.final.extra, twin_p), value * twin_scale, rel_tol, what);
  } else {
    snprintf(what, sizeof what, "%s: '%s' named first", label, wr_effect_name(want));
    CHECK_TRUE(dg.n_kept >= 1 && dg.kept[0] == want, what);
    snprintf(what, sizeof what, "%s: %s recovered (true %g)", label, wr_param_describe(p)->name, value);
    CHECK_REL(wr_param_get(&dg.final.def, &dg.final.extra, p), value, rel_tol, what);
  }
  snprintf(what, sizeof what, "%s: error cut >= %gx (NRMS %.4f -> %.4f)", label, cut, dg.declared.after.nrms_theta,
           dg.final.after.nrms_theta);
  CHECK_TRUE(dg.final.after.nrms_theta * cut <= dg.declared.after.nrms_theta, what);
  snprintf(what, sizeof what, "%s: final fit at the noise floor", label);
  CHECK_NEAR(dg.final.after.nrms_theta, 0, 2 * 2e-5 / 0.03, what);
  wr_diagnosis_free(&dg);
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  wr_diagnosis dg;
  wr_model_def d;
  /* control: no hidden effect */
  if (run("control", "cases/system1_free_3pct.yaml", WR_PAR_COUNT, 0, 0, &dg, &d) == 0) {
    CHECK_TRUE(dg.n_kept == 0, "control record: nothing added");
    CHECK_TRUE(strstr(dg.verdict, "noise level") != NULL, "control record: the verdict says the noise level is reached");
    CHECK_NEAR(dg.final.after.nrms_theta, 0, 2 * 2e-5 / 0.03, "control: NRMS within 2 sigma/theta0");
    CHECK_REL(wr_param_get(&dg.final.def, &dg.final.extra, WR_PAR_OFFSET), 3e-4, 0.1, "control: the sensor offset (3e-4 rad)");
  } else {
    CHECK_TRUE(0, "control diagnose ran");
  }
  wr_diagnosis_free(&dg);
  /* the grout-pad inclination of Fig 3-11, beta = 0.01 rad.  Its twin: a
   * centre-of-mass offset cg_x = -beta h_cg puts the corners at the same
   * slendernesses alpha -+ beta (Eq 3-8..3-10 against alpha -+ e / h_cg), so
   * a record of the free rigid motion tells the two apart only at second
   * order (R and I_o move with e); either is right if its value is the
   * other's equivalent, h_cg = 39.35 in for System 1 (Table 3-1: R cos alpha) */
  {
    wr_model_def s1 = load_case_def("cases/system1_free_3pct.yaml");
    hidden_case2("beta", "cases/system1_free_3pct.yaml", WR_PAR_PAD_INCLINATION, 0.01, 0, "base inclination", 0.05, 10,
                 "centre-of-mass offset", WR_PAR_CG_X, -s1.body.cg_y);
  }
  /* a 10 Hz fixed-base first mode on System 2 (EI factor 0.186 of the gross
   * section, E = 3825 ksi), measured as the top displacement */
  hidden_case("flexible mode", "cases/system2_free_3pct.yaml", WR_PAR_EI_FACTOR, 0.186, 1, "flexible column mode", 0.15, 3);
  /* controlled rocking: the strand's EA 30% below nominal (6293 -> 4405 kip).
   * At N = 8 the declared fit mimics the softer strand with a 100x softer pad
   * (63 ksi), whose own N -> 2N change of theta is 2.9-3.5e-4 rad; counted in
   * sigma_J it put the residual (NRMS 0.0159-0.0172 as the fit's path varied
   * with the formulation) at 1.4-1.5 sigma_J, on the stop rule's edge, and at
   * 1.48 the loop stopped with "more springs are needed".  That verdict is the
   * loop's to give; this record is made and diagnosed at N = 16 so that the
   * test is about finding EA, not about that edge (the fit at 73 ksi, its
   * change 2.0e-4 rad, the residual 0.0139 at 2.1 sigma_J). */
  g_springs = 16;
  hidden_case("tendon EA", "cases/system1_cr_5p5kip_3pct.yaml", WR_PAR_TENDON_EA, 4405, 0, "tendon stiffness EA", 0.05, 10);
  CHECK_DONE();
}
