/* Unbonded post-tensioned tendons: each from a body anchor A to a fixed
 * foundation anchor F.  The elongation comes from the geometry of the current
 * pose (the deformed base enters through the body's translation and
 * rotation), so no fitted reduction factor r_PT appears anywhere.
 *
 *   d = F - A(xg, yg, th),  L = |d|,  u = d / L (toward the foundation)
 *   A = (xg + rx, yg + ry), (rx, ry) = R(th) (a - cg)
 *   dL/dxg = -ux, dL/dyg = -uy, dL/dth = ux ry - uy rx
 *   du/dq = (dd/dq - u (u . dd/dq)) / L,  dd/dth = (ry, -rx)
 * Unknowns per tendon: T (algebraic) and, with a yield force, the plastic
 * elongation p (differential).
 *   RT = T - max(0, F_PT + k (L - L_rest - p)),   k = EA / L_u
 *   Rp = p' - max(0, T_trial - F_y) / (k tau)     (viscoplastic yield: the
 *        strand flows when the trial force passes F_y and keeps the plastic
 *        elongation, so it comes back with less prestress)
 * On the body: R3 -= T ux, R4 -= T uy, R5 -= T (rx uy - ry ux).
 * Jacobian: RT: T 1; q -k dL/dq (active); p k (active)
 *           Rp: p cj + 1/tau (flowing); q -dL/dq / tau (flowing)
 *           R3: T -ux; q -T dux/dq     R4: T -uy; q -T duy/dq
 *           R5: T -m; q -T dm/dq,  m = rx uy - ry ux,
 *               dm/dth = -ry uy + rx duy/dth - rx ux - ry dux/dth
 * Energy: stored int T dL = F_PT e + k e^2/2 (e = L - L_rest - p, while taut;
 * constant -F_PT^2/(2k) once slack), dissipated by yielding T p'. */
#include <math.h>
#include <string.h>

#include "dae.h"

wr_status wr_tendons_build(wr_model *m, double rest_xg, double rest_yg, wr_error *err) {
  wr_tendons *t = &m->tdn;
  const wr_body_def *b = &m->def.body;
  t->n = m->def.n_tendons;
  t->yielding = 0;
  for (int j = 0; j < t->n; ++j) t->yielding |= m->def.tendons[j].yield_force > 0;
  t->per = t->yielding ? 2 : 1;
  t->off = WR_NBODY + m->fnd.nunk;
  t->tau = m->fnd.omega_v > 0 ? (2 * M_PI / m->fnd.omega_v) / 20.0 : 1e-4;
  double base_rest_x = rest_xg - b->cg_x;
  for (int j = 0; j < t->n; ++j) {
    const wr_tendon_def *d = &m->def.tendons[j];
    if (d->yield_time > 0) t->tau = d->yield_time;
    t->ax[j] = base_rest_x + d->found_x;
    t->ay[j] = d->found_y;
    wr_tendon_geom g = wr_tendon_geometry(m, j, rest_xg, rest_yg, 0.0);
    t->l_rest[j] = g.L;
    double lu = d->free_length > 0 ? d->free_length : g.L;
    t->k[j] = d->ea / lu;
    if (!(g.L > 0))
      return wr_error_set(err, WR_ERR_INPUT, "tendons", NAN, "tendon %d has zero length", j);
  }
  return WR_OK;
}

static wr_tendon_geom geometry(const wr_model *m, int j, double xg, double yg, double th,
                               double ua) {
  const wr_tendon_def *d = &m->def.tendons[j];
  wr_tendon_geom g;
  wr_basepoint r = wr_body_point(m, d->body_x, d->body_y, th);
  double ex = cos(th), ey = sin(th);
  r.rx += ua * ex; /* the column's lateral deflection at the anchor, along the body x axis */
  r.ry += ua * ey;
  double dx = m->tdn.ax[j] - xg - r.rx, dy = m->tdn.ay[j] - yg - r.ry;
  g.L = hypot(dx, dy);
  g.ux = dx / g.L;
  g.uy = dy / g.L;
  g.rx = r.rx;
  g.ry = r.ry;
  /* dd/dq for q = xg, yg, th */
  const double ddx[3] = {-1.0, 0.0, r.ry}, ddy[3] = {0.0, -1.0, -r.rx};
  for (int q = 0; q < 3; ++q) {
    double ud = g.ux * ddx[q] + g.uy * ddy[q];
    g.dL[q] = ud;
    g.dux[q] = (ddx[q] - g.ux * ud) / g.L;
    g.duy[q] = (ddy[q] - g.uy * ud) / g.L;
  }
  /* dd/du_a = -e */
  double ud = -(g.ux * ex + g.uy * ey);
  g.dL_a = ud;
  g.dux_a = (-ex - g.ux * ud) / g.L;
  g.duy_a = (-ey - g.uy * ud) / g.L;
  return g;
}

wr_tendon_geom wr_tendon_geometry(const wr_model *m, int j, double xg, double yg, double th) {
  return geometry(m, j, xg, yg, th, 0.0);
}

static double anchor_deflection(const wr_model *m, int j, const double *y) {
  double ua = 0;
  for (int k = 0; k < m->flx.n; ++k) ua += m->flx.phi_anchor[j][k] * y[m->flx.off + 2 * k];
  return ua;
}

wr_tendon_geom wr_tendon_geometry_y(const wr_model *m, int j, const double *y) {
  return geometry(m, j, y[Y_XG], y[Y_YG], y[Y_TH], anchor_deflection(m, j, y));
}

double wr_tendon_force_law(const wr_model *m, int j, double dl, double p) {
  double t = m->def.tendons[j].prestress + m->tdn.k[j] * (dl - p);
  return t > 0 ? t : 0.0;
}

double wr_tendon_static_force(const wr_model *m, int j, double dl) {
  double t = wr_tendon_force_law(m, j, dl, 0.0), fy = m->def.tendons[j].yield_force;
  return fy > 0 && t > fy ? fy : t;
}

static double plastic_rate(const wr_model *m, int j, double trial, int *flowing) {
  double fy = m->def.tendons[j].yield_force;
  *flowing = fy > 0 && trial > fy;
  return *flowing ? (trial - fy) / (m->tdn.k[j] * m->tdn.tau) : 0.0;
}

void wr_tendons_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  const wr_tendons *t = &m->tdn;
  for (int j = 0; j < t->n; ++j) {
    long r = t->off + (long)t->per * j;
    wr_tendon_geom g = wr_tendon_geometry_y(m, j, y);
    double p = t->yielding ? y[r + 1] : 0.0, T = y[r];
    double trial = m->def.tendons[j].prestress + t->k[j] * (g.L - t->l_rest[j] - p);
    res[r] = T - (trial > 0 ? trial : 0.0);
    /* generalised force on the column's modes: T u . e phi_k(anchor) */
    double ue = g.ux * cos(y[Y_TH]) + g.uy * sin(y[Y_TH]);
    for (int k = 0; k < m->flx.n; ++k) res[m->flx.off + 2 * k + 1] -= T * ue * m->flx.phi_anchor[j][k];
    if (t->yielding) {
      int fl;
      res[r + 1] = yp[r + 1] - plastic_rate(m, j, trial, &fl);
    }
    res[Y_VX] -= T * g.ux;
    res[Y_VY] -= T * g.uy;
    res[Y_OM] -= T * (g.rx * g.uy - g.ry * g.ux);
  }
}

void wr_tendons_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                         wr_emitter *e) {
  const wr_tendons *t = &m->tdn;
  const wr_flex *fx = &m->flx;
  const long qcol[3] = {Y_XG, Y_YG, Y_TH};
  double th = y[Y_TH], ex = cos(th), ey = sin(th);
  for (int j = 0; j < t->n; ++j) {
    long r = t->off + (long)t->per * j;
    wr_tendon_geom g = wr_tendon_geometry_y(m, j, y);
    double p = t->yielding ? y[r + 1] : 0.0, T = y[r];
    double trial = m->def.tendons[j].prestress + t->k[j] * (g.L - t->l_rest[j] - p);
    double act = trial > 0 ? 1.0 : 0.0;
    int fl = 0;
    if (t->yielding) (void)plastic_rate(m, j, trial, &fl);
    /* moment arm m = rx uy - ry ux and its partials (drx/dth = -ry, dry/dth = rx;
     * d(rx, ry)/du_a = e) */
    double mm = g.rx * g.uy - g.ry * g.ux, dm[3];
    for (int q = 0; q < 3; ++q) dm[q] = g.rx * g.duy[q] - g.ry * g.dux[q];
    dm[2] += -g.ry * g.uy - g.rx * g.ux;
    double dm_a = ex * g.uy - ey * g.ux + g.rx * g.duy_a - g.ry * g.dux_a;
    wr_emit(e, r, r, 1.0);
    for (int q = 0; q < 3; ++q) wr_emit(e, r, qcol[q], -act * t->k[j] * g.dL[q]);
    if (t->yielding) {
      wr_emit(e, r, r + 1, act * t->k[j]);
      wr_emit(e, r + 1, r + 1, cj + (fl ? 1.0 / t->tau : 0.0));
      for (int q = 0; q < 3; ++q) wr_emit(e, r + 1, qcol[q], fl ? -g.dL[q] / t->tau : 0.0);
    }
    wr_emit(e, Y_VX, r, -g.ux);
    wr_emit(e, Y_VY, r, -g.uy);
    wr_emit(e, Y_OM, r, -mm);
    for (int q = 0; q < 3; ++q) {
      wr_emit(e, Y_VX, qcol[q], -T * g.dux[q]);
      wr_emit(e, Y_VY, qcol[q], -T * g.duy[q]);
      wr_emit(e, Y_OM, qcol[q], -T * dm[q]);
    }
    /* the modes: the anchor deflection u_a = sum phi_k q_k, and the generalised
     * force -T (u . e) phi_k in the modal rows */
    double ue = g.ux * ex + g.uy * ey;
    for (int k = 0; k < fx->n; ++k) {
      double ph = fx->phi_anchor[j][k];
      long qk = fx->off + 2 * k, rk = qk + 1;
      wr_emit(e, r, qk, -act * t->k[j] * g.dL_a * ph);
      if (t->yielding) wr_emit(e, r + 1, qk, fl ? -g.dL_a * ph / t->tau : 0.0);
      wr_emit(e, Y_VX, qk, -T * g.dux_a * ph);
      wr_emit(e, Y_VY, qk, -T * g.duy_a * ph);
      wr_emit(e, Y_OM, qk, -T * dm_a * ph);
      wr_emit(e, rk, r, -ue * ph);
      for (int q = 0; q < 3; ++q) {
        double due = g.dux[q] * ex + g.duy[q] * ey;
        if (q == 2) due += -g.ux * ey + g.uy * ex; /* u . de/dth */
        wr_emit(e, rk, qcol[q], -T * due * ph);
      }
      for (int l = 0; l < fx->n; ++l) {
        double due = g.dux_a * ex + g.duy_a * ey;
        wr_emit(e, rk, fx->off + 2 * l, -T * due * ph * fx->phi_anchor[j][l]);
      }
    }
  }
}

void wr_tendons_energy_eval(const wr_model *m, const double *y, const double *yp,
                            wr_tendon_energy *out) {
  const wr_tendons *t = &m->tdn;
  memset(out, 0, sizeof *out);
  for (int j = 0; j < t->n; ++j) {
    long r = t->off + (long)t->per * j;
    wr_tendon_geom g = wr_tendon_geometry_y(m, j, y);
    double p = t->yielding ? y[r + 1] : 0.0, fpt = m->def.tendons[j].prestress, k = t->k[j];
    double el = g.L - t->l_rest[j] - p, slack = -fpt / k;
    out->stored += el > slack ? fpt * el + 0.5 * k * el * el : -0.5 * fpt * fpt / k;
    if (t->yielding) out->power_yield += y[r] * yp[r + 1];
  }
}

void wr_tendons_static_load(const wr_model *m, double xg, double yg, double th, double *fx,
                            double *fy, double *mom) {
  *fx = *fy = *mom = 0.0;
  for (int j = 0; j < m->tdn.n; ++j) {
    wr_tendon_geom g = wr_tendon_geometry(m, j, xg, yg, th);
    double T = wr_tendon_static_force(m, j, g.L - m->tdn.l_rest[j]);
    *fx += T * g.ux;
    *fy += T * g.uy;
    *mom += T * (g.rx * g.uy - g.ry * g.ux);
  }
}

double wr_tendon_rigid_elongation(const wr_model_def *d, int j, double theta) {
  if (!d || j < 0 || j >= d->n_tendons) return NAN;
  const wr_tendon_def *t = &d->tendons[j];
  /* rigid body on a rigid base, rocking on the corner it rocks on for this
   * sign of theta (s = -b for theta > 0), base centre at the origin at rest */
  double px = theta >= 0 ? -d->body.half_width : d->body.half_width;
  double c = cos(theta), s = sin(theta), vx = t->body_x - px, vy = t->body_y;
  double ax = px + vx * c - vy * s, ay = vx * s + vy * c;
  return hypot(ax - t->found_x, ay - t->found_y) - hypot(t->body_x - t->found_x, t->body_y - t->found_y);
}
