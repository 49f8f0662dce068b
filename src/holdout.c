/* The held-out comparison (src/holdout.h). */
#include "holdout.h"

#include <math.h>

int wr_holdout_compare(const wr_holdout *with, const wr_holdout *without, double j_floor, double gain,
                       double *cv_with, double *cv_without) {
  double a = 0, b = 0;
  for (int f = 0; f < 2; ++f) a += with->score[f] * with->score[f], b += without->score[f] * without->score[f];
  if (cv_with) *cv_with = a;
  if (cv_without) *cv_without = b;
  if (!isfinite(a) || !isfinite(b)) return 0;
  double floor = 2 * j_floor * j_floor;
  /* each excess at least a tenth of the floor, as in dbic_disc: a current
   * model already below the floor (its noise estimates are good to 10-40%)
   * left a negative right-hand side, and any fit under 1 + 0.7 x the gap
   * passed, a worse one included */
  double ea = fmax(a - floor, 0.1 * floor), eb = fmax(b - floor, 0.1 * floor);
  return ea < gain * eb;
}

double wr_holdout_split(const double *t, const double *theta, unsigned long n, double noise, double *motion_end) {
  if (motion_end) *motion_end = NAN;
  if (n < 2) return NAN;
  double tmid = 0.5 * (t[0] + t[n - 1]), pk = 0;
  for (unsigned long i = 0; i < n; ++i)
    if (isfinite(theta[i])) pk = fmax(pk, fabs(theta[i]));
  double lev = 0.02 * pk;
  if (isfinite(noise)) lev = fmax(lev, 10 * noise);
  unsigned long last = 0;
  for (unsigned long i = 0; i < n; ++i)
    if (fabs(theta[i]) > lev) last = i;
  if (motion_end) *motion_end = t[last];
  if (t[last] < tmid && t[last] > t[0]) {
    tmid = 0.5 * (t[0] + t[last]);
    /* t[k] < split holds the first fold: at least the minimum there */
    if (n >= 2 * WR_HOLDOUT_MIN_SAMPLES && tmid <= t[WR_HOLDOUT_MIN_SAMPLES - 1])
      tmid = 0.5 * (t[WR_HOLDOUT_MIN_SAMPLES - 1] + t[WR_HOLDOUT_MIN_SAMPLES]);
  }
  return tmid;
}
