/* LED-style neutral axis: the zero crossing of a line fitted through the
 * vertical displacements of bottom-edge sensors (thesis Fig 3-37). */
#include <math.h>

#include "winkrock/series.h"

double wr_led_neutral_axis(const double *x, const double *dy, int n, double reach) {
  if (n < 2) return NAN;
  double sx = 0, sy = 0;
  for (int i = 0; i < n; ++i) {
    if (!isfinite(x[i]) || !isfinite(dy[i])) return NAN;
    sx += x[i];
    sy += dy[i];
  }
  double mx = sx / n, my = sy / n, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (dy[i] - my);
  }
  if (!(sxx > 0) || sxy == 0) return NAN;
  double slope = sxy / sxx, x0 = mx - my / slope;
  return fabs(x0 - mx) <= reach ? x0 : NAN;
}
