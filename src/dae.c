/* Assembly of the DAE from its elements, and the CSC pattern built once from
 * the entries the elements emit (docs/model.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"

void wr_emit_grow(wr_emitter *e) {
  long cap = e->cap ? 2 * e->cap : 1024;
  long *r = realloc(e->rows, (size_t)cap * sizeof *r);
  if (!r) {
    e->oom = 1;
    return;
  }
  e->rows = r;
  long *c = realloc(e->cols, (size_t)cap * sizeof *c);
  if (!c) {
    e->oom = 1;
    return;
  }
  e->cols = c;
  e->cap = cap;
}

int wr_dae_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  for (long i = 0; i < m->neq; ++i)
    if (!isfinite(y[i]) || !isfinite(yp[i])) return 1; /* recoverable: IDA cuts the step */
  wr_body_residual(m, y, yp, res);
  for (long i = WR_NBODY; i < m->neq; ++i) res[i] = 0.0;
  if (wr_foundation_residual(m, y, yp, res)) return 1;
  wr_tendons_residual(m, y, yp, res);
  wr_flex_residual(m, y, yp, res);
  wr_attached_residual(m, y, yp, res);
  wr_falling_residual(m, y, res);
  return 0;
}

void wr_dae_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                     wr_emitter *e) {
  wr_body_jacobian(m, cj, y, e);
  wr_foundation_jacobian(m, cj, y, yp, e);
  wr_tendons_jacobian(m, cj, y, yp, e);
  wr_flex_jacobian(m, cj, y, yp, e);
  wr_attached_jacobian(m, cj, y, yp, e);
  wr_falling_jacobian(m, y, e);
}

wr_status wr_dae_accelerations(const wr_model *m, const double *y, double *yp, wr_error *err) {
  /* the accelerated unknowns: body rates, modal rates, the attached mass's rate */
  enum { NMAX = 3 + WR_MAX_MODES + 1 };
  long idx[NMAX];
  int n = 0;
  idx[n++] = Y_VX;
  idx[n++] = Y_VY;
  idx[n++] = Y_OM;
  for (int j = 0; j < m->flx.n; ++j) idx[n++] = m->flx.off + 2 * j + 1;
  if (m->att.on) idx[n++] = m->att.off + 1;
  /* the residual is linear in these y': A a = -R(y, y' with them set to 0) */
  double *res0 = calloc((size_t)m->neq, sizeof *res0), *res1 = calloc((size_t)m->neq, sizeof *res1);
  double A[NMAX * NMAX], b[NMAX];
  wr_status st = WR_OK;
  if (!res0 || !res1) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "out of memory");
    goto cleanup;
  }
  for (int i = 0; i < n; ++i) yp[idx[i]] = 0.0;
  int bad = wr_dae_residual(m, y, yp, res0);
  for (int c = 0; c < n && !bad; ++c) {
    yp[idx[c]] = 1.0;
    bad |= wr_dae_residual(m, y, yp, res1);
    yp[idx[c]] = 0.0;
    for (int r = 0; r < n; ++r) A[r * n + c] = res1[idx[r]] - res0[idx[r]];
  }
  if (bad) {
    st = wr_error_set(err, WR_ERR_STATIC, "", 0.0,
                      "the residual could not be evaluated at the released state (pad.compliance's sinks, or a "
                      "non-finite state)");
    goto cleanup;
  }
  for (int r = 0; r < n; ++r) b[r] = -res0[idx[r]];
  /* Gaussian elimination with partial pivoting (the coupled mass matrix is SPD) */
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (fabs(A[r * n + c]) > fabs(A[p * n + c])) p = r;
    if (A[p * n + c] == 0.0) {
      st = wr_error_set(err, WR_ERR_STATIC, "", 0.0, "singular coupled mass matrix");
      goto cleanup;
    }
    if (p != c) {
      for (int k = 0; k < n; ++k) {
        double t = A[c * n + k];
        A[c * n + k] = A[p * n + k];
        A[p * n + k] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int r = c + 1; r < n; ++r) {
      double fct = A[r * n + c] / A[c * n + c];
      for (int k = c; k < n; ++k) A[r * n + k] -= fct * A[c * n + k];
      b[r] -= fct * b[c];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= A[r * n + k] * yp[idx[k]];
    yp[idx[r]] = s / A[r * n + r];
  }
cleanup:
  free(res0);
  free(res1);
  return st;
}

/* sort key: column-major */
typedef struct {
  long col, row, k;
} entry;
static int cmp_entry(const void *a, const void *b) {
  const entry *x = a, *y = b;
  if (x->col != y->col) return x->col < y->col ? -1 : 1;
  if (x->row != y->row) return x->row < y->row ? -1 : 1;
  return (x->k > y->k) - (x->k < y->k);
}

wr_status wr_dae_build_pattern(wr_model *m, wr_error *err) {
  wr_emitter e;
  memset(&e, 0, sizeof e);
  double *y = calloc((size_t)m->neq * 2, sizeof *y);
  entry *ent = NULL;
  wr_status st = WR_OK;
  if (!y) goto oom;
  wr_dae_jacobian(m, 1.0, y, y + m->neq, &e);
  if (e.oom) goto oom;
  ent = malloc((size_t)e.n * sizeof *ent);
  m->slot = malloc((size_t)e.n * sizeof *m->slot);
  m->colptr = calloc((size_t)m->neq + 1, sizeof *m->colptr);
  m->rowval = malloc((size_t)e.n * sizeof *m->rowval);
  if (!ent || !m->slot || !m->colptr || !m->rowval) goto oom;
  for (long k = 0; k < e.n; ++k) {
    if (e.rows[k] < 0 || e.rows[k] >= m->neq || e.cols[k] < 0 || e.cols[k] >= m->neq) {
      st = wr_error_set(err, WR_ERR_INPUT, "", NAN, "internal: entry (%ld,%ld) outside the DAE",
                        e.rows[k], e.cols[k]);
      goto cleanup;
    }
    ent[k] = (entry){e.cols[k], e.rows[k], k};
  }
  qsort(ent, (size_t)e.n, sizeof *ent, cmp_entry);
  long nnz = 0;
  for (long k = 0; k < e.n; ++k) {
    if (k == 0 || ent[k].col != ent[k - 1].col || ent[k].row != ent[k - 1].row) {
      m->rowval[nnz] = ent[k].row;
      m->colptr[ent[k].col + 1]++;
      nnz++;
    }
    m->slot[ent[k].k] = nnz - 1;
  }
  for (long c = 0; c < m->neq; ++c) m->colptr[c + 1] += m->colptr[c];
  m->nnz = nnz;
  m->n_emit = e.n;
  /* every diagonal must be present (KLU needs a structurally non-singular matrix) */
  goto cleanup;
oom:
  st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory building the Jacobian pattern");
cleanup:
  free(e.rows);
  free(e.cols);
  free(ent);
  free(y);
  return st;
}
