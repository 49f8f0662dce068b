/* The condensed formulation (spring forces explicit functions of the state,
 * docs/condensed.md) against the full DAE (forces as algebraic unknowns), over
 * every bundled case at a short duration.  The two integrate the same
 * equations of motion with different unknowns, so the full run is the
 * independent answer; the contract (issue 13):
 *   peaks within 0.1%, T/4 within 0.05%, impact times within 0.1 ms, COR
 *   within 0.002, contact length at the peaks within 1%, tendon force within
 *   0.1%, energy balance below the case's tolerance, the static starting state
 *   identical.
 * Each full run is also checked against its own energy balance, so that a
 * wrong full run cannot make a wrong condensed one pass. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "winkrock/winkrock.h"

#define DURATION 1.0 /* [s]: four to six impacts of the free cases */

typedef struct run {
  wr_result r;
  wr_series_summary s;
  int ok;
} run;

static run run_case(wr_model_def d, wr_formulation form, wr_tangential_element tang) {
  run o;
  memset(&o, 0, sizeof o);
  d.solver.formulation = form;
  d.solver.tangential = tang;
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) {
    printf("     create: %s\n", err.message);
    return o;
  }
  wr_status st = wr_model_run(m, &o.r, &err);
  if (st != WR_OK && st != WR_OVERTURNED) printf("     run: %s\n", err.message);
  size_t n = o.r.series.nrows;
  double *t = malloc(n * sizeof *t), *th = malloc(n * sizeof *th), *om = malloc(n * sizeof *om);
  wr_table_column(&o.r.series, 0, t);
  wr_table_column(&o.r.series, wr_table_col(&o.r.series, "theta"), th);
  wr_table_column(&o.r.series, wr_table_col(&o.r.series, "theta_dot"), om);
  double guard, window;
  wr_model_impact_windows(&d, &guard, &window);
  o.ok = st == WR_OK && wr_series_impacts_fitted(t, th, om, n, 1.0 /* I_o: scales dK only */,
                                                 0.01 * fabs(d.initial.drift), guard, window,
                                                 &o.s, &err) == WR_OK;
  free(t);
  free(th);
  free(om);
  wr_model_destroy(m);
  return o;
}

static double cell(const wr_table *t, const char *col, size_t row) {
  int c = wr_table_col(t, col);
  return c >= 0 && row < t->nrows ? t->data[row * (size_t)t->ncols + (size_t)c] : NAN;
}

/* the output row nearest time tt */
static size_t row_at(const wr_table *t, double tt) {
  size_t best = 0;
  for (size_t i = 0; i < t->nrows; ++i)
    if (fabs(t->data[i * (size_t)t->ncols] - tt) < fabs(t->data[best * (size_t)t->ncols] - tt)) best = i;
  return best;
}

/* worst differences of run c from run f over the contract's items */
typedef struct dev {
  double start, peak, contact, tendon, quarter, t_impact, cor, balance;
  int same_peaks, same_impacts;
} dev;

static dev deviations(const run *f, const run *c) {
  dev v = {0, 0, 0, 0, 0, 0, 0, c->r.stats.max_balance_error, 0, 0};
  const wr_table *tf = &f->r.series, *tc = &c->r.series;
  /* the static starting state: every column of the first row */
  for (size_t j = 0; j < (size_t)tf->ncols && j < (size_t)tc->ncols; ++j) {
    double a = tf->data[j], b = tc->data[j];
    if (isnan(a) && isnan(b)) continue;
    v.start = fmax(v.start, fabs(a - b) / (fabs(a) + 1e-300));
  }
  v.same_peaks = f->s.n_peaks == c->s.n_peaks && f->s.n_peaks >= 2;
  for (size_t k = 0; k < f->s.n_peaks && k < c->s.n_peaks; ++k) {
    v.peak = fmax(v.peak, fabs(c->s.theta_peaks[k] / f->s.theta_peaks[k] - 1));
    if (k == 0) continue; /* the release itself */
    size_t rf = row_at(tf, f->s.t_peaks[k]), rc = row_at(tc, c->s.t_peaks[k]);
    v.contact = fmax(v.contact, fabs(cell(tc, "contact_length", rc) / cell(tf, "contact_length", rf) - 1));
    double Tf = cell(tf, "tendon1_force", rf), Tc = cell(tc, "tendon1_force", rc);
    if (isfinite(Tf)) v.tendon = fmax(v.tendon, fabs(Tc / Tf - 1));
  }
  size_t nh = f->s.n_half < c->s.n_half ? f->s.n_half : c->s.n_half;
  for (size_t k = 0; k < nh; ++k)
    v.quarter = fmax(v.quarter, fabs(c->s.half[k].quarter_period / f->s.half[k].quarter_period - 1));
  v.same_impacts = f->s.n_impacts == c->s.n_impacts && f->s.n_impacts >= 1;
  size_t ni = f->s.n_impacts < c->s.n_impacts ? f->s.n_impacts : c->s.n_impacts;
  for (size_t k = 0; k < ni; ++k) {
    v.t_impact = fmax(v.t_impact, fabs(c->s.impacts[k].t - f->s.impacts[k].t));
    if (isfinite(f->s.impacts[k].cor))
      v.cor = fmax(v.cor, fabs(c->s.impacts[k].cor - f->s.impacts[k].cor));
  }
  return v;
}

static void free_run(run *r) {
  wr_series_summary_free(&r->s);
  wr_result_free(&r->r);
}

static void compare(const char *name, const wr_model_def *d) {
  run f = run_case(*d, WR_FORMULATION_FULL, WR_TANGENTIAL_SPRINGS);
  run c = run_case(*d, WR_FORMULATION_CONDENSED, WR_TANGENTIAL_SPRINGS);
  char what[160];
  snprintf(what, sizeof what, "%s: both runs finish and are analysed", name);
  CHECK_TRUE(f.ok && c.ok, what);
  if (!(f.ok && c.ok)) {
    free_run(&f);
    free_run(&c);
    return;
  }
  dev v = deviations(&f, &c);
  snprintf(what, sizeof what, "%s: static start, worst relative column difference", name);
  CHECK_NEAR(v.start, 0.0, 1e-12, what);
  snprintf(what, sizeof what, "%s: full run's own energy balance below tolerance", name);
  CHECK_TRUE(f.r.stats.max_balance_error < d->solver.balance_tolerance, what);
  snprintf(what, sizeof what, "%s: condensed energy balance below the case's tolerance", name);
  CHECK_TRUE(v.balance < d->solver.balance_tolerance, what);
  snprintf(what, sizeof what, "%s: same number of peaks (%zu, %zu)", name, f.s.n_peaks, c.s.n_peaks);
  CHECK_TRUE(v.same_peaks, what);
  snprintf(what, sizeof what, "%s: peaks, worst relative difference", name);
  CHECK_NEAR(v.peak, 0.0, 1e-3, what);
  snprintf(what, sizeof what, "%s: contact length at the peaks, worst relative difference", name);
  CHECK_NEAR(v.contact, 0.0, 1e-2, what);
  if (d->n_tendons > 0) {
    snprintf(what, sizeof what, "%s: tendon force at the peaks, worst relative difference", name);
    CHECK_NEAR(v.tendon, 0.0, 1e-3, what);
  }
  snprintf(what, sizeof what, "%s: same number of impacts (%zu, %zu)", name, f.s.n_impacts,
           c.s.n_impacts);
  CHECK_TRUE(v.same_impacts, what);
  snprintf(what, sizeof what, "%s: T/4, worst relative difference", name);
  CHECK_NEAR(v.quarter, 0.0, 5e-4, what);
  snprintf(what, sizeof what, "%s: impact times, worst difference [s]", name);
  CHECK_NEAR(v.t_impact, 0.0, 1e-4, what);
  snprintf(what, sizeof what, "%s: COR, worst difference", name);
  CHECK_NEAR(v.cor, 0.0, 2e-3, what);
  /* the lumped tangential element is a different model (docs/condensed.md):
   * its differences from the full DAE are printed, not held to the contract */
  run l = run_case(*d, WR_FORMULATION_CONDENSED, WR_TANGENTIAL_LUMPED);
  if (l.ok) {
    dev w = deviations(&f, &l);
    printf("     %s: lumped vs full: peaks %.2g, T/4 %.2g, impact times %.2g s, COR %.2g, contact "
           "%.2g, tendon %.2g, balance %.2g\n", name, w.peak, w.quarter, w.t_impact, w.cor,
           w.contact, w.tendon, w.balance);
  } else {
    printf("     %s: lumped run failed\n", name);
  }
  printf("     %s: steps %ld -> %ld (lumped %ld), wall %.0f -> %.0f ms (lumped %.0f)\n", name,
         f.r.stats.steps, c.r.stats.steps, l.r.stats.steps, 1e3 * f.r.stats.wall_seconds,
         1e3 * c.r.stats.wall_seconds, 1e3 * l.r.stats.wall_seconds);
  free_run(&f);
  free_run(&c);
  free_run(&l);
}

static int by_name(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

int main(void) {
  const char *src = getenv("WR_SOURCE_DIR");
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/cases", src ? src : ".");
  DIR *dp = opendir(dir);
  CHECK_TRUE(dp != NULL, "the bundled cases folder opens");
  if (!dp) CHECK_DONE();
  char *names[256];
  int n = 0;
  struct dirent *de;
  while ((de = readdir(dp)) && n < 256) {
    size_t l = strlen(de->d_name);
    if (l > 5 && !strcmp(de->d_name + l - 5, ".yaml")) names[n++] = strdup(de->d_name);
  }
  closedir(dp);
  qsort(names, (size_t)n, sizeof *names, by_name);
  CHECK_TRUE(n >= 30, "all the bundled cases are found");
  for (int i = 0; i < n; ++i) {
    char path[1400];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    wr_model_def d = load_case_def(path);
    d.solver.duration = DURATION;
    if (d.ground.h.kind != WR_MOTION_NONE) {
      /* a record's first second is below its rocking: this release contract
       * (peaks, T/4, COR of free decay) does not apply; test_ground compares
       * the two formulations over the record */
      printf("     %s: a ground motion, compared in test_ground\n", names[i]);
      free(names[i]);
      continue;
    }
    compare(names[i], &d);
    free(names[i]);
  }
  CHECK_DONE();
}
