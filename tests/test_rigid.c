/* Rigid rocking models against closed forms, conservation laws and the
 * thesis tables.  Every check names its independent answer. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "winkrock/model.h"
#include "winkrock/rigid.h"
#include "winkrock/series.h"

/* Thesis Table 3-1, Rocking System 1 (kip, in, s), unrounded. */
#define SYS1_M 0.0092207
#define SYS1_I 17.433
#define SYS1_R 39.967
#define SYS1_ALPHA atan(7.0 / 39.351)
/* Rocking System 3. */
#define SYS3_M 0.0030563
#define SYS3_I 4.6374
#define SYS3_R 33.734
#define SYS3_ALPHA atan(7.0 / 33.0)
#define G_IN 386.09

static wr_rigid_def sys1(wr_rigid_kind kind, double theta0, double cor) {
  wr_rigid_def d = wr_default_rigid_def();
  d.kind = kind;
  d.mass = SYS1_M;
  d.I_o = SYS1_I;
  d.R = SYS1_R;
  d.alpha = SYS1_ALPHA;
  d.theta0 = theta0;
  d.cor = cor;
  return d;
}

static wr_rigid_def sys3(wr_rigid_kind kind, double theta0, double cor) {
  wr_rigid_def d = sys1(kind, theta0, cor);
  d.mass = SYS3_M;
  d.I_o = SYS3_I;
  d.R = SYS3_R;
  d.alpha = SYS3_ALPHA;
  return d;
}

/* Run and analyse; returns the run status.  The caller frees both. */
static wr_status run_and_analyse(const wr_rigid_def *d, wr_table *tab, wr_series_summary *sum) {
  wr_error err;
  memset(sum, 0, sizeof *sum);
  wr_status st = wr_rigid_run(d, tab, &err);
  if (st < 0) {
    printf("     run failed: %s %s (field '%s', t = %g)\n", wr_status_name(st), err.message,
           err.field, err.time);
    return st;
  }
  size_t n = tab->nrows;
  double *t = malloc(n * sizeof *t), *th = malloc(n * sizeof *th), *w = malloc(n * sizeof *w);
  if (!t || !th || !w) {
    free(t), free(th), free(w);
    return WR_ERR_NOMEM;
  }
  wr_table_column(tab, wr_table_col(tab, "t"), t);
  wr_table_column(tab, wr_table_col(tab, "theta"), th);
  wr_table_column(tab, wr_table_col(tab, "theta_dot"), w);
  wr_error serr;
  wr_status s2 = wr_series_impacts(t, th, w, n, d->I_o, 0.0, sum, &serr);
  if (s2 != WR_OK) printf("     series failed: %s\n", serr.message);
  free(t), free(th), free(w);
  return s2 != WR_OK ? s2 : st;
}

/* Largest |col - ref| / scale over the table. */
static double max_dev(const wr_table *tab, const char *col, double ref, double scale) {
  int c = wr_table_col(tab, col);
  double m = 0.0;
  for (size_t r = 0; r < tab->nrows; ++r) {
    double e = fabs(wr_table_at(tab, r, c) - ref) / scale;
    if (!(e <= m)) m = e;
  }
  return m;
}

/* Largest |energy + e_impact + e_cont - E0| / E0 (energy balance). */
static double balance_error(const wr_table *tab) {
  int ce = wr_table_col(tab, "energy"), ci = wr_table_col(tab, "e_impact"),
      cc = wr_table_col(tab, "e_cont");
  double E0 = wr_table_at(tab, 0, ce), m = 0.0;
  for (size_t r = 0; r < tab->nrows; ++r) {
    double e = fabs(wr_table_at(tab, r, ce) + wr_table_at(tab, r, ci) +
                    wr_table_at(tab, r, cc) - E0) / E0;
    if (!(e <= m)) m = e;
  }
  return m;
}

/* (a) Eq 2-15 against Table 3-1 / 4-3. */
static void test_housner_cor(void) {
  /* Table 3-1 prints 0.898 for System 1; Eq 2-15 with the unrounded
   * properties gives 0.89904.  The table value is reproduced with the
   * rounded Table 4-3 mass 0.0093 (0.89820), so the thesis seems to have
   * used M = 0.0093.  Tolerance +-0.0015 covers both (3-digit table). */
  CHECK_NEAR(wr_srm_cor_housner(SYS1_M, SYS1_R, SYS1_I, SYS1_ALPHA), 0.898, 0.0015,
             "(a) Eq 2-15 System 1 vs Table 3-1 0.898");
  CHECK_NEAR(wr_srm_cor_housner(0.0093, 39.97, 17.43, 0.176), 0.898, 0.0005,
             "(a) Eq 2-15 with Table 4-3 rounded M=0.0093");
  CHECK_NEAR(wr_srm_cor_housner(SYS3_M, SYS3_R, SYS3_I, SYS3_ALPHA), 0.875, 0.0005,
             "(a) Eq 2-15 System 3 vs Table 3-1 0.875");
  /* Eq 2-7 block (I_o = 4/3 M R^2): r = (1 - 1.5 sin^2 alpha)^2. */
  double al = 0.2;
  CHECK_NEAR(wr_srm_cor_housner(2.0, 3.0, 4.0 / 3.0 * 2.0 * 9.0, al),
             pow(1.0 - 1.5 * sin(al) * sin(al), 2), 1e-14, "(a) Eq 2-15 rectangular block");
}

/* (b) quarter periods: run vs Eq 2-12 and vs the nonlinear quadrature. */
static void test_quarter_period(void) {
  const double th0 = 0.03, p = wr_srm_p(SYS1_M, SYS1_R, SYS1_I, G_IN);
  const double al = SYS1_ALPHA;
  wr_table tab;
  wr_series_summary s;

  wr_rigid_def d = sys1(WR_RIGID_SRM_LINEAR, th0, 1.0);
  d.duration = 2.0;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 3, "(b) SRM_LINEAR run");
  if (s.n_half >= 1) {
    /* Eq 2-12 */
    CHECK_REL(s.half[0].quarter_period, acosh(1.0 / (1.0 - th0 / al)) / p, 1e-6,
              "(b) linear T/4 run vs Eq 2-12");
    CHECK_REL(wr_srm_quarter_period_linear(p, al, 0.0, th0),
              acosh(1.0 / (1.0 - th0 / al)) / p, 1e-15, "(b) wr_srm_quarter_period_linear");
  }
  /* Eq 2-10 over the first quarter period (T/4 = 0.2207 s) */
  {
    int ct = wr_table_col(&tab, "t"), cth = wr_table_col(&tab, "theta");
    double worst = 0.0;
    for (size_t r = 0; r < tab.nrows; ++r) {
      double t = wr_table_at(&tab, r, ct);
      if (t > 0.22) break;
      double e = fabs(wr_table_at(&tab, r, cth) - (al - (al - th0) * cosh(p * t)));
      if (e > worst) worst = e;
    }
    CHECK_NEAR(worst, 0.0, 1e-10, "(b) theta(t) vs Eq 2-10, max over t<0.22 s");
  }
  wr_table_free(&tab);
  wr_series_summary_free(&s);

  d.kind = WR_RIGID_SRM;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 3, "(b) SRM run");
  if (s.n_half >= 3) {
    /* The quadrature of the energy integral of Eq 2-6, independent of CVODE */
    double qn = wr_srm_quarter_period_nonlinear(p, al, 0.0, th0);
    CHECK_REL(s.half[0].quarter_period, qn, 1e-6, "(b) nonlinear T/4 run vs quadrature");
    CHECK_REL(s.half[2].quarter_period, qn, 1e-6, "(b) 2nd same-side T/4 (cor=1)");
  }
  wr_table_free(&tab);
  wr_series_summary_free(&s);

  /* Small-alpha limit: sin(a) -> a, so the two agree to O(alpha^2). */
  double dif[2];
  for (int i = 0; i < 2; ++i) {
    double a = 0.01 * (i + 1);
    double ql = wr_srm_quarter_period_linear(1.0, a, 0.0, 0.5 * a);
    double qn = wr_srm_quarter_period_nonlinear(1.0, a, 0.0, 0.5 * a);
    dif[i] = fabs(qn - ql) / ql;
  }
  CHECK_NEAR(dif[0], 0.0, 0.01 * 0.01, "(b) |T4_nl - T4_lin|/T4 at alpha=0.01 <= alpha^2");
  CHECK_NEAR(log2(dif[1] / dif[0]), 2.0, 0.05, "(b) ... and it is O(alpha^2) (order)");
  /* Near the tipping angle the period grows like log(1/(a - theta0)):
   * the quadrature must stay accurate there (run vs quadrature). */
  d = sys1(WR_RIGID_SRM, 0.995 * al, 1.0);
  d.duration = 3.0;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 1, "(b) SRM run near tipping");
  if (s.n_half >= 1)
    CHECK_REL(s.half[0].quarter_period, wr_srm_quarter_period_nonlinear(p, al, 0.0, d.theta0),
              1e-6, "(b) T/4 at theta0 = 0.995 alpha, run vs quadrature");
  wr_table_free(&tab);
  wr_series_summary_free(&s);
}

/* (c) amplitude decay: Eq 3-7 is exact for the linearised SRM. */
static void test_amplitude_decay(void) {
  const double al = SYS1_ALPHA, x0 = 0.6, cor = 0.8;
  wr_table tab;
  wr_series_summary s;
  wr_rigid_def d = sys1(WR_RIGID_SRM_LINEAR, x0 * al, cor);
  d.duration = 6.0;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_peaks >= 8, "(c) SRM_LINEAR cor=0.8");
  double worst = 0.0;
  for (size_t k = 0; k < s.n_peaks && k < 12; ++k) {
    /* theta_n/alpha = 1 - sqrt(1 - COR^n (1 - (1 - theta0/alpha)^2)): energy
     * at a peak M g R (alpha|theta| - theta^2/2) shrinks by COR per impact. */
    double want = 1.0 - sqrt(1.0 - pow(cor, (double)k) * (1.0 - (1.0 - x0) * (1.0 - x0)));
    double e = fabs(fabs(s.theta_peaks[k]) / al - want);
    if (e > worst) worst = e;
    if (k == 5)
      CHECK_NEAR(wr_srm_amplitude_after((int)k, cor, x0), want, 1e-15,
                 "(c) wr_srm_amplitude_after(5)");
  }
  CHECK_NEAR(worst, 0.0, 1e-8, "(c) peaks/alpha vs Eq 3-7, first 12 peaks");
  for (size_t k = 0; k < s.n_impacts && k < 5; ++k)
    CHECK_REL(s.impacts[k].cor, cor, 1e-9, "(c) series COR of impact = def.cor");
  wr_table_free(&tab);
  wr_series_summary_free(&s);

  /* Nonlinear SRM with Housner's COR: the exact counterpart of Eq 3-7 is
   * cos(alpha - theta_n) - cos(alpha) = r^n (cos(alpha - theta0) - cos(alpha))
   * (energy Eq 3-11 shrinks by r per impact). */
  d = sys1(WR_RIGID_SRM, 0.03, -1.0);
  d.duration = 6.0;
  double r = wr_srm_cor_housner(SYS1_M, SYS1_R, SYS1_I, al);
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_peaks >= 8, "(c) SRM Housner COR");
  worst = 0.0;
  double u0 = cos(al - 0.03) - cos(al);
  for (size_t k = 0; k < s.n_peaks && k < 12; ++k) {
    double want = al - acos(cos(al) + pow(r, (double)k) * u0);
    double e = fabs(fabs(s.theta_peaks[k]) - want) / 0.03;
    if (e > worst) worst = e;
  }
  CHECK_NEAR(worst, 0.0, 1e-8, "(c) SRM peaks vs exact energy decay (rel. theta0)");
  if (s.n_impacts > 0)
    CHECK_REL(s.impacts[0].cor, r, 1e-9, "(c) impact COR = Eq 2-15");
  /* The run stops at a peak below stop_below (default 1e-6) */
  int cth = wr_table_col(&tab, "theta");
  CHECK_TRUE(fabs(wr_table_at(&tab, tab.nrows - 1, cth)) < d.stop_below ||
                 wr_table_at(&tab, tab.nrows - 1, 0) >= d.duration,
             "(c) run ends at a sub-threshold peak or at duration");
  wr_table_free(&tab);
  wr_series_summary_free(&s);
}

/* (d) energy: K + U conserved between impacts (cor = 1); with losses the
 * balance energy + e_impact is the release energy. */
static void test_energy(void) {
  wr_table tab;
  wr_series_summary s;
  wr_error err;
  for (int kind = 0; kind < 2; ++kind) {
    wr_rigid_def d = sys1(kind ? WR_RIGID_SRM_LINEAR : WR_RIGID_SRM, 0.03, 1.0);
    d.duration = 5.0;
    CHECK_TRUE(wr_rigid_run(&d, &tab, &err) == WR_OK, "(d) run cor=1");
    double E0 = wr_table_at(&tab, 0, wr_table_col(&tab, "energy"));
    /* U(theta0) = M g R (cos(alpha - theta0) - cos alpha) (Eq 3-11), or its
     * linearisation M g R (alpha theta0 - theta0^2/2) */
    double U0 = kind ? SYS1_M * G_IN * SYS1_R * (SYS1_ALPHA * 0.03 - 0.5 * 0.03 * 0.03)
                     : SYS1_M * G_IN * SYS1_R * (cos(SYS1_ALPHA - 0.03) - cos(SYS1_ALPHA));
    CHECK_REL(E0, U0, 1e-14, kind ? "(d) E0 = linearised U(theta0)" : "(d) E0 = Eq 3-11 U(theta0)");
    CHECK_NEAR(max_dev(&tab, "energy", E0, E0), 0.0, 1e-8,
               kind ? "(d) SRM_LINEAR |E-E0|/E0 over 5 s" : "(d) SRM |E-E0|/E0 over 5 s");
    wr_table_free(&tab);
  }
  wr_rigid_def d = sys1(WR_RIGID_SRM, 0.03, -1.0);
  d.duration = 5.0;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK, "(d) SRM Housner");
  CHECK_NEAR(balance_error(&tab), 0.0, 1e-8, "(d) balance energy + e_impact = E0");
  /* e_impact is the sum of the series dK (Eq 3-15) */
  double sum = 0.0;
  for (size_t k = 0; k < s.n_impacts; ++k) sum += s.impacts[k].dK;
  double ei = wr_table_at(&tab, tab.nrows - 1, wr_table_col(&tab, "e_impact"));
  CHECK_REL(sum, ei, 1e-9, "(d) sum of series dK = e_impact column");
  wr_table_free(&tab);
  wr_series_summary_free(&s);
}

/* (e) inclined base: quarter periods alternate between Eq 3-10 with
 * alpha - beta (theta > 0) and alpha + beta (theta < 0). */
static void test_inclined(void) {
  const double beta = 0.01, al = SYS3_ALPHA;
  const double p = wr_srm_p(SYS3_M, SYS3_R, SYS3_I, G_IN);
  wr_table tab;
  wr_series_summary s;
  wr_rigid_def d = sys3(WR_RIGID_SRM_LINEAR, 0.03, 1.0);
  d.beta = beta;
  d.duration = 3.0;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 4, "(e) SRM_LINEAR beta=0.01");
  double worst = 0.0;
  for (size_t k = 0; k < s.n_half; ++k) {
    double th = s.half[k].theta_peak, x = fabs(th);
    double a = th > 0 ? al - beta : al + beta;
    double want = acosh(1.0 / (1.0 - x / a)) / p; /* Eq 3-10 */
    double e = fabs(s.half[k].quarter_period - want) / want;
    if (e > worst) worst = e;
  }
  CHECK_NEAR(worst, 0.0, 1e-6, "(e) every T/4 vs Eq 3-10 on its side");
  if (s.n_half >= 4) {
    CHECK_TRUE(s.half[0].theta_peak > 0 && s.half[1].theta_peak < 0, "(e) sides alternate");
    CHECK_REL(s.half[2].quarter_period, s.half[0].quarter_period, 1e-7, "(e) T/4 side + repeats");
    CHECK_REL(s.half[3].quarter_period, s.half[1].quarter_period, 1e-7, "(e) T/4 side - repeats");
    CHECK_TRUE(fabs(s.half[1].quarter_period / s.half[0].quarter_period - 1.0) > 1e-3,
               "(e) the two sides differ");
    /* Same energy at every impact (cor = 1): alpha_S x - x^2/2 equal on both sides */
    double x1 = s.half[0].theta_peak, x2 = -s.half[1].theta_peak;
    CHECK_REL((al - beta) * x1 - 0.5 * x1 * x1, (al + beta) * x2 - 0.5 * x2 * x2, 1e-8,
              "(e) peak energies equal on both sides");
  }
  wr_table_free(&tab);
  wr_series_summary_free(&s);

  d.kind = WR_RIGID_SRM;
  CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 2, "(e) SRM beta=0.01");
  if (s.n_half >= 2) {
    CHECK_REL(s.half[0].quarter_period, wr_srm_quarter_period_nonlinear(p, al, beta, 0.03), 1e-6,
              "(e) nonlinear T/4 side + vs quadrature (alpha-beta)");
    CHECK_REL(s.half[1].quarter_period,
              wr_srm_quarter_period_nonlinear(p, al, beta, s.half[1].theta_peak), 1e-6,
              "(e) nonlinear T/4 side - vs quadrature (alpha+beta)");
  }
  CHECK_NEAR(max_dev(&tab, "energy", wr_table_at(&tab, 0, 3), wr_table_at(&tab, 0, 3)), 0.0, 1e-8,
             "(e) energy (Eq 3-12, continuous) conserved on inclined base");
  wr_table_free(&tab);
  wr_series_summary_free(&s);
}

/* (f) overturning */
static void test_overturn(void) {
  wr_table tab;
  wr_error err;
  wr_rigid_def d = sys1(WR_RIGID_SRM, 1.01 * SYS1_ALPHA, 1.0);
  wr_status st = wr_rigid_run(&d, &tab, &err);
  CHECK_TRUE(st == WR_OVERTURNED, "(f) theta0 > alpha -> WR_OVERTURNED");
  CHECK_TRUE(tab.nrows == 1 && err.time == 0.0, "(f) ... at t = 0 with the release row kept");
  wr_table_free(&tab);

  /* Released on the alpha + beta side close to its tipping angle, the block
   * has more energy than the alpha - beta side can hold
   * (cos(a+ - x) - cos a+ > 1 - cos a-): it overturns after the first impact. */
  const double beta = 0.02, al = SYS1_ALPHA;
  d = sys1(WR_RIGID_SRM, -0.99 * (al + beta), 1.0);
  d.beta = beta;
  d.duration = 10.0;
  CHECK_TRUE(cos(0.01 * (al + beta)) - cos(al + beta) > 1.0 - cos(al - beta),
             "(f) energy exceeds the alpha-beta barrier (premise)");
  st = wr_rigid_run(&d, &tab, &err);
  CHECK_TRUE(st == WR_OVERTURNED && strstr(err.message, "overturned at t =") != NULL,
             "(f) dynamic overturn -> WR_OVERTURNED, message names the time");
  double last = wr_table_at(&tab, tab.nrows - 1, wr_table_col(&tab, "theta"));
  CHECK_NEAR(last, al - beta, 1e-9, "(f) last row at the tipping angle alpha - beta");
  CHECK_NEAR(wr_table_at(&tab, tab.nrows - 1, 0), err.time, 0.0, "(f) err.time = last row time");
  CHECK_TRUE(err.time > 0.0 && err.time < 10.0, "(f) overturn time inside the run");
  wr_table_free(&tab);
}

/* First zero of the (corrected) Eq 3-26 by bisection. */
static double eq326(double t, double th0, double a, double p, double b) {
  double pp = sqrt(p * p + 0.25 * b * b); /* Eq 3-28 */
  return a + exp(-0.5 * b * t) * (th0 - a) * (cosh(pp * t) + b / (2.0 * pp) * sinh(pp * t));
}
static double eq326_printed(double t, double th0, double a, double p, double b) {
  return a + exp(-0.5 * b * t) * (th0 - a) * (cosh(p * t) + b / (2.0 * p) * sinh(p * t));
}
static double first_zero(double (*f)(double, double, double, double, double), double th0,
                         double a, double p, double b) {
  double lo = 0.0, hi = 0.01;
  while (f(hi, th0, a, p, b) > 0.0) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    double mid = 0.5 * (lo + hi);
    if (f(mid, th0, a, p, b) > 0.0) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}
/* Peak of Eq 3-27 (rising phase from theta = 0 with rate w0): maximise by
 * golden section on [0, T]. */
static double eq327(double t, double w0, double a, double p, double rb) {
  double pr = sqrt(p * p + 0.25 * rb * rb); /* Eq 3-29 */
  return a + exp(0.5 * rb * t) * (-a * cosh(pr * t) + (w0 / pr + rb * a / (2.0 * pr)) * sinh(pr * t));
}
static double eq327_peak(double w0, double a, double p, double rb, double T) {
  double lo = 0.0, hi = T, g = 0.5 * (sqrt(5.0) - 1.0);
  for (int i = 0; i < 200; ++i) {
    double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (eq327(m1, w0, a, p, rb) > eq327(m2, w0, a, p, rb)) hi = m2; else lo = m1;
  }
  return eq327(0.5 * (lo + hi), w0, a, p, rb);
}

/* (g) MFRM */
static void test_mfrm(void) {
  wr_table ts, tm;
  wr_series_summary ss, sm;
  /* c = 20 kip*in*s is the thesis's System 1 value (Sec 3.7.3) */
  wr_rigid_def d = sys1(WR_RIGID_SRM, 0.03, -1.0);
  d.duration = 4.0;
  wr_rigid_def m = d;
  m.kind = WR_RIGID_MFRM;
  m.c_mfrm = 20.0;
  m.r_mfrm = 0.0;
  CHECK_TRUE(run_and_analyse(&d, &ts, &ss) == WR_OK, "(g) SRM reference run");
  CHECK_TRUE(run_and_analyse(&m, &tm, &sm) == WR_OK, "(g) MFRM c=20 r'=0 run");
  int faster = ss.n_peaks >= 6 && sm.n_peaks >= 6;
  for (size_t k = 1; faster && k < 6; ++k)
    faster = fabs(sm.theta_peaks[k]) < fabs(ss.theta_peaks[k]);
  /* continuous dissipation only removes energy (r' = 0) */
  CHECK_TRUE(faster, "(g) MFRM (r'=0, c>0) peaks 1..5 below SRM peaks");
  CHECK_NEAR(balance_error(&tm), 0.0, 1e-8, "(g) MFRM balance energy+e_impact+e_cont=E0");
  wr_table_free(&tm);
  wr_series_summary_free(&sm);

  /* With recovery the balance error (integration error, accumulating over
   * 4 s) is 1.8e-8 at rtol 1e-10 and shrinks with rtol (2.3e-10 at 1e-12). */
  m.r_mfrm = 0.8; /* thesis: r = 80% */
  CHECK_TRUE(wr_rigid_run(&m, &tm, NULL) == WR_OK, "(g) MFRM c=20 r'=0.8 run");
  CHECK_NEAR(balance_error(&tm), 0.0, 5e-8, "(g) MFRM r'=0.8 balance, rtol 1e-10");
  wr_table_free(&tm);
  m.rtol = 1e-12;
  CHECK_TRUE(wr_rigid_run(&m, &tm, NULL) == WR_OK, "(g) MFRM r'=0.8 run, rtol 1e-12");
  CHECK_NEAR(balance_error(&tm), 0.0, 1e-9, "(g) MFRM r'=0.8 balance, rtol 1e-12");
  wr_table_free(&tm);
  m.rtol = d.rtol;

  /* c = 0: the same equations and the same solver path as SRM */
  m.c_mfrm = 0.0;
  CHECK_TRUE(wr_rigid_run(&m, &tm, NULL) == WR_OK, "(g) MFRM c=0 run");
  int same = tm.nrows == ts.nrows && tm.ncols == ts.ncols &&
             memcmp(tm.data, ts.data, ts.nrows * (size_t)ts.ncols * sizeof(double)) == 0;
  CHECK_TRUE(same, "(g) MFRM c=0 table bit-identical to SRM");
  wr_table_free(&tm);
  wr_table_free(&ts);
  wr_series_summary_free(&ss);

  /* Small-alpha limit vs the thesis closed forms, which solve the
   * linearised Eq 3-24/3-25: Eq 3-26 needs p' (Eq 3-28) in cosh/sinh; as
   * printed (with p) it misses the impact time.  O(alpha^2) agreement. */
  const double a = 0.01, th0 = 0.5 * a, pval = 3.0, bc = 1.2; /* bc = c/I_o (Eq 3-30) */
  wr_rigid_def q = wr_default_rigid_def();
  q.kind = WR_RIGID_MFRM;
  q.mass = 1.0;
  q.R = 1.0;
  q.I_o = 1.5;
  q.g = pval * pval * q.I_o / (q.mass * q.R);
  q.alpha = a;
  q.theta0 = th0;
  q.cor = 0.9;
  q.c_mfrm = bc * q.I_o;
  q.r_mfrm = 0.8;
  q.duration = 2.0;
  q.stop_below = 1e-3 * a;
  CHECK_TRUE(run_and_analyse(&q, &tm, &sm) == WR_OK && sm.n_impacts >= 1 && sm.n_peaks >= 2,
             "(g) MFRM small-alpha run");
  if (sm.n_impacts >= 1 && sm.n_peaks >= 2) {
    double t1 = first_zero(eq326, th0, a, pval, bc);
    double t1p = first_zero(eq326_printed, th0, a, pval, bc);
    CHECK_REL(sm.impacts[0].t, t1, 4.0 * a * a, "(g) 1st impact time vs Eq 3-26 with p'");
    CHECK_TRUE(fabs(t1p / t1 - 1.0) > 0.01, "(g) Eq 3-26 as printed (p) is off by > 1%");
    /* Eq 3-27 (mirror image for theta < 0): departure rate -> next peak */
    double w0 = fabs(sm.impacts[0].theta_dot_depart);
    double pk = eq327_peak(w0, a, pval, q.r_mfrm * bc, 2.0);
    CHECK_REL(fabs(sm.theta_peaks[1]), pk, 4.0 * a * a, "(g) 1st rebound peak vs Eq 3-27");
  }
  wr_table_free(&tm);
  wr_series_summary_free(&sm);
}

/* (h) input errors name the field; the table stays empty */
static void test_input_errors(void) {
  struct {
    const char *field;
    wr_rigid_def d;
  } cases[10];
  int nc = 0;
  wr_rigid_def base = sys1(WR_RIGID_SRM, 0.03, -1.0);
  cases[nc].field = "mass", cases[nc].d = base, cases[nc++].d.mass = NAN;
  cases[nc].field = "alpha", cases[nc].d = base, cases[nc++].d.alpha = 2.0;
  cases[nc].field = "beta", cases[nc].d = base, cases[nc++].d.beta = 0.2;
  cases[nc].field = "I_o", cases[nc].d = base, cases[nc++].d.I_o = 1.0; /* < M R^2 */
  cases[nc].field = "output_dt", cases[nc].d = base, cases[nc++].d.output_dt = 0.0;
  cases[nc].field = "cor", cases[nc].d = base, cases[nc++].d.cor = 1.5;
  cases[nc].field = "r_mfrm", cases[nc].d = base, cases[nc++].d.r_mfrm = -0.1;
  cases[nc].field = "theta0", cases[nc].d = base, cases[nc++].d.theta0 = INFINITY;
  cases[nc].field = "theta0", cases[nc].d = wr_default_rigid_def(), cases[nc].d.mass = 1,
  cases[nc].d.I_o = 2, cases[nc].d.R = 1, cases[nc++].d.alpha = 0.2; /* theta0 unset (NaN) */
  for (int i = 0; i < nc; ++i) {
    wr_table tab;
    wr_error err;
    wr_status st = wr_rigid_run(&cases[i].d, &tab, &err);
    char what[96];
    snprintf(what, sizeof what, "(h) bad %s -> WR_ERR_INPUT, field \"%s\"", cases[i].field,
             cases[i].field);
    CHECK_TRUE(st == WR_ERR_INPUT && err.status == WR_ERR_INPUT &&
                   strcmp(err.field, cases[i].field) == 0 && tab.nrows == 0,
               what);
    wr_table_free(&tab);
  }
  /* Housner's bracket (Eq 2-13) negative: squat block, I_o = M R^2 */
  wr_rigid_def sq = base;
  sq.alpha = 1.2;
  sq.I_o = SYS1_M * SYS1_R * SYS1_R;
  wr_table tab;
  wr_error err;
  CHECK_TRUE(wr_rigid_run(&sq, &tab, &err) == WR_ERR_INPUT && strcmp(err.field, "cor") == 0,
             "(h) Eq 2-13 ratio < 0 with Housner COR -> field \"cor\"");
  wr_table_free(&tab);
  CHECK_TRUE(isnan(wr_srm_quarter_period_linear(-1.0, 0.2, 0.0, 0.1)) &&
                 isinf(wr_srm_quarter_period_nonlinear(1.0, 0.2, 0.0, 0.25)) &&
                 isnan(wr_srm_amplitude_after(1, 1.2, 0.5)),
             "(h) closed forms: NaN on bad input, INFINITY past tipping");
}

/* ---------------------------------------------------------------- SRM-CR */

/* The controlled rocking example of Sec 4.2.2 (Fig 4-4, 4-5): R = 40 in,
 * alpha = 10.1 deg, M = 9.3 lb s^2/in, k = 35 k/in, F_PT = 5 k; I_o = 4/3 M R^2
 * (Eq 4-3's block, which the example implies); the strand on the
 * centreline, b = R sin(alpha). */
#define F44_R 40.0
#define F44_ALPHA (10.1 * 3.14159265358979323846 / 180.0)
#define F44_M 0.0093
#define F44_I (4.0 / 3.0 * F44_M * F44_R * F44_R)
#define F44_K 35.0
#define F44_F 5.0

static wr_rigid_def fig44(wr_rigid_kind kind, double theta0, double cor) {
  wr_rigid_def d = wr_default_rigid_def();
  d.kind = kind;
  d.mass = F44_M;
  d.I_o = F44_I;
  d.R = F44_R;
  d.alpha = F44_ALPHA;
  d.k_pt = F44_K;
  d.f_pt = F44_F;
  d.theta0 = theta0;
  d.cor = cor;
  return d;
}

/* Eq 4-13..4-15 written out here, independently of the library:
 * beta_c = (MgR alpha + F b)/I_o, p_c = sqrt((k b^2 - MgR)/I_o),
 * T/4 = acos(beta_c / (beta_c + theta0 p_c^2)) / p_c. */
static double eq415(double I, double M, double R, double al, double k, double F, double b,
                    double th0) {
  double MgR = M * G_IN * R, bc = (MgR * al + F * b) / I, pc = sqrt((k * b * b - MgR) / I);
  return acos(bc / (bc + th0 * pc * pc)) / pc;
}

/* (i) SRM_CR_LINEAR against Eq 4-12..4-15 on the Fig 4-4/4-5 example */
static void test_cr_linear(void) {
  const double al = F44_ALPHA, b = F44_R * sin(F44_ALPHA), MgR = F44_M * G_IN * F44_R;
  const double bc = (MgR * al + F44_F * b) / F44_I, pc = sqrt((F44_K * b * b - MgR) / F44_I);
  CHECK_REL(wr_srm_cr_p(F44_I, F44_M, G_IN, F44_R, F44_K, b), pc, 1e-15,
            "(i) wr_srm_cr_p vs Eq 4-14 (Fig 4-4 example)");
  CHECK_TRUE(isnan(wr_srm_cr_p(F44_I, F44_M, G_IN, F44_R, MgR / (b * b), b)) &&
                 isnan(wr_srm_cr_p(F44_I, F44_M, G_IN, F44_R, 1.0, b)),
             "(i) wr_srm_cr_p NaN for k b^2 <= M g R");
  const double ratios[3] = {0.25, 0.5, 0.75};
  for (int i = 0; i < 3; ++i) {
    double th0 = ratios[i] * al, want = eq415(F44_I, F44_M, F44_R, al, F44_K, F44_F, b, th0);
    char what[96];
    snprintf(what, sizeof what, "(i) wr_srm_cr_quarter_period vs Eq 4-15, th0/alpha=%.2f",
             ratios[i]);
    CHECK_REL(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, F44_K, F44_F, b, 1.0,
                                       th0),
              want, 1e-13, what);
    wr_rigid_def d = fig44(WR_RIGID_SRM_CR_LINEAR, th0, 1.0);
    d.duration = 1.0;
    wr_table tab;
    wr_series_summary s;
    CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 3, "(i) SRM_CR_LINEAR run");
    if (s.n_half >= 3) {
      snprintf(what, sizeof what, "(i) run T/4 vs Eq 4-15, th0/alpha=%.2f", ratios[i]);
      CHECK_REL(s.half[0].quarter_period, want, 1e-6, what);
      CHECK_REL(s.half[2].quarter_period, want, 1e-6, "(i) ... 3rd half cycle (cor=1) repeats");
    }
    if (i == 1) {
      /* Eq 4-12: theta = -beta_c/p_c^2 + (theta0 + beta_c/p_c^2) cos(p_c t), t <= T/4 */
      int ct = wr_table_col(&tab, "t"), cth = wr_table_col(&tab, "theta");
      double worst = 0.0;
      for (size_t r = 0; r < tab.nrows; ++r) {
        double t = wr_table_at(&tab, r, ct);
        if (t > want) break;
        double e = fabs(wr_table_at(&tab, r, cth) -
                        (-bc / (pc * pc) + (th0 + bc / (pc * pc)) * cos(pc * t)));
        if (e > worst) worst = e;
      }
      /* default rtol 1e-10; the same bound as (b)'s Eq 2-10 check */
      CHECK_NEAR(worst / th0, 0.0, 3e-9, "(i) theta(t) vs Eq 4-12 over T/4 (rel. theta0)");
    }
    wr_table_free(&tab);
    wr_series_summary_free(&s);
  }
  /* The thesis's reading of Fig 4-4 / 4-5: F_PT matters most at small
   * theta0/alpha, k at large theta0/alpha (relative change of T/4 for +10%). */
  double sF[2], sk[2];
  for (int i = 0; i < 2; ++i) {
    double th0 = (i ? 0.75 : 0.25) * al;
    double t0 = wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, F44_K, F44_F, b, 1, th0);
    sF[i] = fabs(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, F44_K, 1.1 * F44_F, b,
                                          1, th0) / t0 - 1.0);
    sk[i] = fabs(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, 1.1 * F44_K, F44_F, b,
                                          1, th0) / t0 - 1.0);
  }
  CHECK_TRUE(sF[0] > sF[1] && sk[1] > sk[0],
             "(i) Fig 4-4/4-5: F_PT affects T/4 more at th0/a=0.25, k more at 0.75");

  /* Softer strand (k b^2 < M g R): the linear motion is cosh-like;
   * T/4 = acosh(1/(1 - theta0 q^2/beta_c)) / q, q^2 = (MgR - k b^2)/I_o. */
  {
    const double k = 1.0, th0 = 0.5 * al, q = sqrt((MgR - k * b * b) / F44_I);
    const double want = acosh(1.0 / (1.0 - th0 * q * q / bc)) / q;
    wr_rigid_def d = fig44(WR_RIGID_SRM_CR_LINEAR, th0, 1.0);
    d.k_pt = k;
    d.duration = 1.0;
    wr_table tab;
    wr_series_summary s;
    CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 1, "(i) soft-strand run");
    if (s.n_half >= 1) CHECK_REL(s.half[0].quarter_period, want, 1e-6, "(i) soft strand: run T/4 vs acosh form");
    CHECK_REL(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, k, F44_F, b, 1.0, th0), want,
              1e-12, "(i) soft strand: closed form vs acosh form");
    wr_table_free(&tab);
    wr_series_summary_free(&s);
    /* k b^2 = M g R: theta = theta0 - beta_c t^2/2, continuous on both sides */
    double k0 = MgR / (b * b), t0 = sqrt(2.0 * th0 / bc);
    CHECK_REL(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, k0 * (1 + 1e-9), F44_F, b, 1,
                                       th0), t0, 1e-8, "(i) k b^2 -> MgR from above: sqrt(2 th0/beta_c)");
    CHECK_REL(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, k0 * (1 - 1e-9), F44_F, b, 1,
                                       th0), t0, 1e-8, "(i) k b^2 -> MgR from below");
  }
}

/* (j) nonlinear SRM_CR vs SRM_CR_LINEAR in the slender limit: sin -> its
 * argument in Eq A-2 gives Eq A-3, so T/4 agrees with Eq 4-15 to O(alpha^2)
 * for theta0 = alpha/2 (strand scaled so that its terms stay comparable:
 * k b^2 = 3 MgR, F_PT b = MgR alpha). */
static void test_cr_slender(void) {
  double dif[2];
  for (int i = 0; i < 2; ++i) {
    double a = 0.01 * (i + 1);
    wr_rigid_def d = wr_default_rigid_def();
    d.kind = WR_RIGID_SRM_CR;
    d.mass = 1.0;
    d.R = 1.0;
    d.I_o = 1.5;
    d.g = 10.0;
    d.alpha = a;
    d.theta0 = 0.5 * a;
    d.cor = 1.0;
    double b = sin(a), MgR = d.mass * d.g * d.R;
    d.k_pt = 3.0 * MgR / (b * b);
    d.f_pt = MgR * a / b;
    d.duration = 2.0;
    d.stop_below = 1e-3 * a;
    wr_table tab;
    wr_series_summary s;
    dif[i] = NAN;
    CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 1, "(j) SRM_CR slender run");
    if (s.n_half >= 1) {
      /* Eq 4-13..4-15 (g = 10 here, not the G_IN of eq415) */
      double bc = (MgR * a + d.f_pt * b) / d.I_o, pc = sqrt((d.k_pt * b * b - MgR) / d.I_o);
      double ql = acos(bc / (bc + d.theta0 * pc * pc)) / pc;
      dif[i] = fabs(s.half[0].quarter_period - ql) / ql;
    }
    wr_table_free(&tab);
    wr_series_summary_free(&s);
  }
  CHECK_NEAR(dif[0], 0.0, 0.01 * 0.01, "(j) |T4_CR - Eq 4-15|/T4 at alpha=0.01 <= alpha^2");
  CHECK_NEAR(log2(dif[1] / dif[0]), 2.0, 0.1, "(j) ... and it is O(alpha^2) (order)");
}

static int tables_identical(const wr_table *a, const wr_table *b) {
  return a->nrows == b->nrows && a->ncols == b->ncols &&
         memcmp(a->data, b->data, a->nrows * (size_t)a->ncols * sizeof(double)) == 0;
}

/* (k) without a strand the CR kinds are SRM / SRM_LINEAR bit for bit; the
 * free-rocking kinds ignore the strand fields. */
static void test_cr_zero_strand(void) {
  for (int lin = 0; lin < 2; ++lin) {
    wr_rigid_def d = sys1(lin ? WR_RIGID_SRM_LINEAR : WR_RIGID_SRM, 0.03, -1.0);
    d.duration = 3.0;
    wr_rigid_def c = d;
    c.kind = lin ? WR_RIGID_SRM_CR_LINEAR : WR_RIGID_SRM_CR;
    c.r_pt = 0.5;
    c.b_pt = 3.0;
    c.simplified_cor = 1;
    wr_rigid_def f = d;
    f.k_pt = 35.0;
    f.f_pt = 5.0;
    wr_table ts, tc, tf;
    CHECK_TRUE(wr_rigid_run(&d, &ts, NULL) == WR_OK && wr_rigid_run(&c, &tc, NULL) == WR_OK &&
                   wr_rigid_run(&f, &tf, NULL) == WR_OK,
               "(k) runs");
    CHECK_TRUE(tables_identical(&ts, &tc), lin ? "(k) SRM_CR_LINEAR k=F=0 bit-identical to SRM_LINEAR"
                                               : "(k) SRM_CR k=F=0 bit-identical to SRM");
    CHECK_TRUE(tables_identical(&ts, &tf), "(k) free-rocking kind ignores k_pt, f_pt");
    wr_table_free(&ts);
    wr_table_free(&tc);
    wr_table_free(&tf);
  }
}

/* (l) modified SRM-CR: r_PT < 1 scales the elongation (Eq 4-16) and so
 * F_el (Eq 4-17), i.e. k -> r_PT k in Eq 4-14/4-15: longer T/4. */
static void test_cr_rpt(void) {
  const double al = F44_ALPHA, b = F44_R * sin(F44_ALPHA), th0 = 0.5 * al, r = 0.4;
  double t_lin[2] = {NAN, NAN}, t_nl[2] = {NAN, NAN};
  for (int i = 0; i < 2; ++i) {
    for (int lin = 0; lin < 2; ++lin) {
      wr_rigid_def d = fig44(lin ? WR_RIGID_SRM_CR_LINEAR : WR_RIGID_SRM_CR, th0, 1.0);
      d.r_pt = i ? r : 1.0;
      d.duration = 1.0;
      wr_table tab;
      wr_series_summary s;
      CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_half >= 1, "(l) run");
      if (s.n_half >= 1) (lin ? t_lin : t_nl)[i] = s.half[0].quarter_period;
      wr_table_free(&tab);
      wr_series_summary_free(&s);
    }
  }
  double want = eq415(F44_I, F44_M, F44_R, al, r * F44_K, F44_F, b, th0);
  CHECK_REL(t_lin[1], want, 1e-6, "(l) r_pt=0.4: run T/4 vs Eq 4-15 with k -> r_PT k");
  CHECK_REL(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, al, F44_K, F44_F, b, r, th0), want,
            1e-13, "(l) wr_srm_cr_quarter_period(r_pt=0.4) vs the same");
  CHECK_TRUE(t_lin[1] > 1.05 * t_lin[0] && t_nl[1] > 1.05 * t_nl[0],
             "(l) r_pt=0.4 lengthens T/4 (linear and nonlinear) by > 5%");
}

/* U(theta) of Eq A-10..A-12 (with r_PT in U_el), written out here. */
static double cr_energy0(const wr_rigid_def *d, int lin) {
  double x = fabs(d->theta0), b = d->R * sin(d->alpha), MgR = d->mass * d->g * d->R;
  double K = d->r_pt * d->k_pt * b * b;
  if (lin) return MgR * (d->alpha * x - 0.5 * x * x) + d->f_pt * b * x + 0.5 * K * x * x;
  return MgR * (cos(d->alpha - x) - cos(d->alpha)) + d->f_pt * b * x + K * (1.0 - cos(x));
}

/* (m) energy K + U_g + U_PT + U_el (Eq A-9..A-12): conserved between
 * impacts, and energy + e_impact = E0 with impacts.  The deviation is the
 * integration error accumulated over ~11 half cycles in 3 s: 1.5e-6 /
 * 1.8e-8 / 1.3e-9 / 8.5e-11 at rtol 1e-8 / 1e-10 / 1e-11 / 1e-12 (SRM_CR,
 * cor = 1), so rtol = 1e-11 here for a 1e-8 bound. */
static void test_cr_energy(void) {
  const double th0 = 0.5 * F44_ALPHA;
  for (int lin = 0; lin < 2; ++lin) {
    wr_rigid_def d = fig44(lin ? WR_RIGID_SRM_CR_LINEAR : WR_RIGID_SRM_CR, th0, 1.0);
    d.r_pt = 0.7;
    d.duration = 3.0;
    d.rtol = 1e-11;
    wr_table tab;
    wr_series_summary s;
    CHECK_TRUE(wr_rigid_run(&d, &tab, NULL) == WR_OK, "(m) run cor=1");
    double E0 = wr_table_at(&tab, 0, wr_table_col(&tab, "energy"));
    CHECK_REL(E0, cr_energy0(&d, lin), 1e-14,
              lin ? "(m) E0 = linearised U_g + U_PT + U_el" : "(m) E0 = Eq A-10 + A-11 + A-12");
    CHECK_NEAR(max_dev(&tab, "energy", E0, E0), 0.0, 1e-8,
               lin ? "(m) SRM_CR_LINEAR |E-E0|/E0, cor=1, 3 s" : "(m) SRM_CR |E-E0|/E0, cor=1, 3 s");
    wr_table_free(&tab);
    for (int simp = 0; simp < 2; ++simp) {
      d.cor = -1.0;
      d.simplified_cor = simp;
      CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_impacts >= 10,
                 "(m) run with impacts");
      CHECK_NEAR(balance_error(&tab), 0.0, 1e-8,
                 simp ? "(m) balance energy + e_impact = E0 (simplified COR)"
                      : "(m) balance energy + e_impact = E0 (Housner COR)");
      double sum = 0.0;
      for (size_t k = 0; k < s.n_impacts; ++k) sum += s.impacts[k].dK;
      double ei = wr_table_at(&tab, tab.nrows - 1, wr_table_col(&tab, "e_impact"));
      CHECK_REL(sum, ei, 1e-9, "(m) sum of series dK = e_impact column");
      wr_table_free(&tab);
      wr_series_summary_free(&s);
    }
  }
}

/* Simplified COR (Fig 4-23) written out: the force F_T as a point mass
 * F_T/g at the top centre (b, h) joins the block; Eq 2-15 for the result. */
static double simplified_cor(const wr_rigid_def *d, double F_T) {
  double b = d->R * sin(d->alpha), h = 2.0 * d->R * cos(d->alpha), m = F_T / d->g;
  double M2 = d->mass + m;
  double X = (d->mass * b + m * b) / M2, Y = (d->mass * d->R * cos(d->alpha) + m * h) / M2;
  double I2 = d->I_o + m * (b * b + h * h);
  return wr_srm_cor_housner(M2, hypot(X, Y), I2, atan2(X, Y));
}

/* (n) simplified COR: each impact's COR (measured from the rates) is
 * Eq 2-15 of the block plus the point mass of the strand force at the
 * preceding peak; it exceeds Housner's COR. */
static void test_cr_simplified_cor(void) {
  const double b = F44_R * sin(F44_ALPHA);
  const double r_housner = wr_srm_cor_housner(F44_M, F44_R, F44_I, F44_ALPHA);
  for (int lin = 0; lin < 2; ++lin) {
    wr_rigid_def d = fig44(lin ? WR_RIGID_SRM_CR_LINEAR : WR_RIGID_SRM_CR, 0.6 * F44_ALPHA, -1.0);
    d.simplified_cor = 1;
    d.r_pt = 0.8;
    d.duration = 2.0;
    wr_table tab;
    wr_series_summary s;
    CHECK_TRUE(run_and_analyse(&d, &tab, &s) == WR_OK && s.n_impacts >= 3 && s.n_peaks >= 3,
               "(n) simplified-COR run");
    double worst = 0.0, first = NAN;
    for (size_t k = 0; k < 3 && k < s.n_impacts && k < s.n_peaks; ++k) {
      double x = fabs(s.theta_peaks[k]); /* the peak before impact k */
      double F_T = d.f_pt + d.r_pt * d.k_pt * b * (lin ? x : sin(x)); /* Eq 4-16, 4-17 / A-2 */
      double want = simplified_cor(&d, F_T);
      if (k == 0) first = want;
      double e = fabs(s.impacts[k].cor - want) / want;
      if (e > worst) worst = e;
    }
    CHECK_NEAR(worst, 0.0, 1e-9, lin ? "(n) linear: COR of impacts 1..3 vs Fig 4-23 rule"
                                     : "(n) COR of impacts 1..3 vs Fig 4-23 rule");
    CHECK_TRUE(first > r_housner && s.n_impacts >= 2 && s.impacts[1].cor < s.impacts[0].cor,
               "(n) simplified COR > Housner's and falls with the peak");
    wr_table_free(&tab);
    wr_series_summary_free(&s);
  }
}

/* Zero in (0, pi/2) of the SRM-CR restoring moment (Eq A-2), by bisection. */
static double cr_moment(const wr_rigid_def *d, double x, int lin) {
  double b = d->R * sin(d->alpha), MgR = d->mass * d->g * d->R, K = d->k_pt * b * b;
  if (lin) return MgR * (d->alpha - x) + d->f_pt * b + K * x;
  return MgR * sin(d->alpha - x) + d->f_pt * b + K * sin(x);
}
static double cr_tip(const wr_rigid_def *d, int lin) {
  double lo = 0.0, hi = 0.5 * 3.14159265358979323846;
  for (int i = 0; i < 200; ++i) {
    double mid = 0.5 * (lo + hi);
    if (cr_moment(d, mid, lin) > 0.0) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* (o) overturning with a soft strand: the tipping angle is the zero of the
 * restoring moment; a stiff strand has none below pi/2. */
static void test_cr_overturn(void) {
  for (int lin = 0; lin < 2; ++lin) {
    wr_rigid_def d = sys1(lin ? WR_RIGID_SRM_CR_LINEAR : WR_RIGID_SRM_CR, 0.0, 1.0);
    d.k_pt = 0.5;
    d.f_pt = 0.2;
    double tip = cr_tip(&d, lin);
    wr_table tab;
    wr_error err;
    d.theta0 = tip * (1.0 + 1e-9);
    wr_status st = wr_rigid_run(&d, &tab, &err);
    CHECK_TRUE(st == WR_OVERTURNED && err.time == 0.0,
               lin ? "(o) linear: theta0 just above the moment zero -> overturned at t = 0"
                   : "(o) theta0 just above the moment zero -> overturned at t = 0");
    wr_table_free(&tab);
    d.theta0 = tip * (1.0 - 1e-6);
    d.duration = 1.0;
    st = wr_rigid_run(&d, &tab, &err);
    CHECK_TRUE(st == WR_OK, "(o) ... just below it rocks back");
    wr_table_free(&tab);
    CHECK_TRUE(tip > SYS1_ALPHA, "(o) the strand raises the tipping angle above alpha");
  }
  /* stiff strand: the moment stays positive up to pi/2 -> no overturning */
  wr_rigid_def d = fig44(WR_RIGID_SRM_CR, 1.2 * F44_ALPHA, 1.0);
  d.duration = 0.5;
  wr_table tab;
  CHECK_TRUE(wr_rigid_run(&d, &tab, NULL) == WR_OK, "(o) stiff strand: released past alpha, rocks");
  wr_table_free(&tab);
}

/* (p) the case's strands */
static void test_cr_case(void) {
  wr_model_def m = wr_default_model_def();
  m.units = wr_units_get(WR_UNITS_KIP_IN_S);
  m.body.mass = 0.0093;
  m.body.inertia_cg = 2.5;
  m.body.cg_y = 39.35;
  m.body.half_width = 7.0;
  m.body.height = 66.0;
  m.initial.drift = 0.01;
  CHECK_TRUE(wr_model_rigid_kind(&m, 0) == WR_RIGID_SRM && wr_model_rigid_kind(&m, 1) == WR_RIGID_SRM_LINEAR,
             "(p) no tendons -> SRM / SRM_LINEAR");
  m.n_tendons = 2;
  m.tendons[0] = (wr_tendon_def){.body_x = 0, .body_y = 66, .found_x = 0, .found_y = -114,
                                 .ea = 0.217 * 29000, .free_length = 0, .prestress = 5.5};
  m.tendons[1] = (wr_tendon_def){.body_x = 1, .body_y = 66, .found_x = 1, .found_y = -24,
                                 .ea = 1000, .free_length = 200, .prestress = 1.5};
  CHECK_TRUE(wr_model_rigid_kind(&m, 0) == WR_RIGID_SRM_CR &&
                 wr_model_rigid_kind(&m, 1) == WR_RIGID_SRM_CR_LINEAR,
             "(p) tendons -> SRM_CR / SRM_CR_LINEAR");
  wr_rigid_def d = wr_model_rigid_def(&m, WR_RIGID_SRM_CR);
  /* k = EA / L_u summed; tendon 0 has L_u = anchor distance 66 + 114 = 180 in */
  CHECK_REL(d.k_pt, 0.217 * 29000 / 180.0 + 1000.0 / 200.0, 1e-14, "(p) k_pt = sum EA/L_u");
  CHECK_REL(d.f_pt, 7.0, 1e-15, "(p) f_pt = sum F_PT");
  CHECK_TRUE(d.kind == WR_RIGID_SRM_CR && isnan(d.b_pt) && d.h_pt == 66.0 && d.r_pt == 1.0 &&
                 d.simplified_cor == 0,
             "(p) kind kept, b_pt NaN, h_pt = column height, r_pt 1");
}

/* (q) SRM-CR input errors name the field */
static void test_cr_input_errors(void) {
  struct {
    const char *field;
    wr_rigid_def d;
  } cases[9];
  int nc = 0;
  wr_rigid_def base = fig44(WR_RIGID_SRM_CR, 0.05, -1.0);
  cases[nc].field = "k_pt", cases[nc].d = base, cases[nc++].d.k_pt = -1.0;
  cases[nc].field = "f_pt", cases[nc].d = base, cases[nc++].d.f_pt = NAN;
  cases[nc].field = "r_pt", cases[nc].d = base, cases[nc++].d.r_pt = 0.0;
  cases[nc].field = "r_pt", cases[nc].d = base, cases[nc++].d.r_pt = 1.01;
  cases[nc].field = "b_pt", cases[nc].d = base, cases[nc++].d.b_pt = -2.0;
  cases[nc].field = "h_pt", cases[nc].d = base, cases[nc++].d.h_pt = INFINITY;
  cases[nc].field = "simplified_cor", cases[nc].d = base, cases[nc++].d.simplified_cor = 2;
  cases[nc].field = "simplified_cor", cases[nc].d = base, cases[nc].d.simplified_cor = 1,
  cases[nc++].d.cor = 0.9;
  cases[nc].field = "k_pt", cases[nc].d = base, cases[nc].d.kind = WR_RIGID_SRM,
  cases[nc++].d.k_pt = NAN; /* validated for every kind */
  for (int i = 0; i < nc; ++i) {
    wr_table tab;
    wr_error err;
    wr_status st = wr_rigid_run(&cases[i].d, &tab, &err);
    char what[96];
    snprintf(what, sizeof what, "(q) bad %s -> WR_ERR_INPUT, field \"%s\"", cases[i].field,
             cases[i].field);
    CHECK_TRUE(st == WR_ERR_INPUT && strcmp(err.field, cases[i].field) == 0 && tab.nrows == 0,
               what);
    wr_table_free(&tab);
  }
  const double b = F44_R * sin(F44_ALPHA);
  CHECK_TRUE(isnan(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, F44_ALPHA, F44_K, F44_F, b,
                                            0.0, 0.05)) &&
                 isnan(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, F44_ALPHA, -1, F44_F, b,
                                                1.0, 0.05)) &&
                 isinf(wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, F44_ALPHA, 0.0, 0.0, b,
                                                1.0, F44_ALPHA)) &&
                 wr_srm_cr_quarter_period(F44_I, F44_M, G_IN, F44_R, F44_ALPHA, F44_K, F44_F, b,
                                          1.0, 0.0) == 0.0,
             "(q) wr_srm_cr_quarter_period: NaN on bad input, INFINITY past tipping, 0 at 0");
}

int main(void) {
  test_housner_cor();
  test_quarter_period();
  test_amplitude_decay();
  test_energy();
  test_inclined();
  test_overturn();
  test_mfrm();
  test_input_errors();
  test_cr_linear();
  test_cr_slender();
  test_cr_zero_strand();
  test_cr_rpt();
  test_cr_energy();
  test_cr_simplified_cor();
  test_cr_overturn();
  test_cr_case();
  test_cr_input_errors();
  CHECK_DONE();
}
