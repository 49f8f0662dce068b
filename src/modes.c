/* Fixed-base bending modes of the column with its blocks (see modes.h).
 *
 * Element (length l, EI, m per length), DOFs (w1, t1, w2, t2):
 *   K = EI/l^3 [12 6l -12 6l; 6l 4l^2 -6l 2l^2; -12 -6l 12 -6l; 6l 2l^2 -6l 4l^2]
 *   M = m l/420 [156 22l 54 -13l; 22l 4l^2 13l -3l^2; 54 13l 156 -22l; -13l -3l^2 -22l 4l^2]
 * Nodes: uniform over H, plus one at each block's centroid height (merged
 * when closer than 1e-9 H to an existing node). */
#include "winkrock/modes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

extern void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
                   const int *lda, double *b, const int *ldb, double *w, double *work,
                   const int *lwork, int *info);

wr_flex_def wr_default_flex_def(void) {
  wr_flex_def f;
  memset(&f, 0, sizeof f);
  f.ei_factor = 1.0;
  f.elements = 40;
  f.modes = 0;
  for (int k = 0; k < WR_MAX_MODES; ++k) f.damping[k] = 0.02;
  f.axial_modes = 0;
  f.axial_damping = 0.02;
  return f;
}

double wr_modal_damping(const wr_flex_def *f, const wr_modes *m, int k) {
  if (f->damping_law == WR_MODAL_DAMPING_STIFFNESS)
    return m->n_modes > 0 && m->omega[0] > 0 ? f->damping[0] * m->omega[k] / m->omega[0] : f->damping[0];
  return f->damping[k];
}

void wr_modes_free(wr_modes *m) {
  if (!m) return;
  free(m->height);
  free(m->shape);
  free(m->slope);
  memset(m, 0, sizeof *m);
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the column and mode count a modal analysis needs (field: the count's name) */
static wr_status check_column(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                              const char *field, wr_error *err) {
  if (!g || !f) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  if (!(f->modulus > 0) || !isfinite(f->modulus))
    return wr_error_set(err, WR_ERR_INPUT, "flexible.modulus", NAN,
                        "column modulus must be positive, got %g", f->modulus);
  if (f->elements < 1 || f->elements > 2000)
    return wr_error_set(err, WR_ERR_INPUT, "flexible.elements", NAN, "need 1 to 2000 elements");
  if (n_modes < 1 || n_modes > WR_MAX_MODES)
    return wr_error_set(err, WR_ERR_INPUT, field, NAN, "need 1 to %d modes", WR_MAX_MODES);
  if (!(g->height > 0) || !(g->width > 0) || !(g->depth > 0) || !(g->mass > 0))
    return wr_error_set(err, WR_ERR_INPUT, "body.column", NAN,
                        "the column needs positive width, depth, height and mass");
  return WR_OK;
}

/* node heights: uniform over H, plus each block's centroid on the column
 * (merged within 1e-9 H); NULL when out of memory */
static double *column_nodes(const wr_geometry_def *g, const wr_flex_def *f, int *nn_out) {
  double H = g->height;
  int nmax = f->elements + 1 + g->n_blocks;
  double *z = malloc((size_t)nmax * sizeof *z);
  if (!z) return NULL;
  int nz = 0;
  for (int i = 0; i <= f->elements; ++i) z[nz++] = H * i / f->elements;
  for (int b = 0; b < g->n_blocks; ++b) {
    double yc = g->blocks[b].y_bottom + g->blocks[b].height / 2;
    if (yc < 0 || yc > H) continue; /* a block centred beyond the column: not on the beam */
    z[nz++] = yc;
  }
  qsort(z, (size_t)nz, sizeof *z, cmp_d);
  int nn = 0;
  for (int i = 0; i < nz; ++i)
    if (nn == 0 || z[i] - z[nn - 1] > 1e-9 * H) z[nn++] = z[i];
  *nn_out = nn;
  return z;
}

/* the eigenproblem's arrays: K, M (n x n, free dofs), Mf (nf x nf, every
 * dof), the eigenvalues w and dsygv's workspace */
typedef struct eigen_ws {
  double *K, *M, *Mf, *w, *work;
  int lwork;
} eigen_ws;

static void eigen_ws_free(eigen_ws *ws) {
  free(ws->K);
  free(ws->M);
  free(ws->Mf);
  free(ws->w);
  free(ws->work);
  memset(ws, 0, sizeof *ws);
}

static wr_status eigen_ws_alloc(eigen_ws *ws, int n, int nf, wr_error *err) {
  ws->lwork = 64 * n + 64;
  ws->K = calloc((size_t)n * n, sizeof *ws->K);
  ws->M = calloc((size_t)n * n, sizeof *ws->M);
  ws->Mf = calloc((size_t)nf * nf, sizeof *ws->Mf);
  ws->w = malloc((size_t)n * sizeof *ws->w);
  ws->work = malloc((size_t)ws->lwork * sizeof *ws->work);
  if (ws->K && ws->M && ws->Mf && ws->w && ws->work) return WR_OK;
  return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
}

/* K phi = omega^2 M phi by LAPACK dsygv (K gets the M-orthonormal vectors,
 * w the eigenvalues), and out's node arrays for n_modes modes on the nn
 * heights z */
static wr_status eigen_into(int n, double *K, double *M, double *w, double *work, int lwork, int n_modes,
                            int nn, const double *z, wr_modes *out, wr_error *err) {
  int itype = 1, info = 0;
  dsygv_(&itype, "V", "U", &n, K, &n, M, &n, w, work, &lwork, &info);
  if (info != 0) return wr_error_set(err, WR_ERR_SOLVER, "flexible", NAN, "LAPACK dsygv failed (info %d)", info);
  out->n_modes = n_modes;
  out->n_nodes = nn;
  out->height = malloc((size_t)nn * sizeof *out->height);
  out->shape = calloc((size_t)n_modes * nn, sizeof *out->shape);
  out->slope = calloc((size_t)n_modes * nn, sizeof *out->slope);
  if (!out->height || !out->shape || !out->slope) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  memcpy(out->height, z, (size_t)nn * sizeof *z);
  return WR_OK;
}

wr_status wr_column_modes(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                          wr_modes *out, wr_error *err) {
  return wr_column_modes_cg(g, f, n_modes, g ? g->height / 2 : 0.0, out, err);
}

wr_status wr_column_modes_cg(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                             double cg_y, wr_modes *out, wr_error *err) {
  memset(out, 0, sizeof *out);
  wr_status st0 = check_column(g, f, n_modes, "flexible.modes", err);
  if (st0 != WR_OK) return st0;
  if (!(f->ei_factor > 0) || !isfinite(f->ei_factor))
    return wr_error_set(err, WR_ERR_INPUT, "flexible.ei_factor", NAN,
                        "EI factor must be positive, got %g", f->ei_factor);
  double H = g->height, EI = f->ei_factor * f->modulus * g->depth * pow(g->width, 3) / 12.0;
  double mu = g->mass / H;
  int nn;
  double *z = column_nodes(g, f, &nn);
  if (!z) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  if (n_modes > 2 * (nn - 1)) n_modes = 2 * (nn - 1);
  /* assemble over the free DOFs (node 0 fixed): dof 2(i-1) = w_i, 2(i-1)+1 = t_i */
  int n = 2 * (nn - 1), nf = 2 * nn;
  eigen_ws ws; /* Mf: all dofs, node 0 included */
  wr_status st = eigen_ws_alloc(&ws, n, nf, err);
  double *K = ws.K, *M = ws.M, *Mf = ws.Mf;
  if (st != WR_OK) goto cleanup;
  for (int e = 0; e + 1 < nn; ++e) {
    double l = z[e + 1] - z[e];
    double ke[4][4] = {{12, 6 * l, -12, 6 * l},
                       {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                       {-12, -6 * l, 12, -6 * l},
                       {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
    double me[4][4] = {{156, 22 * l, 54, -13 * l},
                       {22 * l, 4 * l * l, 13 * l, -3 * l * l},
                       {54, 13 * l, 156, -22 * l},
                       {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
    int dof[4] = {2 * e - 2, 2 * e - 1, 2 * e, 2 * e + 1}; /* node e (fixed if e == 0), node e+1 */
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 4; ++c) {
        Mf[(dof[a] + 2) * nf + (dof[c] + 2)] += mu * l / 420.0 * me[a][c];
        if (dof[a] < 0 || dof[c] < 0) continue;
        K[dof[a] * n + dof[c]] += EI / (l * l * l) * ke[a][c];
        M[dof[a] * n + dof[c]] += mu * l / 420.0 * me[a][c];
      }
  }
  for (int b = 0; b < g->n_blocks; ++b) {
    const wr_block_def *bk = &g->blocks[b];
    double yc = bk->y_bottom + bk->height / 2;
    int node = -1;
    for (int i = 1; i < nn; ++i)
      if (fabs(z[i] - yc) <= 1e-9 * H) node = i;
    if (node < 0) continue;
    int dw = 2 * (node - 1), dt = dw + 1;
    double Jb = bk->mass * (bk->width * bk->width + bk->height * bk->height) / 12.0;
    M[dw * n + dw] += bk->mass;
    M[dt * n + dt] += Jb;
    Mf[(dw + 2) * nf + dw + 2] += bk->mass;
    Mf[(dt + 2) * nf + dt + 2] += Jb;
  }
  /* K then holds the M-orthonormal eigenvectors in its columns (column-major = rows here) */
  st = eigen_into(n, K, M, ws.w, ws.work, ws.lwork, n_modes, nn, z, out, err);
  if (st != WR_OK) goto cleanup;
  for (int k = 0; k < n_modes; ++k) {
    const double *v = K + (size_t)k * n; /* eigenvector k (LAPACK column-major) */
    double top = v[2 * (nn - 2)];
    double s = fabs(top) > 0 ? 1.0 / top : 1.0;
    out->omega[k] = sqrt(fmax(ws.w[k], 0.0));
    out->modal_mass[k] = s * s; /* v^T M v = 1 before scaling */
    for (int i = 1; i < nn; ++i) {
      out->shape[k * nn + i] = s * v[2 * (i - 1)];
      out->slope[k * nn + i] = s * v[2 * (i - 1) + 1];
    }
    /* coupling integrals phi^T Mf r with the rigid-motion vectors of the body
     * frame: translation r = (w 1, t 0); rotation about the CG r = (w -(z - cg_y),
     * t -1) (a CCW rotation moves a point at height z by -(z - cg_y) and turns a
     * section by -dw/dz = +1) */
    double sum_t = 0, sum_c = 0;
    for (int i = 0; i < nf; ++i) {
      int node = i / 2;
      double phi_i = node == 0 ? 0.0 : (i % 2 ? out->slope[k * nn + node] : out->shape[k * nn + node]);
      if (phi_i == 0.0) continue;
      for (int j = 0; j < nf; ++j) {
        int nj = j / 2;
        double rx = j % 2 ? 0.0 : 1.0, rt = j % 2 ? -1.0 : -(z[nj] - cg_y);
        sum_t += phi_i * Mf[i * nf + j] * rx;
        sum_c += phi_i * Mf[i * nf + j] * rt;
      }
    }
    out->s_trans[k] = sum_t;
    out->c_rot[k] = sum_c;
  }
cleanup:
  free(z);
  eigen_ws_free(&ws);
  if (st != WR_OK) wr_modes_free(out);
  return st;
}

wr_status wr_column_axial_modes(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                                double cg_x, wr_modes *out, wr_error *err) {
  memset(out, 0, sizeof *out);
  wr_status st0 = check_column(g, f, n_modes, "flexible.axial_modes", err);
  if (st0 != WR_OK) return st0;
  double H = g->height, EA = f->modulus * g->depth * g->width, mu = g->mass / H;
  int nn; /* the nodes of wr_column_modes */
  double *z = column_nodes(g, f, &nn);
  if (!z) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  if (n_modes > nn - 1) n_modes = nn - 1;
  /* free dofs: the axial displacement of nodes 1..nn-1 (node 0, the base, fixed) */
  int n = nn - 1;
  eigen_ws ws;
  wr_status st = eigen_ws_alloc(&ws, n, nn, err);
  double *K = ws.K, *M = ws.M, *Mf = ws.Mf;
  if (st != WR_OK) goto cleanup;
  for (int e = 0; e + 1 < nn; ++e) {
    /* bar element: K = EA/l [1 -1; -1 1], M = mu l/6 [2 1; 1 2] */
    double l = z[e + 1] - z[e];
    const double ke[2][2] = {{1, -1}, {-1, 1}}, me[2][2] = {{2, 1}, {1, 2}};
    int nd[2] = {e, e + 1};
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c) {
        Mf[nd[a] * nn + nd[c]] += mu * l / 6.0 * me[a][c];
        if (nd[a] == 0 || nd[c] == 0) continue;
        K[(nd[a] - 1) * n + nd[c] - 1] += EA / l * ke[a][c];
        M[(nd[a] - 1) * n + nd[c] - 1] += mu * l / 6.0 * me[a][c];
      }
  }
  for (int b = 0; b < g->n_blocks; ++b) {
    const wr_block_def *bk = &g->blocks[b];
    double yc = bk->y_bottom + bk->height / 2;
    for (int i = 1; i < nn; ++i)
      if (fabs(z[i] - yc) <= 1e-9 * H) {
        M[(i - 1) * n + i - 1] += bk->mass;
        Mf[i * nn + i] += bk->mass;
      }
  }
  /* K then holds the M-orthonormal eigenvectors in its columns (column-major = rows here) */
  st = eigen_into(n, K, M, ws.w, ws.work, ws.lwork, n_modes, nn, z, out, err);
  if (st != WR_OK) goto cleanup;
  for (int k = 0; k < n_modes; ++k) {
    const double *v = K + (size_t)k * n;
    double top = v[n - 1];
    double s = fabs(top) > 0 ? 1.0 / top : 1.0;
    out->omega[k] = sqrt(fmax(ws.w[k], 0.0));
    out->modal_mass[k] = s * s;
    for (int i = 1; i < nn; ++i) out->shape[k * nn + i] = s * v[i - 1];
    /* int psi dm = psi^T Mf 1 (the base node's consistent mass included) */
    double sum_t = 0;
    for (int i = 1; i < nn; ++i)
      for (int j = 0; j < nn; ++j) sum_t += out->shape[k * nn + i] * Mf[i * nn + j];
    out->s_trans[k] = sum_t;
    out->c_rot[k] = -cg_x * sum_t;
  }
cleanup:
  free(z);
  eigen_ws_free(&ws);
  if (st != WR_OK) wr_modes_free(out);
  return st;
}
