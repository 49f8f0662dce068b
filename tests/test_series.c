/* Series analysis on synthetic records with known answers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "winkrock/series.h"

#define PI 3.14159265358979323846

/* ---- analytic linearised SRM (Eq 2-9): piecewise cosh, Eq 2-10 ----------
 * Half cycle k (k = 0 is the release) on side S_k = (-1)^k peaks at A_k at
 * t_pk[k]:  theta = S_k (alpha - (alpha - A_k) cosh(p (t - t_pk[k]))).
 * It reaches 0 after tau(A) = acosh(alpha / (alpha - A)) / p (Eq 2-12) with
 * |rate| w1 = p sqrt(alpha^2 - (alpha - A)^2); the impact keeps sqrt(r) of
 * it, and the next peak is A' = alpha - sqrt(alpha^2 - (w2/p)^2). */
#define NHALF 8
typedef struct srm_truth {
  double p, alpha, r;
  double A[NHALF], t_pk[NHALF], t_imp[NHALF], w1[NHALF], w2[NHALF];
} srm_truth;

static double tau(const srm_truth *s, double A) {
  return acosh(s->alpha / (s->alpha - A)) / s->p;
}

static void srm_build(srm_truth *s, double p, double alpha, double r, double theta0) {
  s->p = p, s->alpha = alpha, s->r = r;
  s->A[0] = theta0;
  s->t_pk[0] = 0.0;
  for (int k = 0; k < NHALF; ++k) {
    double A = s->A[k];
    s->t_imp[k] = s->t_pk[k] + tau(s, A);
    s->w1[k] = p * sqrt(alpha * alpha - (alpha - A) * (alpha - A));
    s->w2[k] = sqrt(r) * s->w1[k];
    if (k + 1 < NHALF) {
      double w = s->w2[k] / p;
      s->A[k + 1] = alpha - sqrt(alpha * alpha - w * w);
      s->t_pk[k + 1] = s->t_imp[k] + tau(s, s->A[k + 1]);
    }
  }
}

static void srm_eval(const srm_truth *s, double t, double *th, double *w) {
  int k = 0;
  while (k + 1 < NHALF && t > s->t_imp[k]) ++k;
  double S = (k % 2) ? -1.0 : 1.0, d = s->alpha - s->A[k], x = s->p * (t - s->t_pk[k]);
  *th = S * (s->alpha - d * cosh(x));
  *w = -S * d * s->p * sinh(x);
}

/* Sample at rate fs up to half-way up the last (NHALF-1) rising phase. */
static size_t srm_sample(const srm_truth *s, double fs, double **t, double **th, double **w) {
  double t_end = s->t_imp[NHALF - 2] + 0.5 * tau(s, s->A[NHALF - 1]);
  size_t n = (size_t)floor(t_end * fs) + 1;
  *t = malloc(n * sizeof **t), *th = malloc(n * sizeof **th), *w = malloc(n * sizeof **w);
  if (!*t || !*th || !*w) return 0;
  for (size_t i = 0; i < n; ++i) {
    (*t)[i] = (double)i / fs;
    srm_eval(s, (*t)[i], &(*th)[i], &(*w)[i]);
  }
  return n;
}

static void test_srm_series(double fs, int use_rate) {
  /* Table 3-1 System 1: p = 2.857 1/s, alpha = 0.176, released at 0.03 rad */
  srm_truth s;
  srm_build(&s, 2.8569, 0.17604, 0.81, 0.03);
  double *t = NULL, *th = NULL, *w = NULL;
  size_t n = srm_sample(&s, fs, &t, &th, &w);
  const double dt = 1.0 / fs, I_o = 17.433, acc = s.p * s.p * s.alpha; /* max |theta''| */
  wr_series_summary sum;
  wr_error err;
  char what[128];
  wr_status st = wr_series_impacts(t, th, use_rate ? w : NULL, n, I_o, 0.0, &sum, &err);
  snprintf(what, sizeof what, "SRM %g Hz%s: status OK, %d impacts, %d peaks, %d half cycles", fs,
           use_rate ? "" : " (rate by differences)", NHALF - 1, NHALF - 1, NHALF - 1);
  CHECK_TRUE(st == WR_OK && sum.n_impacts == NHALF - 1 && sum.n_peaks == NHALF - 1 &&
                 sum.n_half == NHALF - 1,
             what);
  if (st != WR_OK || sum.n_impacts != NHALF - 1) goto done;

  /* Error bounds, derived from the sampling:
   * - crossing by linear interpolation across the velocity jump:
   *   |dt_c| <= dt (w1 - w2) / (4 w2), plus curvature acc dt^2 / w2;
   * - approach/departure = the largest sampled |rate| within dt of the
   *   impact: short of w1, w2 by at most acc*dt (exact rate samples) or
   *   2*acc*dt (one-sided differences next to the crossing);
   * - peaks: the cosh is even about the peak, so the parabola's vertex is
   *   off by at most p^2 dt^3 / 24 in time, (alpha - A) p^4 dt^4 / 24 in value. */
  double ev = (use_rate ? 1.0 : 2.0) * acc * dt;
  double wt = 0.0, wa = 0.0, wd = 0.0, wc = 0.0, wk = 0.0; /* worst error / bound */
  for (int k = 0; k < NHALF - 1; ++k) {
    const wr_impact *im = &sum.impacts[k];
    double bt = dt * (s.w1[k] - s.w2[k]) / (4.0 * s.w2[k]) + acc * dt * dt / s.w2[k];
    wt = fmax(wt, fabs(im->t - s.t_imp[k]) / bt);
    double a = fabs(im->theta_dot_approach), d = fabs(im->theta_dot_depart);
    wa = fmax(wa, (a > s.w1[k] * (1 + 1e-12) ? 1e9 : 0.0) + (s.w1[k] - a) / ev);
    wd = fmax(wd, (d > s.w2[k] * (1 + 1e-12) ? 1e9 : 0.0) + (s.w2[k] - d) / ev);
    double lo = pow((s.w2[k] - ev) / s.w1[k], 2), hi = pow(s.w2[k] / (s.w1[k] - ev), 2);
    double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    wc = fmax(wc, fabs(im->cor - mid) / half);
    double dk_true = 0.5 * I_o * (s.w1[k] * s.w1[k] - s.w2[k] * s.w2[k]);
    double dk_bound = I_o * (s.w1[k] + s.w2[k]) * ev;
    wk = fmax(wk, fabs(im->dK - dk_true) / dk_bound);
    /* approach and departure have the sign of the motion (-S_k) */
    if (k == 1)
      CHECK_TRUE(im->theta_dot_approach > 0 && im->theta_dot_depart > 0,
                 "  impact 1 (theta < 0 -> > 0): signed rates > 0");
  }
  snprintf(what, sizeof what, "  %g Hz impact times within bound (worst/bound)", fs);
  CHECK_NEAR(wt, 0.0, 1.0, what);
  snprintf(what, sizeof what, "  %g Hz approach rates within [w1 - e, w1]", fs);
  CHECK_NEAR(wa, 0.0, 1.0, what);
  snprintf(what, sizeof what, "  %g Hz departure rates within [w2 - e, w2]", fs);
  CHECK_NEAR(wd, 0.0, 1.0, what);
  snprintf(what, sizeof what, "  %g Hz COR within the bound from the rates", fs);
  CHECK_NEAR(wc, 0.0, 1.0, what);
  snprintf(what, sizeof what, "  %g Hz dK (Eq 3-15) within bound", fs);
  CHECK_NEAR(wk, 0.0, 1.0, what);
  if (fs >= 1e4) CHECK_REL(sum.impacts[2].cor, s.r, 2e-3, "  10 kHz: COR of impact 2 = 0.81");

  double wpt = 0.0, wpv = 0.0, wq = 0.0;
  for (int k = 0; k < NHALF - 1; ++k) {
    double bt = s.p * s.p * dt * dt * dt / 24.0 + 1e-12;
    double bv = (s.alpha - s.A[k]) * pow(s.p * dt, 4) / 24.0 + 1e-15;
    wpt = fmax(wpt, fabs(sum.t_peaks[k] - s.t_pk[k]) / bt);
    wpv = fmax(wpv, fabs(fabs(sum.theta_peaks[k]) - s.A[k]) / bv);
    double bimp = dt * (s.w1[k] - s.w2[k]) / (4.0 * s.w2[k]) + acc * dt * dt / s.w2[k];
    wq = fmax(wq, fabs(sum.half[k].quarter_period - tau(&s, s.A[k])) / (bt + bimp));
  }
  snprintf(what, sizeof what, "  %g Hz peak times within p^2 dt^3/24", fs);
  CHECK_NEAR(wpt, 0.0, 1.0, what);
  snprintf(what, sizeof what, "  %g Hz peak values within (alpha-A)(p dt)^4/24", fs);
  CHECK_NEAR(wpv, 0.0, 1.0, what);
  snprintf(what, sizeof what, "  %g Hz quarter periods vs Eq 2-12 within bound", fs);
  CHECK_NEAR(wq, 0.0, 1.0, what);
  CHECK_NEAR(sum.half[0].quarter_period, tau(&s, 0.03), 0.1 * dt,
             "  first quarter period from the release sample");
done:
  wr_series_summary_free(&sum);
  free(t), free(th), free(w);
}

/* theta = exp(-lambda t) cos(omega t): zeros at (pi/2 + k pi)/omega, peaks
 * (theta' = 0) at (k pi - atan(lambda/omega))/omega, so the quarter period
 * is pi/(2 omega) from the release sample and (pi/2 + atan(lambda/omega))/omega
 * after. */
static void test_decaying_cosine(void) {
  const double lam = 0.4, om = 2.0 * PI * 1.3, fs = 1000.0, dt = 1.0 / fs;
  size_t n = (size_t)(4.0 * fs) + 1;
  double *t = malloc(n * sizeof *t), *th = malloc(n * sizeof *th);
  for (size_t i = 0; i < n; ++i) {
    t[i] = i * dt;
    th[i] = exp(-lam * t[i]) * cos(om * t[i]);
  }
  wr_series_summary s;
  wr_error err;
  CHECK_TRUE(wr_series_impacts(t, th, NULL, n, 1.0, 0.0, &s, &err) == WR_OK && s.n_half >= 8,
             "decaying cosine: analysed, >= 8 half cycles");
  CHECK_NEAR(s.half[0].quarter_period, PI / (2.0 * om), 1e-7, "  T/4 from the release");
  double q = (PI / 2.0 + atan(lam / om)) / om, worst = 0.0, wv = 0.0;
  for (size_t k = 1; k < s.n_half; ++k) {
    worst = fmax(worst, fabs(s.half[k].quarter_period - q));
    double tp = (k * PI - atan(lam / om)) / om;
    wv = fmax(wv, fabs(s.half[k].theta_peak - exp(-lam * tp) * cos(om * tp)));
  }
  /* parabola through 3 samples of a non-even peak: vertex off by about
   * (theta'''/theta'') dt^2 / 2 <= omega dt^2 */
  CHECK_NEAR(worst, 0.0, om * dt * dt, "  later T/4 = (pi/2 + atan(lambda/omega))/omega");
  CHECK_NEAR(wv, 0.0, 1e-6, "  peak values exp(-lambda t_k) cos(omega t_k)");
  wr_series_summary_free(&s);

  /* Noise: add +-1e-6 alternating and let it decay into the noise.  Without
   * a floor the chatter makes spurious half cycles; with a floor between two
   * true peak amplitudes exactly the true half cycles above it remain. */
  const double lam2 = 1.5, noise = 1e-6;
  size_t n2 = (size_t)(8.0 * fs) + 1;
  double *th2 = malloc(n2 * sizeof *th2), *t2 = malloc(n2 * sizeof *t2);
  for (size_t i = 0; i < n2; ++i) {
    t2[i] = i * dt;
    th2[i] = exp(-lam2 * t2[i]) * cos(om * t2[i]) + ((i % 2) ? noise : -noise);
  }
  /* true |peaks|: release 1, then exp(-lam2 t_k)|cos(om t_k)| */
  size_t above = 1;
  double floor_amp = 0.0;
  for (int k = 1;; ++k) {
    double tp = (k * PI - atan(lam2 / om)) / om;
    double a = exp(-lam2 * tp) * fabs(cos(om * tp));
    double tn = ((k + 1) * PI - atan(lam2 / om)) / om;
    double an = exp(-lam2 * tn) * fabs(cos(om * tn));
    if (an < 30.0 * noise) { /* floor between peak k and k+1, in the chatter regime */
      floor_amp = sqrt(a * an);
      above = (size_t)k + 1;
      break;
    }
  }
  wr_series_summary raw, flt;
  CHECK_TRUE(wr_series_impacts(t2, th2, NULL, n2, 1.0, 0.0, &raw, &err) == WR_OK &&
                 raw.n_half > above + 10,
             "noisy tail, floor 0: spurious half cycles appear");
  CHECK_TRUE(wr_series_impacts(t2, th2, NULL, n2, 1.0, floor_amp, &flt, &err) == WR_OK,
             "noisy tail, floor between two true peaks: analysed");
  CHECK_NEAR((double)flt.n_half, (double)above, 0.0, "  half cycles = true peaks above floor");
  CHECK_NEAR((double)flt.n_impacts, (double)above - 1.0, 0.0, "  impacts = retained pairs");
  int all_above = 1;
  for (size_t k = 0; k < flt.n_half; ++k)
    all_above &= fabs(flt.half[k].theta_peak) >= floor_amp;
  CHECK_TRUE(all_above, "  no retained half cycle below the floor");
  /* Where there is no chatter the floor changes nothing ... */
  int same = flt.n_half > 5 && raw.n_half > 5;
  for (size_t k = 0; same && k < 5; ++k)
    same = flt.half[k].quarter_period == raw.half[k].quarter_period &&
           flt.half[k].theta_peak == raw.half[k].theta_peak;
  CHECK_TRUE(same, "  first 5 half cycles identical with and without the floor");
  /* ... and the noise moves a peak by at most 1.5 dt |an| / (|as| - |an|)
   * (vertex of the 3-point parabola; as = theta''/2 of the signal,
   * an = 2 noise / dt^2 the alternating noise's half second difference). */
  {
    double tp = (3 * PI - atan(lam2 / om)) / om;
    double dd = exp(-lam2 * tp) * ((lam2 * lam2 - om * om) * cos(om * tp) +
                                   2.0 * lam2 * om * sin(om * tp));
    double as = 0.5 * fabs(dd), an = 2.0 * noise / (dt * dt);
    double bound = 1.5 * dt * an / (as - an) + 2.0 * om * dt * dt;
    CHECK_NEAR(flt.half[3].quarter_period, (PI / 2.0 + atan(lam2 / om)) / om, bound,
               "  T/4 of half cycle 3 within the noise bound");
  }
  wr_series_summary_free(&raw);
  wr_series_summary_free(&flt);
  free(t), free(th), free(t2), free(th2);
}

/* Half-sine lobes with exact zero samples between them and a tiny
 * same-sign-interrupting blip: with a floor, the two positive lobes merge
 * into one half cycle. */
static void test_lobes(void) {
  const double amp[5] = {1.0, -1e-4, 0.8, -0.9, 0.7};
  const int m[5] = {250, 5, 250, 250, 250};
  size_t n = 1;
  for (int j = 0; j < 5; ++j) n += (size_t)m[j];
  double *t = malloc(n * sizeof *t), *th = malloc(n * sizeof *th);
  size_t i = 0;
  t[0] = 0.0, th[0] = 0.0, i = 1;
  for (int j = 0; j < 5; ++j)
    for (int k = 1; k <= m[j]; ++k, ++i) {
      t[i] = i * 1e-3;
      th[i] = k == m[j] ? 0.0 : amp[j] * sin(PI * k / m[j]);
    }
  wr_series_summary s;
  wr_error err;
  CHECK_TRUE(wr_series_impacts(t, th, NULL, n, 1.0, 0.0, &s, &err) == WR_OK && s.n_peaks == 5 &&
                 s.n_half == 4 && s.n_impacts == 4,
             "lobes, floor 0: 5 peaks, 4 half cycles, 4 impacts");
  wr_series_summary_free(&s);
  CHECK_TRUE(wr_series_impacts(t, th, NULL, n, 1.0, 1e-3, &s, &err) == WR_OK && s.n_peaks == 3 &&
                 s.n_half == 2 && s.n_impacts == 2,
             "lobes, floor 1e-3: blip dropped, 3 peaks, 2 half cycles, 2 impacts");
  if (s.n_half == 2) {
    /* lobe 1 peaks at sample 125 (t = 0.125, exactly 1); merged half cycle
     * ends at the zero sample after lobe 3 (t = 0.505) */
    CHECK_NEAR(s.half[0].t_peak, 0.125, 1e-12, "  merged half cycle peak time");
    CHECK_NEAR(s.half[0].theta_peak, 1.0, 1e-12, "  merged half cycle peak value");
    CHECK_NEAR(s.half[0].t_zero, 0.505, 1e-12, "  merged half cycle ends after lobe 3");
    CHECK_NEAR(s.half[1].quarter_period, 0.125, 1e-12, "  next half cycle T/4");
    CHECK_NEAR(s.theta_peaks[2], 0.7, 1e-12, "  trailing lobe peak kept (interior)");
  }
  wr_series_summary_free(&s);
  free(t), free(th);
}

/* The rigid models' impact rows: two samples with theta = 0 at the same t. */
static void test_duplicate_rows(void) {
  const double t[7] = {0, 1, 2, 2, 3, 4, 5};
  const double th[7] = {1.0, 0.6, 0.0, 0.0, -0.5, -0.8, -0.4};
  const double w[7] = {0.0, -0.8, -1.0, -0.9, -0.7, 0.0, 0.5};
  wr_series_summary s;
  wr_error err;
  CHECK_TRUE(wr_series_impacts(t, th, w, 7, 2.0, 0.0, &s, &err) == WR_OK && s.n_impacts == 1,
             "duplicate impact rows: one impact");
  if (s.n_impacts == 1) {
    CHECK_NEAR(s.impacts[0].t, 2.0, 0.0, "  impact time = time of the zero rows");
    CHECK_NEAR(s.impacts[0].theta_dot_approach, -1.0, 0.0, "  approach = row before the jump");
    CHECK_NEAR(s.impacts[0].theta_dot_depart, -0.9, 0.0, "  departure = row after the jump");
    CHECK_NEAR(s.impacts[0].cor, 0.81, 1e-15, "  COR = (0.9/1.0)^2");
    CHECK_NEAR(s.impacts[0].dK, 0.5 * 2.0 * (1.0 - 0.81), 1e-15, "  dK = I_o/2 (1 - 0.81)");
  }
  /* peak 2: vertex of the parabola through (3,-0.5), (4,-0.8), (5,-0.4):
   * theta = -0.8 + 0.05 s + 0.35 s^2, s = t - 4 -> s* = -1/14 */
  CHECK_TRUE(s.n_peaks == 2, "  two peaks");
  if (s.n_peaks == 2) {
    CHECK_NEAR(s.t_peaks[1], 4.0 - 1.0 / 14.0, 1e-14, "  parabolic peak time");
    CHECK_NEAR(s.theta_peaks[1], -0.8 - 0.05 * 0.05 / (4.0 * 0.35), 1e-14, "  parabolic peak");
  }
  wr_series_summary_free(&s);
}

static void test_bad_input(void) {
  double t[20], th[20];
  for (int i = 0; i < 20; ++i) t[i] = 0.01 * i, th[i] = cos(t[i]);
  wr_series_summary s;
  wr_error err;
  th[7] = NAN;
  CHECK_TRUE(wr_series_impacts(t, th, NULL, 20, 1.0, 0.0, &s, &err) == WR_ERR_DATA &&
                 strstr(err.message, "sample 7") && strcmp(err.field, "theta") == 0 &&
                 s.n_peaks == 0 && s.impacts == NULL,
             "NaN theta at index 7 -> WR_ERR_DATA naming sample 7");
  printf("     message: %s\n", err.message);
  th[7] = cos(t[7]);
  t[5] = 0.035;
  CHECK_TRUE(wr_series_impacts(t, th, NULL, 20, 1.0, 0.0, &s, &err) == WR_ERR_DATA &&
                 strstr(err.message, "sample 5") && strcmp(err.field, "t") == 0,
             "time going backwards at index 5 -> WR_ERR_DATA naming sample 5");
  printf("     message: %s\n", err.message);
  t[5] = 0.05;
  double w[20] = {0};
  w[12] = INFINITY;
  CHECK_TRUE(wr_series_impacts(t, th, w, 20, 1.0, 0.0, &s, &err) == WR_ERR_DATA &&
                 strstr(err.message, "sample 12") && strcmp(err.field, "theta_dot") == 0,
             "infinite theta_dot at index 12 -> WR_ERR_DATA");
  CHECK_TRUE(wr_series_impacts(t, th, NULL, 2, 1.0, 0.0, &s, &err) == WR_ERR_DATA,
             "n = 2 -> WR_ERR_DATA");
  double tc[3] = {1, 1, 1};
  CHECK_TRUE(wr_series_impacts(tc, th, NULL, 3, 1.0, 0.0, &s, &err) == WR_ERR_DATA,
             "zero time span -> WR_ERR_DATA");
  CHECK_TRUE(wr_series_impacts(t, th, NULL, 20, 1.0, -1.0, &s, &err) == WR_ERR_INPUT &&
                 strcmp(err.field, "theta_floor") == 0,
             "negative theta_floor -> WR_ERR_INPUT");
  CHECK_TRUE(wr_series_impacts(t, th, NULL, 20, NAN, 0.0, &s, &err) == WR_ERR_INPUT &&
                 strcmp(err.field, "I_o") == 0,
             "NaN I_o -> WR_ERR_INPUT");
  /* all zero: nothing to report, not an error */
  double z[5] = {0}, tz[5] = {0, 1, 2, 3, 4};
  CHECK_TRUE(wr_series_impacts(tz, z, NULL, 5, 1.0, 0.0, &s, &err) == WR_OK && s.n_peaks == 0,
             "theta identically 0 -> OK, empty");
  wr_series_summary_free(&s);
}

/* ---- a finite-duration impact with ringing (the Winkler pad's) ----------
 * theta is the analytic linearised SRM above (crossings at t_imp exactly);
 * theta_dot goes from the pre-impact branch (its cosh continued past the
 * crossing) to the post-impact branch (continued before it) through a smooth
 * step 0.5 (1 + tanh((t - t_imp)/tau_p)) of tau_p = 0.1 ms, with a ringing
 * A exp(-(t - t_imp)/T_r) sin(2 pi f_r (t - t_imp)) after it (T_r = 2 ms,
 * f_r = 1.8 kHz: System 1's pad).  The rigid-body answer is the SRM's:
 * approach w1, departure w2 = sqrt(r) w1 at t_imp, COR = r.
 * - Without ringing, wr_series_impacts_fitted must return r at any sample
 *   rate to the error of a line fitted to the sinh-shaped rate: the LS line
 *   through c x^2 over [g, g + w] misses c (g (g + w) + w^2/6) at x = 0;
 *   with c = |d3 theta/dt3| / 2 = p^2 w1 / 2 that is 5.6e-5 rad/s, 2e-4 of
 *   the rate, on each side, so |COR - r| <= 2 (2e-4 + 2e-4) = 8e-4 at worst
 *   (the sides' biases partly cancel; asserted 4e-4).  The crossing is the
 *   approach branch's quadratic continued to zero: within 2 us of t_imp,
 *   where the chord between samples is off by up to dt (w1 - w2) / (4 w2)
 *   = 27 us at 500 Hz.  The window maxima of wr_series_impacts read
 *   whichever sample falls in the pulse (printed, ~1e-2 off).
 * - With a ringing of 2% of the approach rate (100x System 1's, 4e-5 of
 *   0.26 rad/s), sampled at >= 5 kHz, the 11 ms window spans 20 ringing
 *   periods starting 2.2 ms = 1.1 T_r after the crossing: the line's
 *   intercept moves by at most about the ringing left there over the
 *   number of periods, 2% e^-1.1 / 20 ~ 3e-4 of w2, so COR within 1e-3.
 *   (Below 5 kHz the ringing aliases into a slow wave the window cannot
 *   average: printed, not asserted.) */
static void pulse_eval(const srm_truth *s, double ring, double t, double *th, double *w) {
  srm_eval(s, t, th, w);
  int k = 0; /* the impact nearest to t */
  for (int j = 1; j < NHALF - 1; ++j)
    if (fabs(t - s->t_imp[j]) < fabs(t - s->t_imp[k])) k = j;
  double S = (k % 2) ? -1.0 : 1.0, dt = t - s->t_imp[k];
  /* pre-impact branch of half k and post-impact branch of half k + 1 */
  double dpre = s->alpha - s->A[k], dpost = s->alpha - s->A[k + 1];
  double wpre = -S * dpre * s->p * sinh(s->p * (t - s->t_pk[k]));
  double wpost = S * dpost * s->p * sinh(s->p * (t - s->t_pk[k + 1]));
  double st = 0.5 * (1.0 + tanh(dt / 1e-4));
  *w = wpre * (1.0 - st) + wpost * st;
  if (dt > 0) *w += ring * s->w1[k] * exp(-dt / 2e-3) * sin(2 * PI * 1800.0 * dt);
}

/* the pulse series sampled at fs over the first four impacts, off the
 * crossings (t = (i + 0.37)/fs); returns the sample count, 0 when out of
 * memory (the arrays are then freed) */
static size_t pulse_sample(const srm_truth *s, double ring, double fs, double **t, double **th,
                           double **w) {
  double t_end = s->t_imp[3] + 0.5 * tau(s, s->A[4]);
  size_t n = (size_t)floor(t_end * fs) + 1;
  *t = malloc(n * sizeof **t), *th = malloc(n * sizeof **th), *w = malloc(n * sizeof **w);
  if (!*t || !*th || !*w) {
    free(*t), free(*th), free(*w);
    *t = *th = *w = NULL;
    return 0;
  }
  for (size_t i = 0; i < n; ++i) {
    (*t)[i] = (i + 0.37) / fs;
    pulse_eval(s, ring, (*t)[i], &(*th)[i], &(*w)[i]);
  }
  return n;
}

/* worst |COR - r| over the first 3 impacts, fitted and window maxima */
static void pulse_case(const srm_truth *s, double ring, double fs, double window, double *wf,
                       double *wm, double *wt) {
  double *t, *th, *w;
  size_t n = pulse_sample(s, ring, fs, &t, &th, &w);
  *wf = *wm = *wt = INFINITY;
  if (!n) return;
  wr_series_summary fit, mx;
  wr_error err;
  wr_status a = wr_series_impacts_fitted(t, th, w, n, 1.0, 0.0, 2.2e-3, window, &fit, &err);
  wr_status b = wr_series_impacts(t, th, w, n, 1.0, 0.0, &mx, &err);
  if (a == WR_OK && b == WR_OK && fit.n_impacts >= 3 && mx.n_impacts >= 3) {
    *wf = *wm = *wt = 0;
    for (size_t k = 0; k < 3; ++k) {
      *wt = fmax(*wt, fabs(fit.impacts[k].t - s->t_imp[k]));
      *wf = fmax(*wf, fabs(fit.impacts[k].cor - s->r));
      *wm = fmax(*wm, fabs(mx.impacts[k].cor - s->r));
    }
  }
  wr_series_summary_free(&fit);
  wr_series_summary_free(&mx);
  free(t), free(th), free(w);
}

static void test_fitted_pulse(void) {
  srm_truth s;
  srm_build(&s, 2.8569, 0.17604, 0.9, 0.03);
  const double rates[5] = {500, 1000, 2000, 5000, 20000};
  double pf = 0, pm = 0, rf = 0, pt = 0;
  for (int q = 0; q < 5; ++q) {
    double wf, wm, wt, rfq, rmq, rtq;
    pulse_case(&s, 0.0, rates[q], 11e-3, &wf, &wm, &wt);
    pulse_case(&s, 0.02, rates[q], 11e-3, &rfq, &rmq, &rtq);
    printf("  pulse %5g Hz: |COR - 0.9| fitted %.1e (ringing 2%%: %.1e), window maxima %.1e; "
           "|t - t_imp| %.1e s\n", rates[q], wf, rfq, wm, wt);
    pf = fmax(pf, wf), pm = fmax(pm, wm), pt = fmax(pt, wt);
    if (rates[q] >= 5000) rf = fmax(rf, rfq);
  }
  CHECK_NEAR(pf, 0.0, 4e-4, "pulse without ringing, 0.5-20 kHz: fitted COR = 0.9 within 4e-4");
  CHECK_NEAR(pt, 0.0, 2e-6, "pulse without ringing: impact time = t_imp within 2 us");
  CHECK_NEAR(rf, 0.0, 1e-3, "pulse with 2% ringing, 5-20 kHz: fitted COR = 0.9 within 1e-3");
  /* the flexible column's long window (86 ms): each side's line misses the
   * rate by b = (p^2/2)(g (g + w) + w^2/6) = 0.58% of it (the rate is
   * d p sinh(p (t - t_pk)), relative curvature p^2 on both sides), and the
   * biases cancel in the ratio up to how differently the two windows are
   * sampled, a relative 2 dt/w on each side: |COR - r| <= 2 b (4 dt/w)
   * + 2e-4 (second- and third-order terms), asserted as worst/bound <= 1
   * (1.3e-3 at 500 Hz, 2.3e-4 at 20 kHz).  The crossing comes from a
   * quadratic over the last 11 ms only (over 86 ms it would miss theta's
   * curvature by ~40 us). */
  double lw = 0, lt = 0;
  for (int q = 0; q < 5; ++q) {
    double wf, wm, wt, W = 86e-3, g = 2.2e-3, dt = 1.0 / rates[q];
    double b = 0.5 * s.p * s.p * (g * (g + W) + W * W / 6.0);
    double bound = 2.0 * b * 4.0 * dt / W + 2e-4;
    pulse_case(&s, 0.0, rates[q], W, &wf, &wm, &wt);
    printf("  pulse, 86 ms window, %5g Hz: |COR - 0.9| %.1e (bound %.1e), |t - t_imp| %.1e s\n",
           rates[q], wf, bound, wt);
    lw = fmax(lw, wf / bound), lt = fmax(lt, wt);
  }
  CHECK_NEAR(lw, 0.0, 1.0, "pulse, 86 ms window, 0.5-20 kHz: fitted COR within the sampling bound (worst/bound)");
  CHECK_NEAR(lt, 0.0, 2e-6, "pulse, 86 ms window: impact time = t_imp within 2 us");
  /* too few samples for a fit (150 Hz: under 3 per 11 ms window): the
   * impacts are wr_series_impacts' own, on both sides */
  {
    double *t, *th, *w;
    size_t n = pulse_sample(&s, 0.0, 150, &t, &th, &w);
    wr_series_summary fit, mx;
    memset(&fit, 0, sizeof fit), memset(&mx, 0, sizeof mx);
    wr_error e1;
    int same = n > 0 && wr_series_impacts_fitted(t, th, w, n, 1.0, 0.0, 2.2e-3, 11e-3, &fit, &e1) == WR_OK &&
           wr_series_impacts(t, th, w, n, 1.0, 0.0, &mx, &e1) == WR_OK && fit.n_impacts == mx.n_impacts &&
           fit.n_impacts >= 3;
    for (size_t k = 0; same && k < fit.n_impacts; ++k)
      same = fit.impacts[k].t == mx.impacts[k].t && fit.impacts[k].cor == mx.impacts[k].cor &&
             fit.half[k].quarter_period == mx.half[k].quarter_period;
    CHECK_TRUE(same, "pulse at 150 Hz (windows too short to fit): the window-maximum impacts, both sides");
    wr_series_summary_free(&fit);
    wr_series_summary_free(&mx);
    free(t), free(th), free(w);
  }
  /* bad input */
  double t3[3] = {0, 1, 2}, z3[3] = {1, -1, 1};
  wr_series_summary x;
  wr_error err;
  CHECK_TRUE(wr_series_impacts_fitted(t3, z3, NULL, 3, 1.0, 0.0, 1e-3, 1e-2, &x, &err) == WR_ERR_INPUT &&
                 strcmp(err.field, "theta_dot") == 0,
             "fitted without theta_dot -> WR_ERR_INPUT naming theta_dot");
  CHECK_TRUE(wr_series_impacts_fitted(t3, z3, z3, 3, 1.0, 0.0, 1e-3, 0.0, &x, &err) == WR_ERR_INPUT,
             "fitted with window 0 -> WR_ERR_INPUT");
  wr_series_summary_free(&x);
}

int main(void) {
  test_fitted_pulse();
  test_srm_series(120.0, 1);
  test_srm_series(1e4, 1);
  test_srm_series(1e4, 0);
  test_decaying_cosine();
  test_lobes();
  test_duplicate_rows();
  test_bad_input();
  CHECK_DONE();
}
