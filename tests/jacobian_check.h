/* The analytic Jacobian against central difference quotients of the residual
 * (shared by test_jacobian and test_tendon). */
#ifndef WR_TEST_JACOBIAN_CHECK_H
#define WR_TEST_JACOBIAN_CHECK_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"

/* role of foundation unknown j: 0 f_n, 1 f_t, 2 e (the condensed
 * formulation keeps only e), 3 a plastic pad's set (the last of a spring's) */
static inline int fnd_role(const wr_model *m, long j) {
  int k = (int)((j - m->fnd.off) % (m->fnd.per > 0 ? m->fnd.per : 1));
  if (m->fnd.plastic && k == m->fnd.per - 1 && j < m->fnd.off + (long)m->fnd.per * m->fnd.n) return 3;
  if (m->fnd.condensed) return 2;
  return k;
}

/* The worst column-normalised error (each entry's difference against the
 * largest analytic entry of its column); with rows_from >= 0, the worst
 * row-normalised error over the rows from rows_from on instead (against the
 * largest analytic entry of the row: a block of small entries in columns
 * that carry large ones elsewhere is checked at its own scale). */
static inline double jac_error(wr_model *m, const double *y, const double *yp, double cj,
                               double *scale_out, long rows_from) {
  long n = m->neq;
  double *data = calloc((size_t)m->nnz, sizeof *data);
  wr_emitter e = {.values = 1, .slot = m->slot, .data = data};
  wr_dae_jacobian(m, cj, y, yp, &e);
  double *rowref = calloc((size_t)n, sizeof *rowref), *rowdiff = calloc((size_t)n, sizeof *rowdiff);
  for (long j = 0; j < n; ++j)
    for (long k = m->colptr[j]; k < m->colptr[j + 1]; ++k)
      rowref[m->rowval[k]] = fmax(rowref[m->rowval[k]], fabs(data[k]));
  double *yv = malloc((size_t)n * sizeof *yv), *ypv = malloc((size_t)n * sizeof *ypv);
  double *rp = malloc((size_t)n * sizeof *rp), *rm = malloc((size_t)n * sizeof *rm);
  double *col = malloc((size_t)n * sizeof *col);
  double worst = 0, scale = 0;
  /* step: relative to the variable, floored by the size of its class (body
   * state, or f_n / f_t / e over all springs) so that near-zero variables
   * are not perturbed below the residual's roundoff */
  double cls[4] = {0, 0, 0, 0};
  long fnd_end = m->fnd.off + m->fnd.nunk;
  for (long j = m->fnd.off; j < fnd_end; ++j) cls[fnd_role(m, j)] = fmax(cls[fnd_role(m, j)], fabs(y[j]));
  for (long j = 0; j < n; ++j) {
    /* tendon and modal unknowns (after the springs) enter through anchor
     * distances L of O(100) length units: a step below ~1e-7 units is at
     * the round-off of L (ulp(114) = 1.4e-14, amplified by 1/tau in the
     * strand's flow row), so their floor is 1 unit (step >= 1e-7) */
    /* a plastic pad's set enters the penetration as -(yg + p + ry), yg of
     * O(40) length units: the same floor of 1 unit (a step of 1e-11 at its
     * size showed 1.6e-5 of roundoff) */
    double floor_j = j < m->fnd.off ? 1e-6
                     : (j < fnd_end ? (fnd_role(m, j) >= 3 ? 1.0 : cls[fnd_role(m, j)]) : 1.0);
    double h = 1e-7 * (fabs(y[j]) + floor_j);
    memcpy(yv, y, (size_t)n * sizeof *yv);
    memcpy(ypv, yp, (size_t)n * sizeof *ypv);
    /* perturb y_j by h and y'_j by cj*h: the directional derivative is J(:,j) */
    yv[j] = y[j] + h; ypv[j] = yp[j] + cj * h;
    wr_dae_residual(m, yv, ypv, rp);
    yv[j] = y[j] - h; ypv[j] = yp[j] - cj * h;
    wr_dae_residual(m, yv, ypv, rm);
    for (long i = 0; i < n; ++i) col[i] = (rp[i] - rm[i]) / (2 * h);
    for (long k = m->colptr[j]; k < m->colptr[j + 1]; ++k) col[m->rowval[k]] -= data[k];
    for (long i = 0; i < n; ++i) {
      double ref = 0;
      for (long k = m->colptr[j]; k < m->colptr[j + 1]; ++k) ref = fmax(ref, fabs(data[k]));
      scale = fmax(scale, ref);
      if (fabs(col[i]) / (ref + 1e-30) > worst && getenv("WR_DEBUG")) printf("  worst now at row %ld col %ld: diff %g ref %g\n", i, j, col[i], ref);
      worst = fmax(worst, fabs(col[i]) / (ref + 1e-30));
      rowdiff[i] = fmax(rowdiff[i], fabs(col[i]));
    }
  }
  if (rows_from >= 0) {
    worst = 0;
    for (long i = rows_from; i < n; ++i) worst = fmax(worst, rowdiff[i] / (rowref[i] + 1e-30));
  }
  free(data); free(yv); free(ypv); free(rp); free(rm); free(col); free(rowref); free(rowdiff);
  *scale_out = scale;
  return worst;
}

static inline double max_jac_error(wr_model *m, const double *y, const double *yp, double cj,
                                   double *scale_out) {
  return jac_error(m, y, yp, cj, scale_out, -1);
}

/* Perturb a static state so that every branch is exercised: moving body,
 * forces off their laws, lifted springs just beside f_n = 0 (a kink with no
 * derivative), tangential deformation beyond and within the slip limit. */
static inline void perturb_state(wr_model *m, double *y, double *yp) {
  int tang = m->fnd.tangential;
  y[Y_OM] = -0.3; y[Y_VY] = 0.05; y[Y_VX] = 0.2;
  /* condensed: the forces follow the law, so a slower state keeps springs
   * loaded (at these rates a dashpot clips every one) */
  if (m->fnd.condensed) { y[Y_OM] = -0.01; y[Y_VY] = 0.0015; y[Y_VX] = 0.02; }
  for (int i = 0; i < m->fnd.n; ++i) {
    long r = m->fnd.off + (long)m->fnd.per * i;
    double fn;
    if (!m->fnd.condensed) {
      y[r] *= 1.0 + 0.1 * (i % 3);
      if (y[r] == 0.0) y[r] = (i % 2) ? 1e-3 : -1e-3;
      fn = y[r];
    } else {
      fn = wr_foundation_fn(m, i, y);
    }
    if (tang && !m->fnd.lumped) {
      long re = r + (m->fnd.condensed ? 0 : 2);
      y[re] = (i % 2 ? 2.0 : 0.4) * m->fnd.mu * fabs(fn) / m->fnd.kt[i] * (i % 4 < 2 ? 1 : -1);
      /* a lifted spring's deformation, relaxing */
      if (!(fn > 0)) y[re] = (i % 2 ? 1e-4 : -2e-4);
    }
    if (m->fnd.per > 0) yp[r + (tang && !m->fnd.condensed ? 2 : 0)] = 0.01 * i;
  }
  if (tang && m->fnd.lumped) {
    double sfn = 0;
    for (int i = 0; i < m->fnd.n; ++i) sfn += wr_foundation_fn(m, i, y);
    y[m->fnd.off] *= 0.5; /* inside the cap: the element's stick branch */
    yp[m->fnd.off] = 0.02;
    (void)sfn;
  }
}
/* a moving, deflected state of a model with column modes, from the static
 * state at `drift`: perturb_state, then each mode at q = amp/(k+1), rates
 * +-0.05, modal and body accelerations set (the caller frees y, yp) */
static inline int modal_state(wr_model *m, double drift, double amp, double **y_out, double **yp_out) {
  double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
  wr_static_solution sol;
  wr_error err;
  if (!y || !yp || wr_static_initial(m, drift, y, yp, &sol, &err) != WR_OK) {
    free(y), free(yp);
    return -1;
  }
  perturb_state(m, y, yp);
  for (int j = 0; j < m->flx.n; ++j) {
    y[m->flx.off + 2 * j] = amp / (j + 1);
    y[m->flx.off + 2 * j + 1] = 0.05 * (j % 2 ? -1 : 1);
    yp[m->flx.off + 2 * j + 1] = 3.0;
  }
  yp[Y_VX] = 2.0; yp[Y_VY] = -1.0; yp[Y_OM] = 0.5;
  *y_out = y;
  *yp_out = yp;
  return 0;
}

/* The Rayleigh terms alone: J(alpha) - J(0) against central difference
 * quotients of R(alpha) - R(0), relative to their own largest entry
 * (max_jac_error scales by each column's largest entry, and in the theta
 * column cj and the pad's stiffness would hide a wrong alpha S w r term of a
 * flexible column's, test_flex).  state(m, &y, &yp) makes the state (both
 * freed here). */
static inline double rayleigh_jac_error(wr_model_def d, double alpha, int (*state)(wr_model *m, double **y, double **yp)) {
  wr_model *m0 = NULL, *m1 = NULL;
  wr_error err;
  d.body.rayleigh_alpha = 0;
  if (wr_model_create(&d, &m0, &err) != WR_OK) return INFINITY;
  d.body.rayleigh_alpha = alpha;
  if (wr_model_create(&d, &m1, &err) != WR_OK) {
    wr_model_destroy(m0);
    return INFINITY;
  }
  double *y = NULL, *yp = NULL, worst = INFINITY;
  long n = m1->neq;
  double cj = 1e3, big = 0, diff = 0;
  double *a0 = calloc((size_t)m1->nnz, sizeof *a0), *a1 = calloc((size_t)m1->nnz, sizeof *a1);
  double *yv = malloc((size_t)n * sizeof *yv), *ypv = malloc((size_t)n * sizeof *ypv);
  double *r[4];
  int bad = !a0 || !a1 || !yv || !ypv;
  for (int k = 0; k < 4; ++k) bad |= !(r[k] = malloc((size_t)n * sizeof *r[k]));
  if (bad || m0->nnz != m1->nnz || state(m1, &y, &yp) != 0) goto done;
  wr_emitter e0 = {.values = 1, .slot = m0->slot, .data = a0}, e1 = {.values = 1, .slot = m1->slot, .data = a1};
  wr_dae_jacobian(m0, cj, y, yp, &e0);
  wr_dae_jacobian(m1, cj, y, yp, &e1);
  /* (NaN counts as the worst: fmax would drop it) */
  for (long k = 0; k < m1->nnz; ++k) {
    double v = fabs(a1[k] - a0[k]);
    if (isnan(v) || v > big) big = v;
  }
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
    for (long i = 0; i < n; ++i)
      if (isnan(col[i]) || fabs(col[i]) > diff) diff = fabs(col[i]);
  }
  worst = big > 0 && !isnan(diff) ? diff / big : INFINITY;
  printf("     Rayleigh's Jacobian terms: largest %.3g, worst difference %.3g\n", big, diff);
done:
  free(a0), free(a1), free(yv), free(ypv), free(y), free(yp);
  for (int k = 0; k < 4; ++k) free(r[k]);
  wr_model_destroy(m0);
  wr_model_destroy(m1);
  return worst;
}

#endif
