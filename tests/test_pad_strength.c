/* The pad's strength (pad.strength, pad.plastic; docs/pad-strength.md).
 * Independent answers:
 * 1. Elastic bed, static tilt after uplift (MODEL.md section 5): contact
 *    a = sqrt(2W/(k_w sin th)), so the corner's contact stress is
 *    k_w a sin th / depth = sqrt(2 W k_w sin th) / depth (the series' first
 *    row, the jack-held release state).
 * 2. Elastic-perfectly plastic bed (pressure per length min(k_w d, q_y),
 *    q_y = strength x depth), monotonic tilt: with x_y = q_y/(k_w sin th)
 *    the width of the elastic ramp, vertical equilibrium
 *    q_y (c - x_y) + q_y x_y / 2 = W gives c = W/q_y + x_y/2, and the moment
 *    about the base centre is cos th [b W - q_y ((c - x_y)^2/2 + c x_y/2 -
 *    x_y^2/3)] (the integral of q(x) (b - x) from the corner).  The model's
 *    set is uniform per cell, so it converges to this as N grows.
 * 3. Energy: with a strength low enough that the impacts yield the pad,
 *    stored + dissipated (D_pad_plastic among them) stays at its initial
 *    value; the set and the plastic dissipation never decrease (the set
 *    stays: a plastic pad does not recover).
 * 4. The full DAE and the condensed formulation give the same run (they share
 *    the element; this checks the bookkeeping of the set's unknown in both). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "dae.h"

static void tilt(int n, double theta, double strength, double *c, double *mom) {
  wr_model_def d = system1_def(0.0, n);
  d.pad.strength = strength;
  d.pad.plastic = strength > 0;
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_static_state s;
  if (wr_model_static_tilt(m, theta, 0.0, &s, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  *c = s.contact_length;
  *mom = fabs(s.moment);
  wr_model_destroy(m);
}

typedef struct run_out {
  double stress0, bal, dplast, set_end, t4, peak2;
  int monotone;
  long steps;
} run_out;

static run_out run(wr_model_def d) {
  wr_model *m;
  wr_error err;
  run_out o = {0};
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_result r;
  if (wr_model_run(m, &r, &err) != WR_OK) { printf("run: %s\n", err.message); exit(1); }
  const wr_table *t = &r.series;
  int cs = wr_table_col(t, "peak_stress"), cb = wr_table_col(t, "balance_error");
  int cd = wr_table_col(t, "D_pad_plastic"), cp = wr_table_col(t, "pad_set"), ct = wr_table_col(t, "theta");
  o.stress0 = wr_table_at(t, 0, cs);
  o.monotone = 1;
  double worst = 0, tmin = NAN;
  for (size_t i = 0; i < t->nrows; ++i) {
    worst = fmax(worst, fabs(wr_table_at(t, i, cb)));
    /* never decreasing, to the integrators' own tolerances: the quadrature's
     * absolute 1e-6 of the released energy (solver.c), the set's rtol */
    if (i > 0)
      o.monotone &= wr_table_at(t, i, cd) >= wr_table_at(t, i - 1, cd) - 1e-6 * r.stats.energy_ref &&
                    wr_table_at(t, i, cp) >= wr_table_at(t, i - 1, cp) * (1 - 1e-5) - 1e-15;
    /* the first zero crossing of theta (T/4) and the next peak */
    if (i > 0 && isnan(tmin) && wr_table_at(t, i, ct) * wr_table_at(t, i - 1, ct) < 0) tmin = wr_table_at(t, i, 0);
    if (!isnan(tmin)) o.peak2 = fmax(o.peak2, -wr_table_at(t, i, ct));
  }
  o.t4 = tmin;
  o.bal = worst / r.stats.energy_ref;
  o.dplast = wr_table_at(t, t->nrows - 1, cd);
  o.set_end = wr_table_at(t, t->nrows - 1, cp);
  o.steps = r.stats.steps;
  wr_result_free(&r);
  wr_model_destroy(m);
  return o;
}

int main(void) {
  const double th = 0.03, b = 7.0, depth = 14.0;
  wr_model_def d0 = system1_def(th, 64);
  double W = d0.body.mass * d0.units.g, kw = d0.pad.modulus * depth / d0.pad.thickness;
  double sn = sin(th);

  /* 2. the elastic-perfectly plastic bed's static tilt */
  const double fy = 6.0, qy = fy * depth;
  double xy = qy / (kw * sn), c_ex = W / qy + 0.5 * xy;
  double m_ex = cos(th) * (b * W - qy * (0.5 * (c_ex - xy) * (c_ex - xy) + 0.5 * c_ex * xy - xy * xy / 3));
  printf("plastic bed at theta %.3g: c = W/q_y + x_y/2 = %.6g in (elastic sqrt(2W/(k sin th)) = %.6g), M = %.6g\n",
         th, c_ex, sqrt(2 * W / (kw * sn)), m_ex);
  const int ns[3] = {64, 256, 1024};
  double ec[3], em[3], cs[3], ms[3];
  for (int j = 0; j < 3; ++j) {
    double c, mom;
    tilt(ns[j], th, fy, &c, &mom);
    cs[j] = c;
    ms[j] = mom;
    ec[j] = fabs(c - c_ex) / c_ex;
    em[j] = fabs(mom - m_ex) / m_ex;
    printf("     N = %4d: contact %.6g in (error %.3g), moment %.6g (error %.3g)\n", ns[j], c, ec[j], mom, em[j]);
  }
  CHECK_REL(cs[0], c_ex, 1e-2, "plastic bed: contact length W/q_y + x_y/2 within 1% at N = 64");
  CHECK_REL(cs[2], c_ex, 1e-4, "plastic bed: contact length within 0.01% at N = 1024");
  CHECK_TRUE(ec[2] < ec[1] && ec[1] < ec[0], "plastic bed: the contact length's error falls as N grows");
  CHECK_REL(ms[2], m_ex, 1e-6, "plastic bed: moment about the base centre at N = 1024");
  CHECK_TRUE(em[2] < em[0], "plastic bed: the moment's error falls as N grows");
  /* a strength far above the stress is the elastic bed */
  {
    double c, mom;
    tilt(256, th, 1e6, &c, &mom);
    CHECK_REL(c, sqrt(2 * W / (kw * sn)), 1e-9, "a strength far above the stress leaves the elastic contact length");
  }

  /* 1. in the pushover table too: the elastic corner stress at each drift */
  {
    wr_model_def dq = system1_def(0.0, 64);
    wr_model *m;
    wr_error err;
    if (wr_model_create(&dq, &m, &err) != WR_OK) return 1;
    const double drifts[2] = {0.01, 0.03};
    wr_table po;
    CHECK_TRUE(wr_model_pushover(m, drifts, 2, &po, &err) == WR_OK, "pushover runs");
    int cps = wr_table_col(&po, "peak_stress");
    for (int k = 0; k < 2; ++k) {
      char what[96];
      snprintf(what, sizeof what, "pushover at %g: peak_stress sqrt(2 W k_w sin th)/depth", drifts[k]);
      CHECK_REL(wr_table_at(&po, (size_t)k, cps), sqrt(2 * W * kw * sin(drifts[k])) / depth, 1e-3, what);
    }
    wr_table_free(&po);
    wr_model_destroy(m);
  }

  /* 1. and 3., 4.: short runs (two impacts) of the bundled case (damped pad,
   * Rayleigh ALPHA: an undamped pad's ringing is a balance error of its own) */
  wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
  d.solver.formulation = WR_FORMULATION_FULL;
  d.solver.duration = 0.7;
  d.solver.output_rate = 2000;
  run_out el = run(d);
  double s_ex = sqrt(2 * W * kw * sn) / depth;
  printf("     elastic pad: first-row peak stress %.6g ksi, closed form %.6g\n", el.stress0, s_ex);
  CHECK_REL(el.stress0, s_ex, 1e-3, "elastic pad: peak contact stress sqrt(2 W k_w sin th)/depth at release");
  CHECK_NEAR(el.dplast, 0.0, 0.0, "elastic pad: no plastic dissipation");

  wr_model_def dp = d;
  dp.pad.strength = 3.0; /* below the impacts' ~5.7 ksi: they yield the pad too */
  dp.pad.plastic = 1;
  run_out pf = run(dp);
  dp.solver.formulation = WR_FORMULATION_CONDENSED;
  run_out pc = run(dp);
  printf("     plastic pad (3 ksi): full: D_plastic %.5g, set %.4g in, balance %.3g, T/4 %.5f s, steps %ld\n",
         pf.dplast, pf.set_end, pf.bal, pf.t4, pf.steps);
  printf("                         condensed: D_plastic %.5g, set %.4g in, balance %.3g, T/4 %.5f s, steps %ld\n",
         pc.dplast, pc.set_end, pc.bal, pc.t4, pc.steps);
  CHECK_TRUE(pf.bal < 1e-4 && pc.bal < 1e-4, "plastic pad: energy balance (stored + dissipated) within 1e-4");
  CHECK_TRUE(pf.monotone && pc.monotone, "plastic pad: the set and its dissipation never decrease");
  CHECK_TRUE(pf.dplast > 0 && pf.set_end > 0, "plastic pad: it yields and keeps a set");
  CHECK_REL(pc.dplast, pf.dplast, 2e-2, "plastic pad: condensed and full dissipate alike by yielding");
  CHECK_NEAR(pc.t4, pf.t4, 1e-3, "plastic pad: condensed and full T/4 alike (to an output step)");
  CHECK_REL(pc.peak2, pf.peak2, 1e-3, "plastic pad: condensed and full second peak alike");
  CHECK_TRUE(pf.stress0 < el.stress0, "plastic pad: the release stress is capped below the elastic one");
  CHECK_DONE();
}
