/* The rigid models from the same case as the Winkler model. */
#include <math.h>

#include "winkrock/model.h"
#include "winkrock/rigid.h"

wr_rigid_def wr_model_rigid_def(const wr_model_def *d, wr_rigid_kind kind) {
  wr_rigid_def r = wr_default_rigid_def();
  wr_rigid_props p = wr_body_rigid_props(&d->body, d->units.g);
  r.kind = kind;
  r.mass = p.mass;
  r.I_o = p.I_o;
  r.R = p.R;
  r.alpha = p.alpha;
  r.g = d->units.g;
  r.beta = d->pad.inclination;
  r.cor = d->cor_rigid > 0 ? d->cor_rigid : -1.0;
  r.theta0 = d->initial.drift;
  r.duration = d->solver.duration;
  r.output_dt = 1.0 / d->solver.output_rate;
  r.c_mfrm = d->mfrm_c;
  r.r_mfrm = d->mfrm_r;
  r.energy_unit = d->units.energy;
  return r;
}
