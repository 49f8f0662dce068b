/* Error paths (MODEL.md/brief "Bad input"): every bad input gets a clear
 * message naming the field or the time, a non-zero status, never a crash,
 * and a failed run keeps what it computed.  Independent answers: the
 * documented status codes and exit statuses (README), and the physics of
 * each failure (a column released beyond its slenderness angle overturns;
 * friction 0.01 cannot hold a 3% drift whose base shear needs ~0.09 W). */
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "common.h"
#include "dae.h"
#include "winkrock/atomic.h"
#include "winkrock/case.h"
#include "winkrock/winkrock.h"

static const char *base_case =
    "units: kip-in-s\n"
    "name: t\n"
    "body:\n"
    "  column: {width: 14, height: 66, depth: 14, weight: 1.18}\n"
    "pad:\n"
    "  modulus: MODULUS\n"
    "  thickness: 1\n"
    "  springs: 16\n"
    "initial:\n"
    "  drift: DRIFT\n"
    "solver:\n"
    "  duration: 1.0\n";

static char *subst(const char *modulus, const char *drift) {
  static char buf[2048];
  char tmp[2048];
  snprintf(tmp, sizeof tmp, "%s", base_case);
  char *p = strstr(tmp, "MODULUS");
  *p = '\0';
  snprintf(buf, sizeof buf, "%s%s%s", tmp, modulus, p + 7);
  snprintf(tmp, sizeof tmp, "%s", buf);
  p = strstr(tmp, "DRIFT");
  *p = '\0';
  int n = snprintf(buf, sizeof buf, "%s%s%s", tmp, drift, p + 5);
  if (n < 0 || n >= (int)sizeof buf) abort(); /* the test's own case text: never */
  return buf;
}

/* the base case with `text` put in place of `what` (the first occurrence,
 * whose first `drop` bytes go): drop 0 inserts before it */
static const char *edit_case(const char *anchor, size_t drop, const char *text) {
  static char buf[4096];
  const char *base = subst("6000", "0.03");
  const char *p = strstr(base, anchor);
  snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - base), base, text, p + drop);
  return buf;
}

static wr_error last_err; /* the last expect_case_error's error */

static void expect_case_error(const char *text, const char *field, const char *label) {
  /* field "" means: a syntax error, whose message must give the line */
  wr_case c;
  wr_error err;
  wr_status st = wr_case_parse_string(text, &c, &err);
  if (st == WR_OK) { /* the definition may still be rejected at the door */
    wr_model *m = NULL;
    st = wr_model_create(&c.model, &m, &err);
    wr_model_destroy(m);
  }
  char what[800];
  snprintf(what, sizeof what, "%s -> error naming '%s' (%s: %s)", label, field,
           wr_status_name(st), err.message);
  int named = *field ? strstr(err.field, field) != NULL : strstr(err.message, "line") != NULL;
  CHECK_TRUE(st < 0 && named, what);
  last_err = err;
}

/* run the CLI; return its exit status and capture its stderr (or stdout) */
static int run_cli_stream(const char *args, char *buf, size_t n, int want_stdout) {
  const char *cli = getenv("WR_CLI");
  if (!cli) cli = "./winkrock";
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "%s %s %s", cli, args, want_stdout ? "2>/dev/null" : "2>&1 >/dev/null");
  FILE *p = popen(cmd, "r");
  if (!p) return -1;
  size_t got = fread(buf, 1, n - 1, p);
  buf[got] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
static int run_cli(const char *args, char *errbuf, size_t n) { return run_cli_stream(args, errbuf, n, 0); }

/* run the CLI with printf-style arguments; it must exit `want` and its stderr
 * name `needle` */
static void expect_cli(int want, const char *needle, const char *label, const char *fmt, ...) {
  char args[1024], msg[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  int code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == want && strstr(msg, needle), label);
}

/* a model of d created, run and destroyed; the result (and err) as the run left them */
static wr_status run_def(const wr_model_def *d, wr_result *r, wr_error *err) {
  wr_model *m;
  memset(r, 0, sizeof *r);
  wr_status st = wr_model_create(d, &m, err);
  if (st != WR_OK) return st;
  st = wr_model_run(m, r, err);
  wr_model_destroy(m);
  return st;
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}


/* ---- the output folder: manifest, stale files, lock, a full disk (issue 11) ---- */
static char *slurp(const char *path, long *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) n = 0;
  if (b) b[n] = 0;
  fclose(f);
  if (len) *len = n;
  return b;
}

static int file_exists(const char *dir, const char *name) {
  char p[900];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return access(p, F_OK) == 0;
}

/* the manifest lists `name` with the file's size as stat() gives it */
static int manifest_lists(const char *man, const char *dir, const char *name) {
  char p[900], needle[400];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", dir, name);
  if (stat(p, &st) != 0) return 0;
  snprintf(needle, sizeof needle, "{\"name\": \"%s\", \"bytes\": %lld}", name, (long long)st.st_size);
  return strstr(man, needle) != NULL;
}

/* the CLI with argv, optionally under a file-size limit (a full disk: each
 * write past it fails with EFBIG, SIGXFSZ ignored as a disk gives no signal) */
static int run_cli_argv(const char *const *argv, long fsize_limit) {
  const char *cli = getenv("WR_CLI");
  if (!cli) cli = "./winkrock";
  pid_t pid = fork();
  if (pid == 0) {
    int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, 1), dup2(devnull, 2);
    if (fsize_limit > 0) {
      struct rlimit rl = {(rlim_t)fsize_limit, (rlim_t)fsize_limit};
      signal(SIGXFSZ, SIG_IGN);
      setrlimit(RLIMIT_FSIZE, &rl);
    }
    execv(cli, (char *const *)argv);
    _exit(127);
  }
  int ws = 0;
  waitpid(pid, &ws, 0);
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
}

/* out of memory in synth (issue 11 item 4: it exited 0 with an empty
 * message): a 60 MB address space and a 405 000-sample record.  Not under
 * AddressSanitizer, which cannot start in so small an address space. */
static void test_synth_oom(const char *dir) {
#ifndef __SANITIZE_ADDRESS__
  const char *cli = getenv("WR_CLI");
  if (!cli) cli = "./winkrock";
  char out[700], errp[720];
  snprintf(out, sizeof out, "%s/oom.csv", dir);
  snprintf(errp, sizeof errp, "%s/oom.err", dir);
  pid_t pid = fork();
  if (pid == 0) {
    int fd = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd >= 0) dup2(fd, 2);
    int nul = open("/dev/null", O_WRONLY);
    if (nul >= 0) dup2(nul, 1);
    struct rlimit rl = {60u << 20, 60u << 20};
    setrlimit(RLIMIT_AS, &rl);
    execl(cli, "winkrock", "synth", "cases/system1_free_3pct.yaml", "--out", out, "--duration", "20", "--rate",
          "20000", (char *)NULL);
    _exit(127);
  }
  int ws = 0;
  waitpid(pid, &ws, 0);
  char *msg = slurp(errp, NULL);
  int code = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  char what[300];
  snprintf(what, sizeof what, "synth out of memory (60 MB address space) -> exit %d, non-zero, saying so: %.120s", code,
           msg ? msg : "");
  CHECK_TRUE(code != 0 && code != 127 && msg && strstr(msg, "out of memory"), what);
  free(msg);
#else
  (void)dir;
  printf("note: synth out-of-memory check skipped under AddressSanitizer\n");
#endif
}

/* SIGINT during diagnose (issue 11 item 6): it stops the round it is in,
 * decides nothing on the fits the interrupt cut short, writes its report
 * (what was kept before) and exits 8 within seconds */
static void test_diagnose_sigint(const char *dir) {
  const char *cli = getenv("WR_CLI");
  if (!cli) cli = "./winkrock";
  char rec[700], od[700], jp[800], mp[800];
  snprintf(rec, sizeof rec, "%s/incl.csv", dir);
  snprintf(od, sizeof od, "%s/diag_int", dir);
  snprintf(jp, sizeof jp, "%s/diagnose.json", od);
  snprintf(mp, sizeof mp, "%s/manifest.json", od);
  const char *syn[] = {cli, "synth", "cases/system1_free_3pct.yaml", "--out", rec, "--set", "pad.inclination=0.01",
                       "--noise", "2e-5", "--duration", "3", "--quiet", NULL};
  int code = run_cli_argv(syn, 0);
  char lg[800];
  snprintf(lg, sizeof lg, "%s/diag_int.log", dir);
  pid_t pid = fork();
  if (pid == 0) {
    int fd = open(lg, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    execl(cli, "winkrock", "diagnose", "cases/system1_free_3pct.yaml", rec, "--springs", "8", "--out", od,
          (char *)NULL);
    _exit(127);
  }
  /* the interrupt is sent once the screening has begun (its first "round 1"
   * line; at most 300 s), not after a fixed time: under a sanitizer on a
   * loaded machine 6 s still fell in the declared fit */
  for (int w = 0; w < 3000; ++w) {
    char *l = slurp(lg, NULL);
    int go = l && strstr(l, "round 1:");
    free(l);
    if (go) break;
    usleep(100000);
  }
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  kill(pid, SIGINT);
  int ws = 0;
  waitpid(pid, &ws, 0);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  char *j = slurp(jp, NULL), *m = slurp(mp, NULL);
  int st = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  char what[200];
  snprintf(what, sizeof what, "CLI diagnose: SIGINT in round 1 -> exit %d (want 8) in %.1f s, its report written", st,
           secs);
  CHECK_TRUE(code == 0 && st == 8 && j && strstr(j, "\"verdict\": \"Interrupted in round ") &&
                 !strstr(j, "\"interrupted\": 0") && m && strstr(m, "\"status\": \"partial\""),
             what);
  free(j), free(m);
}

/* a kill during a write (SIGKILL: no handler runs): the target stays the
 * earlier file, byte for byte; the folder has no manifest (the run did not
 * finish); the next run removes the temporary */
static int find_tmp(const char *dir, char *name, size_t n) {
  DIR *d = opendir(dir);
  struct dirent *e;
  int found = 0;
  while (d && (e = readdir(d)) != NULL)
    if (strstr(e->d_name, "winkler_series.csv.tmp.")) {
      snprintf(name, n, "%s", e->d_name);
      found = 1;
    }
  if (d) closedir(d);
  return found;
}

static void test_kill_during_write(const char *dir) {
  const char *cli = getenv("WR_CLI");
  if (!cli) cli = "./winkrock";
  char od[700], sp[800], mp[800];
  snprintf(od, sizeof od, "%s/killw", dir);
  snprintf(sp, sizeof sp, "%s/winkler_series.csv", od);
  snprintf(mp, sizeof mp, "%s/manifest.json", od);
  const char *first[] = {cli, "run", "cases/system1_free_3pct.yaml", "--out", od, "--quiet", "--duration", "2", NULL};
  int c1 = run_cli_argv(first, 0);
  long n0 = 0, n1 = 0;
  char *a0 = slurp(sp, &n0);
  pid_t pid = fork();
  if (pid == 0) {
    int nul = open("/dev/null", O_WRONLY);
    if (nul >= 0) dup2(nul, 1), dup2(nul, 2);
    execl(cli, "winkrock", "run", "cases/system1_free_3pct.yaml", "--out", od, "--quiet", "--duration", "40",
          (char *)NULL);
    _exit(127);
  }
  char tmp[300] = "";
  int caught = 0;
  for (int k = 0; k < 600000 && !caught; ++k) { /* up to 60 s, every 0.1 ms */
    caught = find_tmp(od, tmp, sizeof tmp);
    if (!caught) {
      int ws;
      if (waitpid(pid, &ws, WNOHANG) == pid) break;
      usleep(100);
    }
  }
  kill(pid, SIGKILL);
  waitpid(pid, NULL, 0);
  char *a1 = slurp(sp, &n1);
  int has_tmp = find_tmp(od, tmp, sizeof tmp);
  char what[240];
  snprintf(what, sizeof what, "SIGKILL during the series' write (caught: %d): the earlier %ld-byte series kept byte for "
                              "byte (%ld), its temporary left, no manifest", caught, n0, n1);
  CHECK_TRUE(c1 == 0 && caught && a0 && a1 && n0 == n1 && !memcmp(a0, a1, (size_t)n0) && has_tmp &&
                 access(mp, F_OK) != 0,
             what);
  free(a0), free(a1);
  int c3 = run_cli_argv(first, 0);
  CHECK_TRUE(c3 == 0 && !find_tmp(od, tmp, sizeof tmp) && access(mp, F_OK) == 0,
             "... the next run finishes, removes the temporary and writes its manifest");
}

static void test_outdir(const char *dir) {
  const char *cli = getenv("WR_CLI");
  if (!cli) cli = "./winkrock";
  char od[700], man[800];
  snprintf(od, sizeof od, "%s/outdir", dir);
  snprintf(man, sizeof man, "%s/manifest.json", od);
  const char *c = "cases/system1_free_3pct.yaml";
  const char *run_w[] = {cli, "run", c, "--out", od, "--quiet", "--duration", "1", NULL};
  int code = run_cli_argv(run_w, 0);
  char *m = slurp(man, NULL);
  CHECK_TRUE(code == 0 && m && strstr(m, "\"status\": \"complete\"") && strstr(m, "\"exit_status\": 0"),
             "outdir: a complete run writes manifest.json last, status complete, exit 0");
  CHECK_TRUE(m && manifest_lists(m, od, "winkler_series.csv") && manifest_lists(m, od, "winkler_impacts.csv") &&
                 manifest_lists(m, od, "winkler_solver.csv") && strstr(m, "\"case_fnv1a64\": \"") &&
                 strstr(m, "\"winkrock\": \"" WINKROCK_VERSION "\""),
             "outdir: ... listing each file with its size on disk, the case hash and the version");
  free(m);
  /* a user's file beside the outputs, and a temporary a killed run left */
  char p[900];
  snprintf(p, sizeof p, "%s/notes.txt", od);
  write_file(p, "mine\n");
  snprintf(p, sizeof p, "%s/winkler_series.csv.tmp.4242", od);
  write_file(p, "t [s],theta [rad]\n0,0.0");
  const char *run_s[] = {cli, "run", c, "--out", od, "--quiet", "--duration", "1", "--model", "srm", NULL};
  code = run_cli_argv(run_s, 0);
  m = slurp(man, NULL);
  CHECK_TRUE(code == 0 && !file_exists(od, "winkler_series.csv") && !file_exists(od, "winkler_impacts.csv") &&
                 file_exists(od, "srm_series.csv") && m && strstr(m, "\"stale_removed\": [\"winkler_series.csv\""),
             "outdir: a re-run writing other files removes the earlier run's (manifest: stale_removed)");
  CHECK_TRUE(file_exists(od, "notes.txt") && !file_exists(od, "winkler_series.csv.tmp.4242"),
             "outdir: ... keeps a file no manifest named, removes a killed run's temporary");
  free(m);
  /* the lock: a holder (here this test) makes a second run stop at once,
   * exit 9, without touching the folder */
  snprintf(p, sizeof p, "%s/.winkrock.lock", od);
  int fd = open(p, O_RDWR | O_CREAT, 0666);
  int locked = fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0;
  long l0 = 0, l1 = 0;
  char *m0 = slurp(man, &l0);
  code = run_cli_argv(run_w, 0);
  char *m1 = slurp(man, &l1);
  CHECK_TRUE(locked && code == 9 && m0 && m1 && l0 == l1 && !memcmp(m0, m1, (size_t)l0) &&
                 !file_exists(od, "winkler_series.csv"),
             "outdir: a second run into a locked folder exits 9 and leaves it as it was");
  free(m0), free(m1);
  char args[1200], msg[4096];
  snprintf(args, sizeof args, "run %s --out %s --quiet --duration 1", c, od);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 9 && strstr(msg, "another winkrock run") && strstr(msg, ".winkrock.lock"),
             "outdir: ... saying another run holds it");
  if (fd >= 0) close(fd);
  /* two runs at once into one folder: one writes, the other exits 9 (or
   * they do not overlap and both finish); the folder holds one whole run */
  {
    const char *run_f[] = {cli, "run", "cases/system2_free_3pct_flexible.yaml", "--out", od, "--quiet", NULL};
    pid_t a = fork();
    if (a == 0) _exit(run_cli_argv(run_f, 0));
    usleep(200000);
    int cb = run_cli_argv(run_f, 0);
    int ws = 0;
    waitpid(a, &ws, 0);
    int ca = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
    m = slurp(man, NULL);
    char what[200];
    snprintf(what, sizeof what, "outdir: two runs at once into one folder: exits %d and %d, one manifest, complete", ca,
             cb);
    CHECK_TRUE(((ca == 0 && cb == 9) || (ca == 0 && cb == 0)) && m && strstr(m, "\"status\": \"complete\"") &&
                   manifest_lists(m, od, "winkler_series.csv"),
               what);
    free(m);
  }
  /* a full disk during the series' write: the earlier series is kept whole,
   * no temporary is left, the exit status is 5 and the manifest says failed */
  long s0 = 0, s1 = 0;
  snprintf(p, sizeof p, "%s/winkler_series.csv", od);
  char *a0 = slurp(p, &s0);
  const char *run_f2[] = {cli, "run", "cases/system2_free_3pct_flexible.yaml", "--out", od, "--quiet",
                          "--duration", "1", NULL};
  code = run_cli_argv(run_f2, 65536);
  char *a1 = slurp(p, &s1);
  m = slurp(man, NULL);
  int tmp_left = 0;
  {
    char cmd[1000];
    snprintf(cmd, sizeof cmd, "ls %s | grep -q '\\.tmp\\.'", od);
    tmp_left = system(cmd) == 0;
  }
  char what[240];
  snprintf(what, sizeof what, "outdir: a full disk (64 KiB file-size limit) -> exit %d (want 5), earlier series "
                              "kept (%ld -> %ld bytes), no temporary left, manifest failed",
           code, s0, s1);
  CHECK_TRUE(code == 5 && a0 && a1 && s0 > 65536 && s0 == s1 && !memcmp(a0, a1, (size_t)s0) && !tmp_left && m &&
                 strstr(m, "\"status\": \"failed\"") && strstr(m, "\"earlier_run_files_kept\": [\"winkler_series.csv\""),
             what);
  free(a0), free(a1), free(m);
}

int main(void) {
  /* ---- case files ---- */
  expect_case_error(subst("6000", "0.03") + 16, "units", "missing units");
  {
    char t[2048];
    snprintf(t, sizeof t, "%s", subst("6000", "0.03"));
    memcpy(strstr(t, "kip-in-s"), "kip-ft-s", 8);
    expect_case_error(t, "units", "unknown unit system kip-ft-s");
  }
  expect_case_error(subst("-6000", "0.03"), "pad.modulus", "negative pad modulus");
  expect_case_error(subst("nan", "0.03"), "pad.modulus", "NaN pad modulus");
  expect_case_error(subst("6 ksi", "0.03"), "pad.modulus", "modulus with a unit suffix");
  expect_case_error(subst("[1, 2]", "0.03"), "pad.modulus", "modulus as a list");
  expect_case_error(subst("6000", "inf"), "initial.drift", "infinite drift");
  {
    char t[2048];
    snprintf(t, sizeof t, "%s", subst("6000", "0.03"));
    char *p = strstr(t, "  thickness: 1\n");
    memmove(p, p + 15, strlen(p + 15) + 1);
    expect_case_error(t, "pad.thickness", "missing pad.thickness");
  }
  {
    char t[2048];
    snprintf(t, sizeof t, "%s  thicknes: 2\n", subst("6000", "0.03"));
    /* appended under solver: -> unknown key in solver */
    expect_case_error(t, "solver.thicknes", "misspelt key");
  }
  {
    char t[2048];
    snprintf(t, sizeof t, "%s  formulation: fast\n", subst("6000", "0.03"));
    expect_case_error(t, "solver.formulation", "unknown formulation");
    snprintf(t, sizeof t, "%s  formulation: full\n  tangential: lumped\n", subst("6000", "0.03"));
    expect_case_error(t, "solver.tangential", "a lumped tangential element with the full formulation");
  }
  {
    /* issue 11: duplicate keys, sections and documents; strings as numbers;
     * a list where a name goes */
    char t[2048];
    expect_case_error(edit_case("  thickness: 1\n", 0, "  modulus: 3000\n"), "pad.modulus", "a second pad.modulus");
    CHECK_TRUE(strstr(last_err.message, "lines 6 and 7") != NULL, "the duplicate's message names both lines");
    snprintf(t, sizeof t, "%sinitial:\n  drift: 0.01\n", subst("6000", "0.03"));
    expect_case_error(t, "initial", "a second initial section");
    snprintf(t, sizeof t, "%s---\n%s", subst("6000", "0.03"), subst("6000", "0.02"));
    expect_case_error(t, "", "a second YAML document");
    CHECK_TRUE(strstr(last_err.message, "second YAML document at line") != NULL,
               "the second document's message gives its line");
    expect_case_error(subst("\"6000\"", "0.03"), "pad.modulus", "a quoted number");
    expect_case_error(subst("'6000'", "0.03"), "pad.modulus", "a single-quoted number");
    expect_case_error(subst("!!str 6000", "0.03"), "pad.modulus", "a number tagged !!str");
    CHECK_TRUE(strstr(last_err.message, "tagged !!str") != NULL, "... saying it is tagged !!str");
    expect_case_error(subst("!mine 6000", "0.03"), "pad.modulus", "a number with a local tag");
    expect_case_error(edit_case("name: t\n", 8, "name: [a, b]\n"), "name", "a list as the case name");
    expect_case_error(edit_case("name: t\n", 8, "name: ../../..\n"), "name", "a name that climbs out of out/ (../../..)");
  }
  {
    char t[2048];
    expect_case_error(edit_case("  thickness: 1\n", 0, "  depth: 0\n"), "pad.depth",
                      "pad.depth 0 (was replaced by the column's)");
    snprintf(t, sizeof t, "%s  output_rate: 1e-9\n", subst("6000", "0.03"));
    expect_case_error(t, "solver.output_rate", "an output rate giving one row");
    expect_case_error(edit_case("weight: 1.18", 12, "weight: 1e300"), "pad.modulus",
                      "a 1e300 kip weight (pressed the pad 8.5e293 in: NaN balance, 'ok')");
    expect_case_error(edit_case("depth: 14, weight", 9, "depth: -14"), "body.column.depth", "a negative column depth");
    expect_case_error(edit_case("pad:\n", 0, "  blocks:\n    - {width: 50, height: 12, depth: -50, weight: 2.38, bottom: 36.5}\n"),
                      "body.blocks", "a negative block depth");
    expect_case_error(edit_case("pad:\n", 0, "  blocks:\n    - {width: 50, height: 12, depth: 50, weight: 2.38, bottom: -20}\n"),
                      "body.blocks", "a block inside the foundation (bottom -20)");
    snprintf(t, sizeof t, "%srigid:\n  mfrm_c: -5\n", subst("6000", "0.03"));
    expect_case_error(t, "rigid.mfrm_c", "a negative MFRM c");
    /* the pad's strength (docs/pad-strength.md) */
    expect_case_error(edit_case("  thickness: 1\n", 0, "  strength: -6\n"), "pad.strength", "a negative pad strength");
    expect_case_error(edit_case("  thickness: 1\n", 0, "  strength: .nan\n"), "pad.strength", "a NaN pad strength");
    expect_case_error(edit_case("  thickness: 1\n", 0, "  plastic: true\n"), "pad.plastic",
                      "a plastic pad without its strength");
    expect_case_error(edit_case("  thickness: 1\n", 0, "  plastic: maybe\n"), "pad.plastic", "pad.plastic not a boolean");
    expect_case_error(edit_case("  thickness: 1\n", 0, "  strength: 6\n  plastic: true\n  yield_time: -1\n"),
                      "pad.yield_time", "a negative yield time");
    snprintf(t, sizeof t, "%s  formulation: condensed\n  tangential: lumped\n",
             edit_case("  thickness: 1\n", 0, "  strength: 6\n  plastic: true\n"));
    expect_case_error(t, "pad.plastic", "a plastic pad with the lumped tangential element");
    /* the toe's and the foundation's compliance (docs/compliance.md): each
     * line put into the pad section */
    static const char *const comp_bad[][3] = {
        {"  compliance: {modulus: 3825}\n", "pad.compliance.foundation_depth", "compliance without the foundation's depth"},
        {"  compliance: {modulus: -3825, foundation_depth: 24}\n", "pad.compliance.modulus", "a negative toe modulus"},
        {"  compliance: {modulus: 3825, foundation_depth: 24, poisson: 0.5}\n", "pad.compliance.poisson", "Poisson 0.5"},
        {"  compliance: {modulus: 3825, foundation_depth: 1}\n", "pad.compliance.foundation_depth",
         "a foundation depth below b/2 (not positive definite)"},
        {"  compliance: {modulus: 3825, foundation_depth: 24, depht: 3}\n", "pad.compliance", "a misspelt compliance key"},
        {"  compliance: 3825\n", "pad.compliance", "compliance not a mapping"},
        {"  strength: 6\n  plastic: true\n  compliance: {modulus: 3825, foundation_depth: 24}\n", "pad.compliance",
         "compliance with a plastic pad (not yet)"},
        {"  integration: point\n  compliance: {modulus: 3825, foundation_depth: 24}\n", "pad.integration",
         "compliance with point springs"},
        {"  compliance: {modulus: 3825, foundation_depth: 24, foundation_poisson: 0.7}\n",
         "pad.compliance.foundation_poisson", "a foundation Poisson ratio of 0.7"},
    };
    for (size_t k = 0; k < sizeof comp_bad / sizeof comp_bad[0]; ++k)
      expect_case_error(edit_case("  thickness: 1\n", 0, comp_bad[k][0]), comp_bad[k][1], comp_bad[k][2]);
    snprintf(t, sizeof t, "%s  formulation: condensed\n  tangential: lumped\n",
             edit_case("  thickness: 1\n", 0, "  compliance: {modulus: 3825, foundation_depth: 24}\n"));
    expect_case_error(t, "pad.compliance", "compliance with the lumped tangential element (not yet)");
    expect_case_error(edit_case("  springs: 16\n", strlen("  springs: 16\n"),
                                "  springs: 2048\n  compliance: {modulus: 3825, foundation_depth: 24}\n"),
                      "pad.springs", "compliance with 2048 springs (a dense coupling: at most 1024)");
  }
  {
    /* outputs are written whole or not at all (atomic.h): the target is
     * replaced only by a complete file, an aborted write leaves it as it was,
     * and no temporary file stays behind */
    const char *path = "build-test-atomic.csv";
    FILE *f = fopen(path, "w");
    fputs("old,content\n", f);
    fclose(f);
    wr_atomic a;
    wr_error ae;
    FILE *g = wr_atomic_open(&a, path, &ae);
    CHECK_TRUE(g != NULL, "atomic: a temporary file opens beside the target");
    if (g) {
      fputs("half a line", g);
      wr_atomic_abort(&a);
    }
    char buf[64] = {0};
    f = fopen(path, "r");
    if (f) { if (!fgets(buf, sizeof buf, f)) buf[0] = 0; fclose(f); }
    CHECK_TRUE(!strcmp(buf, "old,content\n"), "atomic: an aborted write keeps the earlier file");
    wr_table t;
    wr_table_init(&t);
    wr_table_add_col(&t, "t", "s");
    double row[1] = {1.5};
    wr_table_push(&t, row);
    CHECK_TRUE(wr_table_write_csv(&t, path, &ae) == WR_OK, "atomic: a table written over the earlier file");
    f = fopen(path, "r");
    if (f) { if (!fgets(buf, sizeof buf, f)) buf[0] = 0; fclose(f); }
    CHECK_TRUE(!strncmp(buf, "t [s]", 5), "atomic: ... and the file is the new one");
    char tmpname[128];
    snprintf(tmpname, sizeof tmpname, "%s.tmp.%ld", path, (long)getpid());
    CHECK_TRUE(access(tmpname, F_OK) != 0, "atomic: no temporary file left behind");
    CHECK_TRUE(wr_table_write_csv(&t, "build-no-such-dir/x.csv", &ae) == WR_ERR_IO &&
                   strstr(ae.message, "build-no-such-dir/x.csv"),
               "atomic: a folder that does not exist -> WR_ERR_IO naming the path");
    wr_table_free(&t);
    remove(path);
  }
  expect_case_error("units: kip-in-s\nbody: {column: {width: 14\n", "", "YAML syntax error");
  {
    wr_case c;
    wr_error err;
    wr_status st = wr_case_load("/nonexistent/dir/case.yaml", &c, &err);
    CHECK_TRUE(st == WR_ERR_IO && strstr(err.message, "cannot open"), "unreadable case file -> WR_ERR_IO");
  }
  {
    char txt[2048];
    snprintf(txt, sizeof txt, "%sflexible: {modulus: 0, modes: 2}\n", subst("6000", "0.03"));
    expect_case_error(txt, "flexible.modulus", "flexible modes with a zero column modulus");
    snprintf(txt, sizeof txt, "%sflexible: {modulus: 3825, damping: [0.02, -1]}\n", subst("6000", "0.03"));
    expect_case_error(txt, "flexible.damping", "negative modal damping");
    snprintf(txt, sizeof txt, "%sflexible: {modulus: 3825, modes: 2, damping_law: rayleigh}\n", subst("6000", "0.03"));
    expect_case_error(txt, "flexible.damping_law", "an unknown modal damping law");
    snprintf(txt, sizeof txt, "%sflexible: {modulus: 3825, modes: 2, damping_law: stiffness, damping: [0.02, 0.1]}\n",
             subst("6000", "0.03"));
    expect_case_error(txt, "flexible.damping", "a list of ratios with the stiffness-proportional law");
  }
  /* ---- the static start ---- */
  {
    wr_model_def d = system1_def(0.03, 32);
    d.pad.friction = 0.01;
    wr_error err;
    wr_result r;
    wr_status st = run_def(&d, &r, &err);
    CHECK_TRUE(st == WR_ERR_STATIC && !strcmp(err.field, "initial.drift"),
               "mu = 0.01 cannot hold 3% drift -> WR_ERR_STATIC naming initial.drift");
    wr_result_free(&r);
  }
  /* ---- overturning: System 1 released at 0.2 rad > alpha = 0.176 ---- */
  {
    wr_model_def d = system1_def(0.2, 32);
    wr_error err;
    wr_result r;
    wr_status st = run_def(&d, &r, &err);
    int ct = wr_table_col(&r.series, "theta");
    double last = r.series.nrows ? wr_table_at(&r.series, r.series.nrows - 1, ct) : NAN;
    CHECK_TRUE(st == WR_OVERTURNED && isfinite(err.time) && err.time > 0,
               "released beyond alpha -> WR_OVERTURNED with the time");
    CHECK_TRUE(r.series.nrows > 10 && last > 0.2, "the series up to the overturn is kept");
    /* a lean run (the fits': no energy books, the overturning angle checked at
     * each output instead of as a root) overturns too, at most one output
     * interval after the exact root's time */
    wr_model_def dl = d;
    dl.solver.no_energy = 1;
    wr_error el;
    wr_result rl;
    wr_status sl = run_def(&dl, &rl, &el);
    char what[300];
    snprintf(what, sizeof what, "lean run released beyond alpha -> WR_OVERTURNED at t = %.6g s (root: %.6g s)",
             el.time, err.time);
    CHECK_TRUE(sl == WR_OVERTURNED && el.time >= err.time - 1e-9 &&
                   el.time <= err.time + 1.0 / d.solver.output_rate + 1e-9,
               what);
    wr_result_free(&rl);
    wr_result_free(&r);
  }
  /* ---- solver failure: too few steps allowed ---- */
  {
    wr_model_def d = system1_def(0.03, 32);
    d.solver.max_steps = 20;
    d.solver.output_rate = 100;
    wr_error err;
    wr_result r;
    wr_status st = run_def(&d, &r, &err);
    char what[800];
    snprintf(what, sizeof what, "max_steps 20 -> WR_ERR_SOLVER with time and flag (%s)", err.message);
    CHECK_TRUE(st == WR_ERR_SOLVER && isfinite(err.time) && strstr(err.message, "IDA_TOO_MUCH_WORK"), what);
    CHECK_TRUE(r.series.nrows >= 1 && r.status == st, "the partial series is kept in the result");
    wr_result_free(&r);
  }
  /* ---- a NaN state makes the residual ask IDA for a smaller step ---- */
  {
    wr_model_def d = system1_def(0.03, 8);
    wr_model *m;
    wr_error err;
    wr_model_create(&d, &m, &err);
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp),
           *res = calloc((size_t)m->neq, sizeof *res);
    y[Y_TH] = NAN;
    CHECK_TRUE(wr_dae_residual(m, y, yp, res) > 0, "NaN state -> recoverable residual failure (> 0)");
    free(y); free(yp); free(res);
    wr_model_destroy(m);
  }
  /* ---- the command line: exit statuses and messages ---- */
  char dir[] = "/tmp/wr_test_errors_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char path[512], args[1024], msg[4096];
  snprintf(path, sizeof path, "%s/bad.yaml", dir);
  write_file(path, subst("-5", "0.03"));
  snprintf(args, sizeof args, "run %s --out %s/o", path, dir);
  int code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 2 && strstr(msg, "pad.modulus"), "CLI: negative modulus -> exit 2 naming pad.modulus");
  snprintf(path, sizeof path, "%s/over.yaml", dir);
  write_file(path, subst("6000", "0.25"));
  snprintf(args, sizeof args, "run %s --out %s/over", path, dir);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 4 && strstr(msg, "overturned at t ="), "CLI: overturning -> exit 4 with the time");
  snprintf(path, sizeof path, "%s/over/winkler_series.csv", dir);
  CHECK_TRUE(access(path, R_OK) == 0, "CLI: the series up to the overturn was written");
  snprintf(path, sizeof path, "%s/over/winkler_solver.csv", dir);
  CHECK_TRUE(access(path, R_OK) == 0, "CLI: the solver log up to the overturn was written");
  /* bench: a bad --rtol is a usage error; --anatomy reads a short run's impacts */
  code = run_cli("bench --rtol 2", msg, sizeof msg);
  CHECK_TRUE(code == 1 && strstr(msg, "--rtol"), "CLI bench: --rtol 2 -> usage error naming it");
  snprintf(path, sizeof path, "%s/good.yaml", dir);
  write_file(path, subst("6000", "0.03"));
  snprintf(args, sizeof args, "bench --anatomy --springs 8 --case %s", path);
  code = run_cli_stream(args, msg, sizeof msg, 1);
  CHECK_TRUE(code == 0 && strstr(msg, "impacts:") && strstr(msg, "steps around each impact"),
             "CLI bench --anatomy on a 1 s case: exit 0, the per-impact table and its summary");
  snprintf(args, sizeof args, "run %s/none.yaml", dir);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 5 && strstr(msg, "cannot open"), "CLI: missing case file -> exit 5");
  code = run_cli("frobnicate", msg, sizeof msg);
  CHECK_TRUE(code == 1, "CLI: unknown command -> exit 1");
  snprintf(args, sizeof args, "run %s/bad.yaml --springs 1", dir);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 1 && strstr(msg, "--springs"), "CLI: --springs 1 -> usage error naming it");
  expect_cli(1, "--max-runs", "CLI fit: --max-runs -5 -> usage error naming it",
             "fit cases/system1_free_3pct.yaml %s/good.yaml --free pad.modulus --max-runs -5", dir);
  expect_cli(1, "--springs", "CLI fit: --springs 1e10 -> usage error naming it",
             "fit cases/system1_free_3pct.yaml %s/good.yaml --free pad.modulus --springs 1e10", dir);
  expect_cli(1, "--steps", "CLI pushover: --steps 1e12 -> usage error naming it", "pushover %s/good.yaml --steps 1e12",
             dir);
  {
    /* --set p=v gives the case's p the value v in fit (and diagnose) as in
     * synth: the fit starts from the declared value, so fit.json's start
     * of pad.modulus is the value given (before, fit and diagnose accepted
     * --set and ignored it) */
    char fdir[600], jp[700];
    snprintf(fdir, sizeof fdir, "%s/fitset", dir);
    snprintf(args, sizeof args,
             "fit cases/system1_free_3pct.yaml tests/bed/records/s1_free_control.csv --free pad.modulus --max-runs 1 "
             "--springs 8 --duration 1 --set pad.modulus=1234.5 --quiet --out %s", fdir);
    code = run_cli(args, msg, sizeof msg);
    snprintf(jp, sizeof jp, "%s/fit.json", fdir);
    long jl = 0;
    char *js = slurp(jp, &jl);
    const char *st = js ? strstr(js, "\"start\": ") : NULL;
    double start = st ? atof(st + 9) : NAN;
    CHECK_TRUE(code == 0 && fabs(start - 1234.5) < 1e-9, "CLI fit --set pad.modulus=1234.5: the fit starts from 1234.5");
    free(js);
    expect_cli(1, "--set", "CLI analyze --set without --case: usage error (nothing to set it on)",
               "analyze tests/bed/records/s1_free_control.csv --set pad.modulus=1");
    expect_cli(1, "--release-fixed-point", "CLI synth --release-fixed-point: usage error (an option of fit and diagnose)",
               "synth cases/system1_free_3pct.yaml --release-fixed-point --out %s/x.csv", dir);
    expect_cli(1, "--damping-profile", "CLI fit --damping-profile: usage error (an option of diagnose)",
               "fit cases/system1_free_3pct.yaml tests/bed/records/s1_free_control.csv --free pad.modulus "
               "--damping-profile --out %s/fitdp", dir);
    expect_cli(1, "--no-damping-profile", "CLI fit --no-damping-profile: usage error (an option of diagnose)",
               "fit cases/system1_free_3pct.yaml tests/bed/records/s1_free_control.csv --free pad.modulus "
               "--no-damping-profile --out %s/fitdp2", dir);
    expect_cli(1, "--refine-ladder", "CLI fit --refine-ladder: usage error (an option of diagnose)",
               "fit cases/system1_free_3pct.yaml tests/bed/records/s1_free_control.csv --free pad.modulus "
               "--refine-ladder --out %s/fitrl", dir);
    expect_cli(2, "sensor.offset", "CLI fit --set sensor.offset: refused, naming it (a record's parameter, not the case's)",
               "fit cases/system1_free_3pct.yaml tests/bed/records/s1_free_control.csv --free pad.modulus "
               "--set sensor.offset=0.001 --out %s/fitset2", dir);
  }
  {
    char out[8192];
    int hc = run_cli_stream("fit --help", out, sizeof out, 1);
    CHECK_TRUE(hc == 0 && strstr(out, "fit CASE DATA"), "CLI: 'fit --help' prints the usage with fit's options, exit 0");
  }
  {
    /* SIGINT during a run: it stops at the next output time, writes the rows
     * it has (whole lines) and exits 8 */
    const char *cli = getenv("WR_CLI");
    char odir[600];
    snprintf(odir, sizeof odir, "%s/sigint", dir);
    pid_t pid = fork();
    if (pid == 0) {
      execl(cli, "winkrock", "run", "cases/system2_free_3pct_flexible.yaml", "--out", odir, "--duration", "120",
            "--quiet", (char *)NULL);
      _exit(127);
    }
    usleep(1500000);
    kill(pid, SIGINT);
    int ws = 0;
    waitpid(pid, &ws, 0);
    CHECK_TRUE(WIFEXITED(ws) && WEXITSTATUS(ws) == 8, "CLI: SIGINT during a run -> exit 8");
    char sp[800];
    snprintf(sp, sizeof sp, "%s/winkler_series.csv", odir);
    FILE *f = fopen(sp, "r");
    long rows = 0, bad = 0;
    int ncol = 0;
    double tlast = NAN;
    char line[8192];
    while (f && fgets(line, sizeof line, f)) {
      size_t L = strlen(line);
      int c = 1;
      for (size_t k = 0; k < L; ++k) c += line[k] == ',';
      if (!ncol) ncol = c;
      else {
        ++rows;
        bad += c != ncol || L == 0 || line[L - 1] != '\n';
        tlast = atof(line);
      }
    }
    if (f) fclose(f);
    char what[160];
    snprintf(what, sizeof what, "... its series written, whole lines (%ld rows to t = %.3g s of 120)", rows, tlast);
    CHECK_TRUE(rows >= 2 && bad == 0 && tlast < 120, what);
    char mp[800];
    snprintf(mp, sizeof mp, "%s/manifest.json", odir);
    char *mf = slurp(mp, NULL);
    CHECK_TRUE(mf && strstr(mf, "\"status\": \"partial\"") && strstr(mf, "\"exit_status\": 8") &&
                   manifest_lists(mf, odir, "winkler_series.csv"),
               "... and its manifest says partial, exit 8, listing the series");
    free(mf);
  }
  expect_cli(1, "--out", "CLI: --out '' -> usage error naming it", "run %s/good.yaml --out ''", dir);
  expect_cli(1, "--out", "CLI fit: --out '' -> usage error naming it",
             "fit cases/system1_free_3pct.yaml %s/good.yaml --free pad.modulus --out ''", dir);
  expect_cli(1, "--formulation", "CLI: --formulation exact -> usage error naming it",
             "run %s/good.yaml --formulation exact", dir);
  expect_cli(1, "--formulation", "CLI fit: --formulation lumped -> usage error naming it",
             "fit cases/system1_free_3pct.yaml %s/good.yaml --formulation lumped", dir);
  /* measured records through the CLI (issue 5): bad records and parameters */
  snprintf(path, sizeof path, "%s/rec.csv", dir);
  write_file(path, "t [s],led1_dy [in]\n0,0\n0.01,0\n");
  snprintf(args, sizeof args, "fit cases/system1_free_3pct.yaml %s --free pad.modulus --out %s/f", path, dir);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 2 && strstr(msg, "missing the rotation"), "CLI fit: record without a rotation column -> exit 2 naming it");
  snprintf(args, sizeof args, "fit cases/system1_free_3pct.yaml %s --free pad.stiffness", path);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 1 && strstr(msg, "unknown parameter 'pad.stiffness'"), "CLI fit: unknown parameter -> exit 1 naming it");
  snprintf(args, sizeof args, "fit cases/system1_free_3pct.yaml %s", path);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 1 && strstr(msg, "--free"), "CLI fit: no --free -> exit 1 saying so");
  snprintf(args, sizeof args, "analyze %s/none.csv --case cases/system1_free_3pct.yaml", dir);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 5 && strstr(msg, "cannot open record"), "CLI analyze: unreadable record -> exit 5");
  snprintf(path, sizeof path, "%s/rec2.csv", dir);
  write_file(path, "t [s],theta [rad]\n0,0.03\n0.01,0.03\n0.02,x\n");
  snprintf(args, sizeof args, "diagnose cases/system1_free_3pct.yaml %s", path);
  code = run_cli(args, msg, sizeof msg);
  CHECK_TRUE(code == 2 && strstr(msg, "line 4, column 'theta'"), "CLI diagnose: a non-number -> exit 2 naming line and column");
  test_outdir(dir);
  test_synth_oom(dir);
  test_diagnose_sigint(dir);
  test_kill_during_write(dir);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) printf("note: could not remove %s\n", dir);
  CHECK_DONE();
}
