/* Where the per-spring tangential elements' loss goes when friction hardly
 * binds (issue 13: "with friction that never binds (mu 10) the tangential
 * element still dissipates: show that it is physical or remove it").
 *
 * The element (src/foundation.c): e' = H X' - psi/tau, f_t = -clamp(kt e +
 * ct g X', mu f_n), H = min(1, f_n/f_st) the tracking ramp below the
 * spring's static force, psi the slip (loaded: the excess of |e| over the
 * cap mu f_n / kt; lifted: psi = e, which relaxes in tau).  Without its
 * dashpot (ct = 0) the element's power -f_t X' - kt e e' is, inside the cap,
 * kt e (1 - H) X' (the ramp's term: of either sign), and on the cap or
 * lifted -f_t X' - d/dt(1/2 kt e^2).  Summed over the run:
 *   D_friction = sum over slips of [1/2 kt e^2 as the spring leaves the cap's
 *                inside - 1/2 kt e^2 as it comes back]   (the Coulomb release)
 *              + int (-f_t X') dt on the cap               (the cap's work)
 *              + int kt e (1 - H) X' dt inside it          (the ramp's share).
 * The first is the physics a large mu leaves: a contact whose normal force
 * goes to zero must slip before it separates, whatever mu, so the shear
 * energy it holds is lost at every unloading; the last depends on the ramp,
 * a regularisation, not on the physics.  The check: IDA's quadrature of the
 * power (D_friction) against these sums taken here event by event from the
 * states at the output times (first-order in the states' interval: the
 * error falls with it), a route that shares nothing with the quadrature.
 * Measured here (printed): the release is ~0.0015 kip in over the first
 * 0.6 s at mu 100 and 1e4 alike; the ramp returns 14% of D_friction at mu
 * 100 and 85% at 1e4 (it is not passive: while the contact point moves back
 * below f_st the force kt e acts in full and e follows in part), which is
 * why D_friction falls as mu grows (docs/condensed.md).
 *
 * System 1, 3% drift, N = 16, Hunt-Crossley pad at 5%, tangential dashpots
 * off, 0.6 s, rtol 1e-8, states at 50 and 200 kHz (the pad's vertical
 * period is 0.56 ms).  The full DAE at mu 1e4 fails (IDA_CONV_FAIL at t =
 * 0.221 s at rtol 1e-6 and 1e-8, with or without the tangential dashpot):
 * it is checked at mu 100. */
#include <math.h>
#include <stdio.h>

#include "dae.h"
#include "check.h"
#include "common.h"

typedef struct loss_acc {
  double prev_t;
  int have_prev;
  int in_prev[256];
  double e_prev[256], ramp_prev[256], cap_prev[256];
  double cap;    /* int -f_t X' dt while slipping on the cap (-f_t = sign(e) mu f_n; 0 lifted) */
  double slip;   /* Coulomb slip: 1/2 kt e^2 when a spring leaves the cap's inside (it slips,
                    then lifts and relaxes), less 1/2 kt e^2 when it comes back inside */
  double ramp;   /* int kt e (1 - H) X' dt while inside the cap (trapezoid) */
  int events;
} loss_acc;

static void observe(const wr_model *m, double t, const double *y, const double *yp, void *ctx) {
  (void)yp;
  loss_acc *a = ctx;
  const wr_foundation *f = &m->fnd;
  double dt = t - a->prev_t;
  for (int i = 0; i < f->n; ++i) {
    double fn = wr_foundation_fn(m, i, y), e = y[wr_foundation_e_index(f, i)];
    double fst = f->k[i] * f->d_static, h = fn > 0 ? fmin(1.0, fn / fst) : 0.0;
    double ry = wr_body_point(m, f->s[i], 0.0, y[Y_TH]).ry;
    double xd = y[Y_VX] - y[Y_OM] * ry;
    int in = fn > 0 && f->kt[i] * fabs(e) <= f->mu * fn; /* loaded, inside the cap: no slip */
    double ramp = in ? f->kt[i] * e * (1 - h) * xd : 0.0;
    double capw = !in && fn > 0 ? copysign(f->mu * fn, e) * xd : 0.0;
    /* a spring outside the cap's inside at the start holds shear energy
     * that it will release: counted at once (the static start can load
     * the tangential springs) */
    if (!a->have_prev && !in) a->slip += 0.5 * f->kt[i] * e * e;
    if (a->have_prev) {
      if (in && a->in_prev[i]) a->ramp += 0.5 * dt * (ramp + a->ramp_prev[i]);
      if (!in && !a->in_prev[i]) a->cap += 0.5 * dt * (capw + a->cap_prev[i]);
      if (a->in_prev[i] && !in) a->slip += 0.5 * f->kt[i] * a->e_prev[i] * a->e_prev[i], ++a->events;
      if (!a->in_prev[i] && in) a->slip -= 0.5 * f->kt[i] * e * e;
    }
    a->in_prev[i] = in, a->e_prev[i] = e, a->ramp_prev[i] = ramp, a->cap_prev[i] = capw;
  }
  a->prev_t = t;
  a->have_prev = 1;
}

/* one run of System 1 (mu, states at `rate` Hz): the run's D_friction and
 * the sums from the states; 0 when the run failed */
static int run_sums(wr_formulation form, double mu, double rate, double *dfr, loss_acc *a) {
  wr_model_def d = system1_def(0.03, 16);
  d.pad.law = WR_DASHPOT_HUNT_CROSSLEY; /* the cases' pad: 5% of its vertical mode */
  d.pad.damping_ratio = 0.05;
  d.pad.friction = mu;
  d.pad.tangential_damping_ratio = 0.0; /* no tangential dashpot: the slip alone dissipates */
  d.solver.formulation = form;
  d.solver.duration = 0.6; /* the release and the first impacts */
  d.solver.rtol = 1e-8;
  d.solver.output_rate = rate;
  wr_model *m = NULL;
  wr_error err;
  memset(a, 0, sizeof *a);
  if (wr_model_create(&d, &m, &err) != WR_OK) {
    printf("     %s\n", err.message);
    return 0;
  }
  if (m->fnd.n > 256) {
    printf("     the test's arrays hold 256 springs, the model has %d\n", m->fnd.n);
    wr_model_destroy(m);
    return 0;
  }
  m->observe = observe;
  m->observe_ctx = a;
  wr_result r;
  memset(&r, 0, sizeof r);
  wr_status st = wr_model_run(m, &r, &err);
  if (st != WR_OK) printf("     %s\n", err.message);
  else *dfr = wr_table_at(&r.series, r.series.nrows - 1, wr_table_col(&r.series, "D_friction"));
  /* a spring still outside the cap's inside at the end keeps what it holds */
  for (int i = 0; i < m->fnd.n; ++i)
    if (!a->in_prev[i]) a->slip -= 0.5 * m->fnd.kt[i] * a->e_prev[i] * a->e_prev[i];
  wr_result_free(&r);
  wr_model_destroy(m);
  return st == WR_OK;
}

static void check_formulation(wr_formulation form, const char *label, double mu) {
  const double rates[2] = {50000, 200000};
  double err[2] = {NAN, NAN}, dfr = NAN;
  loss_acc a;
  int ok = 1;
  for (int k = 0; k < 2 && ok; ++k) {
    ok = run_sums(form, mu, rates[k], &dfr, &a);
    double sum = a.slip + a.cap + a.ramp;
    err[k] = (sum - dfr) / dfr;
    if (ok)
      printf("     %s, mu %g, states at %.0f kHz: D_friction %.5g kip in; Coulomb release %.5g (%d slips) + "
             "on the cap %.3g + ramp %.3g = %.5g (%+.1f%%); the ramp's share %+.1f%%\n",
             label, mu, rates[k] / 1000, dfr, a.slip, a.events, a.cap, a.ramp, sum, 100 * err[k], 100 * a.ramp / dfr);
  }
  char what[240];
  snprintf(what, sizeof what, "%s, mu %g: the run completes", label, mu);
  CHECK_TRUE(ok, what);
  if (!ok) return;
  snprintf(what, sizeof what,
           "%s, mu %g: D_friction (IDA's quadrature) = the slips' released 1/2 kt e^2 + the cap's work + the "
           "ramp's int kt e (1-H) X' dt, summed from the states at 200 kHz, within 3%%",
           label, mu);
  CHECK_NEAR(err[1], 0.0, 0.03, what);
  snprintf(what, sizeof what, "%s, mu %g: the sums converge with the states' rate (error at 200 kHz < 0.6 x that at 50 kHz)",
           label, mu);
  CHECK_TRUE(fabs(err[1]) < 0.6 * fabs(err[0]), what);
  snprintf(what, sizeof what, "%s, mu %g: the Coulomb release at unloading is most of the loss (> 80%%)", label, mu);
  CHECK_TRUE(a.slip > 0.8 * dfr, what);
}

int main(void) {
  check_formulation(WR_FORMULATION_FULL, "full DAE", 100);
  check_formulation(WR_FORMULATION_CONDENSED, "condensed", 100);
  check_formulation(WR_FORMULATION_CONDENSED, "condensed", 1e4);
  CHECK_DONE();
}
