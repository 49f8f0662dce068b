/* The analytic sparse Jacobian dF/dy + cj dF/dy' against central difference
 * quotients of the residual, at states that exercise every branch: springs in
 * and out of contact, Kelvin-Voigt and Hunt-Crossley laws active and clamped,
 * tangential springs sticking and slipping. Independent answer: the
 * difference quotient of the residual function itself. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "dae.h"

static double max_jac_error(wr_model *m, const double *y, const double *yp, double cj,
                            double *scale_out) {
  long n = m->neq;
  double *data = calloc((size_t)m->nnz, sizeof *data);
  wr_emitter e = {.values = 1, .slot = m->slot, .data = data};
  wr_dae_jacobian(m, cj, y, yp, &e);
  double *yv = malloc((size_t)n * sizeof *yv), *ypv = malloc((size_t)n * sizeof *ypv);
  double *rp = malloc((size_t)n * sizeof *rp), *rm = malloc((size_t)n * sizeof *rm);
  double *col = malloc((size_t)n * sizeof *col);
  double worst = 0, scale = 0;
  /* step: relative to the variable, floored by the size of its class (body
   * state, or f_n / f_t / e over all springs) so that near-zero variables
   * are not perturbed below the residual's roundoff */
  double cls[3] = {0, 0, 0};
  for (long j = m->fnd.off; j < n; ++j) {
    int c = (int)((j - m->fnd.off) % m->fnd.per);
    cls[c] = fmax(cls[c], fabs(y[j]));
  }
  for (long j = 0; j < n; ++j) {
    double floor_j = j < m->fnd.off ? 1e-6 : cls[(j - m->fnd.off) % m->fnd.per];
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
    }
  }
  free(data); free(yv); free(ypv); free(rp); free(rm); free(col);
  *scale_out = scale;
  return worst;
}

int main(void) {
  const char *law_name[] = {"none", "kelvin-voigt", "hunt-crossley"};
  for (int law = 0; law <= 2; ++law) {
    for (int tang = 0; tang <= 1; ++tang) {
      wr_model_def d = system1_def(0.01, 12);
      d.pad.law = (wr_dashpot_law)law;
      d.pad.damping_ratio = 0.1;
      d.pad.tangential_ratio = tang ? 0.4 : 0.0;
      wr_model *m;
      wr_error err;
      if (wr_model_create(&d, &m, &err) != WR_OK) { printf("create: %s\n", err.message); return 1; }
      double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
      wr_static_solution sol;
      wr_static_initial(m, 0.01, y, yp, &sol, &err);
      /* a moving state: rocking back with some bounce and sliding, so that
       * some springs are clamped (separating fast) and some slip */
      y[Y_OM] = -0.3; y[Y_VY] = 0.05; y[Y_VX] = 0.2;
      for (int i = 0; i < m->fnd.n; ++i) {
        long r = m->fnd.off + (long)m->fnd.per * i;
        y[r] *= 1.0 + 0.1 * (i % 3);      /* forces off their law: residual nonzero */
        /* f_n = 0 (a lifted spring) is a kink of the tangential law and of
         * the slip limit, where no derivative exists: test beside it */
        if (y[r] == 0.0) y[r] = (i % 2) ? 1e-3 : -1e-3; /* loaded a little, or pulled (Newton iterates) */
        /* tangential deformation: some springs beyond the slip limit, some within */
        if (tang) y[r + 2] = (i % 2 ? 2.0 : 0.4) * m->fnd.mu * fabs(y[r]) / m->fnd.kt[i] * (i % 4 < 2 ? 1 : -1);
        yp[r + (tang ? 2 : 0)] = 0.01 * i;
      }
      /* which branches does this state exercise? (lifted, sticking, slipping) */
      int lifted = 0, stick = 0, slip = 0;
      for (int i = 0; i < m->fnd.n; ++i) {
        long r = m->fnd.off + (long)m->fnd.per * i;
        if (!(y[r] > 0)) ++lifted;
        else if (tang && m->fnd.kt[i] * fabs(y[r + 2]) > m->fnd.mu * y[r]) ++slip;
        else ++stick;
      }
      printf("     state: %d lifted, %d loaded within the slip limit, %d beyond it\n", lifted, stick, slip);
      double scale, err_rel = max_jac_error(m, y, yp, 1e3, &scale);
      char what[96];
      snprintf(what, sizeof what, "Jacobian vs difference quotient (%s, tangential %d)",
               law_name[law], tang);
      /* central differences with h ~ 1e-7 relative: truncation + roundoff ~1e-6 */
      CHECK_NEAR(err_rel, 0.0, 1e-5, what);
      free(y); free(yp);
      wr_model_destroy(m);
    }
  }
  /* Pattern: the arrow structure has O(N) non-zeros (the cost of a KLU
   * factorisation with AMD is O(N) for it). */
  long nnz[2];
  int ns[2] = {64, 4096};
  for (int k = 0; k < 2; ++k) {
    wr_model_def d = system1_def(0.03, ns[k]);
    wr_model *m; wr_error err;
    wr_model_create(&d, &m, &err);
    nnz[k] = m->nnz;
    wr_model_destroy(m);
  }
  /* per spring: Rn 5 + Rt 6 + Re 5 + body rows (R3,R4,R5: 4) = 20 entries */
  CHECK_NEAR((double)(nnz[1] - nnz[0]) / (4096 - 64), 20.0, 1e-9, "non-zeros per spring");
  CHECK_DONE();
}
