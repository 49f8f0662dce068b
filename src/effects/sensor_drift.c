/* A sensor drift: the rotation reads off by a amount growing linearly in
 * time.  Evidence: the residual's trend.  Profiled (linear least squares
 * inside each run, fit.h). */
#include "effect.h"


const wr_effect_entry wr_effect_sensor_drift = {
    .name = "sensor drift",
    .adds = "a drift (rad/s) added to the measured rotation",
    .np = 1,
    .ids = {WR_PAR_DRIFT},
    .evidence = wr_effect_sensor_evidence,
};
