/* winkrock CLI: measured records -- synth, analyze, fit, diagnose (issue 5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "winkrock/analyze.h"
#include "winkrock/atomic.h"
#include "winkrock/diagnose.h"
#include "winkrock/fit.h"
#include "winkrock/record.h"
#include "json.h"

typedef struct mopts {
  const char *case_path, *data_path, *out, *units;
  wr_record_map map;
  wr_record_opts rec;
  int springs, quiet, global_evals, max_runs, no_channels, max_effects, search, plot, no_window, no_window_stage;
  unsigned long long only_effects; /* diagnose --effects */
  double duration, rtol;
  int formulation, tangential; /* --formulation; -1: the case's */
  int nfree;
  char free_names[WR_FIT_MAX_PARAMS][48];
  double free_lo[WR_FIT_MAX_PARAMS], free_hi[WR_FIT_MAX_PARAMS];
  int release_fixed_point; /* fit, diagnose */
  int damping_profile;     /* diagnose */
  int refine_ladder;       /* diagnose */
  /* --set (every command that loads a case) */
  int nset;
  char set_names[16][48];
  double set_vals[16];
  wr_synth_opts syn;
} mopts;

static int need_val(const char *a, const char *v) {
  if (!v) fprintf(stderr, "winkrock: option %s needs a value\n", a);
  return v != NULL;
}

static int num_arg(const char *a, const char *v, double *x) {
  char *end;
  *x = strtod(v, &end);
  if (*end || !isfinite(*x)) {
    fprintf(stderr, "winkrock: %s needs a number, got '%s'\n", a, v);
    return 0;
  }
  return 1;
}

/* "p1[=lo:hi],p2,..." */
static int parse_free(const char *v, mopts *o) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", v);
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    if (o->nfree == WR_FIT_MAX_PARAMS) {
      fprintf(stderr, "winkrock: --free takes at most %d parameters\n", WR_FIT_MAX_PARAMS);
      return 0;
    }
    char *eq = strchr(tok, '=');
    o->free_lo[o->nfree] = o->free_hi[o->nfree] = NAN;
    if (eq) {
      *eq = '\0';
      char *colon = strchr(eq + 1, ':'), *e1, *e2;
      if (!colon) {
        fprintf(stderr, "winkrock: --free %s=LO:HI: bounds need a colon\n", tok);
        return 0;
      }
      *colon = '\0';
      o->free_lo[o->nfree] = strtod(eq + 1, &e1);
      o->free_hi[o->nfree] = strtod(colon + 1, &e2);
      if (*e1 || *e2 || !(o->free_hi[o->nfree] > o->free_lo[o->nfree])) {
        fprintf(stderr, "winkrock: --free %s: bounds must be numbers with LO < HI\n", tok);
        return 0;
      }
    }
    if (wr_param_lookup(tok) < 0) {
      fprintf(stderr, "winkrock: unknown parameter '%s'; known:", tok);
      for (int i = 0; i < WR_PAR_COUNT; ++i) fprintf(stderr, " %s", wr_param_describe((wr_param_id)i)->name);
      fputc('\n', stderr);
      return 0;
    }
    snprintf(o->free_names[o->nfree++], 48, "%s", tok);
  }
  return 1;
}

static int parse_mopts(int argc, char **argv, int npos, mopts *o) {
  memset(o, 0, sizeof *o);
  o->rec = wr_default_record_opts();
  o->syn = wr_default_synth_opts();
  o->duration = o->rtol = NAN;
  o->formulation = o->tangential = -1;
  o->max_effects = 3;
  o->search = -1;
  int pos = 0;
  for (int i = 2; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    double x;
    if (!strcmp(a, "--quiet")) { o->quiet = 1; continue; }
    if (!strcmp(a, "--no-release")) { o->rec.detect_release = 0; continue; }
    if (!strcmp(a, "--no-offset")) { o->rec.remove_offset = 0; continue; }
    if (!strcmp(a, "--no-channels")) { o->no_channels = 1; continue; }
    if (!strcmp(a, "--top")) { o->syn.top = 1; continue; }
    if (!strcmp(a, "--plot")) { o->plot = 1; continue; }
    if (!strcmp(a, "--no-window-scan")) { o->no_window = 1; continue; }
    if (!strcmp(a, "--window-stage")) continue; /* the default; accepted for old commands */
    if (!strcmp(a, "--no-window-stage")) { o->no_window_stage = 1; continue; }
    if (!strcmp(a, "--release-fixed-point")) { o->release_fixed_point = 1; continue; }
    if (!strcmp(a, "--damping-profile")) { o->damping_profile = 1; continue; } /* the default; for old commands */
    if (!strcmp(a, "--no-damping-profile")) { o->damping_profile = -1; continue; }
    if (!strcmp(a, "--refine-ladder")) { o->refine_ladder = 1; continue; }
    if (a[0] == '-' && a[1] == '-') {
      if (!need_val(a, v)) return -1;
      ++i;
      if (!strcmp(a, "--case")) o->case_path = v;
      else if (!strcmp(a, "--out")) {
        if (!*v || strlen(v) > 1000) {
          fprintf(stderr, "winkrock: --out needs a path of 1 to 1000 characters\n");
          return -1;
        }
        o->out = v;
      }
      else if (!strcmp(a, "--units")) o->units = v;
      else if (!strcmp(a, "--time")) o->map.time = v;
      else if (!strcmp(a, "--theta")) o->map.theta = v;
      else if (!strcmp(a, "--top-column")) o->map.top = v;
      else if (!strcmp(a, "--tendon")) o->map.tendon = v;
      else if (!strcmp(a, "--free")) { if (!parse_free(v, o)) return -1; }
      else if (!strcmp(a, "--formulation")) {
        if (cli_parse_formulation(v, &o->formulation, &o->tangential)) return -1;
      }
      else if (!strcmp(a, "--effects")) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s", v);
        for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
          int e = wr_effect_lookup_param(tok);
          if (e < 0 || e >= 64) {
            fprintf(stderr, "winkrock: --effects: no catalogue entry frees '%s' (give the parameters, e.g. pad.friction)\n", tok);
            return -1;
          }
          o->only_effects |= 1ull << e;
        }
        if (!o->only_effects) { fprintf(stderr, "winkrock: --effects needs a parameter list\n"); return -1; }
      }
      else if (!strcmp(a, "--set")) {
        const char *eq = strchr(v, '=');
        if (!eq || o->nset == 16 || eq - v >= 48) { fprintf(stderr, "winkrock: --set NAME=VALUE\n"); return -1; }
        snprintf(o->set_names[o->nset], 48, "%.*s", (int)(eq - v), v);
        if (wr_param_lookup(o->set_names[o->nset]) < 0) { fprintf(stderr, "winkrock: unknown parameter '%s'\n", o->set_names[o->nset]); return -1; }
        if (!num_arg(a, eq + 1, &o->set_vals[o->nset])) return -1;
        o->nset++;
      } else {
        if (!num_arg(a, v, &x)) return -1;
        /* range first: a whole-number option is cast to int below */
        if ((!strcmp(a, "--springs") && (x < 2 || x > 1e6 || x != floor(x))) || (!strcmp(a, "--duration") && !(x > 0)) ||
            ((!strcmp(a, "--max-runs") || !strcmp(a, "--global") || !strcmp(a, "--max-effects")) &&
             (x < 0 || x > 1e7 || x != floor(x))) ||
            (!strncmp(a, "--sg-", 5) && (x < 0 || x > 1e4 || x != floor(x))) ||
            (!strcmp(a, "--seed") && (x < 0 || x > 4294967295.0 || x != floor(x))) ||
            (!strcmp(a, "--rtol") && !(x > 0)) || (!strcmp(a, "--rate") && !(x > 0)) ||
            (!strncmp(a, "--noise", 7) && x < 0) || (!strcmp(a, "--search") && (x < 0 || x > 64 || x != floor(x)))) {
          fprintf(stderr, "winkrock: %s: value %g out of range\n", a, x);
          return -1;
        }
        if (!strcmp(a, "--springs")) o->springs = (int)x;
        else if (!strcmp(a, "--duration")) o->duration = x;
        else if (!strcmp(a, "--rtol")) o->rtol = x;
        else if (!strcmp(a, "--global")) o->global_evals = (int)x;
        else if (!strcmp(a, "--max-runs")) o->max_runs = (int)x;
        else if (!strcmp(a, "--max-effects")) o->max_effects = (int)x;
        else if (!strcmp(a, "--search")) o->search = (int)x;
        else if (!strcmp(a, "--sg-window")) o->rec.sg_half_window = (int)x;
        else if (!strcmp(a, "--sg-order")) o->rec.sg_order = (int)x;
        else if (!strcmp(a, "--rate")) o->syn.rate = x;
        else if (!strcmp(a, "--noise")) o->syn.noise = x;
        else if (!strcmp(a, "--noise-len")) o->syn.noise_len = x;
        else if (!strcmp(a, "--noise-force")) o->syn.noise_force = x;
        else if (!strcmp(a, "--offset")) o->syn.offset = x;
        else if (!strcmp(a, "--drift")) o->syn.drift = x;
        else if (!strcmp(a, "--pre")) o->syn.pre_time = x;
        else if (!strcmp(a, "--seed")) o->syn.seed = (unsigned)x;
        else { fprintf(stderr, "winkrock: unknown option %s\n", a); return -1; }
      }
      continue;
    }
    if (pos == 0 && npos == 2) o->case_path = a;
    else if ((pos == 1 && npos == 2) || (pos == 0 && npos == 1)) o->data_path = a;
    else { fprintf(stderr, "winkrock: unexpected argument '%s'\n", a); return -1; }
    ++pos;
  }
  if (pos < npos) {
    fprintf(stderr, "winkrock: %s\n", npos == 2 ? "need CASE and DATA" : "need DATA (and --case CASE)");
    return -1;
  }
  return 0;
}

/* an option of diagnose given to another command */
static int diagnose_option_refused(const mopts *o) {
  if (!o->damping_profile && !o->refine_ladder) return 0;
  fprintf(stderr, "winkrock: %s is an option of diagnose\n",
          o->damping_profile > 0 ? "--damping-profile" : (o->damping_profile < 0 ? "--no-damping-profile" : "--refine-ladder"));
  return 1;
}

/* an option of fit and diagnose given to another command */
static int fit_option_refused(const mopts *o) {
  if (diagnose_option_refused(o)) return 1;
  if (!o->release_fixed_point) return 0;
  fprintf(stderr, "winkrock: --release-fixed-point is an option of fit and diagnose\n");
  return 1;
}

static int load_model(const mopts *o, wr_model_def *d) {
  wr_case c;
  wr_error err;
  if (wr_case_load(o->case_path, &c, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
  }
  *d = c.model;
  d->has_geometry = c.has_geometry;
  if (c.has_geometry) d->geometry = c.geometry;
  if (o->springs) d->pad.n_springs = o->springs;
  if (isfinite(o->duration)) d->solver.duration = o->duration;
  if (isfinite(o->rtol)) d->solver.rtol = o->rtol;
  if (o->formulation >= 0) {
    d->solver.formulation = (wr_formulation)o->formulation;
    d->solver.tangential = (wr_tangential_element)o->tangential;
  }
  if (!d->name[0]) snprintf(d->name, sizeof d->name, "case");
  /* --set p=v: the case's parameter p given the value v, for every command
   * that loads a case here (synth, fit, diagnose, analyze); before, only
   * synth applied it and the others accepted it silently */
  for (int i = 0; i < o->nset; ++i) {
    wr_param_id id = (wr_param_id)wr_param_lookup(o->set_names[i]);
    if (wr_param_profile_bit(id)) { /* sensor.offset, sensor.drift, release.t0: the record's, not the case's */
      fprintf(stderr, "winkrock: --set %s: a sensor or release parameter is not the case's (synth: --offset, "
              "--drift; fit and diagnose: --free)\n", o->set_names[i]);
      return EXIT_INPUT;
    }
    if (wr_param_set(d, NULL, id, o->set_vals[i], &err) != WR_OK) {
      cli_error(&err);
      return EXIT_INPUT;
    }
  }
  return 0;
}

static int load_record(const mopts *o, const wr_model_def *d, wr_record *rec) {
  wr_error err;
  wr_record_opts ro = o->rec;
  if (isfinite(o->duration)) ro.duration = o->duration;
  if (wr_record_read(o->data_path, d, &o->map, &ro, rec, &err) != WR_OK) {
    cli_error(&err);
    return cli_exit_for(err.status);
  }
  return 0;
}

static void default_out(const mopts *o, const char *what, char *dir, size_t n) {
  if (o->out) { snprintf(dir, n, "%s", o->out); return; }
  const char *base = strrchr(o->data_path, '/');
  base = base ? base + 1 : o->data_path;
  const char *dot = strrchr(base, '.');
  int len = dot ? (int)(dot - base) : (int)strlen(base);
  snprintf(dir, n, "out/%.*s_%s", len, base, what);
}

static int write_table(const wr_table *t, const char *dir, const char *name) {
  char path[1200];
  wr_error err;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (wr_table_write_csv(t, path, &err) != WR_OK) {
    cli_error(&err);
    return EXIT_IO;
  }
  return 0;
}

/* the output folder, created and locked (cli/outdir.c); a no-op when the
 * command took it already */
static int mkout(const mopts *o, const char *dir) { return cli_out_begin(dir, o->case_path); }

/* ---- synth ---------------------------------------------------------------------------------------- */
int cli_synth(int argc, char **argv) {
  mopts o;
  if (parse_mopts(argc, argv, 1, &o) != 0) return EXIT_USAGE;
  /* here the positional is the CASE; the record goes to --out */
  o.case_path = o.data_path;
  if (fit_option_refused(&o)) return EXIT_USAGE;
  wr_model_def d;
  int rc = load_model(&o, &d);
  if (rc) return rc;
  wr_error err;
  wr_table t;
  wr_status sst = wr_synth_record(&d, &o.syn, &t, &err);
  if (sst != WR_OK) {
    cli_error(&err);
    wr_table_free(&t);
    return cli_exit_for(sst); /* the status returned, not the error's (never 0 on a failure) */
  }
  const char *path = o.out ? o.out : "record.csv";
  rc = 0;
  if (wr_table_write_csv(&t, path, &err) != WR_OK) {
    cli_error(&err);
    rc = EXIT_IO;
  } else if (!o.quiet) {
    printf("wrote %s: %zu samples at %g Hz, %.3g s of rest before the release\n", path, t.nrows, o.syn.rate,
           o.syn.pre_time);
  }
  wr_table_free(&t);
  return rc;
}

/* ---- analyze --------------------------------------------------------------------------------------- */
static void print_record(const wr_record *r, const wr_units *u) {
  printf("record   %s: %zu samples at %.4g Hz after the release, %.3f s\n", r->source, r->n, 1 / r->dt,
         r->n ? r->t[r->n - 1] : 0);
  printf("         release at %.4f s on the file's clock; theta0 %.5f rad; offset removed %.3g rad; "
         "noise %.2g rad (%s); drift at rest %.3g rad/s%s\n", r->t_release_raw, r->theta0, r->offset, r->noise,
         r->noise_from_tail ? "rest and quiet tail" : "rest", r->rest_drift,
         r->from_top ? "; theta from the top displacement" : "");
  if (r->n_leds) printf("         %d bottom LEDs; %s\n", r->n_leds, r->tendon ? "tendon force channel" : "no tendon channel");
  (void)u;
}

int cli_analyze(int argc, char **argv) {
  mopts o;
  if (parse_mopts(argc, argv, 1, &o) != 0) return EXIT_USAGE;
  wr_model_def d;
  int rc = 0;
  if (fit_option_refused(&o)) return EXIT_USAGE;
  if (o.case_path) {
    if ((rc = load_model(&o, &d))) return rc;
  } else {
    if (o.nset) {
      fprintf(stderr, "winkrock: --set needs --case (analyze without a case has no parameters to set)\n");
      return EXIT_USAGE;
    }
    /* no specimen: impacts, COR, peaks, T/4 and the decay only, in the
     * units the record's header names (--units, default kip-in-s) */
    d = wr_default_model_def();
    wr_unit_system us = WR_UNITS_KIP_IN_S;
    if (o.units && wr_units_parse(o.units, &us) != 0) {
      fprintf(stderr, "winkrock: --units: '%s' is not kip-in-s or N-m-s\n", o.units);
      return EXIT_USAGE;
    }
    d.units = wr_units_get(us);
    d.body.mass = 0; /* unknown: no base forces, no dK */
  }
  wr_record rec;
  if ((rc = load_record(&o, &d, &rec))) return rc;
  wr_analysis a;
  wr_error err;
  wr_status st = wr_analyze(&rec, &d, NULL, &a, &err);
  if (st != WR_OK) {
    cli_error(&err);
    wr_analysis_free(&a);
    wr_record_free(&rec);
    return cli_exit_for(st);
  }
  char dir[1024];
  default_out(&o, "analysis", dir, sizeof dir);
  if ((rc = mkout(&o, dir)) == 0) {
    rc = write_table(&a.series, dir, "analysis_series.csv");
    if (!rc) rc = write_table(&a.impacts, dir, "analysis_impacts.csv");
    if (!rc) rc = write_table(&a.half, dir, "analysis_half_cycles.csv");
  }
  const wr_units *u = &d.units;
  if (!o.quiet) {
    print_record(&rec, u);
    if (o.case_path)
      printf("body     I_o %.5g %s, R %.4g %s, alpha %.5f rad (from the case)\n", a.I_o, u->inertia, a.R,
             u->length, a.alpha);
    else
      printf("body     not given (no --case): no base forces, dK, s1, s2 or Eq 2-19\n");
    printf("\n half  t_peak [s]  theta_peak [rad]  T/4 [s]  xi [1]  |  impact  t [s]  approach [rad/s]  "
           "COR    dK [%s]  Ft [%s]  r Eq3-23\n", u->energy, u->force);
    size_t nr = a.half.nrows > a.impacts.nrows ? a.half.nrows : a.impacts.nrows;
    for (size_t i = 0; i < nr && i < 12; ++i) {
      if (i < a.half.nrows)
        printf(" %4zu  %10.4f  %16.5f  %7.4f  %6.4f  |", i + 1, wr_table_at(&a.half, i, 0),
               wr_table_at(&a.half, i, 1), wr_table_at(&a.half, i, 3), wr_table_at(&a.half, i, 4));
      else
        printf(" %4s  %10s  %16s  %7s  %6s  |", "", "", "", "", "");
      if (i < a.impacts.nrows)
        printf("  %6zu  %6.4f  %16.5f  %6.4f  %8.4g  %7.4g  %7.4f", i + 1, wr_table_at(&a.impacts, i, 0),
               wr_table_at(&a.impacts, i, 1), wr_table_at(&a.impacts, i, 3), wr_table_at(&a.impacts, i, 4),
               wr_table_at(&a.impacts, i, 5), wr_table_at(&a.impacts, i, 7));
      putchar('\n');
    }
    if (nr > 12) printf(" (%zu half cycles, %zu impacts in all)\n", a.half.nrows, a.impacts.nrows);
    printf("\ndecay    equivalent viscous damping xi = %.4f (Eq 2-17, %zu peaks); SRM COR with this decay "
           "%.4f (Eq 2-19); mean COR per impact %.4f\n", a.xi, a.sum.n_peaks, a.cor_decay, a.cor_mean);
    printf("impact   s1 = %.4g %s*s/rad (Eq 3-21), s2 = %.4g %s (Eq 3-22) over %d impacts after peaks "
           "> 0.005 rad\n", a.s1, u->force, a.s2, u->length, a.n_slope);
    printf("\nwrote %s/analysis_series.csv, analysis_impacts.csv, analysis_half_cycles.csv\n", dir);
  }
  wr_analysis_free(&a);
  wr_record_free(&rec);
  return rc;
}

/* ---- fit --------------------------------------------------------------------------------------------- */

static void json_metrics(FILE *f, const wr_fit_metrics *m) {
  fputs("{\"objective\": ", f); wr_json_num(f, m->objective);
  fputs(", \"nrms_theta\": ", f); wr_json_num(f, m->nrms_theta);
  fputs(", \"peak_envelope\": ", f); wr_json_num(f, m->peak_env);
  fputs(", \"quarter_period_rms\": ", f); wr_json_num(f, m->qp_rms);
  fputs(", \"quarter_period_max\": ", f); wr_json_num(f, m->qp_max);
  fputs(", \"quarter_period_per_half_cycle\": [", f);
  for (int k = 0; k < m->n_qp; ++k) { if (k) fputs(", ", f); wr_json_num(f, m->qp_err[k]); }
  fputs("], \"rms_led\": ", f); wr_json_num(f, m->rms_led);
  fputs(", \"rms_tendon\": ", f); wr_json_num(f, m->rms_tendon);
  fputc('}', f);
}

static void print_metrics(const char *label, const wr_fit_metrics *m, const wr_units *u) {
  printf("  %-7s NRMS(theta) %.4f   peak envelope %.4f   T/4 error rms %.4f max %+.4f (%d half cycles)", label,
         m->nrms_theta, m->peak_env, m->qp_rms, m->qp_max, m->n_qp);
  if (isfinite(m->rms_led)) printf("   LED rms %.3g %s", m->rms_led, u->length);
  if (isfinite(m->rms_tendon)) printf("   tendon rms %.3g %s", m->rms_tendon, u->force);
  putchar('\n');
}

static int make_spec(const mopts *o, wr_fit_spec *s) {
  memset(s, 0, sizeof *s);
  s->np = o->nfree;
  for (int k = 0; k < o->nfree; ++k) {
    s->ids[k] = (wr_param_id)wr_param_lookup(o->free_names[k]);
    s->lo[k] = o->free_lo[k], s->hi[k] = o->free_hi[k];
  }
  s->global_evals = o->global_evals;
  s->max_evals = o->max_runs;
  s->use_channels = !o->no_channels;
  s->release_fixed_point = o->release_fixed_point;
  return 0;
}

int cli_fit(int argc, char **argv) {
  mopts o;
  setvbuf(stdout, NULL, _IOLBF, 0); /* lines as they come, also into a pipe */
  if (parse_mopts(argc, argv, 2, &o) != 0) return EXIT_USAGE;
  if (o.nfree == 0) {
    fprintf(stderr, "winkrock: fit needs --free p1,p2,... (e.g. --free pad.modulus,pad.damping_ratio,release.t0)\n");
    return EXIT_USAGE;
  }
  if (diagnose_option_refused(&o)) return EXIT_USAGE;
  wr_model_def d;
  int rc = load_model(&o, &d);
  if (rc) return rc;
  wr_record rec;
  if ((rc = load_record(&o, &d, &rec))) return rc;
  char dir[1024];
  default_out(&o, "fit", dir, sizeof dir);
  if ((rc = mkout(&o, dir)) != 0) { /* before the work: a busy folder is said at once */
    wr_record_free(&rec);
    return rc;
  }
  wr_fit_spec spec;
  make_spec(&o, &spec);
  wr_fit_result fr;
  wr_error err;
  wr_status st = wr_fit(&d, NULL, &rec, &spec, &fr, &err);
  if (st != WR_OK) {
    cli_error(&err);
    wr_record_free(&rec);
    return cli_exit_for(st);
  }
  /* interrupted (SIGINT/SIGTERM): the best fit found so far is written, its
   * residual from one full run, and the exit status says so */
  int interrupted = wr_interrupt_requested();
  if (interrupted) wr_interrupt_clear();
  const wr_units *u = &d.units;
  if ((rc = mkout(&o, dir)) == 0) {
    wr_fit_metrics m;
    wr_table res;
    wr_fit_evaluate(&fr.def, &fr.extra, &rec, spec.use_channels, &m, &res, &err);
    rc = write_table(&res, dir, "fit_residual.csv");
    wr_table_free(&res);
    char path[1200];
    snprintf(path, sizeof path, "%s/fit.json", dir);
    wr_atomic at;
    wr_error aerr;
    FILE *f = wr_atomic_open(&at, path, &aerr);
    if (!f) { cli_error(&aerr); rc = EXIT_IO; }
    else {
      fputs("{\"case\": ", f); wr_json_str(f, o.case_path);
      fputs(", \"data\": ", f); wr_json_str(f, o.data_path);
      fputs(", \"parameters\": [", f);
      for (int k = 0; k < fr.np; ++k) {
        fprintf(f, "%s{\"name\": ", k ? ", " : "");
        wr_json_str(f, wr_param_describe(fr.ids[k])->name);
        fputs(", \"unit\": ", f); wr_json_str(f, wr_param_unit(fr.ids[k], u));
        fputs(", \"start\": ", f); wr_json_num(f, fr.start[k]);
        fputs(", \"value\": ", f); wr_json_num(f, fr.value[k]);
        fputs(", \"lower\": ", f); wr_json_num(f, fr.lo[k]);
        fputs(", \"upper\": ", f); wr_json_num(f, fr.hi[k]);
        fprintf(f, ", \"at_bound\": %s}", fr.at_bound[k] ? "true" : "false");
      }
      fputs("], \"before\": ", f); json_metrics(f, &fr.before);
      fputs(", \"after\": ", f); json_metrics(f, &fr.after);
      fprintf(f, ", \"runs\": %d, \"failed_runs\": %d, \"seconds\": %.3f, \"optimiser\": ", fr.runs, fr.failed_runs, fr.seconds);
      wr_json_str(f, fr.nlopt_name);
      fputs("}\n", f);
      if (wr_atomic_commit(&at, &aerr) != WR_OK) { cli_error(&aerr); rc = EXIT_IO; }
    }
  }
  if (!o.quiet) {
    print_record(&rec, u);
    printf("\nfit      %d parameters, %d model runs (%d failed), %.1f s (%.3f s per run); nlopt: %s\n", fr.np, fr.runs,
           fr.failed_runs, fr.seconds, fr.seconds / fr.runs, fr.nlopt_name);
    printf("  %-22s %14s %14s   %-8s %s\n", "parameter", "declared", "fitted", "unit", "bounds");
    for (int k = 0; k < fr.np; ++k)
      printf("  %-22s %14.6g %14.6g   %-8s [%g, %g]%s\n", wr_param_describe(fr.ids[k])->name, fr.start[k], fr.value[k],
             wr_param_unit(fr.ids[k], u), fr.lo[k], fr.hi[k], fr.at_bound[k] ? "  AT BOUND" : "");
    print_metrics("before", &fr.before, u);
    print_metrics("after", &fr.after, u);
    printf("\nwrote %s/fit.json, fit_residual.csv\n", dir);
  }
  wr_record_free(&rec);
  if (interrupted && rc == EXIT_OK) {
    fprintf(stderr, "winkrock: stopped: interrupted after %d runs: the best fit found so far was written to %s\n",
            fr.runs, dir);
    rc = EXIT_INTERRUPTED;
  }
  return rc;
}

/* ---- diagnose ------------------------------------------------------------------------------------------ */
static void diagnose_progress(void *ctx, const char *line) {
  (void)ctx;
  fprintf(stderr, "diagnose: %s\n", line);
}

int cli_diagnose(int argc, char **argv) {
  mopts o;
  setvbuf(stdout, NULL, _IOLBF, 0); /* lines as they come, also into a pipe */
  if (parse_mopts(argc, argv, 2, &o) != 0) return EXIT_USAGE;
  wr_model_def d;
  int rc = load_model(&o, &d);
  if (rc) return rc;
  /* the full DAE unless --formulation says otherwise: both give the same J
   * at the same parameters, but the condensed one's local searches stop
   * elsewhere (the bed's free control: declared fit NRMS 0.0016 against
   * 0.0008 with the full DAE, the drift record 0.0047 against 0.0034), and
   * the loop's verdicts follow the declared fit (docs/measured.md) */
  if (o.formulation < 0) d.solver.formulation = WR_FORMULATION_FULL, d.solver.tangential = WR_TANGENTIAL_SPRINGS;
  wr_record rec;
  if ((rc = load_record(&o, &d, &rec))) return rc;
  char dir[1024];
  default_out(&o, "diagnose", dir, sizeof dir);
  if ((rc = mkout(&o, dir)) != 0) { /* before the work: a busy folder is said at once */
    wr_record_free(&rec);
    return rc;
  }
  wr_diagnose_opts dopt = wr_default_diagnose_opts();
  if (o.nfree) {
    dopt.n_base = o.nfree;
    for (int k = 0; k < o.nfree; ++k) dopt.base[k] = (wr_param_id)wr_param_lookup(o.free_names[k]);
  }
  dopt.max_effects = o.max_effects;
  if (o.search >= 0) dopt.n_search = o.search; /* 0: every entry searched */
  dopt.only = o.only_effects;
  if (o.max_runs > 0) dopt.max_evals = o.max_runs;
  dopt.use_channels = !o.no_channels;
  if (o.no_window) dopt.window_scan = 0;
  if (o.no_window_stage) dopt.window_stage = 0;
  dopt.release_fixed_point = o.release_fixed_point;
  if (o.damping_profile < 0) dopt.damping_profile = 0;
  dopt.refine_ladder = o.refine_ladder;
  if (o.springs) dopt.springs_auto = 0; /* --springs N: that N, no choice */
  if (!o.quiet) dopt.progress = diagnose_progress;
  wr_diagnosis dg;
  wr_error err;
  wr_status st = wr_diagnose(&d, &rec, &dopt, &dg, &err);
  if (st != WR_OK) {
    cli_error(&err);
    wr_diagnosis_free(&dg);
    wr_record_free(&rec);
    return cli_exit_for(st);
  }
  if ((rc = mkout(&o, dir)) == 0) {
    rc = write_table(&dg.series, dir, "diagnose_series.csv");
    char path[1200];
    snprintf(path, sizeof path, "%s/diagnose.md", dir);
    wr_atomic at;
    wr_error aerr;
    FILE *f = wr_atomic_open(&at, path, &aerr);
    if (f) {
      wr_diagnosis_write_markdown(&dg, &d, o.case_path, o.data_path, f);
      if (wr_atomic_commit(&at, &aerr) != WR_OK) rc = EXIT_IO;
    } else {
      rc = EXIT_IO;
    }
    snprintf(path, sizeof path, "%s/diagnose.json", dir);
    f = wr_atomic_open(&at, path, &aerr);
    if (f) {
      wr_diagnosis_write_json(&dg, &d, o.case_path, o.data_path, f);
      if (wr_atomic_commit(&at, &aerr) != WR_OK) rc = EXIT_IO;
    } else {
      rc = EXIT_IO;
    }
    if (rc) fprintf(stderr, "winkrock: error: cannot write into '%s'\n", dir);
  }
  if (!o.quiet) {
    print_record(&rec, &d.units);
    putchar('\n');
    wr_diagnosis_write_markdown(&dg, &d, o.case_path, o.data_path, stdout);
    printf("\nwrote %s/diagnose.md, diagnose.json, diagnose_series.csv\n", dir);
  }
  if (o.plot && rc == 0) { /* the diagnose report figure (plots/wrplot diagnose DIR) */
    const char *args[] = {"diagnose", dir, NULL};
    rc = cli_plot(args, dir);
  }
  int interrupted = dg.interrupted || wr_interrupt_requested();
  int iround = dg.interrupted;
  wr_diagnosis_free(&dg);
  wr_record_free(&rec);
  if (interrupted && rc == EXIT_OK) {
    char when[40] = "";
    if (iround > 0) snprintf(when, sizeof when, " in round %d", iround);
    else if (iround < 0) snprintf(when, sizeof when, " after the rounds");
    fprintf(stderr, "winkrock: stopped: interrupted%s: the report in %s holds the effects kept before it; nothing "
                    "was decided on the fits the interrupt cut short\n", when, dir);
    rc = EXIT_INTERRUPTED;
  }
  return rc;
}
