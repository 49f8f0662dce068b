/* Unbonded post-tensioned tendons (MODEL.md section 1, 5; thesis Chapter 4).
 * Independent answers, each named where it is used:
 *  - the analytic Jacobian against difference quotients;
 *  - rigid-limit elongation from the geometry of a rigid rotation about the
 *    corner (closed form below), whose slope at theta -> 0 is b (Eq 4-10);
 *  - with the thesis pad the elongation falls below it, more for larger F_PT
 *    (the trend of Fig 4-16): the contact zone moves the rotation centre in;
 *  - contact length under weight + tendon: sqrt(2 V/(k_w theta)), V the total
 *    vertical load (vertical equilibrium of a tensionless bed);
 *  - energy conservation with the tendon and no damping or friction;
 *  - yield: a strand pulled past F_y flows to F_y and keeps its plastic
 *    elongation, so it comes back with F_PT - k p (elastic-plastic law). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"
#include "winkrock/case.h"

static const double H = 66.0, D = 30.0, b = 7.0;

static wr_model_def with_tendon(double drift, int n, double fpt) {
  wr_model_def d = system1_def(drift, n);
  d.n_tendons = 1;
  d.tendons[0] = (wr_tendon_def){0, H, 0, -D, 0.153 * 28500, 0, fpt, 0, 0};
  return d;
}

/* tendon elongation for a rigid rotation theta about the -x corner, the base
 * centre held at x = 0: the top anchor is at (-H sin th, b sin th + H cos th),
 * the foundation anchor at (0, -D) */
static double rigid_elongation(double th) {
  double ax = -H * sin(th), ay = b * sin(th) + H * cos(th) + D;
  return hypot(ax, ay) - (H + D);
}

static double static_elongation(wr_model_def d, double th, double *tforce, double *cl) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_static_state s;
  wr_model_static_tilt(m, th, 0.0, &s, &err);
  if (tforce) *tforce = s.tendon_force;
  if (cl) *cl = s.contact_length;
  wr_model_destroy(m);
  return s.tendon_elongation;
}

int main(void) {
  /* ---- Jacobian with a tendon, elastic and yielding ---- */
  for (int yield = 0; yield <= 1; ++yield) {
    wr_model_def d = with_tendon(0.02, 12, 5.5);
    d.pad.damping_ratio = 0.1;
    if (yield) d.tendons[0].yield_force = 8.0;
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
    wr_static_solution sol;
    wr_static_initial(m, 0.02, y, yp, &sol, &err);
    perturb_state(m, y, yp);
    long r = m->tdn.off;
    y[r] *= 1.05;                  /* off its law */
    if (yield) y[r + 1] = 0.001;   /* some plastic elongation; the trial force is beyond F_y */
    double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
    CHECK_NEAR(e, 0.0, 1e-5, yield ? "Jacobian with a yielding tendon vs difference quotients"
                                   : "Jacobian with an elastic tendon vs difference quotients");
    free(y); free(yp);
    wr_model_destroy(m);
  }
  /* ---- elongation: rigid limit, slope b, finite pad, F_PT trend ---- */
  {
    wr_model_def stiff = with_tendon(0.0, 256, 5.5);
    stiff.pad.modulus = 6e6; /* 1000 x the grout: contact length ~ 1e-3 in */
    double th = 0.01, ex = rigid_elongation(th);
    double el = static_elongation(stiff, th, NULL, NULL);
    printf("     theta %.3g: rigid-geometry elongation %.6f in, Winkler (E = 6e6 ksi) %.6f in\n", th, ex, el);
    CHECK_REL(el, ex, 2e-3, "stiff pad: elongation -> rigid rotation about the corner");
    /* the rigid geometry's slope at theta -> 0 is b exactly (Eq 4-10): at
     * theta = 1e-3 it is b - theta H D/(2(H + D)) to second order */
    stiff.pad.modulus = 6e8;
    double el3 = static_elongation(stiff, 1e-3, NULL, NULL);
    CHECK_REL(rigid_elongation(1e-3) / 1e-3, b - 1e-3 * H * D / (2 * (H + D)), 1e-5,
              "rigid geometry: elongation per radian = b - theta H D/(2(H+D))");
    CHECK_REL(el3 / 1e-3, rigid_elongation(1e-3) / 1e-3, 1e-3,
              "very stiff pad, theta = 1e-3: elongation per radian -> the rigid value (~ b)");
    double r_lo = static_elongation(with_tendon(0.0, 256, 0.18), th, NULL, NULL) / ex;
    double r_hi = static_elongation(with_tendon(0.0, 256, 10.85), th, NULL, NULL) / ex;
    printf("     thesis pad: elongation / rigid at F_PT 0.18 kip %.4f, at 10.85 kip %.4f\n", r_lo, r_hi);
    CHECK_TRUE(r_lo < 1.0 && r_hi < r_lo, "finite pad: elongation below the rigid value, falling as F_PT rises");
  }
  /* ---- contact length with the tendon's vertical load ---- */
  {
    wr_model_def d = with_tendon(0.0, 1024, 10.85);
    double th = 2e-3, T, cl;
    (void)static_elongation(d, th, &T, &cl);
    double W = d.body.mass * d.units.g, kw = d.pad.modulus * d.pad.depth / d.pad.thickness;
    /* the tendon is within 0.2 deg of vertical here: its vertical part is T cos(~0) */
    double ux = H * sin(th) / (H + D), V = W + T * sqrt(1 - ux * ux);
    CHECK_REL(cl, sqrt(2 * V / (kw * th)), 2e-3, "contact length sqrt(2(W + T_v)/(k_w theta))");
  }
  /* ---- energy with the tendon, no damping or friction ---- */
  {
    wr_model_def d = with_tendon(0.02, 32, 5.5);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 1.0;
    wr_model *m;
    wr_error err;
    wr_model_create(&d, &m, &err);
    wr_result res;
    wr_status st = wr_model_run(m, &res, &err);
    CHECK_TRUE(st == WR_OK, "tendon run completes");
    printf("     released %.5g kip*in, %ld steps\n", res.stats.energy_ref, res.stats.steps);
    CHECK_NEAR(res.stats.max_balance_error, 0.0, 1e-4, "energy conserved with a tendon (1 s, rtol 1e-10)");
    wr_result_free(&res);
    wr_model_destroy(m);
  }
  /* ---- yield and loss of prestress ---- */
  {
    wr_model_def d = with_tendon(0.03, 64, 5.5);
    double fy = 12.0;
    d.tendons[0].yield_force = fy;
    d.solver.duration = 1.0;
    wr_model *m;
    wr_error err;
    wr_model_create(&d, &m, &err);
    double k = m->tdn.k[0];
    wr_result res;
    wr_status st = wr_model_run(m, &res, &err);
    const wr_table *t = &res.series;
    int cf = wr_table_col(t, "tendon1_force"), ce = wr_table_col(t, "tendon1_elong");
    double dl0 = wr_table_at(t, 0, ce), p0 = (5.5 + k * dl0 - fy) / k;
    printf("     k = %.4g kip/in, elongation at release %.5f in, trial force %.4g kip\n", k, dl0,
           5.5 + k * dl0);
    CHECK_TRUE(st == WR_OK, "yielding run completes");
    CHECK_NEAR(wr_table_at(t, 0, cf), fy, 1e-9, "pulled past yield: the force at release is F_y");
    /* the plastic elongation read back from the outputs, p = dl - (T - F_PT)/k,
     * stays at p0 afterwards (later peaks are lower: no more yielding) */
    double worst = 0;
    for (size_t i = 0; i < t->nrows; ++i) {
      double T = wr_table_at(t, i, cf), dl = wr_table_at(t, i, ce);
      if (T > 0) worst = fmax(worst, fabs(dl - (T - 5.5) / k - p0));
    }
    CHECK_NEAR(worst, 0.0, 1e-6, "plastic elongation kept: p = (F_PT + k dl0 - F_y)/k throughout");
    printf("     prestress after yielding: %.4f kip (was 5.5)\n", 5.5 - k * p0);
    CHECK_TRUE(5.5 - k * p0 < 5.5 && p0 > 0, "prestress lost: F_PT - k p < F_PT");
    wr_result_free(&res);
    wr_model_destroy(m);
  }
  /* ---- bad tendon definitions ---- */
  {
    const char *cases[3][2] = {
        {"found_y: 0.5", "tendons[0]"}, /* foundation anchor above the pad: inside the base */
        {"area: -0.153", "tendons[0].area"},
        {"yield_force: 5.0", "tendons[0]"}, /* F_PT 5.5 beyond yield */
    };
    for (int k = 0; k < 3; ++k) {
      char txt[1024];
      snprintf(txt, sizeof txt,
               "units: kip-in-s\nbody:\n  column: {width: 14, height: 66, depth: 14, weight: 1.18}\n"
               "pad: {modulus: 6000, thickness: 1}\ninitial: {drift: 0.01}\ntendons:\n"
               "  - {body_y: 66, %s, %s, %s, prestress: 5.5}\n",
               k == 0 ? cases[0][0] : "found_y: -30", k == 1 ? cases[1][0] : "area: 0.153",
               k == 2 ? "modulus: 28500, yield_force: 5.0" : "modulus: 28500");
      wr_case c;
      wr_error err;
      wr_status st = wr_case_parse_string(txt, &c, &err);
      wr_model *m = NULL;
      if (st == WR_OK) st = wr_model_create(&c.model, &m, &err);
      wr_model_destroy(m);
      char what[600];
      snprintf(what, sizeof what, "bad tendon (%s) -> error naming %s: %s", cases[k][0], cases[k][1], err.message);
      CHECK_TRUE(st < 0 && !strcmp(err.field, cases[k][1]), what);
    }
  }
  CHECK_DONE();
}
