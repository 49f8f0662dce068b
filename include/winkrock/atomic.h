/* Output files written whole or not at all: the bytes go to a temporary file
 * in the target's folder, which is flushed, synced and renamed over the
 * target only after a complete, checked write.  A full disk or an
 * interrupted write leaves the earlier file (or none), never a truncated one. */
#ifndef WR_ATOMIC_H
#define WR_ATOMIC_H
#include <stdio.h>

#include "winkrock/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_atomic {
  FILE *f;
  char path[1100];  /* the target */
  char tmp[1200];   /* the temporary file beside it */
} wr_atomic;

/* Open a temporary file beside `path` for writing; NULL (and err set,
 * WR_ERR_IO naming the path) when it cannot be created. */
FILE *wr_atomic_open(wr_atomic *a, const char *path, wr_error *err);
/* Flush, sync and close the temporary file and rename it to the target; on
 * any failure remove it, keep the target as it was, and return WR_ERR_IO. */
wr_status wr_atomic_commit(wr_atomic *a, wr_error *err);
/* Drop the temporary file (the target is not touched). */
void wr_atomic_abort(wr_atomic *a);

/* Told the target's path after each successful commit (an output folder's
 * manifest keeps the list of what a run wrote); NULL: nobody.  One
 * observer per process; it is called from the committing thread. */
typedef void (*wr_atomic_observer)(const char *path, void *ctx);
void wr_atomic_set_observer(wr_atomic_observer fn, void *ctx);

#ifdef __cplusplus
}
#endif
#endif
