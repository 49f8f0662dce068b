/* winkrock sweep on MPI ranks (built with -DWR_MPI=ON; docs/sweep.md).
 *
 *   mpirun -np K winkrock sweep SPEC.yaml [--out DIR] [--resume] [--keep-series]
 *
 * Every rank reads the spec and builds the same list of runs (the same ids,
 * the same order: longest first).  Rank 0 is the master: it opens the
 * output folder, skips the ids already in the table (--resume) and hands out
 * the runs one at a time to whichever worker asks (dynamic scheduling: a
 * worker's request carries the row of its last run); it writes each row as it
 * arrives, flushed, exactly as the threaded sweep does.  Ranks 1..K-1 run.
 *
 * Messages (MPI_COMM_WORLD):
 *   worker -> 0, TAG_ROW:  the row of the last run (a string; empty on the first request)
 *   0 -> worker, TAG_WORK: the index of the next run, or -1: stop
 * SIGINT/SIGTERM (mpirun forwards them to the ranks): the master hands out no
 * new run and drops the rows of runs the signal stopped (not done: --resume
 * redoes them); exit 8 on every rank. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sweep.h"

enum { TAG_ROW = 1, TAG_WORK = 2 };

int sw_mpi_size(void) {
  /* only under a launcher: a plain `winkrock sweep` runs on threads */
  const char *s = getenv("OMPI_COMM_WORLD_SIZE");
  if (!s) s = getenv("PMI_SIZE");
  if (!s || atoi(s) <= 1) return 1;
  int inited = 0, size = 1, provided;
  MPI_Initialized(&inited);
  if (!inited) MPI_Init_thread(NULL, NULL, MPI_THREAD_SINGLE, &provided);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

static int master(sw_spec *sp, const char *out, int resume, const char *spec, int nranks) {
  char table[1200];
  FILE *tf;
  int *todo, m, skipped;
  int rc = sw_open_table(sp, out, spec, resume, table, sizeof table, &tf, &todo, &m, &skipped);
  if (rc == EXIT_OK)
    printf("sweep: %s: %d runs (%d already in %s) on %d MPI workers\n", spec, sp->nruns, skipped, table, nranks - 1);
  fflush(stdout);
  /* on a failure above the workers are still stopped, one by one as they ask */
  int next = 0, active = nranks - 1;
  sw_tally tally = {0};
  double t0 = MPI_Wtime(), busy = 0; /* the master's own work per message (docs/sweep.md, Scale) */
  char *row = NULL;
  while (active > 0) {
    MPI_Status ms;
    MPI_Probe(MPI_ANY_SOURCE, TAG_ROW, MPI_COMM_WORLD, &ms);
    int len = 0;
    MPI_Get_count(&ms, MPI_CHAR, &len);
    if (len < 0) len = 0;
    double tb = MPI_Wtime();
    char *grown = realloc(row, (size_t)len + 1); /* the whole message, whatever its length */
    if (grown) row = grown;
    MPI_Recv(grown ? row : NULL, grown ? len : 0, MPI_CHAR, ms.MPI_SOURCE, TAG_ROW, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (!grown) len = 0, rc = rc ? rc : EXIT_SOLVER;
    if (row) row[len] = 0;
    /* a worker whose run a signal stopped is retired: it would stop every
     * run it is given at once */
    int retire = len > 0 && strstr(row, ",WR_INTERRUPTED,") != NULL;
    if (len > 0 && tf) sw_take_row(&tally, tf, row);
    int work = rc == EXIT_OK && !tally.write_failed && !retire && next < m && !wr_interrupt_requested() ? todo[next++] : -1;
    MPI_Send(&work, 1, MPI_INT, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
    busy += MPI_Wtime() - tb;
    if (work < 0) --active;
  }
  double span = MPI_Wtime() - t0;
  free(row);
  if (rc == EXIT_OK) {
    printf("sweep: master: %.3f s for %d runs, %.1f us of its own work per message (receive, write, send)\n", span,
           tally.done, tally.done + nranks - 1 > 0 ? 1e6 * busy / (tally.done + nranks - 1) : 0.0);
    rc = sw_finish(&tally, tf, table, m, wr_interrupt_requested() || next < m);
  } else if (tf) {
    fclose(tf);
  }
  free(todo);
  return rc;
}

static void worker(const sw_spec *sp) {
  char row[SW_ROW];
  row[0] = 0;
  for (;;) {
    MPI_Send(row, (int)strlen(row), MPI_CHAR, 0, TAG_ROW, MPI_COMM_WORLD);
    int work = -1;
    MPI_Recv(&work, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (work < 0 || work >= sp->nruns) return;
    sw_run_row(sp, &sp->runs[work], row, sizeof row);
  }
}

/* FNV-1a 64 of the run list in order: every rank must have built the same */
static unsigned long long runs_hash(const sw_spec *sp) {
  unsigned long long h = 1469598103934665603ULL;
  for (int q = 0; q < sp->nruns; ++q)
    for (const char *p = sp->runs[q].id; *p; ++p) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
  return h;
}

int sw_mpi_sweep(sw_spec *sp, const char *out, int resume, const char *spec) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int rc = EXIT_OK;
  /* the ranks hand out runs by index: their lists must agree (the same
   * records found and readable, the same order) */
  unsigned long long h = runs_hash(sp), lo = h, hi = h;
  MPI_Allreduce(&h, &lo, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&h, &hi, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  if (lo != hi) {
    if (rank == 0)
      fprintf(stderr, "winkrock: error: %s: the MPI ranks built different lists of runs (a record found or readable "
                      "on some machines only?); nothing was run [field: records]\n", spec);
    MPI_Finalize();
    return EXIT_INPUT;
  }
  if (rank == 0) rc = master(sp, out, resume, spec, size);
  else worker(sp);
  /* every rank exits with the master's status */
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (rank != 0 && rc == EXIT_OK && wr_interrupt_requested()) rc = EXIT_INTERRUPTED;
  MPI_Finalize();
  return rc;
}
