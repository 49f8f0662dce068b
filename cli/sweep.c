/* winkrock sweep: an ensemble of runs on the machine's cores, or on MPI ranks
 * (issue 15; docs/sweep.md).
 *
 *   winkrock sweep SPEC.yaml [--jobs N] [--out DIR] [--resume]
 *   mpirun -np K winkrock sweep SPEC.yaml [--out DIR] [--resume]   (built with -DWR_MPI=ON)
 *
 * The spec (YAML, paths relative to it):
 *   case: ../cases/system1_free_3pct.yaml   # the base case
 *   models: [winkler, srm]                   # winkler, srm, srm-linear, mfrm, srm-cr
 *   records: [../cases/ground/elCentro.AT2]  # PEER .AT2 files, or globs; none: free rocking
 *   scales: [0.5, 1, 2]                      # or "LO:HI:N"
 *   vary:                                    # any parameter fit names, and initial.drift
 *     pad.modulus: [3000, 6000]              #   a list, "LO:HI:N", "log:LO:HI:N"
 *   samples: 20                              # or a Latin hypercube of vary's "LO:HI" / "log:LO:HI"
 *   seed: 1
 *   metrics: [max_theta_over_alpha, overturned]   # which to keep (default all)
 *   duration: 10                             # optional [s]
 *   output_rate: 1000                        # optional [1/s]
 * One run per (model, record, scale, point of vary), the record replacing the
 * case's horizontal ground motion.  Each finished run is a row of
 * DIR/runs.csv, written and flushed as it finishes (a crash loses the runs in
 * flight only); --resume skips the ids already there.  A run that fails is a
 * row with its status and message.  SIGINT/SIGTERM: no new run starts, the
 * runs it stops in flight are not rows (exit 8); --resume runs them and the
 * rest. */
#include <dirent.h>
#include <errno.h>
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <yaml.h>

#include "cli.h"
#include "sweep.h"

#define SW_MAX_ITEMS 4096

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

/* FNV-1a 64 of the run's parameters: its stable id */
static void run_id(const sw_spec *sp, sw_run *r) {
  char key[2000];
  size_t k = (size_t)snprintf(key, sizeof key, "%s|%.600s|%.9g", sw_model_names[r->model],
                              r->rec >= 0 ? sp->recs[r->rec].base : "-", r->scale);
  for (int q = 0; q < sp->nvary && k < sizeof key; ++q)
    k += (size_t)snprintf(key + k, sizeof key - k, "|%s=%.9g", sp->vname[q], r->val[q]);
  unsigned long long h = 1469598103934665603ULL;
  for (const char *p = key; *p; ++p) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
  snprintf(r->id, sizeof r->id, "%016llx", h);
}

/* splitmix64: the Latin hypercube's permutations and jitter, from the seed */
static unsigned long long next_u64(unsigned long long *s) {
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
static double next_unit(unsigned long long *s) { return (double)(next_u64(s) >> 11) * 0x1.0p-53; }

static int parse_num(const char *s, double *v) {
  char *e;
  if (!s || !*s) return -1;
  *v = strtod(s, &e);
  return *e || !isfinite(*v) ? -1 : 0;
}

/* a vary entry: a list of numbers, "LO:HI:N" or "log:LO:HI:N" (grid), or
 * "LO:HI" / "log:LO:HI" (samples); values into v (nv), bounds into lo, hi */
static int vary_values(yaml_document_t *doc, yaml_node_t *n, int lhs, double *v, int *nv, double *lo, double *hi,
                       int *logscale) {
  *nv = 0;
  *logscale = 0;
  const char *s = scalar_of(doc, n);
  if (n && n->type == YAML_SEQUENCE_NODE) {
    if (lhs) return -1;
    const char *it[SW_MAX_ITEMS];
    int k = items(doc, n, it, SW_MAX_ITEMS);
    if (k <= 0) return -1;
    for (int i = 0; i < k; ++i)
      if (parse_num(it[i], &v[i])) return -1;
    *nv = k;
    return 0;
  }
  if (!s) return -1;
  if (!strncmp(s, "log:", 4)) *logscale = 1, s += 4;
  double a, b;
  int cnt;
  char tail;
  if (lhs) {
    if (sscanf(s, "%lf:%lf%c", &a, &b, &tail) != 2) return -1;
    cnt = 0;
  } else if (sscanf(s, "%lf:%lf:%d%c", &a, &b, &cnt, &tail) == 3) {
    if (cnt < 1 || cnt > SW_MAX_ITEMS) return -1;
  } else if (!*logscale && parse_num(s, &v[0]) == 0) {
    *nv = 1;
    *lo = *hi = v[0];
    return 0;
  } else {
    return -1;
  }
  if (!isfinite(a) || !isfinite(b) || b < a || (*logscale && !(a > 0))) return -1;
  *lo = a, *hi = b;
  for (int i = 0; i < cnt; ++i) {
    double u = cnt > 1 ? (double)i / (cnt - 1) : 0.0;
    v[i] = *logscale ? exp(log(a) + u * log(b / a)) : a + u * (b - a);
  }
  *nv = cnt;
  return 0;
}

/* a value of a varied parameter, tried on the base case before any run: the
 * model (or the rigid model's definition) must accept it */
static int check_value(const sw_spec *sp, int param, const char *name, double v, int winkler, const char *spec) {
  wr_model_def d = sp->c.model;
  wr_error err;
  memset(&err, 0, sizeof err);
  wr_status st = sw_set_param(&d, param, v, &err);
  /* (a pulse ratio does not change the definition) */
  int pulse = param == SW_VAR_PULSE_FR || param == SW_VAR_PULSE_AR;
  if (st == WR_OK && winkler && !pulse) st = sw_try_model(d, &err);
  if (st != WR_OK) {
    char field[96], msg[700];
    snprintf(field, sizeof field, "vary.%s", name);
    snprintf(msg, sizeof msg, "%s = %g is refused by the case: %s", name, v, err.message);
    return fail_spec(spec, field, msg);
  }
  return EXIT_OK;
}

void sw_spec_free(sw_spec *sp) {
  for (int i = 0; i < sp->nrec; ++i) free(sp->recs[i].buf);
  free(sp->recs);
  free(sp->runs);
  memset(sp, 0, sizeof *sp);
}

/* longest first; equal costs by id (the same order on every rank) */
static int cmp_cost(const void *a, const void *b) {
  const sw_run *ra = a, *rb = b;
  if (ra->cost != rb->cost) return (ra->cost < rb->cost) - (ra->cost > rb->cost);
  return strcmp(ra->id, rb->id);
}

int sw_spec_load(const char *spec, sw_spec *sp) {
  memset(sp, 0, sizeof *sp);
  sp->duration = sp->output_rate = NAN;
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
  wr_error err;
  char dirbuf[1024], path[2048];
  const char *slash = strrchr(spec, '/');
  snprintf(dirbuf, sizeof dirbuf, "%.*s", slash ? (int)(slash - spec) : 1, slash ? spec : ".");
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  static const char *const known[] = {"case", "models", "records", "scales", "duration", "vary", "samples",
                                      "seed", "metrics", "output_rate", NULL};
  double *vals[SW_MAX_VARY] = {0};
  int nval[SW_MAX_VARY] = {0};
  double vlo[SW_MAX_VARY], vhi[SW_MAX_VARY];
  int vlog[SW_MAX_VARY];
  if (!root || root->type != YAML_MAPPING_NODE) {
    rc = fail_spec(spec, "", "the spec must be a mapping (case:, models:, records:, scales:, vary:)");
    goto done;
  }
  for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; ++p) {
    const char *k = scalar_of(&doc, yaml_document_get_node(&doc, p->key));
    int hit = 0;
    for (int j = 0; k && known[j]; ++j) hit |= !strcmp(k, known[j]);
    if (!hit) {
      rc = fail_spec(spec, k ? k : "?",
                     "unknown key (case, models, records, scales, vary, samples, seed, metrics, duration, output_rate)");
      goto done;
    }
  }
  const char *case_rel = scalar_of(&doc, get(&doc, root, "case"));
  if (!case_rel) {
    rc = fail_spec(spec, "case", "missing 'case' (the base case file)");
    goto done;
  }
  snprintf(path, sizeof path, "%s%s%s", case_rel[0] == '/' ? "" : dirbuf, case_rel[0] == '/' ? "" : "/", case_rel);
  snprintf(sp->case_path, sizeof sp->case_path, "%s", path);
  if (wr_case_load(path, &sp->c, &err) != WR_OK) {
    cli_error(&err);
    rc = cli_exit_for(err.status);
    goto done;
  }
  sp->loaded = 1;
  sp->c.model.has_geometry = sp->c.has_geometry; /* a flexible mode of a varied EI needs the column */
  sp->c.model.geometry = sp->c.geometry;
  const char *mods[16], *recs[SW_MAX_ITEMS], *scs[SW_MAX_ITEMS];
  int nm = items(&doc, get(&doc, root, "models"), mods, 16);
  yaml_node_t *rnode = get(&doc, root, "records"), *snode = get(&doc, root, "scales");
  int nr = items(&doc, rnode, recs, SW_MAX_ITEMS);
  int nsc = items(&doc, snode, scs, SW_MAX_ITEMS);
  if (nm == 0 && get(&doc, root, "models")) nm = -1; /* models: [] */
  if (nm == 0) mods[0] = "winkler", nm = 1;
  if (nm < 0 || (rnode && nr <= 0) || (snode && nsc <= 0) || (rnode && !snode)) {
    rc = fail_spec(spec, nm < 0 ? "models" : (rnode && nr <= 0 ? "records" : "scales"),
                   rnode && !snode ? "records need scales (a list, or LO:HI:N)" : "must be a non-empty list");
    goto done;
  }
  if (!rnode && snode) {
    rc = fail_spec(spec, "scales", "scales need records (without records the runs are free rocking)");
    goto done;
  }
  int midx[16];
  int any_winkler = 0;
  for (int i = 0; i < nm; ++i) {
    midx[i] = -1;
    for (int j = 0; sw_model_names[j]; ++j)
      if (!strcmp(mods[i], sw_model_names[j])) midx[i] = j;
    if (midx[i] < 0) {
      rc = fail_spec(spec, "models", "a model must be winkler, srm, srm-linear, mfrm or srm-cr");
      goto done;
    }
    any_winkler |= midx[i] == 0;
  }
  sp->nmodels = nm;
  /* scales: numbers, or one "LO:HI:N" */
  static double scale[SW_MAX_ITEMS];
  int ns = 0;
  if (!rnode) {
    scale[ns++] = 1.0;
  } else if (nsc == 1 && strchr(scs[0], ':')) {
    double lo, hi;
    int n3;
    char tail;
    if (sscanf(scs[0], "%lf:%lf:%d%c", &lo, &hi, &n3, &tail) != 3 || !(lo > 0) || !(hi >= lo) || n3 < 1 ||
        n3 > SW_MAX_ITEMS) {
      rc = fail_spec(spec, "scales", "LO:HI:N needs 0 < LO <= HI and 1 <= N");
      goto done;
    }
    for (int k = 0; k < n3; ++k) scale[ns++] = n3 > 1 ? lo + (hi - lo) * k / (n3 - 1) : lo;
  } else {
    for (int k = 0; k < nsc; ++k) {
      if (parse_num(scs[k], &scale[ns]) || !(scale[ns] > 0)) {
        rc = fail_spec(spec, "scales", "a scale must be a number > 0");
        goto done;
      }
      ++ns;
    }
  }
  const char *ds = scalar_of(&doc, get(&doc, root, "duration"));
  if (ds && (parse_num(ds, &sp->duration) || !(sp->duration > 0))) {
    rc = fail_spec(spec, "duration", "must be a time > 0 [s]");
    goto done;
  }
  const char *os = scalar_of(&doc, get(&doc, root, "output_rate"));
  if (os && (parse_num(os, &sp->output_rate) || !(sp->output_rate > 0) || sp->output_rate > 1e6)) {
    rc = fail_spec(spec, "output_rate", "must be a rate in (0, 1e6] [1/s]");
    goto done;
  }
  /* samples / seed: a Latin hypercube over vary's bounds */
  const char *ss = scalar_of(&doc, get(&doc, root, "samples"));
  double dv;
  if (ss && (parse_num(ss, &dv) || dv < 1 || dv > 1e6 || dv != floor(dv))) {
    rc = fail_spec(spec, "samples", "must be a whole number of samples, 1 to 1e6");
    goto done;
  }
  sp->samples = ss ? (long)dv : 0;
  const char *sd = scalar_of(&doc, get(&doc, root, "seed"));
  if (sd && (parse_num(sd, &dv) || dv < 0 || dv != floor(dv) || dv > 9e15)) {
    rc = fail_spec(spec, "seed", "must be a whole number >= 0");
    goto done;
  }
  sp->seed = sd ? (unsigned long long)dv : 1ULL;
  /* vary: parameter -> values */
  yaml_node_t *vnode = get(&doc, root, "vary");
  if (vnode && vnode->type != YAML_MAPPING_NODE) {
    rc = fail_spec(spec, "vary", "must be a mapping of parameter: values");
    goto done;
  }
  if (sp->samples && !vnode) {
    rc = fail_spec(spec, "samples", "a Latin hypercube needs vary: parameters with LO:HI bounds");
    goto done;
  }
  for (yaml_node_pair_t *p = vnode ? vnode->data.mapping.pairs.start : NULL; vnode && p < vnode->data.mapping.pairs.top;
       ++p) {
    const char *name = scalar_of(&doc, yaml_document_get_node(&doc, p->key));
    char field[96];
    snprintf(field, sizeof field, "vary.%.80s", name ? name : "?");
    if (sp->nvary >= SW_MAX_VARY) {
      rc = fail_spec(spec, field, "at most 8 varied parameters");
      goto done;
    }
    int q = sp->nvary;
    int id = !name ? -1
           : !strcmp(name, "initial.drift") ? SW_VAR_DRIFT
           : !strcmp(name, "pulse.freq_ratio") ? SW_VAR_PULSE_FR
           : !strcmp(name, "pulse.accel_ratio") ? SW_VAR_PULSE_AR : wr_param_lookup(name);
    if (id == WR_PAR_OFFSET || id == WR_PAR_DRIFT || id == WR_PAR_T0) {
      rc = fail_spec(spec, field, "a record's nuisance (sensor.*, release.t0), not a parameter of the model");
      goto done;
    }
    if (id == -1) {
      rc = fail_spec(spec, field,
                     "unknown parameter (those `winkrock fit` names, initial.drift, pulse.freq_ratio, pulse.accel_ratio)");
      goto done;
    }
    for (int j = 0; j < q; ++j)
      if (sp->vparam[j] == id) {
        rc = fail_spec(spec, field, "varied twice");
        goto done;
      }
    vals[q] = malloc(SW_MAX_ITEMS * sizeof **vals);
    if (!vals[q]) {
      rc = EXIT_SOLVER;
      goto done;
    }
    if (vary_values(&doc, yaml_document_get_node(&doc, p->value), sp->samples > 0, vals[q], &nval[q], &vlo[q],
                    &vhi[q], &vlog[q])) {
      rc = fail_spec(spec, field,
                     sp->samples ? "with samples: a range \"LO:HI\" or \"log:LO:HI\" (0 < LO for log)"
                                 : "a list of numbers, \"LO:HI:N\" or \"log:LO:HI:N\" (HI >= LO; 0 < LO for log)");
      goto done;
    }
    snprintf(sp->vname[q], sizeof sp->vname[q], "%s", name);
    sp->vparam[q] = id;
    sp->nvary++;
    /* each value (a grid) or both bounds (samples) tried on the base case */
    /* (a long grid: its first and last values, the range's ends) */
    int nchk = sp->samples ? 2 : nval[q] > 64 ? 2 : nval[q];
    for (int i = 0; i < nchk; ++i) {
      double v = sp->samples ? (i ? vhi[q] : vlo[q]) : nval[q] > 64 ? vals[q][i ? nval[q] - 1 : 0] : vals[q][i];
      rc = check_value(sp, id, name, v, any_winkler, spec);
      if (rc) goto done;
    }
  }
  if (sp->samples && sp->nvary == 0) {
    rc = fail_spec(spec, "vary", "a Latin hypercube (samples:) needs at least one varied parameter");
    goto done;
  }
  /* a pulse grid: both ratios, no records; the case's pulse shape (or one sine) */
  int nfr = 0, nar = 0;
  for (int q = 0; q < sp->nvary; ++q) nfr += sp->vparam[q] == SW_VAR_PULSE_FR, nar += sp->vparam[q] == SW_VAR_PULSE_AR;
  if (nfr != nar) {
    rc = fail_spec(spec, nfr ? "vary.pulse.accel_ratio" : "vary.pulse.freq_ratio",
                   "a pulse grid varies both pulse.freq_ratio and pulse.accel_ratio");
    goto done;
  }
  if (nfr && rnode) {
    rc = fail_spec(spec, "records", "a pulse grid (vary: pulse.*) takes no records");
    goto done;
  }
  sp->pulse = nfr > 0;
  if (sp->pulse) {
    sp->pulse_def = wr_default_motion_def();
    sp->pulse_def.kind = WR_MOTION_PULSE;
    sp->pulse_def.shape = WR_PULSE_ONE_SINE;
    sp->pulse_def.cycles = 1;
    if (sp->c.model.ground.h.kind == WR_MOTION_PULSE) {
      sp->pulse_def.shape = sp->c.model.ground.h.shape;
      sp->pulse_def.cycles = sp->c.model.ground.h.cycles;
      sp->pulse_def.gamma = sp->c.model.ground.h.gamma;
      sp->pulse_def.phase = sp->c.model.ground.h.phase;
    }
  }
  /* metrics: which to keep */
  const char *mets[SW_M_COUNT + 8];
  yaml_node_t *mnode = get(&doc, root, "metrics");
  int nmet = items(&doc, mnode, mets, SW_M_COUNT + 8);
  if (mnode && nmet <= 0) {
    rc = fail_spec(spec, "metrics", "must be a non-empty list of metric names (docs/sweep.md)");
    goto done;
  }
  for (int k = 0; k < SW_M_COUNT; ++k) sp->metric_on[k] = !mnode;
  for (int i = 0; i < nmet; ++i) {
    int hit = -1;
    for (int k = 0; k < SW_M_COUNT; ++k)
      if (!strcmp(mets[i], sw_metric_name(k, NULL))) hit = k;
    if (hit < 0) {
      char msg[200];
      snprintf(msg, sizeof msg, "unknown metric '%.100s' (docs/sweep.md lists them)", mets[i]);
      rc = fail_spec(spec, "metrics", msg);
      goto done;
    }
    sp->metric_on[hit] = 1;
  }
  /* records: paths or globs, relative to the spec; each must exist, and is
   * read once here (one that cannot be read makes failed rows, not a failed spec) */
  sp->recs = calloc(SW_MAX_ITEMS, sizeof *sp->recs);
  if (!sp->recs) {
    rc = EXIT_SOLVER;
    goto done;
  }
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
      goto done;
    }
    for (size_t k = 0; k < g.gl_pathc; ++k) {
      const char *b = strrchr(g.gl_pathv[k], '/');
      b = b ? b + 1 : g.gl_pathv[k];
      char msg[1400];
      msg[0] = 0;
      if (sp->nrec >= SW_MAX_ITEMS)
        snprintf(msg, sizeof msg, "more than %d records", SW_MAX_ITEMS);
      else if (strlen(g.gl_pathv[k]) >= sizeof sp->recs[0].path)
        snprintf(msg, sizeof msg, "a record's path is longer than 511 characters");
      else if (strpbrk(b, ",\"\n\r"))
        snprintf(msg, sizeof msg, "a record's file name has a comma, quote or newline (a field of runs.csv): '%s'", b);
      /* the table names a record by its file name, and its runs' ids hash it */
      for (int q = 0; !msg[0] && q < sp->nrec; ++q)
        if (!strcmp(sp->recs[q].base, b))
          snprintf(msg, sizeof msg, "two records with one file name '%s' (%s, %s): the table could not tell them apart",
                   b, sp->recs[q].path, g.gl_pathv[k]);
      if (msg[0]) {
        globfree(&g);
        rc = fail_spec(spec, "records", msg);
        goto done;
      }
      sw_record *r = &sp->recs[sp->nrec++];
      snprintf(r->path, sizeof r->path, "%s", g.gl_pathv[k]);
      b = strrchr(r->path, '/');
      r->base = b ? b + 1 : r->path;
      wr_motion_def in = wr_default_motion_def();
      in.kind = WR_MOTION_SAMPLES;
      memcpy(in.path, r->path, sizeof in.path);
      in.to_accel = sp->c.model.units.g;
      memset(&r->err, 0, sizeof r->err);
      r->ok = wr_motion_load(&in, "ground.horizontal", &r->m, &r->buf, &r->err) == WR_OK;
      r->pga = NAN;
      if (r->ok) {
        double pga = 0;
        for (size_t j = 0; j < r->m.n; ++j) pga = fmax(pga, fabs(r->m.a[j]));
        r->pga = pga / sp->c.model.units.g;
        r->length = wr_motion_end(&r->m);
      }
    }
    globfree(&g);
  }
  /* the runs: models x records x scales x (the grid of vary, or its samples) */
  const long max_runs = 10000000L;
  long npts = 1;
  if (sp->samples) {
    npts = sp->samples;
  } else {
    for (int q = 0; q < sp->nvary && npts <= max_runs; ++q) npts = npts > max_runs / nval[q] ? max_runs + 1 : npts * nval[q];
  }
  long nrec_eff = sp->nrec ? sp->nrec : 1;
  long n = npts;
  long factors[3] = {nm, nrec_eff, ns};
  for (int q = 0; q < 3 && n <= max_runs; ++q) n = n > max_runs / factors[q] ? max_runs + 1 : n * factors[q];
  if (n > max_runs) {
    rc = fail_spec(spec, "vary", "more than 10^7 runs (models x records x scales x the points of vary)");
    goto done;
  }
  /* the points of vary: a grid in odometer order, or a Latin hypercube */
  double *pts = calloc((size_t)(npts * (sp->nvary ? sp->nvary : 1)), sizeof *pts);
  sp->runs = calloc((size_t)n, sizeof *sp->runs);
  if (!pts || !sp->runs) {
    free(pts);
    rc = EXIT_SOLVER;
    goto done;
  }
  if (sp->samples) {
    unsigned long long st = sp->seed;
    long *perm = malloc((size_t)npts * sizeof *perm);
    if (!perm) {
      free(pts);
      rc = EXIT_SOLVER;
      goto done;
    }
    for (int q = 0; q < sp->nvary; ++q) {
      for (long i = 0; i < npts; ++i) perm[i] = i;
      for (long i = npts - 1; i > 0; --i) { /* Fisher-Yates */
        long j = (long)(next_u64(&st) % (unsigned long long)(i + 1));
        long t = perm[i];
        perm[i] = perm[j], perm[j] = t;
      }
      for (long i = 0; i < npts; ++i) {
        double u = ((double)perm[i] + next_unit(&st)) / (double)npts; /* one sample per stratum */
        pts[i * sp->nvary + q] = vlog[q] ? exp(log(vlo[q]) + u * log(vhi[q] / vlo[q])) : vlo[q] + u * (vhi[q] - vlo[q]);
      }
    }
    free(perm);
  } else {
    for (long i = 0; i < npts; ++i) {
      long rest = i;
      for (int q = sp->nvary - 1; q >= 0; --q) {
        pts[i * sp->nvary + q] = vals[q][rest % nval[q]];
        rest /= nval[q];
      }
    }
  }
  long k = 0;
  for (int i = 0; i < nm; ++i)
    for (long j = 0; j < nrec_eff; ++j)
      for (int q = 0; q < ns; ++q)
        for (long v = 0; v < npts; ++v) {
          sw_run *r = &sp->runs[k++];
          r->model = midx[i];
          r->rec = sp->nrec ? (int)j : -1;
          r->scale = sp->nrec ? scale[q] : 0.0;
          for (int c = 0; c < sp->nvary; ++c) r->val[c] = pts[v * sp->nvary + c];
          run_id(sp, r);
          double len = isfinite(sp->duration) ? sp->duration
                       : (r->rec >= 0 && sp->recs[r->rec].ok ? sp->recs[r->rec].length + SW_AFTER_RECORD
                                                             : sp->c.model.solver.duration);
          r->cost = len * (r->model == 0 ? 100.0 : 1.0);
        }
  /* the whole first and last point of vary (a grid's corners, the
   * hypercube's first and last samples), every parameter set together as a run
   * sets them: a combination the case refuses fails here, not in every row */
  for (int corner = 0; corner < 2 && sp->nvary && any_winkler; ++corner) {
    wr_model_def d = sp->c.model;
    wr_error e2;
    memset(&e2, 0, sizeof e2);
    wr_status st = sw_set_point(sp, &d, &pts[(corner ? npts - 1 : 0) * sp->nvary], &e2);
    if (st == WR_OK) st = sw_try_model(d, &e2);
    if (st != WR_OK) {
      char msg[700];
      snprintf(msg, sizeof msg, "the %s point of vary together is refused by the case: %s", corner ? "last" : "first",
               e2.message);
      free(pts);
      rc = fail_spec(spec, "vary", msg);
      goto done;
    }
  }
  free(pts);
  sp->nruns = (int)n;
  /* every run once: the same parameters twice (scales: [1, 1], a value
   * listed twice) would share an id, and --resume would take one for both */
  {
    char (*ids)[17] = malloc((size_t)n * sizeof *ids);
    if (!ids) {
      rc = EXIT_SOLVER;
      goto done;
    }
    for (long q = 0; q < n; ++q) memcpy(ids[q], sp->runs[q].id, 17);
    qsort(ids, (size_t)n, sizeof *ids, (int (*)(const void *, const void *))strcmp);
    long dup = -1;
    for (long q = 1; q < n && dup < 0; ++q)
      if (!strcmp(ids[q], ids[q - 1])) dup = q;
    if (dup >= 0) {
      char msg[300];
      snprintf(msg, sizeof msg, "two runs with the same parameters (id %s): a scale, a record or a varied value "
                                "listed twice", ids[dup]);
      free(ids);
      rc = fail_spec(spec, "scales/records/vary", msg);
      goto done;
    }
    free(ids);
  }
  /* longest first (a cost estimate: the duration, a Winkler run 100x a rigid one) */
  qsort(sp->runs, (size_t)n, sizeof *sp->runs, cmp_cost);
done:
  for (int q = 0; q < SW_MAX_VARY; ++q) free(vals[q]);
  yaml_document_delete(&doc);
  if (rc) sw_spec_free(sp);
  return rc;
}

void sw_header(const sw_spec *sp, char *buf, size_t n) {
  const wr_units *u = &sp->c.model.units;
  size_t k = (size_t)snprintf(buf, n, "id,model,record,scale [1],pga [g]");
  for (int q = 0; q < sp->nvary && k < n; ++q) {
    const char *unit = sp->vparam[q] < 0 ? "1" : wr_param_unit((wr_param_id)sp->vparam[q], u);
    k += (size_t)snprintf(buf + k, n - k, ",%s [%s]", sp->vname[q], unit);
  }
  if (k < n) k += (size_t)snprintf(buf + k, n - k, ",status");
  for (int q = 0; q < SW_M_COUNT && k < n; ++q) {
    if (!sp->metric_on[q]) continue;
    char kind;
    const char *name = sw_metric_name(q, &kind);
    const char *unit = kind == 'r' ? "rad" : kind == 's' ? "s" : kind == 'F' ? u->force
                     : kind == 'L' ? u->length : kind == 'M' ? u->moment : "1";
    k += (size_t)snprintf(buf + k, n - k, ",%s [%s]", name, unit);
  }
  if (k < n) snprintf(buf + k, n - k, ",wall [s],message\n");
}

static int cmp_run_id(const void *a, const void *b) {
  return strcmp(((const sw_run *const *)a)[0]->id, ((const sw_run *const *)b)[0]->id);
}

int sw_mark_done(sw_spec *sp, const char *path) {
  FILE *old = fopen(path, "r");
  if (!old) return 0;
  /* the runs by id, for a binary search per line (a 10^6-run table) */
  sw_run **by = malloc((size_t)(sp->nruns ? sp->nruns : 1) * sizeof *by);
  if (!by) {
    fclose(old);
    return -1;
  }
  for (int q = 0; q < sp->nruns; ++q) by[q] = &sp->runs[q];
  qsort(by, (size_t)sp->nruns, sizeof *by, cmp_run_id);
  int skipped = 0, foreign = 0;
  char line[SW_ROW];
  sw_run key;
  const sw_run *kp = &key;
  while (fgets(line, sizeof line, old)) {
    if (strlen(line) < 17 || line[16] != ',') continue;
    memcpy(key.id, line, 16);
    key.id[16] = 0;
    sw_run **hit = bsearch(&kp, by, (size_t)sp->nruns, sizeof *by, cmp_run_id);
    if (!hit) ++foreign;
    else if (!(*hit)->skip) (*hit)->skip = 1, ++skipped;
  }
  fclose(old);
  free(by);
  if (foreign)
    fprintf(stderr, "winkrock: note: --resume: %s holds %d rows of runs this spec does not make (kept)\n", path,
            foreign);
  return skipped;
}

/* what changes a run's result but not its id: the case file's bytes, the
 * duration, the output rate (FNV-1a 64; DIR/runs.key beside the table) */
static unsigned long long spec_key(const sw_spec *sp) {
  unsigned long long h = 1469598103934665603ULL;
  FILE *f = fopen(sp->case_path, "rb");
  int c;
  while (f && (c = fgetc(f)) != EOF) h = (h ^ (unsigned char)c) * 1099511628211ULL;
  if (f) fclose(f);
  char more[200];
  snprintf(more, sizeof more, "|%.17g|%.17g", sp->duration, sp->output_rate);
  for (const char *p = more; *p; ++p) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
  return h;
}

static int resume_table(sw_spec *sp, const char *table, const char *header, int resume, FILE **tf, int *skipped,
                        int *fresh) {
  *tf = NULL;
  *skipped = 0;
  char keypath[1300], keytext[40];
  snprintf(keypath, sizeof keypath, "%.1200s", table);
  char *slash = strrchr(keypath, '/');
  snprintf(slash ? slash + 1 : keypath, sizeof keypath - (size_t)(slash ? slash + 1 - keypath : 0), "runs.key");
  snprintf(keytext, sizeof keytext, "%016llx\n", spec_key(sp));
  FILE *old = resume ? fopen(table, "r+") : NULL;
  if (old) {
    /* the table must be this case's, duration's and output rate's */
    FILE *kf = fopen(keypath, "r");
    char got[40] = "";
    int same_key = kf && fgets(got, sizeof got, kf) && !strcmp(got, keytext);
    if (kf) fclose(kf);
    if (!same_key) {
      fclose(old);
      fprintf(stderr, "winkrock: error: --resume: %s was made from another case file, duration or output rate "
                      "(%s differs or is missing); resume into a fresh --out\n", table, keypath);
      return EXIT_INPUT;
    }
  }
  if (old) {
    /* the table's header must be this spec's; a last line cut short (a
     * crash in the middle of a write) is dropped, so that its run is redone */
    char line[SW_ROW];
    int same = fgets(line, sizeof line, old) && !strcmp(line, header);
    long keep = 0, pos = ftell(old);
    while (same && fgets(line, sizeof line, old)) {
      pos = ftell(old);
      if (strchr(line, '\n')) keep = pos;
    }
    if (same && keep == 0) keep = (long)strlen(header);
    if (same && keep < pos) {
      fprintf(stderr, "winkrock: note: --resume: the last line of %s was cut short; its run is redone\n", table);
      fflush(old);
      if (ftruncate(fileno(old), keep) != 0) same = 0;
    }
    fclose(old);
    if (!same) {
      fprintf(stderr, "winkrock: error: --resume: %s has other columns than this spec's table (or could not be "
                      "mended); resume into a fresh --out\n", table);
      return EXIT_INPUT;
    }
    *skipped = sw_mark_done(sp, table);
    if (*skipped < 0) return EXIT_SOLVER;
  } else {
    FILE *kf = fopen(keypath, "w");
    if (!kf || fputs(keytext, kf) < 0 || fclose(kf) != 0) {
      fprintf(stderr, "winkrock: error: cannot write %s: %s\n", keypath, strerror(errno));
      return EXIT_IO;
    }
  }
  *fresh = !old;
  *tf = fopen(table, old ? "a" : "w");
  if (!*tf) {
    fprintf(stderr, "winkrock: error: cannot write %s: %s\n", table, strerror(errno));
    return EXIT_IO;
  }
  cli_out_register(table);
  cli_out_register(keypath);
  if ((!old && fputs(header, *tf) < 0) || fflush(*tf) != 0) {
    fprintf(stderr, "winkrock: error: cannot write %s: %s\n", table, strerror(errno));
    fclose(*tf);
    *tf = NULL;
    return EXIT_IO;
  }
  return EXIT_OK;
}

int sw_open_table(sw_spec *sp, const char *out, const char *spec, int resume, char *table, size_t n, FILE **tf,
                  int **todo, int *m, int *skipped) {
  *tf = NULL, *todo = NULL, *m = 0, *skipped = 0;
  int rc = cli_out_begin(out, spec);
  if (rc) return rc;
  if (sp->series_dir[0] && cli_mkdirs(sp->series_dir) != 0) {
    fprintf(stderr, "winkrock: error: cannot create %s\n", sp->series_dir);
    return EXIT_IO;
  }
  char header[SW_ROW];
  snprintf(table, n, "%s/runs.csv", out);
  sw_header(sp, header, sizeof header);
  int fresh = 0;
  rc = resume_table(sp, table, header, resume, tf, skipped, &fresh);
  if (rc) return rc;
  /* a fresh table: the series an earlier sweep kept here are not this one's
   * (the same id can come from another case file) */
  char sdir[1300];
  snprintf(sdir, sizeof sdir, "%.1200s/series", out);
  DIR *dp = fresh ? opendir(sdir) : NULL;
  for (struct dirent *de; dp && (de = readdir(dp)) != NULL;) {
    size_t l = strlen(de->d_name);
    if (l == 20 && !strcmp(de->d_name + 16, ".csv") && strspn(de->d_name, "0123456789abcdef") == 16) {
      char p[1600];
      snprintf(p, sizeof p, "%s/%s", sdir, de->d_name);
      unlink(p);
    }
  }
  if (dp) closedir(dp);
  *todo = malloc((size_t)(sp->nruns ? sp->nruns : 1) * sizeof **todo);
  if (!*todo) {
    fclose(*tf);
    *tf = NULL;
    return EXIT_SOLVER;
  }
  for (int q = 0; q < sp->nruns; ++q)
    if (!sp->runs[q].skip) (*todo)[(*m)++] = q;
  return EXIT_OK;
}

void sw_take_row(sw_tally *t, FILE *table, const char *row) {
  if (strstr(row, ",WR_INTERRUPTED,")) {
    t->interrupted++;
  } else if (!t->write_failed) {
    if (fputs(row, table) < 0 || fflush(table) != 0) {
      t->write_failed = errno ? errno : EIO;
    } else {
      t->done++;
      t->failed += strstr(row, ",WR_ERR_") != NULL;
    }
  }
}

int sw_finish(sw_tally *t, FILE *table, const char *path, int m, int unfinished) {
  if (table && fclose(table) != 0 && !t->write_failed) t->write_failed = errno ? errno : EIO;
  printf("sweep: %d runs done (%d failed: their rows say why); wrote %s\n", t->done, t->failed, path);
  if (t->write_failed) {
    fprintf(stderr, "winkrock: error: writing %s failed (%s): the sweep stopped after %d runs; --resume (after "
                    "freeing space) runs the rest\n", path, strerror(t->write_failed), t->done);
    return EXIT_IO;
  }
  if (unfinished || t->interrupted) {
    fprintf(stderr, "winkrock: sweep interrupted: %d of %d runs in %s (%d stopped in flight, not written); "
                    "--resume runs the rest\n", t->done, m, path, t->interrupted);
    return EXIT_INTERRUPTED;
  }
  return EXIT_OK;
}

typedef struct sw_ctx {
  const sw_spec *sp;
  const int *todo;
  sw_tally tally; /* under the pool's lock, with the table */
  FILE *table;
} sw_ctx;

static void run_task(void *ctx, int k, cli_pool *p) {
  sw_ctx *c = ctx;
  char row[SW_ROW];
  /* SIGINT/SIGTERM: no new run; a run it stopped is not a row (--resume redoes it) */
  if (wr_interrupt_requested()) return;
  sw_run_row(c->sp, &c->sp->runs[c->todo[k]], row, sizeof row);
  cli_pool_lock(p);
  sw_take_row(&c->tally, c->table, row);
  if (c->tally.write_failed) wr_request_interrupt(); /* a failed write stops the sweep: no new run starts */
  cli_pool_unlock(p);
}

static const char *USAGE = "usage: winkrock sweep SPEC.yaml [--jobs N] [--out DIR] [--resume] [--keep-series]\n";

int cli_sweep(int argc, char **argv) {
  const char *spec = NULL, *out = "out/sweep";
  int jobs = 1, resume = 0, keep = 0;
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
    } else if (!strcmp(argv[i], "--keep-series")) {
      keep = 1;
    } else if (argv[i][0] != '-' && !spec) {
      spec = argv[i];
    } else {
      return fputs(USAGE, stderr), EXIT_USAGE;
    }
  }
  if (!spec) return fputs(USAGE, stderr), EXIT_USAGE;
  sw_spec sp;
  int rc = sw_spec_load(spec, &sp);
  if (rc) return rc;
  if (keep) snprintf(sp.series_dir, sizeof sp.series_dir, "%.1000s/series", out);
#ifdef WR_MPI
  if (sw_mpi_size() > 1) {
    rc = sw_mpi_sweep(&sp, out, resume, spec);
    sw_spec_free(&sp);
    return rc;
  }
#endif
  char table[1200];
  FILE *tf;
  int *todo, m, skipped;
  rc = sw_open_table(&sp, out, spec, resume, table, sizeof table, &tf, &todo, &m, &skipped);
  if (rc) {
    sw_spec_free(&sp);
    return rc;
  }
  printf("sweep: %s: %d runs (%d models, %d records; %d already in %s), %d threads\n", spec, sp.nruns, sp.nmodels,
         sp.nrec, skipped, table, jobs);
  sw_ctx cx = {.sp = &sp, .todo = todo, .table = tf};
  cli_parallel(m, jobs, run_task, &cx);
  rc = sw_finish(&cx.tally, tf, table, m, wr_interrupt_requested());
  free(todo);
  sw_spec_free(&sp);
  return rc; /* main closes the output folder */
}
