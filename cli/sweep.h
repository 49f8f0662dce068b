/* winkrock sweep: the spec, its runs and their rows (cli/sweep.c, the spec
 * and the table; cli/sweep_run.c, one run and its metrics; cli/sweep_mpi.c,
 * the runs on MPI ranks; docs/sweep.md). */
#ifndef WR_CLI_SWEEP_H
#define WR_CLI_SWEEP_H
#include <stddef.h>
#include <stdio.h>

#include "winkrock/case.h"
#include "winkrock/fit.h"

#define SW_MAX_VARY 8
#define SW_ROW 2048 /* the longest row of runs.csv, with its message */
#define SW_AFTER_RECORD 5.0 /* [s] of free motion after a record ends (without duration:) */
#define SW_VAR_DRIFT (-2) /* vary: initial.drift (the others are wr_param_id) */
#define SW_VAR_PULSE_FR (-3) /* vary: pulse.freq_ratio, omega_p / p (Eq 2-11), as `winkrock spectrum` */
#define SW_VAR_PULSE_AR (-4) /* vary: pulse.accel_ratio, a_p / (g tan alpha) */

/* the summary metrics of a run (docs/sweep.md); `metrics:` keeps a subset */
enum {
  SW_M_MAX_THETA, SW_M_MAX_THETA_ALPHA, SW_M_MAX_DRIFT, SW_M_OVERTURNED, SW_M_OVERTURNED_IMPACT,
  SW_M_T_OVERTURN, SW_M_RESIDUAL_THETA, SW_M_RESIDUAL_DRIFT, SW_M_BASE_SHEAR, SW_M_BASE_MOMENT,
  SW_M_CONTACT, SW_M_TENDON_FORCE, SW_M_TENDON_ELONG, SW_M_RPT_PEAK, SW_M_VERTICAL_FORCE, SW_M_COR,
  SW_M_IMPACTS, SW_M_STEPS, SW_M_BALANCE, SW_M_COUNT
};
/* the metric's column name, and its unit kind: '1', 'r' rad, 's', 'F' force,
 * 'L' length, 'M' moment */
const char *sw_metric_name(int k, char *unit_kind);

typedef struct sw_record {
  char path[512]; /* as wr_motion_def.path */
  const char *base; /* its file name */
  wr_motion_def m;  /* loaded at the spec (samples in L/s^2), unless it failed */
  double *buf;
  int ok;
  wr_error err;     /* why it failed: its runs are rows with this status */
  double pga;       /* [g], unscaled */
  double length;    /* [s] */
} sw_record;

typedef struct sw_run {
  char id[17];
  int model;        /* index into sw_model_names */
  int rec;          /* index into recs, -1: free rocking from the case's (or the varied) drift */
  double scale;
  double val[SW_MAX_VARY];
  double cost;      /* an estimate: longest first */
  int skip;         /* already in the table (--resume) */
} sw_run;

typedef struct sw_spec {
  wr_case c;
  int loaded;
  double duration;    /* NaN: the case's */
  double output_rate; /* NaN: the case's */
  int nvary;
  char vname[SW_MAX_VARY][64];
  int vparam[SW_MAX_VARY]; /* wr_param_id or SW_VAR_DRIFT */
  int nrec;
  sw_record *recs;
  int nruns;
  sw_run *runs;
  int nmodels;
  int metric_on[SW_M_COUNT];
  long samples;       /* Latin hypercube samples (0: a grid) */
  unsigned long long seed;
  int pulse;          /* a pulse grid: pulse.freq_ratio and pulse.accel_ratio varied */
  wr_motion_def pulse_def; /* its shape and cycles (the case's pulse, or one sine) */
  char case_path[2048];
  char series_dir[1100]; /* --keep-series: each run's series as DIR/series/ID.csv ("" : none) */
} sw_spec;

extern const char *const sw_model_names[];

/* the spec at `path` into sp (its runs, their ids, the records loaded): EXIT_OK,
 * or the exit status after naming the field */
int sw_spec_load(const char *path, sw_spec *sp);
void sw_spec_free(sw_spec *sp);
/* runs.csv's header line (with its newline) */
void sw_header(const sw_spec *sp, char *buf, size_t n);
/* one varied value into d: a parameter as `fit` sets it, initial.drift
 * directly; a pulse ratio belongs to the run, not to d (only checked > 0) */
wr_status sw_set_param(wr_model_def *d, int param, double v, wr_error *err);
/* every varied value of a point (vals[k] for vparam[k]) into d, in the spec's order */
wr_status sw_set_point(const sw_spec *sp, wr_model_def *d, const double *vals, wr_error *err);
/* WR_OK when a Winkler model of d can be created (what the case refuses) */
wr_status sw_try_model(wr_model_def d, wr_error *err);
/* one run: its row of runs.csv (with its newline); thread-safe */
void sw_run_row(const sw_spec *sp, const sw_run *r, char *row, size_t n);
/* --resume: mark the runs whose ids are in the table at `path`; returns how many */
int sw_mark_done(sw_spec *sp, const char *path);

/* The output folder opened (cli_out_begin, DIR/series for --keep-series)
 * and DIR/runs.csv (`table`, n chars) for writing: a fresh one with its
 * header, or (resume) the existing one checked against this spec, a cut last
 * line dropped, its runs marked; the runs still to do in *todo (malloc'd, *m
 * of them).  EXIT_OK or the exit status after saying why. */
int sw_open_table(sw_spec *sp, const char *out, const char *spec, int resume, char *table, size_t n, FILE **tf,
                  int **todo, int *m, int *skipped);

/* what became of the finished runs (threads and MPI alike) */
typedef struct sw_tally {
  int done, failed, interrupted, write_failed;
} sw_tally;
/* a finished run's row into the table, flushed (a crash loses the runs in
 * flight only): not written when a signal stopped its run (--resume redoes
 * it), nor after a write failed */
void sw_take_row(sw_tally *t, FILE *table, const char *row);
/* the table closed and the end said: EXIT_OK, EXIT_IO (a write failed) or
 * EXIT_INTERRUPTED (`unfinished`: runs not done) */
int sw_finish(sw_tally *t, FILE *table, const char *path, int m, int unfinished);

#ifdef WR_MPI
/* under mpirun (more than one rank): rank 0 hands out the runs and writes the
 * table; returns the exit status on every rank (cli/sweep_mpi.c) */
int sw_mpi_size(void);
int sw_mpi_sweep(sw_spec *sp, const char *out, int resume, const char *case_path);
#endif
#endif
