/* Energy conservation (MODEL.md section 5): with the pad dashpots off, no
 * friction (no tangential springs) and no body damping, the Winkler model is
 * conservative: K + U_gravity + U_springs must stay at its initial value.
 * Independent answer: the conservation law; tolerance 1e-4 of the energy
 * available at release, over 5 s of free rocking of System 1 from 3% drift.
 * Also: with damping on, the balance (stored + dissipated) still closes, and
 * the dissipated energy is positive. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"

static double run(wr_model_def d, double *dissipated, double *max_abs_theta_end, int *impacts) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_result r;
  wr_status st = wr_model_run(m, &r, &err);
  if (st != WR_OK) { printf("run: %s\n", err.message); exit(1); }
  int cb = wr_table_col(&r.series, "balance_error"), ct = wr_table_col(&r.series, "theta");
  int cp = wr_table_col(&r.series, "D_pad"), cf = wr_table_col(&r.series, "D_friction");
  double worst = 0, thend = 0;
  *impacts = 0;
  for (size_t i = 0; i < r.series.nrows; ++i) {
    worst = fmax(worst, fabs(wr_table_at(&r.series, i, cb)));
    if (i > 0 && wr_table_at(&r.series, i, ct) * wr_table_at(&r.series, i - 1, ct) < 0) ++*impacts;
    if (r.series.nrows - i < 500) thend = fmax(thend, fabs(wr_table_at(&r.series, i, ct)));
  }
  size_t last = r.series.nrows - 1;
  *dissipated = wr_table_at(&r.series, last, cp) + wr_table_at(&r.series, last, cf);
  *max_abs_theta_end = thend;
  printf("     steps %ld, wall %.2f s, E_ref %.5g, max |balance| %.3g\n", r.stats.steps,
         r.stats.wall_seconds, r.stats.energy_ref, worst);
  /* the solver log: a row per output row at the same times, steps never
   * falling, and its last row IDA's own totals for the run (r.stats) */
  const wr_table *g = &r.solver_log;
  int ls = wr_table_col(g, "steps"), lr = wr_table_col(g, "residuals"), lj = wr_table_col(g, "jacobians");
  int mono = ls >= 0 && lr >= 0 && lj >= 0 && g->nrows == r.series.nrows;
  for (size_t i = 1; mono && i < g->nrows; ++i)
    mono = wr_table_at(g, i, ls) >= wr_table_at(g, i - 1, ls) &&
           wr_table_at(g, i, 0) == wr_table_at(&r.series, i, 0);
  CHECK_TRUE(mono && wr_table_at(g, g->nrows - 1, ls) == (double)r.stats.steps &&
                 wr_table_at(g, g->nrows - 1, lr) == (double)r.stats.res_evals &&
                 wr_table_at(g, g->nrows - 1, lj) == (double)r.stats.jac_evals,
             "solver log: one row per output time, steps non-decreasing, last row = the run's totals");
  double rel = worst / r.stats.energy_ref;
  wr_result_free(&r);
  wr_model_destroy(m);
  return rel;
}

int main(void) {
  double diss, thend;
  int nimp;
  /* the drift is BDF's numerical damping of the pad's 0.56 ms vertical
   * vibration, which the undamped pad keeps ringing after every impact; it
   * must fall as the tolerance tightens, and be below 1e-4 at rtol 1e-10 */
  const double rtols[3] = {1e-8, 1e-9, 1e-10};
  double rel[3];
  for (int k = 0; k < 3; ++k) {
    wr_model_def d = system1_def(0.03, 64);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.solver.rtol = rtols[k];
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 5.0;
    rel[k] = run(d, &diss, &thend, &nimp);
    printf("     rtol %.0e: max energy drift / E_ref = %.3g (%d zero crossings)\n", rtols[k], rel[k], nimp);
    /* the algebraic f_n meets k*pen to the Newton tolerance only */
    CHECK_NEAR(diss, 0.0, 1e-8 * 0.68, "nothing dissipated without dashpots and friction");
  }
  CHECK_NEAR(rel[2], 0.0, 1e-4, "conservative model at rtol 1e-10: energy drift / E_ref over 5 s");
  CHECK_TRUE(rel[2] < rel[1] && rel[1] < rel[0], "energy drift falls as rtol tightens");
  CHECK_TRUE(nimp >= 10, "it rocked through at least 10 zero crossings");

  /* with Hunt-Crossley damping and friction the books still balance */
  wr_model_def d = system1_def(0.03, 64);
  d.pad.law = WR_DASHPOT_HUNT_CROSSLEY;
  d.pad.damping_ratio = 0.2;
  d.solver.rtol = 1e-8;
  d.solver.atol_angle = 1e-11;
  double r2 = run(d, &diss, &thend, &nimp);
  CHECK_NEAR(r2, 0.0, 1e-4, "damped model: |stored + dissipated - E0| / E_ref");
  CHECK_TRUE(diss > 0.1, "damped model dissipated more than 0.1 kip*in of the 0.68 released");

  /* the fits' lean runs (solver.no_energy: no quadratures): the same motion
   * to the solver's tolerance. Reference: the converged solution, the full
   * run at rtol 1e-9 (a convergence check against the same model at a 1000x
   * tighter tolerance; the energy checks above hold that model to its
   * conservation law). The
   * quadratures take part in the step-size control, so the lean run's steps
   * differ; its RMS error in theta at rtol 1e-6 must stay below the full
   * run's at rtol 1e-5 (dropping them costs less than a tenfold looser
   * tolerance) */
  {
    wr_model_def dl = system1_def(0.03, 16);
    dl.pad.damping_ratio = 0.2;
    dl.solver.duration = 3.0;
    wr_model_def dt = dl;
    dt.solver.rtol = 1e-9;
    dt.solver.atol_angle = 1e-12;
    wr_model_def dn = dl;
    dn.solver.no_energy = 1;
    wr_model_def d5 = dl;
    d5.solver.rtol = 1e-5;
    wr_result rr[4];
    const wr_model_def *defs[4] = {&dt, &dl, &dn, &d5};
    for (int k = 0; k < 4; ++k) {
      wr_model *m;
      wr_error err;
      if (wr_model_create(defs[k], &m, &err) != WR_OK || wr_model_run(m, &rr[k], &err) != WR_OK) {
        printf("lean-run check: %s\n", err.message);
        return 1;
      }
      wr_model_destroy(m);
    }
    int ct = wr_table_col(&rr[0].series, "theta");
    double e_full = 0, e_lean = 0, e_5 = 0;
    size_t n = rr[0].series.nrows;
    int same = 1;
    for (int k = 1; k < 4; ++k) same &= rr[k].series.nrows == n;
    for (size_t i = 0; same && i < n; ++i) {
      double ref = wr_table_at(&rr[0].series, i, ct);
      e_full += pow(wr_table_at(&rr[1].series, i, ct) - ref, 2);
      e_lean += pow(wr_table_at(&rr[2].series, i, ct) - ref, 2);
      e_5 += pow(wr_table_at(&rr[3].series, i, ct) - ref, 2);
    }
    e_full = sqrt(e_full / (double)n), e_lean = sqrt(e_lean / (double)n), e_5 = sqrt(e_5 / (double)n);
    printf("     theta RMS error against rtol 1e-9: full run %.3g rad (%ld steps), lean run %.3g rad (%ld steps), "
           "full run at rtol 1e-5 %.3g rad (%ld steps)\n",
           e_full, rr[1].stats.steps, e_lean, rr[2].stats.steps, e_5, rr[3].stats.steps);
    CHECK_TRUE(same, "lean run: the same output rows");
    CHECK_TRUE(e_lean < e_5, "lean run at rtol 1e-6: theta error (RMS) below the full run's at rtol 1e-5");
    int cd = wr_table_col(&rr[2].series, "D_pad"), cb = wr_table_col(&rr[2].series, "balance_error");
    int all_nan = isnan(rr[2].stats.max_balance_error);
    for (size_t i = 0; i < rr[2].series.nrows; ++i)
      all_nan &= isnan(wr_table_at(&rr[2].series, i, cd)) && isnan(wr_table_at(&rr[2].series, i, cb));
    CHECK_TRUE(all_nan, "lean run: dissipation and balance NaN in every row (not a silent zero)");
    for (int k = 0; k < 4; ++k) wr_result_free(&rr[k]);
  }
  CHECK_DONE();
}
