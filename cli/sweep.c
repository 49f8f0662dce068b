/* winkrock sweep: an ensemble of runs on the machine's cores (issue 15, first
 * part; docs/sweep.md).
 *
 *   winkrock sweep SPEC.yaml [--jobs N] [--out DIR] [--resume]
 *
 * The spec (YAML, paths relative to it):
 *   case: ../cases/system1_free_3pct.yaml   # the base case
 *   models: [winkler, srm]                   # winkler, srm, srm-linear, mfrm, srm-cr
 *   records: [../cases/ground/elCentro.AT2]  # PEER .AT2 files, or globs ("set59" + "/" + "*.AT2")
 *   scales: [0.5, 1, 2]                      # or "LO:HI:N"
 *   duration: 10                             # optional [s]
 * One run per (model, record, scale), the record replacing the case's
 * horizontal ground motion.  Each finished run is a row of DIR/runs.csv,
 * written and flushed as it finishes (a crash loses the runs in flight only);
 * --resume skips the ids already there.  A run that fails is a row with its
 * status and message.  SIGINT/SIGTERM: no new run starts, the runs it stops
 * in flight are not rows (exit 8); --resume runs them and the rest. */
#include <errno.h>
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <yaml.h>

#include "cli.h"
#include "winkrock/case.h"
#include "winkrock/rigid.h"

#define SW_MAX_ITEMS 4096

typedef struct sw_run {
  char id[17];
  int model;            /* index into MODELS */
  const char *record;
  double scale;
} sw_run;

static const char *const MODELS[] = {"winkler", "srm", "srm-linear", "mfrm", "srm-cr", NULL};

typedef struct sw_ctx {
  const wr_model_def *def;
  double duration;
  sw_run *runs;
  int done, failed, interrupted; /* under the pool's lock, with the table */
  FILE *table;
} sw_ctx;

/* FNV-1a 64 of the run's parameters: its stable id */
static void run_id(sw_run *r) {
  char key[1200];
  const char *base = strrchr(r->record, '/');
  snprintf(key, sizeof key, "%s|%.1000s|%.9g", MODELS[r->model], base ? base + 1 : r->record, r->scale);
  unsigned long long h = 1469598103934665603ULL;
  for (const char *p = key; *p; ++p) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
  snprintf(r->id, sizeof r->id, "%016llx", h);
}

static const char *scalar_of(yaml_document_t *doc, yaml_node_t *n) {
  (void)doc;
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static yaml_node_t *get(yaml_document_t *doc, yaml_node_t *map, const char *key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
    const char *k = scalar_of(doc, yaml_document_get_node(doc, p->key));
    if (k && !strcmp(k, key)) return yaml_document_get_node(doc, p->value);
  }
  return NULL;
}

/* the items of a list (or one scalar) into out[]; returns their count or -1 */
static int items(yaml_document_t *doc, yaml_node_t *n, const char **out, int nmax) {
  if (!n) return 0;
  if (n->type == YAML_SCALAR_NODE) {
    out[0] = scalar_of(doc, n);
    return 1;
  }
  if (n->type != YAML_SEQUENCE_NODE) return -1;
  int k = 0;
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; ++it) {
    const char *s = scalar_of(doc, yaml_document_get_node(doc, *it));
    if (!s || k >= nmax) return -1;
    out[k++] = s;
  }
  return k;
}

static int fail_spec(const char *spec, const char *field, const char *msg) {
  fprintf(stderr, "winkrock: error: %s: %s [field: %s]\n", spec, msg, field);
  return EXIT_INPUT;
}

/* one run: its summary row (the caller holds no lock) */
static void run_one(const sw_ctx *c, const sw_run *r, char *row, size_t n) {
  wr_model_def d = *c->def;
  d.initial.drift = 0.0;
  if (c->duration > 0) d.solver.duration = c->duration;
  d.ground.h = wr_default_motion_def();
  d.ground.h.kind = WR_MOTION_SAMPLES;
  snprintf(d.ground.h.path, sizeof d.ground.h.path, "%s", r->record);
  d.ground.h.to_accel = d.units.g;
  d.ground.h.scale = r->scale;
  d.ground.v = wr_default_motion_def();
  wr_rigid_props rp = wr_body_rigid_props(&d.body, d.units.g);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  wr_error err;
  memset(&err, 0, sizeof err);
  wr_status st;
  double peak = 0, resid = NAN, t_over = NAN, steps = NAN, bal = NAN;
  int impacts = 0;
  if (r->model == 0) {
    wr_model *m;
    st = wr_model_create(&d, &m, &err);
    if (st == WR_OK) {
      wr_result res;
      st = wr_model_run(m, &res, &err);
      int ct = wr_table_col(&res.series, "theta");
      for (size_t i = 0; ct >= 0 && i < res.series.nrows; ++i) {
        double th = wr_table_at(&res.series, i, ct);
        peak = fmax(peak, fabs(th));
        if (i > 0) impacts += th * wr_table_at(&res.series, i - 1, ct) < 0;
      }
      if (res.series.nrows && ct >= 0) resid = wr_table_at(&res.series, res.series.nrows - 1, ct);
      steps = (double)res.stats.steps;
      bal = res.stats.max_balance_error;
      wr_result_free(&res);
      wr_model_destroy(m);
    }
  } else {
    wr_rigid_kind kinds[] = {WR_RIGID_SRM, WR_RIGID_SRM, WR_RIGID_SRM_LINEAR, WR_RIGID_MFRM, WR_RIGID_SRM_CR};
    wr_rigid_def rd = wr_model_rigid_def(&d, kinds[r->model]);
    rd.theta0 = 0.0;
    wr_motion_def gm;
    double *buf = NULL;
    st = wr_motion_load(&d.ground.h, "ground.horizontal", &gm, &buf, &err);
    if (st == WR_OK) {
      rd.ground_h = &gm;
      wr_table t;
      st = wr_rigid_run(&rd, &t, &err);
      int ct = wr_table_col(&t, "theta"), ce = wr_table_col(&t, "e_impact");
      for (size_t i = 0; ct >= 0 && i < t.nrows; ++i) peak = fmax(peak, fabs(wr_table_at(&t, i, ct)));
      if (t.nrows && ct >= 0) resid = wr_table_at(&t, t.nrows - 1, ct);
      impacts = ce >= 0 && t.nrows && wr_table_at(&t, t.nrows - 1, ce) > 0;
      wr_table_free(&t);
    }
    free(buf);
  }
  if (st == WR_OVERTURNED) t_over = err.time;
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  /* the message without commas or newlines (one CSV field) */
  char msg[200];
  snprintf(msg, sizeof msg, "%.199s", st == WR_OK ? "" : err.message);
  for (char *p = msg; *p; ++p)
    if (*p == ',' || *p == '\n' || *p == '"') *p = ';';
  const char *base = strrchr(r->record, '/');
  snprintf(row, n, "%s,%s,%s,%.9g,%s,%.6g,%d,%d,%.6g,%.6g,%.6g,%.6g,%.4f,%s\n", r->id, MODELS[r->model],
           base ? base + 1 : r->record, r->scale, wr_status_name(st), peak / rp.alpha, st == WR_OVERTURNED,
           st == WR_OVERTURNED && impacts > 0, t_over, resid, steps, bal, wall, msg);
}

static void run_task(void *ctx, int k, cli_pool *p) {
  sw_ctx *c = ctx;
  char row[1024];
  /* SIGINT/SIGTERM: no new run; a run it stopped is not a row (--resume redoes it) */
  if (wr_interrupt_requested()) return;
  run_one(c, &c->runs[k], row, sizeof row);
  int stopped = strstr(row, ",WR_INTERRUPTED,") != NULL;
  cli_pool_lock(p);
  if (stopped) {
    c->interrupted++;
  } else {
    fputs(row, c->table);
    fflush(c->table); /* a crash loses the runs in flight only */
    c->done++;
    c->failed += strstr(row, ",WR_ERR_") != NULL;
  }
  cli_pool_unlock(p);
}

int cli_sweep(int argc, char **argv) {
  const char *spec = NULL, *out = "out/sweep";
  int jobs = 1, resume = 0;
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  if (nc > 0) jobs = nc > 256 ? 256 : (int)nc;
  for (int i = 2; i < argc; ++i) {
    if (!strcmp(argv[i], "--jobs") && i + 1 < argc) {
      jobs = atoi(argv[++i]);
      if (jobs < 1 || jobs > 256) return fprintf(stderr, "winkrock sweep: --jobs 1..256\n"), EXIT_USAGE;
    } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else if (!strcmp(argv[i], "--resume")) {
      resume = 1;
    } else if (argv[i][0] != '-' && !spec) {
      spec = argv[i];
    } else {
      fprintf(stderr, "usage: winkrock sweep SPEC.yaml [--jobs N] [--out DIR] [--resume]\n");
      return EXIT_USAGE;
    }
  }
  if (!spec) {
    fprintf(stderr, "usage: winkrock sweep SPEC.yaml [--jobs N] [--out DIR] [--resume]\n");
    return EXIT_USAGE;
  }
  FILE *f = fopen(spec, "rb");
  if (!f) return fprintf(stderr, "winkrock: error: cannot open sweep spec '%s': %s\n", spec, strerror(errno)), EXIT_IO;
  yaml_parser_t yp;
  yaml_document_t doc;
  yaml_parser_initialize(&yp);
  yaml_parser_set_input_file(&yp, f);
  int ok = yaml_parser_load(&yp, &doc);
  fclose(f);
  yaml_parser_delete(&yp);
  if (!ok) return fail_spec(spec, "", "not a YAML document");
  int rc = EXIT_OK;
  wr_case c;
  wr_error err;
  char dirbuf[1024], path[2048];
  const char *slash = strrchr(spec, '/');
  snprintf(dirbuf, sizeof dirbuf, "%.*s", slash ? (int)(slash - spec) : 1, slash ? spec : ".");
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  static const char *const known[] = {"case", "models", "records", "scales", "duration", NULL};
  if (!root || root->type != YAML_MAPPING_NODE) {
    rc = fail_spec(spec, "", "the spec must be a mapping (case:, models:, records:, scales:)");
    goto done_doc;
  }
  for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; ++p) {
    const char *k = scalar_of(&doc, yaml_document_get_node(&doc, p->key));
    int hit = 0;
    for (int j = 0; k && known[j]; ++j) hit |= !strcmp(k, known[j]);
    if (!hit) {
      rc = fail_spec(spec, k ? k : "?", "unknown key (case, models, records, scales, duration)");
      goto done_doc;
    }
  }
  const char *case_rel = scalar_of(&doc, get(&doc, root, "case"));
  if (!case_rel) {
    rc = fail_spec(spec, "case", "missing 'case' (the base case file)");
    goto done_doc;
  }
  snprintf(path, sizeof path, "%s%s%s", case_rel[0] == '/' ? "" : dirbuf, case_rel[0] == '/' ? "" : "/", case_rel);
  if (wr_case_load(path, &c, &err) != WR_OK) {
    cli_error(&err);
    rc = cli_exit_for(err.status);
    goto done_doc;
  }
  const char *mods[16], *recs[SW_MAX_ITEMS], *scs[SW_MAX_ITEMS];
  int nm = items(&doc, get(&doc, root, "models"), mods, 16);
  int nr = items(&doc, get(&doc, root, "records"), recs, SW_MAX_ITEMS);
  int nsc = items(&doc, get(&doc, root, "scales"), scs, SW_MAX_ITEMS);
  if (nm == 0) mods[0] = "winkler", nm = 1;
  if (nm < 0 || nr <= 0 || nsc <= 0) {
    rc = fail_spec(spec, nm < 0 ? "models" : (nr <= 0 ? "records" : "scales"), "must be a non-empty list");
    goto done_doc;
  }
  int midx[16];
  for (int i = 0; i < nm; ++i) {
    midx[i] = -1;
    for (int j = 0; MODELS[j]; ++j)
      if (!strcmp(mods[i], MODELS[j])) midx[i] = j;
    if (midx[i] < 0) {
      rc = fail_spec(spec, "models", "a model must be winkler, srm, srm-linear, mfrm or srm-cr");
      goto done_doc;
    }
  }
  /* scales: numbers, or one "LO:HI:N" */
  double scale[SW_MAX_ITEMS];
  int ns = 0;
  double lo, hi;
  int n3;
  char tail;
  if (nsc == 1 && sscanf(scs[0], "%lf:%lf:%d%c", &lo, &hi, &n3, &tail) == 3) {
    if (!(lo > 0) || !(hi >= lo) || n3 < 1 || n3 > SW_MAX_ITEMS) {
      rc = fail_spec(spec, "scales", "LO:HI:N needs 0 < LO <= HI and 1 <= N");
      goto done_doc;
    }
    for (int k = 0; k < n3; ++k) scale[ns++] = n3 > 1 ? lo + (hi - lo) * k / (n3 - 1) : lo;
  } else {
    for (int k = 0; k < nsc; ++k) {
      char *e;
      scale[ns] = strtod(scs[k], &e);
      if (*e || !(scale[ns] > 0) || !isfinite(scale[ns])) {
        rc = fail_spec(spec, "scales", "a scale must be a number > 0");
        goto done_doc;
      }
      ++ns;
    }
  }
  double duration = NAN;
  const char *ds = scalar_of(&doc, get(&doc, root, "duration"));
  if (ds) {
    char *e;
    duration = strtod(ds, &e);
    if (*e || !(duration > 0)) {
      rc = fail_spec(spec, "duration", "must be a time > 0 [s]");
      goto done_doc;
    }
  }
  /* records: paths or globs, relative to the spec; each must exist before any run */
  static char recpath[SW_MAX_ITEMS][600];
  int nrec = 0;
  for (int i = 0; i < nr; ++i) {
    char pat[1200];
    snprintf(pat, sizeof pat, "%s%s%s", recs[i][0] == '/' ? "" : dirbuf, recs[i][0] == '/' ? "" : "/", recs[i]);
    glob_t g;
    int gr = glob(pat, 0, NULL, &g);
    if (gr != 0 || g.gl_pathc == 0) {
      globfree(&g);
      char msg[1400];
      snprintf(msg, sizeof msg, "no record matches '%s'", pat);
      rc = fail_spec(spec, "records", msg);
      goto done_doc;
    }
    for (size_t k = 0; k < g.gl_pathc && nrec < SW_MAX_ITEMS; ++k)
      snprintf(recpath[nrec++], sizeof recpath[0], "%s", g.gl_pathv[k]);
    globfree(&g);
  }
  int n = nm * nrec * ns;
  sw_run *runs = calloc((size_t)n, sizeof *runs);
  if (!runs) {
    rc = EXIT_SOLVER;
    goto done_doc;
  }
  int k = 0;
  for (int i = 0; i < nm; ++i)
    for (int j = 0; j < nrec; ++j)
      for (int q = 0; q < ns; ++q) {
        runs[k] = (sw_run){.model = midx[i], .record = recpath[j], .scale = scale[q]};
        run_id(&runs[k]);
        ++k;
      }
  rc = cli_out_begin(out, path);
  if (rc) {
    free(runs);
    goto done_doc;
  }
  char table[1200];
  snprintf(table, sizeof table, "%s/runs.csv", out);
  /* --resume: the ids already in the table are skipped (their rows kept) */
  int skipped = 0;
  FILE *old = resume ? fopen(table, "r") : NULL;
  if (old) {
    char line[1100];
    while (fgets(line, sizeof line, old)) {
      if (strlen(line) < 17 || line[16] != ',') continue;
      for (int q = 0; q < n; ++q)
        if (runs[q].record && !strncmp(line, runs[q].id, 16)) runs[q].record = NULL, ++skipped;
    }
    fclose(old);
  }
  int m = 0;
  for (int q = 0; q < n; ++q)
    if (runs[q].record) runs[m++] = runs[q];
  FILE *tf = fopen(table, old ? "a" : "w");
  if (!tf) {
    fprintf(stderr, "winkrock: error: cannot write %s: %s\n", table, strerror(errno));
    free(runs);
    rc = EXIT_IO;
    goto done_doc;
  }
  if (!old)
    fputs("id,model,record,scale [1],status,max_theta_over_alpha [1],overturned [1],overturned_after_impact [1],"
          "t_overturn [s],residual_theta [rad],steps [1],balance_error [1],wall [s],message\n", tf);
  fflush(tf);
  printf("sweep: %s: %d models x %d records x %d scales = %d runs (%d already in %s), %d threads\n", spec, nm, nrec,
         ns, n, skipped, table, jobs);
  sw_ctx cx = {.def = &c.model, .duration = duration, .runs = runs, .table = tf};
  cli_parallel(m, jobs, run_task, &cx);
  if (fclose(tf) != 0) rc = EXIT_IO;
  printf("sweep: %d runs done (%d failed: their rows say why); wrote %s\n", cx.done, cx.failed, table);
  if (wr_interrupt_requested() || cx.interrupted) {
    fprintf(stderr, "winkrock: sweep interrupted: %d of %d runs in %s (%d stopped in flight, not written); "
                    "--resume runs the rest\n", cx.done, m, table, cx.interrupted);
    rc = EXIT_INTERRUPTED;
  }
  free(runs);
done_doc:
  yaml_document_delete(&doc);
  return rc; /* main closes the output folder */
}
