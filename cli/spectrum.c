/* winkrock spectrum: overturning spectra under pulses (issue 14, item 5;
 * docs/ground.md).
 *
 *   winkrock spectrum CASE [--model winkler|srm|srm-linear|both] [--pulse one-sine|one-cosine|ricker|mavroeidis-papageorgiou]
 *                          [--freq LO:HI:N] [--accel LO:HI:N] [--cycles C] [--jobs N]
 *                          [--duration S] [--springs N] [--out DIR]
 *
 * Over a grid of the pulse's frequency ratio omega_p/p (p of Eq 2-11) and its
 * acceleration ratio a_p/(g tan alpha), the body (upright, at rest) is run
 * under the pulse for each model; each cell gives max |theta|/alpha, whether
 * it overturned (past pi/2), after an impact or not, and when.  One CSV per
 * model (spectrum_MODEL.csv).  The cells run on N threads (each its own
 * model; the library keeps no shared state between runs). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "winkrock/case.h"
#include "winkrock/rigid.h"

typedef struct spec_cell {
  double fr, ar;           /* omega_p / p, a_p / (g tan alpha); or (ida) the record's scale, 0 */
  double peak;             /* max |theta| / alpha */
  int overturned, after_impact;
  double t_over;           /* [s], NaN if it did not */
  int status;              /* wr_status of the run */
} spec_cell;

typedef struct spec_job {
  const wr_model_def *def;
  int model;               /* 0 Winkler, 1 SRM, 2 linear SRM */
  wr_pulse_shape shape;
  double gamma, phase; /* the Mavroeidis-Papageorgiou pulse's (the case's, if its pulse is one) */
  double cycles, duration, p, ga;
  int ida;                 /* cells are scale factors of the case's own ground motion */
  wr_motion_def gm[2];     /* its motions, samples loaded */
  spec_cell *cells;
} spec_job;

static int parse_range(const char *s, double *lo, double *hi, int *n) {
  char *e1, *e2, *e3;
  *lo = strtod(s, &e1);
  if (*e1 != ':') return -1;
  *hi = strtod(e1 + 1, &e2);
  if (*e2 != ':') return -1;
  long k = strtol(e2 + 1, &e3, 10);
  if (*e3 || k < 1 || k > 1000 || !isfinite(*lo) || !isfinite(*hi) || !(*lo > 0) || !(*hi >= *lo)) return -1;
  *n = (int)k;
  return 0;
}

static double max_abs(const wr_table *t, const char *col) {
  int c = wr_table_col(t, col);
  double m = 0;
  for (size_t i = 0; c >= 0 && i < t->nrows; ++i) m = fmax(m, fabs(wr_table_at(t, i, c)));
  return m;
}

static void run_cell(const spec_job *j, spec_cell *c) {
  wr_model_def d = *j->def;
  d.initial.drift = 0.0;
  d.solver.duration = j->duration;
  wr_motion_def m = wr_default_motion_def(), mv = wr_default_motion_def();
  if (j->ida) {
    /* the case's record, scaled (both components by the same factor) */
    m = j->gm[0];
    mv = j->gm[1];
    m.scale *= c->fr;
    mv.scale *= c->fr;
    m.path[0] = mv.path[0] = '\0'; /* the loaded samples, not the file again */
  } else {
    m.kind = WR_MOTION_PULSE;
    m.shape = j->shape;
    m.cycles = j->cycles;
    m.gamma = j->gamma;
    m.phase = j->phase;
    m.amplitude = c->ar * j->ga;
    m.frequency = c->fr * j->p / (2 * M_PI);
  }
  d.ground.h = m;
  d.ground.v = mv;
  wr_rigid_props rp = wr_body_rigid_props(&d.body, d.units.g);
  wr_error err;
  c->t_over = NAN;
  if (j->model == 0) {
    wr_model *md;
    wr_status st = wr_model_create(&d, &md, &err);
    if (st != WR_OK) {
      c->status = st;
      return;
    }
    wr_result r;
    st = wr_model_run(md, &r, &err);
    c->status = st;
    c->peak = max_abs(&r.series, "theta") / rp.alpha;
    c->overturned = st == WR_OVERTURNED;
    c->after_impact = c->overturned && r.overturn_impacts > 0;
    if (c->overturned) c->t_over = err.time;
    wr_result_free(&r);
    wr_model_destroy(md);
    return;
  }
  wr_rigid_def rd = wr_model_rigid_def(&d, j->model == 1 ? WR_RIGID_SRM : WR_RIGID_SRM_LINEAR);
  rd.ground_h = m.kind != WR_MOTION_NONE ? &m : NULL;
  rd.ground_v = mv.kind != WR_MOTION_NONE ? &mv : NULL;
  rd.theta0 = 0.0;
  rd.duration = j->duration;
  wr_table t;
  wr_status st = wr_rigid_run(&rd, &t, &err);
  c->status = st;
  c->peak = max_abs(&t, "theta") / rp.alpha;
  c->overturned = st == WR_OVERTURNED;
  /* the rigid model's impact rows sit at theta = 0 (no sign change between
   * rows): its cumulative impact loss says whether one came first */
  c->after_impact = c->overturned && max_abs(&t, "e_impact") > 0;
  if (c->overturned) c->t_over = err.time;
  wr_table_free(&t);
}

static void cell_task(void *ctx, int k, cli_pool *p) {
  (void)p; /* each cell its own: nothing shared to lock */
  spec_job *j = ctx;
  run_cell(j, &j->cells[k]);
}

static int write_cells(const char *path, const spec_cell *cells, int n, int ida, wr_error *err) {
  wr_table t;
  wr_table_init(&t);
  wr_table_add_col(&t, ida ? "scale" : "freq_ratio", "1");
  wr_table_add_col(&t, ida ? "pga" : "accel_ratio", ida ? "g" : "1");
  wr_table_add_col(&t, "max_theta_over_alpha", "1");
  wr_table_add_col(&t, "overturned", "1");
  wr_table_add_col(&t, "overturned_after_impact", "1");
  wr_table_add_col(&t, "t_overturn", "s");
  wr_table_add_col(&t, "status", "1");
  for (int k = 0; k < n; ++k) {
    const spec_cell *c = &cells[k];
    double row[7] = {c->fr, c->ar, c->peak, c->overturned, c->after_impact, c->t_over, c->status};
    wr_table_push(&t, row);
  }
  wr_status st = wr_table_write_csv(&t, path, err);
  wr_table_free(&t);
  return st == WR_OK ? 0 : -1;
}

int cli_spectrum(int argc, char **argv) {
  const char *case_path = NULL, *model = "srm", *pulse = "one-sine", *out = NULL;
  double flo = 0.5, fhi = 8, alo = 0.5, ahi = 8, cycles = 1, duration = NAN, slo = 0, shi = 0;
  int nf = 8, na = 8, jobs = 1, springs = 0, ns = 0;
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  if (nc > 0) jobs = nc > 256 ? 256 : (int)nc;
  for (int i = 2; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    int bad = 0;
    if (!strcmp(a, "--model") && v) model = v, ++i;
    else if (!strcmp(a, "--pulse") && v) pulse = v, ++i;
    else if (!strcmp(a, "--out") && v) out = v, ++i;
    else if (!strcmp(a, "--freq") && v) bad = parse_range(v, &flo, &fhi, &nf), ++i;
    else if (!strcmp(a, "--accel") && v) bad = parse_range(v, &alo, &ahi, &na), ++i;
    else if (!strcmp(a, "--scales") && v) bad = parse_range(v, &slo, &shi, &ns), ++i;
    else if (!strcmp(a, "--cycles") && v) cycles = strtod(v, NULL), bad = !(cycles > 0), ++i;
    else if (!strcmp(a, "--duration") && v) duration = strtod(v, NULL), bad = !(duration > 0), ++i;
    else if (!strcmp(a, "--jobs") && v) jobs = atoi(v), bad = jobs < 1 || jobs > 256, ++i;
    else if (!strcmp(a, "--springs") && v) springs = atoi(v), bad = springs < 2, ++i;
    else if (a[0] != '-' && !case_path) case_path = a;
    else bad = 1;
    if (bad) {
      fprintf(stderr, "winkrock spectrum: bad argument '%s'%s%s (ranges are LO:HI:N with 0 < LO <= HI, N 1..1000)\n", a,
              v ? " " : "", v ? v : "");
      return EXIT_USAGE;
    }
  }
  if (!case_path) {
    fprintf(stderr, "usage: winkrock spectrum CASE [--model winkler|srm|srm-linear|both] [--pulse one-sine|one-cosine|"
                    "ricker|mavroeidis-papageorgiou] [--freq LO:HI:N] [--accel LO:HI:N] [--cycles C] [--jobs N] [--duration S] [--springs N] "
                    "[--out DIR]\n       winkrock spectrum CASE --scales LO:HI:N [--model ...]   (the case's ground "
                    "motion at each scale: an IDA curve)\n");
    return EXIT_USAGE;
  }
  int models[2], nm = 0;
  if (!strcmp(model, "winkler")) models[nm++] = 0;
  else if (!strcmp(model, "srm")) models[nm++] = 1;
  else if (!strcmp(model, "srm-linear")) models[nm++] = 2;
  else if (!strcmp(model, "both")) models[nm++] = 0, models[nm++] = 1;
  else {
    fprintf(stderr, "winkrock spectrum: --model must be winkler, srm, srm-linear or both (got '%s')\n", model);
    return EXIT_USAGE;
  }
  wr_pulse_shape shape;
  if (!strcmp(pulse, "one-sine")) shape = WR_PULSE_ONE_SINE;
  else if (!strcmp(pulse, "one-cosine")) shape = WR_PULSE_ONE_COSINE;
  else if (!strcmp(pulse, "ricker")) shape = WR_PULSE_RICKER;
  else if (!strcmp(pulse, "mavroeidis-papageorgiou")) shape = WR_PULSE_MP;
  else {
    fprintf(stderr, "winkrock spectrum: --pulse must be one-sine, one-cosine, ricker or mavroeidis-papageorgiou "
                    "(got '%s')\n", pulse);
    return EXIT_USAGE;
  }
  wr_case c;
  wr_error err;
  if (wr_case_load(case_path, &c, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
  }
  if (springs) c.model.pad.n_springs = springs;
  wr_rigid_props rp = wr_body_rigid_props(&c.model.body, c.model.units.g);
  double ga = c.model.units.g * tan(rp.alpha);
  int ida = ns > 0;
  wr_motion_def gm[2];
  double *gbuf[2] = {NULL, NULL};
  double pga = 0;
  if (ida) {
    if (c.model.ground.h.kind == WR_MOTION_NONE && c.model.ground.v.kind == WR_MOTION_NONE) {
      fprintf(stderr, "winkrock spectrum: --scales needs the case's ground motion (a ground: section) [field: ground]\n");
      return EXIT_INPUT;
    }
    if (wr_motion_load(&c.model.ground.h, "ground.horizontal", &gm[0], &gbuf[0], &err) != WR_OK ||
        wr_motion_load(&c.model.ground.v, "ground.vertical", &gm[1], &gbuf[1], &err) != WR_OK) {
      free(gbuf[0]);
      free(gbuf[1]);
      cli_error(&err);
      return cli_exit_for(err.status);
    }
    for (double t = 0; t <= wr_motion_end(&gm[0]); t += gm[0].kind == WR_MOTION_SAMPLES ? gm[0].dt : 1e-3)
      pga = fmax(pga, fabs(wr_motion_acc(&gm[0], t)));
    nf = ns, na = 1;
    if (!isfinite(duration)) duration = c.model.solver.duration;
  }
  /* long enough for the pulse at the lowest frequency and the motion after it */
  wr_motion_def shape_def = wr_default_motion_def(); /* gamma and phase of a Mavroeidis-Papageorgiou pulse */
  if (c.model.ground.h.kind == WR_MOTION_PULSE && c.model.ground.h.shape == WR_PULSE_MP) shape_def = c.model.ground.h;
  double periods = shape == WR_PULSE_RICKER ? 2.0 : shape == WR_PULSE_MP ? shape_def.gamma : cycles;
  if (!isfinite(duration)) duration = periods * 2 * M_PI / (flo * rp.p) + 3.0;
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", out ? out : "out/spectrum");
  int rc = cli_out_begin(dir, case_path);
  if (rc) {
    free(gbuf[0]), free(gbuf[1]);
    return rc;
  }
  int n = nf * na;
  spec_cell *cells = calloc((size_t)n, sizeof *cells);
  if (!cells) {
    free(gbuf[0]), free(gbuf[1]);
    return EXIT_SOLVER;
  }
  if (ida)
    printf("spectrum: %s, its ground motion (PGA %.4g g) at scales %g..%g (%d), g tan alpha = %.4g g, %g s a run, "
           "%d threads\n", c.model.name, pga / c.model.units.g, slo, shi, ns, tan(rp.alpha), duration, jobs);
  else
    printf("spectrum: %s, %s pulse (%g cycles), omega_p/p %g..%g (%d, log), a_p/(g tan alpha) %g..%g (%d), "
           "p = %.4f 1/s, g tan alpha = %.4g %s/s^2, %g s a run, %d threads\n",
           c.model.name, pulse, cycles, flo, fhi, nf, alo, ahi, na, rp.p, ga, c.model.units.length, duration, jobs);
  for (int mi = 0; mi < nm && rc == 0; ++mi) {
    for (int i = 0; i < nf; ++i)
      for (int k = 0; k < na; ++k) {
        spec_cell *s = &cells[i * na + k];
        memset(s, 0, sizeof *s);
        if (ida) {
          s->fr = ns > 1 ? slo + (shi - slo) * i / (ns - 1) : slo;
          s->ar = s->fr * pga / c.model.units.g; /* the scaled record's PGA [g] */
          continue;
        }
        s->fr = nf > 1 ? flo * pow(fhi / flo, (double)i / (nf - 1)) : flo;
        s->ar = na > 1 ? alo + (ahi - alo) * k / (na - 1) : alo;
      }
    spec_job j = {.def = &c.model, .model = models[mi], .shape = shape, .cycles = cycles, .duration = duration,
                  .p = rp.p, .ga = ga, .ida = ida, .cells = cells, .gamma = shape_def.gamma, .phase = shape_def.phase};
    if (ida) j.gm[0] = gm[0], j.gm[1] = gm[1];
    cli_parallel(n, jobs, cell_task, &j);
    const char *mn = models[mi] == 0 ? "winkler" : (models[mi] == 1 ? "srm" : "srm-linear");
    char path[1200];
    snprintf(path, sizeof path, "%s/%s_%s.csv", dir, ida ? "ida" : "spectrum", mn);
    if (write_cells(path, cells, n, ida, &err) != 0) {
      cli_error(&err);
      rc = EXIT_IO;
      break;
    }
    int over = 0, over_imp = 0, failed = 0;
    for (int q = 0; q < n; ++q) {
      over += cells[q].overturned;
      over_imp += cells[q].after_impact;
      failed += cells[q].status != WR_OK && cells[q].status != WR_OVERTURNED;
    }
    printf("  %-10s %d cells: %d overturned (%d after an impact), %d failed; wrote %s\n", mn, n, over, over_imp,
           failed, path);
  }
  free(cells);
  free(gbuf[0]);
  free(gbuf[1]);
  if (rc == 0 && wr_interrupt_requested()) {
    /* the cells it stopped carry status 2 (WR_INTERRUPTED) in the tables */
    fprintf(stderr, "winkrock: spectrum interrupted: the cells it stopped have status 2 in the tables\n");
    rc = EXIT_INTERRUPTED;
  }
  return rc; /* main closes the output folder */
}
