/* winkrock bench: the cost of the Winkler model as the spring count grows.
 * Prints medians over repeats (the machine is shared and noisy) of wall
 * time, IDA steps, residual and Jacobian evaluations, and wall time per step
 * per spring, plus the nonlinear SRM time for the same case. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"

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
} bench_opts;
static int bench_case(const char *case_path, const bench_opts *o, int repeat, int quick);
static int bench_modes(const char *case_path, int repeat, int quick);

int cli_bench(int argc, char **argv) {
  const char *case_path = NULL;
  bench_opts o = {NULL, NULL, {0}, 0};
  int repeat = 3, quick = 0, modes_only = 0;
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
    else {
      fprintf(stderr, "usage: winkrock bench [--case CASE] [--repeat R] [--spacing S] "
                      "[--integration point|cell] [--springs N1,N2,..] [--modes] [--quick]\n");
      return EXIT_USAGE;
    }
  }
  if (repeat < 1 || repeat > 50) repeat = 3;
  if (quick) repeat = 1;
  if (modes_only) return bench_modes(case_path ? case_path : "cases/system2_free_3pct_flexible.yaml", repeat, quick);
  if (case_path) return bench_case(case_path, &o, repeat, quick);
  /* the free-rocking case of issue 2 and the controlled-rocking case of issue 3 */
  int rc = bench_case("cases/system1_free_3pct.yaml", &o, repeat, quick);
  if (rc != EXIT_OK) return rc;
  printf("\n");
  rc = bench_case("cases/system1_cr_5p5kip_3pct.yaml", &o, repeat, quick);
  if (rc != EXIT_OK) return rc;
  printf("\n");
  return bench_modes("cases/system2_free_3pct_flexible.yaml", repeat, quick);
}

static int bench_case(const char *case_path, const bench_opts *o, int repeat, int quick) {
  const char *spacing = o->spacing;
  wr_case c;
  wr_error err;
  if (wr_case_load(case_path, &c, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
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
  const int ns_default[] = {16, 64, 256, 1024, 4096};
  const int *ns_all = o->nn ? o->ns : ns_default;
  int nn = o->nn ? o->nn : (quick ? 3 : 5);
  const char *spn[] = {"uniform", "cosine", "power"};
  printf("winkrock bench: %s, %.3g s, drift %.3g, rtol %.1e, output %g Hz, %s spacing, %s "
         "integration; median of %d\n",
         c.model.name, c.model.solver.duration, c.model.initial.drift, c.model.solver.rtol,
         c.model.solver.output_rate, spn[c.model.pad.spacing],
         c.model.pad.integration == WR_INTEGRATION_CELL ? "cell" : "point", repeat);
  printf("%6s %8s %10s %8s %9s %8s %14s %9s %9s %9s %9s %8s\n", "N", "unknowns", "wall [ms]",
         "steps", "residuals", "Jacobians", "us/step/spring", "a0 [L]", "T/4 [s]", "peak2", "COR1",
         "max bal");
  for (int k = 0; k < nn; ++k) {
    wr_model_def d = c.model;
    d.pad.n_springs = ns_all[k];
    double w[50];
    wr_result r;
    memset(&r, 0, sizeof r);
    double t4 = NAN;
    for (int rep = 0; rep < repeat; ++rep) {
      wr_model *m;
      double t0 = now();
      if (wr_model_create(&d, &m, &err) != WR_OK) {
        cli_error(&err);
        return cli_exit_for(err.status);
      }
      if (rep) wr_result_free(&r);
      wr_status st = wr_model_run(m, &r, &err);
      wr_model_destroy(m);
      w[rep] = now() - t0;
      if (st != WR_OK) {
        cli_error(&err);
        wr_result_free(&r);
        return cli_exit_for(st);
      }
    }
    /* the outputs whose convergence in N is reported: contact length at
     * release, first quarter period, second peak, first-impact COR */
    const wr_table *t = &r.series;
    size_t n = t->nrows;
    double *tt = malloc(n * sizeof *tt), *th = malloc(n * sizeof *th), *om = malloc(n * sizeof *om);
    double peak2 = NAN, cor1 = NAN;
    if (tt && th && om) {
      wr_table_column(t, 0, tt);
      wr_table_column(t, wr_table_col(t, "theta"), th);
      wr_table_column(t, wr_table_col(t, "theta_dot"), om);
      wr_series_summary s;
      wr_error e2;
      wr_rigid_props p = wr_body_rigid_props(&d.body, d.units.g);
      if (wr_series_impacts(tt, th, om, n, p.I_o, 0.01 * fabs(d.initial.drift), &s, &e2) == WR_OK) {
        if (s.n_half > 0) t4 = s.half[0].quarter_period;
        if (s.n_half > 1) peak2 = s.half[1].theta_peak;
        if (s.n_impacts > 0) cor1 = s.impacts[0].cor;
        wr_series_summary_free(&s);
      }
    }
    free(tt);
    free(th);
    free(om);
    qsort(w, (size_t)repeat, sizeof *w, cmp_d);
    double med = w[repeat / 2];
    printf("%6d %8ld %10.1f %8ld %9ld %8ld %14.4f %9.5f %9.6f %9.6f %9.5f %8.2g\n", ns_all[k],
           r.stats.neq, 1e3 * med, r.stats.steps, r.stats.res_evals, r.stats.jac_evals,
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
static int bench_modes(const char *case_path, int repeat, int quick) {
  wr_case c;
  wr_error err;
  if (wr_case_load(case_path, &c, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
  }
  printf("winkrock bench: %s with 0, 1, 3 column modes; median of %d\n", c.model.name, repeat);
  printf("%6s %6s %8s %10s %8s %14s %9s %10s\n", "modes", "N", "unknowns", "wall [ms]", "steps",
         "us/step/spring", "T/4 [s]", "max bal");
  const int modes[3] = {0, 1, 3}, ns[2] = {64, 1024};
  for (int a = 0; a < 3; ++a)
    for (int bi = 0; bi < (quick ? 1 : 2); ++bi) {
      wr_model_def d = c.model;
      d.flex.modes = modes[a];
      d.pad.n_springs = ns[bi];
      double w[50];
      wr_result r;
      memset(&r, 0, sizeof r);
      for (int rep = 0; rep < repeat; ++rep) {
        wr_model *m;
        double t0 = now();
        if (wr_model_create(&d, &m, &err) != WR_OK) {
          cli_error(&err);
          return cli_exit_for(err.status);
        }
        if (rep) wr_result_free(&r);
        wr_status st = wr_model_run(m, &r, &err);
        wr_model_destroy(m);
        w[rep] = now() - t0;
        if (st != WR_OK) {
          cli_error(&err);
          wr_result_free(&r);
          return cli_exit_for(st);
        }
      }
      qsort(w, (size_t)repeat, sizeof *w, cmp_d);
      double med = w[repeat / 2], t4 = NAN;
      int ct = wr_table_col(&r.series, "theta");
      for (size_t i = 1; i < r.series.nrows && isnan(t4); ++i) {
        double x0 = wr_table_at(&r.series, i - 1, ct), x1 = wr_table_at(&r.series, i, ct);
        if (x0 * x1 < 0) {
          double ta = wr_table_at(&r.series, i - 1, 0), tb = wr_table_at(&r.series, i, 0);
          t4 = ta + (tb - ta) * x0 / (x0 - x1);
        }
      }
      printf("%6d %6d %8ld %10.1f %8ld %14.4f %9.5f %10.2g\n", modes[a], ns[bi], r.stats.neq,
             1e3 * med, r.stats.steps, 1e6 * med / ((double)r.stats.steps * ns[bi]), t4,
             r.stats.max_balance_error);
      fflush(stdout);
      wr_result_free(&r);
    }
  return EXIT_OK;
}
