/* Dissipation while falling (src/falling.c, the MFRM's Eq 3-24 on the
 * Winkler model).  Independent answers:
 *  - the analytic Jacobian against central difference quotients (falling,
 *    rising, and inside the gate near theta = 0 on either side);
 *  - energy: with the pad undamped and no friction, D_falling is the only
 *    loss and E + D_falling stays at E0; the balance closes with every
 *    damping on;
 *  - the rigid MFRM (src/rigid.c, an independent implementation: CVODE,
 *    event-driven, sharp sign test) with the same c and r' = 0, run from
 *    the same case: on a stiff pad the Winkler model's peaks approach it.
 *  - bad inputs name their field. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"
#include "winkrock/case.h"
#include "winkrock/rigid.h"
#include "winkrock/series.h"

static wr_result run(const wr_model_def *d) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(d, &m, &err) != WR_OK) { printf("create: %s\n", err.message); exit(1); }
  wr_result r;
  if (wr_model_run(m, &r, &err) != WR_OK) { printf("run: %s\n", err.message); exit(1); }
  printf("     run: E_pad %g, c %g: %ld steps, %.2f s, max balance %.3g\n", d->pad.modulus,
         d->body.falling_damping, r.stats.steps, r.stats.wall_seconds, r.stats.max_balance_error);
  wr_model_destroy(m);
  return r;
}

/* peaks of theta(t) (the series analysis both model families go through) */
static wr_series_summary peaks(const wr_table *t, const wr_model_def *d, int fitted) {
  size_t n = t->nrows;
  double *tt = malloc(n * sizeof *tt), *th = malloc(n * sizeof *th), *om = malloc(n * sizeof *om);
  wr_table_column(t, 0, tt);
  wr_table_column(t, wr_table_col(t, "theta"), th);
  wr_table_column(t, wr_table_col(t, "theta_dot"), om);
  double guard, window, I_o = wr_body_rigid_props(&d->body, d->units.g).I_o;
  wr_model_impact_windows(d, &guard, &window);
  wr_series_summary s;
  wr_error err;
  wr_status st = fitted ? wr_series_impacts_fitted(tt, th, om, n, I_o, 0.01 * d->initial.drift,
                                                   guard, window, &s, &err)
                        : wr_series_impacts(tt, th, om, n, I_o, 0.01 * d->initial.drift, &s, &err);
  if (st != WR_OK) { printf("series: %s\n", err.message); exit(1); }
  free(tt); free(th); free(om);
  return s;
}

/* peak amplitude errors of the Winkler model with falling damping c against
 * the rigid MFRM with the same c (r' = 0), for a pad of modulus E.  The
 * rigid COR is the Winkler model's own first impact loss (its c = 0 run):
 * COR = U(A1)/U(A0), U(x) = cos(alpha - |x|) - cos(alpha) (the SRM energy
 * relation of a peak to the next), so that the comparison isolates the
 * continuous dissipation. */
static void compare_mfrm(double E, double c, int npk, double *err_out) {
  wr_model_def d = system1_def(0.03, 16);
  d.pad.modulus = E;
  d.solver.duration = 1.3; /* three peaks after the release */
  d.solver.rtol = 1e-8;
  d.solver.atol_angle = 1e-11;
  wr_model_def dc = d;
  dc.body.falling_damping = c;
  wr_result r0 = run(&d), rc = run(&dc);
  wr_series_summary s0 = peaks(&r0.series, &d, 1), sc = peaks(&rc.series, &dc, 1);
  wr_rigid_props p = wr_body_rigid_props(&d.body, d.units.g);
  double U0 = cos(p.alpha - 0.03) - cos(p.alpha), U1 = cos(p.alpha - fabs(s0.theta_peaks[1])) - cos(p.alpha);
  wr_model_def dr = dc;
  dr.cor_rigid = U1 / U0;
  dr.mfrm_c = c;
  dr.mfrm_r = 0.0;
  wr_rigid_def rd = wr_model_rigid_def(&dr, WR_RIGID_MFRM);
  wr_table rt;
  wr_error err;
  if (wr_rigid_run(&rd, &rt, &err) != WR_OK) { printf("rigid: %s\n", err.message); exit(1); }
  wr_series_summary sr = peaks(&rt, &dr, 0);
  printf("     E_pad %g: rigid COR from the Winkler c = 0 run's first impact %.5f\n", E, dr.cor_rigid);
  for (int k = 1; k <= npk; ++k) {
    if ((size_t)k >= sc.n_peaks || (size_t)k >= sr.n_peaks) { err_out[k - 1] = NAN; continue; }
    err_out[k - 1] = sc.theta_peaks[k] / sr.theta_peaks[k] - 1;
    printf("       peak %d: Winkler %.6f (c = 0: %.6f), MFRM %.6f, relative difference %.2e\n", k,
           sc.theta_peaks[k], s0.theta_peaks[k], sr.theta_peaks[k], err_out[k - 1]);
  }
  wr_series_summary_free(&s0);
  wr_series_summary_free(&sc);
  wr_series_summary_free(&sr);
  wr_table_free(&rt);
  wr_result_free(&r0);
  wr_result_free(&rc);
}

static void expect_error(const char *body_extra, const char *field, const char *label) {
  char text[1024];
  snprintf(text, sizeof text,
           "units: kip-in-s\nname: t\nbody:\n"
           "  column: {width: 14, height: 66, depth: 14, weight: 1.18}\n%s"
           "pad: {modulus: 6000, thickness: 1, depth: 14, springs: 8}\n"
           "initial: {drift: 0.01}\n", body_extra);
  wr_case cs;
  wr_error err;
  wr_status st = wr_case_parse_string(text, &cs, &err);
  if (st == WR_OK) {
    wr_model *m = NULL;
    st = wr_model_create(&cs.model, &m, &err);
    wr_model_destroy(m);
  }
  char what[1024];
  snprintf(what, sizeof what, "%s -> '%s' (%s)", label, field, st < 0 ? err.message : "accepted");
  CHECK_TRUE(st < 0 && strcmp(err.field, field) == 0, what);
}

int main(void) {
  const double c = 20.0; /* kip*in*s: docs/rigid-models.md's MFRM example for System 1 */
  /* ---- the gate ---- */
  {
    wr_model_def d = system1_def(0.03, 16);
    d.body.falling_damping = c;
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    double W = d.body.mass * d.units.g, kw = 6000.0 * 14, B = 14;
    CHECK_REL(m->fall.theta_s, 2 * W / (kw * B * B), 1e-12, "default gate width = theta_u = 2W/(k_w B^2)");
    CHECK_NEAR(wr_falling_gate(m, 0.01, -0.3), 1.0, 1e-12, "gate 1 while falling (theta > 0)");
    CHECK_NEAR(wr_falling_gate(m, -0.01, 0.3), 1.0, 1e-12, "gate 1 while falling (theta < 0)");
    CHECK_NEAR(wr_falling_gate(m, 0.01, 0.3), 0.0, 1e-12, "gate 0 while rising");
    CHECK_NEAR(wr_falling_gate(m, 0.0, 0.3), 0.5, 1e-15, "gate 1/2 at theta = 0");
    /* ---- Jacobian ---- */
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
    wr_static_solution sol;
    wr_static_initial(m, 0.03, y, yp, &sol, &err);
    perturb_state(m, y, yp);
    const double ts = m->fall.theta_s;
    const double states[5][2] = {{0.01, -0.3}, {0.01, 0.3}, {0.3 * ts, -0.3}, {-0.3 * ts, -0.3},
                                 {-0.5 * ts, 0.2}};
    const char *names[5] = {"Jacobian, falling (theta 0.01, om < 0)", "Jacobian, rising (theta 0.01, om > 0)",
                            "Jacobian, inside the gate (theta = 0.3 theta_s, om < 0)",
                            "Jacobian, inside the gate (theta = -0.3 theta_s, om < 0)",
                            "Jacobian, inside the gate (theta = -0.5 theta_s, om > 0)"};
    for (int k = 0; k < 5; ++k) {
      y[Y_TH] = states[k][0];
      y[Y_OM] = states[k][1];
      double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
      CHECK_NEAR(e, 0.0, 1e-5, names[k]);
    }
    free(y); free(yp);
    wr_model_destroy(m);
  }

  /* ---- energy ---- */
  {
    wr_model_def d = system1_def(0.03, 32);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.body.falling_damping = c;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 1.0;
    wr_result r = run(&d);
    size_t last = r.series.nrows - 1;
    double Df = wr_table_at(&r.series, last, wr_table_col(&r.series, "D_falling"));
    double Dp = wr_table_at(&r.series, last, wr_table_col(&r.series, "D_pad"));
    printf("     D_falling %.4g, D_pad %.3g of E_ref %.4g kip*in\n", Df, Dp, r.stats.energy_ref);
    /* test_energy's level for the conservative model */
    CHECK_NEAR(r.stats.max_balance_error, 0.0, 1e-4, "E + D_falling = E0 (undamped pad, no friction; 1 s)");
    CHECK_TRUE(Df > 0.2 * r.stats.energy_ref, "falling damping dissipated > 20% of the released energy");
    wr_result_free(&r);

    d = system1_def(0.03, 32);
    d.pad.damping_ratio = 0.2;
    d.body.falling_damping = c;
    d.body.rayleigh_alpha = 0.5;
    d.solver.rtol = 1e-8;
    d.solver.atol_angle = 1e-11;
    d.solver.duration = 1.0;
    r = run(&d);
    CHECK_NEAR(r.stats.max_balance_error, 0.0, 1e-4, "balance closes with pad, friction, Rayleigh and falling damping");
    wr_result_free(&r);
  }

  /* ---- the rigid MFRM limit ---- */
  {
    /* On the grout pad and on a 100x stiffer one.  What the rigid MFRM lacks:
     * the Winkler impact loss changes impact by impact (the rigid model has
     * one COR), the quarter periods differ (the falling time c acts over),
     * and the gate is spread over theta_u (4e-9 rad on the stiff pad).  All
     * but the first shrink as the pad stiffens.  Measured (N = 16): grout
     * peaks 1, 2 off by +2.2e-4, -6.5e-3; stiff pad -1.5e-3, -2.2e-3,
     * +5.5e-4 (the c = 0 run's own impact-to-impact COR change, 0.3%, moves
     * a peak ~0.15%).  Tolerance 0.5% for the first three half cycles on the
     * stiff pad, about twice the largest measured. */
    double eg[3], es[3];
    compare_mfrm(6000, c, 2, eg);
    compare_mfrm(600000, c, 3, es);
    for (int k = 0; k < 3; ++k) {
      char what[96];
      snprintf(what, sizeof what, "stiff pad (100x grout): peak %d = rigid MFRM's", k + 1);
      CHECK_NEAR(es[k], 0.0, 5e-3, what);
    }
    CHECK_TRUE(fabs(es[1]) < fabs(eg[1]), "the second peak approaches the MFRM's as the pad stiffens");
  }

  /* ---- bad inputs ---- */
  expect_error("  falling_damping: -1\n", "body.falling_damping", "negative falling damping");
  expect_error("  falling_damping: 2\n  falling_gate: -1e-4\n", "body.falling_gate", "negative gate");
  expect_error("  falling_damping: nan\n", "body.falling_damping", "NaN falling damping");
  CHECK_DONE();
}
