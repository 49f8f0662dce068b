/* The diagnose catalogue (issue 10): the registry, the evidence-implied
 * start of an inclination, and the folds of the held-out test.
 *
 * Independent answers:
 *  - the start of the inclination entry inverts the LINEARISED inclined-base
 *    SRM (acosh form of Eq 3-9/3-10); it is checked against the quarter
 *    periods of the NONLINEAR SRM on the two corners (Eq 2-6 with
 *    alpha -+ beta, wr_srm_quarter_period_nonlinear: a quadrature of the
 *    energy integral).  System 1's alpha = 0.176 at half-cycle amplitudes of
 *    0.01-0.025 rad: the linearisation's error in the asymmetry is a few
 *    percent of beta at most (sin vs its argument over 0.2 rad; measured
 *    0.8-1.0%); 3% is allowed;
 *  - the friction entry's start is the model's friction demand d (the
 *    largest horizontal / vertical base impulse ratio over windows of 20 pad
 *    periods, wr_fit_metrics): by its definition the base does
 *    not slide with a friction coefficient above it and does below it.  The
 *    slide is the base centre's x range in the run's series, an output the
 *    demand is not computed from (the tangential springs' Coulomb cap acting
 *    on the motion): at 1.03 d within 10% of the range at mu = 0.6 (the
 *    elastic tangential deformation, 5e-3 in for System 1); at 0.9 d more
 *    than 3x it (measured 34x at 0.95 d on the bed's pad);
 *  - a fold is a shallow copy that keeps its mask (the masked J itself is
 *    exercised by the held-out test of every diagnose run, test_diagnose). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "effect.h"
#include "holdout.h"
#include "winkrock/rigid.h"

int main(void) {
  /* registry */
  int n = wr_effect_count();
  CHECK_TRUE(n >= 14, "catalogue has its 14 entries");
  for (int i = 0; i < n; ++i) {
    const wr_effect_entry *e = wr_effect_entry_get(i);
    char what[160];
    snprintf(what, sizeof what, "entry %d (%s): named, looked up by name, parameters known, evidence given", i,
             e ? e->name : "?");
    int ok = e && e->name && wr_effect_lookup(e->name) == i && e->np >= 1 && e->np <= WR_EFFECT_MAX_PARAMS &&
             e->evidence && e->adds;
    for (int k = 0; ok && k < e->np; ++k) ok = wr_param_describe(e->ids[k]) != NULL;
    /* several forms: a hook that sets them and a name for each */
    ok = ok && e->n_forms <= WR_EFFECT_MAX_FORMS && (e->n_forms <= 1 || e->form);
    for (int k = 0; ok && k < e->n_forms; ++k) ok = e->form_names[k] && e->form_names[k][0];
    CHECK_TRUE(ok, what);
  }
  /* the flexible column's forms on System 2 (geometry, no modes declared):
   * one mode under the modal law, three under the stiffness-proportional
   * law, each with the parameter setter's defaults (2%, EI factor 1) */
  {
    const wr_effect_entry *fe = wr_effect_entry_get(wr_effect_lookup("flexible column mode"));
    wr_model_def d0 = load_case_def("cases/system2_free_3pct.yaml");
    CHECK_TRUE(fe && fe->n_forms == 2 && d0.flex.modes == 0, "flexible column mode: two forms, System 2 declared rigid");
    for (int k = 0; fe && k < 2; ++k) {
      wr_model_def d = d0;
      fe->form(&d, k);
      CHECK_NEAR(d.flex.modes, k ? 3 : 1, 0, k ? "form 1: three modes" : "form 0: one mode");
      CHECK_NEAR(d.flex.damping_law, k ? WR_MODAL_DAMPING_STIFFNESS : WR_MODAL_DAMPING_RATIOS, 0, "form's damping law");
      CHECK_NEAR(d.flex.damping[0], 0.02, 0, "form's first-mode damping: the setter's 2%");
    }
  }
  CHECK_TRUE(wr_effect_lookup("no such effect") == -1, "unknown name: -1");
  /* the inclination start against the nonlinear SRM's quarter periods */
  const double alpha = 0.1760, p = 2.857;
  const double betas[] = {0.004, 0.01, 0.02}, amps[] = {0.01, 0.025};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b) {
      double qp = wr_srm_quarter_period_nonlinear(p, alpha, betas[b], amps[a]);
      double qn = wr_srm_quarter_period_nonlinear(p, alpha, betas[b], -amps[a]);
      double asym = (qn - qp) / (0.5 * (qn + qp));
      char what[160];
      snprintf(what, sizeof what, "beta from the T/4 asymmetry %.3f at amplitude %.3f (true %.3f)", asym, amps[a], betas[b]);
      CHECK_REL(wr_effect_beta_from_asymmetry(alpha, amps[a], asym), betas[b], 0.03, what);
    }
  CHECK_NEAR(wr_effect_beta_from_asymmetry(alpha, 0.02, 0), 0, 0, "no asymmetry: no inclination");
  /* with a strand: the start inverts the linearised SRM-CR's corner T/4
   * (Eq 4-11..4-15 with alpha -+ beta); checked against the NONLINEAR
   * SRM-CR (Appendix Eq A-2, wr_rigid_run: CVODE), released from rest at
   * +-0.02 rad on an inclined base, T/4 = the first zero crossing.  System 1
   * with 5.5 kip (Table 4-1 case).  Measured: 1.2% off; 10% allowed (the
   * linearisation over 0.2 rad, as for the free SRM above, plus the strand's
   * geometric nonlinearity). */
  {
    wr_model_def d = load_case_def("cases/system1_cr_5p5kip_3pct.yaml");
    const double bs[] = {0.004, 0.008}, th = 0.02;
    for (int b = 0; b < 2; ++b) {
      double q[2];
      for (int side = 0; side < 2; ++side) {
        wr_rigid_def r = wr_model_rigid_def(&d, WR_RIGID_SRM_CR);
        r.beta = bs[b], r.theta0 = side ? -th : th, r.duration = 1, r.output_dt = 1e-4;
        wr_table tab;
        wr_error e;
        q[side] = NAN;
        if (wr_rigid_run(&r, &tab, &e) == WR_OK || tab.nrows > 2)
          for (size_t i = 1; i < tab.nrows; ++i) {
            double a = wr_table_at(&tab, i - 1, 1), c = wr_table_at(&tab, i, 1);
            if (a * c <= 0 && a != 0) {
              double t0 = wr_table_at(&tab, i - 1, 0), t1 = wr_table_at(&tab, i, 0);
              q[side] = c == a ? t1 : t0 + (t1 - t0) * a / (a - c);
              break;
            }
          }
        wr_table_free(&tab);
      }
      wr_residual_features f;
      memset(&f, 0, sizeof f);
      f.amp_mean = th;
      f.data_asym_qp = (q[0] - q[1]) / (0.5 * (q[0] + q[1]));
      f.asym_qp = NAN;
      double st[4];
      int ns = wr_effect_beta_starts(&d, &f, st);
      char what[200];
      snprintf(what, sizeof what, "controlled rocking: beta from the SRM-CR T/4 asymmetry %.4f (true %.3f)",
               f.data_asym_qp, bs[b]);
      CHECK_REL(ns > 0 ? st[0] : NAN, bs[b], 0.10, what);
    }
  }
  /* the friction demand: no slide above it, a slide below it */
  {
    wr_model_def d = load_case_def("cases/system1_free_3pct.yaml");
    d.pad.n_springs = 16;
    d.solver.duration = 1.5; /* three impacts */
    wr_synth_opts so = wr_default_synth_opts();
    so.pre_time = 0.2;
    wr_table tab;
    wr_error e;
    wr_record rec;
    int ok = wr_synth_record(&d, &so, &tab, &e) == WR_OK;
    ok = ok && wr_record_from_table(&tab, "synthetic", &d, NULL, NULL, &rec, &e) == WR_OK;
    wr_fit_metrics m;
    ok = ok && wr_fit_evaluate(&d, NULL, &rec, 0, &m, NULL, &e) == WR_OK;
    CHECK_TRUE(ok && m.friction_demand > 0.05 && m.friction_demand < 0.5, "System 1: a friction demand between 0.05 and 0.5");
    double dm = m.friction_demand, range[3] = {NAN, NAN, NAN};
    const double mus[3] = {0.6, 1.03 * dm, 0.9 * dm};
    for (int k = 0; ok && k < 3; ++k) {
      wr_model_def dk = d;
      dk.pad.friction = mus[k];
      wr_model *mod = NULL;
      wr_result r;
      memset(&r, 0, sizeof r);
      if (wr_model_create(&dk, &mod, &e) == WR_OK && wr_model_run(mod, &r, &e) == WR_OK) {
        int c = wr_table_col(&r.series, "base_x");
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; c >= 0 && i < r.series.nrows; ++i)
          lo = fmin(lo, wr_table_at(&r.series, i, c)), hi = fmax(hi, wr_table_at(&r.series, i, c));
        range[k] = hi - lo;
      }
      wr_model_destroy(mod);
      wr_result_free(&r);
    }
    printf("     demand %.4f; base x range at mu 0.6, 1.03 d, 0.9 d: %.4g, %.4g, %.4g in\n", dm, range[0], range[1], range[2]);
    CHECK_REL(range[1], range[0], 0.10, "mu = 1.03 x the demand: no slide (base x range as at mu 0.6)");
    CHECK_TRUE(range[2] > 3 * range[0], "mu = 0.9 x the demand: the base slides (x range > 3 x that at mu 0.6)");
    if (ok) wr_record_free(&rec);
    wr_table_free(&tab);
  }
  /* the pad-side twins (pad_left.c): a left factor 2 with the modulus m
   * and its twin, the right factor 1/2 with the modulus 2 m, load every
   * spring with the same stiffness and dashpot, so the runs are the same
   * run up to rounding (the identity k_j = (2 m) (1/2) w_j = m w_j; the
   * dashpots follow k_j and the pad's frequency sqrt(sum k_j / M)).  Both
   * ways round, from the entries' own to_twin and twin_base, with factors
   * whose products are exact in binary (2 and 1/2, 1/4 and 4): with 0.4 and
   * 2.5 (0.4 x 2.5 = 1 + 2e-16) IDA takes another step sequence and the
   * runs differ by the solver's own error, 5e-6 rad over 1 s.  What this
   * checks is the entries' mapping against that algebraic identity (the
   * reference), not a physical answer: both runs are winkrock's. */
  {
    wr_model_def d = system1_def(0.03, 16);
    d.solver.duration = 1.0;
    wr_error e;
    int il = wr_effect_lookup("left pad stiffness"), ir = wr_effect_lookup("right pad stiffness");
    CHECK_TRUE(il >= 0 && ir >= 0, "the two pad-side entries are registered");
    for (int side = 0; il >= 0 && ir >= 0 && side < 2; ++side) {
      const wr_effect_entry *en = wr_effect_entry_get(side ? ir : il);
      CHECK_TRUE(en->twin && wr_effect_lookup(en->twin) == (side ? il : ir) && en->to_twin && en->twin_base,
                 side ? "right pad: its twin is the left pad" : "left pad: its twin is the right pad");
      if (!en->to_twin || !en->twin_base) continue;
      wr_model_def a = d, b = d;
      double v = side ? 0.25 : 2.0, tv = NAN;
      if (side) a.pad.right_factor = v; else a.pad.left_factor = v;
      en->to_twin(&d, &v, &tv);
      if (side) b.pad.left_factor = tv; else b.pad.right_factor = tv;
      en->twin_base(&d, &v, &b);
      double th[2][2048];
      size_t nr[2] = {0, 0};
      for (int k = 0; k < 2; ++k) {
        wr_model *mod = NULL;
        wr_result r;
        memset(&r, 0, sizeof r);
        if (wr_model_create(k ? &b : &a, &mod, &e) == WR_OK && wr_model_run(mod, &r, &e) == WR_OK) {
          int c = wr_table_col(&r.series, "theta");
          for (size_t i = 0; c >= 0 && i < r.series.nrows && i < 2048; ++i) th[k][nr[k]++] = wr_table_at(&r.series, i, c);
        }
        wr_model_destroy(mod);
        wr_result_free(&r);
      }
      double dmax = nr[0] == nr[1] && nr[0] > 100 ? 0 : INFINITY;
      for (size_t i = 0; i < nr[0] && i < nr[1]; ++i) dmax = fmax(dmax, fabs(th[0][i] - th[1][i]));
      printf("     %s factor %g -> twin %g with the modulus x %g: %zu rows, max |dtheta| %.3g rad\n",
             side ? "right" : "left", v, tv, b.pad.modulus / d.pad.modulus, nr[0], dmax);
      CHECK_TRUE(dmax < 1e-12, side ? "right factor 1/4 and its twin run alike (1e-12 rad)"
                                    : "left factor 2 and its twin run alike (1e-12 rad)");
    }
  }
  /* a fold scores its own samples only */
  {
    const size_t ns = 200;
    double *t = malloc(ns * sizeof *t), *th = malloc(ns * sizeof *th);
    unsigned char *m0 = malloc(ns), *m1 = malloc(ns);
    for (size_t i = 0; i < ns; ++i) {
      t[i] = 0.01 * (double)i, th[i] = 0.02 * cos(t[i]);
      m0[i] = i < ns / 2, m1[i] = !m0[i];
    }
    wr_record rec;
    memset(&rec, 0, sizeof rec);
    rec.n = ns, rec.t = t, rec.theta = th;
    wr_record f0 = wr_record_fold(&rec, m0), f1 = wr_record_fold(&rec, m1);
    CHECK_TRUE(f0.mask == m0 && f1.mask == m1 && f0.t == t && f0.n == ns, "a fold shares the samples and keeps its mask");
    free(t), free(th), free(m0), free(m1);
  }
  /* the held-out rule (src/holdout.h) on the main bed's friction record, at
   * rest from 1.9 s of its 6 s, with the halves of its motion (split at
   * 0.95 s; diagnose's log at d31399a, J_noise 0.000933, gain 0.3).  By hand:
   * without friction 0.09021^2 + 0.04748^2 = 0.010392, with it 0.01686^2 +
   * 0.007829^2 = 0.0003455; the excesses over the floor 2 x 0.000933^2 =
   * 1.741e-6 are 0.010390 and 0.0003438, a ratio 0.0331 < 0.3: kept.  A fit
   * that removes only 60% of the excess fails. */
  {
    wr_holdout with = {{0.01686, 0.007829}}, without = {{0.09021, 0.04748}};
    double a, b;
    int pass = wr_holdout_compare(&with, &without, 0.000933, 0.3, &a, &b);
    CHECK_TRUE(pass, "held out: the friction record's true effect passes");
    CHECK_REL(a, 0.01686 * 0.01686 + 0.007829 * 0.007829, 1e-12, "held out: J^2 with the effect, both directions");
    CHECK_REL(b, 0.09021 * 0.09021 + 0.04748 * 0.04748, 1e-12, "held out: J^2 without it");
    wr_holdout weak = {{0.09021 * sqrt(0.4), 0.04748 * sqrt(0.4)}};
    CHECK_TRUE(!wr_holdout_compare(&weak, &without, 0.000933, 0.3, NULL, NULL),
               "held out: 60% of the misfit removed fails (30% must be left at most)");
    /* both at the noise: neither excess above a tenth of the floor, no gain */
    wr_holdout n1 = {{0.0009, 0.0009}}, n2 = {{0.0005, 0.0005}};
    CHECK_TRUE(!wr_holdout_compare(&n2, &n1, 0.000933, 0.3, NULL, NULL), "held out: below the noise on both: not kept");
    wr_holdout failed = with;
    failed.score[0] = NAN;
    CHECK_TRUE(!wr_holdout_compare(&failed, &without, 0.000933, 0.3, NULL, NULL), "held out: a failed refit fails");
  }
  /* the folds' split (wr_holdout_split) on records worked by hand, 6 s at
   * 120 Hz (t_k = k / 120, 721 samples):
   * - theta = 0.03 exp(-t / 0.4), noise 1e-5: the level is 2% of the peak
   *   (6e-4 > 1e-4), crossed at 0.4 ln 50 = 1.5648 s; the last sample above
   *   it is k = 187 (1.5583 s), the split half of that, 0.77917 s;
   * - the same at noise 1e-3: the level 0.01, crossed at 0.4 ln 3 = 0.43944 s,
   *   last sample k = 52; half, 0.21667 s, leaves 26 samples in the first
   *   fold, so the split moves to between samples 47 and 48 (0.39583 s);
   * - theta = 0.03 cos(2 pi t) (rocking to the end): the midpoint, 3 s. */
  {
    enum { NS = 721 };
    double t[NS], th[NS], me;
    for (int k = 0; k < NS; ++k) t[k] = k / 120.0, th[k] = 0.03 * exp(-t[k] / 0.4);
    CHECK_REL(wr_holdout_split(t, th, NS, 1e-5, &me), 0.5 * 187 / 120.0, 1e-12, "folds: decaying record split at half the motion's end");
    CHECK_REL(me, 187 / 120.0, 1e-12, "folds: the motion ends at the last sample above 2% of the peak");
    CHECK_REL(wr_holdout_split(t, th, NS, 1e-3, &me), 47.5 / 120.0, 1e-12,
              "folds: a motion too short for a 48-sample first fold: the split moved to keep 48");
    CHECK_REL(me, 52 / 120.0, 1e-12, "folds: the motion's end at 10 x the noise when that is above 2% of the peak");
    for (int k = 0; k < NS; ++k) th[k] = 0.03 * cos(2 * M_PI * t[k]);
    CHECK_REL(wr_holdout_split(t, th, NS, 1e-5, NULL), 3.0, 1e-12, "folds: rocking to the end: the record's midpoint");
  }
  CHECK_DONE();
}
