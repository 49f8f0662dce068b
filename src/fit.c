/* Fitting the model to a record (nlopt), error metrics and synthetic
 * records.  The objective and metrics are defined in include/winkrock/fit.h;
 * docs/measured.md has the bounds and the reasoning. */
#include "winkrock/fit.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "winkrock/series.h"

static const wr_param_desc PARAMS[WR_PAR_COUNT] = {
    [WR_PAR_PAD_MODULUS] = {"pad.modulus", 'S', 1, "pad Young's modulus"},
    [WR_PAR_PAD_DAMPING] = {"pad.damping_ratio", '1', 1, "pad damping ratio"},
    [WR_PAR_PAD_FRICTION] = {"pad.friction", '1', 0, "friction coefficient"},
    [WR_PAR_PAD_INCLINATION] = {"pad.inclination", 'A', 0, "base inclination beta"},
    [WR_PAR_PAD_LEFT] = {"pad.left_factor", '1', 1, "pad stiffness factor, left half"},
    [WR_PAR_PAD_RIGHT] = {"pad.right_factor", '1', 1, "pad stiffness factor, right half"},
    [WR_PAR_CG_X] = {"body.cg_x", 'L', 0, "centre-of-mass offset"},
    [WR_PAR_RAYLEIGH] = {"body.rayleigh_alpha", 'R', 0, "continuous (mass-proportional) damping"},
    [WR_PAR_TENDON_EA] = {"tendons.ea", 'F', 1, "tendon axial rigidity EA"},
    [WR_PAR_TENDON_PRESTRESS] = {"tendons.prestress", 'F', 0, "tendon prestress F_PT"},
    [WR_PAR_EI_FACTOR] = {"flexible.ei_factor", '1', 1, "column EI factor (flexible mode)"},
    [WR_PAR_MODE_DAMPING] = {"flexible.damping", '1', 1, "modal damping ratio"},
    [WR_PAR_ATTACHED_FREQ] = {"attached.frequency", 'H', 1, "attached mass: frequency on its connection"},
    [WR_PAR_ATTACHED_DAMPING] = {"attached.damping", '1', 1, "attached mass: damping ratio of its connection"},
    [WR_PAR_FALLING] = {"body.falling_damping", 'D', 0, "rotational damping while falling (Eq 3-24 form)"},
    [WR_PAR_OFFSET] = {"sensor.offset", 'A', 0, "sensor offset"},
    [WR_PAR_DRIFT] = {"sensor.drift", 'V', 0, "sensor drift"},
    [WR_PAR_T0] = {"release.t0", 'T', 0, "release time"},
};

const wr_param_desc *wr_param_describe(wr_param_id id) {
  return (int)id >= 0 && id < WR_PAR_COUNT ? &PARAMS[id] : NULL;
}

int wr_param_lookup(const char *name) {
  for (int i = 0; name && i < WR_PAR_COUNT; ++i)
    if (!strcmp(PARAMS[i].name, name)) return i;
  return -1;
}

const char *wr_param_unit(wr_param_id id, const wr_units *u) {
  switch (PARAMS[id].kind) {
  case 'S': return u->stress;
  case 'A': return "rad";
  case 'L': return u->length;
  case 'R': return "1/s";
  case 'F': return u->force;
  case 'V': return "rad/s";
  case 'T': return "s";
  case 'H': return "Hz";
  case 'D': return u->system == WR_UNITS_KIP_IN_S ? "kip*in*s" : "N*m*s";
  default: return "1";
  }
}

/* Column modulus used when a flexible mode is added to a case that has none:
 * the thesis's concrete, Appendix A.5 (3825 ksi). */
static double default_column_modulus(const wr_model_def *d) {
  return d->units.system == WR_UNITS_KIP_IN_S ? 3825.0 : 3825.0 * 6894757.29;
}

unsigned wr_param_profile_bit(wr_param_id id) {
  switch (id) {
  case WR_PAR_T0: return WR_PROFILE_T0;
  case WR_PAR_OFFSET: return WR_PROFILE_OFFSET;
  case WR_PAR_DRIFT: return WR_PROFILE_DRIFT;
  default: return 0;
  }
}

double wr_param_get(const wr_model_def *d, const wr_fit_extra *x, wr_param_id id) {
  switch (id) {
  case WR_PAR_PAD_MODULUS: return d->pad.modulus;
  case WR_PAR_PAD_DAMPING: return d->pad.damping_ratio;
  case WR_PAR_PAD_FRICTION: return d->pad.friction;
  case WR_PAR_PAD_INCLINATION: return d->pad.inclination;
  case WR_PAR_PAD_LEFT: return d->pad.left_factor;
  case WR_PAR_PAD_RIGHT: return d->pad.right_factor;
  case WR_PAR_CG_X: return d->body.cg_x;
  case WR_PAR_RAYLEIGH: return d->body.rayleigh_alpha;
  case WR_PAR_TENDON_EA: return d->n_tendons ? d->tendons[0].ea : NAN;
  case WR_PAR_TENDON_PRESTRESS: return d->n_tendons ? d->tendons[0].prestress : NAN;
  case WR_PAR_EI_FACTOR: return d->flex.modes > 0 ? d->flex.ei_factor : NAN;
  case WR_PAR_MODE_DAMPING: return d->flex.modes > 0 ? d->flex.damping[0] : NAN;
  case WR_PAR_ATTACHED_FREQ: return d->attached.enabled ? d->attached.frequency : NAN;
  case WR_PAR_ATTACHED_DAMPING: return d->attached.enabled ? d->attached.damping : NAN;
  case WR_PAR_FALLING: return d->body.falling_damping;
  case WR_PAR_OFFSET: return x ? x->offset : 0;
  case WR_PAR_DRIFT: return x ? x->drift : 0;
  case WR_PAR_T0: return x ? x->t0 : 0;
  default: return NAN;
  }
}

wr_status wr_param_set(wr_model_def *d, wr_fit_extra *x, wr_param_id id, double v, wr_error *err) {
  if (!isfinite(v)) return wr_error_set(err, WR_ERR_INPUT, PARAMS[id].name, NAN, "%s: not finite", PARAMS[id].name);
  switch (id) {
  case WR_PAR_PAD_MODULUS: d->pad.modulus = v; break;
  case WR_PAR_PAD_DAMPING: d->pad.damping_ratio = v; d->pad.hc_alpha = 0; break;
  case WR_PAR_PAD_FRICTION: d->pad.friction = v; break;
  case WR_PAR_PAD_INCLINATION: d->pad.inclination = v; break;
  case WR_PAR_PAD_LEFT: d->pad.left_factor = v; break;
  case WR_PAR_PAD_RIGHT: d->pad.right_factor = v; break;
  case WR_PAR_CG_X: d->body.cg_x = v; break;
  case WR_PAR_RAYLEIGH: d->body.rayleigh_alpha = v; break;
  case WR_PAR_TENDON_EA:
  case WR_PAR_TENDON_PRESTRESS: {
    if (d->n_tendons == 0)
      return wr_error_set(err, WR_ERR_INPUT, PARAMS[id].name, NAN, "%s: the case has no tendons", PARAMS[id].name);
    double ref = id == WR_PAR_TENDON_EA ? d->tendons[0].ea : d->tendons[0].prestress;
    for (int j = 0; j < d->n_tendons; ++j) {
      double *f = id == WR_PAR_TENDON_EA ? &d->tendons[j].ea : &d->tendons[j].prestress;
      *f = j == 0 || ref == 0 ? v : *f * v / ref;
    }
    break;
  }
  case WR_PAR_EI_FACTOR:
  case WR_PAR_MODE_DAMPING:
    if (!d->has_geometry)
      return wr_error_set(err, WR_ERR_INPUT, PARAMS[id].name, NAN,
                          "%s: a flexible column needs the body given by geometry (body.column)", PARAMS[id].name);
    if (d->flex.modes <= 0) {
      /* the first mode alone (a fit's --free adds this form; diagnose's
       * flexible entry also screens three stiffness-proportionally damped
       * modes: src/effects/flex_mode.c) */
      d->flex.modes = 1;
      if (!(d->flex.modulus > 0)) d->flex.modulus = default_column_modulus(d);
      if (d->flex.elements <= 0) d->flex.elements = 20;
      if (!(d->flex.ei_factor > 0)) d->flex.ei_factor = 1;
      if (!(d->flex.damping[0] > 0)) d->flex.damping[0] = 0.02;
    }
    if (id == WR_PAR_EI_FACTOR) d->flex.ei_factor = v;
    else for (int k = 0; k < WR_MAX_MODES; ++k) d->flex.damping[k] = v;
    break;
  case WR_PAR_ATTACHED_FREQ:
  case WR_PAR_ATTACHED_DAMPING:
    if (!d->attached.enabled) {
      if (d->flex.modes > 0)
        return wr_error_set(err, WR_ERR_INPUT, PARAMS[id].name, NAN,
                            "%s: an attached mass cannot be combined with flexible modes", PARAMS[id].name);
      wr_attached_def a = wr_default_attached_def();
      a.enabled = 1;
      a.frequency = 10;
      int heaviest = 0;
      for (int b = 0; d->has_geometry && b < d->geometry.n_blocks; ++b)
        if (!heaviest || d->geometry.blocks[b].mass > d->geometry.blocks[heaviest - 1].mass) heaviest = b + 1;
      if (heaviest) {
        a.block = heaviest;
      } else { /* a lumped first mode: half the mass at the CG */
        a.block = 0;
        a.mass = 0.5 * d->body.mass;
        a.x = d->body.cg_x;
        a.y = d->body.cg_y;
      }
      d->attached = a;
    }
    if (id == WR_PAR_ATTACHED_FREQ) d->attached.frequency = v;
    else d->attached.damping = v;
    break;
  case WR_PAR_FALLING: d->body.falling_damping = v; break;
  case WR_PAR_OFFSET: if (x) x->offset = v; break;
  case WR_PAR_DRIFT: if (x) x->drift = v; break;
  case WR_PAR_T0: if (x) x->t0 = v; break;
  default: return wr_error_set(err, WR_ERR_INPUT, "", NAN, "unknown parameter %d", (int)id);
  }
  return WR_OK;
}

void wr_param_bounds(const wr_model_def *d, const wr_record *rec, wr_param_id id, double *lo, double *hi) {
  double v = wr_param_get(d, NULL, id), th0 = rec ? fabs(rec->theta0) : 0.03;
  double T = rec && rec->n ? rec->t[rec->n - 1] : 5.0, dt = rec && rec->dt > 0 ? rec->dt : 1e-2;
  double b = d->body.half_width;
  switch (id) {
  case WR_PAR_PAD_MODULUS: *lo = v / 100, *hi = v * 10; break; /* a soft base: declared / 100 */
  case WR_PAR_PAD_DAMPING: *lo = 0.002, *hi = 5.0; break; /* up to several times critical */
  case WR_PAR_PAD_FRICTION: *lo = 0.05, *hi = 1.2; break;
  case WR_PAR_PAD_INCLINATION: *lo = -0.03, *hi = 0.03; break;
  case WR_PAR_PAD_LEFT:
  case WR_PAR_PAD_RIGHT: *lo = 0.2, *hi = 3.0; break;
  case WR_PAR_CG_X: *lo = -0.3 * b, *hi = 0.3 * b; break;
  case WR_PAR_RAYLEIGH: *lo = 0, *hi = 10; break;
  case WR_PAR_TENDON_EA: *lo = 0.3 * v, *hi = 2 * v; break;
  case WR_PAR_TENDON_PRESTRESS: *lo = 0, *hi = 3 * v + d->body.mass * d->units.g; break;
  case WR_PAR_EI_FACTOR: *lo = 1e-3, *hi = 100; break; /* 100: the mode is gone (rigid limit) */
  case WR_PAR_MODE_DAMPING: *lo = 0.002, *hi = 0.3; break;
  case WR_PAR_ATTACHED_FREQ: *lo = 1, *hi = 200; break;
  case WR_PAR_ATTACHED_DAMPING: *lo = 0.002, *hi = 0.3; break;
  case WR_PAR_FALLING: { /* up to an amplitude decay of exp(-5 t): c / (4 I_o) = 5 /s */
    double io = d->body.inertia_cg + d->body.mass * (b * b + d->body.cg_y * d->body.cg_y);
    *lo = 0, *hi = 20 * io;
    break;
  }
  case WR_PAR_OFFSET: *lo = -0.1 * th0, *hi = 0.1 * th0; break;
  case WR_PAR_DRIFT: *lo = -0.05 * th0 / T, *hi = 0.05 * th0 / T; break;
  case WR_PAR_T0: *lo = -3 * dt, *hi = 3 * dt; break;
  default: *lo = *hi = NAN;
  }
}

/* ---- evaluation -------------------------------------------------------------- */
/* linear interpolation in a uniformly sampled model column (its first row
 * before the series starts: the model is at rest at the drift until t0) */
static double interp(const wr_table *s, int col, double t0, double h, double t) {
  if (t <= t0) return wr_table_at(s, 0, col);
  double u = (t - t0) / h;
  size_t i = (size_t)u;
  if (i + 1 >= s->nrows) return wr_table_at(s, s->nrows - 1, col);
  double a = u - (double)i;
  return (1 - a) * wr_table_at(s, i, col) + a * wr_table_at(s, i + 1, col);
}

/* the model's theta at time tm: its rotation, or for a record read from the
 * top displacement, that displacement read the same way (rigid corner) */
static double model_theta(const wr_table *s, int cth, int ctop, double ts0, double h, double ys, double b,
                          double tm) {
  return ctop >= 0 ? wr_theta_from_top(interp(s, ctop, ts0, h, tm), ys, b) : interp(s, cth, ts0, h, tm);
}

/* ---- profiled nuisances ----------------------------------------------------------- */
typedef struct prof_ctx {
  const wr_record *rec;
  const wr_table *s;
  int cth, ctop;
  double ys, b, ts0, h;
  wr_fit_extra x;
  double *raw;
  double best, best_t0, best_a, best_b;
} prof_ctx;

/* RSS of theta after the least-squares offset / drift, model shifted by t0 */
static double profile_rss(prof_ctx *p, double t0) {
  const wr_record *rec = p->rec;
  size_t n = rec->n;
  for (size_t i = 0; i < n; ++i) {
    double tm = rec->t[i] - t0;
    p->raw[i] = model_theta(p->s, p->cth, p->ctop, p->ts0, p->h, p->ys, p->b, tm);
  }
  /* r = data - model = a + b t + e */
  double sr = 0, st = 0, stt = 0, srt = 0, dn = (double)n;
  const unsigned char *mk = rec->mask;
  dn = 0;
  for (size_t i = 0; i < n; ++i) {
    if (mk && !mk[i]) continue;
    double rr = rec->theta[i] - p->raw[i], t = rec->t[i];
    sr += rr, st += t, stt += t * t, srt += rr * t, dn += 1;
  }
  double a = p->x.offset, b = p->x.drift;
  unsigned po = p->x.profile & WR_PROFILE_OFFSET, pd = p->x.profile & WR_PROFILE_DRIFT;
  if (po && pd) {
    double den = dn * stt - st * st;
    b = den > 0 ? (dn * srt - st * sr) / den : 0;
    a = (sr - b * st) / dn;
  } else if (po) {
    a = (sr - b * st) / dn;
  } else if (pd) {
    b = stt > 0 ? (srt - a * st) / stt : 0;
  }
  double rss = 0;
  for (size_t i = 0; i < n; ++i) {
    if (mk && !mk[i]) continue;
    double e = rec->theta[i] - p->raw[i] - a - b * rec->t[i];
    rss += e * e;
  }
  if (rss < p->best) p->best = rss, p->best_t0 = t0, p->best_a = a, p->best_b = b;
  return rss;
}

static void metrics_nan(wr_fit_metrics *m) {
  memset(m, 0, sizeof *m);
  m->objective = 10.0;
  m->nrms_theta = m->peak_env = m->qp_rms = m->qp_max = NAN;
  m->rms_led = m->rms_tendon = m->nrms_led = m->nrms_tendon = m->rss_theta = NAN;
  m->objective_noise = NAN;
  m->friction_demand = NAN;
}

/* The friction demand: the largest ratio of the base's horizontal to its
 * vertical impulse over a sliding window of `w` rows after the release (row
 * 0 holds the jack's reaction), over the windows whose mean Fv is above
 * half its value at the release.  The window is 20 periods of the pad's
 * vertical mode (wr_model_impact_windows): the force ratio's peaks inside an
 * impact pulse are far shorter and slide the base by next to nothing
 * (System 1 on a 5% Hunt-Crossley pad: a peak ratio of 0.19, a windowed one
 * of 0.152, and the base slides only below ~0.147). */
static double friction_demand(const wr_table *s, int w) {
  int ch = wr_table_col(s, "Fh"), cv = wr_table_col(s, "Fv");
  if (ch < 0 || cv < 0 || s->nrows < 2) return NAN;
  if (w < 1) w = 1;
  double fv0 = wr_table_at(s, 0, cv), dmax = NAN, sh = 0, sv = 0;
  for (size_t i = 1; i < s->nrows; ++i) {
    sh += wr_table_at(s, i, ch), sv += wr_table_at(s, i, cv);
    if (i > (size_t)w) sh -= wr_table_at(s, i - (size_t)w, ch), sv -= wr_table_at(s, i - (size_t)w, cv);
    if (i < (size_t)w || !(sv > 0.5 * fv0 * w) || !isfinite(sh)) continue;
    double q = fabs(sh) / sv;
    if (!(q <= dmax)) dmax = q;
  }
  return dmax;
}

static wr_status evaluate_once(const wr_model_def *def_in, const wr_fit_extra *x_in, const wr_record *rec,
                               int use_channels, wr_fit_metrics *m, wr_table *res, wr_error *err);

wr_status wr_fit_evaluate(const wr_model_def *def_in, const wr_fit_extra *x_in, const wr_record *rec,
                          int use_channels, wr_fit_metrics *m, wr_table *res, wr_error *err) {
  wr_status st = evaluate_once(def_in, x_in, rec, use_channels, m, res, err);
  int runs = 1;
  /* the fit's own runs (no residual table asked: the tables are of fitted
   * definitions, whose nuisances are no longer profiled) */
  if (!res && x_in && x_in->release_fixed_point && (x_in->profile & WR_PROFILE_OFFSET) && st == WR_OK &&
      rec->theta0 != 0 && isfinite(rec->theta0)) {
    /* the release at the offset this run profiled, until the two agree: the
     * profiled offset as a function of the release's, o(r), has its fixed
     * point found by the secant through the last two runs (o is close to
     * linear in r: the first secant step lands within the tolerance), at
     * most 3 more runs; a failed rerun leaves the last good run standing */
    wr_fit_extra x = *x_in;
    double used_release = isfinite(x.release_offset) ? x.release_offset : x.offset;
    double tol = isfinite(rec->noise) && rec->noise > 0 ? 0.1 * rec->noise : 1e-7;
    double r_prev = NAN, o_prev = NAN;
    for (int it = 0; it < 3 && fabs(m->used.offset - used_release) > tol; ++it) {
      wr_fit_metrics good = *m;
      double o = m->used.offset, r_next = o;
      if (isfinite(r_prev) && used_release != r_prev) {
        double slope = (o - o_prev) / (used_release - r_prev);
        if (isfinite(slope) && fabs(1 - slope) > 0.1) r_next = used_release + (o - used_release) / (1 - slope);
      }
      r_prev = used_release, o_prev = o;
      x.release_offset = r_next;
      ++runs;
      if (evaluate_once(def_in, &x, rec, use_channels, m, NULL, err) != WR_OK) {
        *m = good;
        break;
      }
      used_release = r_next;
    }
    m->used.release_offset = used_release;
  }
  m->runs = runs;
  return st;
}

static wr_status evaluate_once(const wr_model_def *def_in, const wr_fit_extra *x_in, const wr_record *rec,
                               int use_channels, wr_fit_metrics *m, wr_table *res, wr_error *err) {
  wr_fit_extra x = x_in ? *x_in : (wr_fit_extra){0};
  metrics_nan(m);
  if (res) wr_table_init(res);
  if (!def_in || !rec || rec->n < 8) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "nothing to evaluate");
  wr_model_def d = *def_in;
  double tend = rec->t[rec->n - 1] - x.t0;
  d.solver.duration = tend > 0.05 ? tend + 2 * rec->dt : 0.05;
  if (d.solver.output_rate < 1000) d.solver.output_rate = 1000;
  /* no energy quadratures: a fit reads theta, forces and sensors (the
   * quadratures and their error test were ~15% of a run's instructions) */
  d.solver.no_energy = 1;
  /* released from the measured drift (the sensor offset taken off), not the
   * nominal one of the case */
  double ys = d.body.height;
  for (int q = 0; q < d.n_sensors; ++q)
    if (strcmp(d.sensors[q].name, "top") == 0) ys = d.sensors[q].y;
  if (rec->theta0 != 0 && isfinite(rec->theta0)) {
    if (!isfinite(x.release_offset)) x.release_offset = x.offset;
    d.initial.drift = rec->theta0 - x.release_offset;
    if (rec->from_top) {
      /* the held column's bending and pad compression show in the top
       * reading: a one-step run gives them for this definition, and the
       * release is moved so that the model's top-derived theta starts where
       * the record's does */
      wr_model_def d1 = d;
      d1.solver.duration = 2.0 / d.solver.output_rate;
      wr_model *m1 = NULL;
      wr_result r1;
      memset(&r1, 0, sizeof r1);
      wr_error e1;
      wr_status s1 = wr_model_create(&d1, &m1, &e1);
      if (s1 == WR_OK) s1 = wr_model_run(m1, &r1, &e1);
      int c1 = wr_table_col(&r1.series, "top_disp"), c2 = wr_table_col(&r1.series, "theta");
      if (s1 == WR_OK && r1.series.nrows > 0 && c1 >= 0 && c2 >= 0)
        x.top_bias = wr_theta_from_top(wr_table_at(&r1.series, 0, c1), ys, d.body.half_width) - wr_table_at(&r1.series, 0, c2);
      wr_model_destroy(m1);
      wr_result_free(&r1);
      /* its failure is the evaluation's (it was skipped silently: a
       * refused start-up run moved test_diagnose's flexible-mode fit to EI
       * 0.347 for 0.186) */
      if (s1 != WR_OK)
        return wr_error_set(err, s1 < 0 ? s1 : WR_ERR_SOLVER, e1.field, e1.time,
                            "the start-up run for the top-displacement reading failed: %s", e1.message);
      d.initial.drift -= x.top_bias;
    }
  }
  wr_model *mod = NULL;
  wr_result r;
  memset(&r, 0, sizeof r);
  wr_status st = wr_model_create(&d, &mod, err);
  if (st == WR_OK) st = wr_model_run(mod, &r, err);
  m->run_status = st;
  wr_model_destroy(mod);
  const wr_table *s = &r.series;
  int cth = wr_table_col(s, "theta");
  /* a record whose rotation came from the top displacement is compared with
   * the model's top displacement read the same way (it then carries the
   * column's bending and the pad's compression as the measurement did) */
  int ctop = rec->from_top ? wr_table_col(s, "top_disp") : -1;
  if (st != WR_OK || s->nrows < 2 || cth < 0) {
    wr_result_free(&r);
    return st == WR_OK ? wr_error_set(err, WR_ERR_SOLVER, "", NAN, "model run gave no series") : st;
  }
  {
    double guard, window;
    wr_model_impact_windows(&d, &guard, &window);
    m->friction_demand = friction_demand(s, (int)lround(window * d.solver.output_rate));
  }
  double h = wr_table_at(s, 1, 0) - wr_table_at(s, 0, 0), ts0 = wr_table_at(s, 0, 0);
  int cled[WR_RECORD_MAX_LEDS], nled = 0, ctd = rec->tendon ? wr_table_col(s, "tendon1_force") : -1;
  for (int l = 0; l < rec->n_leds; ++l) {
    char nm[40];
    snprintf(nm, sizeof nm, "%s_dy", rec->led_name[l]);
    cled[l] = wr_table_col(s, nm);
    if (cled[l] >= 0) ++nled;
  }
  if (res) {
    wr_table_add_col(res, "t", "s");
    wr_table_add_col(res, "theta_data", "rad");
    wr_table_add_col(res, "theta_model", "rad");
    wr_table_add_col(res, "residual", "rad");
    if (ctd >= 0) {
      wr_table_add_col(res, "tendon_data", d.units.force);
      wr_table_add_col(res, "tendon_model", d.units.force);
    }
  }
  size_t n = rec->n;
  /* profiled nuisances: the model's theta at the record's times for a trial
   * t0 (golden section over [t0_lo, t0_hi]), then the offset / drift by
   * linear least squares on the residual */
  if (x.profile) {
    prof_ctx pc = {.rec = rec, .s = s, .cth = cth, .ctop = ctop, .ys = ys, .b = d.body.half_width, .ts0 = ts0,
                   .h = h, .x = x};
    pc.raw = malloc(n * sizeof *pc.raw);
    if (!pc.raw) {
      wr_result_free(&r);
      return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
    }
    pc.best = INFINITY;
    profile_rss(&pc, x.t0);
    double lo = x.t0_lo, hi = x.t0_hi;
    if ((x.profile & WR_PROFILE_T0) && hi > lo) {
      const double gr = 0.5 * (sqrt(5.0) - 1);
      double a0 = lo, b0 = hi, c = b0 - gr * (b0 - a0), e = a0 + gr * (b0 - a0);
      double fc = profile_rss(&pc, c), fe = profile_rss(&pc, e);
      for (int it = 0; it < 40 && b0 - a0 > 1e-7; ++it) {
        if (fc < fe) b0 = e, e = c, fe = fc, c = b0 - gr * (b0 - a0), fc = profile_rss(&pc, c);
        else a0 = c, c = e, fc = fe, e = a0 + gr * (b0 - a0), fe = profile_rss(&pc, e);
      }
    }
    free(pc.raw);
    x.t0 = pc.best_t0, x.offset = pc.best_a, x.drift = pc.best_b;
  }
  m->used = x;
  double *thm = malloc(n * sizeof *thm);
  if (!thm) {
    wr_result_free(&r);
    return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  }
  double amax = 0, rss = 0, led_ss = 0, led_min = INFINITY, led_max = -INFINITY, td_ss = 0;
  double td_min = INFINITY, td_max = -INFINITY;
  size_t nl = 0, nsc = 0;
  const unsigned char *mk = rec->mask; /* a fold: only its samples are scored */
  for (size_t i = 0; i < n; ++i) {
    double t = rec->t[i], tm = t - x.t0;
    thm[i] = model_theta(s, cth, ctop, ts0, h, ys, d.body.half_width, tm) + x.offset + x.drift * t;
    double e = rec->theta[i] - thm[i]; /* residual: data - model */
    amax = fmax(amax, fabs(rec->theta[i])); /* the scale of J: the whole record's, on every fold */
    /* and so the extra channels' ranges: over one fold's samples, the
     * second half's small swings made the LEDs' sensor noise alone a J of
     * 0.014 there (the bed's right-soft record; 0.004 on the first half), and
     * that noise decided the held-out test */
    for (int l = 0; l < rec->n_leds; ++l)
      if (cled[l] >= 0) led_min = fmin(led_min, rec->led_dy[l][i]), led_max = fmax(led_max, rec->led_dy[l][i]);
    if (ctd >= 0) td_min = fmin(td_min, rec->tendon[i]), td_max = fmax(td_max, rec->tendon[i]);
    if (res) {
      double row[6] = {t, rec->theta[i], thm[i], e, ctd >= 0 ? rec->tendon[i] : 0, NAN};
      if (ctd >= 0) row[5] = interp(s, ctd, ts0, h, tm);
      if (wr_table_push(res, row) != WR_OK) break;
    }
    if (mk && !mk[i]) continue;
    rss += e * e, ++nsc;
    for (int l = 0; l < rec->n_leds; ++l) {
      if (cled[l] < 0) continue;
      double v = interp(s, cled[l], ts0, h, tm);
      double dl = v - rec->led_dy[l][i];
      led_ss += dl * dl, ++nl;
    }
    if (ctd >= 0) {
      double tdm = interp(s, ctd, ts0, h, tm);
      td_ss += (tdm - rec->tendon[i]) * (tdm - rec->tendon[i]);
    }
  }
  if (nsc == 0) nsc = 1;
  m->n = nsc;
  m->rss_theta = rss;
  m->nrms_theta = sqrt(rss / (double)nsc) / (amax > 0 ? amax : 1);
  double j2 = m->nrms_theta * m->nrms_theta;
  int nch = 0;
  if (nled > 0 && nl > 0) {
    m->rms_led = sqrt(led_ss / (double)nl);
    m->nrms_led = m->rms_led / (led_max > led_min ? led_max - led_min : 1);
    ++nch;
  }
  if (ctd >= 0) {
    m->rms_tendon = sqrt(td_ss / (double)nsc);
    m->nrms_tendon = m->rms_tendon / (td_max > td_min ? td_max - td_min : 1);
    ++nch;
  }
  /* a channel without a noise level (none measured, or 0: a quantised or
   * noiseless channel) adds nothing to the noise's J: the floor errs low,
   * which makes the tests that use it stricter, not looser */
  double n2 = rec->noise > 0 ? rec->noise * rec->noise / (amax > 0 ? amax * amax : 1) : 0.0;
  if (use_channels && nch) {
    double c2 = 0, cn2 = 0;
    if (isfinite(m->nrms_led)) {
      c2 += m->nrms_led * m->nrms_led;
      double rl = led_max > led_min ? led_max - led_min : 1;
      cn2 += rec->led_noise > 0 ? rec->led_noise * rec->led_noise / (rl * rl) : 0.0;
    }
    if (isfinite(m->nrms_tendon)) {
      c2 += m->nrms_tendon * m->nrms_tendon;
      double rt = td_max > td_min ? td_max - td_min : 1;
      cn2 += rec->tendon_noise > 0 ? rec->tendon_noise * rec->tendon_noise / (rt * rt) : 0.0;
    }
    j2 += c2 / nch;
    n2 += cn2 / nch;
  }
  m->objective = sqrt(j2);
  m->objective_noise = sqrt(n2);
  /* peaks and quarter periods: the one extraction of series.h on both */
  wr_series_summary sd, sm;
  wr_error e2;
  double floor = fmax(0.01 * fabs(rec->theta0), 4 * rec->noise);
  if (wr_series_impacts(rec->t, rec->theta, rec->theta_dot, n, 0, floor, &sd, &e2) == WR_OK &&
      wr_series_impacts(rec->t, thm, NULL, n, 0, floor, &sm, &e2) == WR_OK) {
    size_t np = sd.n_peaks < sm.n_peaks ? sd.n_peaks : sm.n_peaks;
    double pe = 0, th0 = fabs(rec->theta0) > 0 ? fabs(rec->theta0) : amax;
    for (size_t k = 0; k < np; ++k) {
      double dlt = (fabs(sm.theta_peaks[k]) - fabs(sd.theta_peaks[k])) / th0;
      pe += dlt * dlt;
    }
    m->peak_env = np ? sqrt(pe / (double)np) : NAN;
    size_t nq = sd.n_half < sm.n_half ? sd.n_half : sm.n_half;
    if (nq > WR_FIT_MAX_HALF) nq = WR_FIT_MAX_HALF;
    double q2 = 0, qmax = 0;
    for (size_t k = 0; k < nq; ++k) {
      double q = (sm.half[k].quarter_period - sd.half[k].quarter_period) / sd.half[k].quarter_period;
      m->qp_err[k] = q;
      q2 += q * q;
      if (fabs(q) > fabs(qmax)) qmax = q;
    }
    m->n_qp = (int)nq;
    m->qp_rms = nq ? sqrt(q2 / (double)nq) : NAN;
    m->qp_max = nq ? qmax : NAN;
  }
  wr_series_summary_free(&sd);
  wr_series_summary_free(&sm);
  free(thm);
  wr_result_free(&r);
  return WR_OK;
}

/* ---- the fit ------------------------------------------------------------------- */
typedef struct fit_ctx {
  const wr_model_def *base;
  wr_fit_extra extra0;
  const wr_record *rec;
  const wr_fit_spec *spec;
  const double *lo, *hi;
  int runs, failed;
  double best_j;
  double best_u[WR_FIT_MAX_PARAMS];
  wr_fit_extra best_in; /* what the best evaluation was given (its release drift) */
  wr_fit_metrics best_m; /* and what it gave (a run is deterministic: not run again at the end) */
  wr_error last_err;
  nlopt_opt cur;        /* the optimiser running (an interrupt stops it) */
} fit_ctx;

static double from_unit(const fit_ctx *c, int k, double u) {
  double lo = c->lo[k], hi = c->hi[k];
  if (PARAMS[c->spec->ids[k]].log_scale && lo > 0) return lo * pow(hi / lo, u);
  return lo + (hi - lo) * u;
}

static double to_unit(const fit_ctx *c, int k, double v) {
  double lo = c->lo[k], hi = c->hi[k], u;
  if (PARAMS[c->spec->ids[k]].log_scale && lo > 0) u = v > 0 ? log(v / lo) / log(hi / lo) : 0;
  else u = (v - lo) / (hi - lo);
  return u < 0 ? 0 : (u > 1 ? 1 : u);
}

static int apply(const fit_ctx *c, const double *u, wr_model_def *d, wr_fit_extra *x, wr_error *err) {
  *d = *c->base;
  *x = c->extra0;
  for (int k = 0; k < c->spec->np; ++k)
    if (wr_param_set(d, x, c->spec->ids[k], from_unit(c, k, u[k]), err) != WR_OK) return -1;
  return 0;
}

static double objective(unsigned n, const double *u, double *grad, void *data) {
  (void)n;
  (void)grad;
  fit_ctx *c = data;
  wr_model_def d;
  wr_fit_extra x;
  wr_fit_metrics m;
  if (wr_interrupt_requested()) { /* keep the best found so far: no more runs */
    if (c->cur) nlopt_force_stop(c->cur);
    return 10.0;
  }
  c->runs++;
  if (apply(c, u, &d, &x, &c->last_err) != 0) {
    c->failed++;
    return 10.0;
  }
  wr_status est = wr_fit_evaluate(&d, &x, c->rec, c->spec->use_channels, &m, NULL, &c->last_err);
  c->runs += m.runs > 1 ? m.runs - 1 : 0; /* the release's fixed point: its extra runs */
  if (est != WR_OK) {
    c->failed++;
    return 10.0;
  }
  if (m.objective < c->best_j) {
    c->best_j = m.objective;
    c->best_in = x;
    c->best_m = m;
    if (c->extra0.profile & WR_PROFILE_OFFSET) c->extra0.offset = m.used.offset; /* the next runs' release */
    memcpy(c->best_u, u, (size_t)c->spec->np * sizeof *u);
  }
  return m.objective;
}

static const char *nlopt_name(nlopt_result r) {
  switch (r) {
  case NLOPT_SUCCESS: return "success";
  case NLOPT_STOPVAL_REACHED: return "stopval reached";
  case NLOPT_FTOL_REACHED: return "ftol reached";
  case NLOPT_XTOL_REACHED: return "xtol reached";
  case NLOPT_MAXEVAL_REACHED: return "run budget reached";
  case NLOPT_MAXTIME_REACHED: return "time budget reached";
  case NLOPT_FAILURE: return "failure";
  case NLOPT_INVALID_ARGS: return "invalid arguments";
  case NLOPT_OUT_OF_MEMORY: return "out of memory";
  case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
  case NLOPT_FORCED_STOP: return "forced stop";
  default: return "unknown";
  }
}

/* the group of start point q (0: the definition's own point, no group; a
 * forced start, -1, counts as no group here) */
static int start_group(const wr_fit_spec *spec, int q) {
  int grp = q > 0 ? spec->start_group[q - 1] : 0;
  return grp < 0 || grp > WR_FIT_MAX_STARTS + 1 ? 0 : grp;
}

wr_status wr_fit(const wr_model_def *def, const wr_fit_extra *extra0, const wr_record *rec,
                 const wr_fit_spec *spec, wr_fit_result *out, wr_error *err) {
  if (!def || !rec || !spec || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(out, 0, sizeof *out);
  if (spec->np < 1 || spec->np > WR_FIT_MAX_PARAMS)
    return wr_error_set(err, WR_ERR_INPUT, "--free", NAN, "give 1 to %d parameters to fit", WR_FIT_MAX_PARAMS);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  wr_fit_extra x0 = extra0 ? *extra0 : (wr_fit_extra){.release_offset = NAN};
  x0.profile = 0;
  x0.release_fixed_point = spec->release_fixed_point;
  out->np = spec->np;
  for (int k = 0; k < spec->np; ++k) {
    wr_param_id id = spec->ids[k];
    for (int j = 0; j < k; ++j)
      if (spec->ids[j] == id)
        return wr_error_set(err, WR_ERR_INPUT, PARAMS[id].name, NAN, "%s is given twice", PARAMS[id].name);
    out->ids[k] = id;
    double lo, hi;
    wr_param_bounds(def, rec, id, &lo, &hi);
    if (isfinite(spec->lo[k])) lo = spec->lo[k];
    if (isfinite(spec->hi[k])) hi = spec->hi[k];
    double v = wr_param_get(def, &x0, id);
    if (id == WR_PAR_EI_FACTOR && !isfinite(v)) v = 1.0;
    if (id == WR_PAR_MODE_DAMPING && !isfinite(v)) v = 0.02;
    if (id == WR_PAR_ATTACHED_FREQ && !isfinite(v)) v = 10;
    if (id == WR_PAR_ATTACHED_DAMPING && !isfinite(v)) v = 0.02;
    if (!isfinite(v) || !isfinite(lo) || !isfinite(hi) || !(hi > lo) ||
        (PARAMS[id].log_scale && !(lo > 0)))
      return wr_error_set(err, WR_ERR_INPUT, PARAMS[id].name, NAN,
                          "%s: cannot fit (value %g, bounds [%g, %g])%s", PARAMS[id].name, v, lo, hi,
                          (id == WR_PAR_TENDON_EA || id == WR_PAR_TENDON_PRESTRESS) && def->n_tendons == 0
                              ? ": the case has no tendons" : "");
    out->lo[k] = lo, out->hi[k] = hi;
    out->start[k] = v < lo ? lo : (v > hi ? hi : v);
  }
  /* nuisances are profiled inside each evaluation; nlopt sees the rest */
  wr_fit_spec os = *spec;
  double olo[WR_FIT_MAX_PARAMS], ohi[WR_FIT_MAX_PARAMS];
  int omap[WR_FIT_MAX_PARAMS];
  os.np = 0;
  for (int k = 0; k < spec->np; ++k) {
    wr_param_id id = spec->ids[k];
    unsigned bit = wr_param_profile_bit(id);
    x0.profile |= bit;
    if (bit == WR_PROFILE_T0) x0.t0_lo = out->lo[k], x0.t0_hi = out->hi[k];
    if (!bit) {
      os.ids[os.np] = id, olo[os.np] = out->lo[k], ohi[os.np] = out->hi[k], omap[os.np] = k;
      os.np++;
    }
  }
  fit_ctx c = {.base = def, .rec = rec, .spec = &os, .best_j = INFINITY, .extra0 = x0};
  c.lo = olo, c.hi = ohi;
  double u[WR_FIT_MAX_PARAMS];
  for (int k = 0; k < os.np; ++k) u[k] = to_unit(&c, k, out->start[omap[k]]);
  /* before: the declared values (the nuisances at their best for them) */
  wr_model_def d;
  wr_fit_extra x;
  if (apply(&c, u, &d, &x, err) != 0) return err ? err->status : WR_ERR_INPUT;
  wr_fit_evaluate(&d, &x, rec, spec->use_channels, &out->before, NULL, &c.last_err);
  c.runs = out->before.runs > 0 ? out->before.runs : 1; /* (more than one with release_fixed_point) */
  c.best_j = out->before.objective;
  c.best_in = x;
  c.best_m = out->before;
  memcpy(c.best_u, u, sizeof u);
  if (x0.profile & WR_PROFILE_OFFSET) { /* the release follows the best offset from here on */
    c.extra0.release_offset = NAN;
    c.extra0.offset = out->before.used.offset;
  }
  nlopt_result rc = NLOPT_SUCCESS;
  if (os.np > 0) {
    double lb[WR_FIT_MAX_PARAMS], ub[WR_FIT_MAX_PARAMS], fmin;
    for (int k = 0; k < os.np; ++k) lb[k] = 0, ub[k] = 1;
    if (spec->global_evals > 0) {
      nlopt_opt g = nlopt_create(NLOPT_GN_DIRECT_L, (unsigned)os.np);
      nlopt_set_lower_bounds(g, lb);
      nlopt_set_upper_bounds(g, ub);
      nlopt_set_min_objective(g, objective, &c);
      nlopt_set_maxeval(g, spec->global_evals);
      double ug[WR_FIT_MAX_PARAMS];
      memcpy(ug, u, sizeof u);
      c.cur = g;
      nlopt_optimize(g, ug, &fmin);
      c.cur = NULL;
      nlopt_destroy(g);
      memcpy(u, c.best_u, sizeof u);
    }
    /* the start points: the definition's (u, after any global stage) and
     * the spec's; local searches from the n_local best of them */
    int ns = 1 + (spec->n_starts < WR_FIT_MAX_STARTS ? spec->n_starts : WR_FIT_MAX_STARTS);
    double su[WR_FIT_MAX_STARTS + 1][WR_FIT_MAX_PARAMS], sj[WR_FIT_MAX_STARTS + 1];
    memcpy(su[0], c.best_u, sizeof su[0]);
    sj[0] = c.best_j;
    for (int q = 1; q < ns; ++q) {
      for (int k = 0; k < os.np; ++k) {
        double v = spec->starts[q - 1][omap[k]];
        su[q][k] = isfinite(v) ? to_unit(&c, k, v) : u[k];
      }
      sj[q] = objective((unsigned)os.np, su[q], NULL, &c);
    }
    int nl = spec->n_local < 0 ? 0 : (spec->n_local > 1 ? spec->n_local : 1);
    if (nl > ns) nl = ns;
    int used_group[WR_FIT_MAX_STARTS + 2] = {0};
    for (int l = 0; l < nl; ++l) {
      int pick = -1;
      /* after the best: a start that must be searched from, then the best of
       * a group not yet searched from, then the best left */
      for (int q = 1; l > 0 && q < ns && pick < 0; ++q)
        if (spec->start_group[q - 1] == -1 && isfinite(sj[q])) pick = q;
      for (int pass = 0; pass < 2 && pick < 0; ++pass)
        for (int q = 0; q < ns; ++q) {
          int grp = start_group(spec, q);
          if (pass == 0 && grp > 0 && used_group[grp]) continue;
          if (isfinite(sj[q]) && (pick < 0 || sj[q] < sj[pick])) pick = q;
        }
      if (pick < 0) break;
      used_group[start_group(spec, pick)] = 1; /* group 0 (none) is never consulted */
      sj[pick] = NAN; /* taken */
      memcpy(u, su[pick], sizeof su[pick]);
      nlopt_opt o = nlopt_create(os.np >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX, (unsigned)os.np);
      nlopt_set_lower_bounds(o, lb);
      nlopt_set_upper_bounds(o, ub);
      nlopt_set_min_objective(o, objective, &c);
      int budget = spec->max_evals > 0 ? spec->max_evals : 20 + 12 * os.np;
      if (pick > 0 && spec->start_group[pick - 1] == -1 && spec->forced_max_evals > 0) budget = spec->forced_max_evals;
      nlopt_set_maxeval(o, budget);
      nlopt_set_xtol_abs1(o, spec->xtol > 0 ? spec->xtol : 2e-3);
      nlopt_set_ftol_rel(o, 1e-5);
      double step[WR_FIT_MAX_PARAMS];
      for (int k = 0; k < os.np; ++k) step[k] = 0.1;
      nlopt_set_initial_step(o, step);
      c.cur = o;
      nlopt_result r1 = nlopt_optimize(o, u, &fmin);
      c.cur = NULL;
      if (l == 0 || r1 > 0) rc = r1;
      nlopt_destroy(o);
    }
  }
  out->nlopt_code = (int)rc;
  out->nlopt_name = os.np > 0 ? nlopt_name(rc) : "profiled only";
  /* the best point seen (nlopt returns it too; keep ours in case of a forced stop) */
  memcpy(u, c.best_u, sizeof u);
  for (int k = 0; k < os.np; ++k) {
    out->value[omap[k]] = from_unit(&c, k, u[k]);
    out->at_bound[omap[k]] = u[k] < 1e-3 || u[k] > 1 - 1e-3;
  }
  /* the best evaluation's definition, with exactly its inputs (the release
   * drift follows the offset it was given), and its metrics as that run gave
   * them (the same inputs give the same run: running it again cost one run
   * a fit, 24 of the 48 in a window scan's start points) */
  c.extra0 = c.best_in;
  apply(&c, u, &out->def, &out->extra, err);
  out->after = c.best_m;
  out->extra = out->after.used;
  out->extra.profile = 0;
  for (int k = 0; k < spec->np; ++k) {
    wr_param_id id = spec->ids[k];
    if (!wr_param_profile_bit(id)) continue;
    out->value[k] = wr_param_get(&out->def, &out->extra, id);
    out->at_bound[k] = id == WR_PAR_T0 && (out->value[k] <= out->lo[k] + 1e-9 || out->value[k] >= out->hi[k] - 1e-9);
  }
  out->runs = c.runs;
  out->failed_runs = c.failed;
  clock_gettime(CLOCK_MONOTONIC, &t1);
  out->seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  if (out->after.run_status != WR_OK && out->before.run_status != WR_OK) {
    if (err) *err = c.last_err;
    return WR_ERR_SOLVER;
  }
  return WR_OK;
}

/* ---- synthetic records ---------------------------------------------------------- */
wr_synth_opts wr_default_synth_opts(void) {
  wr_synth_opts o = {.rate = 120, .pre_time = 0.25, .seed = 1};
  return o;
}

/* Box-Muller with a small xorshift generator (reproducible across libcs) */
static double gauss(unsigned long long *s) {
  double u1, u2;
  do {
    *s ^= *s << 13, *s ^= *s >> 7, *s ^= *s << 17;
    u1 = (double)(*s >> 11) / 9007199254740992.0;
  } while (u1 <= 0);
  *s ^= *s << 13, *s ^= *s >> 7, *s ^= *s << 17;
  u2 = (double)(*s >> 11) / 9007199254740992.0;
  return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

wr_status wr_synth_record(const wr_model_def *truth, const wr_synth_opts *oin, wr_table *out, wr_error *err) {
  wr_synth_opts o = oin ? *oin : wr_default_synth_opts();
  wr_table_init(out);
  if (!truth || !(o.rate > 0) || o.pre_time < 0)
    return wr_error_set(err, WR_ERR_INPUT, "", NAN, "synthetic record: bad options");
  wr_model_def d = *truth;
  if (d.solver.output_rate < 1000) d.solver.output_rate = 1000;
  wr_model *m = NULL;
  wr_result r;
  memset(&r, 0, sizeof r);
  wr_status st = wr_model_create(&d, &m, err);
  if (st == WR_OK) st = wr_model_run(m, &r, err);
  wr_model_destroy(m);
  if (st != WR_OK) {
    wr_result_free(&r);
    return st;
  }
  const wr_table *s = &r.series;
  int cth = wr_table_col(s, "theta"), ctop = wr_table_col(s, "top_disp"), ctd = wr_table_col(s, "tendon1_force");
  double h = wr_table_at(s, 1, 0) - wr_table_at(s, 0, 0);
  wr_table_add_col(out, "t", "s");
  wr_table_add_col(out, o.top ? "top" : "theta", o.top ? d.units.length : "rad");
  int cl[WR_MAX_SENSORS], nl = 0;
  for (int i = 0; i < d.n_sensors; ++i) {
    if (!d.sensors[i].bottom) continue;
    char nm[40];
    snprintf(nm, sizeof nm, "%s_dy", d.sensors[i].name);
    cl[nl] = wr_table_col(s, nm);
    if (cl[nl] >= 0) {
      wr_table_add_col(out, nm, d.units.length);
      ++nl;
    }
  }
  if (ctd >= 0) wr_table_add_col(out, "tendon_force", d.units.force);
  unsigned long long seed = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)(o.seed + 1) * 0x2545F4914F6CDD1DULL;
  double T = wr_table_at(s, s->nrows - 1, 0);
  size_t n = (size_t)floor((T + o.pre_time) * o.rate);
  for (size_t i = 0; i < n && st == WR_OK; ++i) {
    double t = (double)i / o.rate, tm = t - o.pre_time, row[WR_TABLE_MAX_COLS];
    int c = 0;
    row[c++] = t;
    double th = interp(s, cth, 0, h, tm);
    double tp = interp(s, ctop, 0, h, tm);
    double sensor = o.offset + o.drift * t + o.noise * gauss(&seed); /* sensor error [rad] */
    row[c++] = o.top ? tp - d.body.height * sensor : th + sensor;
    for (int l = 0; l < nl; ++l)
      row[c++] = interp(s, cl[l], 0, h, tm) + o.noise_len * gauss(&seed);
    if (ctd >= 0)
      row[c++] = interp(s, ctd, 0, h, tm) + o.noise_force * gauss(&seed);
    st = wr_table_push(out, row);
    if (st != WR_OK)
      st = wr_error_set(err, st, "", tm, "synthetic record: out of memory after %zu of %zu samples", i, n);
  }
  wr_result_free(&r);
  return st;
}
