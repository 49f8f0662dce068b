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
  /* Strands in parallel: stiffnesses and prestresses add (SRM-CR, Eq 4-11). */
  double k = 0.0, f = 0.0;
  for (int j = 0; j < d->n_tendons; ++j) {
    const wr_tendon_def *t = &d->tendons[j];
    double lu = t->free_length > 0
                    ? t->free_length
                    : hypot(t->body_x - t->found_x, t->body_y - t->found_y);
    k += t->ea / lu;
    f += t->prestress;
  }
  r.k_pt = k;
  r.f_pt = f;
  r.b_pt = NAN; /* R sin(alpha): the strand on the centreline */
  r.h_pt = d->body.height > 0 ? d->body.height : NAN; /* the top (Fig 4-23) */
  r.energy_unit = d->units.energy;
  return r;
}

wr_rigid_kind wr_model_rigid_kind(const wr_model_def *d, int linear) {
  if (d->n_tendons > 0) return linear ? WR_RIGID_SRM_CR_LINEAR : WR_RIGID_SRM_CR;
  return linear ? WR_RIGID_SRM_LINEAR : WR_RIGID_SRM;
}
