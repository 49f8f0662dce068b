/* One run's output folder (issue 11): an advisory lock while the run writes
 * into it, the earlier run's stale files removed, and a manifest written
 * last.
 *
 * - Lock: `DIR/.winkrock.lock`, flock(LOCK_EX | LOCK_NB), held until the
 *   process ends.  A second run into the same folder stops at once with
 *   EXIT_BUSY and names the holder's pid; two runs never interleave their
 *   files (each file is whole anyway: include/winkrock/atomic.h).
 * - The earlier manifest is removed before anything is written, so a folder
 *   without `manifest.json` is a run that has not finished (or was killed).
 * - Stale files: those the earlier run's manifest lists and this run did not
 *   write are removed at the end of a complete run (never a file no manifest
 *   named); after a partial or failed one they are kept and listed as the
 *   earlier run's ("earlier_run_files_kept").  Temporaries `NAME.tmp.PID`
 *   that a killed run left are removed at the start (under the lock no
 *   other run can own them).
 * - `manifest.json`, written last (atomically): the command line, the
 *   version, the case file and its FNV-1a 64-bit hash, the exit status and
 *   what it means, "complete" / "partial" / "failed", and every file the
 *   run wrote with its size. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "json.h"
#include "winkrock/atomic.h"

#define OD_MAX_FILES 1024

static struct {
  int active, lock_fd, argc;
  char **argv;
  char dir[1024];
  char case_path[1024];
  char started[32];
  char *old[OD_MAX_FILES];
  int n_old;
  char *files[OD_MAX_FILES];
  int n_files;
  pthread_mutex_t mu;
} od = {.lock_fd = -1, .mu = PTHREAD_MUTEX_INITIALIZER};

void cli_out_args(int argc, char **argv) {
  od.argc = argc;
  od.argv = argv;
}

/* a name this module may create or remove: one plain component */
static int plain_name(const char *s) {
  size_t n = strlen(s);
  return n > 0 && n < 256 && !strchr(s, '/') && strcmp(s, ".") && strcmp(s, "..");
}

static int listed(char *const *list, int n, const char *name) {
  for (int i = 0; i < n; ++i)
    if (!strcmp(list[i], name)) return 1;
  return 0;
}

static void observe(const char *path, void *ctx) {
  (void)ctx;
  size_t l = strlen(od.dir);
  if (strncmp(path, od.dir, l) || path[l] != '/' || !plain_name(path + l + 1)) return;
  pthread_mutex_lock(&od.mu);
  if (!listed(od.files, od.n_files, path + l + 1) && od.n_files < OD_MAX_FILES) {
    char *c = strdup(path + l + 1);
    if (c) od.files[od.n_files++] = c;
  }
  pthread_mutex_unlock(&od.mu);
}

static void utc_now(char *buf, size_t n) {
  time_t t = time(NULL);
  struct tm tm;
  gmtime_r(&t, &tm);
  strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* the file names an earlier manifest lists: every "name": "..." string that
 * is one plain component (the manifest is ours; anything else is skipped) */
static void read_old_manifest(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return;
  char *buf = malloc(1 << 20);
  size_t n = buf ? fread(buf, 1, (1 << 20) - 1, f) : 0;
  fclose(f);
  if (!buf) return;
  buf[n] = 0;
  const char *key = "\"name\": \"";
  for (char *p = strstr(buf, key); p && od.n_old < OD_MAX_FILES; p = strstr(p, key)) {
    p += strlen(key);
    char *q = strchr(p, '"');
    if (!q) break;
    *q = 0;
    if (plain_name(p) && !strchr(p, '\\')) {
      char *c = strdup(p);
      if (c) od.old[od.n_old++] = c;
    }
    p = q + 1;
  }
  free(buf);
}

/* NAME.tmp.PID: a temporary of wr_atomic_open */
static int is_temporary(const char *name) {
  const char *t = strstr(name, ".tmp.");
  if (!t || t == name) return 0;
  const char *d = t + 5;
  if (!*d) return 0;
  for (; *d; ++d)
    if (*d < '0' || *d > '9') return 0;
  return 1;
}

void cli_out_register(const char *path) {
  if (od.active) observe(path, NULL);
}

int cli_out_begin(const char *dir, const char *case_path) {
  if (od.active) return EXIT_OK; /* one managed folder per process: the first */
  if (cli_mkdirs(dir) != 0) {
    fprintf(stderr, "winkrock: error: cannot create output folder '%s': %s\n", dir, strerror(errno));
    return EXIT_IO;
  }
  snprintf(od.dir, sizeof od.dir, "%s", dir);
  char lock[1200];
  snprintf(lock, sizeof lock, "%s/.winkrock.lock", dir);
  int fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    fprintf(stderr, "winkrock: error: cannot write into output folder '%s': %s\n", dir, strerror(errno));
    return EXIT_IO;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    char who[32] = "";
    ssize_t k = pread(fd, who, sizeof who - 1, 0);
    who[k > 0 ? k : 0] = 0;
    who[strcspn(who, "\n")] = 0;
    if (e == EWOULDBLOCK || e == EAGAIN) {
      char pid[48] = "";
      if (*who) snprintf(pid, sizeof pid, " (pid %s)", who);
      fprintf(stderr,
              "winkrock: error: another winkrock run%s is writing into '%s' (it holds %s); wait for it to "
              "finish or give another --out\n",
              pid, dir, lock);
      close(fd);
      return EXIT_BUSY;
    }
    /* a file system without locks: go on unlocked, and say so */
    fprintf(stderr, "winkrock: warning: cannot lock '%s' (%s); concurrent runs into it are not detected\n", lock,
            strerror(e));
  }
  if (ftruncate(fd, 0) == 0) dprintf(fd, "%ld\n", (long)getpid());
  od.lock_fd = fd;
  char man[1200];
  snprintf(man, sizeof man, "%s/manifest.json", dir);
  read_old_manifest(man);
  if (unlink(man) != 0 && errno != ENOENT) {
    fprintf(stderr, "winkrock: error: cannot remove the earlier manifest '%s': %s\n", man, strerror(errno));
    return EXIT_IO;
  }
  DIR *dp = opendir(dir);
  if (dp) {
    struct dirent *de;
    while ((de = readdir(dp)) != NULL)
      if (is_temporary(de->d_name)) {
        char p[1400];
        snprintf(p, sizeof p, "%s/%s", dir, de->d_name);
        unlink(p);
      }
    closedir(dp);
  }
  snprintf(od.case_path, sizeof od.case_path, "%s", case_path ? case_path : "");
  utc_now(od.started, sizeof od.started);
  od.n_files = 0;
  wr_atomic_set_observer(observe, NULL);
  od.active = 1;
  return EXIT_OK;
}

static const char *exit_meaning(int rc) {
  switch (rc) {
  case EXIT_OK: return "finished";
  case EXIT_USAGE: return "usage error";
  case EXIT_INPUT: return "input rejected";
  case EXIT_SOLVER: return "solver failure: the series up to it was written";
  case EXIT_OVERTURN: return "the body overturned: the series up to then was written";
  case EXIT_IO: return "a file could not be read or written";
  case EXIT_BALANCE: return "finished, but the energy balance error exceeds solver.balance_tolerance";
  case EXIT_PLOT: return "finished; the figures were not made";
  case EXIT_INTERRUPTED: return "interrupted (SIGINT/SIGTERM): what was computed up to then was written";
  case EXIT_BUSY: return "another run held the folder";
  default: return "failed";
  }
}

static const char *status_word(int rc) {
  if (rc == EXIT_OK || rc == EXIT_BALANCE || rc == EXIT_PLOT) return "complete";
  if (rc == EXIT_SOLVER || rc == EXIT_OVERTURN || rc == EXIT_INTERRUPTED) return "partial";
  return "failed";
}

/* FNV-1a, 64 bits, of a file's bytes (0 and *ok = 0 when unreadable) */
static unsigned long long fnv1a_file(const char *path, int *ok) {
  unsigned long long h = 1469598103934665603ULL;
  *ok = 0;
  FILE *f = path && *path ? fopen(path, "rb") : NULL;
  if (!f) return 0;
  unsigned char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0)
    for (size_t i = 0; i < n; ++i) h = (h ^ buf[i]) * 1099511628211ULL;
  *ok = !ferror(f);
  fclose(f);
  return h;
}

int cli_out_end(int rc) {
  if (!od.active) return rc;
  wr_atomic_set_observer(NULL, NULL);
  od.active = 0;
  /* the earlier run's files this run did not write: removed when this run
   * is complete; kept and listed as the earlier run's when it is not (a
   * failed write keeps the earlier file, which is then the only one) */
  int complete = !strcmp(status_word(rc), "complete");
  char *removed[OD_MAX_FILES];
  int n_removed = 0;
  for (int i = 0; i < od.n_old; ++i) {
    if (listed(od.files, od.n_files, od.old[i]) || !strcmp(od.old[i], "manifest.json")) continue;
    char p[1400];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", od.dir, od.old[i]);
    if (lstat(p, &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (!complete || unlink(p) == 0) removed[n_removed++] = od.old[i];
  }
  char man[1200], finished[32];
  snprintf(man, sizeof man, "%s/manifest.json", od.dir);
  utc_now(finished, sizeof finished);
  wr_atomic at;
  wr_error err;
  FILE *f = wr_atomic_open(&at, man, &err);
  int out = rc;
  if (!f) {
    cli_error(&err);
    if (rc == EXIT_OK) out = EXIT_IO;
  } else {
    fprintf(f, "{\n  \"winkrock\": \"%s\",\n  \"command\": [", WINKROCK_VERSION);
    for (int i = 0; i < od.argc; ++i) {
      if (i) fputs(", ", f);
      wr_json_str(f, od.argv[i]);
    }
    fputs("],\n  \"case\": ", f);
    int ok = 0;
    unsigned long long h = fnv1a_file(od.case_path, &ok);
    if (*od.case_path) wr_json_str(f, od.case_path);
    else fputs("null", f);
    if (ok) fprintf(f, ",\n  \"case_fnv1a64\": \"%016llx\"", h);
    else fputs(",\n  \"case_fnv1a64\": null", f);
    fprintf(f, ",\n  \"status\": \"%s\",\n  \"exit_status\": %d,\n  \"meaning\": ", status_word(rc), rc);
    wr_json_str(f, exit_meaning(rc));
    fprintf(f, ",\n  \"started\": \"%s\",\n  \"finished\": \"%s\",\n  \"files\": [", od.started, finished);
    for (int i = 0; i < od.n_files; ++i) {
      char p[1400];
      struct stat st;
      snprintf(p, sizeof p, "%s/%s", od.dir, od.files[i]);
      long long bytes = stat(p, &st) == 0 ? (long long)st.st_size : -1;
      fprintf(f, "%s\n    {\"name\": ", i ? "," : "");
      wr_json_str(f, od.files[i]);
      fprintf(f, ", \"bytes\": %lld}", bytes);
    }
    fputs(od.n_files ? "\n  ]" : "]", f);
    fputs(complete ? ",\n  \"stale_removed\": [" : ",\n  \"earlier_run_files_kept\": [", f);
    for (int i = 0; i < n_removed; ++i) {
      if (i) fputs(", ", f);
      wr_json_str(f, removed[i]);
    }
    fputs("]\n}\n", f);
    if (wr_atomic_commit(&at, &err) != WR_OK) {
      cli_error(&err);
      if (rc == EXIT_OK) out = EXIT_IO;
    }
  }
  for (int i = 0; i < od.n_old; ++i) free(od.old[i]);
  for (int i = 0; i < od.n_files; ++i) free(od.files[i]);
  od.n_old = od.n_files = 0;
  if (od.lock_fd >= 0) close(od.lock_fd); /* releases the lock; the file stays (removing it races) */
  od.lock_fd = -1;
  return out;
}
