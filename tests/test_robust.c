/* Stiff-but-finite cases that the full DAE failed on (issue 13, item 4) must
 * run with the default (condensed) formulation, and run right: each reaches
 * its duration, and its energy balance (the conservation law: stored +
 * dissipated = the energy at release) closes within the case's tolerance, or,
 * at a loose rtol, its first quarter period agrees with the same model at
 * rtol 1e-6 (the model's own converged answer).
 *   - friction coefficient 100 (a cap that never binds while loaded);
 *   - a tangential stiffness of 40 k_n;
 *   - an undamped pad at rtol 1e-8 (rings for the whole run);
 *   - a 20% damped cell pad at rtol 1e-3.
 * On System 1 free from 3% (N = 64) the first three ran here in both
 * formulations (the failures the issue saw were not reproduced on this
 * case; they stay here so that they cannot come back); the last fails in the
 * full DAE (IDA_CONV_FAIL at t = 0.972 s, h = 3e-11; `--formulation full`)
 * and runs condensed. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"

typedef struct outcome {
  int ok;
  double t_end, balance, t4;
} outcome;

static outcome run(wr_model_def d) {
  outcome o = {0, NAN, NAN, NAN};
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) {
    printf("     create: %s\n", err.message);
    return o;
  }
  wr_result r;
  wr_status st = wr_model_run(m, &r, &err);
  if (st != WR_OK) printf("     run: %s\n", err.message);
  o.ok = st == WR_OK;
  o.t_end = r.t_end;
  o.balance = r.stats.max_balance_error;
  /* first quarter period: the first zero crossing of theta (linear between rows) */
  int ct = wr_table_col(&r.series, "theta");
  for (size_t i = 1; i < r.series.nrows && isnan(o.t4); ++i) {
    double a = wr_table_at(&r.series, i - 1, ct), b = wr_table_at(&r.series, i, ct);
    if (a * b < 0) {
      double ta = wr_table_at(&r.series, i - 1, 0), tb = wr_table_at(&r.series, i, 0);
      o.t4 = ta + (tb - ta) * a / (a - b);
    }
  }
  printf("     %ld steps, reached %.3f s, balance %.3g\n", r.stats.steps, o.t_end, o.balance);
  wr_result_free(&r);
  wr_model_destroy(m);
  return o;
}

static void check_runs(const char *what, wr_model_def d, double balance_tol) {
  char msg[160];
  outcome o = run(d);
  snprintf(msg, sizeof msg, "%s: runs to %.1f s", what, d.solver.duration);
  CHECK_TRUE(o.ok && fabs(o.t_end - d.solver.duration) < 1e-9, msg);
  snprintf(msg, sizeof msg, "%s: energy balance", what);
  CHECK_NEAR(o.balance, 0.0, balance_tol, msg);
}

int main(void) {
  {
    wr_model_def d = system1_def(0.03, 64);
    d.solver.duration = 2.0;
    d.pad.damping_ratio = 0.05;
    d.pad.friction = 100;
    check_runs("friction 100", d, d.solver.balance_tolerance);
  }
  {
    wr_model_def d = system1_def(0.03, 64);
    d.solver.duration = 2.0;
    d.pad.damping_ratio = 0.05;
    d.pad.tangential_ratio = 40;
    check_runs("tangential stiffness 40 k_n", d, d.solver.balance_tolerance);
  }
  {
    /* conservative: no tangential springs, no pad damping (the body's
     * Rayleigh ALPHA is off in system1_def); the balance within the run's
     * own tolerance (test_energy holds 1e-4 at rtol 1e-10 over 5 s; here
     * 1.4e-4 at rtol 1e-8 over 1 s) */
    wr_model_def d = system1_def(0.03, 64);
    d.solver.duration = 1.0;
    d.solver.rtol = 1e-8;
    d.pad.damping_ratio = 0.0;
    d.pad.tangential_ratio = 0.0;
    check_runs("undamped pad, rtol 1e-8", d, d.solver.balance_tolerance);
  }
  {
    wr_model_def d = system1_def(0.03, 64);
    d.solver.duration = 2.0;
    d.pad.damping_ratio = 0.2;
    wr_model_def ref = d;
    d.solver.rtol = 1e-3;
    outcome o = run(d), r = run(ref);
    CHECK_TRUE(o.ok && fabs(o.t_end - 2.0) < 1e-9, "20% damped cell pad, rtol 1e-3: runs to 2 s");
    /* rtol 1e-3 asks for 1e-3 accuracy: T/4 to a tenth of a percent of the
     * converged run (measured 0.036%) */
    CHECK_REL(o.t4, r.t4, 1e-3, "20% damped cell pad, rtol 1e-3: T/4 = the rtol 1e-6 run's");
    CHECK_NEAR(r.balance, 0.0, ref.solver.balance_tolerance, "20% damped cell pad, rtol 1e-6: energy balance");
  }
  {
    /* released from the upright (drift 0): it stays at rest, and its balance
     * is not a ratio over the ~1e-42 kip in it releases (it read 4.5e27 and
     * exit 6) but over the weight times one position tolerance */
    wr_model_def d = system1_def(0.0, 16);
    d.solver.duration = 1.0;
    wr_model *m;
    wr_error err;
    wr_result r;
    int ok = wr_model_create(&d, &m, &err) == WR_OK && wr_model_run(m, &r, &err) == WR_OK;
    CHECK_TRUE(ok, "drift 0: runs to 1 s");
    if (ok) {
      double thmax = 0;
      int ct = wr_table_col(&r.series, "theta");
      for (size_t i = 0; i < r.series.nrows; ++i) thmax = fmax(thmax, fabs(wr_table_at(&r.series, i, ct)));
      CHECK_NEAR(thmax, 0.0, 1e-9, "drift 0: theta stays at 0 (to atol) [rad]");
      CHECK_NEAR(r.stats.max_balance_error, 0.0, d.solver.balance_tolerance, "drift 0: energy balance");
      wr_result_free(&r);
      wr_model_destroy(m);
    }
  }
  CHECK_DONE();
}
