/* winkrock: impacts, peaks and quarter periods of a rocking series.
 * Definitions: include/winkrock/series.h (MODEL.md section 3). */
#include "winkrock/series.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "search.h"

/* A maximal run of samples whose non-zero values share one sign. */
typedef struct seg {
  int sign;
  size_t first, last; /* sample range searched for the extreme */
  size_t ipk;         /* sample of largest |theta| */
  double amp;         /* |theta[ipk]| */
} seg;

/* The sign change that ends segment k. */
typedef struct crossing {
  double t;
  size_t appr_end;  /* last sample of the approach window */
  size_t dep_start; /* first sample of the departure window */
} crossing;

/* Segments of one sign kept after the noise floor (one half cycle). */
typedef struct group {
  int sign;
  size_t last_seg; /* last retained raw segment; the crossing after it ends the group */
  size_t ipk;
  double amp;
} group;

static int sgn(double x) { return (x > 0.0) - (x < 0.0); }

void wr_series_summary_free(wr_series_summary *s) {
  if (!s) return;
  free(s->impacts);
  free(s->half);
  free(s->t_peaks);
  free(s->theta_peaks);
  memset(s, 0, sizeof *s);
}

static wr_status check_samples(const double *t, const double *theta,
                               const double *theta_dot, size_t n, wr_error *err) {
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(t[i]))
      return wr_error_set(err, WR_ERR_DATA, "t", NAN,
                          "non-finite time at sample %zu", i);
    if (!isfinite(theta[i]))
      return wr_error_set(err, WR_ERR_DATA, "theta", t[i],
                          "non-finite theta at sample %zu (t = %g)", i, t[i]);
    if (theta_dot && !isfinite(theta_dot[i]))
      return wr_error_set(err, WR_ERR_DATA, "theta_dot", t[i],
                          "non-finite theta_dot at sample %zu (t = %g)", i, t[i]);
    if (i > 0 && t[i] < t[i - 1])
      return wr_error_set(err, WR_ERR_DATA, "t", t[i],
                          "time decreases at sample %zu (%g after %g)", i, t[i],
                          t[i - 1]);
  }
  if (!(t[n - 1] > t[0]))
    return wr_error_set(err, WR_ERR_DATA, "t", t[0],
                        "time span is zero (all %zu samples at t = %g)", n, t[0]);
  return WR_OK;
}

/* Central differences; neighbours at the same time (impact rows) are skipped,
 * one-sided at the ends, and one-sided next to a sign change of theta so
 * that no difference straddles an impact (the velocity jumps there).
 * Requires t[n-1] > t[0]. */
static void estimate_rate(const double *t, const double *theta, size_t n, double *v) {
  for (size_t i = 0; i < n; ++i) {
    size_t lo = i, hi = i;
    while (lo > 0 && t[lo] == t[i]) --lo;
    if (t[lo] == t[i]) lo = i;
    while (hi + 1 < n && t[hi] == t[i]) ++hi;
    if (t[hi] == t[i]) hi = i;
    int s = sgn(theta[i]);
    int cross_lo = s != 0 && sgn(theta[lo]) == -s;
    int cross_hi = s != 0 && sgn(theta[hi]) == -s;
    if (cross_lo && !cross_hi && hi != i) lo = i;
    if (cross_hi && !cross_lo && lo != i) hi = i;
    if (lo == i && hi == i) { /* cannot happen with a positive time span */
      v[i] = 0.0;
      continue;
    }
    v[i] = (theta[hi] - theta[lo]) / (t[hi] - t[lo]);
  }
}

/* The peak at sample i, refined by the parabola through i-1, i, i+1 when
 * the three times are distinct and the vertex lies between the outer two
 * and is not smaller in magnitude than the sample. */
static void refine_peak(const double *t, const double *theta, size_t n, size_t i,
                        double *tp, double *thp) {
  *tp = t[i];
  *thp = theta[i];
  if (i == 0 || i + 1 >= n) return;
  double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
  if (!(h1 > 0.0) || !(h2 > 0.0)) return;
  double d1 = (theta[i] - theta[i - 1]) / h1;
  double d2 = (theta[i + 1] - theta[i]) / h2;
  double a = (d2 - d1) / (h1 + h2);    /* half the curvature */
  double b = (d1 * h2 + d2 * h1) / (h1 + h2); /* slope at t[i] */
  if (a == 0.0 || sgn(a) == sgn(theta[i])) return;
  double dt = -b / (2.0 * a);
  if (dt < -h1 || dt > h2) return;
  double v = theta[i] - b * b / (4.0 * a);
  if (fabs(v) < fabs(theta[i])) return;
  *tp = t[i] + dt;
  *thp = v;
}

/* Sample of largest |v| in [lo, hi] (signed value). */
static double window_max(const double *v, size_t lo, size_t hi) {
  double best = v[lo];
  for (size_t i = lo + 1; i <= hi; ++i)
    if (fabs(v[i]) > fabs(best)) best = v[i];
  return best;
}

wr_status wr_series_impacts(const double *t, const double *theta,
                            const double *theta_dot, size_t n, double I_o,
                            double theta_floor, wr_series_summary *out,
                            wr_error *err) {
  wr_status st = WR_OK;
  double *rate = NULL;
  seg *segs = NULL;
  crossing *cross = NULL;
  group *groups = NULL;
  const double *v = theta_dot;
  size_t nseg = 0, ngr = 0;

  wr_error_clear(err);
  if (!out) return wr_error_set(err, WR_ERR_INPUT, "out", NAN, "no summary to fill");
  memset(out, 0, sizeof *out);
  if (!t || !theta)
    return wr_error_set(err, WR_ERR_INPUT, t ? "theta" : "t", NAN, "series is NULL");
  if (!isfinite(I_o) || I_o < 0.0)
    return wr_error_set(err, WR_ERR_INPUT, "I_o", NAN,
                        "I_o must be finite and >= 0 (got %g)", I_o);
  if (!isfinite(theta_floor) || theta_floor < 0.0)
    return wr_error_set(err, WR_ERR_INPUT, "theta_floor", NAN,
                        "theta_floor must be finite and >= 0 (got %g)", theta_floor);
  if (n < 3)
    return wr_error_set(err, WR_ERR_DATA, "theta", NAN,
                        "series too short: %zu samples, need at least 3", n);
  st = check_samples(t, theta, theta_dot, n, err);
  if (st != WR_OK) return st;

  if (!v) {
    rate = malloc(n * sizeof *rate);
    if (!rate) {
      st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory (%zu samples)", n);
      goto cleanup;
    }
    estimate_rate(t, theta, n, rate);
    v = rate;
  }

  /* 1. raw segments and the crossings between them */
  segs = malloc(n * sizeof *segs);
  cross = malloc(n * sizeof *cross);
  groups = malloc(n * sizeof *groups);
  if (!segs || !cross || !groups) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory (%zu samples)", n);
    goto cleanup;
  }
  int cur = 0;          /* sign of the open segment, 0 before the first non-zero */
  size_t first = 0;     /* first sample of the open segment */
  size_t last_nz = 0;   /* last non-zero sample of the open segment */
  for (size_t i = 0; i < n; ++i) {
    int s = sgn(theta[i]);
    if (s == 0) continue;
    if (cur != 0 && s != cur) {
      size_t a = last_nz, b = i, z = b - a - 1, half = (z + 1) / 2;
      segs[nseg] = (seg){cur, first, a, 0, 0.0};
      if (z == 0)
        cross[nseg].t = t[a] + (t[b] - t[a]) * theta[a] / (theta[a] - theta[b]);
      else
        cross[nseg].t = 0.5 * (t[a + 1] + t[b - 1]);
      cross[nseg].appr_end = a + half;
      cross[nseg].dep_start = b - half;
      ++nseg;
      first = b;
    }
    cur = s;
    last_nz = i;
  }
  if (cur == 0) goto cleanup; /* theta identically zero: nothing to report */
  segs[nseg++] = (seg){cur, first, n - 1, 0, 0.0};
  for (size_t k = 0; k < nseg; ++k) {
    size_t ipk = segs[k].first;
    for (size_t i = segs[k].first + 1; i <= segs[k].last; ++i)
      if (fabs(theta[i]) > fabs(theta[ipk])) ipk = i;
    segs[k].ipk = ipk;
    segs[k].amp = fabs(theta[ipk]);
  }

  /* 2. half cycles: retained segments, same-sign neighbours merged */
  for (size_t k = 0; k < nseg; ++k) {
    if (segs[k].amp < theta_floor) continue;
    if (ngr > 0 && groups[ngr - 1].sign == segs[k].sign) {
      group *g = &groups[ngr - 1];
      g->last_seg = k;
      if (segs[k].amp > g->amp) {
        g->amp = segs[k].amp;
        g->ipk = segs[k].ipk;
      }
    } else {
      groups[ngr++] = (group){segs[k].sign, k, segs[k].ipk, segs[k].amp};
    }
  }
  if (ngr == 0) goto cleanup;

  out->t_peaks = malloc(ngr * sizeof *out->t_peaks);
  out->theta_peaks = malloc(ngr * sizeof *out->theta_peaks);
  out->half = malloc(ngr * sizeof *out->half);
  out->impacts = malloc(ngr * sizeof *out->impacts);
  if (!out->t_peaks || !out->theta_peaks || !out->half || !out->impacts) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory (%zu half cycles)", ngr);
    goto cleanup;
  }

  for (size_t k = 0; k < ngr; ++k) {
    const group *g = &groups[k];
    int has_cross = g->last_seg + 1 < nseg;
    if (!has_cross && g->ipk + 1 >= n) continue; /* series ends before the peak */
    double tp, thp;
    refine_peak(t, theta, n, g->ipk, &tp, &thp);
    out->t_peaks[out->n_peaks] = tp;
    out->theta_peaks[out->n_peaks] = thp;
    out->n_peaks++;
    if (!has_cross) continue;
    const crossing *c = &cross[g->last_seg];
    out->half[out->n_half++] = (wr_half_cycle){tp, thp, c->t, c->t - tp};
    if (k + 1 < ngr) {
      double ap = window_max(v, g->ipk, c->appr_end);
      double dp = window_max(v, c->dep_start, groups[k + 1].ipk);
      wr_impact *im = &out->impacts[out->n_impacts++];
      im->t = c->t;
      im->theta_dot_approach = ap;
      im->theta_dot_depart = dp;
      im->cor = ap != 0.0 ? (dp / ap) * (dp / ap) : NAN;
      im->dK = 0.5 * I_o * (ap * ap - dp * dp);
    }
  }

cleanup:
  free(rate);
  free(segs);
  free(cross);
  free(groups);
  if (st != WR_OK) wr_series_summary_free(out);
  return st;
}

static double det3(const double M[3][3]) {
  return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
         M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
         M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
}

/* least-squares polynomial of degree `deg` (1 or 2) in x = t - tc through
 * (t, v) over [a, b]: coefficients c[0..deg]; 0 when the window holds fewer
 * than deg + 2 samples or the system is singular */
static int fit_poly(const double *t, const double *v, size_t n, double a, double b, double tc,
                    int deg, double *c) {
  size_t lo = wr_first_at_or_after(t, n, a);
  double h = 0.5 * (b - a); /* x scaled to O(1) for the normal equations */
  double S[5] = {0, 0, 0, 0, 0}, R[3] = {0, 0, 0};
  size_t m = 0;
  for (size_t j = lo; j < n && t[j] <= b; ++j, ++m) {
    double x = (t[j] - tc) / h, p = 1;
    for (int q = 0; q < 5; ++q) {
      if (q < 3) R[q] += p * v[j];
      S[q] += p;
      p *= x;
    }
  }
  if (m < (size_t)deg + 2) return 0;
  if (deg == 1) {
    double det = S[0] * S[2] - S[1] * S[1];
    if (!(fabs(det) > 0)) return 0;
    c[0] = (S[2] * R[0] - S[1] * R[1]) / det;
    c[1] = (S[0] * R[1] - S[1] * R[0]) / det / h;
    return 1;
  }
  /* normal equations A c = R with A_ij = S[i + j], by Cramer's rule */
  const double A[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
  double det = det3(A);
  if (!(fabs(det) > 0)) return 0;
  for (int k = 0; k < 3; ++k) {
    double M[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M[i][j] = j == k ? R[i] : A[i][j];
    c[k] = det3(M) / det / (k == 0 ? 1.0 : (k == 1 ? h : h * h));
  }
  return 1;
}

wr_status wr_series_impacts_fitted(const double *t, const double *theta,
                                   const double *theta_dot, size_t n, double I_o,
                                   double theta_floor, double guard, double window,
                                   wr_series_summary *out, wr_error *err) {
  if (!theta_dot || !(guard >= 0) || !isfinite(guard) || !(window > 0) || !isfinite(window)) {
    if (out) memset(out, 0, sizeof *out);
    return wr_error_set(err, WR_ERR_INPUT, !theta_dot ? "theta_dot" : "window", NAN,
                        "impact velocity fit needs theta_dot, guard >= 0 and window > 0 [s]");
  }
  wr_status st = wr_series_impacts(t, theta, theta_dot, n, I_o, theta_floor, out, err);
  if (st != WR_OK) return st;
  double dt_mean = (t[n - 1] - t[0]) / (double)(n - 1);
  for (size_t i = 0; i < out->n_impacts; ++i) {
    wr_impact *im = &out->impacts[i];
    double tc = im->t, tp = out->half[i].t_peak, tn = t[n - 1];
    for (size_t k = 0; k < out->n_peaks; ++k)
      if (out->t_peaks[k] > tc) {
        tn = out->t_peaks[k];
        break;
      }
    double sa = tc - tp, sd = tn - tc, c[3];
    double ga = fmin(guard, 0.1 * sa), wa = fmin(window, 0.5 * sa);
    double gd = fmin(guard, 0.1 * sd), wd = fmin(window, 0.5 * sd);
    /* the crossing of the approach branch: theta's quadratic over the last
     * 5 guards of the approach window (short: over a long window, a flexible
     * column's 86 ms, the quadratic misses theta's curvature by ~40 us at
     * the crossing) continued to zero by Newton steps from the sampled
     * crossing; kept when it moves the crossing by less than a sample
     * spacing (the chord across the velocity jump is off by at most
     * dt (w1 - w2) / (4 w2)) */
    double tcf = tc, wq = fmin(wa, 5 * ga);
    if (fit_poly(t, theta, n, tc - ga - wq, tc - ga, tc, 2, c)) {
      double x = 0;
      for (int it = 0; it < 3; ++it) {
        double f = c[0] + x * (c[1] + x * c[2]), df = c[1] + 2 * x * c[2];
        if (!(fabs(df) > 0)) break;
        x -= f / df;
      }
      if (isfinite(x) && fabs(x) <= dt_mean) tcf = tc + x;
    }
    /* velocities: lines through theta_dot (robust to the ringing) at the
     * crossing; both sides or neither (a side with too few samples would
     * put a window maximum over a fit) */
    double ca[3], cd[3];
    if (fit_poly(t, theta_dot, n, tcf - ga - wa, tcf - ga, tcf, 1, ca) &&
        fit_poly(t, theta_dot, n, tcf + gd, tcf + gd + wd, tcf, 1, cd)) {
      im->t = tcf;
      im->theta_dot_approach = ca[0];
      im->theta_dot_depart = cd[0];
      out->half[i].t_zero = tcf; /* the half cycle ends at the same crossing */
      out->half[i].quarter_period = tcf - tp;
    }
    double ap = im->theta_dot_approach, dp = im->theta_dot_depart;
    im->cor = ap != 0.0 ? (dp / ap) * (dp / ap) : NAN;
    im->dK = 0.5 * I_o * (ap * ap - dp * dp);
  }
  return WR_OK;
}
