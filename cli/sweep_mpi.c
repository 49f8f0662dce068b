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
#include <errno.h>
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
  char table[1200], header[SW_ROW];
  snprintf(table, sizeof table, "%s/runs.csv", out);
  sw_header(sp, header, sizeof header);
  int rc = cli_out_begin(out, spec);
  if (rc == EXIT_OK && sp->series_dir[0] && cli_mkdirs(sp->series_dir) != 0) {
    fprintf(stderr, "winkrock: error: cannot create %s\n", sp->series_dir);
    rc = EXIT_IO;
  }
  FILE *tf = NULL;
  int *todo = NULL, m = 0, skipped = 0;
  if (rc == EXIT_OK) rc = sw_resume_table(sp, table, header, resume, &tf, &skipped);
  if (rc == EXIT_OK) {
    todo = malloc((size_t)(sp->nruns ? sp->nruns : 1) * sizeof *todo);
    if (!todo) rc = EXIT_SOLVER;
  }
  for (int q = 0; todo && q < sp->nruns; ++q)
    if (!sp->runs[q].skip) todo[m++] = q;
  if (rc == EXIT_OK)
    printf("sweep: %s: %d runs (%d already in %s) on %d MPI workers\n", spec, sp->nruns, skipped, table, nranks - 1);
  fflush(stdout);
  /* on a failure above the workers are still stopped, one by one as they ask */
  int next = 0, active = nranks - 1, done = 0, failed = 0, interrupted = 0, write_failed = 0;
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
    if (len > 0 && tf) {
      if (retire) {
        interrupted++;
      } else if (!write_failed) {
        if (fputs(row, tf) < 0 || fflush(tf) != 0) { /* a crash loses the runs in flight only */
          write_failed = errno ? errno : EIO;
        } else {
          done++;
          failed += strstr(row, ",WR_ERR_") != NULL;
        }
      }
    }
    int work = rc == EXIT_OK && !write_failed && !retire && next < m && !wr_interrupt_requested() ? todo[next++] : -1;
    MPI_Send(&work, 1, MPI_INT, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
    busy += MPI_Wtime() - tb;
    if (work < 0) --active;
  }
  double span = MPI_Wtime() - t0;
  free(row);
  if (tf && fclose(tf) != 0 && !write_failed) write_failed = errno ? errno : EIO;
  if (write_failed && rc == EXIT_OK) {
    fprintf(stderr, "winkrock: error: writing %s failed (%s): the sweep stopped after %d runs; --resume (after "
                    "freeing space) runs the rest\n", table, strerror(write_failed), done);
    rc = EXIT_IO;
  }
  if (rc == EXIT_OK) {
    printf("sweep: %d runs done (%d failed: their rows say why); wrote %s\n", done, failed, table);
    printf("sweep: master: %.3f s for %d runs, %.1f us of its own work per message (receive, write, send)\n", span,
           done, done + nranks - 1 > 0 ? 1e6 * busy / (done + nranks - 1) : 0.0);
    if (wr_interrupt_requested() || interrupted || next < m) {
      fprintf(stderr, "winkrock: sweep interrupted: %d of %d runs in %s (%d stopped in flight, not written); "
                      "--resume runs the rest\n", done, m, table, interrupted);
      rc = EXIT_INTERRUPTED;
    }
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
