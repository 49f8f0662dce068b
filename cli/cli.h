/* winkrock command-line tool: shared declarations. */
#ifndef WR_CLI_H
#define WR_CLI_H
#include <stdio.h>

#include "winkrock/winkrock.h"

/* exit statuses (documented in README.md) */
enum {
  EXIT_OK = 0,
  EXIT_USAGE = 1,
  EXIT_INPUT = 2,     /* case file or definition rejected */
  EXIT_SOLVER = 3,    /* IDA/CVODE failed; the partial series was written */
  EXIT_OVERTURN = 4,  /* the body overturned; the series up to then was written */
  EXIT_IO = 5,
  EXIT_BALANCE = 6,   /* the run finished but its energy balance error exceeds solver.balance_tolerance */
  EXIT_PLOT = 7,      /* --plot: the outputs were written, the figures were not (Python/matplotlib missing, bad input) */
  EXIT_INTERRUPTED = 8, /* SIGINT/SIGTERM: stopped at the next output time, the rows up to then written */
  EXIT_BUSY = 9         /* another run holds the output folder's lock; nothing was written */
};

int cli_exit_for(wr_status st);
void cli_error(const wr_error *err);
int cli_bench(int argc, char **argv);
/* --formulation full | condensed | condensed-lumped into WR_FORMULATION_*, WR_TANGENTIAL_* */
int cli_parse_formulation(const char *v, int *form, int *tang);
/* measured records (cli/measured.c) */
int cli_synth(int argc, char **argv);
int cli_analyze(int argc, char **argv);
int cli_fit(int argc, char **argv);
int cli_diagnose(int argc, char **argv);
/* overturning spectra under pulses (cli/spectrum.c) */
int cli_spectrum(int argc, char **argv);
/* n tasks task(ctx, k, pool), k = 0..n-1, on up to `jobs` threads (at most 256;
 * cli/pool.c); cli_pool_lock/unlock guard what the tasks share */
typedef struct cli_pool cli_pool;
void cli_parallel(int n, int jobs, void (*task)(void *ctx, int k, cli_pool *p), void *ctx);
void cli_pool_lock(cli_pool *p);
void cli_pool_unlock(cli_pool *p);
/* impacts and half cycles of a model's output series (cli/impacts.c):
 * wr_series_impacts_fitted with the case's windows when it has theta_dot;
 * half cycles below `floor` [rad] are ignored (bounce ripples) */
wr_status cli_impacts(const wr_table *t, const wr_model_def *d, double I_o, double floor, wr_series_summary *s,
                      wr_error *err);
/* the usual floor: 1% of the larger of theta0 (the release drift) and the
 * largest |theta| (under a ground motion from rest) */
double cli_theta_floor(const wr_table *t, double theta0);
/* an ensemble of runs on the machine's cores (cli/sweep.c, docs/sweep.md) */
int cli_sweep(int argc, char **argv);
/* --plot: run plots/wrplot with ARGS (NULL-terminated) after the outputs are
 * written; 0 when the figures were made, EXIT_PLOT otherwise (after printing) */
int cli_plot(const char *const *args, const char *outdir);
/* mkdir -p */
int cli_mkdirs(const char *path);
/* the run's output folder (cli/outdir.c): created, locked, the earlier
 * manifest removed; EXIT_OK or the exit status to return.  cli_out_end
 * removes the earlier run's stale files, writes manifest.json and unlocks;
 * it returns the status to exit with (EXIT_IO if the manifest failed on a
 * run that had succeeded). */
void cli_out_args(int argc, char **argv);
int cli_out_begin(const char *dir, const char *case_path);
int cli_out_end(int rc);
/* a file this run wrote into the folder without wr_atomic (appended tables):
 * listed in the manifest, so not removed as the earlier run's */
void cli_out_register(const char *path);
#endif
