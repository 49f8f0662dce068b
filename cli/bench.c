/* winkrock bench: the cost of the Winkler model as the spring count grows.
 * Prints medians over repeats (the machine is shared and noisy) of wall
 * time, IDA steps, residual and Jacobian evaluations, and wall time per step
 * per spring, plus the nonlinear SRM time for the same case. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "search.h"

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct bench_opts {
  const char *spacing, *integration; /* NULL: the case's */
  int ns[16], nn;                    /* spring counts (nn = 0: the default list) */
  double rtol;                       /* > 0: overrides the case's solver.rtol */
  int formulation, tangential;       /* -1: the case's */
} bench_opts;
static int bench_case(const char *case_path, const bench_opts *o, int repeat, int quick);
static int bench_anatomy(const char *case_path, const bench_opts *o);
static int bench_modes(const char *case_path, const bench_opts *o, int repeat, int quick);

int cli_bench(int argc, char **argv) {
  const char *case_path = NULL;
  bench_opts o = {NULL, NULL, {0}, 0, 0.0, -1, -1};
  int repeat = 3, quick = 0, modes_only = 0, anatomy = 0;
  for (int i = 2; i < argc; ++i) {
    if (!strcmp(argv[i], "--quick")) quick = 1;
    else if (!strcmp(argv[i], "--case") && i + 1 < argc) case_path = argv[++i];
    else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--spacing") && i + 1 < argc) o.spacing = argv[++i];
    else if (!strcmp(argv[i], "--integration") && i + 1 < argc) o.integration = argv[++i];
    else if (!strcmp(argv[i], "--springs") && i + 1 < argc) {
      /* comma-separated list, e.g. 16,64 */
      char *p = argv[++i], *end;
      o.nn = 0;
      while (*p && o.nn < 16) {
        long n = strtol(p, &end, 10);
        if (end == p || n < 2 || n > 1000000 || (*end && *end != ',')) {
          fprintf(stderr, "winkrock: --springs needs a list of whole numbers >= 2, e.g. 16,64\n");
          return EXIT_USAGE;
        }
        o.ns[o.nn++] = (int)n;
        p = *end ? end + 1 : end;
      }
    } else if (!strcmp(argv[i], "--modes")) modes_only = 1;
    else if (!strcmp(argv[i], "--anatomy")) anatomy = 1;
    else if (!strcmp(argv[i], "--formulation") && i + 1 < argc) {
      if (cli_parse_formulation(argv[++i], &o.formulation, &o.tangential)) return EXIT_USAGE;
    } else if (!strcmp(argv[i], "--rtol") && i + 1 < argc) {
      char *end;
      o.rtol = strtod(argv[++i], &end);
      if (*end || !(o.rtol > 0 && o.rtol < 1)) {
        fprintf(stderr, "winkrock: --rtol needs a number between 0 and 1, e.g. 1e-4\n");
        return EXIT_USAGE;
      }
    } else {
      fprintf(stderr, "usage: winkrock bench [--case CASE] [--repeat R] [--spacing S] "
                      "[--integration point|cell] [--springs N1,N2,..] [--rtol R] "
                      "[--formulation full|condensed|condensed-lumped] [--modes] "
                      "[--anatomy] [--quick]\n");
      return EXIT_USAGE;
    }
  }
  if (anatomy) return bench_anatomy(case_path ? case_path : "cases/system1_free_3pct.yaml", &o);
  if (repeat < 1 || repeat > 50) repeat = 3;
  if (quick) repeat = 1;
  if (modes_only)
    return bench_modes(case_path ? case_path : "cases/system2_free_3pct_flexible.yaml", &o, repeat, quick);
  if (case_path) return bench_case(case_path, &o, repeat, quick);
  /* the free-rocking case of issue 2 and the controlled-rocking case of issue 3 */
  int rc = bench_case("cases/system1_free_3pct.yaml", &o, repeat, quick);
  if (rc != EXIT_OK) return rc;
  printf("\n");
  rc = bench_case("cases/system1_cr_5p5kip_3pct.yaml", &o, repeat, quick);
  if (rc != EXIT_OK) return rc;
  printf("\n");
  return bench_modes("cases/system2_free_3pct_flexible.yaml", &o, repeat, quick);
}

/* the case with the bench's overrides (spacing, integration, rtol) */
static int load_bench_case(const char *case_path, const bench_opts *o, wr_case *cp) {
  const char *spacing = o->spacing;
  wr_case c;
  wr_error err;
  if (wr_case_load(case_path, &c, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
  }
  if (o->rtol > 0) c.model.solver.rtol = o->rtol;
  if (o->formulation >= 0) {
    c.model.solver.formulation = (wr_formulation)o->formulation;
    c.model.solver.tangential = (wr_tangential_element)o->tangential;
  }
  if (spacing) {
    if (!strcmp(spacing, "uniform")) c.model.pad.spacing = WR_SPACING_UNIFORM;
    else if (!strcmp(spacing, "cosine")) c.model.pad.spacing = WR_SPACING_COSINE;
    else if (!strcmp(spacing, "power")) c.model.pad.spacing = WR_SPACING_POWER;
    else {
      fprintf(stderr, "winkrock: --spacing must be uniform, cosine or power\n");
      return EXIT_USAGE;
    }
  }
  if (o->integration) {
    if (!strcmp(o->integration, "point")) c.model.pad.integration = WR_INTEGRATION_POINT;
    else if (!strcmp(o->integration, "cell")) c.model.pad.integration = WR_INTEGRATION_CELL;
    else {
      fprintf(stderr, "winkrock: --integration must be point or cell\n");
      return EXIT_USAGE;
    }
  }
  *cp = c;
  return EXIT_OK;
}

/* impacts of a model run's series (cli_impacts: the case's windows, noise
 * floor 1% of the release drift) */
static wr_status run_impacts(const wr_model_def *d, const wr_table *t, wr_series_summary *s,
                             wr_error *err) {
  wr_rigid_props p = wr_body_rigid_props(&d->body, d->units.g);
  return cli_impacts(t, d, p.I_o, cli_theta_floor(t, d->initial.drift), s, err);
}

/* run d `repeat` times: the last run's result in r (free with wr_result_free)
 * and the median wall time [s]; an exit status (after printing) on failure */
static int timed_runs(const wr_model_def *d, int repeat, wr_result *r, double *median) {
  double w[50];
  wr_error err;
  memset(r, 0, sizeof *r);
  for (int rep = 0; rep < repeat; ++rep) {
    wr_model *m;
    double t0 = now();
    if (wr_model_create(d, &m, &err) != WR_OK) {
      cli_error(&err);
      return cli_exit_for(err.status);
    }
    if (rep) wr_result_free(r);
    wr_status st = wr_model_run(m, r, &err);
    wr_model_destroy(m);
    w[rep] = now() - t0;
    if (st != WR_OK) {
      cli_error(&err);
      wr_result_free(r);
      return cli_exit_for(st);
    }
  }
  qsort(w, (size_t)repeat, sizeof *w, cmp_d);
  *median = w[repeat / 2];
  return EXIT_OK;
}

/* the formulations a bench compares: the one --formulation names, or all
 * three side by side */
static int bench_forms(const bench_opts *o, int forms[3][2]) {
  if (o->formulation >= 0) {
    forms[0][0] = o->formulation;
    forms[0][1] = o->tangential;
    return 1;
  }
  forms[0][0] = WR_FORMULATION_FULL;      forms[0][1] = WR_TANGENTIAL_SPRINGS;
  forms[1][0] = WR_FORMULATION_CONDENSED; forms[1][1] = WR_TANGENTIAL_SPRINGS;
  forms[2][0] = WR_FORMULATION_CONDENSED; forms[2][1] = WR_TANGENTIAL_LUMPED;
  return 3;
}

static const char *form_label(const wr_model_def *d) {
  if (d->solver.formulation == WR_FORMULATION_FULL) return "full";
  return d->solver.tangential == WR_TANGENTIAL_LUMPED ? "condensed-lumped" : "condensed";
}

static int bench_case(const char *case_path, const bench_opts *o, int repeat, int quick) {
  wr_case c;
  wr_error err;
  int lrc = load_bench_case(case_path, o, &c);
  if (lrc != EXIT_OK) return lrc;
  const int ns_default[] = {16, 64, 256, 1024, 4096};
  const int *ns_all = o->nn ? o->ns : ns_default;
  int nn = o->nn ? o->nn : (quick ? 3 : 5);
  const char *spn[] = {"uniform", "cosine", "power"};
  printf("winkrock bench: %s, %.3g s, drift %.3g, rtol %.1e, output %g Hz, %s spacing, %s "
         "integration; median of %d\n",
         c.model.name, c.model.solver.duration, c.model.initial.drift, c.model.solver.rtol,
         c.model.solver.output_rate, spn[c.model.pad.spacing],
         c.model.pad.integration == WR_INTEGRATION_CELL ? "cell" : "point", repeat);
  printf("%6s %-16s %8s %10s %8s %9s %8s %14s %9s %9s %10s %9s %8s\n", "N", "formulation",
         "unknowns", "wall [ms]", "steps", "residuals", "Jacobians", "us/step/spring", "a0 [L]",
         "T/4 [s]", "peak2", "COR1", "max bal");
  int forms[3][2], nf = bench_forms(o, forms);
  for (int k = 0; k < nn; ++k)
  for (int fi = 0; fi < nf; ++fi) {
    wr_model_def d = c.model;
    d.pad.n_springs = ns_all[k];
    d.solver.formulation = (wr_formulation)forms[fi][0];
    d.solver.tangential = (wr_tangential_element)forms[fi][1];
    if (nf > 1 && d.pad.compliance_modulus > 0 && d.solver.tangential == WR_TANGENTIAL_LUMPED) {
      /* side by side: the lumped element is not available with pad.compliance */
      printf("%6d %-16s (not with pad.compliance)\n", ns_all[k], form_label(&d));
      continue;
    }
    wr_result r;
    double med, t4 = NAN;
    int rc = timed_runs(&d, repeat, &r, &med);
    if (rc != EXIT_OK) return rc;
    /* the outputs whose convergence in N is reported: contact length at
     * release, first quarter period, second peak, first-impact COR */
    const wr_table *t = &r.series;
    double peak2 = NAN, cor1 = NAN;
    wr_series_summary s;
    wr_error e2;
    if (run_impacts(&d, t, &s, &e2) == WR_OK) {
      if (s.n_half > 0) t4 = s.half[0].quarter_period;
      if (s.n_half > 1) peak2 = s.half[1].theta_peak;
      if (s.n_impacts > 0) cor1 = s.impacts[0].cor;
    }
    wr_series_summary_free(&s);
    printf("%6d %-16s %8ld %10.1f %8ld %9ld %8ld %14.4f %9.5f %9.6f %10.7f %9.5f %8.2g\n",
           ns_all[k], form_label(&d), r.stats.neq, 1e3 * med, r.stats.steps, r.stats.res_evals, r.stats.jac_evals,
           1e6 * med / ((double)r.stats.steps * ns_all[k]),
           wr_table_at(t, 0, wr_table_col(t, "contact_length")), t4, peak2, cor1,
           r.stats.max_balance_error);
    fflush(stdout);
    wr_result_free(&r);
  }
  double w[50];
  for (int rep = 0; rep < repeat; ++rep) {
    wr_rigid_def rd = wr_model_rigid_def(&c.model, WR_RIGID_SRM);
    wr_table t;
    double t0 = now();
    wr_status st = wr_rigid_run(&rd, &t, &err);
    w[rep] = now() - t0;
    wr_table_free(&t);
    if (st != WR_OK) {
      cli_error(&err);
      return cli_exit_for(st);
    }
  }
  qsort(w, (size_t)repeat, sizeof *w, cmp_d);
  printf("SRM (nonlinear, CVODE): %.2f ms\n", 1e3 * w[repeat / 2]);
  return EXIT_OK;
}

/* System 2 with 0, 1 and 3 bending modes: the modes must keep the cost linear in N */
static int bench_modes(const char *case_path, const bench_opts *o, int repeat, int quick) {
  wr_case c;
  int lrc = load_bench_case(case_path, o, &c);
  if (lrc != EXIT_OK) return lrc;
  printf("winkrock bench: %s with 0, 1, 3 column modes; rtol %.1e; median of %d\n", c.model.name,
         c.model.solver.rtol, repeat);
  printf("%6s %6s %-16s %8s %10s %8s %14s %10s %10s\n", "modes", "N", "formulation", "unknowns",
         "wall [ms]", "steps", "us/step/spring", "T/4 [s]", "max bal");
  const int modes[3] = {0, 1, 3}, ns[2] = {64, 1024};
  int forms[3][2], nf = bench_forms(o, forms);
  for (int a = 0; a < 3; ++a)
    for (int bi = 0; bi < (quick ? 1 : 2); ++bi)
    for (int fi = 0; fi < nf; ++fi) {
      wr_model_def d = c.model;
      d.flex.modes = modes[a];
      d.pad.n_springs = ns[bi];
      d.solver.formulation = (wr_formulation)forms[fi][0];
      d.solver.tangential = (wr_tangential_element)forms[fi][1];
      wr_result r;
      double med, t4 = NAN;
      int rc = timed_runs(&d, repeat, &r, &med);
      if (rc != EXIT_OK) return rc;
      int ct = wr_table_col(&r.series, "theta");
      for (size_t i = 1; i < r.series.nrows && isnan(t4); ++i) {
        double x0 = wr_table_at(&r.series, i - 1, ct), x1 = wr_table_at(&r.series, i, ct);
        if (x0 * x1 < 0) {
          double ta = wr_table_at(&r.series, i - 1, 0), tb = wr_table_at(&r.series, i, 0);
          t4 = ta + (tb - ta) * x0 / (x0 - x1);
        }
      }
      printf("%6d %6d %-16s %8ld %10.1f %8ld %14.4f %10.6f %10.2g\n", modes[a], ns[bi],
             form_label(&d), r.stats.neq,
             1e3 * med, r.stats.steps, 1e6 * med / ((double)r.stats.steps * ns[bi]), t4,
             r.stats.max_balance_error);
      fflush(stdout);
      wr_result_free(&r);
    }
  return EXIT_OK;
}

/* ---- where the steps go ---------------------------------------------------
 * One run of the case (the first --springs N, default 64) written at 20 kHz
 * (IDA steps past the output times and interpolates, so the rate does not
 * change the steps), and the solver log read around each impact: steps in
 * the approach (10 ms to 0.5 ms before the crossing: the contact front
 * sweeping in), the pulse (+-0.5 ms: the impact force on the pad) and after
 * it (0.5 to 10 ms: ringing, the front sweeping out), with the pulse's peak
 * force and its width at half the peak.  docs/performance.md reads it. */
typedef struct log_reader {
  const wr_table *log;
  const double *t; /* its times: the series' output times */
  int c_steps, c_cf, c_ef;
} log_reader;

/* cumulative value of column `col` at the last output time <= t */
static double log_at(const log_reader *L, int col, double t) {
  size_t i = wr_first_after(L->t, L->log->nrows, t);
  return wr_table_at(L->log, i > 0 ? i - 1 : 0, col);
}

static int cmp_l(const void *a, const void *b) {
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

static int bench_anatomy(const char *case_path, const bench_opts *o) {
  wr_case c;
  wr_error err;
  int lrc = load_bench_case(case_path, o, &c);
  if (lrc != EXIT_OK) return lrc;
  wr_model_def d = c.model;
  if (o->nn) d.pad.n_springs = o->ns[0];
  d.solver.output_rate = 20000;
  wr_result r;
  double wall = 0.0;
  int rc = timed_runs(&d, 1, &r, &wall);
  if (rc != EXIT_OK) return rc;
  const wr_table *t = &r.series;
  size_t n = t->nrows;
  wr_series_summary s;
  double *tt = malloc(n * sizeof *tt), *fv = malloc(n * sizeof *fv);
  wr_status st = run_impacts(&d, t, &s, &err);
  if (st == WR_OK && (!tt || !fv)) st = wr_error_set(&err, WR_ERR_NOMEM, "", NAN, "out of memory");
  if (st != WR_OK) {
    cli_error(&err);
    free(tt), free(fv);
    wr_series_summary_free(&s);
    wr_result_free(&r);
    return cli_exit_for(st);
  }
  wr_table_column(t, 0, tt);
  wr_table_column(t, wr_table_col(t, "Fv"), fv);
  log_reader L = {&r.solver_log, tt, wr_table_col(&r.solver_log, "steps"),
                  wr_table_col(&r.solver_log, "conv_fails"), wr_table_col(&r.solver_log, "err_test_fails")};
  double W = d.body.mass * d.units.g;
  printf("winkrock bench --anatomy: %s, N = %d, rtol %.1e, %.3g s: %ld steps, %ld residuals, "
         "%ld Jacobians (%.0f ms with the 20 kHz output)\n",
         d.name, d.pad.n_springs, d.solver.rtol, d.solver.duration, r.stats.steps, r.stats.res_evals,
         r.stats.jac_evals, 1e3 * wall);
  printf("steps around each impact (approach -10..-0.5 ms, pulse +-0.5 ms, after +0.5..+10 ms);\n"
         "pulse: peak vertical base force / weight and its width at half the peak (50 us samples)\n");
  printf("%6s %9s %9s %7s %7s %7s %8s %11s %10s\n", "impact", "t [s]", "approach", "pulse",
         "after", "total", "conv/err", "peak Fv/W", "width [us]");
  long *per = malloc((s.n_impacts + 1) * sizeof *per);
  long near = 0;
  double prev_end = 0, span = 0; /* the time the windows cover */
  for (size_t i = 0; i < s.n_impacts && per; ++i) {
    double ti = s.impacts[i].t;
    /* windows clipped at t = 0 and half-way to the neighbouring impacts,
     * each boundary no earlier than the one before it */
    double c1 = ti + 10e-3;
    if (i + 1 < s.n_impacts) c1 = fmin(c1, 0.5 * (ti + s.impacts[i + 1].t));
    double a0 = fmax(ti - 10e-3, prev_end);
    double a1 = fmin(fmax(ti - 0.5e-3, a0), c1), b1 = fmin(fmax(ti + 0.5e-3, a1), c1);
    prev_end = c1;
    span += c1 - a0;
    long sa = (long)(log_at(&L, L.c_steps, a1) - log_at(&L, L.c_steps, a0));
    long sp = (long)(log_at(&L, L.c_steps, b1) - log_at(&L, L.c_steps, a1));
    long sf = (long)(log_at(&L, L.c_steps, c1) - log_at(&L, L.c_steps, b1));
    long cf = (long)(log_at(&L, L.c_cf, c1) - log_at(&L, L.c_cf, a0));
    long ef = (long)(log_at(&L, L.c_ef, c1) - log_at(&L, L.c_ef, a0));
    /* the pulse: peak of Fv within +-0.5 ms and the time it stays above half of it */
    double pk = 0, above = 0;
    size_t k0 = wr_first_at_or_after(tt, n, ti - 0.5e-3), k1 = wr_first_after(tt, n, ti + 0.5e-3);
    if (k0 < 1) k0 = 1;
    for (size_t k = k0; k < k1; ++k) pk = fmax(pk, fv[k]);
    for (size_t k = k0; k < k1; ++k)
      if (fv[k] >= 0.5 * pk) above += tt[k] - tt[k - 1];
    per[i] = sa + sp + sf;
    near += per[i];
    if (i < 6 || i + 1 == s.n_impacts)
      printf("%6zu %9.4f %9ld %7ld %7ld %7ld %4ld/%-3ld %11.1f %10.0f\n", i + 1, ti, sa, sp, sf,
             per[i], cf, ef, pk / W, 1e6 * above);
    else if (i == 6)
      printf("%6s\n", "...");
  }
  if (per && s.n_impacts > 0) {
    qsort(per, s.n_impacts, sizeof *per, cmp_l);
    printf("%zu impacts: %ld of the %ld steps (%.0f%%) lie within 10 ms of one; median %ld per "
           "impact; the other %.2f s of the run took %ld\n",
           s.n_impacts, near, r.stats.steps, 100.0 * near / (double)r.stats.steps,
           per[s.n_impacts / 2], r.t_end - span, r.stats.steps - near);
  }
  free(per);
  free(tt), free(fv);
  wr_series_summary_free(&s);
  wr_result_free(&r);
  return EXIT_OK;
}
