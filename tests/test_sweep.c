/* winkrock sweep (issue 15, first part; docs/sweep.md), through the CLI.
 * Independent answers: the same spec on 1 and 2 threads gives the same table
 * (sorted by id, wall time aside); a sweep cut short and resumed gives the same
 * rows, none twice, none missing (also after a SIGTERM); a run whose record is malformed is a row with
 * its status while the rest complete; bad specs fail before any run, naming the
 * field; each row equals the case's own run of that record and scale. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"

#define MAXR 64

typedef struct row {
  char id[17], text[600]; /* the row without its wall-time field */
} row;

static int cmp_row(const void *a, const void *b) { return strcmp(((const row *)a)->id, ((const row *)b)->id); }

/* rows of runs.csv, sorted by id, each without the wall [s] field (the 13th) */
static int read_rows(const char *path, row *out) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[1200];
  int n = 0;
  if (!fgets(line, sizeof line, f)) n = -1;
  while (n >= 0 && n < MAXR && fgets(line, sizeof line, f)) {
    snprintf(out[n].id, sizeof out[n].id, "%.16s", line);
    char *p = line, *q = out[n].text;
    int field = 0;
    for (; *p && *p != '\n'; ++p) {
      if (*p == ',') ++field;
      if (field != 12 || *p == ',') *q++ = *p;
    }
    *q = 0;
    ++n;
  }
  fclose(f);
  qsort(out, (size_t)(n > 0 ? n : 0), sizeof *out, cmp_row);
  return n;
}

static int sweep(const char *spec, const char *out, const char *extra, char *err, size_t nerr) {
  const char *cli = getenv("WR_CLI");
  if (!cli) return -1;
  char cmd[2000], ef[700];
  snprintf(ef, sizeof ef, "%s.err", out);
  snprintf(cmd, sizeof cmd, "'%s' sweep '%s' --out '%s' %s > /dev/null 2> '%s'", cli, spec, out, extra, ef);
  int rc = system(cmd);
  err[0] = 0;
  FILE *f = fopen(ef, "r");
  if (f) {
    size_t k = fread(err, 1, nerr - 1, f);
    err[k] = 0;
    fclose(f);
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

int main(void) {
  char dir[] = "/tmp/wr_test_sweep_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  const char *src = getenv("WR_SOURCE_DIR");
  char root[600];
  snprintf(root, sizeof root, "%s", src ? src : ".");
  char spec[800], bad_rec[800], o1[800], o2[800], o3[800], t1[900], t2[900], t3[900], err[2000];
  snprintf(bad_rec, sizeof bad_rec, "%s/broken.AT2", dir);
  write_file(bad_rec, "h1\nh2\nh3\nNPTS=  5, DT= .02 SEC\n 0.1 0.2 0.3\n");
  snprintf(spec, sizeof spec, "%s/spec.yaml", dir);
  char text[3000];
  snprintf(text, sizeof text,
           "case: %s/cases/system1_free_3pct.yaml\nmodels: [winkler, srm]\n"
           "records: [%s/cases/ground/elCentro.AT2, %s/cases/ground/ARL360.at2, %s]\n"
           "scales: 0.5:1.5:2\nduration: 3\n",
           root, root, root, bad_rec);
  write_file(spec, text);
  snprintf(o1, sizeof o1, "%s/j1", dir);
  snprintf(o2, sizeof o2, "%s/j2", dir);
  snprintf(o3, sizeof o3, "%s/resumed", dir);
  snprintf(t1, sizeof t1, "%s/runs.csv", o1);
  snprintf(t2, sizeof t2, "%s/runs.csv", o2);
  snprintf(t3, sizeof t3, "%s/runs.csv", o3);
  int rc1 = sweep(spec, o1, "--jobs 1", err, sizeof err), rc2 = sweep(spec, o2, "--jobs 2", err, sizeof err);
  CHECK_TRUE(rc1 == 0 && rc2 == 0, "sweep: 2 models x 3 records x 2 scales on 1 and 2 threads");
  static row r1[MAXR], r2[MAXR], r3[MAXR];
  int n1 = read_rows(t1, r1), n2 = read_rows(t2, r2);
  int same = n1 == 12 && n2 == 12;
  for (int i = 0; same && i < n1; ++i) same = !strcmp(r1[i].text, r2[i].text);
  CHECK_TRUE(same, "sweep: the same 12 rows (sorted by id, wall time aside) on 1 and 2 threads");
  int failed = 0, ok = 0, dup = 0;
  for (int i = 0; i < n1; ++i) {
    failed += strstr(r1[i].text, "broken.AT2") && strstr(r1[i].text, ",WR_ERR_DATA,") && strstr(r1[i].text, "NPTS");
    ok += !strstr(r1[i].text, "broken.AT2") && strstr(r1[i].text, ",WR_OK,") != NULL;
    dup += i > 0 && !strcmp(r1[i].id, r1[i - 1].id);
  }
  CHECK_TRUE(failed == 4 && ok == 8 && dup == 0,
             "sweep: the malformed record's 4 runs are rows with WR_ERR_DATA and its message; the 8 others complete");
  /* cut short: the header and 5 rows of the full table, then --resume */
  {
    FILE *in = fopen(t1, "r");
    char cmd[2000];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", o3);
    if (system(cmd) != 0 || !in) return 1;
    FILE *out = fopen(t3, "w");
    char line[1200];
    for (int k = 0; k < 6 && fgets(line, sizeof line, in); ++k) fputs(line, out);
    fclose(in);
    fclose(out);
  }
  int rc3 = sweep(spec, o3, "--jobs 2 --resume", err, sizeof err);
  int n3 = read_rows(t3, r3);
  same = rc3 == 0 && n3 == 12;
  for (int i = 0; same && i < n3; ++i) same = !strcmp(r1[i].text, r3[i].text);
  CHECK_TRUE(same, "sweep: cut after 5 runs and resumed: the same 12 rows, none twice, none missing");
  /* SIGTERM mid-sweep (the CLI's handler): no new run, the runs it stopped are
   * not rows, exit 8; --resume then completes the table: every id once */
  {
    char sp2[800], o4[800], t4[900], rcf[800], cmd[3000];
    snprintf(sp2, sizeof sp2, "%s/spec2.yaml", dir);
    snprintf(text, sizeof text,
             "case: %s/cases/system1_free_3pct.yaml\nmodels: [winkler]\n"
             "records: [%s/cases/ground/elCentro.AT2, %s/cases/ground/ARL360.at2]\nscales: 0.5:2:12\nduration: 6\n",
             root, root, root);
    write_file(sp2, text);
    snprintf(o4, sizeof o4, "%s/term", dir);
    snprintf(t4, sizeof t4, "%s/runs.csv", o4);
    snprintf(rcf, sizeof rcf, "%s/term.rc", dir);
    snprintf(cmd, sizeof cmd,
             "sh -c '\"%s\" sweep \"%s\" --out \"%s\" --jobs 2 > /dev/null 2>&1 & p=$!; sleep 1.5; "
             "kill -TERM $p; wait $p; echo $? > \"%s\"'",
             getenv("WR_CLI") ? getenv("WR_CLI") : "winkrock", sp2, o4, rcf);
    int shell_rc = system(cmd);
    FILE *f = fopen(rcf, "r");
    int rc_term = -1;
    if (f) {
      if (fscanf(f, "%d", &rc_term) != 1) rc_term = -1;
      fclose(f);
    }
    static row r4[MAXR];
    int n4 = read_rows(t4, r4), interrupted = 0;
    for (int i = 0; i < n4; ++i) interrupted += strstr(r4[i].text, "INTERRUPTED") != NULL;
    printf("     SIGTERM after 1.5 s: exit %d, %d of 24 rows, %d interrupted rows\n", rc_term, n4, interrupted);
    CHECK_TRUE(shell_rc == 0 && rc_term == 8 && n4 >= 0 && n4 < 24 && interrupted == 0,
               "sweep: SIGTERM stops it (exit 8) with only finished runs in the table");
    int rc5 = sweep(sp2, o4, "--jobs 2 --resume", err, sizeof err);
    n4 = read_rows(t4, r4);
    int dups = 0, bad = 0;
    for (int i = 0; i < n4; ++i) {
      dups += i > 0 && !strcmp(r4[i].id, r4[i - 1].id);
      bad += !strstr(r4[i].text, ",WR_OK,") && !strstr(r4[i].text, ",WR_OVERTURNED,");
    }
    CHECK_TRUE(rc5 == 0 && n4 == 24 && dups == 0 && bad == 0,
               "sweep: resumed after SIGTERM: all 24 runs, none twice, none missing, none interrupted");
  }
  /* a row is the case's own run: El Centro x 1.5 on the SRM */
  {
    wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
    d.initial.drift = 0;
    d.solver.duration = 3;
    d.ground.h = wr_default_motion_def();
    d.ground.h.kind = WR_MOTION_SAMPLES;
    snprintf(d.ground.h.path, sizeof d.ground.h.path, "cases/ground/elCentro.AT2");
    d.ground.h.to_accel = d.units.g;
    d.ground.h.scale = 1.5;
    double direct = srm_ground_peak(&d, 3.0);
    double got = NAN;
    for (int i = 0; i < n1; ++i)
      if (strstr(r1[i].text, ",srm,elCentro.AT2,1.5,")) {
        const char *p = r1[i].text;
        for (int k = 0; k < 5 && p; ++k) p = strchr(p + 1, ',');
        if (p) got = strtod(p + 1, NULL);
      }
    printf("     srm, El Centro x 1.5: the row's max |theta|/alpha %.6g, the direct run's %.6g\n", got, direct);
    CHECK_REL(got, direct, 1e-5, "sweep: a row equals the case's own run of that record and scale");
  }
  /* bad specs: nothing runs, the field is named */
  {
    char bs[800], ob[800];
    snprintf(bs, sizeof bs, "%s/bad.yaml", dir);
    snprintf(ob, sizeof ob, "%s/bad", dir);
    const char *cases[][2] = {
        {"case: %s/cases/system1_free_3pct.yaml\nrecords: [x.AT2]\nscales: [1]\nspeed: 3\n", "[field: speed]"},
        {"case: %s/cases/system1_free_3pct.yaml\nrecords: [nowhere/*.AT2]\nscales: [1]\n", "[field: records]"},
        {"case: %s/cases/system1_free_3pct.yaml\nrecords: [%s/cases/ground/elCentro.AT2]\nscales: [0]\n",
         "[field: scales]"},
        {"case: %s/cases/system1_free_3pct.yaml\nmodels: [opensees]\nrecords: [x]\nscales: [1]\n", "[field: models]"},
        {"models: [srm]\nrecords: [x]\nscales: [1]\n", "[field: case]"},
    };
    for (int k = 0; k < 5; ++k) {
      snprintf(text, sizeof text, cases[k][0], root, root);
      write_file(bs, text);
      char tb[900];
      snprintf(tb, sizeof tb, "%s/runs.csv", ob);
      remove(tb);
      int rc = sweep(bs, ob, "--jobs 1", err, sizeof err);
      FILE *f = fopen(tb, "r");
      char what[300];
      snprintf(what, sizeof what, "bad spec %d refused before any run, naming %s (exit %d: %.120s)", k + 1, cases[k][1], rc, err);
      CHECK_TRUE(rc == 2 && strstr(err, cases[k][1]) && !f, what);
      if (f) fclose(f);
    }
  }
  char cmd[900];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) printf("     (could not remove %s)\n", dir);
  CHECK_DONE();
}
