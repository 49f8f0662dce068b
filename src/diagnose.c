/* The diagnose loop: fit the declared model, read the residual, try each
 * catalogued effect, keep what the BIC supports.  include/winkrock/diagnose.h
 * states the procedure; docs/measured.md the reasoning. */
#include "winkrock/diagnose.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "effect.h"
#include "holdout.h"
#include "json.h"
#include "winkrock/series.h"

wr_diagnose_opts wr_default_diagnose_opts(void) {
  wr_diagnose_opts o;
  memset(&o, 0, sizeof o);
  o.n_base = 3;
  o.base[0] = WR_PAR_PAD_MODULUS;
  o.base[1] = WR_PAR_PAD_DAMPING;
  o.base[2] = WR_PAR_T0;
  o.max_effects = 3;
  o.bic_threshold = -10;
  o.use_channels = 1;
  o.try_laws = 1;
  o.window_scan = 1;
  o.window_stage = 1;
  o.springs_auto = 1;
  o.holdout_gain = 0.3;
  o.n_search = 5;
  o.damping_profile = 1;
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  o.threads = nc > 0 ? (int)nc : 1;
  return o;
}

void wr_diagnosis_free(wr_diagnosis *d) {
  if (!d) return;
  wr_table_free(&d->series);
  memset(d, 0, sizeof *d);
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- residual features ------------------------------------------------------------ */
static void features(const wr_record *rec, const wr_table *res, const wr_fit_metrics *m, wr_residual_features *f) {
  memset(f, 0, sizeof *f);
  size_t n = res->nrows;
  if (n < 8 || n > rec->n) return; /* the run failed or was interrupted: no residual to read */
  int cr = wr_table_col(res, "residual"), cm = wr_table_col(res, "theta_model");
  double *r = malloc(n * sizeof *r), *thm = malloc(n * sizeof *thm);
  if (!r || !thm) {
    free(r), free(thm);
    return;
  }
  /* the half cycles in the body's frame: the data and the model less the
   * fitted sensor offset and drift (an offset of 3e-4 rad left in moves the
   * zero crossings enough to fake a 24% T/4 asymmetry at 0.017 rad) */
  double *thd = malloc(n * sizeof *thd);
  if (!thd) {
    free(r), free(thm);
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    double sensor = m->used.offset + m->used.drift * rec->t[i];
    if (!isfinite(sensor)) sensor = 0;
    r[i] = wr_table_at(res, i, cr);
    thm[i] = wr_table_at(res, i, cm) - sensor;
    thd[i] = rec->theta[i] - sensor;
  }
  /* half-cycle asymmetry and amplitude trends */
  wr_series_summary sd, sm;
  wr_error e;
  double floor = fmax(0.01 * fabs(rec->theta0), 4 * rec->noise), th0 = fabs(rec->theta0);
  memset(&sd, 0, sizeof sd), memset(&sm, 0, sizeof sm);
  if (wr_series_impacts(rec->t, thd, rec->theta_dot, n, 0, floor, &sd, &e) == WR_OK &&
      wr_series_impacts(rec->t, thm, NULL, n, 0, floor, &sm, &e) == WR_OK) {
    double qp_pos = 0, qp_neg = 0, pk_pos = 0, pk_neg = 0, dq_pos = 0, dq_neg = 0;
    int np = 0, nn = 0;
    size_t nh = sd.n_half < sm.n_half ? sd.n_half : sm.n_half;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t k = 0; k < nh && k < WR_FIT_MAX_HALF; ++k) {
      double q = m->qp_err[k], a = fabs(sd.half[k].theta_peak);
      double pe = (fabs(sm.half[k].theta_peak) - a) / th0;
      if (sd.half[k].theta_peak > 0) qp_pos += q, pk_pos += pe, dq_pos += sd.half[k].quarter_period, ++np;
      else qp_neg += q, pk_neg += pe, dq_neg += sd.half[k].quarter_period, ++nn;
      sx += a, sy += q, sxx += a * a, sxy += a * q;
    }
    if (np && nn) {
      f->asym_qp = qp_pos / np - qp_neg / nn;
      f->asym_peak = pk_pos / np - pk_neg / nn;
      double mp = dq_pos / np, mn = dq_neg / nn;
      f->data_asym_qp = (mp - mn) / (0.5 * (mp + mn));
    }
    double amp = 0;
    for (size_t k = 0; k < sd.n_half; ++k) amp += fabs(sd.half[k].theta_peak);
    f->amp_mean = sd.n_half ? amp / (double)sd.n_half : th0;
    f->n_half = (int)sd.n_half;
    /* growth of ln(|peak_model| / |peak_data|) in time: a least-squares slope */
    {
      size_t np2 = sd.n_peaks < sm.n_peaks ? sd.n_peaks : sm.n_peaks;
      double ax = 0, ay = 0, axx = 0, axy = 0;
      int cnt = 0;
      for (size_t k = 0; k < np2; ++k) {
        double pd = fabs(sd.theta_peaks[k]), pm = fabs(sm.theta_peaks[k]), tk = sd.t_peaks[k];
        if (!(pd > floor && pm > floor)) continue;
        double y = log(pm / pd);
        ax += tk, ay += y, axx += tk * tk, axy += tk * y, ++cnt;
      }
      double dd = cnt * axx - ax * ax;
      f->decay_rate = cnt >= 3 && dd > 0 ? (cnt * axy - ax * ay) / dd : 0;
    }
    int kq = (int)nh;
    if (kq >= 3 && kq * sxx - sx * sx > 0) f->qp_trend = (kq * sxy - sx * sy) / (kq * sxx - sx * sx);
    size_t npk = sd.n_peaks < sm.n_peaks ? sd.n_peaks : sm.n_peaks, third = npk / 3;
    if (third >= 1) {
      double a = 0, b = 0;
      for (size_t k = 0; k < third; ++k) a += (fabs(sm.theta_peaks[k]) - fabs(sd.theta_peaks[k])) / th0;
      for (size_t k = npk - third; k < npk; ++k) b += (fabs(sm.theta_peaks[k]) - fabs(sd.theta_peaks[k])) / th0;
      f->decay_large = a / (double)third;
      f->decay_small = b / (double)third;
    }
  }
  /* mean and trend of the residual */
  double mean3 = 0, st = 0, sr = 0, stt = 0, str = 0, rss = 0;
  size_t i3 = 2 * n / 3;
  for (size_t i = 0; i < n; ++i) {
    double t = rec->t[i];
    st += t, sr += r[i], stt += t * t, str += t * r[i], rss += r[i] * r[i];
    if (i >= i3) mean3 += r[i];
  }
  f->mean_resid = mean3 / (double)(n - i3);
  double den = (double)n * stt - st * st;
  f->trend_resid = den > 0 ? ((double)n * str - st * sr) / den : 0;
  f->noise_ratio = rec->noise > 0 ? sqrt(rss / (double)n) / rec->noise : INFINITY;
  f->nrms_tendon = m->nrms_tendon;
  f->friction_demand = m->friction_demand;
  f->tendon_swing_ratio = f->tendon_release_diff = NAN;
  int ctd = wr_table_col(res, "tendon_data"), ctm = wr_table_col(res, "tendon_model");
  if (ctd >= 0 && ctm >= 0 && n > 0) {
    double dmin = INFINITY, dmax = -INFINITY, mmin = INFINITY, mmax = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
      double a = wr_table_at(res, i, ctd), b = wr_table_at(res, i, ctm);
      dmin = fmin(dmin, a), dmax = fmax(dmax, a), mmin = fmin(mmin, b), mmax = fmax(mmax, b);
    }
    if (mmax > mmin) f->tendon_swing_ratio = (dmax - dmin) / (mmax - mmin);
    f->tendon_release_diff = wr_table_at(res, 0, ctd) - wr_table_at(res, 0, ctm);
  }
  /* the residual's correlation time: the first zero of its autocorrelation */
  {
    double r0 = 0, mean = 0;
    for (size_t i = 0; i < n; ++i) mean += r[i];
    mean /= (double)n;
    for (size_t i = 0; i < n; ++i) r0 += (r[i] - mean) * (r[i] - mean);
    size_t lag = 1;
    for (; lag < n / 2; ++lag) {
      double c = 0;
      for (size_t i = 0; i + lag < n; ++i) c += (r[i] - mean) * (r[i + lag] - mean);
      if (!(c > 0)) break;
    }
    f->resid_corr_time = r0 > 0 ? (double)lag * rec->dt : 0;
  }
  /* residual spectrum above the rocking band: periodogram on the record's
   * Fourier grid from 4x the mean rocking frequency to Nyquist */
  double T = rec->t[n - 1] - rec->t[0], qp_mean = 0;
  for (size_t k = 0; k < sd.n_half; ++k) qp_mean += sd.half[k].quarter_period;
  qp_mean = sd.n_half ? qp_mean / (double)sd.n_half : T / 8;
  double f_rock = 1 / (4 * qp_mean), fmin = 4 * f_rock, fmax = 0.5 / rec->dt, df = 1 / T;
  int nf = (int)((fmax - fmin) / df);
  if (nf > 4) {
    double *p = malloc((size_t)nf * sizeof *p), *ps = malloc((size_t)nf * sizeof *ps);
    if (p && ps) {
      double best = 0, fbest = NAN;
      for (int k = 0; k < nf; ++k) {
        double fr = fmin + k * df, re = 0, im = 0;
        for (size_t i = 0; i < n; ++i) {
          double w = 2 * M_PI * fr * rec->t[i];
          re += r[i] * cos(w), im += r[i] * sin(w);
        }
        p[k] = ps[k] = re * re + im * im;
        if (p[k] > best) best = p[k], fbest = fr;
      }
      /* median power */
      for (int a = 1; a < nf; ++a) { /* insertion sort: nf is a few hundred */
        double v = ps[a];
        int b = a - 1;
        while (b >= 0 && ps[b] > v) ps[b + 1] = ps[b], --b;
        ps[b + 1] = v;
      }
      double med = ps[nf / 2];
      f->spec_freq = fbest;
      f->spec_ratio = med > 0 ? best / med : 0;
    }
    free(p), free(ps);
  }
  wr_series_summary_free(&sd);
  wr_series_summary_free(&sm);
  free(r), free(thm), free(thd);
}

/* the features of a fit's residual (one model run) */
static void residual_features(const wr_fit_result *fit, const wr_record *rec, int use_channels,
                              wr_residual_features *f, wr_error *err) {
  wr_table res;
  wr_fit_metrics m;
  wr_fit_evaluate(&fit->def, &fit->extra, rec, use_channels, &m, &res, err);
  features(rec, &res, &m, f);
  wr_table_free(&res);
}

/* BIC change for Gaussian errors of known level sigma (in units of J: the
 * callers pass j_floor, the J that the sensor noise of every channel J
 * weighs leaves): -2 ln L = n J^2 / sigma^2 + const, so
 * dBIC = n (J_a^2 - J_b^2) / sigma^2 + k ln n.  One pooled sigma: exact
 * when every channel's noise weighs alike in J, and conservative for a
 * change in theta alone where the LEDs' noise is most of J_noise (the bed's
 * free records: theta's weight falls ~19x against theta's sigma alone). */
static double dbic(double j_after, double j_before, double sigma, size_t n, int k) {
  return (double)n * (j_after * j_after - j_before * j_before) / (sigma * sigma) + k * log((double)n);
}

/* The second criterion: the BIC when the misfit is model discrepancy, not
 * sensor noise.  Its level is not known, so it is estimated from the
 * residual itself (Gaussian errors of unknown variance: n ln(J_a^2 / J_b^2)),
 * and a correlated residual holds fewer independent samples than the record:
 * n_eff = T / (2 tau_c), tau_c the first zero of the current model's residual
 * autocorrelation (white noise: tau_c = dt, n_eff = n / 2).  With the
 * known-noise BIC alone, an entry that removes 5% of a residual twenty times
 * the noise is "evidence" (the bed's scatter record: a right pad factor,
 * NRMS 0.0187 -> 0.0182, dBIC -16300); here it is -2.7 + ln n_eff.
 * The discrepancy is the misfit above the noise: J^2 less j_floor^2 (the
 * white sensor noise of every channel J weighs, and the model's own
 * numerical and discretisation error), which an effect cannot remove.
 * Without it the LED channels' noise, which is most of J on the bed's free
 * records (J 0.0035 against NRMS(theta) 0.0008 on the control), dilutes the
 * ratio: a pad factor that cut theta's misfit 0.0017 -> 0.0010 moved J by
 * 12%.  The excess is floored at a tenth of j_floor^2, the scale at which
 * J^2's own sampling error over a record of ~700 samples makes it
 * indistinguishable from the noise. */
static double dbic_disc(const wr_diagnosis *out, double j_after, double j_before, int k) {
  double ne = out->n_eff;
  if (!(ne >= 2) || !(j_before > 0) || isnan(j_after)) return NAN;
  if (!(j_after > 0)) return -INFINITY;
  double a2 = j_after * j_after, b2 = j_before * j_before;
  double f2 = out->j_floor * out->j_floor;
  if (f2 > 0) a2 = fmax(a2 - f2, 0.1 * f2), b2 = fmax(b2 - f2, 0.1 * f2);
  return ne * log(a2 / b2) + k * log(ne);
}

/* n_eff is at least the record's number of half cycles: a residual whose
 * slow part (the mean shift a lean leaves) puts the first zero of its
 * autocorrelation far out still carries one independent piece of the
 * misfit per half cycle, each with its own impact, peak and quarter period
 * (the bed's free inclination record: tau_c = 1.88 s, n_eff = 2, and a base
 * inclination cutting J 6x failed the test; with its 41 half cycles it
 * passes, while the scatter record's right pad factor, 5% off J, fails
 * either way) */
static void set_n_eff(wr_diagnosis *out, const wr_record *rec) {
  double T = rec->n > 1 ? rec->t[rec->n - 1] - rec->t[0] : 0;
  double tau = fmax(out->features.resid_corr_time, rec->dt);
  double ne = tau > 0 ? T / (2 * tau) : NAN;
  if (!(ne >= out->features.n_half)) ne = out->features.n_half;
  out->n_eff = fmax(2.0, fmin(ne, (double)rec->n));
}

/* RMS difference of theta between the definition at its tolerance and at a
 * tenth of it: the model's own numerical noise at the record's samples */
/* RMS difference of the model's theta at the record's samples between two
 * definitions (same nuisances); and of the tendon force into *tendon_diff
 * when asked (NaN without a tendon channel) */
static double theta_rms_diff(const wr_model_def *a_def, const wr_model_def *b_def, const wr_fit_extra *x,
                             const wr_record *rec, double *tendon_diff) {
  if (tendon_diff) *tendon_diff = NAN;
  wr_table a, b;
  wr_table_init(&a); /* b is not reached when a's run fails (an interrupt: freed below all the same) */
  wr_table_init(&b);
  wr_fit_metrics m;
  wr_error e;
  double out = NAN;
  if (wr_fit_evaluate(a_def, x, rec, 0, &m, &a, &e) == WR_OK && wr_fit_evaluate(b_def, x, rec, 0, &m, &b, &e) == WR_OK) {
    double ss = 0, st = 0;
    int c = wr_table_col(&a, "theta_model"), ct = tendon_diff ? wr_table_col(&a, "tendon_model") : -1;
    for (size_t i = 0; i < a.nrows && i < b.nrows; ++i) {
      double dd = wr_table_at(&a, i, c) - wr_table_at(&b, i, c);
      ss += dd * dd;
      if (ct >= 0) dd = wr_table_at(&a, i, ct) - wr_table_at(&b, i, ct), st += dd * dd;
    }
    out = a.nrows ? sqrt(ss / (double)a.nrows) : NAN;
    if (ct >= 0 && a.nrows) *tendon_diff = sqrt(st / (double)a.nrows);
  }
  wr_table_free(&a);
  wr_table_free(&b);
  return out;
}

/* RMS of the residual (record - model a) less its least-squares multiple of
 * d = theta_b - theta_a: what of the residual the direction of the model's
 * own discretisation error (b: twice the springs) cannot account for */
static double resid_beyond(const wr_model_def *a_def, const wr_model_def *b_def, const wr_fit_extra *x,
                           const wr_record *rec, double *along) {
  wr_table a, b;
  wr_table_init(&a); /* b is not reached when a's run fails (an interrupt: freed below all the same) */
  wr_table_init(&b);
  wr_fit_metrics m;
  wr_error e;
  double out = NAN;
  if (wr_fit_evaluate(a_def, x, rec, 0, &m, &a, &e) == WR_OK && wr_fit_evaluate(b_def, x, rec, 0, &m, &b, &e) == WR_OK) {
    int c = wr_table_col(&a, "theta_model"), cr = wr_table_col(&a, "residual");
    double rd = 0, dd = 0, rr = 0;
    size_t n = a.nrows < b.nrows ? a.nrows : b.nrows;
    for (size_t i = 0; i < n; ++i) {
      double d = wr_table_at(&b, i, c) - wr_table_at(&a, i, c), r = wr_table_at(&a, i, cr);
      rd += r * d;
      dd += d * d;
      rr += r * r;
    }
    double ss = dd > 0 ? rr - rd * rd / dd : rr;
    out = n ? sqrt(fmax(ss, 0.0) / (double)n) : NAN;
    if (along) *along = n ? sqrt(fmax(rr - ss, 0.0) / (double)n) : NAN;
  }
  wr_table_free(&a);
  wr_table_free(&b);
  return out;
}

/* the model's own numerical noise: theta at its tolerances vs a tenth of them */
static double numerical_noise(const wr_model_def *d, const wr_fit_extra *x, const wr_record *rec) {
  wr_model_def fine = *d;
  fine.solver.rtol = d->solver.rtol / 10;
  fine.solver.atol_angle = d->solver.atol_angle / 10;
  return theta_rms_diff(d, &fine, x, rec, NULL);
}

static const char *law_name(int law) {
  return law == WR_DASHPOT_KELVIN_VOIGT ? "Kelvin-Voigt" : (law == WR_DASHPOT_HUNT_CROSSLEY ? "Hunt-Crossley" : "none");
}

/* ---- the loop's state ------------------------------------------------------------------- */
#define DIAG_MAX_BASINS 3
typedef struct diag {
  const wr_model_def *def0; /* the case as declared */
  const wr_record *rec;
  wr_diagnose_opts o;
  wr_diagnosis *out;
  wr_fit_spec base;         /* the declared fit's parameters, bounds from the declared case */
  unsigned base_profile;    /* the nuisances profiled in every fit */
  double t0_lo, t0_hi;
  unsigned char *mask[2];   /* the two folds of the held-out check */
  wr_record fold[2];
  wr_fit_result alt;        /* the declared fit with the other pad law (have_alt) */
  int have_alt;
  double alt_floor;         /* that law's best J without an effect (other_law_floor) */
  /* the pad's basins by law (window_scan): modulus and damping ratio */
  double basin[3][DIAG_MAX_BASINS][2];
  int nbasin[3];
  pthread_mutex_t lock;     /* progress lines and the screening queue */
} diag;

static void say(diag *g, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(diag *g, const char *fmt, ...) {
  if (!g->o.progress) return;
  char line[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  pthread_mutex_lock(&g->lock);
  g->o.progress(g->o.progress_ctx, line);
  pthread_mutex_unlock(&g->lock);
}

/* bounds of a parameter: always around the declared case's value, so that
 * a fit started from a fitted definition searches the same box */
static void spec_add(diag *g, wr_fit_spec *s, wr_param_id id) {
  for (int k = 0; k < s->np; ++k)
    if (s->ids[k] == id) return;
  if (s->np >= WR_FIT_MAX_PARAMS) return;
  double lo, hi;
  wr_param_bounds(g->def0, g->rec, id, &lo, &hi);
  s->ids[s->np] = id, s->lo[s->np] = lo, s->hi[s->np] = hi;
  s->np++;
}

/* the parameters of a fit, in the box it searched (an entry's start may
 * narrow its box: friction's around the friction demand) */
static void spec_from_fit(diag *g, wr_fit_spec *s, const wr_fit_result *fit) {
  for (int k = 0; k < fit->np; ++k) {
    spec_add(g, s, fit->ids[k]);
    int q = s->np - 1;
    if (s->ids[q] != fit->ids[k]) continue;
    if (isfinite(fit->lo[k]) && isfinite(fit->hi[k]) && fit->hi[k] > fit->lo[k]) s->lo[q] = fit->lo[k], s->hi[q] = fit->hi[k];
  }
}

static int spec_index(const wr_fit_spec *s, wr_param_id id) {
  for (int k = 0; k < s->np; ++k)
    if (s->ids[k] == id) return k;
  return -1;
}

static void spec_starts_nan(wr_fit_spec *s) {
  for (int q = 0; q < WR_FIT_MAX_STARTS; ++q)
    for (int k = 0; k < WR_FIT_MAX_PARAMS; ++k) s->starts[q][k] = NAN;
  for (int q = 0; q < WR_FIT_MAX_STARTS; ++q) s->start_group[q] = 0;
  s->n_starts = 0;
}

static wr_status fit_counted(diag *g, const wr_model_def *d, const wr_fit_extra *x, const wr_record *rec,
                             const wr_fit_spec *s, wr_fit_result *r, int *runs, wr_error *err) {
  wr_fit_spec sf = *s;
  sf.release_fixed_point = g->o.release_fixed_point;
  wr_status st = wr_fit(d, x, rec, &sf, r, err);
  if (st == WR_OK) {
    __atomic_fetch_add(&g->out->runs, r->runs, __ATOMIC_RELAXED); /* screening runs in threads */
    if (runs) *runs += r->runs;
  }
  return st;
}

/* ---- 0. the pad's basins ------------------------------------------------------------------ */
/* J over the pad's modulus and damping has several narrow basins on a whole
 * record: the phase of the late half cycles wraps, and the loss per impact
 * is not monotonic in the damping ratio (Kelvin-Voigt: under- and
 * overdamped branches).  Measured on the bed's drift record (N = 16, the
 * nuisances profiled): local searches from the declared case end at NRMS
 * 0.0036 (declared fit), 0.0042 (Kelvin-Voigt from 5% damping) or 0.0211
 * (Hunt-Crossley), from 80% damping at 0.0010, and a coarse grid of the
 * plane has J from 0.0012 to 0.05 between neighbours.  On the record's first
 * third the phase cannot wrap and the basins are wide: local searches there
 * from a ladder of damping ratios (one run each at the declared modulus and
 * a tenth of it, then searches from the best distinct ones) give starts from
 * which a search on the whole record reaches NRMS 0.0007-0.0013 there.
 * These basins are starts of the declared fit, of each entry's screening
 * (as further bases) and of the refinement with the other law. */
/* the record's first third in time (the window scan and the screening's
 * window stage); 0 when it is too short to fit on */
static int first_third(const diag *g, wr_record *w) {
  *w = *g->rec;
  if (w->n < 48) return 0;
  double tcut = w->t[0] + (w->t[w->n - 1] - w->t[0]) / 3;
  size_t nw = 0;
  while (nw < w->n && w->t[nw] <= tcut) ++nw;
  if (nw < 16) return 0;
  w->n = nw;
  return 1;
}

static void window_scan(diag *g, wr_dashpot_law law) {
  g->nbasin[law] = 0;
  int km = spec_index(&g->base, WR_PAR_PAD_MODULUS), kz = spec_index(&g->base, WR_PAR_PAD_DAMPING);
  wr_record w;
  if (km < 0 || kz < 0 || law == WR_DASHPOT_NONE || !first_third(g, &w)) return;
  wr_model_def d = *g->def0;
  d.pad.law = law, d.pad.hc_alpha = 0;
  if (g->o.springs_auto) d.pad.n_springs = 16;
  static const double ladder[] = {0.03, 0.05, 0.08, 0.13, 0.2, 0.33, 0.53, 0.85, 1.4, 2.2, 3.5, 5.0};
  enum { NL = sizeof ladder / sizeof ladder[0], NS = 2 * NL };
  double sj[NS], se[NS], sz[NS];
  int ns = 0;
  for (int m = 0; m < 2; ++m)
    for (int l = 0; l < NL; ++l) {
      wr_model_def ds = d;
      ds.pad.modulus = m ? g->def0->pad.modulus / 10 : g->def0->pad.modulus;
      ds.pad.damping_ratio = ladder[l];
      if (ds.pad.damping_ratio < g->base.lo[kz] || ds.pad.damping_ratio > g->base.hi[kz]) continue;
      wr_fit_spec s = g->base;
      spec_starts_nan(&s);
      s.n_local = -1; /* the start's own J only */
      wr_fit_result r;
      wr_error e2;
      se[ns] = ds.pad.modulus, sz[ns] = ds.pad.damping_ratio, sj[ns] = INFINITY;
      if (fit_counted(g, &ds, NULL, &w, &s, &r, NULL, &e2) == WR_OK) sj[ns] = r.before.objective;
      ++ns;
    }
  /* searches from the best start of each damping band (light <= 0.13,
   * moderate 0.2-0.85, heavy >= 1.4: the pad's basins lie apart in damping),
   * the bands in the order of their best J, kept when they end apart from
   * the basins found (20% in modulus, 10% in damping).  Before, the 3 best
   * starts overall (one within 1.5x in damping of one taken skipped): a
   * small change of J (an experiment that profiled each LED's zero, not
   * kept) ranked three heavy starts first on test_diagnose's control, and
   * its light basin (the truth: Hunt-Crossley 0.05) was not searched */
  static const double band_hi[DIAG_MAX_BASINS] = {0.15, 1.0, INFINITY};
  int best[DIAG_MAX_BASINS];
  for (int b = 0; b < DIAG_MAX_BASINS; ++b) {
    best[b] = -1;
    double lo = b ? band_hi[b - 1] : 0;
    for (int q = 0; q < ns; ++q)
      if (isfinite(sj[q]) && sj[q] < 10 && sz[q] > lo && sz[q] <= band_hi[b] && (best[b] < 0 || sj[q] < sj[best[b]]))
        best[b] = q; /* (J = 10: a failed or overturned run, not a start) */
  }
  for (int b = 0; b < DIAG_MAX_BASINS; ++b) {
    int pick = -1, pb = -1;
    for (int c = 0; c < DIAG_MAX_BASINS; ++c)
      if (best[c] >= 0 && (pick < 0 || sj[best[c]] < sj[pick])) pick = best[c], pb = c;
    if (pick < 0) break;
    best[pb] = -1;
    wr_model_def ds = d;
    ds.pad.modulus = se[pick], ds.pad.damping_ratio = sz[pick];
    wr_fit_spec s = g->base;
    spec_starts_nan(&s);
    wr_fit_result r;
    wr_error e2;
    if (fit_counted(g, &ds, NULL, &w, &s, &r, NULL, &e2) != WR_OK) continue;
    double em = wr_param_get(&r.def, NULL, WR_PAR_PAD_MODULUS), ez = wr_param_get(&r.def, NULL, WR_PAR_PAD_DAMPING);
    int dup = 0;
    for (int o = 0; o < g->nbasin[law]; ++o)
      if (fabs(log(g->basin[law][o][0] / em)) < log(1.2) && fabs(log(g->basin[law][o][1] / ez)) < log(1.1)) dup = 1;
    if (dup) continue;
    g->basin[law][g->nbasin[law]][0] = em, g->basin[law][g->nbasin[law]][1] = ez;
    g->nbasin[law]++;
    say(g, "%s pad on the record's first third: a basin at modulus %.4g, damping %.3g (J %.4f, from damping %.3g)",
        law_name(law), em, ez, r.after.objective, sz[pick]);
  }
}

/* a start row of s at basin b of the pad law (modulus at column km, damping
 * at kz; the row's other columns NaN: the definition's values), in start
 * group grp; NULL when s has no room for it (keep `keep` rows free) */
static double *basin_start(const diag *g, wr_fit_spec *s, int law, int b, int km, int kz, int grp, int keep) {
  if (s->n_starts + keep >= WR_FIT_MAX_STARTS) return NULL;
  s->start_group[s->n_starts] = grp;
  double *x = s->starts[s->n_starts++];
  x[km] = g->basin[law][b][0], x[kz] = g->basin[law][b][1];
  return x;
}

/* The damping profile at the declared modulus on the whole record: the
 * start points of a fine ladder of damping levels (17.5% apart, 0.03 to
 * 4.5), the best a further start of the declared fit with a search of its
 * own.  The misfit can lie in a valley too narrow in damping for the window
 * scan's ladder (the blind controlled-rocking control of seed 20261225,
 * Kelvin-Voigt zeta 0.647: ~0.1 wide at twice its floor, along zeta ~
 * E^(-1/4), with local minima on its floor; the declared fit from the first
 * third's basin stopped at 10976 ksi, NRMS 0.0066, and a plain fit from
 * 6000 ksi, 0.647 ends at 5716 ksi, 0.643, NRMS 0.0025: docs/measured.md,
 * eighteenth session). */
static void damping_profile(diag *g, const wr_model_def *d, wr_fit_spec *sl, int km, int kz) {
  if (sl->n_starts >= WR_FIT_MAX_STARTS) return;
  wr_fit_spec s = g->base;
  spec_starts_nan(&s);
  for (double z = 0.03; s.n_starts < WR_FIT_MAX_STARTS && z <= 5.0; z *= 1.175) {
    if (z < s.lo[kz] || z > s.hi[kz]) continue;
    s.starts[s.n_starts][km] = g->def0->pad.modulus;
    s.starts[s.n_starts++][kz] = z;
  }
  if (!s.n_starts) return;
  s.n_local = -1; /* the start points' own J only */
  wr_fit_result r;
  wr_error e2;
  if (fit_counted(g, d, NULL, g->rec, &s, &r, NULL, &e2) != WR_OK) return;
  double z = wr_param_get(&r.def, NULL, WR_PAR_PAD_DAMPING);
  say(g, "%s pad, damping profile at the declared modulus: best at damping %.3g (J %.4f, %d runs)", law_name(d->pad.law),
      z, r.after.objective, r.runs);
  sl->start_group[sl->n_starts] = 1 + DIAG_MAX_BASINS;
  sl->starts[sl->n_starts][km] = g->def0->pad.modulus;
  sl->starts[sl->n_starts++][kz] = z;
  sl->n_local++;
}

/* ---- 1. the declared model ---------------------------------------------------------------- */
/* The declared model's parameters (`base`, by default the pad's modulus and
 * damping and the release time, plus the sensor offset when the record ends
 * still rocking), fitted with each pad damping law (a test does not know the
 * pad's law, and the level may be several times critical), from the declared
 * values and from a ten times softer pad and a heavily damped one; the better
 * law is kept.  Then the spring count: doubled from 16 while the model's
 * theta moves by more than the sensor noise from N to 2N springs. */
static wr_status declared_fit(diag *g, wr_error *err) {
  wr_diagnosis *out = g->out;
  double t_start = now_s();
  int r0 = out->runs;
  wr_model_def d = *g->def0;
  if (g->o.springs_auto) d.pad.n_springs = 16;
  wr_fit_spec s = g->base;
  spec_starts_nan(&s);
  int km = spec_index(&s, WR_PAR_PAD_MODULUS), kz = spec_index(&s, WR_PAR_PAD_DAMPING);
  if (km >= 0) s.starts[s.n_starts++][km] = g->def0->pad.modulus / 10;
  if (kz >= 0) s.starts[s.n_starts++][kz] = 0.5;
  if (km >= 0 && kz >= 0) {
    s.starts[s.n_starts][km] = g->def0->pad.modulus / 10;
    s.starts[s.n_starts++][kz] = 0.5;
  }
  s.n_local = 2; /* from the declared values and from the best other start */
  const wr_dashpot_law laws[2] = {WR_DASHPOT_HUNT_CROSSLEY, WR_DASHPOT_KELVIN_VOIGT};
  int nlaws = g->o.try_laws && g->def0->pad.law != WR_DASHPOT_NONE ? 2 : 1;
  int have = 0;
  for (int l = 0; l < 3; ++l) out->law_j[l] = NAN;
  for (int l = 0; l < nlaws; ++l) {
    wr_model_def dl = d;
    if (nlaws == 2) dl.pad.law = laws[l], dl.pad.hc_alpha = 0;
    /* the basins of the record's first third, searched from as well */
    wr_fit_spec sl = s;
    if (km >= 0 && kz >= 0 && g->o.window_scan) {
      window_scan(g, dl.pad.law);
      for (int b = 0; b < g->nbasin[dl.pad.law]; ++b) basin_start(g, &sl, dl.pad.law, b, km, kz, 1 + b, 0);
      sl.n_local = 2 + g->nbasin[dl.pad.law];
    }
    if (km >= 0 && kz >= 0 && g->o.damping_profile) damping_profile(g, &dl, &sl, km, kz);
    wr_fit_result r;
    wr_error e2;
    wr_status st = fit_counted(g, &dl, NULL, g->rec, &sl, &r, NULL, have ? &e2 : err);
    if (st != WR_OK) {
      if (!have && l + 1 == nlaws) return st;
      continue;
    }
    out->law_j[dl.pad.law] = r.after.objective;
    say(g, "declared fit, %s pad: NRMS %.4f (%d runs)", law_name(dl.pad.law),
        r.after.nrms_theta, r.runs);
    if (!have || r.after.objective < out->declared.after.objective) {
      if (have) g->alt = out->declared, g->have_alt = 1;
      out->declared = r, have = 1;
    } else {
      g->alt = r, g->have_alt = 1;
    }
  }
  if (!have) return wr_error_set(err, WR_ERR_SOLVER, "", NAN, "the declared fit failed");
  out->law = out->declared.def.pad.law;
  /* the spring count: doubled while theta moves by more than the sensor
   * noise from N to 2N, and by clearly more than the model's own
   * numerical noise (the change at a tenth of the tolerances): beyond that
   * the difference is the chaotic sensitivity of the impacts, not the
   * discretisation */
  out->springs = out->declared.def.pad.n_springs;
  out->discretisation_noise = NAN;
  out->tendon_disc = NAN;
  out->numerical_noise = numerical_noise(&out->declared.def, &out->declared.extra, g->rec);
  out->runs += 2;
  double prev = INFINITY;
  for (;;) {
    wr_model_def fine = out->declared.def;
    fine.pad.n_springs = 2 * out->springs;
    double diff = theta_rms_diff(&out->declared.def, &fine, &out->declared.extra, g->rec, &out->tendon_disc);
    out->runs += 2;
    out->discretisation_noise = diff;
    double floor_n = fmax(g->rec->noise, 1.5 * (isfinite(out->numerical_noise) ? out->numerical_noise : 0));
    if (!g->o.springs_auto || !(diff > floor_n) || !(diff < 0.7 * prev) || out->springs >= 64) break;
    prev = diff;
    out->springs *= 2;
    say(g, "N = %d springs: theta moves by %.2g rad at 2N (sensor noise %.2g): N = %d", out->springs / 2, diff,
        g->rec->noise, out->springs);
    wr_model_def dn = out->declared.def;
    dn.pad.n_springs = out->springs;
    wr_fit_spec sn = g->base;
    sn.max_evals = 10 + 4 * sn.np;
    wr_fit_result r;
    wr_error e3;
    if (fit_counted(g, &dn, &out->declared.extra, g->rec, &sn, &r, NULL, &e3) != WR_OK) break;
    for (int k = 0; k < r.np; ++k) r.start[k] = out->declared.start[k];
    r.before = out->declared.before;
    out->declared = r;
  }
  {
    wr_model_def fine = out->declared.def;
    fine.pad.n_springs = 2 * out->springs;
    out->resid_beyond_disc = resid_beyond(&out->declared.def, &fine, &out->declared.extra, g->rec,
                                          &out->resid_along_disc);
    out->runs += 2;
    say(g, "residual %.3g rad RMS: %.3g along the model's N -> 2N change (%.3g rad), %.3g off it",
        hypot(out->resid_along_disc, out->resid_beyond_disc),
        out->resid_along_disc, out->discretisation_noise, out->resid_beyond_disc);
  }
  out->base_runs = out->runs - r0;
  out->base_seconds = now_s() - t_start;
  return WR_OK;
}

/* ---- 3. one catalogue entry, screened --------------------------------------------------------- */
/* The window stage of an entry its evidence points to: the entry's start
 * points (evidence x bases x the pad's basins) fitted on the record's first
 * third, local searches from the 3 best of different bases, and the best
 * result a further start of the whole-record search (searched from, as the
 * plain fit's start is).  The effect and the pad trade off less there: on
 * the bed's controlled-rocking inclination record (N = 16) every
 * whole-record start point was worse than the declared fit (the pad had
 * moved to 11300 ksi to mimic the tilt) and the search ended at beta 0.0046
 * (-43%, NRMS 0.0043); on the first third, from the basin at 9500 ksi and
 * beta alpha/10, the search reached 5850 ksi, 0.80, beta 0.0089 (window
 * NRMS 0.0009 against 0.0030 from the best start point's own basin), and
 * the whole record from there beta 0.0085 (+7%), NRMS 0.0026. */
static void window_stage(diag *g, const wr_model_def *d, const wr_fit_result *cur, wr_fit_spec *s, int *runs) {
  wr_record w;
  if (s->n_starts >= WR_FIT_MAX_STARTS || !first_third(g, &w)) return;
  wr_fit_spec sw = *s;
  for (int q = 0; q < sw.n_starts; ++q)
    if (sw.start_group[q] < 0) sw.start_group[q] = 0; /* no forced start on the window */
  sw.n_local = 3;
  sw.forced_max_evals = 0;
  wr_fit_result rw;
  wr_error e2;
  if (fit_counted(g, d, &cur->extra, &w, &sw, &rw, runs, &e2) != WR_OK) return;
  s->start_group[s->n_starts] = -1;
  double *x = s->starts[s->n_starts++];
  for (int k = 0; k < s->np; ++k)
    if (!wr_param_profile_bit(s->ids[k])) x[k] = wr_param_get(&rw.def, &rw.extra, s->ids[k]);
  s->n_local++;
}

/* a trial whose fit could not be run: not applicable, the reason in its evidence */
static void trial_failed(wr_effect_trial *tr, const char *what, const char *why) {
  size_t l = strlen(tr->evidence);
  snprintf(tr->evidence + l, sizeof tr->evidence - l, "%s%.80s", what, why);
  tr->j_after = tr->j_before, tr->error_after = tr->error_before, tr->dbic = 0, tr->dbic_disc = 0;
  tr->applicable = 0;
}

/* The form of an entry of several whose best start point fits best: each
 * form put into the current definition and the spec's start points run in
 * it (no local search).  *d gets the form, tr->form its index; for a probe
 * the chosen form's run is the probe's result (*fit_out, returns 1).
 * Returns 0 when the search is still to run, -1 when no form could run. */
static int pick_form(diag *g, const wr_effect_entry *en, const wr_fit_result *cur, const wr_fit_spec *s, int probe,
                     wr_effect_trial *tr, wr_model_def *d, wr_fit_result *fit_out, wr_error *err) {
  int fitted = 0, have_fit = 0;
  double jbest = INFINITY;
  for (int k = 0; k < en->n_forms && k < WR_EFFECT_MAX_FORMS; ++k) {
    wr_model_def dk = cur->def;
    en->form(&dk, k);
    wr_fit_spec sp = *s;
    sp.n_local = -1;
    wr_fit_result pr;
    if (fit_counted(g, &dk, &cur->extra, g->rec, &sp, &pr, &tr->runs, err) != WR_OK) continue;
    say(g, "round %d: %-38s in form %d (%s), %s pad: best start NRMS %.4f", tr->round, en->name, k,
        en->form_names[k], law_name(dk.pad.law), pr.after.nrms_theta);
    if (!fitted++ || pr.after.objective < jbest) {
      jbest = pr.after.objective, tr->form = k, *d = dk;
      if (probe) *fit_out = pr, have_fit = 1;
    }
  }
  return fitted ? have_fit : -1;
}

static void screen_from(diag *g, int e, wr_effect_trial *tr, const wr_fit_result *cur, const wr_param_id *kept_ids,
                        int nkept, int round, int probe, wr_fit_result *fit_out);

/* tr holds entry e's first-stage probe of this round, and this call is its search */
static int probes_search(const wr_effect_trial *tr, int e, int round, int probe) {
  return !probe && tr->runs > 0 && !tr->searched && tr->effect == e && tr->round == round;
}

/* The other law's best J without an effect at three of the bases the
 * probes start from: its declared fit, the modulus as declared with the
 * rest as fitted, and the base all as declared (an effect's start that only
 * moves the base is no evidence for the effect).  The probes' starts at
 * that law's first-third basins are not among them: its declared fit was
 * searched from those. */
static void other_law_floor(diag *g) {
  g->alt_floor = NAN;
  if (!g->have_alt) return;
  g->alt.def.pad.n_springs = g->out->springs; /* the spring count chosen with the declared law */
  wr_fit_spec s = g->base;
  spec_starts_nan(&s);
  int km = spec_index(&s, WR_PAR_PAD_MODULUS);
  for (int v = 0; v < 3; ++v) { /* (a row of NaN: as fitted) */
    double *x = s.starts[s.n_starts++];
    for (int k = 0; v && k < g->base.np; ++k) {
      wr_param_id id = g->base.ids[k];
      if (!wr_param_profile_bit(id) && (v == 2 || k == km)) x[k] = wr_param_get(g->def0, NULL, id);
    }
  }
  s.n_local = -1;
  wr_fit_result r;
  wr_error e2;
  if (fit_counted(g, &g->alt.def, &g->alt.extra, g->rec, &s, &r, NULL, &e2) != WR_OK) return;
  g->alt_floor = r.after.objective;
  say(g, "the %s pad without an effect: J %.5f at the best of its declared fit, the declared modulus and the "
      "declared base (its declared fit: %.5f at the declared fit's N)",
      law_name(g->alt.def.pad.law), g->alt_floor, g->alt.after.objective);
}

/* The first round's probe of an entry again with the pad law the declared
 * fit did not choose, from that law's declared fit (g->alt): the law was
 * chosen without the effect, and the chosen one may be the law that mimics
 * it (the blind MFRM record of seed 20261225: Hunt-Crossley at five times
 * critical, J 0.046, where the dissipation-while-falling starts moved
 * nothing; the Kelvin-Voigt pad, which cannot mimic it, fitted J 0.178
 * without it).  When the effect's best start cuts that law's J below half
 * of what its base alone reaches (alt_floor), and by more than in the
 * chosen law, its evidence points to it: it is searched (in the chosen
 * law: screen) and, among the best, refined with both laws. */
static void other_law_probe(diag *g, int e, wr_effect_trial *tr, const wr_fit_result *cur, const wr_param_id *kept_ids,
                            int nkept, int round) {
  if (!(g->have_alt && g->o.try_laws && round == 1 && nkept == 0 && tr->applicable && isfinite(g->alt_floor) &&
        g->alt.def.pad.law != cur->def.pad.law))
    return;
  wr_effect_trial ta;
  memset(&ta, 0, sizeof ta);
  wr_fit_result fa;
  screen_from(g, e, &ta, &g->alt, kept_ids, nkept, round, 1, &fa);
  tr->runs += ta.runs;
  if (!ta.applicable) return;
  double r_alt = ta.j_after / g->alt_floor, r_cur = tr->j_after / tr->j_before;
  int points = r_alt < 0.5 && r_alt < r_cur;
  say(g, "round %d: %-38s with the %s pad too: best start J %.5f against %.5f without it (%.2f; %.2f with the "
      "%s pad)%s", round, wr_effect_name(e), law_name(g->alt.def.pad.law), ta.j_after, g->alt_floor, r_alt, r_cur,
      law_name(cur->def.pad.law), !points ? "" : tr->points ? ": points to it (its evidence does too)" : ": points to it");
  if (!points) return;
  tr->points = 1, tr->other_law = 1;
  size_t l = strlen(tr->evidence);
  snprintf(tr->evidence + l, sizeof tr->evidence - l, "; with the %s pad its start cuts J %.4f -> %.4f",
           law_name(g->alt.def.pad.law), g->alt_floor, ta.j_after);
}

static void screen(diag *g, int e, wr_effect_trial *tr, const wr_fit_result *cur, const wr_param_id *kept_ids,
                   int nkept, int round, int probe, wr_fit_result *fit_out) {
  /* The search of an entry whose probe with the other law pointed to it
   * stays in the current law: the refinement tries the other law from the
   * effect's fit (the blind MFRM record: searched from the Kelvin-Voigt
   * pad's declared fit, 18 evaluations a local search left it at NRMS
   * 0.0214; searched with Hunt-Crossley, 0.0109, and refined with
   * Kelvin-Voigt, 0.0020). */
  char ol[160] = "";
  int other = probes_search(tr, e, round, probe) && tr->other_law;
  const char *w = other ? strstr(tr->evidence, "; with the ") : NULL;
  if (w) snprintf(ol, sizeof ol, "%s", w);
  screen_from(g, e, tr, cur, kept_ids, nkept, round, probe, fit_out);
  if (other && tr->applicable) {
    tr->other_law = 1, tr->points = 1;
    size_t l = strlen(tr->evidence);
    snprintf(tr->evidence + l, sizeof tr->evidence - l, "%s", ol);
  }
  if (probe) other_law_probe(g, e, tr, cur, kept_ids, nkept, round);
}

/* The entry's parameters with the physical base parameters and the kept
 * effects, fitted jointly on the whole record (the nuisances profiled),
 * from the entry's evidence starts, each with the base at the current fit's
 * values and at the declared case's (the declared fit may have bent them to
 * mimic the missing effect), then a local search from the best.  cur is
 * the current fit, or in the other-law probe that law's declared fit. */
static void screen_from(diag *g, int e, wr_effect_trial *tr, const wr_fit_result *cur, const wr_param_id *kept_ids,
                        int nkept, int round, int probe, wr_fit_result *fit_out) {
  wr_diagnosis *out = g->out;
  const wr_effect_entry *en = wr_effect_entry_get(e);
  int runs0 = probe ? 0 : tr->runs; /* the probe's runs, when this is its search */
  /* the form the probe chose, when this is its search (the same starts) */
  int probed_form = probes_search(tr, e, round, probe) ? tr->form : -1;
  memset(tr, 0, sizeof *tr);
  tr->runs = runs0;
  tr->searched = !probe;
  tr->effect = e;
  tr->applicable = 1;
  tr->round = round;
  tr->points = en->evidence(&out->features, tr->evidence, sizeof tr->evidence) != 0;
  tr->np = en->np;
  for (int k = 0; k < en->np; ++k) tr->ids[k] = en->ids[k];
  wr_fit_spec s;
  memset(&s, 0, sizeof s);
  s.use_channels = g->o.use_channels;
  for (int k = 0; k < g->base.np; ++k) spec_add(g, &s, g->base.ids[k]);
  for (int k = 0; k < nkept; ++k) spec_add(g, &s, kept_ids[k]);
  wr_effect_start es;
  wr_effect_start_nan(&es, en->np);
  if (en->start) en->start(g->def0, g->rec, &out->features, &es);
  for (int k = 0; k < en->np; ++k) {
    spec_add(g, &s, en->ids[k]);
    int q = spec_index(&s, en->ids[k]);
    if (q >= 0 && isfinite(es.lo[k])) s.lo[q] = es.lo[k];
    if (q >= 0 && isfinite(es.hi[k])) s.hi[q] = es.hi[k];
  }
  spec_starts_nan(&s);
  int nphys = 0, nmod = 0;
  for (int k = 0; k < g->base.np; ++k) {
    nphys += !wr_param_profile_bit(g->base.ids[k]);
    nmod += g->base.ids[k] == WR_PAR_PAD_MODULUS;
  }
  /* each evidence start with the base (1) as fitted, (2) with the modulus at
   * its declared value and the rest as fitted (the damping level is not
   * known in a test: a declared one may be a poor start), (3) all at the
   * declared values */
  int nvar = nmod ? 3 : (nphys ? 2 : 1);
  for (int p = 0; p < es.n && s.n_starts + nvar + 1 <= WR_FIT_MAX_STARTS; ++p) {
    for (int base_at = 0; base_at < nvar; ++base_at) {
      s.start_group[s.n_starts] = 1 + base_at; /* the local searches start from different bases */
      double *x = s.starts[s.n_starts++];
      for (int k = 0; k < en->np; ++k) x[spec_index(&s, en->ids[k])] = es.x[p][k];
      int all = base_at == 2 || (base_at == 1 && !nmod);
      for (int k = 0; base_at && k < g->base.np; ++k) {
        wr_param_id id = g->base.ids[k];
        if (!wr_param_profile_bit(id) && (all || id == WR_PAR_PAD_MODULUS))
          x[spec_index(&s, id)] = wr_param_get(g->def0, NULL, id);
      }
    }
  }
  /* each evidence start with the base at each of the pad's basins for the
   * current law (window_scan): the declared fit chose its basin without the
   * effect, and another may be the effect's (the bed's drift record) */
  int law = cur->def.pad.law, nb = law >= 0 && law < 3 ? g->nbasin[law] : 0;
  int skm = spec_index(&s, WR_PAR_PAD_MODULUS), skz = spec_index(&s, WR_PAR_PAD_DAMPING);
  if (skm < 0 || skz < 0) nb = 0;
  for (int p = 0; p < (es.n > 0 ? (es.n < 2 ? es.n : 2) : 1) && nb; ++p) /* the two first evidence starts */
    for (int b = 0; b < nb; ++b) { /* one row kept for the plain fit's start */
      double *x = basin_start(g, &s, law, b, skm, skz, 4 + b, 1);
      for (int k = 0; x && k < en->np && p < es.n; ++k) x[spec_index(&s, en->ids[k])] = es.x[p][k];
    }
  if (nphys && s.n_starts < WR_FIT_MAX_STARTS) {
    /* where a plain fit with this effect free starts: the declared base, the
     * effect at its declared value, so that screening is never worse than it */
    s.start_group[s.n_starts] = -1; /* always searched from: what a plain fit does */
    double *x = s.starts[s.n_starts++];
    for (int k = 0; k < g->base.np; ++k)
      if (!wr_param_profile_bit(g->base.ids[k])) x[spec_index(&s, g->base.ids[k])] = wr_param_get(g->def0, NULL, g->base.ids[k]);
  }
  int nsearch = 0;
  for (int k = 0; k < s.np; ++k) nsearch += !wr_param_profile_bit(s.ids[k]);
  /* local searches from the best start, from the plain fit's start (so that the screening is
   * never worse than a plain fit with this effect free) and, for a frequency and its
   * damping (more basins), from the best start of another base */
  s.n_local = probe ? -1 : (en->np > 1 ? 3 : 2) + (nb > 0);
  s.max_evals = g->o.max_evals > 0 ? g->o.max_evals : 6 + 4 * nsearch;
  s.forced_max_evals = 20 + 12 * nsearch; /* the plain fit's own budget (fit.h) */
  /* The search runs the probe's start points again (10-25 runs an entry):
   * a run's J depends on the fit's history (the release follows the best
   * sensor offset so far), and reusing the probe's J instead moved the
   * README's inclination record from NRMS 0.0008 to 0.0046 (0582995,
   * reverted). */
  wr_error e2;
  tr->j_before = cur->after.objective;
  tr->error_before = cur->after.nrms_theta;
  /* the entry's form: with several, the one whose best start fits best */
  wr_model_def dform = cur->def;
  int have_fit = 0;
  if (en->n_forms > 1) {
    if (probed_form >= 0 && probed_form < en->n_forms) {
      tr->form = probed_form;
      en->form(&dform, probed_form);
    } else if ((have_fit = pick_form(g, en, cur, &s, probe, tr, &dform, fit_out, &e2)) < 0) {
      trial_failed(tr, "; refit failed in every form: ", e2.message);
      return;
    }
    size_t l = strlen(tr->evidence);
    snprintf(tr->evidence + l, sizeof tr->evidence - l, "; form: %s", en->form_names[tr->form]);
  }
  if (!probe && tr->points && nb > 0 && g->o.window_stage) window_stage(g, &dform, cur, &s, &tr->runs);
  if (!have_fit && fit_counted(g, &dform, &cur->extra, g->rec, &s, fit_out, &tr->runs, &e2) != WR_OK) {
    trial_failed(tr, "; refit failed: ", e2.message);
    return;
  }
  tr->j_after = fit_out->after.objective;
  tr->error_after = fit_out->after.nrms_theta;
  for (int k = 0; k < tr->np; ++k) tr->value[k] = wr_param_get(&fit_out->def, &fit_out->extra, tr->ids[k]);
  tr->joint = 1;
  tr->dbic = dbic(tr->j_after, tr->j_before, out->j_floor, g->rec->n, tr->np);
  tr->dbic_disc = dbic_disc(out, tr->j_after, tr->j_before, tr->np);
  /* (the other-law probe's line names its law: its NRMS before is that law's declared fit's) */
  char with[64] = "";
  if (cur == &g->alt) snprintf(with, sizeof with, ", with the %s pad", law_name(cur->def.pad.law));
  say(g, "round %d: %-38s NRMS %.4f -> %.4f, dBIC %.1f, discrepancy dBIC %.1f (%d runs%s%s)", round, en->name,
      tr->error_before, tr->error_after, tr->dbic, tr->dbic_disc, tr->runs, probe ? ", start points" : "", with);
}

/* Tasks 0..n-1 on the machine's cores (the screening and the refinement:
 * each model run owns its SUNDIALS context, KLU and nlopt objects; the
 * library has no mutable globals).  The caller's thread works too. */
typedef struct par_job {
  diag *g;
  int n, next;
  void (*task)(void *ctx, int q);
  void *ctx;
} par_job;

static void *par_worker(void *arg) {
  par_job *j = arg;
  for (;;) {
    pthread_mutex_lock(&j->g->lock);
    int q = j->next < j->n ? j->next++ : -1;
    pthread_mutex_unlock(&j->g->lock);
    if (q < 0) return NULL;
    j->task(j->ctx, q);
  }
}

static void run_parallel(diag *g, int n, void (*task)(void *ctx, int q), void *ctx) {
  par_job j = {.g = g, .n = n, .task = task, .ctx = ctx};
  pthread_t th[16];
  int nt = g->o.threads < 1 ? 1 : (g->o.threads > 16 ? 16 : g->o.threads), started = 0;
  if (nt > n) nt = n;
  for (int k = 1; k < nt; ++k)
    if (pthread_create(&th[started], NULL, par_worker, &j) == 0) ++started;
  par_worker(&j);
  for (int k = 0; k < started; ++k) pthread_join(th[k], NULL);
}

/* the entries (e) and their trial slots (t) of one round's screening or refinement */
typedef struct round_tasks {
  diag *g;
  int n;
  int e[64], t[64];
  const wr_fit_result *cur;
  const wr_param_id *kept_ids;
  int nkept, round, probe;
  wr_fit_result *fits;
} round_tasks;

/* entry e already among the tasks */
static int has_entry(const round_tasks *r, int e) {
  for (int k = 0; k < r->n; ++k)
    if (r->e[k] == e) return 1;
  return 0;
}

static void screen_task(void *ctx, int q) {
  round_tasks *r = ctx;
  screen(r->g, r->e[q], &r->g->out->trials[r->t[q]], r->cur, r->kept_ids, r->nkept, r->round, r->probe,
         &r->fits[r->e[q]]);
}

/* The refinement's start with the other pad law: d (fit's definition) and
 * ps (fit's parameters) get that law, the base's physical parameters from
 * the declared fit with it, and further start points. */
static void other_law_start(diag *g, const wr_fit_result *fit, int nsearch, wr_model_def *d, wr_fit_spec *ps) {
  d->pad.law = d->pad.law == WR_DASHPOT_KELVIN_VOIGT ? WR_DASHPOT_HUNT_CROSSLEY : WR_DASHPOT_KELVIN_VOIGT;
  d->pad.hc_alpha = 0;
  ps->max_evals = 20 + 12 * nsearch; /* from values that meant another law */
  /* the base's physical parameters from the declared fit with that law
   * (the bed's MFRM record: a Kelvin-Voigt pad at zeta 0.96 against the
   * Hunt-Crossley 0.11 the effect was screened with) */
  if (g->have_alt && g->alt.def.pad.law == d->pad.law)
    for (int k = 0; k < g->base.np; ++k) {
      wr_param_id id = g->base.ids[k];
      wr_error e3;
      if (!wr_param_profile_bit(id)) wr_param_set(d, NULL, id, wr_param_get(&g->alt.def, NULL, id), &e3);
    }
  /* further starts (one run each; the search goes from the best): the
   * base as fitted with the effect, and the modulus as declared at half
   * and twice critical damping (the declared fit with this law had no
   * effect to lean on, so its base may be far off too) */
  spec_starts_nan(ps);
  int km = spec_index(ps, WR_PAR_PAD_MODULUS), kz = spec_index(ps, WR_PAR_PAD_DAMPING);
  for (int k = 0; k < g->base.np; ++k) {
    int q = spec_index(ps, g->base.ids[k]);
    if (q >= 0 && !wr_param_profile_bit(g->base.ids[k])) ps->starts[0][q] = wr_param_get(&fit->def, NULL, g->base.ids[k]);
  }
  ps->n_starts = 1;
  for (int b = 0; b < 2 && km >= 0 && kz >= 0; ++b) {
    ps->starts[ps->n_starts][km] = g->def0->pad.modulus;
    ps->starts[ps->n_starts++][kz] = b ? 2.0 : 0.5;
  }
  /* and the basins of the record's first third with that law (window_scan) */
  for (int b = 0; km >= 0 && kz >= 0 && b < g->nbasin[d->pad.law]; ++b) {
    double *x = basin_start(g, ps, d->pad.law, b, km, kz, 0, 0);
    for (int k = 0; x && k < ps->np; ++k) /* the rest as in the first start */
      if (!wr_param_profile_bit(ps->ids[k]) && k != km && k != kz) x[k] = ps->starts[0][k];
  }
  ps->n_local = g->nbasin[d->pad.law] > 0 ? 2 : 1; /* with basins: from the two best starts */
}

/* An entry of several forms was searched in the form whose best start fit
 * best; a searched candidate worth refining is searched in its other forms
 * too (one whose start points alone were evaluated is not), by the same
 * screening with the form forced, and the form whose search ends lower is
 * refined.  The start points rank the forms by where they start, not where
 * they end: the blind flexible record of seed 20261225 (a bed column with
 * three stiffness-damped modes) started best in the one-mode form (NRMS
 * 0.0057 against 0.0062), whose search stopped at 0.0033 at the wrong
 * stiffness and failed the held-out test; the three-mode search reached
 * 0.0020.  Returns 1 when another form replaced *fit. */
static int other_forms(diag *g, wr_effect_trial *tr, wr_fit_result *fit, const round_tasks *r) {
  const wr_effect_entry *en = wr_effect_entry_get(tr->effect);
  if (en->n_forms < 2 || !tr->searched || !r->cur) return 0;
  int switched = 0, form0 = tr->form;
  for (int k = 0; k < en->n_forms && k < WR_EFFECT_MAX_FORMS && !wr_interrupt_requested(); ++k) {
    if (k == form0) continue;
    wr_effect_trial alt = *tr;
    alt.runs = 1, alt.searched = 0, alt.form = k; /* screen: the search in form k (its probed form) */
    wr_fit_result fk;
    screen(g, tr->effect, &alt, r->cur, r->kept_ids, r->nkept, tr->round, 0, &fk);
    tr->runs += alt.runs - 1;
    int better = alt.applicable && fk.after.objective < fit->after.objective;
    say(g, "round %d: %-38s in form %d (%s) too: J %.5f (NRMS %.4f) against %.5f (%.4f) in form %d: %s", tr->round,
        en->name, k, en->form_names[k], alt.j_after, alt.error_after, fit->after.objective, fit->after.nrms_theta,
        tr->form, better ? "that form kept" : "not taken");
    if (!better) continue;
    alt.runs = tr->runs; /* (screen marked it searched) */
    *tr = alt;
    *fit = fk;
    switched = 1;
  }
  return switched;
}

/* The pad damping ladder at the declared modulus, the rest as screened
 * (diagnose's opt-in refine_ladder): further starts of the refinement in
 * the chosen law, in three groups, and a local search from each group's
 * best besides the one from the screened fit.  The screening searched from
 * the declared fit's pad, which may have bent to mimic the effect; with the
 * effect the declared pad can fit again.  The blind friction record of seed
 * 20261225 (the bed's Kelvin-Voigt pad at 6000 ksi, zeta 0.534, mu 0.1433):
 * the declared fit went to the modulus bound (60 ksi, zeta 3.5: a soft,
 * heavily damped pad takes the sliding's loss), the friction search to mu
 * 0.1389 at 204 ksi, NRMS 0.0155, which failed the held-out test; from mu
 * 0.138 at 6000 ksi, zeta 0.33 or 0.53 a local search reaches mu 0.1436,
 * NRMS 0.0029-0.0050, though it starts at J 0.12-0.13: that mu stops the
 * rocking on that pad, at every rung (0.10 at zeta 0.05, 0.14 at 2.2), so
 * that the rungs' J do not rank the basins, and from the best rung (0.05) the
 * search does not come back.  So the ladder is in three groups (light
 * below 0.25, moderate, heavy above 1), each searched from its best.
 * The base has a finer profile at the declared modulus (damping_profile, the
 * default), so the candidate is not given a pad search the base lacked.
 * Cost: on that record 7415 runs against 3485 without it (docs/measured.md,
 * twentieth session); not yet scored on the whole bed. */
static const double pad_ladder[] = {0.05, 0.13, 0.2, 0.33, 0.53, 0.85, 1.4, 2.2};
#define PAD_LADDER_N (sizeof pad_ladder / sizeof pad_ladder[0])

static void declared_modulus_starts(diag *g, const wr_effect_entry *en, wr_fit_spec *ps) {
  int km = spec_index(ps, WR_PAR_PAD_MODULUS), kz = spec_index(ps, WR_PAR_PAD_DAMPING);
  spec_starts_nan(ps);
  ps->n_local = 1;
  if (km < 0 || kz < 0 || g->def0->pad.law == WR_DASHPOT_NONE || !g->o.refine_ladder) return;
  double m = g->def0->pad.modulus;
  if (m < ps->lo[km] || m > ps->hi[km]) return;
  for (size_t l = 0; l < PAD_LADDER_N && ps->n_starts < WR_FIT_MAX_STARTS; ++l) {
    if (pad_ladder[l] < ps->lo[kz] || pad_ladder[l] > ps->hi[kz]) continue;
    /* three groups, light, moderate and heavy, each searched from its best */
    ps->start_group[ps->n_starts] = pad_ladder[l] < 0.25 ? 1 : (pad_ladder[l] < 1 ? 2 : 3);
    ps->starts[ps->n_starts][km] = m, ps->starts[ps->n_starts++][kz] = pad_ladder[l];
  }
  if (!ps->n_starts) return;
  ps->n_local = 4; /* from the best start, and from each group's best */
  /* a box the entry's start set from the current pad (below the default
   * box's top): its top widened (effect.h), here and in the other law's
   * search after it, which moves the pad too; never past the default top */
  for (int j = 0; en->ladder_hi_scale > 1 && j < en->np; ++j) {
    int q = spec_index(ps, en->ids[j]);
    double dlo, dhi;
    wr_param_bounds(g->def0, g->rec, en->ids[j], &dlo, &dhi);
    if (q >= 0 && isfinite(ps->hi[q]) && ps->hi[q] > 0 && ps->hi[q] < dhi)
      ps->hi[q] = fmin(ps->hi[q] * en->ladder_hi_scale, dhi);
  }
}

/* A longer local search from a screened fit (the screening's is short):
 * the candidates that go to the held-out test, and what is kept, are
 * converged fits, not the screening's first approximation. */
static void refine(diag *g, wr_effect_trial *tr, wr_fit_result *fit, const round_tasks *r) {
  int improved = other_forms(g, tr, fit, r);
  wr_fit_spec ps;
  memset(&ps, 0, sizeof ps);
  ps.use_channels = g->o.use_channels;
  spec_from_fit(g, &ps, fit);
  int nsearch = 0;
  for (int k = 0; k < ps.np; ++k) nsearch += !wr_param_profile_bit(ps.ids[k]);
  ps.max_evals = 10 + 6 * nsearch;
  /* with the other pad law too, when the declared fit chose between them:
   * that choice was made without the effect, which the pad's damping may
   * have been mimicking (the bed's MFRM record: Hunt-Crossley chosen for a
   * Kelvin-Voigt pad) */
  int nlaw = g->o.try_laws && g->def0->pad.law != WR_DASHPOT_NONE ? 2 : 1;
  for (int l = 0; l < nlaw; ++l) {
    wr_model_def d = fit->def;
    if (l == 0) {
      declared_modulus_starts(g, wr_effect_entry_get(tr->effect), &ps);
      if (ps.n_starts)
        say(g, "refining %s from the pad damping ladder at the declared modulus too (%d starts, %d searches)",
            wr_effect_name(tr->effect), ps.n_starts, ps.n_local);
    }
    if (l == 1) other_law_start(g, fit, nsearch, &d, &ps);
    wr_fit_result pr;
    wr_error e2;
    if (fit_counted(g, &d, &fit->extra, g->rec, &ps, &pr, &tr->runs, &e2) != WR_OK ||
        !(pr.after.objective < fit->after.objective))
      continue;
    for (int k = 0; k < pr.np; ++k) pr.start[k] = fit->start[k];
    pr.before = fit->before;
    *fit = pr;
    improved = 1;
  }
  if (!improved) return;
  tr->j_after = fit->after.objective;
  tr->error_after = fit->after.nrms_theta;
  for (int k = 0; k < tr->np; ++k) tr->value[k] = wr_param_get(&fit->def, &fit->extra, tr->ids[k]);
  tr->dbic = dbic(tr->j_after, tr->j_before, g->out->j_floor, g->rec->n, tr->np);
  tr->dbic_disc = dbic_disc(g->out, tr->j_after, tr->j_before, tr->np);
  say(g, "refined %-38s NRMS %.4f, dBIC %.1f, discrepancy dBIC %.1f (%s pad)", wr_effect_name(tr->effect),
      tr->error_after, tr->dbic, tr->dbic_disc,
      law_name(fit->def.pad.law));
}

static void refine_task(void *ctx, int q) {
  round_tasks *r = ctx;
  refine(r->g, &r->g->out->trials[r->t[q]], &r->fits[r->e[q]], r);
}

/* ---- the kept model's pad basin ----------------------------------------------------------- */
/* The declared fit chose the pad's basin (modulus, damping) without the
 * effect, which the pad may have been bending to mimic, and the screening
 * and refinement search locally from there.  Once an effect is kept, the
 * kept model (the base with every kept effect) is refitted from a ladder of
 * pad damping levels at the declared and at the fitted modulus (one run
 * each, the kept effects at their fitted values), with local searches from
 * the best start and from the best of each modulus's ladder; the result
 * replaces the kept model only when its J is lower.  It decides nothing
 * (what is kept was kept on the evidence); it moves the final values and
 * the error after.  The bed's drift record (N = 16): the declared fit at
 * Kelvin-Voigt 2705 ksi, damping 1.03 (without the drift a softer, more
 * damped pad follows the drifting tail best: NRMS 0.0034 there, 0.0049 at
 * the bed's own 6000 ksi, 0.8), the drift kept at 3465 ksi, 0.98, NRMS
 * 0.0015; from the ladder 6453 ksi, 0.78, NRMS 0.0013, drift +4.5%.  Plain
 * fits with the drift free end at NRMS 0.0008-0.0019 from starts 5-15%
 * apart in modulus (a trench with several minima, all below the model's own
 * N -> 2N error at N = 16, NRMS 0.0019).  The prestress record: the
 * prestress kept at 14824 ksi, NRMS 0.0070 (J 0.0088); from the ladder 5396
 * ksi, 0.81, NRMS 0.0028 (J 0.0042), prestress +0.25% (was -0.7%). */
static void polish(diag *g, wr_fit_result *cur) {
  wr_diagnosis *out = g->out;
  wr_fit_spec ps;
  memset(&ps, 0, sizeof ps);
  ps.use_channels = g->o.use_channels;
  spec_from_fit(g, &ps, cur);
  int km = spec_index(&ps, WR_PAR_PAD_MODULUS), kz = spec_index(&ps, WR_PAR_PAD_DAMPING);
  if (km < 0 || kz < 0 || cur->def.pad.law == WR_DASHPOT_NONE || wr_interrupt_requested()) return;
  out->polish_j_before = cur->after.objective;
  spec_starts_nan(&ps);
  /* (the window scan's rungs from light, a Hunt-Crossley pad's level, to heavy) */
  const double mod[2] = {g->def0->pad.modulus, cur->def.pad.modulus};
  for (int m = 0; m < 2; ++m)
    for (size_t l = 0; l < PAD_LADDER_N && ps.n_starts < WR_FIT_MAX_STARTS; ++l) {
      if (mod[m] < ps.lo[km] || mod[m] > ps.hi[km] || pad_ladder[l] < ps.lo[kz] || pad_ladder[l] > ps.hi[kz]) continue;
      ps.start_group[ps.n_starts] = 1 + m;
      ps.starts[ps.n_starts][km] = mod[m], ps.starts[ps.n_starts++][kz] = pad_ladder[l];
    }
  int nsearch = 0;
  for (int k = 0; k < ps.np; ++k) nsearch += !wr_param_profile_bit(ps.ids[k]);
  ps.max_evals = 10 + 6 * nsearch;
  /* (the first search goes from the best start, most often the kept
   * model's own point, already converged; then from the best of each
   * modulus's ladder) */
  ps.n_local = 3;
  wr_fit_result pr;
  wr_error e2;
  int runs = 0;
  if (fit_counted(g, &cur->def, &cur->extra, g->rec, &ps, &pr, &runs, &e2) != WR_OK) {
    say(g, "the kept model from the pad's damping ladder: the refit failed (%s)", e2.message);
    return;
  }
  out->polish_runs = runs;
  if (wr_interrupt_requested()) {
    say(g, "the kept model from the pad's damping ladder: interrupted, not used");
    return;
  }
  out->polish_j_after = fmin(pr.after.objective, cur->after.objective);
  if (!(pr.after.objective < cur->after.objective)) {
    say(g, "the kept model from the pad's damping ladder: J %.5f, not below %.5f (%d runs)", pr.after.objective,
        cur->after.objective, runs);
    return;
  }
  say(g, "the kept model from the pad's damping ladder: J %.5f -> %.5f, NRMS %.4f -> %.4f, pad %.4g, damping %.3g (%d runs)",
      cur->after.objective, pr.after.objective, cur->after.nrms_theta, pr.after.nrms_theta, pr.def.pad.modulus,
      pr.def.pad.damping_ratio, runs);
  for (int k = 0; k < pr.np; ++k) pr.start[k] = cur->start[k];
  pr.before = cur->before;
  /* the final model's values are final_parameters; each step keeps its own
   * round's fit (value, error, J and BICs from one fit) */
  *cur = pr;
}

/* ---- held-out check ----------------------------------------------------------------------- */
/* Two folds: the record's first and second halves in time (of its motion
 * when the body comes to rest before the midpoint: make_folds).  The fit is
 * refitted (from its whole-record values) on each fold and scored on the
 * other; holdout_passes sums the two held-out mean squares of J.  An
 * effect that only soaks up model-form error improves the part it was fitted
 * on, not the other.  The release time and a sensor drift stay at their
 * whole-record values: the second half holds no release, and a t0 refitted
 * on it goes to its bound to match the tail's phase (the bed's friction
 * record: 25 ms, which then ruins the first half for the model with and
 * without the effect alike), and a drift fitted on one half is extrapolated
 * over the other. */
static const wr_holdout HOLDOUT_NONE = {{NAN, NAN}};

static wr_holdout holdout(diag *g, const wr_fit_result *fit, int *runs) {
  wr_holdout h = HOLDOUT_NONE;
  for (int f = 0; f < 2; ++f) {
    wr_fit_spec s;
    memset(&s, 0, sizeof s);
    s.use_channels = g->o.use_channels;
    spec_from_fit(g, &s, fit);
    int nk = 0;
    for (int k = 0; k < s.np; ++k)
      if (s.ids[k] != WR_PAR_T0 && s.ids[k] != WR_PAR_DRIFT)
        s.ids[nk] = s.ids[k], s.lo[nk] = s.lo[k], s.hi[nk] = s.hi[k], ++nk;
    s.np = nk;
    int nsearch = 0;
    for (int k = 0; k < s.np; ++k) nsearch += !wr_param_profile_bit(s.ids[k]);
    s.max_evals = 6 + 4 * nsearch;
    wr_fit_result r;
    wr_error e2;
    if (fit_counted(g, &fit->def, &fit->extra, &g->fold[f], &s, &r, runs, &e2) != WR_OK) return HOLDOUT_NONE;
    wr_fit_metrics m;
    wr_fit_extra x = r.extra;
    const wr_model_def *dk = &r.def;
    /* a fold that cannot tell the parameters apart keeps the whole record's
     * values: on a J flat to 1e-3 the search wanders (the bed's friction
     * record, at rest in its second half: the pad's damping 2.36 -> 5 at J
     * 0.0006727 -> 0.0006727 there, and the first half's J 0.0075 -> 0.176) */
    if (!(r.after.objective < (1 - 1e-3) * r.before.objective)) dk = &fit->def, x = r.before.used;
    x.profile = 0; /* the nuisances as fitted on the other fold */
    if (wr_fit_evaluate(dk, &x, &g->fold[1 - f], g->o.use_channels, &m, NULL, &e2) != WR_OK) return HOLDOUT_NONE;
    if (g->o.progress) { /* each fold's refit, for the report's reader */
      char v[300];
      size_t l = 0;
      v[0] = 0;
      for (int k = 0; k < r.np && l < sizeof v; ++k)
        l += (size_t)snprintf(v + l, sizeof v - l, " %s %.5g->%.5g", wr_param_describe(r.ids[k])->name,
                              wr_param_get(&fit->def, &fit->extra, r.ids[k]), r.value[k]);
      say(g, "held-out fold %d: J %.4g on its half (from %.4g), %.4g on the other;%s%s", f, r.after.objective,
          r.before.objective, m.objective, v, dk == &fit->def ? " (flat there: the whole record's values kept)" : "");
    }
    g->out->runs++;
    if (runs) ++*runs;
    h.score[f] = m.objective;
  }
  return h;
}

/* The held-out test (src/holdout.h): the effect must remove at least
 * (1 - holdout_gain) of the current model's held-out misfit above the noise.
 * Measured on the bed and the synthetic records: real single effects remove
 * 90-98% of it (held-out J^2 ratios 1/11 to 1/60); what soaked up model-form
 * error removed 25-55%. */
static int holdout_passes(const diag *g, const wr_holdout *with, const wr_holdout *without, double *cv_with,
                          double *cv_without) {
  return wr_holdout_compare(with, without, g->out->j_floor, g->o.holdout_gain, cv_with, cv_without);
}

static int applicable(diag *g, int e) {
  const wr_effect_entry *en = wr_effect_entry_get(e);
  if (g->o.only && !(e < 64 && (g->o.only >> e) & 1ull)) return 0;
  for (int j = 0; j < en->np; ++j)
    if (spec_index(&g->base, en->ids[j]) >= 0) return 0; /* already fitted */
  return !en->applicable || en->applicable(g->def0);
}

/* The kept effect's first-order twin (effect.h: inclination and CG offset; the two pad sides, exactly)
 * at the equivalent value, with the base and the other kept effects
 * refitted by a short local search; out->twin* say how it did.  Told
 * apart only by the evidence an effect needs to be kept: both the
 * known-noise BIC (1) and the discrepancy BIC (3) beyond the threshold.
 * Alike: either within it, or within 20% in NRMS either way (twin_alike).
 * The known-noise BIC alone told the bed's free inclination from its twin
 * (NRMS 0.0010 against 0.0012, dBIC -51) where both lay below the model's
 * own discretisation error (0.0026), and the twin replaced the truth. */
static int twin_alike(double dbic_twin, double disc_twin, double err_twin, double err_kept, double threshold) {
  return !(fabs(dbic_twin) >= -threshold) || !(fabs(disc_twin) >= -threshold) ||
         (err_twin < 1.2 * err_kept && err_kept < 1.2 * err_twin);
}

static int twin_check(diag *g, int e, const wr_fit_result *cur, const wr_param_id *kept_ids, int nkept,
                      wr_fit_result *r) {
  wr_diagnosis *out = g->out;
  const wr_effect_entry *en = wr_effect_entry_get(e);
  if (!en->twin || !en->to_twin) return -1;
  int te = wr_effect_lookup(en->twin);
  if (te < 0 || !applicable(g, te)) return -1;
  const wr_effect_entry *tw = wr_effect_entry_get(te);
  double v[WR_EFFECT_MAX_PARAMS], tv[WR_EFFECT_MAX_PARAMS];
  for (int k = 0; k < en->np; ++k) v[k] = wr_param_get(&cur->def, &cur->extra, en->ids[k]);
  for (int k = 0; k < tw->np; ++k) tv[k] = NAN;
  en->to_twin(g->def0, v, tv);
  wr_model_def d = cur->def;
  wr_fit_extra x = cur->extra;
  wr_error e2;
  for (int k = 0; k < en->np; ++k)
    if (wr_param_set(&d, &x, en->ids[k], wr_param_get(g->def0, NULL, en->ids[k]), &e2) != WR_OK) return -1;
  for (int k = 0; k < tw->np; ++k)
    if (!isfinite(tv[k]) || wr_param_set(&d, &x, tw->ids[k], tv[k], &e2) != WR_OK) return -1;
  if (en->twin_base) en->twin_base(g->def0, v, &d);
  wr_fit_spec s;
  memset(&s, 0, sizeof s);
  s.use_channels = g->o.use_channels;
  for (int k = 0; k < g->base.np; ++k) spec_add(g, &s, g->base.ids[k]);
  for (int k = 0; k < nkept; ++k) {
    int mine = 0;
    for (int j = 0; j < en->np; ++j) mine |= kept_ids[k] == en->ids[j];
    if (!mine) spec_add(g, &s, kept_ids[k]);
  }
  for (int k = 0; k < tw->np; ++k) spec_add(g, &s, tw->ids[k]);
  /* the equivalent point inside the twin fit's box: the box widened to it
   * where the default bounds would clip it (a pad factor below 1/3 has its
   * twin above the bounds' 3, and the clipped start was no twin) */
  for (int k = 0; k < s.np; ++k) {
    double val = wr_param_get(&d, &x, s.ids[k]);
    if (!isfinite(val) || wr_param_profile_bit(s.ids[k])) continue;
    if (isfinite(s.lo[k]) && val < s.lo[k]) s.lo[k] = val > 0 ? val / 1.1 : val - 0.1 * fabs(val);
    if (isfinite(s.hi[k]) && val > s.hi[k]) s.hi[k] = val > 0 ? val * 1.1 : val + 0.1 * fabs(val);
  }
  int nsearch = 0;
  for (int k = 0; k < s.np; ++k) nsearch += !wr_param_profile_bit(s.ids[k]);
  s.max_evals = 10 + 6 * nsearch;
  if (fit_counted(g, &d, &x, g->rec, &s, r, NULL, &e2) != WR_OK) return -1;
  out->twin = te;
  out->twin_value = wr_param_get(&r->def, &r->extra, tw->ids[0]);
  out->twin_error = r->after.nrms_theta;
  out->twin_dbic = dbic(r->after.objective, cur->after.objective, out->j_floor, g->rec->n, 0);
  out->twin_dbic_disc = dbic_disc(out, r->after.objective, cur->after.objective, 0);
  /* alike: within the criterion, or within 20% in NRMS either way: the two
   * are the same physics to first order, and a gap that size is the short
   * refit's convergence, not the record (the bed's CG-offset record: the
   * inclination kept at 0.0027, the true CG offset refitted to 0.0029) */
  out->twin_alike = twin_alike(out->twin_dbic, out->twin_dbic_disc, out->twin_error, cur->after.nrms_theta, g->o.bic_threshold);
  say(g, "first-order twin of %s: %s = %.4g %s, NRMS %.4f (kept %.4f), dBIC %+.1f, discrepancy dBIC %+.1f: %s", en->name,
      tw->name, out->twin_value, wr_param_unit(tw->ids[0], &g->def0->units), out->twin_error, cur->after.nrms_theta,
      out->twin_dbic, out->twin_dbic_disc,
      out->twin_alike ? "alike on this record" : "told apart");
  return te;
}

/* the report's line when the kept effect (trial kt) and its twin are alike */
static void twin_note(diag *g, const wr_effect_trial *kt) {
  wr_diagnosis *out = g->out;
  if (!out->twin_alike || out->twin < 0) return;
  wr_param_id kid = kt->ids[0], tid = wr_effect_entry_get(out->twin)->ids[0];
  size_t l = strlen(out->ambiguity);
  snprintf(out->ambiguity + l, sizeof out->ambiguity - l,
           "%s%s = %.4g %s and its first-order twin %s = %.4g %s explain the record alike (NRMS %.4f vs %.4f)",
           l ? "; " : "", wr_param_describe(kid)->name, kt->value[0], wr_param_unit(kid, &g->def0->units),
           wr_param_describe(tid)->name, out->twin_value, wr_param_unit(tid, &g->def0->units), kt->error_after,
           out->twin_error);
}

/* The held-out halves: the record's halves in time, unless the body comes to
 * rest before the midpoint; then the halves of its motion (a half at rest is
 * fitted to the noise by any model that also comes to rest, and so holds
 * nothing out: the bed's friction record, at rest from 1.9 s of its 6 s after
 * the release, whose true effect then passed only through a flat fold's
 * in-sample score, and the blind set's, where it failed). */
static void make_folds(diag *g) {
  size_t n = g->rec->n;
  double tmid = wr_holdout_split(g->rec->t, g->rec->theta, n, g->rec->noise, &g->out->motion_end);
  g->out->holdout_split = tmid;
  for (int f = 0; f < 2; ++f) {
    g->mask[f] = malloc(n);
    if (!g->mask[f]) continue;
    for (size_t i = 0; i < n; ++i) g->mask[f][i] = (unsigned char)((g->rec->t[i] < tmid) == (f == 0));
    g->fold[f] = wr_record_fold(g->rec, g->mask[f]);
  }
}

wr_status wr_diagnose(const wr_model_def *def, const wr_record *rec, const wr_diagnose_opts *oin,
                      wr_diagnosis *out, wr_error *err) {
  if (!def || !rec || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(out, 0, sizeof *out);
  wr_table_init(&out->series);
  out->twin = -1;
  out->polish_j_before = out->polish_j_after = NAN;
  out->twin_value = out->twin_error = out->twin_dbic = out->twin_dbic_disc = NAN;
  if (rec->n < 16) return wr_error_set(err, WR_ERR_DATA, "", NAN, "the record has too few samples (%zu) to diagnose", rec->n);
  diag g = {.def0 = def, .rec = rec, .out = out};
  g.alt_floor = NAN;
  g.o = oin ? *oin : wr_default_diagnose_opts();
  if (g.o.bic_threshold >= 0) g.o.bic_threshold = -10;
  if (!(g.o.holdout_gain > 0 && g.o.holdout_gain <= 1)) g.o.holdout_gain = 0.3;
  double t_start = now_s();
  make_folds(&g);
  if (!g.mask[0] || !g.mask[1]) {
    free(g.mask[0]), free(g.mask[1]);
    return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  }
  pthread_mutex_init(&g.lock, NULL);
  if (out->holdout_split < 0.5 * (rec->t[0] + rec->t[rec->n - 1]))
    say(&g, "the motion ends at %.2f s, before the record's midpoint: the held-out halves are the motion's, split at %.2f s",
        out->motion_end, out->holdout_split);
  /* the declared fit's parameters; a record whose tail is not at rest to the
   * noise has an unknown sensor offset: a nuisance of the declared fit, not
   * an effect */
  memset(&g.base, 0, sizeof g.base);
  g.base.use_channels = g.o.use_channels;
  for (int k = 0; k < g.o.n_base; ++k) spec_add(&g, &g.base, g.o.base[k]);
  if (!rec->offset_removed || !rec->offset_at_rest) spec_add(&g, &g.base, WR_PAR_OFFSET);
  for (int k = 0; k < g.base.np; ++k) g.base_profile |= wr_param_profile_bit(g.base.ids[k]);
  /* 1. the declared model */
  wr_status st = declared_fit(&g, err);
  if (st != WR_OK) {
    free(g.mask[0]), free(g.mask[1]);
    pthread_mutex_destroy(&g.lock);
    /* an interrupt inside the declared fit fails its runs: say so, not a solver failure */
    if (wr_interrupt_requested())
      return wr_error_set(err, WR_INTERRUPTED, "", NAN, "interrupted during the declared fit: nothing decided yet");
    return st;
  }
  wr_fit_result cur = out->declared;
  size_t n = rec->n;
  /* the noise an effect has to beat: sensor noise, the model's numerical
   * noise and its discretisation error */
  double thmax = 0;
  for (size_t i = 0; i < n; ++i) thmax = fmax(thmax, fabs(rec->theta[i]));
  double sig2 = rec->noise * rec->noise;
  if (isfinite(out->numerical_noise)) sig2 += out->numerical_noise * out->numerical_noise;
  if (isfinite(out->discretisation_noise)) sig2 += out->discretisation_noise * out->discretisation_noise;
  double sig = sqrt(sig2);
  if (!(sig > 0)) sig = 1e-6 * thmax;
  out->sigma_j = sig / thmax;
  {
    /* the extra channels' share of J^2 at their noise: objective_noise^2
     * less theta's sensor part */
    double on = out->declared.after.objective_noise, th2 = rec->noise * rec->noise / (thmax * thmax);
    double ch2 = isfinite(on) ? fmax(on * on - th2, 0.0) : 0.0;
    out->j_floor = sqrt(out->sigma_j * out->sigma_j + ch2);
  }
  /* 2. the residual */
  residual_features(&cur, rec, g.o.use_channels, &out->features, err);
  set_n_eff(out, rec);
  /* 3-4. the catalogue, one effect a round */
  int ne = wr_effect_count();
  int used[64] = {0};
  double cand[64];
  for (int e = 0; e < 64; ++e) cand[e] = NAN;
  int nkept_ids = 0;
  wr_param_id kept_ids[WR_FIT_MAX_PARAMS];
  wr_holdout h_cur = HOLDOUT_NONE, h_prev = HOLDOUT_NONE, h_best = HOLDOUT_NONE;
  /* the stop rule: a residual within 1.5 x the noise (NRMS of theta)
   * leaves at most 1.1 sigma of structure, which the criterion would only
   * fill with what fits the noise (a second effect after the right one, on
   * the synthetic inclination record; any entry on a control).  The noise
   * is the sensor's with the model's own numerical and discretisation error
   * (sigma_J): structure below the model's own error is not the record's
   * (the bed's controlled-rocking control at N = 16: a discretisation error
   * of 1.0e-4 rad, four times the sensor noise; a base inclination of
   * 7e-5 rad "explained" part of it and passed the held-out test) */
  double stop_nrms = 1.5 * out->sigma_j;
  /* the tendon channel's noise for the stop rule (below) */
  double tn2 = rec->tendon_noise * rec->tendon_noise +
               (isfinite(out->tendon_disc) ? out->tendon_disc * out->tendon_disc : 0);
  out->stop_nrms = stop_nrms;
  for (int round = 1; round <= g.o.max_effects && out->n_kept < WR_DIAG_MAX_KEPT; ++round) {
    if (wr_interrupt_requested()) {
      out->interrupted = round;
      say(&g, "interrupted before round %d: the effects kept so far stand", round);
      break;
    }
    /* ... and the tendon channel, when it is scored, within 1.5 x its own
     * noise (the sensor's, from the rest before the release, with the
     * model's N -> 2N change of the force): a theta at the noise says
     * nothing of a tendon force 100 sensor sigmas off (the bed's prestress
     * record at N = 16: theta NRMS 0.0072 within the rule's 0.0144, tendon
     * RMS 1.1 kip against a noise of 0.01 kip) */
    int tendon_off = g.o.use_channels && rec->tendon && isfinite(rec->tendon_noise) && rec->tendon_noise > 0 &&
                     isfinite(cur.after.rms_tendon) && !(cur.after.rms_tendon < 1.5 * sqrt(tn2));
    if (tendon_off && cur.after.nrms_theta < stop_nrms)
      say(&g, "theta within 1.5 x the noise, but the tendon channel is not (RMS %.3g against %.3g: sensor %.3g, "
          "N -> 2N %.3g): the loop goes on", cur.after.rms_tendon, sqrt(tn2), rec->tendon_noise, out->tendon_disc);
    if (cur.after.nrms_theta < stop_nrms && !tendon_off) {
      say(&g, "NRMS %.4f is within 1.5 x the noise (%.4f: sensor %.4f with the model's own numerical and "
          "discretisation error): nothing more to look for", cur.after.nrms_theta, out->sigma_j, rec->noise / thmax);
      break;
    }
    if (round == 1 && g.o.try_laws) other_law_floor(&g);
    int first = out->n_trials;
    wr_fit_result *fits = calloc(64, sizeof *fits);
    if (!fits) break;
    int trial_of[64];
    round_tasks job = {.g = &g, .cur = &cur, .kept_ids = kept_ids, .nkept = nkept_ids, .round = round, .fits = fits};
    for (int e = 0; e < ne && e < 64; ++e) {
      trial_of[e] = -1;
      if (used[e] || !applicable(&g, e) || out->n_trials >= WR_DIAG_MAX_TRIALS) continue;
      /* later rounds: the first round's candidates that beat the criterion */
      if (round > 1 && !(cand[e] < g.o.bic_threshold)) continue;
      trial_of[e] = out->n_trials++;
      job.e[job.n] = e, job.t[job.n] = trial_of[e], job.n++;
    }
    /* two stages: every entry's start points, then the local search for
     * the n_search best by them (an effect the record shows moves J at the
     * start its evidence implies; the search is what costs) */
    job.probe = g.o.n_search > 0 && job.n > g.o.n_search;
    run_parallel(&g, job.n, screen_task, &job);
    if (job.probe) {
      round_tasks sj = job;
      sj.n = 0, sj.probe = 0;
      for (int pass = 0; pass < g.o.n_search; ++pass) {
        int pick = -1;
        for (int q = 0; q < job.n; ++q) {
          const wr_effect_trial *t = &out->trials[job.t[q]];
          if (has_entry(&sj, job.e[q]) || !t->applicable || !isfinite(t->dbic)) continue;
          if (pick < 0 || t->dbic < out->trials[job.t[pick]].dbic) pick = q;
        }
        if (pick < 0) break;
        sj.e[sj.n] = job.e[pick], sj.t[sj.n] = job.t[pick], sj.n++;
      }
      /* and every entry its evidence points to: the start points hold the
       * base where the declared fit bent it to mimic the missing effect,
       * so a real effect may not move J there (the bed's controlled-rocking
       * inclination: the true beta at the fitted pad damping, 0.90, gives
       * NRMS 0.022 against 0.015 without it; at the true damping, 0.8,
       * 0.0046) */
      for (int q = 0; q < job.n && sj.n < 64; ++q) {
        const wr_effect_trial *t = &out->trials[job.t[q]];
        if (!has_entry(&sj, job.e[q]) && t->applicable && t->points) sj.e[sj.n] = job.e[q], sj.t[sj.n] = job.t[q], sj.n++;
      }
      run_parallel(&g, sj.n, screen_task, &sj);
    }
    for (int e = 0; e < ne && e < 64; ++e) {
      if (trial_of[e] < 0) continue;
      if (!out->trials[trial_of[e]].applicable) trial_of[e] = -1; /* its fit failed */
      else if (round == 1) cand[e] = out->trials[trial_of[e]].dbic;
    }
    /* the three best by the BIC are refined (in parallel), then the best
     * by the criterion that also holds on held-out data is kept */
    {
      round_tasks rj = {.g = &g, .cur = &cur, .kept_ids = kept_ids, .nkept = nkept_ids, .round = round, .fits = fits};
      for (int pass = 0; pass < 3; ++pass) {
        int pick = -1;
        for (int e = 0; e < ne && e < 64; ++e) {
          int t = trial_of[e];
          if (t < 0 || has_entry(&rj, e) || !(out->trials[t].dbic < g.o.bic_threshold)) continue;
          if (pick < 0 || out->trials[t].dbic < out->trials[trial_of[pick]].dbic) pick = e;
        }
        if (pick >= 0) rj.e[rj.n] = pick, rj.t[rj.n] = trial_of[pick], rj.n++;
      }
      run_parallel(&g, rj.n, refine_task, &rj);
    }
    if (wr_interrupt_requested()) { /* its fits were cut short: decide nothing on them */
      out->interrupted = round;
      say(&g, "interrupted in round %d: nothing decided in it; the effects kept before it stand", round);
      free(fits);
      break;
    }
    int kept = -1;
    for (int attempt = 0; attempt < 3 && kept < 0; ++attempt) {
      int best = -1;
      for (int e = 0; e < ne && e < 64; ++e) {
        int t = trial_of[e];
        if (t < 0 || out->trials[t].cv_done || !(out->trials[t].dbic < g.o.bic_threshold)) continue;
        if (!(out->trials[t].dbic_disc < g.o.bic_threshold)) continue; /* not beyond the discrepancy */
        if (best < 0 || out->trials[t].dbic < out->trials[trial_of[best]].dbic) best = e;
      }
      if (best < 0) break;
      wr_effect_trial *tr = &out->trials[trial_of[best]];
      if (!isfinite(h_cur.score[0] + h_cur.score[1])) h_cur = holdout(&g, &cur, NULL); /* (again after a failure) */
      wr_holdout h_t = holdout(&g, &fits[best], &tr->runs);
      tr->cv_done = 1;
      tr->cv_pass = holdout_passes(&g, &h_t, &h_cur, &tr->cv_after, &tr->cv_before);
      say(&g, "round %d: %s on held-out halves: J^2 %.3g -> %.3g: %s", round, wr_effect_name(best),
          tr->cv_before, tr->cv_after, tr->cv_pass ? "kept" : "not kept");
      if (tr->cv_pass) kept = best, h_best = h_t;
    }
    if (kept < 0) {
      free(fits);
      break;
    }
    wr_effect_trial *bt = &out->trials[trial_of[kept]];
    bt->kept = 1;
    used[kept] = 1;
    out->kept[out->n_kept++] = kept;
    for (int k = 0; k < bt->np && nkept_ids < WR_FIT_MAX_PARAMS; ++k) kept_ids[nkept_ids++] = bt->ids[k];
    cur = fits[kept];
    h_prev = h_cur, h_cur = h_best;
    if (out->n_kept == 1) {
      /* the first-order twin; when it fits clearly better (told apart: both
       * BICs beyond the threshold and NRMS more than 20% apart; its search
       * from the equivalent value went further) and holds on held-out data,
       * it replaces the kept entry */
      wr_fit_result tf;
      int te = twin_check(&g, kept, &cur, kept_ids, nkept_ids, &tf);
      /* (told apart, both BICs are beyond the threshold and share a sign:
       * the twin's dBIC below it is the discrepancy BIC's too) */
      if (te >= 0 && trial_of[te] >= 0 && !out->twin_alike && out->twin_dbic < g.o.bic_threshold) {
        wr_holdout h_t = holdout(&g, &tf, NULL);
        double cv_t, cv_b;
        if (holdout_passes(&g, &h_t, &h_prev, &cv_t, &cv_b)) {
          wr_effect_trial *tt = &out->trials[trial_of[te]];
          const wr_effect_entry *tw = wr_effect_entry_get(te);
          say(&g, "%s replaces its twin %s (held-out J^2 %.3g)", tw->name, wr_effect_name(kept), cv_t);
          double old_value = bt->value[0], old_error = bt->error_after;
          bt->kept = 0;
          tt->kept = 1, tt->cv_done = 1, tt->cv_pass = 1;
          tt->cv_before = cv_b, tt->cv_after = cv_t;
          tt->j_after = tf.after.objective, tt->error_after = tf.after.nrms_theta;
          for (int k = 0; k < tt->np; ++k) tt->value[k] = wr_param_get(&tf.def, &tf.extra, tt->ids[k]);
          tt->dbic = dbic(tt->j_after, tt->j_before, out->j_floor, n, tt->np);
          tt->dbic_disc = dbic_disc(out, tt->j_after, tt->j_before, tt->np);
          used[te] = 1;
          out->kept[out->n_kept - 1] = te;
          nkept_ids -= bt->np;
          for (int k = 0; k < tt->np && nkept_ids < WR_FIT_MAX_PARAMS; ++k) kept_ids[nkept_ids++] = tt->ids[k];
          out->twin = kept, out->twin_value = old_value, out->twin_error = old_error;
          out->twin_dbic = -out->twin_dbic, out->twin_dbic_disc = -out->twin_dbic_disc;
          out->twin_alike = twin_alike(out->twin_dbic, out->twin_dbic_disc, old_error, tf.after.nrms_theta, g.o.bic_threshold);
          bt = tt;
          kept = te;
          cur = tf;
          h_cur = h_t;
        }
      }
      twin_note(&g, bt);
    }
    /* effects this record cannot tell apart from the kept one */
    for (int t = first; t < out->n_trials; ++t) {
      const wr_effect_trial *ot = &out->trials[t];
      if (ot == bt || !(ot->dbic < g.o.bic_threshold) || (ot->cv_done && !ot->cv_pass)) continue;
      if (ot->j_after < 1.1 * bt->j_after && strlen(out->ambiguity) < 150) {
        size_t l = strlen(out->ambiguity);
        snprintf(out->ambiguity + l, sizeof out->ambiguity - l, "%s%s explains the record about as well as %s (NRMS %.4f vs %.4f)",
                 l ? "; " : "", wr_effect_name(ot->effect), wr_effect_name(bt->effect), ot->error_after, bt->error_after);
      }
    }
    free(fits);
    residual_features(&cur, rec, g.o.use_channels, &out->features, err);
    set_n_eff(out, rec);
  }
  /* final check (backward): an effect kept after the first may only be
   * making up for a joint fit that had not converged; refit without it from
   * the final values and drop it unless it still beats the criterion */
  for (int q = out->n_kept - 1; q >= 1 && !out->interrupted && !wr_interrupt_requested(); --q) {
    int ti = -1;
    for (int t = 0; t < out->n_trials; ++t)
      if (out->trials[t].kept && out->trials[t].effect == out->kept[q]) ti = t;
    if (ti < 0) continue;
    wr_effect_trial *tr = &out->trials[ti];
    wr_fit_spec ws;
    memset(&ws, 0, sizeof ws);
    ws.use_channels = g.o.use_channels;
    for (int k = 0; k < g.base.np; ++k) spec_add(&g, &ws, g.base.ids[k]);
    wr_model_def start = cur.def;
    wr_fit_extra xs = cur.extra;
    for (int k = 0; k < tr->np; ++k) {
      wr_error e2;
      if (tr->ids[k] == WR_PAR_EI_FACTOR || tr->ids[k] == WR_PAR_MODE_DAMPING) start.flex = def->flex;
      else wr_param_set(&start, &xs, tr->ids[k], wr_param_get(def, NULL, tr->ids[k]), &e2);
    }
    for (int k = 0; k < nkept_ids; ++k) {
      int mine = 0;
      for (int j = 0; j < tr->np; ++j) mine |= kept_ids[k] == tr->ids[j];
      if (!mine) spec_add(&g, &ws, kept_ids[k]);
    }
    ws.max_evals = 10 + 5 * ws.np;
    wr_fit_result wr;
    wr_error e2;
    if (fit_counted(&g, &start, &xs, rec, &ws, &wr, NULL, &e2) != WR_OK) continue;
    if (wr_interrupt_requested()) break; /* cut short: decide nothing on it */
    tr->dbic_final = dbic(cur.after.objective, wr.after.objective, out->j_floor, n, tr->np);
    /* still needed: by the BIC and on held-out halves, as when it was kept */
    if (tr->dbic_final < g.o.bic_threshold &&
        dbic_disc(out, cur.after.objective, wr.after.objective, tr->np) < g.o.bic_threshold) {
      wr_holdout h_with = holdout(&g, &cur, NULL), h_without = holdout(&g, &wr, NULL);
      double cv_with, cv_without;
      int pass = holdout_passes(&g, &h_with, &h_without, &cv_with, &cv_without);
      say(&g, "backward check: without %s, held-out J^2 %.3g -> %.3g", wr_effect_name(tr->effect), cv_with,
          cv_without);
      if (pass) continue;
    }
    tr->kept = 0;
    tr->dropped = 1;
    for (int j = q; j + 1 < out->n_kept; ++j) out->kept[j] = out->kept[j + 1];
    out->n_kept--;
    int nk = 0;
    for (int k = 0; k < nkept_ids; ++k) {
      int mine = 0;
      for (int j = 0; j < tr->np; ++j) mine |= kept_ids[k] == tr->ids[j];
      if (!mine) kept_ids[nk++] = kept_ids[k];
    }
    nkept_ids = nk;
    cur = wr;
  }
  if (out->n_kept > 0 && !out->interrupted) polish(&g, &cur); /* (its fields NaN from the start) */
  /* an interrupt after the rounds (the backward check, the polish): what
   * was kept stands; the refits it cut short decided nothing */
  if (!out->interrupted && wr_interrupt_requested()) out->interrupted = -1;
  out->final = cur;
  /* 5. verdict */
  double noise_nrms = rec->noise > 0 ? rec->noise / thmax : 0;
  double r_final = out->final.after.nrms_theta;
  int at_noise = noise_nrms > 0 && r_final < 2 * noise_nrms;
  /* the model's own error (numerical and discretisation noise with the
   * sensor's, sigma_J): a residual below twice it has nothing the model
   * could resolve */
  int at_model_floor = r_final < 2 * out->sigma_j;
  if (out->n_kept == 0) {
    if (at_noise)
      snprintf(out->verdict, sizeof out->verdict,
               "The declared model explains the record to the noise level (NRMS %.4f, sensor noise %.4f): nothing added.",
               r_final, noise_nrms);
    else if (at_model_floor)
      snprintf(out->verdict, sizeof out->verdict,
               "The declared model explains the record to the level of its own numerical and discretisation error "
               "(NRMS %.4f; sensor noise %.4f, with the model's error %.4f): nothing added. More springs or tighter "
               "tolerances are needed to look further.", r_final, noise_nrms, out->sigma_j);
    else
      snprintf(out->verdict, sizeof out->verdict,
               "Unexplained: no catalogued effect explains the residual on held-out data (NRMS %.4f, %.1f x the sensor "
               "noise %.4f; residual correlation time %.3g s): the missing physics is outside the catalogue.",
               r_final, noise_nrms > 0 ? r_final / noise_nrms : INFINITY, noise_nrms, out->features.resid_corr_time);
  } else {
    size_t l = 0;
    l += (size_t)snprintf(out->verdict + l, sizeof out->verdict - l, "Added:");
    for (int k = 0; k < out->n_kept && l < sizeof out->verdict; ++k)
      l += (size_t)snprintf(out->verdict + l, sizeof out->verdict - l, "%s %s", k ? "," : "", wr_effect_name(out->kept[k]));
    if (l < sizeof out->verdict)
      snprintf(out->verdict + l, sizeof out->verdict - l, ". NRMS of theta %.4f -> %.4f (sensor noise %.4f)%s",
               out->declared.after.nrms_theta, r_final, noise_nrms,
               at_noise ? ": the residual is now at the noise level."
                        : ": a residual above the noise remains, unexplained by the catalogue.");
  }
  if (out->interrupted) {
    char pre[64];
    int lp = out->interrupted > 0
                 ? snprintf(pre, sizeof pre, "Interrupted in round %d (nothing decided in it). ", out->interrupted)
                 : snprintf(pre, sizeof pre, "Interrupted after the rounds (the kept effects stand). ");
    size_t lv = strlen(out->verdict), cap = sizeof out->verdict - 1;
    if ((size_t)lp + lv > cap) lv = cap - (size_t)lp;
    memmove(out->verdict + lp, out->verdict, lv);
    memcpy(out->verdict, pre, (size_t)lp);
    out->verdict[lp + lv] = 0;
    wr_interrupt_clear(); /* the report's two runs below run whole; the caller sees out->interrupted */
  }
  /* series for the report */
  wr_table r1, r2;
  wr_fit_metrics m1, m2;
  wr_fit_evaluate(&out->declared.def, &out->declared.extra, rec, g.o.use_channels, &m1, &r1, err);
  wr_fit_evaluate(&out->final.def, &out->final.extra, rec, g.o.use_channels, &m2, &r2, err);
  wr_table *s = &out->series;
  wr_table_add_col(s, "t", "s");
  wr_table_add_col(s, "theta_data", "rad");
  wr_table_add_col(s, "theta_declared", "rad");
  wr_table_add_col(s, "theta_final", "rad");
  wr_table_add_col(s, "residual_declared", "rad");
  wr_table_add_col(s, "residual_final", "rad");
  for (size_t i = 0; i < r1.nrows && i < r2.nrows; ++i) {
    double row[6] = {wr_table_at(&r1, i, 0), wr_table_at(&r1, i, 1), wr_table_at(&r1, i, 2), wr_table_at(&r2, i, 2),
                     wr_table_at(&r1, i, 3), wr_table_at(&r2, i, 3)};
    if (wr_table_push(s, row) != WR_OK) break;
  }
  wr_table_free(&r1);
  wr_table_free(&r2);
  free(g.mask[0]), free(g.mask[1]);
  pthread_mutex_destroy(&g.lock);
  out->noise = rec->noise;
  out->noise_nrms = noise_nrms;
  out->holdout_gain = g.o.holdout_gain;
  out->n_search = g.o.n_search;
  out->seconds = now_s() - t_start;
  wr_error_clear(err);
  return WR_OK;
}

/* ---- reports ----------------------------------------------------------------------------- */
static const char *flex_law_name(int law) {
  return law == WR_MODAL_DAMPING_STIFFNESS ? "stiffness-proportional damping" : "a damping ratio per mode";
}

static double noise_nrms(const wr_diagnosis *d) { return d->noise_nrms > 0 ? d->noise_nrms : NAN; }

static void fmt_values(const wr_effect_trial *t, const wr_model_def *d, char *buf, size_t n) {
  size_t l = 0;
  buf[0] = '\0';
  for (int k = 0; k < t->np && l < n; ++k)
    l += (size_t)snprintf(buf + l, n - l, "%s%s = %.4g %s", k ? ", " : "", wr_param_describe(t->ids[k])->name, t->value[k],
                          wr_param_unit(t->ids[k], &d->units));
}

void wr_diagnosis_write_markdown(const wr_diagnosis *d, const wr_model_def *def, const char *case_path,
                                 const char *data_path, FILE *f) {
  fprintf(f, "# winkrock diagnose\n\n- case: `%s`\n- data: `%s`\n", case_path ? case_path : "", data_path ? data_path : "");
  fprintf(f, "- %d model runs in %.1f s (%.3f s per run)\n\n", d->runs, d->seconds, d->runs ? d->seconds / d->runs : 0);
  fprintf(f, "## Declared model, fitted\n\n| parameter | declared | fitted | unit |\n|---|---:|---:|---|\n");
  for (int k = 0; k < d->declared.np; ++k)
    fprintf(f, "| %s | %.6g | %.6g | %s |\n", wr_param_describe(d->declared.ids[k])->name, d->declared.start[k],
            d->declared.value[k], wr_param_unit(d->declared.ids[k], &def->units));
  const wr_fit_metrics *a = &d->declared.after;
  fprintf(f, "\nPad damping law: %s (declared fit J: Hunt-Crossley %.4g, Kelvin-Voigt %.4g). N = %d springs (theta moves by "
             "%.2g rad at 2N). The declared fit took %d runs, %.1f s.\n",
          law_name(d->law), d->law_j[WR_DASHPOT_HUNT_CROSSLEY], d->law_j[WR_DASHPOT_KELVIN_VOIGT], d->springs,
          d->discretisation_noise, d->base_runs, d->base_seconds);
  if (isfinite(d->polish_j_before) && isfinite(d->polish_j_after))
    fprintf(f, "\nThe kept model refitted from the pad's damping ladder (at the declared and the fitted modulus): "
               "J %.5g -> %.5g (%d runs; kept only when lower).\n", d->polish_j_before, d->polish_j_after, d->polish_runs);
  else if (isfinite(d->polish_j_before))
    fprintf(f, "\nThe kept model's refit from the pad's damping ladder failed or was interrupted: not used.\n");
  char stages[400];
  if (d->n_search > 0)
    snprintf(stages, sizeof stages, "The screening is in two stages: every entry's start points are evaluated (in "
             "the first round with each pad damping law), and the %d best by them, and every entry whose evidence "
             "points to it or whose start cuts the other law's J below half of its base's, get the local search.",
             d->n_search);
  else
    snprintf(stages, sizeof stages, "Every entry gets the local search.");
  fprintf(f, "\nNRMS(theta) %.4f (%.1f x the sensor noise), peak envelope %.4f, T/4 error rms %.4f (max %+.4f)", a->nrms_theta,
          d->noise > 0 ? a->nrms_theta / noise_nrms(d) : INFINITY, a->peak_env, a->qp_rms, a->qp_max);
  if (isfinite(a->rms_tendon)) fprintf(f, ", tendon rms %.4g %s", a->rms_tendon, def->units.force);
  if (isfinite(a->rms_led)) fprintf(f, ", LED rms %.4g %s", a->rms_led, def->units.length);
  fprintf(f, "\n\n## Effects tried\n\nEach effect is fitted jointly with the pad's modulus and damping (and the effects "
             "kept before it) on the whole record, from the starts its evidence implies. Three tests, all needed: "
             "(1) the BIC change for Gaussian errors of the known noise level, dBIC = n (J_after^2 - J_before^2) / sigma^2 + "
             "k ln n < -10, sigma = J_noise (below): theta's sigma^2 = sensor noise^2 + numerical noise^2 + discretisation "
             "noise^2 (%.3g, %.3g and %.3g rad; of the declared fit's residual, %.3g rad RMS lies along the N -> 2N change "
             "of theta and %.3g off it) with the other channels' sensor noise as they enter J; "
             "(2) held out: refitted on each half of the record (split at %.2f s; the motion's halves when the body "
             "comes to rest before the record's midpoint) and scored on the other, the summed held-out J^2 above "
             "the noise (2 J_noise^2) must fall below %.2f of the current model's; (3) the discrepancy BIC: the misfit "
             "above the noise taken as model discrepancy of unknown level, n_eff ln((J_after^2 - J_noise^2) / "
             "(J_before^2 - J_noise^2)) + k ln n_eff < -10 (J_noise = %.3g: sigma in units of J with the LED and "
             "tendon channels' sensor noise as they enter J; each excess at least J_noise^2 / 10), with "
             "n_eff = max(T / (2 tau_c), half cycles) = %.1f independent samples (tau_c = %.3g s, the first zero of the "
             "residual's autocorrelation; %d half cycles). The known-noise BIC alone counts model-form error as evidence; the held-out "
             "test does not, since a parameter that soaks up the misfit of one half does not carry to the other, and "
             "(3) asks that the effect remove a material part of the residual, not 5%% of a misfit twenty times the noise. "
             "Rounds after the first try only the first round's candidates that passed (1). %s\n\n",
          d->noise, d->numerical_noise, d->discretisation_noise, d->resid_along_disc, d->resid_beyond_disc,
          d->holdout_split, d->holdout_gain, d->j_floor, d->n_eff, d->features.resid_corr_time, d->features.n_half, stages);
  fprintf(f, "| round | effect | evidence | error before | error after | dBIC | discrepancy dBIC | held-out J^2 before -> after | fitted value | kept |\n"
             "|---:|---|---|---:|---:|---:|---:|---|---|---|\n");
  for (int t = 0; t < d->n_trials; ++t) {
    const wr_effect_trial *tr = &d->trials[t];
    char v[200], cv[120];
    fmt_values(tr, def, v, sizeof v);
    if (tr->cv_done)
      snprintf(cv, sizeof cv, "%.3g -> %.3g%s", tr->cv_before, tr->cv_after, tr->cv_pass ? "" : " (fails)");
    else snprintf(cv, sizeof cv, "-");
    fprintf(f, "| %d | %s | %s | %.4f | %.4f | %.1f | %.1f | %s | %s | %s |\n", tr->round, wr_effect_name(tr->effect),
            tr->evidence, tr->error_before, tr->error_after, tr->dbic, tr->dbic_disc, cv, v,
            tr->kept ? "**yes**"
                     : (tr->dropped ? "dropped: not needed once the others were refitted"
                                    : (tr->searched ? "no" : "no (start points only: not among the best by them, its evidence weak)")));
  }
  if (d->ambiguity[0]) fprintf(f, "\nNot distinguishable by this record: %s.\n", d->ambiguity);
  fprintf(f, "\n## Final\n\n| parameter | value | unit |\n|---|---:|---|\n");
  for (int k = 0; k < d->final.np; ++k)
    fprintf(f, "| %s | %.6g | %s |\n", wr_param_describe(d->final.ids[k])->name, d->final.value[k],
            wr_param_unit(d->final.ids[k], &def->units));
  if ((int)d->final.def.pad.law != d->law)
    fprintf(f, "\nPad damping law of the final fit: %s (the refinement with the effects tried both laws).\n",
            law_name(d->final.def.pad.law));
  if (d->final.def.flex.modes > 0 && def->flex.modes <= 0)
    fprintf(f, "\nFlexible column of the final fit: %d mode%s, %s (flexible.damping is the first mode's ratio).\n",
            d->final.def.flex.modes, d->final.def.flex.modes > 1 ? "s" : "", flex_law_name(d->final.def.flex.damping_law));
  fprintf(f, "\nError before/after: NRMS(theta) %.4f -> %.4f; peak envelope %.4f -> %.4f; T/4 rms %.4f -> %.4f; "
             "J (the fit's objective, over the channels it weighs) %.4g -> %.4g\n\n%s\n",
          d->declared.after.nrms_theta, d->final.after.nrms_theta, d->declared.after.peak_env, d->final.after.peak_env,
          d->declared.after.qp_rms, d->final.after.qp_rms, d->declared.after.objective, d->final.after.objective,
          d->verdict);
}


void wr_diagnosis_write_json(const wr_diagnosis *d, const wr_model_def *def, const char *case_path,
                             const char *data_path, FILE *f) {
  fputs("{\"case\": ", f); wr_json_str(f, case_path);
  fputs(", \"data\": ", f); wr_json_str(f, data_path);
  fprintf(f, ", \"runs\": %d, \"seconds\": %.3f, \"criterion\": \"BIC with known noise (dBIC < -10), held-out halves "
             "(held-out J^2 above the noise, 2 j_noise^2, below %.2f of the current model's) and the discrepancy "
             "BIC (the misfit above j_noise, of unknown level, n_eff = T / (2 tau_c); < -10)\"", d->runs, d->seconds,
          d->holdout_gain);
  fputs(", \"pad_law\": ", f); wr_json_str(f, law_name(d->law));
  fprintf(f, ", \"springs\": %d, \"base_runs\": %d, \"base_seconds\": %.3f", d->springs, d->base_runs, d->base_seconds);
  fputs(", \"discretisation_noise\": ", f); wr_json_num(f, d->discretisation_noise);
  fputs(", \"tendon_discretisation\": ", f); wr_json_num(f, d->tendon_disc);
  fputs(", \"resid_along_disc\": ", f); wr_json_num(f, d->resid_along_disc);
  fputs(", \"resid_beyond_disc\": ", f); wr_json_num(f, d->resid_beyond_disc);
  fputs(", \"declared_over_noise\": ", f); wr_json_num(f, d->declared.after.nrms_theta / noise_nrms(d));
  fputs(", \"sensor_noise\": ", f); wr_json_num(f, d->noise);
  fputs(", \"j_noise\": ", f); wr_json_num(f, d->j_floor);
  fputs(", \"holdout_split\": ", f); wr_json_num(f, d->holdout_split);
  fputs(", \"motion_end\": ", f); wr_json_num(f, d->motion_end);
  fputs(", \"n_eff\": ", f); wr_json_num(f, d->n_eff);
  fprintf(f, ", \"interrupted\": %d", d->interrupted);
  fputs(", \"resid_corr_time\": ", f); wr_json_num(f, d->features.resid_corr_time);
  fputs(", \"numerical_noise\": ", f); wr_json_num(f, d->numerical_noise);
  fputs(", \"base_parameters\": [", f);
  for (int k = 0; k < d->declared.np; ++k) {
    if (k) fputs(", ", f);
    wr_json_str(f, wr_param_describe(d->declared.ids[k])->name);
  }
  fputs("], \"declared_objective\": ", f); wr_json_num(f, d->declared.after.objective);
  fputs(", \"polish\": {\"objective_before\": ", f); wr_json_num(f, d->polish_j_before);
  fputs(", \"objective_after\": ", f); wr_json_num(f, d->polish_j_after);
  fprintf(f, ", \"runs\": %d}", d->polish_runs);
  fputs(", \"steps\": [", f);
  for (int t = 0; t < d->n_trials; ++t) {
    const wr_effect_trial *tr = &d->trials[t];
    fprintf(f, "%s{\"round\": %d, \"effect\": ", t ? ", " : "", tr->round);
    wr_json_str(f, wr_effect_name(tr->effect));
    fputs(", \"evidence\": ", f); wr_json_str(f, tr->evidence);
    fputs(", \"error_before\": ", f); wr_json_num(f, tr->error_before);
    fputs(", \"error_after\": ", f); wr_json_num(f, tr->error_after);
    fputs(", \"objective_before\": ", f); wr_json_num(f, tr->j_before);
    fputs(", \"objective_after\": ", f); wr_json_num(f, tr->j_after);
    fputs(", \"dbic\": ", f); wr_json_num(f, tr->dbic);
    fputs(", \"dbic_disc\": ", f); wr_json_num(f, tr->dbic_disc);
    fputs(", \"parameter\": ", f); wr_json_str(f, tr->np ? wr_param_describe(tr->ids[0])->name : "");
    fputs(", \"value\": ", f); wr_json_num(f, tr->np ? tr->value[0] : NAN);
    fputs(", \"unit\": ", f); wr_json_str(f, tr->np ? wr_param_unit(tr->ids[0], &def->units) : "");
    fputs(", \"values\": {", f);
    for (int k = 0; k < tr->np; ++k) {
      if (k) fputs(", ", f);
      wr_json_str(f, wr_param_describe(tr->ids[k])->name);
      fputs(": ", f);
      wr_json_num(f, tr->value[k]);
    }
    fputs("}", f);
    for (int k = 0; k < tr->np; ++k)
      if (tr->ids[k] == WR_PAR_EI_FACTOR) {
        fputs(", \"frequency_hz\": ", f);
        wr_json_num(f, wr_effect_flex_frequency(def, tr->value[k]));
      }
    const wr_effect_entry *en = wr_effect_entry_get(tr->effect);
    if (en && en->n_forms > 1) {
      fputs(", \"form\": ", f);
      wr_json_str(f, en->form_names[tr->form]);
    }
    fputs(", \"cv_before\": ", f); wr_json_num(f, tr->cv_done ? tr->cv_before : NAN);
    fputs(", \"cv_after\": ", f); wr_json_num(f, tr->cv_done ? tr->cv_after : NAN);
    fprintf(f, ", \"runs\": %d, \"searched\": %s, \"other_law\": %s, \"kept\": %s, \"dropped\": %s}", tr->runs,
            tr->searched ? "true" : "false", tr->other_law ? "true" : "false", tr->kept ? "true" : "false",
            tr->dropped ? "true" : "false");
  }
  fputs("], \"final_parameters\": {", f);
  for (int k = 0; k < d->final.np; ++k) {
    if (k) fputs(", ", f);
    wr_json_str(f, wr_param_describe(d->final.ids[k])->name);
    fputs(": ", f);
    wr_json_num(f, d->final.value[k]);
  }
  fputs("}, \"error_before\": ", f); wr_json_num(f, d->declared.after.nrms_theta);
  fputs(", \"error_after\": ", f); wr_json_num(f, d->final.after.nrms_theta);
  fputs(", \"final_objective\": ", f); wr_json_num(f, d->final.after.objective);
  fputs(", \"verdict\": ", f); wr_json_str(f, d->verdict);
  fputs(", \"final_pad_law\": ", f); wr_json_str(f, law_name(d->final.def.pad.law));
  fprintf(f, ", \"final_flex\": {\"modes\": %d, \"damping_law\": ", d->final.def.flex.modes > 0 ? d->final.def.flex.modes : 0);
  wr_json_str(f, d->final.def.flex.modes > 0 ? flex_law_name(d->final.def.flex.damping_law) : "");
  fputs("}", f);
  fputs(", \"ambiguity\": ", f); wr_json_str(f, d->ambiguity);
  if (d->twin >= 0) {
    fputs(", \"twin\": {\"effect\": ", f); wr_json_str(f, wr_effect_name(d->twin));
    const wr_effect_entry *tw = wr_effect_entry_get(d->twin);
    fputs(", \"parameter\": ", f); wr_json_str(f, wr_param_describe(tw->ids[0])->name);
    fputs(", \"value\": ", f); wr_json_num(f, d->twin_value);
    fputs(", \"error_after\": ", f); wr_json_num(f, d->twin_error);
    fputs(", \"dbic\": ", f); wr_json_num(f, d->twin_dbic);
    fputs(", \"dbic_disc\": ", f); wr_json_num(f, d->twin_dbic_disc);
    fprintf(f, ", \"alike\": %s}", d->twin_alike ? "true" : "false");
  }
  fputs("}\n", f);
}
