/* The IDA driver, in the SUNDIALS order: create, init, tolerances, sparse
 * matrix, KLU (AMD ordering by default), linear solver, Jacobian, roots,
 * quadratures, solve loop, statistics, free (one cleanup path).
 *
 * Contact switches are handled by plain error control: the normal laws are
 * continuous (Hunt-Crossley has no force jump at touchdown; Kelvin-Voigt's
 * jump only reaches the algebraic forces, which are excluded from the error
 * test by IDASetSuppressAlg).  Body states get weights that do not dilute
 * with N (IDAWFtolerances).  Dissipated energies are IDA quadratures. */
#include <idas/idas.h> /* IDAS = IDA plus quadratures (used for the dissipated energies) */
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <time.h>

#include "dae.h"
#include "winkrock/series.h"

enum { Q_PAD = 0, Q_FRICTION = 1, Q_BODY = 2, Q_YIELD = 3, Q_MODAL = 4, Q_ATTACHED = 5,
       Q_FALLING = 6, Q_PLASTIC = 7, Q_INPUT = 8, NQ = 9 };
/* Q_INPUT is the work of the ground motion's inertial load (docs/ground.md),
 * not a dissipation: the balance takes it apart */

typedef struct run_ctx {
  const wr_model *m;
  wr_model *mut;      /* the same model: its effective gravity follows the ground (set_time) */
  char last_msg[400];
} run_ctx;

static int res_fn(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *ud) {
  const run_ctx *c = ud;
  wr_model_set_time(c->mut, t);
  return wr_dae_residual(c->m, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp),
                         N_VGetArrayPointer(rr));
}

static int jac_fn(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                  void *ud, N_Vector t1, N_Vector t2, N_Vector t3) {
  const run_ctx *c = ud;
  const wr_model *m = c->m;
  wr_model_set_time(c->mut, t);
  sunindextype *cp = SUNSparseMatrix_IndexPointers(J), *ri = SUNSparseMatrix_IndexValues(J);
  double *data = SUNSparseMatrix_Data(J);
  for (long i = 0; i <= m->neq; ++i) cp[i] = m->colptr[i];
  for (long k = 0; k < m->nnz; ++k) {
    ri[k] = m->rowval[k];
    data[k] = 0.0;
  }
  wr_emitter e = {.values = 1, .slot = m->slot, .data = data};
  wr_dae_jacobian(m, cj, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), &e);
  return 0;
}

static int ewt_fn(N_Vector yy, N_Vector ew, void *ud) {
  const run_ctx *c = ud;
  const wr_model *m = c->m;
  const double *y = N_VGetArrayPointer(yy);
  double *w = N_VGetArrayPointer(ew);
  double rtol = m->def.solver.rtol;
  double body_scale = m->def.solver.body_weighting ? sqrt((double)m->neq / WR_NBODY) : 1.0;
  const double atol_body[WR_NBODY] = {m->atol_len, m->atol_len, m->atol_angle,
                                      m->atol_vel_xy, m->atol_vel_xy, m->atol_om};
  for (int i = 0; i < WR_NBODY; ++i) w[i] = body_scale / (rtol * fabs(y[i]) + atol_body[i]);
  const wr_foundation *f = &m->fnd;
  for (int i = 0; i < f->n && f->condensed; ++i)
    if (f->tangential && !f->lumped) {
      long r = f->off + (long)f->per * i;
      w[r] = 1.0 / (rtol * fabs(y[r]) + m->atol_e);
    }
  if (f->lumped && f->tangential) w[f->off] = 1.0 / (rtol * fabs(y[f->off]) + m->atol_e);
  for (int i = 0; i < f->n && !f->condensed; ++i) {
    long r = f->off + (long)f->per * i;
    /* a spring's forces to the force its own position tolerance makes,
     * k_i atol_len (= kt_i atol_e), as the tangential deformation already is:
     * the forces are algebraic, out of the error test with the default
     * solver.suppress_alg, so this only says when Newton has converged them
     * (with suppress_alg off they enter the error test at this tolerance) */
    double af = fmax(m->atol_force, f->k[i] * m->atol_len);
    w[r] = 1.0 / (rtol * fabs(y[r]) + af);
    if (f->tangential) {
      w[r + 1] = 1.0 / (rtol * fabs(y[r + 1]) + af);
      w[r + 2] = 1.0 / (rtol * fabs(y[r + 2]) + m->atol_e);
    }
  }
  for (int j = 0; j < m->tdn.n; ++j) {
    long r = m->tdn.off + (long)m->tdn.per * j;
    /* the tendon force (algebraic, out of the error test) converged to 1e-2
     * rtol: at rtol its Newton error (~1e-5 of T in the swings) showed as a
     * 1e-6 in wander of the plastic elongation read back from the outputs
     * (test_tendon); the tighter weight costs no steps (System 1, 5.5 kip,
     * N = 64: 29630 -> 29545 steps, residuals +1.6%) */
    w[r] = 1.0 / (1e-2 * rtol * fabs(y[r]) + m->atol_force);
    if (m->tdn.yielding) w[r + 1] = 1.0 / (rtol * fabs(y[r + 1]) + m->atol_len);
  }
  for (int i = 0; i < f->n && f->plastic; ++i) {
    /* a plastic pad's set: a length, at the position tolerance */
    long r = f->off + (long)f->per * i + f->per - 1;
    w[r] = 1.0 / (rtol * fabs(y[r]) + m->atol_len);
  }
  for (int j = 0; j < m->flx.n; ++j) {
    long r = m->flx.off + 2 * j;
    w[r] = body_scale / (rtol * fabs(y[r]) + m->atol_len);
    /* the modal rate energy-consistent with atol_len in the mode's own
     * vibration (atol_len omega_k), as the CG velocities are in the pad's.
     * The rocking rate's atol_vel (System 2: 570x tighter than that for its
     * 540 Hz third mode) made IDA fail its error test in storms: System 2
     * flexible, 3 s, rtol 1e-6: 39467 steps with 16201 error-test failures ->
     * 22062 with 4039; across rtol 1e-7 .. 3e-6 the old weight took 35.6k-74.2k
     * steps, erratically, this one 21.3k-23.9k (docs/condensed.md) */
    double av = fmax(m->atol_vel, m->atol_len * sqrt(m->flx.kk[j] / m->flx.mk[j]));
    w[r + 1] = body_scale / (rtol * fabs(y[r + 1]) + av);
  }
  if (m->att.on) {
    /* the attached mass: its offset at atol_len, its rate energy-consistent
     * with that in its own mode (atol_len omega_a), as the CG velocities */
    long r = m->att.off;
    w[r] = body_scale / (rtol * fabs(y[r]) + m->atol_len);
    w[r + 1] = body_scale / (rtol * fabs(y[r + 1]) + fmax(m->atol_vel, m->atol_len * m->att.omega));
  }
  return 0;
}

static int root_fn(realtype t, N_Vector yy, N_Vector yp, realtype *g, void *ud) {
  const run_ctx *c = ud;
  double th = N_VGetArrayPointer(yy)[Y_TH];
  g[0] = th - c->m->theta_over_pos;
  g[1] = th + c->m->theta_over_neg;
  return 0;
}

static int quad_fn(realtype t, N_Vector yy, N_Vector yp, N_Vector rq, void *ud) {
  const run_ctx *c = ud;
  wr_foundation_energy fe;
  const double *y = N_VGetArrayPointer(yy);
  wr_foundation_energy_eval(c->m, y, N_VGetArrayPointer(yp), &fe);
  if (!isfinite(fe.power_pad)) return 1; /* pad.compliance's sinks did not converge here: recoverable */
  double *q = N_VGetArrayPointer(rq);
  q[Q_PAD] = fe.power_pad;
  q[Q_FRICTION] = fe.power_friction;
  wr_tendon_energy te;
  wr_tendons_energy_eval(c->m, y, N_VGetArrayPointer(yp), &te);
  q[Q_YIELD] = te.power_yield;
  wr_flex_energy fl;
  wr_flex_energy_eval(c->m, y, &fl);
  q[Q_MODAL] = fl.power;
  wr_attached_energy ae;
  wr_attached_energy_eval(c->m, y, &ae);
  q[Q_ATTACHED] = ae.power;
  q[Q_BODY] = wr_body_power(c->m, y) + fl.rayleigh + ae.rayleigh; /* Rayleigh's, over the whole mass matrix */
  q[Q_FALLING] = wr_falling_power(c->m, y);
  q[Q_PLASTIC] = fe.power_plastic;
  /* the ground's inertial load -a_g on the body's momentum (rigid + modal) */
  wr_model_set_time(c->mut, t);
  double px, py;
  wr_model_momentum(c->m, y, &px, &py);
  q[Q_INPUT] = -((c->m->gx0 - c->m->gx) * px + (c->m->gy0 - c->m->gy) * py);
  return 0;
}

static void err_fn(int code, const char *module, const char *function, char *msg, void *ud) {
  run_ctx *c = ud;
  snprintf(c->last_msg, sizeof c->last_msg, "%s/%s: %s", module, function, msg);
}

/* ---- output columns ------------------------------------------------------ */
enum {
  C_T, C_TH, C_OM, C_TOP, C_DRIFT, C_BX, C_BY, C_CL, C_NA, C_NALED, C_COP, C_ROT,
  C_FH, C_FV, C_FT, C_MB, C_EK, C_EG, C_ESN, C_EST, C_ETD, C_EMOD, C_DPAD, C_DFR, C_DBODY,
  C_DYLD, C_DMOD, C_EATT, C_DATT, C_DFALL, C_TOPF, C_RELROT, C_ETOT, C_BAL, C_PSTRESS, C_PSET,
  C_DPLAST, C_WIN, C_AGX, C_AGY, C_AAX, C_AAY, C_NFIXED
};

/* the solver log: IDA's counters at each output time, cumulative from t = 0 */
enum { L_T, L_STEPS, L_RES, L_JAC, L_NEWTON, L_CONV_FAIL, L_ERR_FAIL, L_H, L_ORDER, L_NCOLS };
static void setup_log_columns(wr_table *t) {
  static const char *const names[L_NCOLS] = {"t", "steps", "residuals", "jacobians", "newton_iters",
                                             "conv_fails", "err_test_fails", "h_last", "order"};
  wr_table_init(t);
  for (int j = 0; j < L_NCOLS; ++j) wr_table_add_col(t, names[j], j == L_T || j == L_H ? "s" : "1");
}

static wr_status push_log_row(void *mem, double t, wr_table *log) {
  double row[L_NCOLS] = {t, 0, 0, 0, 0, 0, 0, 0, 0};
  if (mem) {
    long v[6] = {0, 0, 0, 0, 0, 0};
    realtype h = 0;
    int q = 0;
    IDAGetNumSteps(mem, &v[0]);
    IDAGetNumResEvals(mem, &v[1]);
    IDAGetNumJacEvals(mem, &v[2]);
    IDAGetNumNonlinSolvIters(mem, &v[3]);
    IDAGetNumNonlinSolvConvFails(mem, &v[4]);
    IDAGetNumErrTestFails(mem, &v[5]);
    IDAGetLastStep(mem, &h);
    IDAGetLastOrder(mem, &q);
    for (int j = 0; j < 6; ++j) row[L_STEPS + j] = (double)v[j];
    row[L_H] = h;
    row[L_ORDER] = q;
  }
  return wr_table_push(log, row);
}

static void setup_columns(const wr_model *m, wr_table *t) {
  const wr_units *u = &m->def.units;
  char fl[WR_NAME_LEN];
  snprintf(fl, sizeof fl, "%s", u->energy);
  wr_table_init(t);
  wr_table_add_col(t, "t", "s");
  wr_table_add_col(t, "theta", "rad");
  wr_table_add_col(t, "theta_dot", "rad/s");
  wr_table_add_col(t, "top_disp", u->length);
  wr_table_add_col(t, "top_drift", "1");
  wr_table_add_col(t, "base_x", u->length);
  wr_table_add_col(t, "base_y", u->length);
  wr_table_add_col(t, "contact_length", u->length);
  wr_table_add_col(t, "na_edge", u->length);
  wr_table_add_col(t, "na_led", u->length);
  wr_table_add_col(t, "cop", u->length);
  wr_table_add_col(t, "rot_centre", u->length);
  wr_table_add_col(t, "Fh", u->force);
  wr_table_add_col(t, "Fv", u->force);
  wr_table_add_col(t, "Ftot", u->force);
  wr_table_add_col(t, "base_moment", u->moment);
  wr_table_add_col(t, "E_kinetic", fl);
  wr_table_add_col(t, "E_gravity", fl);
  wr_table_add_col(t, "E_spring_n", fl);
  wr_table_add_col(t, "E_spring_t", fl);
  wr_table_add_col(t, "E_tendon", fl);
  wr_table_add_col(t, "E_modal", fl);
  wr_table_add_col(t, "D_pad", fl);
  wr_table_add_col(t, "D_friction", fl);
  wr_table_add_col(t, "D_body", fl);
  wr_table_add_col(t, "D_yield", fl);
  wr_table_add_col(t, "D_modal", fl);
  wr_table_add_col(t, "E_attached", fl);
  wr_table_add_col(t, "D_attached", fl);
  wr_table_add_col(t, "D_falling", fl);
  wr_table_add_col(t, "top_flex", u->length);
  wr_table_add_col(t, "rel_rotation", "rad");
  wr_table_add_col(t, "E_total", fl);
  wr_table_add_col(t, "balance_error", fl);
  wr_table_add_col(t, "peak_stress", u->stress);
  wr_table_add_col(t, "pad_set", u->length);
  wr_table_add_col(t, "D_pad_plastic", fl);
  char acc[WR_NAME_LEN];
  snprintf(acc, sizeof acc, "%s/s^2", u->length);
  wr_table_add_col(t, "W_input", fl);
  wr_table_add_col(t, "ag_x", acc);
  wr_table_add_col(t, "ag_y", acc);
  wr_table_add_col(t, "acc_abs_x", acc);
  wr_table_add_col(t, "acc_abs_y", acc);
  for (int i = 0; i < m->def.n_sensors; ++i) {
    char nm[WR_NAME_LEN];
    snprintf(nm, sizeof nm, "%s_dx", m->def.sensors[i].name);
    wr_table_add_col(t, nm, u->length);
    snprintf(nm, sizeof nm, "%s_dy", m->def.sensors[i].name);
    wr_table_add_col(t, nm, u->length);
  }
  for (int j = 0; j < m->flx.n; ++j) {
    char nm[WR_NAME_LEN];
    /* bending modes q1.., then the axial modes qa1.. (top displacement) */
    if (j < m->flx.nb) snprintf(nm, sizeof nm, "q%d", j + 1);
    else snprintf(nm, sizeof nm, "qa%d", j - m->flx.nb + 1);
    wr_table_add_col(t, nm, u->length);
  }
  for (int j = 0; j < m->def.n_tendons; ++j) {
    char nm[WR_NAME_LEN];
    snprintf(nm, sizeof nm, "tendon%d_force", j + 1);
    wr_table_add_col(t, nm, u->force);
    snprintf(nm, sizeof nm, "tendon%d_elong", j + 1);
    wr_table_add_col(t, nm, u->length);
    snprintf(nm, sizeof nm, "tendon%d_rpt", j + 1);
    wr_table_add_col(t, nm, "1");
  }
  if (m->att.on) {
    char vel[WR_NAME_LEN];
    snprintf(vel, sizeof vel, "%s/s", u->length);
    wr_table_add_col(t, "att_u", u->length);
    wr_table_add_col(t, "att_v", vel);
  }
}

/* zero crossing s of a linear function of s given its values at -b and b */
static double line_zero(double vm, double vp, double b) {
  if (vm == vp) return NAN;
  return -b + 2 * b * vm / (vm - vp);
}

typedef struct rest_state {
  double xg, yg, Eg, En; /* upright rest on the springs */
  double field[WR_MAX_SENSORS]; /* the toe's field at each bottom sensor at rest (pad.compliance) */
} rest_state;

static void fill_row(const wr_model *m, const rest_state *rest, double t, const double *y,
                     const double *yp, const double *q, double E0, double *row) {
  const wr_body_def *b = &m->def.body;
  double th = y[Y_TH], hb = b->half_width;
  wr_foundation_energy fe;
  wr_foundation_energy_eval(m, y, yp, &fe);
  /* rest position of a body point (theta = 0): (rest.xg + px, rest.yg + py) */
  wr_basepoint top = wr_body_point(m, 0.0, b->height, th);
  wr_basepoint c0 = wr_body_point(m, 0.0, 0.0, th);
  double top_rest_x = rest->xg - b->cg_x;
  double base_rest_x = rest->xg - b->cg_x, base_rest_y = rest->yg - b->cg_y;
  row[C_T] = t;
  row[C_TH] = th;
  row[C_OM] = y[Y_OM];
  double u_top = wr_flex_deflection(m, y, b->height), ua_top = wr_flex_axial_displacement(m, y, b->height);
  row[C_TOP] = y[Y_XG] + top.rx + u_top * cos(th) - ua_top * sin(th) - top_rest_x;
  row[C_DRIFT] = row[C_TOP] / b->height;
  row[C_BX] = y[Y_XG] + c0.rx - base_rest_x;
  row[C_BY] = y[Y_YG] + c0.ry - base_rest_y;
  /* penetration along the base line is linear in s (rigid base) */
  double pm = -(y[Y_YG] + wr_body_point(m, -hb, 0.0, th).ry);
  double pp = -(y[Y_YG] + wr_body_point(m, hb, 0.0, th).ry);
  double s0 = line_zero(pm, pp, hb);
  double cl;
  if (pm > 0 && pp > 0) cl = 2 * hb;
  else if (pm <= 0 && pp <= 0) cl = 0;
  else cl = pm > 0 ? s0 + hb : hb - s0;
  if (m->fnd.compliant) {
    /* the sinks move the contact's edge: the loaded parts of the cells, from
     * the corner that is down */
    cl = wr_foundation_contact_length(m, y);
    s0 = cl > 0 && cl < 2 * hb ? (pm > pp ? -hb + cl : hb - cl) : NAN;
  }
  row[C_CL] = cl;
  row[C_NA] = (pm > 0) != (pp > 0) || (m->fnd.compliant && isfinite(s0)) ? s0 : NAN;
  /* LED way (Fig 3-37): line through the vertical displacements from rest of
   * the bottom-edge sensors, at their rest positions; its zero crossing.
   * Without such sensors, the base line's own corners stand in. */
  {
    double lx[WR_MAX_SENSORS + 2], ld[WR_MAX_SENSORS + 2];
    int nl = 0;
    for (int i = 0; i < m->def.n_sensors; ++i) {
      const wr_sensor_def *s = &m->def.sensors[i];
      if (!s->bottom) continue;
      wr_basepoint p = wr_body_point(m, s->x, s->y, th);
      lx[nl] = s->x;
      ld[nl++] = y[Y_YG] + p.ry - (rest->yg + s->y - b->cg_y) + wr_foundation_sensor_field(m, i, y) -
                 rest->field[i];
    }
    if (nl < 2) {
      nl = 0;
      for (int k = -1; k <= 1; k += 2) {
        lx[nl] = k * hb;
        ld[nl++] = y[Y_YG] + wr_body_point(m, k * hb, 0.0, th).ry - (rest->yg - b->cg_y);
      }
    }
    row[C_NALED] = wr_led_neutral_axis(lx, ld, nl, hb);
  }
  row[C_COP] = fe.cop;
  /* rotation centre: point of the base line whose vertical velocity is zero */
  double vm = y[Y_VY] + y[Y_OM] * wr_body_point(m, -hb, 0.0, th).rx;
  double vp = y[Y_VY] + y[Y_OM] * wr_body_point(m, hb, 0.0, th).rx;
  double sr = line_zero(vm, vp, hb);
  row[C_ROT] = fabs(sr) <= 10 * hb ? sr : NAN;
  row[C_FH] = fe.fh;
  row[C_FV] = fe.fv;
  row[C_FT] = hypot(fe.fh, fe.fv);
  row[C_MB] = fe.moment_base;
  row[C_EK] = wr_body_kinetic(m, y);
  row[C_EG] = wr_body_gravity(m, y) - rest->Eg;
  row[C_ESN] = fe.spring_n - rest->En;
  row[C_EST] = fe.spring_t;
  wr_tendon_energy te;
  wr_tendons_energy_eval(m, y, yp, &te);
  row[C_ETD] = te.stored;
  wr_flex_energy fx;
  wr_flex_energy_eval(m, y, &fx);
  row[C_EMOD] = fx.modal;
  row[C_EG] += fx.gravity;
  row[C_DMOD] = q[Q_MODAL];
  wr_attached_energy ae;
  wr_attached_energy_eval(m, y, &ae);
  row[C_EK] += ae.kinetic;
  row[C_EG] += ae.gravity;
  row[C_EATT] = ae.spring;
  row[C_DATT] = q[Q_ATTACHED];
  row[C_DFALL] = q[Q_FALLING];
  row[C_TOPF] = u_top * cos(th);
  {
    double rr = 0;
    for (int j = 0; j < m->flx.n; ++j) rr -= m->flx.slope_top[j] * y[m->flx.off + 2 * j];
    row[C_RELROT] = rr; /* top minus bottom rotation (CCW), Fig 3-13 */
  }
  row[C_DPAD] = q[Q_PAD];
  row[C_DFR] = q[Q_FRICTION];
  row[C_DBODY] = q[Q_BODY];
  row[C_DYLD] = q[Q_YIELD];
  row[C_DPLAST] = q[Q_PLASTIC];
  row[C_PSTRESS] = fe.peak_stress;
  row[C_PSET] = fe.max_set;
  row[C_ETOT] =
      row[C_EK] + row[C_EG] + row[C_ESN] + row[C_EST] + row[C_ETD] + row[C_EMOD] + row[C_EATT];
  double dissipated = 0;
  for (int j = 0; j < NQ; ++j)
    if (j != Q_INPUT) dissipated += q[j];
  row[C_WIN] = q[Q_INPUT];
  row[C_AGX] = m->ag_h;
  row[C_AGY] = m->ag_v;
  {
    /* the CG's absolute acceleration, world frame: its acceleration in the
     * foundation frame turned back by beta, plus the ground's */
    double be = m->def.pad.inclination, ax = yp[Y_VX], ay = yp[Y_VY];
    row[C_AAX] = ax * cos(be) - ay * sin(be) + m->ag_h;
    row[C_AAY] = ax * sin(be) + ay * cos(be) + m->ag_v;
  }
  row[C_BAL] = row[C_ETOT] + dissipated - E0 - q[Q_INPUT];
  for (int j = 0; j < m->flx.n; ++j) row[C_NFIXED + 2 * m->def.n_sensors + j] = y[m->flx.off + 2 * j];
  /* tendons: base forces include them; r_PT = elongation / (b theta) (Eq 4-16) */
  int base = C_NFIXED + 2 * m->def.n_sensors + m->flx.n;
  for (int j = 0; j < m->tdn.n; ++j) {
    wr_tendon_geom g = wr_tendon_geometry_y(m, j, y);
    double dl = g.L - m->tdn.l_rest[j];
    row[base + 3 * j] = y[m->tdn.off + (long)m->tdn.per * j];
    row[base + 3 * j + 1] = dl;
    row[base + 3 * j + 2] = fabs(th) > 1e-6 ? dl / (hb * fabs(th)) : NAN;
  }
  if (m->att.on) {
    row[base + 3 * m->tdn.n] = y[m->att.off];
    row[base + 3 * m->tdn.n + 1] = y[m->att.off + 1];
  }
  for (int i = 0; i < m->def.n_sensors; ++i) {
    const wr_sensor_def *s = &m->def.sensors[i];
    wr_basepoint p = wr_body_point(m, s->x, s->y, th);
    double us = wr_flex_deflection(m, y, s->y), ua = wr_flex_axial_displacement(m, y, s->y);
    row[C_NFIXED + 2 * i] = y[Y_XG] + p.rx + us * cos(th) - ua * sin(th) - (rest->xg + s->x - b->cg_x);
    row[C_NFIXED + 2 * i + 1] = y[Y_YG] + p.ry + us * sin(th) + ua * cos(th) - (rest->yg + s->y - b->cg_y) +
                                wr_foundation_sensor_field(m, i, y) - rest->field[i];
  }
}

/* the upright rest state on the springs: reference for displacements and
 * energies; -1: out of memory, -2: pad.compliance's sinks did not converge */
#define REST_FAILED "the upright rest's sinks of the toe and the foundation did not converge"
static int compute_rest(const wr_model *m, rest_state *rest) {
  double *yr = calloc((size_t)m->neq, sizeof *yr);
  if (!yr) return -1;
  yr[Y_YG] = m->rest_yg;
  yr[Y_XG] = m->rest_xg;
  wr_foundation_energy fr;
  if (m->fnd.compliant) {
    double *fg = malloc((size_t)m->fnd.n * 2 * sizeof *fg);
    int conv = fg && isfinite(wr_foundation_static_all(m, yr, fg, NULL, fg + m->fnd.n));
    if (!conv) {
      int rc = fg ? -2 : -1;
      free(fg);
      free(yr);
      return rc;
    }
    for (int i = 0; i < m->fnd.n; ++i) {
      wr_foundation_set_static(m, i, fg[i], 0.0, 0.0, yr);
    }
    free(fg);
  } else {
    for (int i = 0; i < m->fnd.n; ++i)
      wr_foundation_set_static(m, i, wr_foundation_force(m, i, yr, NULL, NULL), 0.0, 0.0, yr);
  }
  double *zp = calloc((size_t)m->neq, sizeof *zp);
  if (!zp) {
    free(yr);
    return -1;
  }
  wr_foundation_energy_eval(m, yr, zp, &fr);
  *rest = (rest_state){yr[Y_XG], yr[Y_YG], wr_body_gravity(m, yr), fr.spring_n, {0}};
  for (int i = 0; i < m->def.n_sensors && i < WR_MAX_SENSORS; ++i)
    rest->field[i] = wr_foundation_sensor_field(m, i, yr);
  free(zp);
  free(yr);
  return 0;
}

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* IDAGetReturnFlagName returns a malloc'd string: copy it and free it */
static const char *flag_name(int flag, char *buf, size_t n) {
  char *s = IDAGetReturnFlagName(flag);
  snprintf(buf, n, "%s", s ? s : "unknown flag");
  free(s);
  return buf;
}

#define IDA_CHECK(call, what)                                                            \
  do {                                                                                   \
    int flag_ = (call);                                                                  \
    if (flag_ < 0) {                                                                     \
      char fb_[64];                                                                      \
      st = wr_error_set(err, WR_ERR_SOLVER, "", 0.0, "%s failed: %s", what,              \
                        flag_name(flag_, fb_, sizeof fb_));                              \
      goto cleanup;                                                                      \
    }                                                                                    \
  } while (0)

wr_status wr_model_run(wr_model *m, wr_result *r, wr_error *err) {
  wr_error_clear(err);
  if (!m || !r) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(r, 0, sizeof *r);
  setup_columns(m, &r->series);
  setup_log_columns(&r->solver_log);
  const wr_solver_def *sd = &m->def.solver;
  const wr_body_def *b = &m->def.body;
  wr_status st = WR_OK;
  SUNContext ctx = NULL;
  N_Vector yy = NULL, yp = NULL, id = NULL, yq = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  void *mem = NULL;
  double *row = NULL;
  run_ctx rc = {.m = m, .mut = m};
  double t0w = wall_now();
  long neq = m->neq;

  /* tolerances per unknown class */
  wr_rigid_props rp = wr_body_rigid_props(b, m->def.units.g);
  m->atol_angle = sd->atol_angle;
  m->atol_len = fmin(sd->atol_angle * b->half_width, 1e-3 * m->fnd.d_static);
  m->atol_om = sd->atol_angle * rp.p;
  m->atol_vel = m->atol_om * b->half_width;
  /* energy-consistent velocity tolerance of the CG: a vertical (or sway)
   * error of atol_len in the pad's mode carries the kinetic energy of a
   * velocity error atol_len * omega_v (omega_v = sqrt(g/d_st)); the rocking
   * velocity's atol_vel is 1000x tighter than that and made IDA follow the
   * pad's ringing after every impact long after it mattered */
  m->atol_vel_xy = fmax(m->atol_vel, m->atol_len * m->fnd.omega_v);
  /* tangential deformation: the same force tolerance as the normal spring,
   * kt atol_e = k atol_len */
  m->atol_e = m->def.pad.tangential_ratio > 0 ? m->atol_len / m->def.pad.tangential_ratio : m->atol_len;
  m->atol_force = 1e-9 * b->mass * m->def.units.g;

  if (SUNContext_Create(NULL, &ctx) != 0) {
    st = wr_error_set(err, WR_ERR_SOLVER, "", 0.0, "SUNContext_Create failed");
    goto cleanup;
  }
  yy = N_VNew_Serial(neq, ctx);
  yp = N_VNew_Serial(neq, ctx);
  id = N_VNew_Serial(neq, ctx);
  yq = N_VNew_Serial(NQ, ctx);
  row = calloc((size_t)r->series.ncols, sizeof *row);
  if (!yy || !yp || !id || !yq || !row) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "out of memory");
    goto cleanup;
  }
  double *y = N_VGetArrayPointer(yy), *ypd = N_VGetArrayPointer(yp);
  wr_static_solution sol;
  /* upright rest on the springs: reference for displacements and energies
   * (before the release's static state, so that pad.compliance's sinks last
   * solved are the release's: the first row's) */
  rest_state rest;
  int rrc = compute_rest(m, &rest);
  if (rrc != 0) {
    st = rrc == -2 ? wr_error_set(err, WR_ERR_STATIC, "pad.compliance", 0.0, "%s", REST_FAILED)
                   : wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "out of memory");
    goto cleanup;
  }
  wr_model_set_time(m, -1.0); /* the static state under gravity alone: the ground at rest */
  st = wr_static_initial(m, m->def.initial.drift, y, ypd, &sol, err);
  if (st == WR_OK) st = wr_flex_initial(m, sol.jack_is_couple ? 0.0 : sol.jack, y, ypd, err);
  if (st == WR_OK && m->ground) {
    /* released into the ground's motion at t = 0: its acceleration then */
    wr_model_set_time(m, 0.0);
    st = wr_dae_accelerations(m, y, ypd, err);
  }
  if (st != WR_OK) goto cleanup;
  if (y[Y_TH] >= m->theta_over_pos || y[Y_TH] <= -m->theta_over_neg) {
    st = wr_error_set(err, WR_OVERTURNED, "initial.drift", 0.0,
                      "the body is released at theta = %.4f rad, beyond its overturning angle "
                      "(%.4f rad): it overturns at t = 0",
                      y[Y_TH], y[Y_TH] > 0 ? m->theta_over_pos : -m->theta_over_neg);
  }
  double q0[NQ] = {0};
  for (int j = 0; sd->no_energy && j < NQ; ++j) q0[j] = NAN; /* no books kept: NaN from the first row */
  fill_row(m, &rest, 0.0, y, ypd, q0, 0.0, row);
  if (m->observe) m->observe(m, 0.0, y, ypd, m->observe_ctx);
  double E0 = row[C_ETOT];
  /* the balance is relative to the energy released, but not below what one
   * position tolerance of the weight is worth (W atol_len): a release from
   * the upright (drift 0) frees ~1e-42 kip in, and roundoff over it read as a
   * balance error of 4.5e27 */
  double e_floor = fabs(m->def.body.mass * m->gy) * m->atol_len;
  r->stats.energy_released = E0;
  r->stats.energy_ref = fmax(fabs(E0), e_floor);
  if (!(r->stats.energy_ref > 0)) r->stats.energy_ref = 1e-300;
  row[C_BAL] = sd->no_energy ? NAN : 0.0;
  r->stats.peak_stress = row[C_PSTRESS];
  r->stats.peak_stress_t = 0.0;
  r->stats.max_set = row[C_PSET];
  if (wr_table_push(&r->series, row) != WR_OK || push_log_row(NULL, 0.0, &r->solver_log) != WR_OK) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "out of memory");
    goto cleanup;
  }
  if (st != WR_OK) goto cleanup;

  double *idv = N_VGetArrayPointer(id);
  for (long i = 0; i < neq; ++i) idv[i] = 1.0;
  for (int i = 0; i < m->fnd.n && !m->fnd.condensed; ++i) {
    long k = m->fnd.off + (long)m->fnd.per * i;
    idv[k] = 0.0;
    if (m->fnd.tangential) idv[k + 1] = 0.0;
  }
  for (int j = 0; j < m->tdn.n; ++j) idv[m->tdn.off + (long)m->tdn.per * j] = 0.0;
  N_VConst(0.0, yq);

  mem = IDACreate(ctx);
  if (!mem) {
    st = wr_error_set(err, WR_ERR_SOLVER, "", 0.0, "IDACreate failed");
    goto cleanup;
  }
  IDA_CHECK(IDASetErrHandlerFn(mem, err_fn, &rc), "IDASetErrHandlerFn");
  IDA_CHECK(IDAInit(mem, res_fn, 0.0, yy, yp), "IDAInit");
  IDA_CHECK(IDASetUserData(mem, &rc), "IDASetUserData");
  IDA_CHECK(IDAWFtolerances(mem, ewt_fn), "IDAWFtolerances");
  IDA_CHECK(IDASetId(mem, id), "IDASetId");
  IDA_CHECK(IDASetSuppressAlg(mem, sd->suppress_alg ? SUNTRUE : SUNFALSE), "IDASetSuppressAlg");
  A = SUNSparseMatrix(neq, neq, m->nnz, CSC_MAT, ctx);
  if (!A) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "SUNSparseMatrix failed");
    goto cleanup;
  }
  LS = SUNLinSol_KLU(yy, A, ctx);
  if (!LS) {
    st = wr_error_set(err, WR_ERR_SOLVER, "", 0.0, "SUNLinSol_KLU failed");
    goto cleanup;
  }
  IDA_CHECK(SUNLinSol_KLUSetOrdering(LS, sd->klu_ordering), "SUNLinSol_KLUSetOrdering");
  IDA_CHECK(IDASetLinearSolver(mem, LS, A), "IDASetLinearSolver");
  IDA_CHECK(IDASetJacFn(mem, jac_fn), "IDASetJacFn");
  IDA_CHECK(IDASetMaxNumSteps(mem, sd->max_steps), "IDASetMaxNumSteps");
  IDA_CHECK(IDASetMaxNonlinIters(mem, sd->max_nonlin_iters), "IDASetMaxNonlinIters");
  /* the overturning angle as a root (its time exact) and the energy
   * quadratures; a lean run (the fits') has neither and checks the angle at
   * each output: the root check's interpolation at every step was ~10% of a
   * fit run's instructions, and a fit needs only to know that the run
   * overturned (within one output interval) */
  if (!sd->no_energy) {
    IDA_CHECK(IDARootInit(mem, 2, root_fn), "IDARootInit");
    IDA_CHECK(IDAQuadInit(mem, quad_fn, yq), "IDAQuadInit");
    IDA_CHECK(IDASetQuadErrCon(mem, SUNTRUE), "IDASetQuadErrCon");
    IDA_CHECK(IDAQuadSStolerances(mem, sd->rtol, 1e-6 * r->stats.energy_ref), "IDAQuadSStolerances");
  }

  long nout = (long)ceil(sd->duration * sd->output_rate - 1e-9);
  double tret = 0.0, maxbal = 0.0, win_max = 0.0;
  double qv[NQ]; /* the quadratures at each output time; NaN throughout in a lean run */
  memcpy(qv, q0, sizeof qv);
  for (long k = 1; k <= nout; ++k) {
    double tout = fmin(k / sd->output_rate, sd->duration);
    int flag = IDASolve(mem, tout, &tret, yy, yp, IDA_NORMAL);
    if (flag < 0) {
      double tcur = tret;
      IDAGetCurrentTime(mem, &tcur);
      char fb[64];
      st = wr_error_set(err, WR_ERR_SOLVER, "", tcur, "IDA failed at t = %.6g s: %s (%s)", tcur,
                        flag_name(flag, fb, sizeof fb), rc.last_msg);
      break;
    }
    int qflag = 0;
    if (!sd->no_energy) { /* a lean run's qv stays q0's NaN */
      double tq;
      N_Vector qn = N_VMake_Serial(NQ, qv, ctx);
      qflag = qn ? IDAGetQuad(mem, &tq, qn) : -1;
      if (qn) N_VDestroy(qn);
    }
    if (qflag < 0) {
      st = wr_error_set(err, WR_ERR_SOLVER, "", tret, "IDAGetQuad failed at t = %.6g s", tret);
      break;
    }
    wr_model_set_time(m, tret);
    m->fnd.gsel = 1; /* pad.compliance: the outputs' own workspace (the integration is not touched) */
    fill_row(m, &rest, tret, y, ypd, qv, E0, row);
    if (m->observe) m->observe(m, tret, y, ypd, m->observe_ctx); /* (in the outputs' workspace too) */
    m->fnd.gsel = 0;
    /* a balance that is not finite is the worst, not skipped (fmax drops a NaN);
     * relative (below) to the larger of the energy released and the largest
     * input work of a ground motion */
    if (!sd->no_energy) {
      win_max = fmax(win_max, fabs(row[C_WIN]));
      double bal = fabs(row[C_BAL]);
      maxbal = isfinite(bal) ? fmax(maxbal, bal) : INFINITY;
    }
    if (row[C_PSTRESS] > r->stats.peak_stress) {
      r->stats.peak_stress = row[C_PSTRESS];
      r->stats.peak_stress_t = tret;
    }
    r->stats.max_set = row[C_PSET];
    if (wr_table_push(&r->series, row) != WR_OK || push_log_row(mem, tret, &r->solver_log) != WR_OK) {
      st = wr_error_set(err, WR_ERR_NOMEM, "", tret, "out of memory at t = %g s", tret);
      break;
    }
    int over = flag == IDA_ROOT_RETURN ||
               (sd->no_energy && (y[Y_TH] >= m->theta_over_pos || y[Y_TH] <= -m->theta_over_neg));
    if (wr_interrupt_requested() && !over) {
      st = wr_error_set(err, WR_INTERRUPTED, "", tret, "interrupted at t = %.4f s: the rows up to then are kept",
                        tret);
      break;
    }
    if (over) {
      /* impacts before it: sign changes of theta in the rows so far */
      int impacts = 0;
      for (size_t i = 1; i < r->series.nrows; ++i)
        impacts += wr_table_at(&r->series, i, C_TH) * wr_table_at(&r->series, i - 1, C_TH) < 0;
      st = wr_error_set(err, WR_OVERTURNED, "", tret,
                        "the body overturned at t = %.4f s toward %s (theta = %.4f rad, past %s), %s", tret,
                        y[Y_TH] > 0 ? "-x" : "+x", y[Y_TH],
                        m->ground ? "pi/2: under a ground motion it may come back from beyond its tipping angle"
                                  : "the tipping angle",
                        impacts ? "after an impact" : "without an impact");
      r->overturn_impacts = impacts;
      break;
    }
  }
  r->t_end = tret;
  r->stats.energy_ref = fmax(r->stats.energy_ref, win_max);
  r->stats.max_balance_error = sd->no_energy ? NAN : maxbal / r->stats.energy_ref;
  IDAGetNumSteps(mem, &r->stats.steps);
  IDAGetNumResEvals(mem, &r->stats.res_evals);
  IDAGetNumJacEvals(mem, &r->stats.jac_evals);
  IDAGetNumNonlinSolvIters(mem, &r->stats.nonlin_iters);
  IDAGetNumErrTestFails(mem, &r->stats.err_test_fails);
  IDAGetNumNonlinSolvConvFails(mem, &r->stats.conv_fails);

cleanup:
  wr_model_set_time(m, -1.0); /* gravity alone again (static solutions after the run) */
  r->stats.nnz = m->nnz;
  r->stats.neq = neq;
  r->stats.wall_seconds = wall_now() - t0w;
  r->status = st;
  if (mem) IDAFree(&mem);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (yy) N_VDestroy(yy);
  if (yp) N_VDestroy(yp);
  if (id) N_VDestroy(id);
  if (yq) N_VDestroy(yq);
  free(row);
  if (ctx) SUNContext_Free(&ctx);
  return st;
}

/* Quasi-static pushover: the jack-held static state at each drift (the same
 * equilibrium the dynamic runs start from), with the series' definitions of
 * contact length, neutral axis, centre of pressure, base forces and tendon
 * quantities.  No history is carried between drifts (a yielding tendon's
 * plastic elongation is that of monotonic loading to each drift). */
wr_status wr_model_pushover(const wr_model *m, const double *drifts, int n, wr_table *out,
                            wr_error *err) {
  wr_error_clear(err);
  if (!m || !drifts || !out || n < 1) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "bad arguments");
  const wr_units *u = &m->def.units;
  wr_table_init(out);
  wr_table_add_col(out, "drift", "1");
  wr_table_add_col(out, "theta", "rad");
  wr_table_add_col(out, "top_disp", u->length);
  wr_table_add_col(out, "jack_force", u->force);
  wr_table_add_col(out, "base_moment", u->moment);
  wr_table_add_col(out, "Fv", u->force);
  wr_table_add_col(out, "Fh", u->force);
  wr_table_add_col(out, "contact_length", u->length);
  wr_table_add_col(out, "na_edge", u->length);
  wr_table_add_col(out, "cop", u->length);
  wr_table_add_col(out, "rot_centre", u->length);
  wr_table_add_col(out, "tendon_force", u->force);
  wr_table_add_col(out, "tendon_elong", u->length);
  wr_table_add_col(out, "r_pt", "1");
  wr_table_add_col(out, "peak_stress", u->stress);
  wr_table_add_col(out, "pad_set", u->length);
  wr_table_add_col(out, "na_led", u->length);
  wr_table_add_col(out, "theta_led", "rad");
  rest_state rest;
  wr_table series;
  double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
  wr_status st = WR_OK;
  setup_columns(m, &series);
  double *row = calloc((size_t)series.ncols, sizeof *row);
  int rrc = (!y || !yp || !row) ? -1 : compute_rest(m, &rest);
  if (rrc != 0) {
    st = rrc == -2 ? wr_error_set(err, WR_ERR_STATIC, "pad.compliance", NAN, "%s", REST_FAILED)
                   : wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
    goto cleanup;
  }
  double q0[NQ] = {0};
  double hb = m->def.body.half_width, prev_m = NAN, prev_p = NAN;
  for (int k = 0; k < n; ++k) {
    if (!isfinite(drifts[k]) || drifts[k] >= m->theta_over_pos || drifts[k] <= -m->theta_over_neg) {
      st = wr_error_set(err, WR_ERR_INPUT, "drift", NAN,
                        "pushover drift %g is not finite or beyond the overturning angle", drifts[k]);
      goto cleanup;
    }
    wr_static_solution sol;
    st = wr_static_initial(m, drifts[k], y, yp, &sol, err);
    if (st != WR_OK) goto cleanup;
    fill_row(m, &rest, 0.0, y, yp, q0, 0.0, row);
    double T = 0, el = NAN, rpt = NAN;
    int base = C_NFIXED + 2 * m->def.n_sensors + m->flx.n;
    for (int j = 0; j < m->tdn.n; ++j) T += row[base + 3 * j];
    if (m->tdn.n > 0) {
      el = row[base + 1];
      rpt = row[base + 2];
    }
    /* rotation centre of the step from the previous drift: the point of the
     * base line whose vertical position did not change */
    double ym = y[Y_YG] + wr_body_point(m, -hb, 0.0, y[Y_TH]).ry;
    double ypp = y[Y_YG] + wr_body_point(m, hb, 0.0, y[Y_TH]).ry;
    double rc = k > 0 ? line_zero(ym - prev_m, ypp - prev_p, hb) : NAN;
    if (!(fabs(rc) <= 10 * hb)) rc = NAN;
    prev_m = ym;
    prev_p = ypp;
    /* the base's rotation as the bottom LEDs read it: the slope of the least-
     * squares line through their vertical displacements from rest (with the
     * toe's field under pad.compliance; theta itself without LEDs) */
    double thl = row[C_TH];
    {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      int nl = 0;
      for (int i = 0; i < m->def.n_sensors; ++i)
        if (m->def.sensors[i].bottom) {
          double x = m->def.sensors[i].x, dy = row[C_NFIXED + 2 * i + 1];
          sx += x; sy += dy; sxx += x * x; sxy += x * dy; ++nl;
        }
      double den = nl * sxx - sx * sx;
      if (nl >= 2 && den > 0) thl = (nl * sxy - sx * sy) / den;
    }
    double prow[18] = {drifts[k], row[C_TH], row[C_TOP], sol.jack, row[C_MB], row[C_FV], row[C_FH],
                       row[C_CL], row[C_NA], row[C_COP], rc, T, el, rpt, row[C_PSTRESS], row[C_PSET],
                       row[C_NALED], thl};
    if (wr_table_push(out, prow) != WR_OK) {
      st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
      goto cleanup;
    }
  }
cleanup:
  free(y);
  free(yp);
  free(row);
  return st;
}
