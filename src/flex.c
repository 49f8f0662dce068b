/* Flexible column: fixed-base bending modes coupled to the rocking body
 * (and axial modes: below, and docs/axial.md).
 *
 * The column deflects laterally (body x) by u(y, t) = sum phi_k(y) q_k(t),
 * the fixed-base modes of src/modes.c (phi_k(0) = phi_k'(0) = 0: the base, and
 * so every spring, stays rigid).  With the body frame on the undeformed CG and
 * e = (cos th, sin th), e' = (-sin th, cos th), the kinetic energy to first
 * order in q (coupling terms bilinear in the rates; q-dependent inertia
 * dropped) and the potential are
 *   T = M v^2/2 + (v . e)(S . r) + I om^2/2 + om (c . r) + sum m_k r_k^2/2
 *   V = -M g . r_G - (g . e)(S . q) + sum k_k q_k^2/2,      r = q'
 * S_k = int phi_k dm, c_k = -int (y - y_cg) phi_k dm - sum J_b phi_k'(y_b).
 * Lagrange's equations (with the pad and tendon forces as before, acting on
 * the rigid base) add to the body rows
 *   R3 += e_x (S . r') + e'_x om (S . r)
 *   R4 += e_y (S . r') + e'_y om (S . r)
 *   R5 += c . r' - (v . e')(S . r) - (g . e')(S . q)
 * and give the modal rows
 *   Rq_k = q_k' - r_k
 *   Rr_k = S_k (v' . e + (v . e') om) + c_k om' + m_k r_k' + d_k r_k + k_k q_k - (g . e) S_k
 * with d_k = 2 zeta_k omega_k m_k.  T + V is conserved without damping.
 * Rayleigh's mass-proportional damping (body.rayleigh_alpha) is alpha times
 * the whole mass matrix on the rates, every particle losing alpha m v (the
 * thesis's FE, and the bed's simulator, tests/bed/sim.py): besides the rigid
 * rows' alpha M v and alpha I om (src/body.c) it adds
 *   R3 += alpha e_x (S . r),  R4 += alpha e_y (S . r),  R5 += alpha (c . r)
 *   Rr_k += alpha (S_k (v . e) + c_k om + m_k r_k)
 * and dissipates alpha (2 (v . e)(S . r) + 2 om (c . r) + sum m_k r_k^2) more.
 * (Before, only the rigid rows had it: against noise-free records of the
 * bed's System 2 with the block turning with the slope, 3 modes, N = 64,
 * NRMS 0.035; with it 0.0027.)
 * Jacobian (dR/dy + cj dR/dy'):
 *   R3: th e'_x (S.r') - e_x om (S.r); om e'_x (S.r); r_k S_k (e'_x om + cj e_x)
 *   R4: likewise with y
 *   R5: vx -e'_x (S.r); vy -e'_y (S.r); th (v.e)(S.r) + (g.e)(S.q);
 *       r_k cj c_k - (v.e') S_k; q_k -(g.e') S_k
 *   Rq: q_k cj; r_k -1
 *   Rr: vx S_k (cj e_x + om e'_x); vy S_k (cj e_y + om e'_y);
 *       th S_k (v'.e' - (v.e) om) - (g.e') S_k; om S_k (v.e') + cj c_k;
 *       r_k cj m_k + d_k; q_k k_k
 * and Rayleigh's: R3: r_k alpha S_k e_x, th alpha e'_x (S.r); R4 likewise;
 *   R5: r_k alpha c_k; Rr: vx alpha S_k e_x, vy alpha S_k e_y,
 *   th alpha S_k (v.e'), om alpha c_k, r_k alpha m_k */
/*
 * Axial modes (flexible.axial_modes): the column's fixed-base axial modes
 * u = psi_k(y) q_k along e' (body y).  The kinetic and potential energies are
 * the bending ones with e -> e' for that mode: T gains (v . e')(S_k r_k) +
 * om c_k r_k, c_k = int (x - x_cg) psi_k dm, V gains -(g . e') S_k q_k.  With
 * u_k the mode's direction (e bending, e' axial) and w_k = du_k/dth (e',
 * -e; dw_k/dth = -u_k), every term above holds per mode with e -> u_k,
 * e' -> w_k, and that is how the code below is written:
 *   R3 += S_k (u_x r_k' + w_x om r_k),  R4 likewise
 *   R5 += c_k r_k' - (v . w) S_k r_k - (g . w) S_k q_k
 *   Rr_k = S_k (v' . u + (v . w) om) + c_k om' + m_k r_k' + d_k r_k + k_k q_k - (g . u) S_k
 * Jacobian: the header's entries with the same substitution (th derivatives
 * use dw/dth = -u). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"
#include "winkrock/modes.h"

void wr_flex_free(wr_flex *f) {
  free(f->height);
  free(f->shape);
  free(f->ashape);
  f->height = f->shape = f->ashape = NULL;
}

wr_status wr_flex_build(wr_model *m, wr_error *err) {
  wr_flex *f = &m->flx;
  const wr_model_def *d = &m->def;
  f->n = f->nb = 0;
  if (d->flex.modes == 0 && d->flex.axial_modes == 0) return WR_OK;
  wr_modes md, ma;
  memset(&md, 0, sizeof md);
  memset(&ma, 0, sizeof ma);
  if (d->flex.modes > 0) {
    wr_status st = wr_column_modes_cg(&d->geometry, &d->flex, d->flex.modes, d->body.cg_y, &md, err);
    if (st != WR_OK) return st;
  }
  if (d->flex.axial_modes > 0) {
    wr_status st = wr_column_axial_modes(&d->geometry, &d->flex, d->flex.axial_modes, d->body.cg_x, &ma, err);
    if (st != WR_OK) {
      wr_modes_free(&md);
      return st;
    }
  }
  f->nb = md.n_modes;
  f->n = md.n_modes + ma.n_modes;
  for (int k = 0; k < f->n; ++k) {
    int ax = k >= f->nb;
    const wr_modes *src = ax ? &ma : &md;
    int j = ax ? k - f->nb : k;
    f->axial[k] = ax;
    f->S[k] = src->s_trans[j];
    f->c[k] = src->c_rot[j];
    f->mk[k] = src->modal_mass[j];
    f->kk[k] = src->omega[j] * src->omega[j] * src->modal_mass[j];
    double zeta = ax ? d->flex.axial_damping : wr_modal_damping(&d->flex, &md, j);
    f->dk[k] = 2 * zeta * src->omega[j] * src->modal_mass[j];
    f->phi_top[k] = src->shape[j * src->n_nodes + src->n_nodes - 1];
    f->slope_top[k] = ax ? 0.0 : src->slope[j * src->n_nodes + src->n_nodes - 1];
  }
  /* the node heights are the same for both (wr_column_modes' layout) */
  f->n_nodes = md.n_modes ? md.n_nodes : ma.n_nodes;
  f->height = md.n_modes ? md.height : ma.height;
  f->shape = md.n_modes ? md.shape : NULL;
  f->ashape = ma.n_modes ? ma.shape : NULL;
  if (!md.n_modes) free(md.height), free(md.shape);
  if (md.n_modes && ma.n_modes) free(ma.height);
  if (!ma.n_modes) free(ma.height), free(ma.shape);
  free(md.slope);
  free(ma.slope);
  /* the bending shapes at the tendons' body anchors (linear between nodes;
   * exact at a node); axial modes with tendons are refused (model.c) */
  for (int j = 0; j < d->n_tendons; ++j) {
    double q1[WR_MAX_MODES + 2 * WR_MAX_MODES] = {0};
    for (int k = 0; k < f->n; ++k) {
      memset(q1, 0, sizeof q1);
      q1[2 * k] = 1.0;
      /* wr_flex_deflection reads y[off + 2k]: evaluate with a unit modal vector */
      const long off = f->off;
      f->off = 0;
      f->phi_anchor[j][k] = wr_flex_deflection(m, q1, d->tendons[j].body_y);
      f->off = off;
    }
  }
  return WR_OK;
}

/* Mode k's direction u_k (e for bending, e' for axial) and w_k = du_k/dth
 * (e' and -e; d w_k/dth = -u_k for both): the terms of the header with
 * e -> u_k, e' -> w_k (docs/axial.md) */
typedef struct fk {
  double ux, uy, wx, wy;   /* u_k, w_k */
  double vu, vw, gu, gw;   /* v.u, v.w, g.u, g.w */
  double au, aw;           /* v'.u, v'.w */
} fk;

static fk kin(const wr_model *m, const double *y, const double *yp, int k) {
  fk q;
  double th = y[Y_TH], c = cos(th), s = sin(th);
  if (m->flx.axial[k]) {
    q.ux = -s, q.uy = c, q.wx = -c, q.wy = -s;
  } else {
    q.ux = c, q.uy = s, q.wx = -s, q.wy = c;
  }
  q.vu = y[Y_VX] * q.ux + y[Y_VY] * q.uy;
  q.vw = y[Y_VX] * q.wx + y[Y_VY] * q.wy;
  q.gu = m->gx * q.ux + m->gy * q.uy;
  q.gw = m->gx * q.wx + m->gy * q.wy;
  q.au = yp ? yp[Y_VX] * q.ux + yp[Y_VY] * q.uy : 0.0;
  q.aw = yp ? yp[Y_VX] * q.wx + yp[Y_VY] * q.wy : 0.0;
  return q;
}

void wr_flex_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  const wr_flex *f = &m->flx;
  double om = y[Y_OM], a = m->def.body.rayleigh_alpha;
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    fk k = kin(m, y, yp, j);
    double S = f->S[j], r = y[q + 1], rp = yp[q + 1];
    res[Y_VX] += S * (k.ux * rp + k.wx * om * r) + a * S * k.ux * r;
    res[Y_VY] += S * (k.uy * rp + k.wy * om * r) + a * S * k.uy * r;
    res[Y_OM] += f->c[j] * rp - k.vw * S * r - k.gw * S * y[q] + a * f->c[j] * r;
    res[q] += yp[q] - r;
    res[q + 1] += S * (k.au + k.vw * om) + f->c[j] * yp[Y_OM] + f->mk[j] * rp + f->dk[j] * r +
                 f->kk[j] * y[q] - k.gu * S + a * (S * k.vu + f->c[j] * om + f->mk[j] * r);
  }
}

void wr_flex_jacobian(const wr_model *m, double cj, const double *y, const double *yp, wr_emitter *e) {
  const wr_flex *f = &m->flx;
  double om = y[Y_OM], a = m->def.body.rayleigh_alpha;
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j, r = q + 1;
    fk k = kin(m, y, yp, j);
    double S = f->S[j], rv = y[r], rp = yp[r];
    wr_emit(e, Y_VX, Y_TH, S * (k.wx * rp - k.ux * om * rv) + a * S * k.wx * rv);
    wr_emit(e, Y_VX, Y_OM, S * k.wx * rv);
    wr_emit(e, Y_VY, Y_TH, S * (k.wy * rp - k.uy * om * rv) + a * S * k.wy * rv);
    wr_emit(e, Y_VY, Y_OM, S * k.wy * rv);
    wr_emit(e, Y_OM, Y_VX, -k.wx * S * rv);
    wr_emit(e, Y_OM, Y_VY, -k.wy * S * rv);
    wr_emit(e, Y_OM, Y_TH, k.vu * S * rv + k.gu * S * y[q]);
    wr_emit(e, Y_VX, r, S * (k.wx * om + cj * k.ux) + a * S * k.ux);
    wr_emit(e, Y_VY, r, S * (k.wy * om + cj * k.uy) + a * S * k.uy);
    wr_emit(e, Y_OM, r, cj * f->c[j] - k.vw * S + a * f->c[j]);
    wr_emit(e, Y_OM, q, -k.gw * S);
    wr_emit(e, q, q, cj);
    wr_emit(e, q, r, -1.0);
    wr_emit(e, r, Y_VX, S * (cj * k.ux + om * k.wx) + a * S * k.ux);
    wr_emit(e, r, Y_VY, S * (cj * k.uy + om * k.wy) + a * S * k.uy);
    wr_emit(e, r, Y_TH, S * (k.aw - k.vu * om) - k.gw * S + a * S * k.vw);
    wr_emit(e, r, Y_OM, S * k.vw + cj * f->c[j] + a * f->c[j]);
    wr_emit(e, r, r, cj * f->mk[j] + f->dk[j] + a * f->mk[j]);
    wr_emit(e, r, q, f->kk[j]);
  }
}

void wr_flex_energy_eval(const wr_model *m, const double *y, wr_flex_energy *out) {
  const wr_flex *f = &m->flx;
  memset(out, 0, sizeof *out);
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    fk k = kin(m, y, NULL, j);
    double r = y[q + 1];
    out->modal += 0.5 * f->mk[j] * r * r + 0.5 * f->kk[j] * y[q] * y[q] + k.vu * f->S[j] * r +
                  y[Y_OM] * f->c[j] * r;
    out->power += f->dk[j] * r * r;
    out->rayleigh += m->def.body.rayleigh_alpha * (2 * k.vu * f->S[j] * r + 2 * y[Y_OM] * f->c[j] * r + f->mk[j] * r * r);
    /* the potential of gravity itself (a ground motion's load is input work) */
    out->gravity -= (m->gx0 * k.ux + m->gy0 * k.uy) * f->S[j] * y[q];
  }
}

void wr_model_momentum(const wr_model *m, const double *y, double *px, double *py) {
  const wr_flex *f = &m->flx;
  double M = m->def.body.mass;
  *px = M * y[Y_VX];
  *py = M * y[Y_VY];
  /* d/dt of the modes' share of the mass moment, S_k q_k u_k(theta):
   * S_k (r_k u_k + q_k om w_k) */
  for (int j = 0; j < f->n; ++j) {
    fk k = kin(m, y, NULL, j);
    double sr = f->S[j] * y[f->off + 2 * j + 1], sq = f->S[j] * y[f->off + 2 * j] * y[Y_OM];
    *px += sr * k.ux + sq * k.wx;
    *py += sr * k.uy + sq * k.wy;
  }
}

/* linear interpolation of node shapes `shape` (modes k0 .. k1-1 of the
 * unknowns, rows k - k0 of the array) at height h */
static double interp_modes(const wr_flex *f, const double *shape, int k0, int k1, const double *y, double h) {
  if (!shape || k1 <= k0 || f->n_nodes < 2) return 0.0;
  int i = 1;
  while (i < f->n_nodes - 1 && f->height[i] < h) ++i;
  double h0 = f->height[i - 1], h1 = f->height[i];
  double a = h <= h0 ? 0.0 : (h >= h1 ? 1.0 : (h - h0) / (h1 - h0));
  double u = 0;
  for (int j = k0; j < k1; ++j) {
    const double *sh = shape + (size_t)(j - k0) * f->n_nodes;
    u += ((1 - a) * sh[i - 1] + a * sh[i]) * y[f->off + 2 * j];
  }
  return u;
}

double wr_flex_deflection(const wr_model *m, const double *y, double h) {
  const wr_flex *f = &m->flx;
  return interp_modes(f, f->shape, 0, f->nb, y, h);
}

double wr_flex_axial_displacement(const wr_model *m, const double *y, double h) {
  const wr_flex *f = &m->flx;
  return interp_modes(f, f->ashape, f->nb, f->n, y, h);
}

wr_status wr_flex_initial(const wr_model *m, double jack, double *y, double *yp, wr_error *err) {
  const wr_flex *f = &m->flx;
  if (f->n == 0) return WR_OK;
  /* static deflection: k_k q_k = (g . u_k) S_k + jack u_k,x phi_k(H)
   *   + sum_j T_j (u_j . e) phi_k(anchor_j)   (the strands' lateral pull;
   * u_k = e bending, e' axial: the jack is horizontal) */
  double th = y[Y_TH];
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    fk k = kin(m, y, NULL, j);
    double Q = k.gu * f->S[j] + jack * k.ux * f->phi_top[j];
    for (int t = 0; t < m->tdn.n; ++t) {
      wr_tendon_geom g = wr_tendon_geometry(m, t, y[Y_XG], y[Y_YG], th);
      Q += y[m->tdn.off + (long)m->tdn.per * t] * (g.ux * cos(th) + g.uy * sin(th)) *
           f->phi_anchor[t][j];
    }
    y[q] = Q / f->kk[j];
    y[q + 1] = 0.0;
  }
  /* consistent accelerations of the coupled body and modes, jack removed */
  return wr_dae_accelerations(m, y, yp, err);
}
