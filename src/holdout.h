/* The held-out comparison of two fits (internal; src/diagnose.c does the
 * refits).  Two folds, the halves of the record's motion in time (the
 * record's halves, or the halves of its motion when the body comes to rest
 * before the record's midpoint: wr_holdout_split below): each fit is
 * refitted on fold f (from its whole-record values) and scored on the other.
 * The rule that compares them is here, apart from the refits, so that a test
 * can check it on given numbers. */
#ifndef WR_HOLDOUT_H
#define WR_HOLDOUT_H

typedef struct wr_holdout {
  double score[2]; /* J on fold 1 - f after the refit on fold f */
} wr_holdout;

/* The time that splits the record (samples t, theta, n of them, sensor
 * noise `noise`, NaN if unknown) into the two folds: the first fold holds
 * the samples before it.  The record's midpoint, unless the body comes to
 * rest before it; then half the motion's end, where the motion ends at
 * theta's last sample above max(10 noise, 2% of its peak) (a half at rest
 * is fitted to the noise by any model that also comes to rest, and so holds
 * nothing out).  The first fold keeps at least WR_HOLDOUT_MIN_SAMPLES
 * samples (a record's first third needs as many to be fitted on) when the
 * record has twice that.  *motion_end (may be NULL) gets that end. */
#define WR_HOLDOUT_MIN_SAMPLES 48
double wr_holdout_split(const double *t, const double *theta, unsigned long n, double noise, double *motion_end);

/* The held-out test: the fit `with` (the effect) must remove at least
 * (1 - gain) of the held-out misfit above the noise of `without`: the summed
 * held-out J^2 of both directions, less the noise's 2 j_floor^2, each
 * excess at least a tenth of that floor.  Returns 1 when `with` passes.
 * *cv_with and *cv_without (may be NULL) get the summed held-out J^2.  A NaN
 * score (a refit that failed) fails. */
int wr_holdout_compare(const wr_holdout *with, const wr_holdout *without, double j_floor, double gain,
                       double *cv_with, double *cv_without);

#endif
