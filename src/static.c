/* Static equilibria on the springs: the initial state held at the imposed
 * drift by a jack at the top, and the static tilt under a vertical load. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"

/* Net upward force on the body at height yg (theta, xg fixed): the springs'
 * static forces, the tendons (their law, or exactly F_PT when
 * `tendons_at_prestress`, which defines the rest pose), gravity, minus an
 * extra downward load.  Decreasing in yg. */
static double vertical_residual(const wr_model *m, double th, double xg, double yg, double extra,
                                int tendons_at_prestress) {
  const wr_foundation *f = &m->fnd;
  double sum = 0;
  if (f->compliant) {
    /* the springs coupled through the toe's and the foundation's sinks */
    const double yb[WR_NBODY] = {xg, yg, th, 0.0, 0.0, 0.0};
    sum = wr_foundation_static_all(m, yb, NULL, NULL, NULL);
  } else if (f->cell || f->plastic) {
    const double yb[WR_NBODY] = {xg, yg, th, 0.0, 0.0, 0.0};
    for (int i = 0; i < f->n; ++i) sum += wr_foundation_static_force(m, i, yb, NULL, NULL, NULL);
  } else {
    for (int i = 0; i < f->n; ++i) {
      double pen = -wr_body_point(m, f->s[i], 0.0, th).ry - yg;
      if (pen > 0) sum += f->k[i] * pen;
    }
  }
  for (int j = 0; j < m->tdn.n; ++j) {
    wr_tendon_geom g = wr_tendon_geometry(m, j, xg, yg, th);
    double T = tendons_at_prestress ? m->def.tendons[j].prestress
                                    : wr_tendon_static_force(m, j, g.L - m->tdn.l_rest[j]);
    sum += T * g.uy;
  }
  return sum + m->def.body.mass * m->gy - extra;
}

double wr_static_vertical(const wr_model *m, double theta, double xg, double extra,
                          int tendons_at_prestress) {
  const wr_foundation *f = &m->fnd;
  double qmax = -INFINITY, qmin = INFINITY;
  for (int i = 0; i < f->n; ++i) {
    double q = -wr_body_point(m, f->s[i], 0.0, theta).ry;
    qmax = fmax(qmax, q);
    qmin = fmin(qmin, q);
  }
  /* bracket: above qmax no spring touches (net force < 0); below, expand */
  double hi = qmax, step = (fabs(m->def.body.mass * m->gy) + fabs(extra)) / f->k_total + 1e-12;
  double lo = qmin - step, v;
  int bad = 0; /* a residual that is not a number (the compliance's sinks did not converge) */
  for (int it = 0; it < 200 && (v = vertical_residual(m, theta, xg, lo, extra, tendons_at_prestress)) < 0;
       ++it) {
    step *= 2;
    lo = qmin - step;
  }
  bad |= isnan(v);
  for (int it = 0; it < 200 && !bad && hi - lo > 1e-15 * (fabs(hi) + fabs(lo) + 1e-300); ++it) {
    double mid = 0.5 * (lo + hi);
    v = vertical_residual(m, theta, xg, mid, extra, tendons_at_prestress);
    bad |= isnan(v);
    if (v > 0) lo = mid;
    else hi = mid;
  }
  if (bad) return NAN;
  double yg = 0.5 * (lo + hi);
  if (f->compliant) {
    /* coupled springs: the bisection's 1e-15 stands (no per-spring polish) */
  } else if (m->tdn.n == 0 && (f->cell || f->plastic)) {
    /* cells only: Newton on the C1, piecewise quadratic force (to roundoff);
     * a plastic pad's yielded cells add no stiffness */
    double load = -m->def.body.mass * m->gy + extra;
    for (int pass = 0; pass < 4; ++pass) {
      const double yb[WR_NBODY] = {xg, yg, theta, 0.0, 0.0, 0.0};
      double F = 0, dF = 0, dfi;
      for (int i = 0; i < f->n; ++i) {
        F += wr_foundation_static_force(m, i, yb, NULL, &dfi, NULL);
        dF += dfi;
      }
      if (dF < 0) yg -= (F - load) / dF;
    }
  } else if (m->tdn.n == 0) {
    /* springs only: exact on the active set (piecewise linear) */
    double load = -m->def.body.mass * m->gy + extra;
    for (int pass = 0; pass < 3; ++pass) {
      double sk = 0, skq = 0;
      for (int i = 0; i < f->n; ++i) {
        double q = -wr_body_point(m, f->s[i], 0.0, theta).ry;
        if (q - yg > 0) {
          sk += f->k[i];
          skq += f->k[i] * q;
        }
      }
      if (sk > 0) yg = (skq - load) / sk;
    }
  }
  return yg;
}

typedef struct {
  const wr_model *m;
  const double *fn;
  double A, ryP, fx_tendon;
  double lumped_s;   /* the lumped element's point (centre of pressure), body-frame s */
} shear_ctx;

static double capped(double kt, double e, double lim) {
  double t = kt * e;
  return -(t > lim ? lim : (t < -lim ? -lim : t));
}

static double shear_force(const shear_ctx *c, int i, double e) {
  const wr_foundation *f = &c->m->fnd;
  if (!(c->fn[i] > 0)) return 0.0;
  return capped(f->kt[i], e, f->mu * c->fn[i]);
}

/* the lumped element (condensed formulation): one spring at the base centre,
 * capped by mu times the total normal force */
static double lumped_force(const shear_ctx *c, double e) {
  const wr_foundation *f = &c->m->fnd;
  double sfn = 0;
  for (int i = 0; i < f->n; ++i) sfn += c->fn[i];
  return sfn > 0 ? capped(f->kt_sum, e, f->mu * sfn) : 0.0;
}

/* horizontal imbalance with the jack carrying the moment */
static double shear_balance(const shear_ctx *c, double e, double theta, double *jack) {
  const wr_foundation *f = &c->m->fnd;
  double sft = 0, sryft = 0;
  if (f->lumped) {
    sft = lumped_force(c, e);
    sryft = wr_body_point(c->m, c->lumped_s, 0.0, theta).ry * sft;
  } else {
    for (int i = 0; i < f->n; ++i) {
      double ft = shear_force(c, i, e);
      sft += ft;
      sryft += wr_body_point(c->m, f->s[i], 0.0, theta).ry * ft;
    }
  }
  *jack = (c->A - sryft) / c->ryP;
  return sft + *jack + c->m->def.body.mass * c->m->gx + c->fx_tendon;
}

wr_status wr_static_initial(const wr_model *m, double theta, double *y, double *yp,
                            wr_static_solution *sol, wr_error *err) {
  const wr_foundation *f = &m->fnd;
  const wr_body_def *b = &m->def.body;
  double W = -b->mass * m->gy;
  memset(y, 0, (size_t)m->neq * sizeof *y);
  memset(yp, 0, (size_t)m->neq * sizeof *yp);
  memset(sol, 0, sizeof *sol);
  y[Y_TH] = theta;
  y[Y_XG] = -wr_body_point(m, 0.0, 0.0, theta).rx; /* base centre at x = 0 */
  y[Y_YG] = wr_static_vertical(m, theta, y[Y_XG], 0.0, 0);
  (void)W;
  if (!isfinite(y[Y_YG]))
    return wr_error_set(err, WR_ERR_STATIC, "pad.compliance", theta,
                        "the static state at theta = %g rad could not be solved (the sinks of the toe and "
                        "the foundation did not converge)", theta);
  double tfx, tfy, tmom;
  wr_tendons_static_load(m, y[Y_XG], y[Y_YG], theta, &tfx, &tfy, &tmom);
  for (int j = 0; j < m->tdn.n; ++j) {
    wr_tendon_geom g = wr_tendon_geometry(m, j, y[Y_XG], y[Y_YG], theta);
    long r = m->tdn.off + (long)m->tdn.per * j;
    double dl = g.L - m->tdn.l_rest[j], fy = m->def.tendons[j].yield_force;
    double T = wr_tendon_force_law(m, j, dl, 0.0);
    if (fy > 0 && T > fy) {
      /* pulled quasi-statically past yield by the jack: it flowed to F_y and
       * keeps the plastic elongation p = (trial - F_y)/k */
      y[r + 1] = (T - fy) / m->tdn.k[j];
      T = fy;
    }
    y[r] = T;
  }
  double *fn = malloc((size_t)f->n * 3 * sizeof *fn), *qc = fn ? fn + f->n : NULL, *gc = fn ? fn + 2 * f->n : NULL;
  if (!fn) return wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "out of memory");
  if (f->compliant && !isfinite(wr_foundation_static_all(m, y, fn, qc, gc))) {
    free(fn);
    return wr_error_set(err, WR_ERR_STATIC, "pad.compliance", theta,
                        "the static sinks of the toe and the foundation did not converge at theta = %g rad", theta);
  }
  double A = 0, sfn = 0;
  for (int i = 0; i < f->n; ++i) {
    double q;
    wr_basepoint bp = wr_body_point(m, f->s[i], 0.0, theta);
    double pset = 0.0;
    if (f->compliant) {
      q = qc[i];
    } else {
      fn[i] = wr_foundation_static_force(m, i, y, &q, NULL, &pset); /* velocities are 0 here */
    }
    A += bp.rx * fn[i] + cos(theta) * q;
    sfn += fn[i];
    wr_foundation_set_static(m, i, fn[i], 0.0, 0.0, y);
    wr_foundation_set_plastic(m, i, pset, y);
  }
  A += tmom;
  if (m->att.on) {
    /* the attached mass rests at its static offset on the connection; the
     * moment of its weight about G0 is held by the jack like the rest */
    double am;
    y[m->att.off] = wr_attached_static_offset(m, theta, &am);
    y[m->att.off + 1] = 0.0;
    A += am;
  }
  double sft = 0, mom = A;
  wr_status st = WR_OK;
  if (f->tangential) {
    shear_ctx c = {m, fn, A, wr_body_point(m, 0.0, b->height, theta).ry, tfx,
                   f->lumped ? wr_foundation_lumped_point(m, y) : 0.0};
    double emax = 0, jack;
    for (int i = 0; i < f->n; ++i)
      if (fn[i] > 0) emax = fmax(emax, f->mu * fn[i] / f->kt[i]);
    if (f->lumped) emax = fmax(emax, f->mu * sfn / f->kt_sum);
    double lo = -emax * 1.000001, hi = emax * 1.000001;
    double hlo = shear_balance(&c, lo, theta, &jack), hhi = shear_balance(&c, hi, theta, &jack);
    if (hlo * hhi > 0) {
      st = wr_error_set(err, WR_ERR_STATIC, "initial.drift", 0.0,
                        "the column cannot be held at theta = %g rad: the base shear needed "
                        "exceeds friction mu*N = %g %s (it would slide)",
                        theta, f->mu * sfn, m->def.units.force);
      goto cleanup;
    }
    for (int it = 0; it < 200; ++it) {
      double mid = 0.5 * (lo + hi), h = shear_balance(&c, mid, theta, &jack);
      if ((h > 0) == (hlo > 0)) lo = mid; else hi = mid;
    }
    double e = 0.5 * (lo + hi);
    (void)shear_balance(&c, e, theta, &jack);
    sol->jack = jack;
    mom = 0;
    if (f->lumped) {
      sft = lumped_force(&c, e);
      wr_foundation_set_static(m, 0, 0.0, sft, -sft / f->kt_sum, y);
      mom -= wr_body_point(m, c.lumped_s, 0.0, theta).ry * sft;
    } else {
      for (int i = 0; i < f->n; ++i) {
        double ft = shear_force(&c, i, e);
        wr_foundation_set_static(m, i, fn[i], ft, -ft / f->kt[i], y);
        sft += ft;
        wr_basepoint bp = wr_body_point(m, f->s[i], 0.0, theta);
        mom -= bp.ry * ft;
      }
    }
    mom += A; /* the pad's normal moment and the tendons' (tmom is in A) */
  } else {
    /* frictionless: held by a couple (and, on an inclined pad or with a
     * leaning tendon, a horizontal force at the CG); at release it slides */
    sol->jack = -A;
    sol->jack_is_couple = 1;
  }
  sol->yg = y[Y_YG];
  sol->xg = y[Y_XG];
  /* released at t = 0: the jack is gone, velocities are zero */
  yp[Y_VX] = (b->mass * m->gx + sft + tfx) / b->mass;
  yp[Y_VY] = (b->mass * m->gy + sfn + tfy) / b->mass;
  yp[Y_OM] = mom / b->inertia_cg;
  /* an attached mass couples the accelerations through its inertia */
  if (m->att.on) st = wr_dae_accelerations(m, y, yp, err);
cleanup:
  free(fn);
  return st;
}

wr_status wr_model_static_tilt(const wr_model *m, double theta, double extra_load,
                               wr_static_state *out, wr_error *err) {
  if (!m || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  if (!isfinite(theta) || !isfinite(extra_load))
    return wr_error_set(err, WR_ERR_INPUT, "theta", NAN, "theta and load must be finite");
  const wr_foundation *f = &m->fnd;
  double *y = calloc((size_t)m->neq, sizeof *y);
  if (!y) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  y[Y_TH] = theta;
  y[Y_XG] = -wr_body_point(m, 0.0, 0.0, theta).rx; /* base centre held at x = 0 */
  y[Y_YG] = wr_static_vertical(m, theta, y[Y_XG], extra_load, 0);
  if (!isfinite(y[Y_YG])) {
    free(y);
    return wr_error_set(err, WR_ERR_STATIC, "pad.compliance", theta,
                        "the static tilt at theta = %g rad could not be solved (the sinks of the toe and "
                        "the foundation did not converge)", theta);
  }
  out->tendon_force = 0;
  out->tendon_elongation = NAN;
  for (int j = 0; j < m->tdn.n; ++j) {
    wr_tendon_geom g = wr_tendon_geometry(m, j, y[Y_XG], y[Y_YG], theta);
    double dl = g.L - m->tdn.l_rest[j];
    out->tendon_force += wr_tendon_static_force(m, j, dl);
    if (j == 0) out->tendon_elongation = dl;
  }
  wr_basepoint c0 = wr_body_point(m, 0.0, 0.0, theta);
  double sfn = 0, sfs = 0, mom = 0;
  double *fa = NULL, *qa = NULL, *ga = NULL;
  if (f->compliant) {
    fa = malloc((size_t)f->n * 3 * sizeof *fa);
    if (!fa) {
      free(y);
      return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
    }
    qa = fa + f->n;
    ga = fa + 2 * f->n;
    if (!isfinite(wr_foundation_static_all(m, y, fa, qa, ga))) {
      free(fa);
      free(y);
      return wr_error_set(err, WR_ERR_STATIC, "pad.compliance", theta,
                          "the static sinks of the toe and the foundation did not converge at theta = %g rad", theta);
    }
  }
  for (int i = 0; i < f->n; ++i) {
    double q;
    wr_basepoint bp = wr_body_point(m, f->s[i], 0.0, theta);
    double fn;
    if (fa) {
      fn = fa[i];
      q = qa[i];
    } else {
      fn = wr_foundation_static_force(m, i, y, &q, NULL, NULL);
    }
    sfn += fn;
    sfs += fn * f->s[i] + q;
    mom += (bp.rx - c0.rx) * fn + cos(theta) * q;
  }
  /* contact length from the base line (rigid base: penetration is linear in s) */
  double b = m->def.body.half_width, s0, len;
  double pm = -(y[Y_YG] + wr_body_point(m, -b, 0.0, theta).ry);
  double pp = -(y[Y_YG] + wr_body_point(m, b, 0.0, theta).ry);
  if (f->compliant) len = wr_foundation_contact_length(m, y);
  else if (pm > 0 && pp > 0) len = 2 * b;
  else if (pm <= 0 && pp <= 0) len = 0;
  else {
    s0 = -b + 2 * b * pm / (pm - pp);
    len = pm > 0 ? s0 + b : b - s0;
  }
  free(fa);
  out->theta = theta;
  out->yg = y[Y_YG];
  out->contact_length = len;
  out->cop = sfn > 0 ? sfs / sfn : NAN;
  out->moment = mom;
  out->vertical_force = sfn;
  free(y);
  return WR_OK;
}
