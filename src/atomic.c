/* Whole-or-nothing output files (include/winkrock/atomic.h). */
#include "winkrock/atomic.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static wr_atomic_observer observer;
static void *observer_ctx;

void wr_atomic_set_observer(wr_atomic_observer fn, void *ctx) {
  observer = fn;
  observer_ctx = ctx;
}

FILE *wr_atomic_open(wr_atomic *a, const char *path, wr_error *err) {
  memset(a, 0, sizeof *a);
  if (!path || !*path || strlen(path) >= sizeof a->path) {
    wr_error_set(err, WR_ERR_IO, path ? path : "", NAN, "cannot write '%s': empty or too long a path",
                 path ? path : "");
    return NULL;
  }
  snprintf(a->path, sizeof a->path, "%s", path);
  /* beside the target, so that the rename stays on one file system */
  snprintf(a->tmp, sizeof a->tmp, "%s.tmp.%ld", path, (long)getpid());
  a->f = fopen(a->tmp, "w");
  if (!a->f) {
    wr_error_set(err, WR_ERR_IO, path, NAN, "cannot write '%s': %s", path, strerror(errno));
    return NULL;
  }
  return a->f;
}

wr_status wr_atomic_commit(wr_atomic *a, wr_error *err) {
  if (!a->f) return wr_error_set(err, WR_ERR_IO, a->path, NAN, "cannot write '%s': not open", a->path);
  int bad = ferror(a->f) || fflush(a->f) != 0;
  int e = errno;
  if (!bad && fsync(fileno(a->f)) != 0) bad = 1, e = errno;
  if (fclose(a->f) != 0 && !bad) bad = 1, e = errno;
  a->f = NULL;
  if (!bad && rename(a->tmp, a->path) != 0) bad = 1, e = errno;
  if (bad) {
    remove(a->tmp);
    return wr_error_set(err, WR_ERR_IO, a->path, NAN, "write error on '%s' (%s): the earlier file, if any, is kept",
                        a->path, strerror(e));
  }
  if (observer) observer(a->path, observer_ctx);
  return WR_OK;
}

void wr_atomic_abort(wr_atomic *a) {
  if (a->f) fclose(a->f);
  a->f = NULL;
  if (a->tmp[0]) remove(a->tmp);
}
