/* winkrock: command-line front end.  The library computes; this file reads
 * arguments, calls it, prints and writes files. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "wr_paths.h"

extern char **environ;

static const char *usage_text =
    "usage: winkrock COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  run CASE      simulate one case; writes series, impacts and half cycles as CSV\n"
    "  compare CASE  Winkler model and the rigid models side by side (one command)\n"
    "  info CASE     derived body and pad properties (Table 3-1 quantities)\n"
    "  pushover CASE quasi-static drift (jack at the top): moment, neutral axis, tendon, r_PT\n"
    "                [--max D] [--steps N] [--cyclic] [--out DIR] [--plot]\n"
    "  predict CASE...  r_PT and T/4 of the Winkler model next to SRM-CR (tendon cases)\n"
    "                [--out DIR] [--plot]\n"
    "  modes CASE    fixed-base bending frequencies and shapes of the column [--modes N]\n"
    "  spectrum CASE overturning spectra under pulses (docs/ground.md) [--model winkler|srm|srm-linear|both]\n"
    "                [--pulse one-sine|one-cosine|ricker|mavroeidis-papageorgiou] [--freq LO:HI:N]\n"
    "                [--accel LO:HI:N] [--jobs N]\n"
    "  sweep SPEC    an ensemble (models x records x scales x vary: a grid or a Latin hypercube) on\n"
    "                the cores, or on MPI ranks under mpirun (-DWR_MPI=ON); runs.csv row by row\n"
    "                (docs/sweep.md) [--jobs N] [--out DIR] [--resume] [--keep-series]\n"
    "  bench         cost of System 1 at 3% drift for N = 16 ... 4096 springs\n"
    "                (bench [--springs 16,64] [--integration point|cell] [--repeat R] [--case CASE]\n"
    "                [--rtol R]; bench --anatomy: where the steps go, around each impact)\n"
    "\n"
    "measured records (docs/measured.md):\n"
    "  analyze DATA [--case CASE] [--units U]  impacts, COR, dK, peaks, T/4, base forces (Eq 3-17..3-19),\n"
    "                s1, s2 and the COR of Eq 3-23, xi (Eq 2-17), neutral axis from LEDs\n"
    "  fit CASE DATA --free p1[=lo:hi],p2,...   fit parameters (nlopt) [--global N] [--max-runs N]\n"
    "  diagnose CASE DATA [--free ...] [--max-effects K] [--search K] [--effects p1,p2] [--plot]\n"
    "                fit, read the residual, try the catalogue of effects (each at the starts its\n"
    "                evidence implies; the K best by them and those the evidence points to searched:\n"
    "                default 5, 0 all; --effects: only the entries freeing these parameters), keep\n"
    "                what the BIC and held-out halves support [--no-window-scan: no search for the\n"
    "                pad's basins on the record's first third] [--no-window-stage: no fit of each\n"
    "                entry the evidence points to on the first third before the whole record]\n"
    "                [--release-fixed-point: fit and diagnose release the model at the offset each\n"
    "                run profiles (rerun until they agree), not at the best so far; --max-runs then\n"
    "                counts evaluations, each up to 4 runs] [--no-damping-profile: the declared fit\n"
    "                not searched from the best of a fine ladder of pad damping levels at the\n"
    "                declared modulus (the default searches from it)] [--refine-ladder: each refined candidate also searched from a coarse\n"
    "                ladder of pad damping levels at the declared modulus]\n"
    "  synth CASE --out FILE.csv [--set p=v] [--rate HZ] [--noise RAD] [--offset RAD] [--pre S]\n"
    "                a record sampled from the model (tests, studies) [--seed N] [--top]\n"
    "  model options: --springs N, --duration S, --rtol R, --formulation F (full, condensed,\n"
    "                condensed-lumped: solver.formulation, docs/condensed.md), --set p=v (the\n"
    "                case's parameter p at v: synth, fit, diagnose; not sensor.* or release.t0)\n"
    "  record options: --time/--theta/--top-column/--tendon COL, --no-release, --no-offset,\n"
    "                --sg-window M, --sg-order P, --no-channels\n"
    "  parameters: pad.modulus pad.damping_ratio pad.friction pad.inclination pad.left_factor\n"
    "                pad.right_factor body.cg_x body.rayleigh_alpha\n"
    "                body.falling_damping tendons.ea tendons.prestress flexible.ei_factor\n"
    "                flexible.damping attached.frequency attached.damping sensor.offset\n"
    "                sensor.drift release.t0\n"
    "\n"
    "options (run, compare):\n"
    "  --model M     winkler (default), srm, srm-linear, mfrm, srm-cr, srm-cr-linear,\n"
    "                srm-cr-rpt, srm-cr-scor   [run only]\n"
    "  --out DIR     output folder (default out/NAME)\n"
    "  --springs N   override pad.springs\n"
    "  --duration S  override solver.duration [s]\n"
    "  --rtol R      override solver.rtol\n"
    "  --formulation F  full (spring forces as unknowns), condensed (forces from the state),\n"
    "                condensed-lumped (and one base tangential element): solver.formulation\n"
    "  --quiet       no summary on stdout\n"
    "  --plot        after writing the CSVs, draw the figures (plots/wrplot: Python 3 with\n"
    "                matplotlib and numpy) into the output folder [run, compare, pushover, predict]\n"
    "\n"
    "exit status: 0 ok, 1 usage, 2 bad input, 3 solver failure (partial series kept),\n"
    "             4 the body overturned (series up to then kept), 5 file error,\n"
    "             6 finished, but the energy balance error exceeds solver.balance_tolerance,\n"
    "             7 --plot: the outputs were written but the figures were not,\n"
    "             8 interrupted (SIGINT/SIGTERM): the rows up to then were written\n";

int cli_exit_for(wr_status st) {
  switch (st) {
  case WR_OK: return EXIT_OK;
  case WR_OVERTURNED: return EXIT_OVERTURN;
  case WR_INTERRUPTED: return EXIT_INTERRUPTED;
  case WR_ERR_INPUT:
  case WR_ERR_CASE:
  case WR_ERR_STATIC:
  case WR_ERR_DATA: return EXIT_INPUT;
  case WR_ERR_IO: return EXIT_IO;
  case WR_ERR_SOLVER:
  case WR_ERR_NOMEM: return EXIT_SOLVER;
  }
  return EXIT_SOLVER;
}

void cli_error(const wr_error *err) {
  fprintf(stderr, "winkrock: %s: %s", err->status > 0 ? "stopped" : "error",
          err->message);
  if (err->field[0]) fprintf(stderr, " [field: %s]", err->field);
  fputc('\n', stderr);
}

int cli_plot(const char *const *args, const char *outdir) {
  const char *dir = getenv("WR_PLOTS_DIR");
  if (!dir || !dir[0]) dir = WR_PLOTS_DIR;
  char launcher[1200];
  snprintf(launcher, sizeof launcher, "%s/wrplot", dir);
  if (access(launcher, R_OK) != 0) {
    fprintf(stderr, "winkrock: --plot: no plots launcher at '%s' (set WR_PLOTS_DIR to the source "
                    "tree's plots/ folder); the outputs in %s are written\n", launcher, outdir);
    return EXIT_PLOT;
  }
  /* bash LAUNCHER ARGS...: the arguments go as they are, no shell quoting */
  const char *argv[16];
  int n = 0;
  argv[n++] = "bash";
  argv[n++] = launcher;
  for (int i = 0; args[i] && n < 15; ++i) argv[n++] = args[i];
  argv[n] = NULL;
  fflush(stdout);
  fflush(stderr);
  pid_t pid;
  int rc = posix_spawnp(&pid, "bash", NULL, NULL, (char *const *)argv, environ);
  if (rc != 0) {
    fprintf(stderr, "winkrock: --plot: cannot start bash for %s: %s; the outputs in %s are written\n",
            launcher, strerror(rc), outdir);
    return EXIT_PLOT;
  }
  int status;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      fprintf(stderr, "winkrock: --plot: waitpid: %s\n", strerror(errno));
      return EXIT_PLOT;
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
  /* the launcher said why (status 3: no Python 3 with matplotlib and numpy) */
  fprintf(stderr, "winkrock: --plot: no figures made (wrplot status %d); the outputs in %s are written\n",
          WIFEXITED(status) ? WEXITSTATUS(status) : -1, outdir);
  return EXIT_PLOT;
}

int cli_mkdirs(const char *path) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; ++p) {
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      *p = '/';
    }
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
  return 0;
}

typedef struct opts {
  const char *case_path, *model, *out;
  int springs, quiet, plot;
  int formulation;   /* -1: the case's; else WR_FORMULATION_* */
  int tangential;    /* -1: the case's; else WR_TANGENTIAL_* */
  double duration, rtol;
} opts;

/* --formulation full | condensed | condensed-lumped */
int cli_parse_formulation(const char *v, int *form, int *tang) {
  if (!strcmp(v, "full")) { *form = WR_FORMULATION_FULL; *tang = WR_TANGENTIAL_SPRINGS; return 0; }
  if (!strcmp(v, "condensed")) { *form = WR_FORMULATION_CONDENSED; *tang = WR_TANGENTIAL_SPRINGS; return 0; }
  if (!strcmp(v, "condensed-lumped")) { *form = WR_FORMULATION_CONDENSED; *tang = WR_TANGENTIAL_LUMPED; return 0; }
  fprintf(stderr, "winkrock: --formulation must be full, condensed or condensed-lumped, got '%s'\n", v);
  return -1;
}

static int parse_opts(int argc, char **argv, opts *o) {
  memset(o, 0, sizeof *o);
  o->model = "winkler";
  o->duration = NAN;
  o->rtol = NAN;
  o->formulation = o->tangential = -1;
  for (int i = 2; i < argc; ++i) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--quiet")) { o->quiet = 1; continue; }
    if (!strcmp(a, "--plot")) { o->plot = 1; continue; }
    if (a[0] == '-' && a[1] == '-') {
      if (!v) { fprintf(stderr, "winkrock: option %s needs a value\n", a); return -1; }
      char *end;
      if (!strcmp(a, "--model")) o->model = v;
      else if (!strcmp(a, "--out")) {
        if (!*v || strlen(v) > 1000) {
          fprintf(stderr, "winkrock: --out needs a folder name of 1 to 1000 characters\n");
          return -1;
        }
        o->out = v;
      }
      else if (!strcmp(a, "--formulation")) {
        if (cli_parse_formulation(v, &o->formulation, &o->tangential)) return -1;
      }
      else if (!strcmp(a, "--springs")) {
        long n = strtol(v, &end, 10);
        if (*end || n < 2 || n > 1000000) { fprintf(stderr, "winkrock: --springs needs a whole number >= 2, got '%s'\n", v); return -1; }
        o->springs = (int)n;
      } else if (!strcmp(a, "--duration") || !strcmp(a, "--rtol")) {
        double x = strtod(v, &end);
        if (*end || !isfinite(x) || x <= 0) { fprintf(stderr, "winkrock: %s needs a positive number, got '%s'\n", a, v); return -1; }
        if (a[2] == 'd') o->duration = x; else o->rtol = x;
      } else { fprintf(stderr, "winkrock: unknown option %s\n", a); return -1; }
      ++i;
      continue;
    }
    if (o->case_path) { fprintf(stderr, "winkrock: unexpected argument '%s'\n", a); return -1; }
    o->case_path = a;
  }
  if (!o->case_path) { fprintf(stderr, "winkrock: missing CASE file\n"); return -1; }
  return 0;
}

static int load_case(const opts *o, wr_case *c) {
  wr_error err;
  if (wr_case_load(o->case_path, c, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
  }
  if (o->springs) c->model.pad.n_springs = o->springs;
  if (isfinite(o->duration)) c->model.solver.duration = o->duration;
  if (isfinite(o->rtol)) c->model.solver.rtol = o->rtol;
  if (o->formulation >= 0) {
    c->model.solver.formulation = (wr_formulation)o->formulation;
    c->model.solver.tangential = (wr_tangential_element)o->tangential;
  }
  if (!c->model.name[0]) snprintf(c->model.name, sizeof c->model.name, "case");
  return 0;
}

static void out_dir(const opts *o, const wr_case *c, char *dir, size_t n) {
  if (o->out) snprintf(dir, n, "%s", o->out);
  else snprintf(dir, n, "out/%s", c->model.name);
}

/* ---- analysis of a series: impacts and half cycles ---------------------- */
typedef struct analysed {
  wr_series_summary s;
  int ok;
  /* from the series' energy and base-force columns (NaN without them):
   * E_total at each half cycle's peak, and the time every spring is open
   * (Fv <= 0) from each impact to the next peak (a bounce) */
  double *e_peak, *flight;
} analysed;

static void analysed_free(analysed *a) {
  wr_series_summary_free(&a->s);
  free(a->e_peak);
  free(a->flight);
  a->e_peak = a->flight = NULL;
}

/* the energy at the peaks and the flights after the impacts (see analysed) */
static void energy_and_flight(const wr_table *t, analysed *a) {
  int ce = wr_table_col(t, "E_total"), cf = wr_table_col(t, "Fv");
  size_t n = t->nrows, nh = a->s.n_half, ni = a->s.n_impacts;
  a->e_peak = malloc((nh + 1) * sizeof *a->e_peak);
  a->flight = malloc((ni + 1) * sizeof *a->flight);
  if (!a->e_peak || !a->flight) { /* both or neither: the writers read whichever is set */
    free(a->e_peak);
    free(a->flight);
    a->e_peak = a->flight = NULL;
    return;
  }
  size_t j = 0;
  for (size_t i = 0; i < nh; ++i) {
    a->e_peak[i] = NAN;
    if (ce < 0) continue;
    while (j + 1 < n && wr_table_at(t, j + 1, 0) <= a->s.half[i].t_peak) ++j;
    size_t k = (j + 1 < n && fabs(wr_table_at(t, j + 1, 0) - a->s.half[i].t_peak) <
                                 fabs(wr_table_at(t, j, 0) - a->s.half[i].t_peak)) ? j + 1 : j;
    a->e_peak[i] = wr_table_at(t, k, ce);
  }
  for (size_t i = 0; i < ni; ++i) {
    a->flight[i] = NAN;
    if (cf < 0) continue;
    double t0 = a->s.impacts[i].t, t1 = i + 1 < nh ? a->s.half[i + 1].t_peak : INFINITY, fl = 0;
    for (size_t r = 1; r < n; ++r) {
      double ta = wr_table_at(t, r - 1, 0), tb = wr_table_at(t, r, 0);
      if (ta < t0 || tb > t1) continue;
      if (wr_table_at(t, r - 1, cf) <= 0 && wr_table_at(t, r, cf) <= 0) fl += tb - ta;
    }
    a->flight[i] = fl;
  }
}

/* impacts of a model's output: velocities extrapolated from outside the
 * impact (wr_series_impacts_fitted, windows from the case's pad) */
static analysed analyse(const wr_table *t, const wr_model_def *d, double I_o, double theta0,
                        wr_error *err) {
  analysed a;
  memset(&a, 0, sizeof a);
  if (t->nrows < 3 || wr_table_col(t, "theta") < 0) return a;
  a.ok = cli_impacts(t, d, I_o, cli_theta_floor(t, theta0), &a.s, err) == WR_OK;
  if (a.ok) energy_and_flight(t, &a);
  return a;
}

static int write_analysis(const analysed *a, const char *dir, const char *model, const wr_units *u,
                          wr_error *err) {
  char path[1200];
  wr_table t;
  wr_table_init(&t);
  wr_table_add_col(&t, "t", "s");
  wr_table_add_col(&t, "theta_dot_approach", "rad/s");
  wr_table_add_col(&t, "theta_dot_depart", "rad/s");
  wr_table_add_col(&t, "cor", "1");
  wr_table_add_col(&t, "dK", u->energy);
  wr_table_add_col(&t, "flight", "s");
  for (size_t i = 0; i < a->s.n_impacts; ++i) {
    const wr_impact *m = &a->s.impacts[i];
    double row[6] = {m->t, m->theta_dot_approach, m->theta_dot_depart, m->cor, m->dK,
                     a->flight ? a->flight[i] : NAN};
    wr_table_push(&t, row);
  }
  snprintf(path, sizeof path, "%s/%s_impacts.csv", dir, model);
  wr_status st = wr_table_write_csv(&t, path, err);
  wr_table_free(&t);
  if (st != WR_OK) return -1;
  wr_table_init(&t);
  wr_table_add_col(&t, "t_peak", "s");
  wr_table_add_col(&t, "theta_peak", "rad");
  wr_table_add_col(&t, "t_zero", "s");
  wr_table_add_col(&t, "quarter_period", "s");
  wr_table_add_col(&t, "E_peak", u->energy);
  wr_table_add_col(&t, "E_ratio", "1");
  for (size_t i = 0; i < a->s.n_half; ++i) {
    const wr_half_cycle *h = &a->s.half[i];
    double e = a->e_peak ? a->e_peak[i] : NAN, ep = i > 0 && a->e_peak ? a->e_peak[i - 1] : NAN;
    double row[6] = {h->t_peak, h->theta_peak, h->t_zero, h->quarter_period, e, e / ep};
    wr_table_push(&t, row);
  }
  snprintf(path, sizeof path, "%s/%s_half_cycles.csv", dir, model);
  st = wr_table_write_csv(&t, path, err);
  wr_table_free(&t);
  return st == WR_OK ? 0 : -1;
}

static void print_props(const wr_case *c) {
  const wr_model_def *d = &c->model;
  const wr_units *u = &d->units;
  wr_rigid_props p = wr_body_rigid_props(&d->body, u->g);
  printf("case    %s%s%s\n", d->name, c->source[0] ? " - " : "", c->source);
  printf("units   %s (g = %.6g %s/s^2)\n", u->system == WR_UNITS_KIP_IN_S ? "kip-in-s" : "N-m-s",
         u->g, u->length);
  printf("body    M = %.5g %s   I_o = %.5g %s   R = %.5g %s   alpha = %.4f rad   Xcg = %.4g %s\n",
         p.mass, u->mass, p.I_o, u->inertia, p.R, u->length, p.alpha, p.cg_height, u->length);
  printf("        COR (Eq 2-15) = %.4f   p (Eq 2-11) = %.4f 1/s   I_cg = %.5g\n", p.cor_housner, p.p,
         d->body.inertia_cg);
  double depth = d->pad.depth > 0 ? d->pad.depth : d->body.depth;
  double kw = d->pad.modulus * depth / d->pad.thickness, B = 2 * d->body.half_width;
  double W = p.mass * u->g * cos(d->pad.inclination);
  double wv = sqrt(kw * B / p.mass);
  const char *law[] = {"none", "Kelvin-Voigt", "Hunt-Crossley"};
  const char *sp[] = {"uniform", "cosine", "power"};
  printf("pad     k_w = %.5g %s/%s^2, N = %d (%s, %s), dashpot %s zeta = %.3g, mu = %.3g, beta = %.4g rad\n",
         kw, u->force, u->length, d->pad.n_springs, sp[d->pad.spacing],
         d->pad.integration == WR_INTEGRATION_CELL ? "cells" : "point springs", law[d->pad.law],
         d->pad.damping_ratio, d->pad.friction, d->pad.inclination);
  printf("        vertical pad mode T_v = %.4g ms, static penetration %.3g %s, uplift at %.3g rad\n",
         2000 * M_PI / wv, W / (kw * B), u->length, 2 * W / (kw * B * B));
  if (d->pad.compliance_modulus > 0) {
    const wr_pad_def *pd = &d->pad;
    double ef = pd->foundation_modulus > 0 ? pd->foundation_modulus : pd->compliance_modulus;
    double nf = pd->foundation_poisson >= 0 ? pd->foundation_poisson : pd->compliance_poisson;
    printf("        compliance: toe E = %.5g %s (nu %.3g, R = %.4g %s), foundation E = %.5g %s (nu %.3g, R = %.4g "
           "%s); the line above is the pad's alone (docs/compliance.md)\n",
           pd->compliance_modulus, u->stress, pd->compliance_poisson, B, u->length, ef, u->stress, nf,
           pd->foundation_depth, u->length);
  }
}

/* the peak contact stress of the run against the pad's strength (pad.strength) */
static void print_contact_stress(const wr_model_def *d, const wr_result *r) {
  const wr_units *u = &d->units;
  const wr_table *t = &r->series;
  double fs = d->pad.strength, sp = r->stats.peak_stress;
  printf("stress  peak contact stress %.4g %s at t = %.4f s", sp, u->stress, r->stats.peak_stress_t);
  if (fs > 0) printf(" (%.2f x pad.strength %.4g %s)", sp / fs, fs, u->stress);
  printf("\n");
  if (d->pad.plastic && t->nrows) {
    size_t L = t->nrows - 1;
    printf("        plastic pad: permanent set %.4g %s at the end, yielding dissipated %.4g %s\n",
           r->stats.max_set, u->length, wr_table_at(t, L, wr_table_col(t, "D_pad_plastic")), u->energy);
  } else if (fs > 0 && sp > fs) {
    fprintf(stderr,
            "warning: the peak contact stress %.4g %s (t = %.4f s) is %.2f x the pad's strength %.4g %s: "
            "the elastic pad carries a stress the pad cannot (set pad.plastic: true to cap it)\n",
            sp, u->stress, r->stats.peak_stress_t, sp / fs, fs, u->stress);
  }
}

static void print_summary(const wr_case *c, const wr_result *r, const analysed *a, const char *dir) {
  const wr_model_def *d = &c->model;
  const wr_units *u = &d->units;
  print_props(c);
  const wr_table *t = &r->series;
  int ccl = wr_table_col(t, "contact_length");
  printf("release theta0 = %.4f rad (drift %.2f%%), contact length %.4g %s\n", d->initial.drift,
         100 * d->initial.drift, t->nrows ? wr_table_at(t, 0, ccl) : NAN, u->length);
  const char *ord[] = {"AMD", "COLAMD", "natural"};
  printf("solver  IDAS + KLU (%s): %ld unknowns, %ld non-zeros; %ld steps, %ld residuals, %ld "
         "Jacobians; %.3f s\n",
         ord[d->solver.klu_ordering], r->stats.neq, r->stats.nnz, r->stats.steps,
         r->stats.res_evals, r->stats.jac_evals, r->stats.wall_seconds);
  printf("        %ld Newton iterations, %ld error-test failures, %ld convergence failures\n",
         r->stats.nonlin_iters, r->stats.err_test_fails, r->stats.conv_fails);
  if (t->nrows) {
    size_t L = t->nrows - 1;
    printf("energy  released %.5g %s; dissipated by t = %.3g s: pad %.4g, tangential %.4g, body %.4g\n",
           r->stats.energy_released, u->energy, wr_table_at(t, L, 0),
           wr_table_at(t, L, wr_table_col(t, "D_pad")), wr_table_at(t, L, wr_table_col(t, "D_friction")),
           wr_table_at(t, L, wr_table_col(t, "D_body")));
    int gm = d->ground.h.kind != WR_MOTION_NONE || d->ground.v.kind != WR_MOTION_NONE;
    if (gm)
      printf("        ground motion: input work %.5g %s at the end\n",
             wr_table_at(t, L, wr_table_col(t, "W_input")), u->energy);
    printf("        max balance error %.3g of the %s%s%s\n", r->stats.max_balance_error,
           gm ? "larger of the released energy and the input work" : "released energy",
           !gm && r->stats.energy_ref > fabs(r->stats.energy_released)
               ? " (floored at the weight times one position tolerance)" : "",
           r->stats.max_balance_error > 1e-3 ? "  ** LARGE: tighten solver.rtol **" : " (ok)");
    print_contact_stress(d, r);
  }
  if (a->ok) {
    printf("\n half  t_peak [s]  theta_peak [rad]  T/4 [s]   |  impact  t [s]   approach [rad/s]  depart [rad/s]  COR     dK [%s]\n", u->energy);
    size_t rows = a->s.n_half > a->s.n_impacts ? a->s.n_half : a->s.n_impacts;
    if (rows > 12) rows = 12;
    for (size_t i = 0; i < rows; ++i) {
      if (i < a->s.n_half) {
        const wr_half_cycle *h = &a->s.half[i];
        printf(" %4zu  %10.4f  %16.5f  %7.4f   |", i + 1, h->t_peak, h->theta_peak, h->quarter_period);
      } else {
        printf(" %4s  %10s  %16s  %7s   |", "", "", "", "");
      }
      if (i < a->s.n_impacts) {
        const wr_impact *m = &a->s.impacts[i];
        printf("  %6zu  %7.4f  %16.5f  %14.5f  %6.4f  %.4g\n", i + 1, m->t, m->theta_dot_approach,
               m->theta_dot_depart, m->cor, m->dK);
      } else {
        printf("\n");
      }
    }
    printf(" (%zu half cycles, %zu impacts in all)\n", a->s.n_half, a->s.n_impacts);
    double fl_max = 0;
    size_t fl_n = 0;
    for (size_t i = 0; a->flight && i < a->s.n_impacts; ++i)
      if (a->flight[i] > 0) fl_max = fmax(fl_max, a->flight[i]), ++fl_n;
    if (fl_n > 0)
      printf(" the body flew after %zu impact(s) (every spring open, up to %.1f ms): their COR, fitted in the\n"
             " flight, is not the energy lost; read E_ratio in the half cycles' CSV (the energy at a peak over\n"
             " the one before)\n",
             fl_n, 1e3 * fl_max);
  }
  printf("\nwrote %s/winkler_series.csv, winkler_impacts.csv, winkler_half_cycles.csv, winkler_solver.csv\n", dir);
}

/* Create and run the Winkler model.  Returns -1 (after printing) when the
 * definition is rejected; otherwise 0 with *st the run's status. */
static int run_winkler(const wr_model_def *d, wr_result *r, wr_status *st, wr_error *err) {
  wr_model *m;
  *st = wr_model_create(d, &m, err);
  if (*st != WR_OK) {
    cli_error(err);
    return -1;
  }
  *st = wr_model_run(m, r, err);
  wr_model_destroy(m);
  return 0;
}

/* the drift r_PT is read at when a run starts upright (under a ground motion):
 * 1%, the smallest release drift of the thesis's controlled-rocking tests */
#define RPT_REST_DRIFT 0.01

/* r_PT of the Winkler model at the initial drift (static, jack-held), or at
 * RPT_REST_DRIFT for a run from the upright rest (r_PT is 0/0 at theta = 0) */
static double winkler_static_rpt(const wr_model_def *d) {
  wr_model *m;
  wr_error err;
  double rpt = NAN, th = d->initial.drift != 0 ? d->initial.drift : RPT_REST_DRIFT;
  if (d->n_tendons == 0 || wr_model_create(d, &m, &err) != WR_OK) return NAN;
  wr_table t;
  if (wr_model_pushover(m, &th, 1, &t, &err) == WR_OK && t.nrows == 1)
    rpt = wr_table_at(&t, 0, wr_table_col(&t, "r_pt"));
  wr_table_free(&t);
  wr_model_destroy(m);
  return rpt;
}

/* the rigid models by name, from a case */
static int rigid_model_def(const wr_model_def *d, const char *name, wr_rigid_def *rd) {
  if (!strcmp(name, "srm")) *rd = wr_model_rigid_def(d, WR_RIGID_SRM);
  else if (!strcmp(name, "srm-linear")) *rd = wr_model_rigid_def(d, WR_RIGID_SRM_LINEAR);
  else if (!strcmp(name, "mfrm")) *rd = wr_model_rigid_def(d, WR_RIGID_MFRM);
  else if (!strcmp(name, "srm-cr")) *rd = wr_model_rigid_def(d, WR_RIGID_SRM_CR);
  else if (!strcmp(name, "srm-cr-linear")) *rd = wr_model_rigid_def(d, WR_RIGID_SRM_CR_LINEAR);
  else if (!strcmp(name, "srm-cr-rpt")) {
    *rd = wr_model_rigid_def(d, WR_RIGID_SRM_CR);
    rd->r_pt = d->r_pt > 0 ? d->r_pt : winkler_static_rpt(d);
  } else if (!strcmp(name, "srm-cr-scor")) {
    *rd = wr_model_rigid_def(d, WR_RIGID_SRM_CR);
    rd->simplified_cor = 1;
    rd->cor = -1;
  } else
    return -1;
  return 0;
}

/* the case's ground motion into a rigid model's definition: its samples read
 * into gm/buf (the caller frees buf[0], buf[1]); 0, or -1 after printing */
static int rigid_ground(const wr_model_def *d, wr_rigid_def *rd, wr_motion_def gm[2], double *buf[2]) {
  buf[0] = buf[1] = NULL;
  wr_error e;
  if (wr_motion_load(&d->ground.h, "ground.horizontal", &gm[0], &buf[0], &e) != WR_OK ||
      wr_motion_load(&d->ground.v, "ground.vertical", &gm[1], &buf[1], &e) != WR_OK) {
    free(buf[0]);
    buf[0] = NULL;
    cli_error(&e);
    return -1;
  }
  rd->ground_h = gm[0].kind != WR_MOTION_NONE ? &gm[0] : NULL;
  rd->ground_v = gm[1].kind != WR_MOTION_NONE ? &gm[1] : NULL;
  return 0;
}

/* --plot after a command: its exit status unless the run was clean and the
 * figures failed (EXIT_PLOT).  FIGURE and INPUT are wrplot's arguments. */
static int with_plot(int code, int plot, const char *figure, const char *input, const char *outdir) {
  if (!plot) return code;
  const char *args[] = {figure, input, NULL};
  int rc = cli_plot(args, outdir);
  return code != EXIT_OK ? code : rc;
}

static int cmd_run(int argc, char **argv) {
  opts o;
  if (parse_opts(argc, argv, &o) != 0) return EXIT_USAGE;
  wr_case c;
  int rc = load_case(&o, &c);
  if (rc) return rc;
  char dir[1024];
  out_dir(&o, &c, dir, sizeof dir);
  if ((rc = cli_out_begin(dir, o.case_path)) != 0) return rc;
  wr_error err, werr;
  wr_status st;
  wr_table series;
  wr_rigid_props p = wr_body_rigid_props(&c.model.body, c.model.units.g);
  const char *mname = o.model;
  wr_result r;
  memset(&r, 0, sizeof r);
  if (!strcmp(o.model, "winkler")) {
    if (run_winkler(&c.model, &r, &st, &err) != 0) return cli_exit_for(st);
    series = r.series;
  } else {
    wr_rigid_def rd;
    if (rigid_model_def(&c.model, o.model, &rd) != 0) {
      fprintf(stderr, "winkrock: unknown model '%s' (winkler, srm, srm-linear, mfrm, srm-cr, "
                      "srm-cr-linear, srm-cr-rpt, srm-cr-scor)\n", o.model);
      return EXIT_USAGE;
    }
    wr_motion_def gm[2];
    double *gbuf[2];
    if (rigid_ground(&c.model, &rd, gm, gbuf) != 0) return EXIT_IO;
    st = wr_rigid_run(&rd, &series, &err);
    free(gbuf[0]);
    free(gbuf[1]);
  }
  char path[1200];
  snprintf(path, sizeof path, "%s/%s_series.csv", dir, mname);
  if (wr_table_write_csv(&series, path, &werr) != WR_OK) {
    cli_error(&werr);
    wr_table_free(&series);
    wr_table_free(&r.solver_log);
    return EXIT_IO;
  }
  if (!strcmp(o.model, "winkler")) {
    /* IDA's counters at each output time: where the run spent its steps */
    char lpath[1200];
    snprintf(lpath, sizeof lpath, "%s/winkler_solver.csv", dir);
    wr_status lst = wr_table_write_csv(&r.solver_log, lpath, &werr);
    wr_table_free(&r.solver_log);
    if (lst != WR_OK) {
      cli_error(&werr);
      wr_table_free(&series);
      return EXIT_IO;
    }
  }
  wr_error aerr;
  analysed a = analyse(&series, &c.model, p.I_o, c.model.initial.drift, &aerr);
  if (a.ok && write_analysis(&a, dir, mname, &c.model.units, &werr) != 0) {
    cli_error(&werr);
    return EXIT_IO;
  }
  if (!o.quiet) {
    if (!strcmp(o.model, "winkler")) {
      print_summary(&c, &r, &a, dir);
    } else {
      print_props(&c);
      printf("model   %s: %zu rows, %zu impacts; wrote %s/%s_series.csv\n", mname, series.nrows,
             a.s.n_impacts, dir, mname);
    }
  }
  if (st != WR_OK) {
    cli_error(&err);
    fprintf(stderr, "winkrock: the %zu rows computed up to t = %.6g s were written to %s\n",
            series.nrows, series.nrows ? wr_table_at(&series, series.nrows - 1, 0) : 0.0, path);
  }
  analysed_free(&a);
  wr_table_free(&series);
  if (st == WR_OK && !strcmp(o.model, "winkler") &&
      r.stats.max_balance_error > c.model.solver.balance_tolerance) {
    fprintf(stderr,
            "winkrock: warning: energy balance error %.3g of the released energy exceeds "
            "solver.balance_tolerance = %.3g; the numbers are not to be trusted: tighten "
            "solver.rtol\n",
            r.stats.max_balance_error, c.model.solver.balance_tolerance);
    return with_plot(EXIT_BALANCE, o.plot, "all", dir, dir);
  }
  return with_plot(cli_exit_for(st), o.plot, "all", dir, dir);
}

static int cmd_info(int argc, char **argv) {
  opts o;
  if (parse_opts(argc, argv, &o) != 0) return EXIT_USAGE;
  wr_case c;
  int rc = load_case(&o, &c);
  if (rc) return rc;
  print_props(&c);
  return EXIT_OK;
}

/* ---- compare ----------------------------------------------------------- */
static int cmd_compare(int argc, char **argv) {
  opts o;
  if (parse_opts(argc, argv, &o) != 0) return EXIT_USAGE;
  wr_case c;
  int rc = load_case(&o, &c);
  if (rc) return rc;
  char dir[1024], path[1200];
  out_dir(&o, &c, dir, sizeof dir);
  if ((rc = cli_out_begin(dir, o.case_path)) != 0) return rc;
  const wr_model_def *d = &c.model;
  wr_rigid_props p = wr_body_rigid_props(&d->body, d->units.g);
  int cr = d->n_tendons > 0, flex = d->flex.modes > 0;
  enum { NM = 5 };
  /* free rocking: Winkler, SRM, MFRM; controlled rocking: Winkler, SRM-CR,
   * SRM-CR with r_PT (Eq 4-16/4-17), SRM-CR with the simplified COR (Fig 4-23);
   * a flexible column adds the rigid-column Winkler model */
  const char *names[NM] = {"winkler", cr ? "srm-cr" : "srm", cr ? "srm-cr-rpt" : "mfrm",
                           cr ? "srm-cr-scor" : "", "winkler-rigid"};
  const char *labels[NM] = {flex ? "Winkler flex" : "Winkler", cr ? "SRM-CR" : "SRM",
                            cr ? "SRM-CR r_PT" : "MFRM", cr ? "SRM-CR sCOR" : "", "Winkler rigid"};
  wr_table series[NM];
  analysed an[NM];
  wr_status st[NM];
  int have[NM] = {1, 1, cr || d->mfrm_c > 0, cr, flex};
  int gm = d->ground.h.kind != WR_MOTION_NONE || d->ground.v.kind != WR_MOTION_NONE;

  wr_error err[NM];
  wr_result r;
  memset(&r, 0, sizeof r);
  double rpt_used = NAN;
  if (run_winkler(d, &r, &st[0], &err[0]) != 0) return cli_exit_for(st[0]);
  series[0] = r.series;
  wr_table_free(&r.solver_log);
  wr_result rr;
  memset(&rr, 0, sizeof rr);
  for (int k = 1; k < NM; ++k) {
    wr_table_init(&series[k]);
    st[k] = WR_OK;
    if (!have[k]) continue;
    if (!strcmp(names[k], "winkler-rigid")) {
      wr_model_def d2 = *d;
      d2.flex.modes = 0;
      if (run_winkler(&d2, &rr, &st[k], &err[k]) != 0) return cli_exit_for(st[k]);
      series[k] = rr.series;
      wr_table_free(&rr.solver_log);
      continue;
    }
    wr_rigid_def rd;
    rigid_model_def(d, names[k], &rd);
    if (!strcmp(names[k], "srm-cr-rpt")) rpt_used = rd.r_pt;
    wr_motion_def gmk[2];
    double *gbuf[2];
    if (rigid_ground(d, &rd, gmk, gbuf) != 0) return EXIT_IO;
    st[k] = wr_rigid_run(&rd, &series[k], &err[k]);
    free(gbuf[0]);
    free(gbuf[1]);
  }
  for (int k = 0; k < NM; ++k) {
    memset(&an[k], 0, sizeof an[k]);
    if (!have[k]) continue;
    wr_error werr;
    snprintf(path, sizeof path, "%s/%s_series.csv", dir, names[k]);
    if (wr_table_write_csv(&series[k], path, &werr) != WR_OK) {
      cli_error(&werr);
      return EXIT_IO;
    }
    an[k] = analyse(&series[k], d, p.I_o, d->initial.drift, &werr);
    if (an[k].ok) write_analysis(&an[k], dir, names[k], &d->units, &werr);
  }
  print_props(&c);
  double cor = d->cor_rigid > 0 ? d->cor_rigid : p.cor_housner;
  wr_rigid_def r1 = wr_model_rigid_def(d, cr ? WR_RIGID_SRM_CR : WR_RIGID_SRM);
  if (cr) {
    printf("\nWinkler model vs SRM-CR (nonlinear Eq A-2, COR %.4f), SRM-CR with r_PT = %.4f (Eq 4-16/4-17; %s)\n"
           "and SRM-CR with the simplified COR (Fig 4-23); strand k = %.4g %s/%s, F_PT = %.4g %s\n",
           cor, rpt_used,
           d->r_pt > 0 ? "from the case"
           : d->initial.drift != 0 ? "the Winkler model's static value at the release drift"
                                   : "the Winkler model's static value at 1% drift: the run starts upright",
           r1.k_pt, d->units.force, d->units.length, r1.f_pt, d->units.force);
    printf("linear closed form: T/4 by Eq 4-15 for the SRM-CR peak\n\n");
  } else {
    printf("\nWinkler model vs Housner's SRM (nonlinear Eq 2-6, COR %.4f%s)%s\n", cor,
           d->cor_rigid > 0 ? " from the case" : " from Eq 2-15",
           have[2] ? " vs MFRM (Eq 3-24..3-30)" : "");
    if (gm)
      printf("under the ground motion (docs/ground.md): the free-decay closed forms do not apply\n\n");
    else
      printf("linear closed forms: T/4 by Eq %s for the SRM peak, peak by Eq 3-7 (level base)\n\n",
             d->pad.inclination != 0 ? "3-10" : "2-12");
  }
  printf(" half |");
  for (int k = 0; k < NM; ++k)
    if (have[k]) printf(" %12s  T/4 [s] |", labels[k]);
  printf(gm ? "\n" : (cr ? "  Eq 4-15 T/4\n" : " Eq 3-7 peak  Eq 2-12/3-10 T/4\n"));
  double a0 = d->initial.drift / p.alpha;
  for (size_t i = 0; i < 16; ++i) {
    int any = 0;
    for (int k = 0; k < NM; ++k) any |= have[k] && an[k].ok && i < an[k].s.n_half;
    if (!any) break;
    printf(" %4zu |", i + 1);
    for (int k = 0; k < NM; ++k) {
      if (!have[k]) continue;
      if (an[k].ok && i < an[k].s.n_half)
        printf(" %12.5f  %7.4f |", an[k].s.half[i].theta_peak, an[k].s.half[i].quarter_period);
      else
        printf(" %12s  %7s |", "-", "-");
    }
    double srm_pk = an[1].ok && i < an[1].s.n_half ? fabs(an[1].s.half[i].theta_peak) : NAN;
    if (gm) {
      printf("\n");
    } else if (cr) {
      double bpt = p.R * sin(p.alpha);
      printf("  %10.4f\n", wr_srm_cr_quarter_period(p.I_o, p.mass, d->units.g, p.R, p.alpha, r1.k_pt,
                                                     r1.f_pt, bpt, 1.0, srm_pk));
    } else {
      double lin_peak = p.alpha * wr_srm_amplitude_after((int)i, cor, a0);
      if (!isfinite(srm_pk)) srm_pk = lin_peak;
      double beta = d->pad.inclination * ((i % 2) ? -1 : 1) * (d->initial.drift >= 0 ? 1 : -1);
      printf(" %11.5f  %15.4f\n", lin_peak, wr_srm_quarter_period_linear(p.p, p.alpha, beta, srm_pk));
    }
  }
  printf("\n impact |");
  for (int k = 0; k < NM; ++k)
    if (have[k]) printf(" %11s t [s]  approach  COR    |", labels[k]);
  printf("\n");
  for (size_t i = 0; i < 12; ++i) {
    int any = 0;
    for (int k = 0; k < NM; ++k) any |= have[k] && an[k].ok && i < an[k].s.n_impacts;
    if (!any) break;
    printf(" %6zu |", i + 1);
    for (int k = 0; k < NM; ++k) {
      if (!have[k]) continue;
      if (an[k].ok && i < an[k].s.n_impacts)
        printf(" %17.4f  %8.4f  %6.4f |", an[k].s.impacts[i].t,
               an[k].s.impacts[i].theta_dot_approach, an[k].s.impacts[i].cor);
      else
        printf(" %17s  %8s  %6s |", "-", "-", "-");
    }
    printf("\n");
  }
  printf("\nWinkler: %ld steps, %.3f s; max energy balance error %.3g%s\n", r.stats.steps,
         r.stats.wall_seconds, r.stats.max_balance_error,
         r.stats.max_balance_error > 1e-3 ? " ** LARGE **" : "");
  printf("wrote %s/{", dir);
  for (int k = 0, first = 1; k < NM; ++k)
    if (have[k]) {
      printf("%s%s", first ? "" : ",", names[k]);
      first = 0;
    }
  printf("}_{series,impacts,half_cycles}.csv\n");
  int code = EXIT_OK;
  if (st[0] == WR_OK && r.stats.max_balance_error > d->solver.balance_tolerance) {
    fprintf(stderr, "winkrock: warning: Winkler energy balance error %.3g exceeds %.3g: tighten solver.rtol\n",
            r.stats.max_balance_error, d->solver.balance_tolerance);
    code = EXIT_BALANCE;
  }
  for (int k = 0; k < NM; ++k) {
    if (have[k] && st[k] != WR_OK) {
      fprintf(stderr, "winkrock: %s: ", names[k]);
      cli_error(&err[k]);
      if (code == EXIT_OK) code = cli_exit_for(st[k]);
    }
    analysed_free(&an[k]);
    wr_table_free(&series[k]);
  }
  return with_plot(code, o.plot, "all", dir, dir);
}

/* ---- pushover ----------------------------------------------------------- */
static int cmd_pushover(int argc, char **argv) {
  double dmax = NAN;
  int steps = 30, cyclic = 0;
  /* strip the pushover-only options, leave the rest to parse_opts */
  char *rest[64];
  int nr = 0;
  for (int i = 0; i < argc && nr < 63; ++i) {
    char *end;
    if (i >= 2 && !strcmp(argv[i], "--cyclic")) { cyclic = 1; continue; }
    if (i >= 2 && (!strcmp(argv[i], "--max") || !strcmp(argv[i], "--steps")) && i + 1 < argc) {
      double v = strtod(argv[i + 1], &end);
      if (*end || !isfinite(v) || v <= 0 || (argv[i][2] == 's' && (v != floor(v) || v > 1e6))) {
        fprintf(stderr, "winkrock: %s needs a positive number%s, got '%s'\n", argv[i],
                argv[i][2] == 's' ? " (a whole number up to 1e6)" : "", argv[i + 1]);
        return EXIT_USAGE;
      }
      if (argv[i][2] == 'm') dmax = v; else steps = (int)v;
      ++i;
      continue;
    }
    rest[nr++] = argv[i];
  }
  rest[nr] = NULL;
  opts o;
  if (parse_opts(nr, rest, &o) != 0) return EXIT_USAGE;
  wr_case c;
  int rc = load_case(&o, &c);
  if (rc) return rc;
  if (!isfinite(dmax)) dmax = fabs(c.model.initial.drift) > 0 ? fabs(c.model.initial.drift) : 0.03;
  if (steps < 1 || steps > 100000) steps = 30;
  int n = cyclic ? 4 * steps + 1 : steps + 1;
  double *dr = malloc((size_t)n * sizeof *dr);
  if (!dr) return EXIT_SOLVER;
  for (int k = 0; k < n; ++k) {
    if (!cyclic) { dr[k] = dmax * k / steps; continue; }
    /* 0 -> +max -> -max -> 0 */
    double s = (double)k / steps;
    dr[k] = dmax * (s <= 1 ? s : (s <= 3 ? 2 - s : s - 4));
  }
  dr[0] = dr[0] == 0 ? 1e-9 * dmax : dr[0];
  char dir[1024], path[1200];
  out_dir(&o, &c, dir, sizeof dir);
  {
    int orc = cli_out_begin(dir, o.case_path);
    if (orc) {
      free(dr);
      return orc;
    }
  }
  wr_model *m;
  wr_error err;
  wr_status st = wr_model_create(&c.model, &m, &err);
  if (st != WR_OK) {
    cli_error(&err);
    free(dr);
    return cli_exit_for(st);
  }
  wr_table t;
  st = wr_model_pushover(m, dr, n, &t, &err);
  wr_model_destroy(m);
  free(dr);
  snprintf(path, sizeof path, "%s/pushover.csv", dir);
  wr_error werr;
  if (t.nrows && wr_table_write_csv(&t, path, &werr) != WR_OK) {
    cli_error(&werr);
    wr_table_free(&t);
    return EXIT_IO;
  }
  if (!o.quiet) {
    const wr_units *u = &c.model.units;
    print_props(&c);
    printf("\npushover (static, jack at the top; r_PT = elongation / (b theta), Eq 4-16)\n");
    printf(" %8s %9s %12s %14s %12s %12s %12s %12s %12s %7s\n", "drift", "theta", "jack",
           "base moment", "contact", "centre pres.", "rot. centre", "tendon", "elongation", "r_PT");
    printf(" %8s %9s %12s %14s %12s %12s %12s %12s %12s %7s\n", "[%]", "[rad]", u->force, u->moment,
           u->length, u->length, u->length, u->force, u->length, "[1]");
    size_t every = t.nrows > 20 ? t.nrows / 20 : 1;
    for (size_t i = 0; i < t.nrows; ++i) {
      if (i % every && i + 1 != t.nrows) continue;
      printf(" %8.4f %9.5f %12.5g %14.5g %12.5g %12.5g %12.5g %12.5g %12.5g %7.4f\n",
             100 * wr_table_at(&t, i, 0), wr_table_at(&t, i, 1), wr_table_at(&t, i, 3),
             wr_table_at(&t, i, 4), wr_table_at(&t, i, 7), wr_table_at(&t, i, 9),
             wr_table_at(&t, i, 10), wr_table_at(&t, i, 11), wr_table_at(&t, i, 12),
             wr_table_at(&t, i, 13));
    }
    printf("wrote %s\n", path);
  }
  int nrows = t.nrows > 0;
  wr_table_free(&t);
  if (st != WR_OK) cli_error(&err);
  return with_plot(cli_exit_for(st), o.plot && nrows, "pushover", path, dir);
}

/* ---- predict: r_PT and T/4 of the Winkler model next to SRM-CR ----------- */
static int cmd_predict(int argc, char **argv) {
  const char *outdir = "out/predict";
  int ncase = 0, plot = 0;
  for (int i = 2; i < argc; ++i) {
    if (!strcmp(argv[i], "--out") && i + 1 < argc) {
      outdir = argv[++i];
      if (!*outdir || strlen(outdir) > 1000) {
        fprintf(stderr, "winkrock: --out needs a folder name of 1 to 1000 characters\n");
        return EXIT_USAGE;
      }
      continue;
    }
    if (!strcmp(argv[i], "--plot")) { plot = 1; continue; }
    if (argv[i][0] == '-') { fprintf(stderr, "winkrock: unknown option %s\n", argv[i]); return EXIT_USAGE; }
    ++ncase;
  }
  if (!ncase) {
    fprintf(stderr, "usage: winkrock predict CASE... [--out DIR] [--plot]   (cases with tendons)\n");
    return EXIT_USAGE;
  }
  {
    int orc = cli_out_begin(outdir, NULL);
    if (orc) return orc;
  }
  wr_table t;
  wr_table_init(&t);
  printf("Winkler model vs SRM-CR: r_PT = elongation / (b theta) at the release drift (static,\n"
         "jack-held), first quarter period T/4 of the Winkler run, of SRM-CR (Eq 4-15 and the\n"
         "nonlinear Eq A-2) and of the modified SRM-CR with the Winkler r_PT (Eq 4-16/4-17).\n"
         "'rigid' is elongation/(b theta) of a rigid body on its corner with the strand's true\n"
         "geometry: r_PT / rigid is the share of the deformable base.\n"
         "The Winkler runs keep the case's body damping (Rayleigh ALPHA); SRM-CR has none.\n\n");
  printf(" %-36s %8s %6s %8s %8s %10s %10s %10s %10s %8s\n", "case", "F_PT", "drift", "r_PT",
         "rigid", "T/4 Wink.", "Eq 4-15", "Eq A-2", "A-2 r_PT", "Wink/A-2");
  int code = EXIT_OK;
  for (int i = 2; i < argc; ++i) {
    if (!strcmp(argv[i], "--out")) { ++i; continue; }
    if (!strcmp(argv[i], "--plot")) continue;
    wr_case c;
    wr_error err;
    if (wr_case_load(argv[i], &c, &err) != WR_OK) {
      cli_error(&err);
      code = cli_exit_for(err.status);
      continue;
    }
    wr_model_def *d = &c.model;
    if (d->n_tendons == 0) {
      fprintf(stderr, "winkrock: %s has no tendons; skipped\n", argv[i]);
      continue;
    }
    if (t.ncols == 0) {
      wr_table_add_col(&t, "f_pt", d->units.force);
      wr_table_add_col(&t, "drift", "1");
      wr_table_add_col(&t, "r_pt_winkler", "1");
      wr_table_add_col(&t, "r_pt_rigid_geometry", "1");
      wr_table_add_col(&t, "T4_winkler", "s");
      wr_table_add_col(&t, "T4_srm_cr_eq4_15", "s");
      wr_table_add_col(&t, "T4_srm_cr_A2", "s");
      wr_table_add_col(&t, "T4_srm_cr_rpt", "s");
    }
    wr_rigid_props p = wr_body_rigid_props(&d->body, d->units.g);
    wr_rigid_def rd = wr_model_rigid_def(d, WR_RIGID_SRM_CR);
    double q415 = wr_srm_cr_quarter_period(p.I_o, p.mass, d->units.g, p.R, p.alpha, rd.k_pt, rd.f_pt,
                                           p.R * sin(p.alpha), 1.0, d->initial.drift);
    double rpt = winkler_static_rpt(d);
    /* the first quarter only: run to 2.5 x the SRM-CR estimate */
    double t4[3] = {NAN, NAN, NAN};
    d->solver.duration = fmin(d->solver.duration, 2.5 * q415);
    d->solver.output_rate = fmax(d->solver.output_rate, 10000);
    rd.duration = d->solver.duration;
    rd.output_dt = 1.0 / d->solver.output_rate;
    wr_result r;
    wr_status st;
    wr_table rs[2];
    const wr_table *tabs[3] = {NULL, NULL, NULL};
    if (run_winkler(d, &r, &st, &err) == 0 && (st == WR_OK || r.series.nrows > 2)) tabs[0] = &r.series;
    wr_rigid_def rr = rd;
    rr.r_pt = isfinite(rpt) && rpt > 0 && rpt <= 1 ? rpt : 1.0;
    st = wr_rigid_run(&rd, &rs[0], &err);
    tabs[1] = &rs[0];
    st = wr_rigid_run(&rr, &rs[1], &err);
    tabs[2] = &rs[1];
    for (int k = 0; k < 3; ++k) {
      if (!tabs[k]) continue;
      int ct = wr_table_col(tabs[k], "theta");
      for (size_t j = 1; j < tabs[k]->nrows && isnan(t4[k]); ++j) {
        double a = wr_table_at(tabs[k], j - 1, ct), b2 = wr_table_at(tabs[k], j, ct);
        if (a * b2 <= 0 && a != 0) {
          double ta = wr_table_at(tabs[k], j - 1, 0), tb = wr_table_at(tabs[k], j, 0);
          t4[k] = ta + (tb - ta) * a / (a - b2);
        }
      }
    }
    const char *base = strrchr(argv[i], '/');
    base = base ? base + 1 : argv[i];
    double rig = wr_tendon_rigid_elongation(d, 0, d->initial.drift) /
                 (d->body.half_width * fabs(d->initial.drift));
    printf(" %-36.36s %8.4g %5.1f%% %8.4f %8.4f %10.5f %10.5f %10.5f %10.5f %8.4f\n", base, rd.f_pt,
           100 * d->initial.drift, rpt, rig, t4[0], q415, t4[1], t4[2], t4[0] / t4[1]);
    fflush(stdout);
    double row[8] = {rd.f_pt, d->initial.drift, rpt, rig, t4[0], q415, t4[1], t4[2]};
    wr_table_push(&t, row);
    wr_result_free(&r);
    wr_table_free(&rs[0]);
    wr_table_free(&rs[1]);
  }
  char path[1200];
  snprintf(path, sizeof path, "%s/predict.csv", outdir);
  wr_error werr;
  int written = 0;
  if (wr_table_write_csv(&t, path, &werr) != WR_OK) {
    cli_error(&werr);
    code = EXIT_IO;
  } else {
    printf("\nwrote %s\n", path);
    written = t.nrows > 0;
  }
  wr_table_free(&t);
  return with_plot(code, plot && written, "rpt", path, outdir);
}

/* ---- modes: fixed-base bending modes of the column ---------------------- */
static int cmd_modes(int argc, char **argv) {
  int nm = 3;
  char *rest[64];
  int nr = 0;
  for (int i = 0; i < argc && nr < 63; ++i) {
    if (i >= 2 && !strcmp(argv[i], "--modes") && i + 1 < argc) {
      char *end;
      long v = strtol(argv[i + 1], &end, 10);
      if (*end || v < 1 || v > WR_MAX_MODES) {
        fprintf(stderr, "winkrock: --modes needs 1..%d, got '%s'\n", WR_MAX_MODES, argv[i + 1]);
        return EXIT_USAGE;
      }
      nm = (int)v;
      ++i;
      continue;
    }
    rest[nr++] = argv[i];
  }
  rest[nr] = NULL;
  opts o;
  if (parse_opts(nr, rest, &o) != 0) return EXIT_USAGE;
  wr_case c;
  int rc = load_case(&o, &c);
  if (rc) return rc;
  if (!c.has_geometry) {
    fprintf(stderr, "winkrock: error: 'modes' needs the body by geometry (body.column) [field: body]\n");
    return EXIT_INPUT;
  }
  if (c.model.flex.modes > 0) nm = c.model.flex.modes;
  wr_modes m;
  wr_error err;
  wr_status st = wr_column_modes(&c.geometry, &c.model.flex, nm, &m, &err);
  if (st != WR_OK) {
    cli_error(&err);
    return cli_exit_for(st);
  }
  const wr_units *u = &c.model.units;
  print_props(&c);
  printf("\nfixed-base bending modes: Euler-Bernoulli column, E = %.5g %s, EI factor %.3g, %d elements;\n"
         "blocks as rigid bodies (mass and rotary inertia) at their centroid heights\n\n",
         c.model.flex.modulus, u->stress, c.model.flex.ei_factor, c.model.flex.elements);
  printf(" mode  f [Hz]      T [s]       omega [rad/s]  modal mass (top = 1) [%s]  damping\n", u->mass);
  for (int k = 0; k < m.n_modes; ++k)
    printf(" %4d  %10.4f  %10.6f  %13.5g  %27.5g  %7.3f\n", k + 1, m.omega[k] / (2 * M_PI),
           2 * M_PI / m.omega[k], m.omega[k], m.modal_mass[k], wr_modal_damping(&c.model.flex, &m, k));
  printf("\n shapes (lateral deflection, top = 1) at every %s:\n  height [%s]", "8th node", u->length);
  for (int k = 0; k < m.n_modes && k < 6; ++k) printf("   mode %d", k + 1);
  printf("\n");
  for (int i = 0; i < m.n_nodes; ++i) {
    if (i % 8 && i + 1 != m.n_nodes) continue;
    printf("  %11.3f", m.height[i]);
    for (int k = 0; k < m.n_modes && k < 6; ++k) printf(" %8.4f", m.shape[k * m.n_nodes + i]);
    printf("\n");
  }
  char dir[1024], path[1200];
  out_dir(&o, &c, dir, sizeof dir);
  int code = EXIT_OK;
  int orc = cli_out_begin(dir, o.case_path);
  if (orc == 0) {
    wr_table t;
    wr_table_init(&t);
    wr_table_add_col(&t, "height", u->length);
    for (int k = 0; k < m.n_modes; ++k) {
      char nm2[32];
      snprintf(nm2, sizeof nm2, "mode%d", k + 1);
      wr_table_add_col(&t, nm2, "1");
    }
    double row[WR_MAX_MODES + 1];
    for (int i = 0; i < m.n_nodes; ++i) {
      row[0] = m.height[i];
      for (int k = 0; k < m.n_modes; ++k) row[k + 1] = m.shape[k * m.n_nodes + i];
      wr_table_push(&t, row);
    }
    snprintf(path, sizeof path, "%s/modes.csv", dir);
    wr_error werr;
    if (wr_table_write_csv(&t, path, &werr) != WR_OK) {
      cli_error(&werr);
      code = EXIT_IO;
    } else {
      printf("wrote %s\n", path);
    }
    wr_table_free(&t);
  } else {
    code = orc;
  }
  wr_modes_free(&m);
  return code;
}

static void on_signal(int sig) {
  (void)sig;
  wr_request_interrupt(); /* the run stops at its next output time and writes what it has */
}

static int dispatch(int argc, char **argv);

int main(int argc, char **argv) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    fputs(usage_text, argc < 2 ? stderr : stdout);
    return argc < 2 ? EXIT_USAGE : EXIT_OK;
  }
  for (int i = 2; i < argc; ++i)
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      /* `winkrock CMD --help`: the usage (every command's options are in it) */
      printf("winkrock %s: its options are below\n\n%s", argv[1], usage_text);
      return EXIT_OK;
    }
  if (!strcmp(argv[1], "--version")) {
    printf("winkrock %s\n", WINKROCK_VERSION);
    return EXIT_OK;
  }
  cli_out_args(argc, argv);
  return cli_out_end(dispatch(argc, argv));
}

/* the command; its output folder, if it took one, is closed by main */
static int dispatch(int argc, char **argv) {
  if (!strcmp(argv[1], "run")) return cmd_run(argc, argv);
  if (!strcmp(argv[1], "compare")) return cmd_compare(argc, argv);
  if (!strcmp(argv[1], "info")) return cmd_info(argc, argv);
  if (!strcmp(argv[1], "pushover")) return cmd_pushover(argc, argv);
  if (!strcmp(argv[1], "predict")) return cmd_predict(argc, argv);
  if (!strcmp(argv[1], "modes")) return cmd_modes(argc, argv);
  if (!strcmp(argv[1], "bench")) return cli_bench(argc, argv);
  if (!strcmp(argv[1], "synth")) return cli_synth(argc, argv);
  if (!strcmp(argv[1], "analyze")) return cli_analyze(argc, argv);
  if (!strcmp(argv[1], "fit")) return cli_fit(argc, argv);
  if (!strcmp(argv[1], "diagnose")) return cli_diagnose(argc, argv);
  if (!strcmp(argv[1], "spectrum")) return cli_spectrum(argc, argv);
  if (!strcmp(argv[1], "sweep")) return cli_sweep(argc, argv);
  fprintf(stderr, "winkrock: unknown command '%s'\n\n%s", argv[1], usage_text);
  return EXIT_USAGE;
}
