/* A sensor offset: the rotation reads a constant off.  Evidence: the
 * residual's mean over the quiet last third.  Profiled (linear least
 * squares inside each run, fit.h): no search start needed. */
#include <stdio.h>

#include "effect.h"

int wr_effect_sensor_evidence(const wr_residual_features *f, char *buf, size_t n) {
  snprintf(buf, n, "residual mean over the last third %+.3g rad, trend %+.3g rad/s", f->mean_resid, f->trend_resid);
  return 0;
}

const wr_effect_entry wr_effect_sensor_offset = {
    .name = "sensor offset",
    .adds = "a constant added to the measured rotation",
    .np = 1,
    .ids = {WR_PAR_OFFSET},
    .evidence = wr_effect_sensor_evidence,
};
