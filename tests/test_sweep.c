/* winkrock sweep (issue 15; docs/sweep.md), through the CLI.
 * Independent answers (closed forms, counting):
 *  - the SRM released from a varied drift: its peak is the release and its
 *    mean COR Housner's (1 - (M R^2/I_o)(1 - cos 2 alpha))^2 (Eq 2-15 form);
 *    released past alpha it overturns without an impact;
 *  - a pulse grid: no SRM cell below a_p = g tan(alpha) rocks (Housner's
 *    initiation condition);
 *  - Latin-hypercube samples: one point in each of N equal strata of each
 *    range (linear or in log), by counting;
 *  - file and row counts: a resumed table holds every id once; a fresh sweep
 *    leaves no earlier sweep's series; bad specs fail before any run, naming
 *    the field.
 * Consistency checks (the same code reached two ways: plumbing, not physics):
 * 1 and 2 threads (and MPI ranks) give the same table; a table cut short, or
 * stopped by SIGTERM, and resumed equals the table never stopped; a row equals
 * the case's own run of that record and scale, or of a varied grid point; a
 * pulse grid's cells equal `winkrock spectrum`'s; a kept series' peak is its
 * row's.
 * With --mpi (ctest's sweep_mpi, in a -DWR_MPI=ON build, WR_MPIRUN set):
 * `mpirun -np 3 --oversubscribe` (a master and two workers on the loopback)
 * gives the same table as --jobs 1 and --jobs 2, a malformed record's runs as
 * rows; SIGTERM to mpirun mid-sweep, then a resume under mpirun, gives every
 * run once, none interrupted, and the same table as --jobs 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "winkrock/record.h"
#include "common.h"

#define MAXR 64

typedef struct row {
  char id[17], text[1200]; /* the row without its wall-time field */
} row;

static int cmp_row(const void *a, const void *b) { return strcmp(((const row *)a)->id, ((const row *)b)->id); }

/* the index of the column whose header starts with `name` (-1 if none) */
static int header_col(const char *header, const char *name) {
  int field = 0;
  for (const char *p = header; *p; ++p) {
    if (p == header || p[-1] == ',') {
      if (!strncmp(p, name, strlen(name))) return field;
    }
    if (*p == ',') ++field;
  }
  return -1;
}

/* field k of a CSV line, as a number (NaN if absent) */
static double field_num(const char *line, int k) {
  const char *p = line;
  for (int i = 0; i < k && p; ++i) p = strchr(p, ',') ? strchr(p, ',') + 1 : NULL;
  return p ? strtod(p, NULL) : NAN;
}

static char header_of_last[4000]; /* the header of the last table read */

/* rows of runs.csv, sorted by id, each without its wall [s] field */
static int read_rows(const char *path, row *out) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[4000];
  int n = 0;
  if (!fgets(line, sizeof line, f)) n = -1;
  snprintf(header_of_last, sizeof header_of_last, "%s", n < 0 ? "" : line);
  int wall = header_col(header_of_last, "wall [s]");
  while (n >= 0 && n < MAXR && fgets(line, sizeof line, f)) {
    snprintf(out[n].id, sizeof out[n].id, "%.16s", line);
    char *p = line, *q = out[n].text, *end = out[n].text + sizeof out[n].text - 1;
    int field = 0;
    for (; *p && *p != '\n' && q < end; ++p) {
      if (*p == ',') ++field;
      if (field != wall || *p == ',') *q++ = *p;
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

/* write `text` as DIR/NAME.yaml, sweep it into DIR/NAME with `extra`
 * options; its rows (sorted) into rows, their count returned, the exit status in *rc */
static int run_spec(const char *dir, const char *name, const char *text, const char *extra, row *rows, int *rc) {
  char sp[800], o[800], t[900], err[2000];
  snprintf(sp, sizeof sp, "%s/%s.yaml", dir, name);
  snprintf(o, sizeof o, "%s/%s", dir, name);
  snprintf(t, sizeof t, "%s/runs.csv", o);
  write_file(sp, text);
  *rc = sweep(sp, o, extra, err, sizeof err);
  if (*rc) printf("     %s: exit %d: %.300s\n", name, *rc, err);
  return read_rows(t, rows);
}

/* the table of DIR/NAME/runs.csv, sorted, wall time aside, as one string */
static int table_text(const char *dir, const char *name, row *rows, int *n) {
  char t[900];
  snprintf(t, sizeof t, "%s/%s/runs.csv", dir, name);
  *n = read_rows(t, rows);
  return *n;
}

static int same_rows(const row *a, int na, const row *b, int nb) {
  if (na != nb || na < 0) return 0;
  for (int i = 0; i < na; ++i)
    if (strcmp(a[i].text, b[i].text)) return 0;
  return 1;
}

/* mpirun -np 3 --oversubscribe (loopback only) of the CLI on SPEC into DIR/NAME */
static int mpi_sweep(const char *spec, const char *dir, const char *name, const char *extra, int term_after) {
  const char *mpirun = getenv("WR_MPIRUN"), *cli = getenv("WR_CLI");
  char cmd[3000], rcf[900];
  snprintf(rcf, sizeof rcf, "%s/%s.rc", dir, name);
  const char *launch = "--oversubscribe --mca btl self,tcp --mca btl_tcp_if_include lo --mca oob_tcp_if_include lo";
  if (term_after > 0)
    snprintf(cmd, sizeof cmd,
             "sh -c '\"%s\" -np 3 %s \"%s\" sweep \"%s\" --out \"%s/%s\" %s > /dev/null 2>&1 & p=$!; sleep %d; "
             "kill -TERM $p; wait $p; echo $? > \"%s\"'",
             mpirun, launch, cli, spec, dir, name, extra, term_after, rcf);
  else
    snprintf(cmd, sizeof cmd, "\"%s\" -np 3 %s \"%s\" sweep \"%s\" --out \"%s/%s\" %s > \"%s/%s.log\" 2>&1; echo $? > \"%s\"",
             mpirun, launch, cli, spec, dir, name, extra, dir, name, rcf);
  if (system(cmd) != 0) return -1;
  FILE *f = fopen(rcf, "r");
  int rc = -1;
  if (f) {
    if (fscanf(f, "%d", &rc) != 1) rc = -1;
    fclose(f);
  }
  return rc;
}

static int mpi_checks(void) {
  if (!getenv("WR_MPIRUN") || !getenv("WR_CLI")) {
    printf("FAIL --mpi needs WR_MPIRUN and WR_CLI\n");
    return 1;
  }
  char dir[] = "/tmp/wr_test_sweep_mpi_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  const char *src = getenv("WR_SOURCE_DIR");
  char root[600], text[3000], bad_rec[800], spec[800], spec2[800];
  snprintf(root, sizeof root, "%s", src ? src : ".");
  snprintf(bad_rec, sizeof bad_rec, "%s/broken.AT2", dir);
  write_file(bad_rec, "h1\nh2\nh3\nNPTS=  5, DT= .02 SEC\n 0.1 0.2 0.3\n");
  /* 12 runs: 2 models x 3 records (one malformed) x 2 scales */
  snprintf(text, sizeof text,
           "case: %s/cases/system1_free_3pct.yaml\nmodels: [winkler, srm]\n"
           "records: [%s/cases/ground/elCentro.AT2, %s/cases/ground/ARL360.at2, %s]\n"
           "scales: 0.5:1.5:2\nduration: 3\n", root, root, root, bad_rec);
  static row m[MAXR], j1[MAXR], j2[MAXR];
  int rc, nm, n1, n2;
  n1 = run_spec(dir, "j1", text, "--jobs 1", j1, &rc);
  n2 = run_spec(dir, "j2", text, "--jobs 2", j2, &rc);
  snprintf(spec, sizeof spec, "%s/j1.yaml", dir);
  int rcm = mpi_sweep(spec, dir, "mpi", "", 0);
  table_text(dir, "mpi", m, &nm);
  int failed = 0;
  for (int i = 0; i < nm; ++i) failed += strstr(m[i].text, ",WR_ERR_DATA,") != NULL;
  printf("     mpirun -np 3: exit %d, %d rows (%d of them the malformed record's); --jobs 1: %d, --jobs 2: %d\n", rcm,
         nm, failed, n1, n2);
  CHECK_TRUE(rcm == 0 && nm == 12 && failed == 4 && same_rows(m, nm, j1, n1) && same_rows(m, nm, j2, n2),
             "sweep mpi: the table of mpirun -np 3 (a master, two workers) = that of --jobs 1 = that of --jobs 2, "
             "sorted by id (the malformed record's 4 runs rows with their status)");
  /* SIGTERM to mpirun mid-sweep, then resumed under mpirun */
  snprintf(text, sizeof text,
           "case: %s/cases/system1_free_3pct.yaml\nmodels: [winkler]\n"
           "records: [%s/cases/ground/elCentro.AT2, %s/cases/ground/ARL360.at2]\nscales: 0.5:2:12\nduration: 6\n",
           root, root, root);
  static row t[MAXR], ref[MAXR];
  int nt, nref = run_spec(dir, "ref24", text, "--jobs 2", ref, &rc);
  snprintf(spec2, sizeof spec2, "%s/ref24.yaml", dir);
  int rct = mpi_sweep(spec2, dir, "term", "", 2);
  table_text(dir, "term", t, &nt);
  int interrupted = 0;
  for (int i = 0; i < nt; ++i) interrupted += strstr(t[i].text, "INTERRUPTED") != NULL;
  printf("     SIGTERM to mpirun after 2 s: exit %d, %d of 24 rows, %d interrupted\n", rct, nt, interrupted);
  CHECK_TRUE(rct != 0 && nt >= 0 && nt < 24 && interrupted == 0,
             "sweep mpi: SIGTERM to mpirun stops the sweep (non-zero exit) with only finished runs in the table");
  int rcr = mpi_sweep(spec2, dir, "term", "--resume", 0);
  table_text(dir, "term", t, &nt);
  int dups = 0;
  for (int i = 1; i < nt; ++i) dups += !strcmp(t[i].id, t[i - 1].id);
  printf("     resumed under mpirun: exit %d, %d rows, %d ids twice\n", rcr, nt, dups);
  CHECK_TRUE(rcr == 0 && nt == 24 && dups == 0 && same_rows(t, nt, ref, nref),
             "sweep mpi: resumed after SIGTERM: all 24 runs, none twice, none missing; the table of --jobs 2");
  char cmd[900];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) printf("     (could not remove %s)\n", dir);
  CHECK_DONE();
}

int main(int argc, char **argv) {
  if (argc > 1 && !strcmp(argv[1], "--mpi")) return mpi_checks();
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
    char cmd[3000];
    /* the folder as a crash leaves it: the key written at the start, the table cut */
    snprintf(cmd, sizeof cmd, "mkdir -p '%s' && cp '%s/runs.key' '%s/'", o3, o1, o3);
    if (system(cmd) != 0 || !in) return 1;
    FILE *out = fopen(t3, "w");
    char line[1200];
    for (int k = 0; k < 6 && fgets(line, sizeof line, in); ++k) fputs(line, out);
    /* and half of the next row, as a write cut by a crash leaves it */
    if (fgets(line, sizeof line, in)) fprintf(out, "%.*s", (int)strlen(line) / 2, line);
    fclose(in);
    fclose(out);
  }
  int rc3 = sweep(spec, o3, "--jobs 2 --resume", err, sizeof err);
  int n3 = read_rows(t3, r3);
  same = rc3 == 0 && n3 == 12;
  for (int i = 0; same && i < n3; ++i) same = !strcmp(r1[i].text, r3[i].text);
  CHECK_TRUE(same, "sweep: cut after 5 runs and half a row, resumed: the same 12 rows, none twice, none missing");
  /* --resume of a table made with another duration: refused, the table untouched */
  {
    char sp4[800], text4[4000];
    snprintf(sp4, sizeof sp4, "%s/spec_dur.yaml", dir);
    snprintf(text4, sizeof text4,
             "case: %s/cases/system1_free_3pct.yaml\nmodels: [winkler, srm]\n"
             "records: [%s/cases/ground/elCentro.AT2, %s/cases/ground/ARL360.at2, %s]\n"
             "scales: 0.5:1.5:2\nduration: 2\n",
             root, root, root, bad_rec);
    write_file(sp4, text4);
    int rc4 = sweep(sp4, o3, "--jobs 1 --resume", err, sizeof err);
    int n4 = read_rows(t3, r3);
    printf("     resume with duration 2 into a duration-3 table: exit %d (%.100s)\n", rc4, err);
    CHECK_TRUE(rc4 == 2 && strstr(err, "runs.key") && n4 == 12,
               "sweep --resume into a table of another duration is refused (exit 2), its 12 rows kept");
  }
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
    /* and the table of the same spec never stopped */
    static row r5[MAXR];
    char o5[800], t5[900];
    snprintf(o5, sizeof o5, "%s/term_ref", dir);
    snprintf(t5, sizeof t5, "%s/runs.csv", o5);
    int rc6 = sweep(sp2, o5, "--jobs 2", err, sizeof err), n5 = read_rows(t5, r5), same24 = rc6 == 0 && n5 == n4;
    for (int i = 0; same24 && i < n5; ++i) same24 = !strcmp(r4[i].text, r5[i].text);
    CHECK_TRUE(same24, "sweep: the table stopped by SIGTERM and resumed = the table of the same spec never stopped");
  }
  /* a row is the case's own run: El Centro x 1.5 on the SRM */
  {
    wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
    set_record(&d, "cases/ground/elCentro.AT2", 1.5);
    d.solver.duration = 3;
    double direct = srm_ground_peak(&d, 3.0);
    double got = NAN;
    for (int i = 0; i < n1; ++i)
      if (strstr(r1[i].text, ",srm,elCentro.AT2,1.5,")) {
        got = field_num(r1[i].text, header_col(header_of_last, "max_theta_over_alpha [1]"));
      }
    printf("     srm, El Centro x 1.5: the row's max |theta|/alpha %.6g, the direct run's %.6g\n", got, direct);
    CHECK_REL(got, direct, 1e-5, "sweep: a row equals the case's own run of that record and scale");
  }
  /* vary (a grid): a row is the case's own run with that parameter set
   * (pad.modulus through the case definition, free rocking from its drift) */
  {
    snprintf(text, sizeof text,
             "case: %s/cases/system1_free_3pct.yaml\nmodels: [winkler]\nduration: 0.6\n"
             "vary:\n  pad.modulus: [3000, 12000]\n  pad.damping_ratio: log:0.05:0.2:2\n", root);
    static row r5[MAXR];
    int rc, n5 = run_spec(dir, "vary", text, "--jobs 2", r5, &rc);
    CHECK_TRUE(rc == 0 && n5 == 4 && header_col(header_of_last, "pad.modulus [ksi]") == 5 &&
                   header_col(header_of_last, "pad.damping_ratio [1]") == 6,
               "sweep vary: a 2 x 2 grid is 4 rows, the varied parameters as columns with their units");
    int cth = header_col(header_of_last, "max_theta [rad]"), cst = header_col(header_of_last, "steps [1]");
    int matched = 0;
    for (int i = 0; i < n5; ++i) {
      double E = field_num(r5[i].text, 5), z = field_num(r5[i].text, 6);
      if (!(fabs(E - 12000) < 1e-6 && fabs(z - 0.2) < 1e-9)) continue;
      wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
      d.pad.modulus = 12000;
      d.pad.damping_ratio = 0.2;
      d.pad.hc_alpha = 0;
      d.solver.duration = 0.6;
      wr_model *m;
      wr_result res;
      wr_error e;
      double peak = NAN, steps = NAN;
      if (wr_model_create(&d, &m, &e) == WR_OK) {
        if (wr_model_run(m, &res, &e) == WR_OK) {
          int ct = wr_table_col(&res.series, "theta");
          peak = 0;
          for (size_t k = 0; k < res.series.nrows; ++k) peak = fmax(peak, fabs(wr_table_at(&res.series, k, ct)));
          steps = (double)res.stats.steps;
        }
        wr_result_free(&res);
        wr_model_destroy(m);
      }
      printf("     vary E = 12000, zeta = 0.2: row max_theta %.9g, steps %g; the direct run's %.9g, %g\n",
             field_num(r5[i].text, cth), field_num(r5[i].text, cst), peak, steps);
      matched = fabs(field_num(r5[i].text, cth) - peak) <= 1e-8 * peak && field_num(r5[i].text, cst) == steps;
    }
    CHECK_TRUE(matched, "sweep vary: the row of (12000 ksi, 0.2) is the direct run with those values (peak, steps)");
  }
  /* vary initial.drift on the SRM (no records: free rocking): the peak is the
   * release, each impact's COR is Housner's closed form (1 - (M R^2 / I_o)
   * (1 - cos 2 alpha))^2, and a release beyond alpha overturns without an impact */
  {
    snprintf(text, sizeof text,
             "case: %s/cases/system1_free_3pct.yaml\nmodels: [srm]\nduration: 2\n"
             "vary:\n  initial.drift: [0.01, 0.03, 0.2]\nmetrics: [max_theta, mean_cor, overturned, "
             "overturned_after_impact, t_overturn]\n", root);
    static row r6[MAXR];
    int rc, n6 = run_spec(dir, "drift", text, "--jobs 1", r6, &rc);
    const char *want_header = "id,model,record,scale [1],pga [g],initial.drift [1],status,max_theta [rad],"
                              "overturned [1],overturned_after_impact [1],t_overturn [s],mean_cor [1],wall [s],message\n";
    CHECK_TRUE(rc == 0 && n6 == 3 && !strcmp(header_of_last, want_header),
               "sweep metrics: the table keeps the metrics asked for, in their order, with units");
    wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
    wr_rigid_props p = wr_body_rigid_props(&d.body, d.units.g);
    double r1h = 1 - p.mass * p.R * p.R / p.I_o * (1 - cos(2 * p.alpha));
    double cor = r1h * r1h;
    int c_th = header_col(header_of_last, "max_theta"), c_cor = header_col(header_of_last, "mean_cor");
    int c_ov = header_col(header_of_last, "overturned ["), c_oi = header_col(header_of_last, "overturned_after");
    int c_t = header_col(header_of_last, "t_overturn");
    for (int i = 0; i < n6; ++i) {
      double d0 = field_num(r6[i].text, 5);
      char what[200];
      if (d0 < 0.1) {
        snprintf(what, sizeof what, "sweep SRM from %g: peak |theta| = the release drift", d0);
        CHECK_REL(field_num(r6[i].text, c_th), d0, 1e-6, what);
        snprintf(what, sizeof what, "sweep SRM from %g: mean COR = Housner's (1 - MR^2/I_o (1 - cos 2a))^2", d0);
        CHECK_REL(field_num(r6[i].text, c_cor), cor, 1e-3, what);
      } else {
        printf("     SRM released at 0.2 rad (alpha %.4f): overturned %g, after impact %g, at t = %g s\n", p.alpha,
               field_num(r6[i].text, c_ov), field_num(r6[i].text, c_oi), field_num(r6[i].text, c_t));
        CHECK_TRUE(strstr(r6[i].text, ",WR_OVERTURNED,") && field_num(r6[i].text, c_ov) == 1 &&
                       field_num(r6[i].text, c_oi) == 0 && field_num(r6[i].text, c_t) >= 0,
                   "sweep SRM released beyond alpha: overturned, without an impact (its time finite: the release "
                   "is past the tipping angle)");
      }
    }
  }
  /* samples: a Latin hypercube (one sample in each of N equal strata of each
   * parameter's range, linear or in log), the same for the same seed */
  {
    const int N = 10;
    static row a[MAXR], b[MAXR], c2[MAXR];
    row *tabs[3] = {a, b, c2};
    int ns3[3], rc;
    for (int pass = 0; pass < 3; ++pass) {
      char name[16];
      snprintf(name, sizeof name, "lhs%d", pass);
      snprintf(text, sizeof text,
               "case: %s/cases/system1_free_3pct.yaml\nmodels: [srm]\nduration: 0.3\nsamples: %d\nseed: %d\n"
               "vary:\n  initial.drift: 0.005:0.025\n  pad.modulus: log:100:10000\nmetrics: [max_theta]\n",
               root, N, pass == 2 ? 8 : 7);
      ns3[pass] = run_spec(dir, name, text, "--jobs 2", tabs[pass], &rc);
    }
    int na = ns3[0], nb = ns3[1], nc = ns3[2];
    int strata_d[16] = {0}, strata_e[16] = {0}, inside = 1, same_seed = na == N && nb == N, differ = nc == N;
    for (int i = 0; i < na; ++i) {
      double d0 = field_num(a[i].text, 5), E = field_num(a[i].text, 6);
      int sd = (int)floor((d0 - 0.005) / 0.02 * N), se = (int)floor(log(E / 100) / log(100.0) * N);
      inside &= d0 >= 0.005 && d0 <= 0.025 && E >= 100 && E <= 10000 && sd >= 0 && sd < N && se >= 0 && se < N;
      if (sd >= 0 && sd < N) strata_d[sd]++;
      if (se >= 0 && se < N) strata_e[se]++;
      /* the srm's peak is its release: the row's drift is what ran */
      inside &= fabs(field_num(a[i].text, header_col(header_of_last, "max_theta")) - d0) < 1e-6 * d0;
      same_seed &= i < nb && !strcmp(a[i].text, b[i].text);
      differ &= i < nc && strcmp(a[i].id, c2[i].id) != 0;
    }
    int one_each = 1;
    for (int k = 0; k < N; ++k) one_each &= strata_d[k] == 1 && strata_e[k] == 1;
    CHECK_TRUE(na == N && inside && one_each,
               "sweep samples: 10 Latin-hypercube points, one in each tenth of each range (drift linear, modulus in log)");
    CHECK_TRUE(same_seed && differ, "sweep samples: the same seed gives the same table, another seed other points");
  }
  /* a pulse grid (vary: pulse.freq_ratio, pulse.accel_ratio): the cells of
   * `winkrock spectrum` on the same grid, and no SRM cell below a_p = g tan(alpha)
   * rocks (Housner: rocking starts when the ground's acceleration passes g tan alpha);
   * --keep-series writes each run's series, whose peak is the row's */
  {
    snprintf(text, sizeof text,
             "case: %s/cases/system1_free_3pct.yaml\nmodels: [srm]\n"
             "vary:\n  pulse.freq_ratio: 1:10:4\n  pulse.accel_ratio: [0.6, 0.95, 2.4, 6]\n", root);
    static row pg[MAXR];
    int rc, npg = run_spec(dir, "pulse", text, "--jobs 2 --keep-series", pg, &rc);
    char cmd[2000], spath[900];
    snprintf(cmd, sizeof cmd,
             "'%s' spectrum '%s/cases/system1_free_3pct.yaml' --model srm --freq 1:10:4 --accel 0.6:6:4 --out '%s/spec' "
             "> /dev/null 2>&1",
             getenv("WR_CLI"), root, dir);
    int rs = system(cmd);
    snprintf(spath, sizeof spath, "%s/spec/spectrum_srm.csv", dir);
    wr_table sp;
    wr_error e;
    int loaded = rs == 0 && wr_csv_read_table(spath, &sp, &e) == WR_OK;
    int cfr = header_col(header_of_last, "pulse.freq_ratio"), car = header_col(header_of_last, "pulse.accel_ratio");
    int cpk = header_col(header_of_last, "max_theta_over_alpha"), cov = header_col(header_of_last, "overturned [");
    int cth = header_col(header_of_last, "max_theta [rad]");
    int matched = 0, compared = 0, below_rock = 0, below = 0, series_ok = 0;
    for (int i = 0; i < npg; ++i) {
      double fr = field_num(pg[i].text, cfr), ar = field_num(pg[i].text, car);
      if (ar < 1) {
        below++;
        below_rock += field_num(pg[i].text, cpk) != 0;
      }
      for (size_t k = 0; loaded && k < sp.nrows; ++k) {
        if (fabs(wr_table_at(&sp, k, 0) - fr) > 1e-9 || fabs(wr_table_at(&sp, k, 1) - ar) > 1e-9) continue;
        compared++;
        matched += fabs(wr_table_at(&sp, k, 2) - field_num(pg[i].text, cpk)) <= 1e-6 * fabs(wr_table_at(&sp, k, 2)) + 1e-12 &&
                   wr_table_at(&sp, k, 3) == field_num(pg[i].text, cov);
      }
      /* the kept series of this run: its largest |theta| is the row's */
      char sf[1000];
      snprintf(sf, sizeof sf, "%s/pulse/series/%.16s.csv", dir, pg[i].id);
      wr_table st;
      if (wr_csv_read_table(sf, &st, &e) == WR_OK) {
        int c = wr_table_col(&st, "theta");
        double mx = 0;
        for (size_t k = 0; c >= 0 && k < st.nrows; ++k) mx = fmax(mx, fabs(wr_table_at(&st, k, c)));
        series_ok += fabs(mx - field_num(pg[i].text, cth)) <= 1e-8 * mx + 1e-15;
        wr_table_free(&st);
      }
    }
    if (loaded) wr_table_free(&sp);
    printf("     pulse grid: %d rows, %d cells compared with spectrum (%d equal), %d of %d below g tan(alpha) rock, "
           "%d kept series match their rows\n", npg, compared, matched, below_rock, below, series_ok);
    /* spectrum's --freq grid is logarithmic (1, 2.15, 4.64, 10), the sweep's
     * LO:HI:N linear (1, 4, 7, 10): they share 2 frequencies x 3 accelerations */
    CHECK_TRUE(rc == 0 && npg == 16 && compared == 6 && matched == 6,
               "sweep pulse grid: the 6 cells it shares with `winkrock spectrum` are equal (peak, overturned)");
    CHECK_TRUE(below == 8 && below_rock == 0, "sweep pulse grid: no SRM cell below a_p = g tan(alpha) rocks");
    CHECK_TRUE(series_ok == 16, "sweep --keep-series: each run's series is DIR/series/ID.csv, its peak the row's");
    /* a fresh sweep into the same folder: the earlier sweep's series are gone */
    snprintf(text, sizeof text,
             "case: %s/cases/system1_free_3pct.yaml\nmodels: [srm]\n"
             "vary:\n  pulse.freq_ratio: [1, 4]\n  pulse.accel_ratio: [0.6]\n", root);
    static row pg2[MAXR];
    int rcf, nfresh = run_spec(dir, "pulse", text, "--jobs 1 --keep-series", pg2, &rcf);
    snprintf(cmd, sizeof cmd, "ls '%s/pulse/series' | wc -l > '%s/nseries'", dir, dir);
    int nfiles = -1;
    if (system(cmd) == 0) {
      snprintf(spath, sizeof spath, "%s/nseries", dir);
      FILE *nf = fopen(spath, "r");
      if (nf && fscanf(nf, "%d", &nfiles) != 1) nfiles = -1;
      if (nf) fclose(nf);
    }
    printf("     a fresh 2-run sweep into the 16-run sweep's folder: %d rows, %d series files\n", nfresh, nfiles);
    CHECK_TRUE(rcf == 0 && nfresh == 2 && nfiles == 2, "sweep --keep-series: a fresh sweep leaves no earlier sweep's series");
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
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  pad.stiffness: [1, 2]\n", "[field: vary.pad.stiffness]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  pad.modulus: [6000, -10]\n", "[field: vary.pad.modulus]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  sensor.offset: [0, 1e-3]\n", "[field: vary.sensor.offset]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  tendons.ea: [100]\n", "[field: vary.tendons.ea]"},
        {"case: %s/cases/system1_free_3pct.yaml\nsamples: 5\nvary:\n  pad.modulus: [1, 2]\n", "[field: vary.pad.modulus]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  pad.modulus: 5:1:3\n", "[field: vary.pad.modulus]"},
        {"case: %s/cases/system1_free_3pct.yaml\nmetrics: [max_theta, peak_fun]\n", "[field: metrics]"},
        {"case: %s/cases/system1_free_3pct.yaml\nscales: [1, 2]\n", "[field: scales]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  pulse.freq_ratio: [1, 2]\n", "[field: vary.pulse.accel_ratio]"},
        {"case: %s/cases/system1_free_3pct.yaml\nrecords: [%s/cases/ground/elCentro.AT2]\nscales: [1]\n"
         "vary:\n  pulse.freq_ratio: [1]\n  pulse.accel_ratio: [2]\n", "[field: records]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  pulse.freq_ratio: [1]\n  pulse.accel_ratio: [0, 2]\n",
         "[field: vary.pulse.accel_ratio]"},
        {"case: %s/cases/system1_free_3pct.yaml\nrecords: [%s/cases/ground/elCentro.AT2]\nscales: [1, 1]\n",
         "[field: scales/records/vary]"},
        {"case: %s/cases/system1_free_3pct.yaml\nmodels: []\n", "[field: models]"},
        {"case: %s/cases/system1_free_3pct.yaml\nsamples: 3\nvary: {}\n", "[field: vary]"},
        {"case: %s/cases/system2_free_3pct.yaml\nvary:\n  flexible.ei_factor: [0.5]\n  attached.frequency: [8]\n",
         "[field: vary]"},
        {"case: %s/cases/system1_free_3pct.yaml\nvary:\n  pad.modulus: 1000:1e5:4000\n  pad.damping_ratio: 0.01:1:4000\n",
         "[field: vary]"},
    };
    for (int k = 0; k < (int)(sizeof cases / sizeof cases[0]); ++k) {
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
  /* two records with one file name (the table could not tell them apart) and a
   * file name with a comma (a field of runs.csv): refused before any run */
  {
    char cmd[2000];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/other' && cp '%s/cases/ground/ARL360.at2' '%s/other/elCentro.AT2' && "
             "cp '%s/cases/ground/ARL360.at2' '%s/a,b.AT2'", dir, root, dir, root, dir);
    int copied = system(cmd) == 0;
    const char *recs[2][2] = {{"%s/cases/ground/elCentro.AT2, %s/other/elCentro.AT2", "one file name"},
                              {"'%s/cases/ground/elCentro.AT2', '%s/a,b.AT2'", "comma"}};
    for (int k = 0; k < 2; ++k) {
      char list[1600], bs[800], ob[800], tb[900];
      snprintf(list, sizeof list, recs[k][0], root, dir);
      snprintf(text, sizeof text, "case: %s/cases/system1_free_3pct.yaml\nrecords: [%s]\nscales: [1]\n", root, list);
      snprintf(bs, sizeof bs, "%s/names%d.yaml", dir, k);
      snprintf(ob, sizeof ob, "%s/names%d", dir, k);
      snprintf(tb, sizeof tb, "%s/runs.csv", ob);
      write_file(bs, text);
      int rc = sweep(bs, ob, "--jobs 1", err, sizeof err);
      FILE *f = fopen(tb, "r");
      char what[300];
      snprintf(what, sizeof what, "records with %s refused before any run, naming [field: records] (exit %d)",
               recs[k][1], rc);
      CHECK_TRUE(copied && rc == 2 && strstr(err, "[field: records]") && strstr(err, recs[k][1]) && !f, what);
      if (f) fclose(f);
    }
  }
  char cmd[900];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) printf("     (could not remove %s)\n", dir);
  CHECK_DONE();
}
