/* Flexible column: fixed-base bending modes coupled to the rocking body.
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
 * Jacobian (dR/dy + cj dR/dy'):
 *   R3: th e'_x (S.r') - e_x om (S.r); om e'_x (S.r); r_k S_k (e'_x om + cj e_x)
 *   R4: likewise with y
 *   R5: vx -e'_x (S.r); vy -e'_y (S.r); th (v.e)(S.r) + (g.e)(S.q);
 *       r_k cj c_k - (v.e') S_k; q_k -(g.e') S_k
 *   Rq: q_k cj; r_k -1
 *   Rr: vx S_k (cj e_x + om e'_x); vy S_k (cj e_y + om e'_y);
 *       th S_k (v'.e' - (v.e) om) - (g.e') S_k; om S_k (v.e') + cj c_k;
 *       r_k cj m_k + d_k; q_k k_k */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"
#include "winkrock/modes.h"

void wr_flex_free(wr_flex *f) {
  free(f->height);
  free(f->shape);
  f->height = f->shape = NULL;
}

wr_status wr_flex_build(wr_model *m, wr_error *err) {
  wr_flex *f = &m->flx;
  const wr_model_def *d = &m->def;
  f->n = d->flex.modes;
  if (f->n == 0) return WR_OK;
  wr_modes md;
  wr_status st = wr_column_modes_cg(&d->geometry, &d->flex, f->n, d->body.cg_y, &md, err);
  if (st != WR_OK) return st;
  f->n = md.n_modes;
  for (int k = 0; k < f->n; ++k) {
    f->S[k] = md.s_trans[k];
    f->c[k] = md.c_rot[k];
    f->mk[k] = md.modal_mass[k];
    f->kk[k] = md.omega[k] * md.omega[k] * md.modal_mass[k];
    f->dk[k] = 2 * d->flex.damping[k] * md.omega[k] * md.modal_mass[k];
    f->phi_top[k] = md.shape[k * md.n_nodes + md.n_nodes - 1];
    f->slope_top[k] = md.slope[k * md.n_nodes + md.n_nodes - 1];
  }
  f->n_nodes = md.n_nodes;
  f->height = md.height;
  f->shape = md.shape;
  free(md.slope);
  /* the shapes at the tendons' body anchors (linear between nodes; exact at a node) */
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

typedef struct fk {
  double ex, ey, dx, dy;   /* e, e' */
  double Sr, Srp, Sq;      /* S.r, S.r', S.q */
  double ve, vd, ge, gd;   /* v.e, v.e', g.e, g.e' */
} fk;

static fk kin(const wr_model *m, const double *y, const double *yp) {
  const wr_flex *f = &m->flx;
  fk k;
  double th = y[Y_TH];
  k.ex = cos(th);
  k.ey = sin(th);
  k.dx = -k.ey;
  k.dy = k.ex;
  k.Sr = k.Srp = k.Sq = 0;
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    k.Sq += f->S[j] * y[q];
    k.Sr += f->S[j] * y[q + 1];
    k.Srp += yp ? f->S[j] * yp[q + 1] : 0.0;
  }
  k.ve = y[Y_VX] * k.ex + y[Y_VY] * k.ey;
  k.vd = y[Y_VX] * k.dx + y[Y_VY] * k.dy;
  k.ge = m->gx * k.ex + m->gy * k.ey;
  k.gd = m->gx * k.dx + m->gy * k.dy;
  return k;
}

void wr_flex_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  const wr_flex *f = &m->flx;
  if (f->n == 0) return;
  fk k = kin(m, y, yp);
  double om = y[Y_OM], cr = 0;
  for (int j = 0; j < f->n; ++j) cr += f->c[j] * yp[f->off + 2 * j + 1];
  res[Y_VX] += k.ex * k.Srp + k.dx * om * k.Sr;
  res[Y_VY] += k.ey * k.Srp + k.dy * om * k.Sr;
  res[Y_OM] += cr - k.vd * k.Sr - k.gd * k.Sq;
  double ae = yp[Y_VX] * k.ex + yp[Y_VY] * k.ey;
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    res[q] += yp[q] - y[q + 1];
    res[q + 1] += f->S[j] * (ae + k.vd * om) + f->c[j] * yp[Y_OM] + f->mk[j] * yp[q + 1] +
                 f->dk[j] * y[q + 1] + f->kk[j] * y[q] - k.ge * f->S[j];
  }
}

void wr_flex_jacobian(const wr_model *m, double cj, const double *y, const double *yp, wr_emitter *e) {
  const wr_flex *f = &m->flx;
  if (f->n == 0) return;
  fk k = kin(m, y, yp);
  double om = y[Y_OM];
  double aed = yp[Y_VX] * k.dx + yp[Y_VY] * k.dy; /* v' . e' */
  wr_emit(e, Y_VX, Y_TH, k.dx * k.Srp - k.ex * om * k.Sr);
  wr_emit(e, Y_VX, Y_OM, k.dx * k.Sr);
  wr_emit(e, Y_VY, Y_TH, k.dy * k.Srp - k.ey * om * k.Sr);
  wr_emit(e, Y_VY, Y_OM, k.dy * k.Sr);
  wr_emit(e, Y_OM, Y_VX, -k.dx * k.Sr);
  wr_emit(e, Y_OM, Y_VY, -k.dy * k.Sr);
  wr_emit(e, Y_OM, Y_TH, k.ve * k.Sr + k.ge * k.Sq);
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j, r = q + 1;
    double S = f->S[j];
    wr_emit(e, Y_VX, r, S * (k.dx * om + cj * k.ex));
    wr_emit(e, Y_VY, r, S * (k.dy * om + cj * k.ey));
    wr_emit(e, Y_OM, r, cj * f->c[j] - k.vd * S);
    wr_emit(e, Y_OM, q, -k.gd * S);
    wr_emit(e, q, q, cj);
    wr_emit(e, q, r, -1.0);
    wr_emit(e, r, Y_VX, S * (cj * k.ex + om * k.dx));
    wr_emit(e, r, Y_VY, S * (cj * k.ey + om * k.dy));
    wr_emit(e, r, Y_TH, S * (aed - k.ve * om) - k.gd * S);
    wr_emit(e, r, Y_OM, S * k.vd + cj * f->c[j]);
    wr_emit(e, r, r, cj * f->mk[j] + f->dk[j]);
    wr_emit(e, r, q, f->kk[j]);
  }
}

void wr_flex_energy_eval(const wr_model *m, const double *y, wr_flex_energy *out) {
  const wr_flex *f = &m->flx;
  memset(out, 0, sizeof *out);
  if (f->n == 0) return;
  fk k = kin(m, y, NULL);
  double cr = 0;
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    cr += f->c[j] * y[q + 1];
    out->modal += 0.5 * f->mk[j] * y[q + 1] * y[q + 1] + 0.5 * f->kk[j] * y[q] * y[q];
    out->power += f->dk[j] * y[q + 1] * y[q + 1];
  }
  out->modal += k.ve * k.Sr + y[Y_OM] * cr;
  out->gravity = -k.ge * k.Sq;
}

double wr_flex_deflection(const wr_model *m, const double *y, double h) {
  const wr_flex *f = &m->flx;
  if (f->n == 0 || f->n_nodes < 2) return 0.0;
  /* linear interpolation of the node shapes */
  int i = 1;
  while (i < f->n_nodes - 1 && f->height[i] < h) ++i;
  double h0 = f->height[i - 1], h1 = f->height[i];
  double a = h <= h0 ? 0.0 : (h >= h1 ? 1.0 : (h - h0) / (h1 - h0));
  double u = 0;
  for (int j = 0; j < f->n; ++j) {
    double s = (1 - a) * f->shape[j * f->n_nodes + i - 1] + a * f->shape[j * f->n_nodes + i];
    u += s * y[f->off + 2 * j];
  }
  return u;
}

wr_status wr_flex_initial(const wr_model *m, double jack, double *y, double *yp, wr_error *err) {
  const wr_flex *f = &m->flx;
  if (f->n == 0) return WR_OK;
  /* static deflection: k_k q_k = (g . e) S_k + jack cos(th) phi_k(H)
   *   + sum_j T_j (u_j . e) phi_k(anchor_j)   (the strands' lateral pull) */
  double th = y[Y_TH], ge = m->gx * cos(th) + m->gy * sin(th);
  for (int j = 0; j < f->n; ++j) {
    long q = f->off + 2 * j;
    double Q = ge * f->S[j] + jack * cos(th) * f->phi_top[j];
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
