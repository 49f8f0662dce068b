/* Flexible column coupled to rocking (issue 4).  Independent answers:
 *  - the analytic Jacobian against difference quotients of the residual (and
 *    Rayleigh's terms of it alone, at their own scale);
 *  - conservation of energy (Lagrangian coupling; no damping, no friction);
 *  - EI -> infinity recovers the rigid-column Winkler model;
 *  - convergence in the number of modes (the change from adding a mode falls). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"
#include "winkrock/modes.h"

/* System 2 (block at the column top), by geometry */
static wr_model_def system2_flex(int modes, double modulus) { return column_block_def(54.0, modes, 0, modulus); }

static double first_quarter(wr_model_def d, double *peak2, double *bal) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_result r;
  wr_status st = wr_model_run(m, &r, &err);
  if (st != WR_OK) printf("run: %s\n", err.message);
  const wr_table *t = &r.series;
  int ct = wr_table_col(t, "theta");
  double tz = NAN, pk = 0;
  for (size_t i = 1; i < t->nrows; ++i) {
    double a = wr_table_at(t, i - 1, ct), b = wr_table_at(t, i, ct);
    if (isnan(tz) && a * b < 0) {
      double ta = wr_table_at(t, i - 1, 0), tb = wr_table_at(t, i, 0);
      tz = ta + (tb - ta) * a / (a - b);
    }
    if (!isnan(tz) && b < pk) pk = b;
  }
  if (peak2) *peak2 = pk;
  if (bal) *bal = r.stats.max_balance_error;
  wr_result_free(&r);
  wr_model_destroy(m);
  return tz;
}

/* the state of the Rayleigh check: modal_state at 2% drift */
static int flex_state(wr_model *m, double **y, double **yp) { return modal_state(m, 0.02, 1e-3, y, yp); }

int main(void) {
  /* ---- Jacobian with 3 modes, moving and deflected ---- */
  {
    wr_model_def d = system2_flex(3, 3825);
    d.pad.damping_ratio = 0.1;
    d.body.rayleigh_alpha = 2.0; /* its terms on the modal rows and the coupling too */
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    double *y, *yp;
    if (modal_state(m, 0.02, 1e-3, &y, &yp) != 0) { printf("static state failed\n"); return 1; }
    double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
    CHECK_NEAR(e, 0.0, 1e-5, "Jacobian with 3 coupled modes vs difference quotients");
    free(y); free(yp);
    wr_model_destroy(m);
  }
  {
    wr_model_def d = system2_flex(3, 3825);
    d.pad.damping_ratio = 0.1;
    CHECK_NEAR(rayleigh_jac_error(d, 2.0, flex_state), 0.0, 1e-6, "Rayleigh's terms of the Jacobian (3 modes) vs difference quotients");
  }
  /* ---- Jacobian with 2 modes and a strand anchored at the top (elastic, yielding) ---- */
  for (int yield = 0; yield <= 1; ++yield) {
    wr_model_def d = system2_flex(2, 3825);
    d.n_tendons = 1;
    d.tendons[0] = (wr_tendon_def){0, 66, 0, -114, 0.217 * 29000, 0, 5.5, yield ? 8.0 : 0.0, 0};
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
    wr_static_solution sol;
    wr_static_initial(m, 0.02, y, yp, &sol, &err);
    perturb_state(m, y, yp);
    for (int j = 0; j < m->flx.n; ++j) {
      y[m->flx.off + 2 * j] = 2e-3 / (j + 1);
      y[m->flx.off + 2 * j + 1] = 0.05;
      yp[m->flx.off + 2 * j + 1] = -2.0;
    }
    if (yield) y[m->tdn.off + 1] = 0.001;
    y[m->tdn.off] *= 1.02;
    double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
    CHECK_NEAR(e, 0.0, 1e-5, yield ? "Jacobian, modes + yielding strand, vs difference quotients"
                                   : "Jacobian, modes + elastic strand, vs difference quotients");
    free(y); free(yp);
    wr_model_destroy(m);
  }
  /* ---- energy with modes and a strand ---- */
  {
    wr_model_def d = system2_flex(2, 3825);
    d.n_tendons = 1;
    d.tendons[0] = (wr_tendon_def){0, 66, 0, -114, 0.217 * 29000, 0, 5.5, 0, 0};
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.flex.damping[0] = d.flex.damping[1] = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 0.5;
    double bal;
    (void)first_quarter(d, NULL, &bal);
    CHECK_NEAR(bal, 0.0, 1e-4, "energy conserved with 2 modes and a strand (0.5 s, rtol 1e-10)");
  }
  /* ---- energy: no damping anywhere; then Rayleigh's the only loss, alpha
   * times the whole mass matrix (src/flex.c): the balance closes only if
   * its work on the modes and their coupling is counted with the power the
   * residual implies ---- */
  for (int ray = 0; ray <= 1; ++ray) {
    wr_model_def d = system2_flex(2, ray ? 3825 * 0.2 : 3825);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.flex.damping[0] = d.flex.damping[1] = 0.0;
    d.body.rayleigh_alpha = ray ? 3.0 : 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 1.0;
    double bal;
    (void)first_quarter(d, NULL, &bal);
    CHECK_NEAR(bal, 0.0, 1e-4, ray ? "energy balance with Rayleigh damping on 2 modes (1 s, rtol 1e-10)"
                                   : "energy conserved with 2 undamped modes (1 s, rtol 1e-10)");
  }
  /* ---- the stiffness-proportional law (flexible.damping_law: stiffness)
   * is the modal law with zeta_k = zeta_1 omega_k / omega_1 (its definition;
   * the ratios computed here from the fixed-base frequencies that
   * wr_column_modes gives): the two runs must agree to round-off.  Not an
   * independent answer: an identity between two runs of this code, which
   * checks the law's wiring; the law's worth is tests/bed/flexcheck.py's ---- */
  {
    wr_model_def a = system2_flex(3, 3825 * 0.3), b = a;
    a.solver.duration = b.solver.duration = 0.6;
    a.flex.damping_law = WR_MODAL_DAMPING_STIFFNESS;
    a.flex.damping[0] = 0.03;
    wr_modes md;
    wr_error err;
    memset(&md, 0, sizeof md);
    if (wr_column_modes(&a.geometry, &a.flex, 3, &md, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    for (int k = 0; k < 3; ++k) b.flex.damping[k] = 0.03 * md.omega[k] / md.omega[0];
    printf("     stiffness-proportional ratios: %.4f %.4f %.4f\n", b.flex.damping[0], b.flex.damping[1], b.flex.damping[2]);
    CHECK_TRUE(b.flex.damping[2] > 10 * b.flex.damping[0], "the third mode's stiffness-proportional ratio is the larger");
    wr_modes_free(&md);
    double pa, pb, ta = first_quarter(a, &pa, NULL), tb = first_quarter(b, &pb, NULL);
    CHECK_REL(ta, tb, 1e-12, "stiffness-proportional law = the modal law at zeta_1 omega_k / omega_1: T/4");
    CHECK_REL(pa, pb, 1e-12, "stiffness-proportional law = the modal law at zeta_1 omega_k / omega_1: second peak");
  }
  /* ---- EI -> infinity: the rigid-column model ---- */
  {
    wr_model_def rigid = system2_flex(0, 0);
    rigid.solver.duration = 1.0;
    wr_model_def stiff = system2_flex(2, 3825e6);
    stiff.solver.duration = 1.0;
    double p0, p1;
    double t0 = first_quarter(rigid, &p0, NULL), t1 = first_quarter(stiff, &p1, NULL);
    printf("     rigid T/4 %.6f peak2 %.6f; E x 1e6: T/4 %.6f peak2 %.6f\n", t0, p0, t1, p1);
    CHECK_REL(t1, t0, 1e-4, "EI x 1e6: first quarter period = rigid column");
    CHECK_REL(p1, p0, 1e-3, "EI x 1e6: second peak = rigid column");
  }
  /* ---- convergence in the number of modes ---- */
  {
    double tq[5];
    for (int n = 1; n <= 4; ++n) {
      wr_model_def d = system2_flex(n, 3825 * 0.05); /* soft (cracked) column: the modes matter */
      d.solver.duration = 0.6;
      tq[n] = first_quarter(d, NULL, NULL);
    }
    printf("     T/4 with 1..4 modes: %.6f %.6f %.6f %.6f\n", tq[1], tq[2], tq[3], tq[4]);
    CHECK_TRUE(fabs(tq[3] - tq[4]) < fabs(tq[1] - tq[4]) && fabs(tq[3] - tq[4]) < 1e-3 * tq[4],
               "T/4 converges as modes are added (3 vs 4 modes within 0.1%)");
  }
  CHECK_DONE();
}
