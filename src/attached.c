/* Attached mass on a flexible connection: a point mass m_a that belongs to
 * the body (e.g. the concrete block of Systems 2/3 bolted to the column by
 * threaded bars, thesis Appendix A.5) but slides relative to it along the
 * body's x axis by u, on a spring-dashpot k_a, c_a:
 *   k_a = m_a omega_a^2,  c_a = 2 zeta_a m_a omega_a,  omega_a = 2 pi f_a
 * (f_a is the mass's frequency with the body held fixed).
 *
 * Reference point.  The body's unknowns (xg, yg) stay those of G0, the
 * body-fixed point where the total CG lies when u = 0 (the case's CG), so
 * every other element (pad, tendons, sensors) is unchanged.  The carrier
 * (body minus the point mass) has M_c = M - m_a, its CG at
 * G0 - (m_a/M_c) rho and I_c = I - m_a M |rho|^2 / M_c, rho = (px, py) the
 * mass's rest position from G0 (body frame); so with u = 0 the total mass,
 * CG and inertia are exactly the case's.  A block taken as the mass keeps its
 * own rotary inertia m (w^2 + h^2)/12 in the carrier (the point mass has none).
 *
 * Kinematics (e = (cos th, sin th), e' = (-sin th, cos th), de/dth = e',
 * de'/dth = -e):  mass at  r_G0 + px e + py e' + u e,
 *   velocity v + om (px + u) e' - om py e + u' e.
 * Exact energies (T quadratic in u and u'; nothing is linearised: it is one
 * point mass, and the exact form costs no more than the linear one):
 *   T = M v^2/2 + J(u) om^2/2 + m_a [u om (v.e') + r (v.e) - r om py + r^2/2]
 *   J(u) = I + m_a (2 px u + u^2),   r = u'
 *   V = -M g.r_G0 - m_a u (g.e) + k_a u^2/2      (M_c rho_c + m_a rho = 0)
 *   Rayleigh: c_a r^2 / 2 (the connection's dashpot).
 * Rayleigh's mass-proportional damping (body.rayleigh_alpha) is alpha times
 * the whole mass matrix on the rates, as on a flexible column (src/flex.c):
 * beyond the rigid rows' alpha M v, alpha I om (src/body.c), alpha dT/dq' of
 * the mass's share,
 *   R3 += alpha m_a (u om e'_x + r e_x),  R4 likewise
 *   R5 += alpha m_a ((2 px u + u^2) om + u (v.e') - py r)
 *   Rr += alpha m_a (v.e - py om + r)
 * dissipating 2 alpha (T - the rigid body's T) more; its Jacobian:
 *   R3: th alpha m_a (r e'_x - u om e_x); om alpha m_a u e'_x; u alpha m_a om e'_x;
 *       r alpha m_a e_x   (R4 likewise)
 *   R5: vx alpha m_a u e'_x; vy alpha m_a u e'_y; th -alpha m_a u (v.e);
 *       om alpha m_a (2 px u + u^2); u alpha m_a (2 (px + u) om + v.e'); r -alpha m_a py
 *   Rr: vx alpha m_a e_x; vy alpha m_a e_y; th alpha m_a (v.e'); om -alpha m_a py; r alpha m_a
 * Lagrange's equations in (xg, yg, th, u) add to the body rows (which hold
 * M v' - M g and I om' - moments) and give the mass's rows:
 *   R3 += m_a [e_x r' + e'_x (u om' + 2 r om) - e_x u om^2]
 *   R4 += m_a [e_y r' + e'_y (u om' + 2 r om) - e_y u om^2]
 *   R5 += m_a [(2 px u + u^2) om' + 2 (px + u) r om + u (v'.e') - py r' - u (g.e')]
 *   Ru = u' - r
 *   Rr = m_a (r' + v'.e - py om' - (px + u) om^2 - g.e) + c_a r + k_a u
 * (Rr / m_a is the mass's acceleration along e minus gravity's component,
 * plus the connection's force: Newton for the point mass along the rail.)
 * d(T + V)/dt = -c_a r^2 - (the other elements' dissipation).
 * Jacobian (dR/dy + cj dR/dy'), with A = v'.e, B = v'.e', ge = g.e, gd = g.e':
 *   Ru: u cj; r -1
 *   Rr: vx m_a cj e_x; vy m_a cj e_y; th m_a (B - gd);
 *       om -m_a (2 (px + u) om + py cj); u k_a - m_a om^2; r m_a cj + c_a
 *   R3: th m_a [e'_x r' - e_x (u om' + 2 r om) - e'_x u om^2];
 *       om m_a [e'_x (u cj + 2 r) - 2 e_x u om]; u m_a [e'_x om' - e_x om^2];
 *       r m_a [e_x cj + 2 e'_x om]            (R4: likewise with y)
 *   R5: vx m_a u e'_x cj; vy m_a u e'_y cj; th m_a u (ge - A);
 *       om m_a [(2 px u + u^2) cj + 2 (px + u) r]; u m_a [2 (px + u) om' + 2 r om + B - gd];
 *       r m_a [2 (px + u) om - py cj]
 * Initial state: the body held at the drift, the mass at rest at its static
 * offset k_a u0 = m_a (g.e) (its weight's moment m_a u0 (g.e') about G0 is
 * carried by the jack), released from rest with accelerations solved from
 * the coupled mass matrix (wr_dae_accelerations).
 * Not combined with flexible-column modes (model.c refuses it): the block's
 * mass is in the column's fixed-base modes, and a mass riding on the
 * deflection would need modes computed without it and mode-mass coupling. */
#include <math.h>
#include <string.h>

#include "dae.h"

wr_attached_def wr_default_attached_def(void) {
  wr_attached_def a;
  memset(&a, 0, sizeof a);
  a.mass = a.x = a.y = NAN;
  a.damping = 0.02;
  return a;
}

wr_status wr_attached_build(wr_model *m, wr_error *err) {
  wr_attached *a = &m->att;
  const wr_model_def *d = &m->def;
  const wr_attached_def *ad = &d->attached;
  memset(a, 0, sizeof *a);
  if (!ad->enabled) return WR_OK;
  double ma = ad->mass, xa = ad->x, ya = ad->y;
  if (ad->block > 0) {
    const wr_block_def *bk = &d->geometry.blocks[ad->block - 1];
    ma = bk->mass;
    xa = bk->x_centre;
    ya = bk->y_bottom + bk->height / 2;
  }
  const wr_body_def *b = &d->body;
  a->on = 1;
  a->m = ma;
  a->px = xa - b->cg_x;
  a->py = ya - b->cg_y;
  a->omega = 2 * M_PI * ad->frequency;
  a->k = ma * a->omega * a->omega;
  a->c = 2 * ad->damping * ma * a->omega;
  double mc = b->mass - ma, rho2 = a->px * a->px + a->py * a->py;
  a->carrier_mass = mc;
  a->carrier_cg_x = b->cg_x - ma * a->px / mc;
  a->carrier_cg_y = b->cg_y - ma * a->py / mc;
  a->carrier_inertia = b->inertia_cg - ma * b->mass * rho2 / mc;
  if (!(a->carrier_inertia > 0))
    return wr_error_set(err, WR_ERR_INPUT, "attached.mass", NAN,
                        "a point mass %g at (%g, %g) carries more rotary inertia about the CG "
                        "(%g) than the whole body has (%g): the carrier would have none",
                        ma, xa, ya, ma * b->mass * rho2 / mc, b->inertia_cg);
  return WR_OK;
}

typedef struct ak {
  double ex, ey, dx, dy;     /* e, e' */
  double A, B, ge, gd, vs, vd; /* v'.e, v'.e', g.e, g.e', v.e, v.e' */
} ak;

static ak kin(const wr_model *m, const double *y, const double *yp) {
  ak k;
  double th = y[Y_TH];
  k.ex = cos(th);
  k.ey = sin(th);
  k.dx = -k.ey;
  k.dy = k.ex;
  k.A = yp ? yp[Y_VX] * k.ex + yp[Y_VY] * k.ey : 0.0;
  k.B = yp ? yp[Y_VX] * k.dx + yp[Y_VY] * k.dy : 0.0;
  k.ge = m->gx * k.ex + m->gy * k.ey;
  k.gd = m->gx * k.dx + m->gy * k.dy;
  k.vs = y[Y_VX] * k.ex + y[Y_VY] * k.ey;
  k.vd = y[Y_VX] * k.dx + y[Y_VY] * k.dy;
  return k;
}

void wr_attached_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  const wr_attached *a = &m->att;
  if (!a->on) return;
  ak k = kin(m, y, yp);
  long iu = a->off, ir = a->off + 1;
  double u = y[iu], r = y[ir], rp = yp[ir], om = y[Y_OM], omp = yp[Y_OM], ma = a->m;
  double lat = u * omp + 2 * r * om, cen = u * om * om, al = m->def.body.rayleigh_alpha * ma;
  res[Y_VX] += ma * (k.ex * rp + k.dx * lat - k.ex * cen) + al * (u * om * k.dx + r * k.ex);
  res[Y_VY] += ma * (k.ey * rp + k.dy * lat - k.ey * cen) + al * (u * om * k.dy + r * k.ey);
  res[Y_OM] += ma * ((2 * a->px * u + u * u) * omp + 2 * (a->px + u) * r * om + u * k.B -
                     a->py * rp - u * k.gd) +
               al * ((2 * a->px * u + u * u) * om + u * k.vd - a->py * r);
  res[iu] += yp[iu] - r;
  res[ir] += ma * (rp + k.A - a->py * omp - (a->px + u) * om * om - k.ge) + a->c * r + a->k * u +
             al * (k.vs - a->py * om + r);
}

void wr_attached_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                          wr_emitter *e) {
  const wr_attached *a = &m->att;
  if (!a->on) return;
  ak k = kin(m, y, yp);
  long iu = a->off, ir = a->off + 1;
  double u = y[iu], r = y[ir], rp = yp[ir], om = y[Y_OM], omp = yp[Y_OM], ma = a->m;
  double px = a->px, py = a->py, lat = u * omp + 2 * r * om, cen = u * om * om;
  double al = m->def.body.rayleigh_alpha * ma; /* Rayleigh's share (header) */
  /* kinematic row */
  wr_emit(e, iu, iu, cj);
  wr_emit(e, iu, ir, -1.0);
  /* the mass's row */
  wr_emit(e, ir, Y_VX, ma * cj * k.ex + al * k.ex);
  wr_emit(e, ir, Y_VY, ma * cj * k.ey + al * k.ey);
  wr_emit(e, ir, Y_TH, ma * (k.B - k.gd) + al * k.vd);
  wr_emit(e, ir, Y_OM, -ma * (2 * (px + u) * om + py * cj) - al * py);
  wr_emit(e, ir, iu, a->k - ma * om * om);
  wr_emit(e, ir, ir, ma * cj + a->c + al);
  /* the body's translation rows */
  const double ex[2] = {k.ex, k.ey}, dx[2] = {k.dx, k.dy};
  const long row[2] = {Y_VX, Y_VY};
  for (int j = 0; j < 2; ++j) {
    wr_emit(e, row[j], Y_TH, ma * (dx[j] * rp - ex[j] * lat - dx[j] * cen) + al * (r * dx[j] - u * om * ex[j]));
    wr_emit(e, row[j], Y_OM, ma * (dx[j] * (u * cj + 2 * r) - 2 * ex[j] * u * om) + al * u * dx[j]);
    wr_emit(e, row[j], iu, ma * (dx[j] * omp - ex[j] * om * om) + al * om * dx[j]);
    wr_emit(e, row[j], ir, ma * (ex[j] * cj + 2 * dx[j] * om) + al * ex[j]);
  }
  /* the body's rotation row */
  wr_emit(e, Y_OM, Y_VX, ma * u * k.dx * cj + al * u * k.dx);
  wr_emit(e, Y_OM, Y_VY, ma * u * k.dy * cj + al * u * k.dy);
  wr_emit(e, Y_OM, Y_TH, ma * u * (k.ge - k.A) - al * u * k.vs);
  wr_emit(e, Y_OM, Y_OM, ma * ((2 * px * u + u * u) * cj + 2 * (px + u) * r) + al * (2 * px * u + u * u));
  wr_emit(e, Y_OM, iu, ma * (2 * (px + u) * omp + 2 * r * om + k.B - k.gd) + al * (2 * (px + u) * om + k.vd));
  wr_emit(e, Y_OM, ir, ma * (2 * (px + u) * om - py * cj) - al * py);
}

void wr_attached_energy_eval(const wr_model *m, const double *y, wr_attached_energy *out) {
  const wr_attached *a = &m->att;
  memset(out, 0, sizeof *out);
  if (!a->on) return;
  ak k = kin(m, y, NULL);
  double u = y[a->off], r = y[a->off + 1], om = y[Y_OM], ma = a->m;
  out->kinetic = ma * (u * om * k.vd + r * k.vs - r * om * a->py + 0.5 * r * r) +
                 0.5 * ma * (2 * a->px * u + u * u) * om * om;
  out->gravity = -ma * u * k.ge;
  out->spring = 0.5 * a->k * u * u;
  out->power = a->c * r * r;
  out->rayleigh = 2 * m->def.body.rayleigh_alpha * out->kinetic;
}

double wr_attached_static_offset(const wr_model *m, double theta, double *moment) {
  const wr_attached *a = &m->att;
  if (moment) *moment = 0.0;
  if (!a->on) return 0.0;
  double ge = m->gx * cos(theta) + m->gy * sin(theta);
  double gd = -m->gx * sin(theta) + m->gy * cos(theta);
  double u0 = a->m * ge / a->k;
  if (moment) *moment = a->m * u0 * gd;
  return u0;
}
