/* winkrock sweep: one run and its summary metrics (docs/sweep.md).
 *
 * A run is the base case with the run's varied parameters set
 * (wr_param_set, as fit sets them; initial.drift directly), under its record
 * (loaded once at the spec, scaled) as the horizontal ground motion from the
 * upright rest state, or, without records, released from the case's (or the
 * varied) drift.  Its metrics are read off the model's output series at the
 * output times (so a peak between two outputs, an impact's 0.1 ms force
 * pulse, is read at the output rate; `output_rate:` in the spec). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "sweep.h"
#include "winkrock/rigid.h"

const char *const sw_model_names[] = {"winkler", "srm", "srm-linear", "mfrm", "srm-cr", NULL};

static const struct {
  const char *name;
  char unit;
} METRICS[SW_M_COUNT] = {
    [SW_M_MAX_THETA] = {"max_theta", 'r'},
    [SW_M_MAX_THETA_ALPHA] = {"max_theta_over_alpha", '1'},
    [SW_M_MAX_DRIFT] = {"max_drift", '1'},
    [SW_M_OVERTURNED] = {"overturned", '1'},
    [SW_M_OVERTURNED_IMPACT] = {"overturned_after_impact", '1'},
    [SW_M_T_OVERTURN] = {"t_overturn", 's'},
    [SW_M_RESIDUAL_THETA] = {"residual_theta", 'r'},
    [SW_M_RESIDUAL_DRIFT] = {"residual_drift", '1'},
    [SW_M_BASE_SHEAR] = {"max_base_shear", 'F'},
    [SW_M_BASE_MOMENT] = {"max_base_moment", 'M'},
    [SW_M_CONTACT] = {"min_contact_length", 'L'},
    [SW_M_TENDON_FORCE] = {"max_tendon_force", 'F'},
    [SW_M_TENDON_ELONG] = {"max_tendon_elong", 'L'},
    [SW_M_RPT_PEAK] = {"rpt_at_peak", '1'},
    [SW_M_VERTICAL_FORCE] = {"max_vertical_force", 'F'},
    [SW_M_COR] = {"mean_cor", '1'},
    [SW_M_IMPACTS] = {"impacts", '1'},
    [SW_M_STEPS] = {"steps", '1'},
    [SW_M_BALANCE] = {"balance_error", '1'},
};

const char *sw_metric_name(int k, char *unit_kind) {
  if (k < 0 || k >= SW_M_COUNT) return NULL;
  if (unit_kind) *unit_kind = METRICS[k].unit;
  return METRICS[k].name;
}

/* largest |column| over the rows (NaN without the column) */
static double col_max_abs(const wr_table *t, const char *name) {
  int c = wr_table_col(t, name);
  if (c < 0 || !t->nrows) return NAN;
  double m = 0;
  for (size_t i = 0; i < t->nrows; ++i) m = fmax(m, fabs(wr_table_at(t, i, c)));
  return m;
}

wr_status sw_set_param(wr_model_def *d, int param, double v, wr_error *err) {
  if (param == SW_VAR_PULSE_FR || param == SW_VAR_PULSE_AR)
    return v > 0 ? WR_OK : wr_error_set(err, WR_ERR_INPUT, "pulse", NAN, "a pulse's ratio must be > 0");
  if (param == SW_VAR_DRIFT) {
    d->initial.drift = v;
    return WR_OK;
  }
  wr_fit_extra x;
  memset(&x, 0, sizeof x);
  return wr_param_set(d, &x, (wr_param_id)param, v, err);
}

wr_status sw_set_point(const sw_spec *sp, wr_model_def *d, const double *vals, wr_error *err) {
  wr_status st = WR_OK;
  for (int k = 0; k < sp->nvary && st == WR_OK; ++k) st = sw_set_param(d, sp->vparam[k], vals[k], err);
  return st;
}

wr_status sw_try_model(wr_model_def d, wr_error *err) {
  d.solver.duration = 1e-3;
  wr_model *m;
  wr_status st = wr_model_create(&d, &m, err);
  if (st == WR_OK) wr_model_destroy(m);
  return st;
}

/* the value of a varied parameter in run r (NaN when it is not varied) */
static double varied(const sw_spec *sp, const sw_run *r, int param) {
  for (int k = 0; k < sp->nvary; ++k)
    if (sp->vparam[k] == param) return r->val[k];
  return NAN;
}

/* the metrics of a finished (or stopped) run's series */
static void series_metrics(const wr_model_def *d, const wr_table *t, int winkler, const wr_rigid_props *rp,
                           double *m) {
  double alpha = rp->alpha;
  int ct = wr_table_col(t, "theta");
  if (ct < 0 || t->nrows == 0) return;
  size_t ipk = 0;
  double pk = 0;
  for (size_t i = 0; i < t->nrows; ++i) {
    double th = wr_table_at(t, i, ct);
    if (fabs(th) > pk) pk = fabs(th), ipk = i;
  }
  m[SW_M_MAX_THETA] = pk;
  m[SW_M_MAX_THETA_ALPHA] = pk / alpha;
  m[SW_M_RESIDUAL_THETA] = wr_table_at(t, t->nrows - 1, ct);
  int cd = wr_table_col(t, "top_drift");
  /* a rigid body's drift is its rotation (the case format's initial.drift) */
  m[SW_M_MAX_DRIFT] = cd >= 0 ? col_max_abs(t, "top_drift") : pk;
  m[SW_M_RESIDUAL_DRIFT] = cd >= 0 ? wr_table_at(t, t->nrows - 1, cd) : m[SW_M_RESIDUAL_THETA];
  if (winkler) {
    m[SW_M_BASE_SHEAR] = col_max_abs(t, "Fh");
    m[SW_M_BASE_MOMENT] = col_max_abs(t, "base_moment");
    m[SW_M_VERTICAL_FORCE] = col_max_abs(t, "Fv");
    int cc = wr_table_col(t, "contact_length");
    if (cc >= 0) {
      double lc = INFINITY;
      for (size_t i = 0; i < t->nrows; ++i) lc = fmin(lc, wr_table_at(t, i, cc));
      m[SW_M_CONTACT] = lc;
    }
    char nf[32], ne[32], nr[32];
    double tf = NAN, te = NAN;
    for (int j = 0; j < d->n_tendons; ++j) {
      snprintf(nf, sizeof nf, "tendon%d_force", j + 1);
      snprintf(ne, sizeof ne, "tendon%d_elong", j + 1);
      double f = col_max_abs(t, nf), e = col_max_abs(t, ne);
      tf = j == 0 ? f : fmax(tf, f);
      te = j == 0 ? e : fmax(te, e);
    }
    m[SW_M_TENDON_FORCE] = tf;
    m[SW_M_TENDON_ELONG] = te;
    snprintf(nr, sizeof nr, "tendon1_rpt");
    int cr = wr_table_col(t, nr);
    if (cr >= 0) m[SW_M_RPT_PEAK] = wr_table_at(t, ipk, cr);
  }
  wr_series_summary s;
  wr_error e2;
  /* impacts are read where the body rocks: half cycles above 1% of the
   * largest rotation short of overturning (at most alpha) and above 0.1% of
   * the slenderness (below that the motion is the pad's compliance, and a COR
   * of it means nothing) */
  double floor = 0.01 * fmax(fmin(fmax(pk, fabs(d->initial.drift)), alpha), 0.1 * alpha);
  if (cli_impacts(t, d, rp->I_o, floor, &s, &e2) == WR_OK) {
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < s.n_impacts; ++i)
      if (isfinite(s.impacts[i].cor)) sum += s.impacts[i].cor, ++n;
    m[SW_M_COR] = n ? sum / n : NAN;
    m[SW_M_IMPACTS] = (double)s.n_impacts;
  } else {
    m[SW_M_IMPACTS] = m[SW_M_COR] = NAN;
  }
  wr_series_summary_free(&s);
}

/* --keep-series: the run's series as DIR/series/ID.csv (a failure to write
 * it is said on stderr; the row stands) */
static void keep_series(const sw_spec *sp, const sw_run *r, const wr_table *t) {
  if (!sp->series_dir[0]) return;
  char path[1200];
  wr_error e;
  snprintf(path, sizeof path, "%s/%s.csv", sp->series_dir, r->id);
  if (wr_table_write_csv(t, path, &e) != WR_OK) fprintf(stderr, "winkrock: warning: %s\n", e.message);
}

void sw_run_row(const sw_spec *sp, const sw_run *r, char *row, size_t n) {
  wr_model_def d = sp->c.model;
  wr_error err;
  memset(&err, 0, sizeof err);
  wr_status st = sw_set_point(sp, &d, r->val, &err);
  /* the body as varied: p and alpha of its rigid properties */
  wr_rigid_props rp = wr_body_rigid_props(&d.body, d.units.g);
  double fr = varied(sp, r, SW_VAR_PULSE_FR), ar = varied(sp, r, SW_VAR_PULSE_AR);
  int varies_drift = isfinite(varied(sp, r, SW_VAR_DRIFT));
  if (isfinite(sp->duration)) d.solver.duration = sp->duration;
  if (isfinite(sp->output_rate)) d.solver.output_rate = sp->output_rate;
  const sw_record *rec = r->rec >= 0 && !sp->pulse ? &sp->recs[r->rec] : NULL;
  if (rec && rec->ok && !isfinite(sp->duration)) d.solver.duration = rec->length + SW_AFTER_RECORD;
  if (!rec && !sp->pulse) {
    /* free rocking: no ground motion, whatever the case's ground: says */
    d.ground.h = wr_default_motion_def();
    d.ground.v = wr_default_motion_def();
  }
  if (rec) {
    if (!varies_drift) d.initial.drift = 0.0; /* upright at rest under the record */
    d.ground.v = wr_default_motion_def();
    if (rec->ok) {
      d.ground.h = rec->m; /* its samples in memory (wr_model_create copies them) */
      d.ground.h.path[0] = 0;
      d.ground.h.scale = r->scale;
    } else if (st == WR_OK) {
      err = rec->err;
      st = err.status;
    }
  }
  if (sp->pulse) {
    /* a cell of the pulse grid, as `winkrock spectrum` makes it */
    d.initial.drift = 0.0;
    d.ground.h = sp->pulse_def;
    d.ground.h.amplitude = ar * d.units.g * tan(rp.alpha);
    d.ground.h.frequency = fr * rp.p / (2 * M_PI);
    d.ground.v = wr_default_motion_def();
    if (!isfinite(sp->duration))
      d.solver.duration = wr_motion_end(&d.ground.h) + 3.0;
  }
  double m[SW_M_COUNT];
  for (int k = 0; k < SW_M_COUNT; ++k) m[k] = NAN;
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int impacts_before_overturn = 0;
  if (st == WR_OK && r->model == 0) {
    wr_model *mod;
    st = wr_model_create(&d, &mod, &err);
    if (st == WR_OK) {
      wr_result res;
      st = wr_model_run(mod, &res, &err);
      series_metrics(&d, &res.series, 1, &rp, m);
      keep_series(sp, r, &res.series);
      m[SW_M_STEPS] = (double)res.stats.steps;
      m[SW_M_BALANCE] = res.stats.max_balance_error;
      impacts_before_overturn = res.overturn_impacts;
      wr_result_free(&res);
      wr_model_destroy(mod);
    }
  } else if (st == WR_OK) {
    wr_rigid_kind kinds[] = {WR_RIGID_SRM, WR_RIGID_SRM, WR_RIGID_SRM_LINEAR, WR_RIGID_MFRM, WR_RIGID_SRM_CR};
    wr_rigid_def rd = wr_model_rigid_def(&d, kinds[r->model]);
    wr_motion_def gm;
    if (rec || sp->pulse) {
      rd.theta0 = d.initial.drift;
      rd.duration = d.solver.duration;
      gm = d.ground.h;
      rd.ground_h = &gm;
    }
    wr_table t;
    st = wr_rigid_run(&rd, &t, &err);
    series_metrics(&d, &t, 0, &rp, m);
    keep_series(sp, r, &t);
    /* an impact before overturning: energy lost at one, or theta through
     * zero (the rigid model's impact rows sit at theta = 0; a COR of 1 loses
     * nothing) */
    int ce = wr_table_col(&t, "e_impact"), ct = wr_table_col(&t, "theta");
    impacts_before_overturn = ce >= 0 && t.nrows && wr_table_at(&t, t.nrows - 1, ce) > 0;
    for (size_t i = 1; ct >= 0 && i < t.nrows && !impacts_before_overturn; ++i) {
      double a = wr_table_at(&t, i - 1, ct), b = wr_table_at(&t, i, ct);
      impacts_before_overturn = a * b < 0 || (b == 0 && a != 0);
    }
    wr_table_free(&t);
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  m[SW_M_OVERTURNED] = st == WR_OVERTURNED;
  m[SW_M_OVERTURNED_IMPACT] = st == WR_OVERTURNED && impacts_before_overturn > 0;
  if (st == WR_OVERTURNED) {
    m[SW_M_T_OVERTURN] = err.time;
    m[SW_M_RESIDUAL_THETA] = m[SW_M_RESIDUAL_DRIFT] = NAN; /* it did not come to rest */
  } else if (st != WR_OK) {
    /* a failed run: what it computed is not a result */
    for (int k = 0; k < SW_M_COUNT; ++k)
      if (k != SW_M_STEPS) m[k] = NAN;
  }
  double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  /* the message without commas, quotes or newlines (one CSV field) */
  char msg[400];
  snprintf(msg, sizeof msg, "%.399s", st == WR_OK ? "" : err.message);
  for (char *p = msg; *p; ++p)
    if (*p == ',' || *p == '\n' || *p == '\r' || *p == '"') *p = ';';
  size_t k = 0;
  k += (size_t)snprintf(row + k, n - k, "%s,%s,%s,%.9g,%.6g", r->id, sw_model_names[r->model],
                        rec ? rec->base : sp->pulse ? "pulse" : "-", r->scale,
                        sp->pulse ? ar * tan(rp.alpha) : rec && rec->ok ? rec->pga * r->scale : (rec ? NAN : 0.0));
  for (int q = 0; q < sp->nvary && k < n; ++q) k += (size_t)snprintf(row + k, n - k, ",%.9g", r->val[q]);
  if (k < n) k += (size_t)snprintf(row + k, n - k, ",%s", wr_status_name(st));
  for (int q = 0; q < SW_M_COUNT && k < n; ++q)
    if (sp->metric_on[q]) k += (size_t)snprintf(row + k, n - k, ",%.9g", m[q]);
  if (k < n) snprintf(row + k, n - k, ",%.4f,%s\n", wall, msg);
}
