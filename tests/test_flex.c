/* Flexible column coupled to rocking (issue 4).  Independent answers:
 *  - the analytic Jacobian against difference quotients of the residual (and
 *    Rayleigh's terms of it alone, at their own scale);
 *  - conservation of energy (Lagrangian coupling; no damping, no friction);
 *  - EI -> infinity recovers the rigid-column Winkler model;
 *  - convergence in the number of modes (the change from adding a mode falls). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"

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

/* The Rayleigh terms alone: J(alpha) - J(0) against central difference
 * quotients of R(alpha) - R(0), relative to their own largest entry
 * (max_jac_error scales by each column's largest entry, and in the theta
 * column cj and the pad's stiffness would hide a wrong alpha S w r term) */
static double rayleigh_jac_error(wr_model_def d, double alpha) {
  wr_model *m0, *m1;
  wr_error err;
  d.body.rayleigh_alpha = 0;
  if (wr_model_create(&d, &m0, &err) != WR_OK) return INFINITY;
  d.body.rayleigh_alpha = alpha;
  if (wr_model_create(&d, &m1, &err) != WR_OK) return INFINITY;
  double *y, *yp, worst = INFINITY;
  if (m0->nnz != m1->nnz || modal_state(m1, 0.02, 1e-3, &y, &yp) != 0) return INFINITY;
  long n = m1->neq;
  double cj = 1e3, big = 0, diff = 0;
  double *a0 = calloc((size_t)m1->nnz, sizeof *a0), *a1 = calloc((size_t)m1->nnz, sizeof *a1);
  double *yv = malloc((size_t)n * sizeof *yv), *ypv = malloc((size_t)n * sizeof *ypv);
  double *r[4];
  for (int k = 0; k < 4; ++k) r[k] = malloc((size_t)n * sizeof *r[k]);
  wr_emitter e0 = {.values = 1, .slot = m0->slot, .data = a0}, e1 = {.values = 1, .slot = m1->slot, .data = a1};
  wr_dae_jacobian(m0, cj, y, yp, &e0);
  wr_dae_jacobian(m1, cj, y, yp, &e1);
  for (long k = 0; k < m1->nnz; ++k) big = fmax(big, fabs(a1[k] - a0[k]));
  for (long j = 0; j < n; ++j) {
    /* R(alpha) - R(0) is linear in the rates and smooth in theta: a large
     * step keeps the round-off of the two full residuals out (1e-7: 3e-6
     * of the largest term, all of it round-off; 1e-4: 1e-8) */
    double h = 1e-4 * (fabs(y[j]) + 1e-3);
    for (int sgn = 0; sgn < 2; ++sgn) {
      memcpy(yv, y, (size_t)n * sizeof *yv);
      memcpy(ypv, yp, (size_t)n * sizeof *ypv);
      yv[j] += sgn ? -h : h, ypv[j] += sgn ? -cj * h : cj * h;
      wr_dae_residual(m1, yv, ypv, r[2 * sgn]);
      wr_dae_residual(m0, yv, ypv, r[2 * sgn + 1]);
    }
    double *col = r[0];
    for (long i = 0; i < n; ++i) col[i] = ((r[0][i] - r[1][i]) - (r[2][i] - r[3][i])) / (2 * h);
    for (long k = m1->colptr[j]; k < m1->colptr[j + 1]; ++k) col[m1->rowval[k]] -= a1[k] - a0[k];
    for (long i = 0; i < n; ++i) diff = fmax(diff, fabs(col[i]));
  }
  if (big > 0) worst = diff / big;
  printf("     Rayleigh's Jacobian terms: largest %.3g, worst difference %.3g\n", big, diff);
  free(a0), free(a1), free(yv), free(ypv), free(y), free(yp);
  for (int k = 0; k < 4; ++k) free(r[k]);
  wr_model_destroy(m0);
  wr_model_destroy(m1);
  return worst;
}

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
    CHECK_NEAR(rayleigh_jac_error(d, 2.0), 0.0, 1e-6, "Rayleigh's terms of the Jacobian (3 modes) vs difference quotients");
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
