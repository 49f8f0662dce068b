/* The data-side analysis of a record: include/winkrock/analyze.h has the
 * equations (thesis Eq 3-17..3-19, 3-21..3-23, 2-17, 2-19). */
#include "winkrock/analyze.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "search.h"

wr_analyze_opts wr_default_analyze_opts(void) {
  wr_analyze_opts o = {.slope_theta_min = 0.005, .theta_floor = 0};
  return o;
}

void wr_analysis_free(wr_analysis *a) {
  if (!a) return;
  wr_series_summary_free(&a->sum);
  wr_table_free(&a->series);
  wr_table_free(&a->impacts);
  wr_table_free(&a->half);
  memset(a, 0, sizeof *a);
}

wr_status wr_analyze(const wr_record *rec, const wr_model_def *def, const wr_analyze_opts *opts_in,
                     wr_analysis *a, wr_error *err) {
  if (!rec || !def || !a) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(a, 0, sizeof *a);
  wr_table_init(&a->series);
  wr_table_init(&a->impacts);
  wr_table_init(&a->half);
  wr_analyze_opts o = opts_in ? *opts_in : wr_default_analyze_opts();
  const wr_units *u = &def->units;
  double g = u->g;
  wr_rigid_props rp = wr_body_rigid_props(&def->body, g);
  int body = def->body.mass > 0 && isfinite(rp.I_o) && rp.I_o > 0;
  if (!body) rp.I_o = rp.R = rp.alpha = rp.mass = rp.p = NAN; /* no specimen given */
  a->I_o = rp.I_o, a->R = rp.R, a->alpha = rp.alpha, a->mass = rp.mass;
  a->s1 = a->s2 = a->xi = a->cor_decay = a->cor_mean = NAN;
  size_t n = rec->n;
  a->theta_floor = o.theta_floor > 0 ? o.theta_floor : fmax(0.01 * fabs(rec->theta0), 4 * rec->noise);
  wr_status st = wr_series_impacts(rec->t, rec->theta, rec->theta_dot, n, body ? rp.I_o : 0, a->theta_floor, &a->sum, err);
  if (st != WR_OK) return st;
  for (size_t k = 0; !body && k < a->sum.n_impacts; ++k) a->sum.impacts[k].dK = NAN;

  /* series with base forces (Eq 3-17..3-19) and the LED neutral axis */
  wr_table *s = &a->series;
  wr_table_add_col(s, "t", "s");
  wr_table_add_col(s, "theta", "rad");
  wr_table_add_col(s, "theta_dot", "rad/s");
  wr_table_add_col(s, "theta_ddot", "rad/s^2");
  wr_table_add_col(s, "Fh", u->force);
  wr_table_add_col(s, "Fv", u->force);
  wr_table_add_col(s, "Ftot", u->force);
  int c_na = rec->n_leds >= 2 ? wr_table_add_col(s, "na_led", u->length) : -1;
  int c_td = rec->tendon ? wr_table_add_col(s, "tendon_force", u->force) : -1;
  double *ft = malloc(n * sizeof *ft);
  if (!ft) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  for (size_t i = 0; i < n && st == WR_OK; ++i) {
    /* smoothed velocity, raw acceleration (second difference), as the thesis
     * did so as not to flatten the impulsive peaks (section 3.7.2) */
    size_t j = i == 0 ? 1 : (i + 1 == n ? n - 2 : i);
    double h1 = rec->t[j] - rec->t[j - 1], h2 = rec->t[j + 1] - rec->t[j];
    double al = 2 * ((rec->theta[j + 1] - rec->theta[j]) / h2 - (rec->theta[j] - rec->theta[j - 1]) / h1) / (h1 + h2);
    double th = rec->theta[i], om = rec->theta_dot[i];
    double S = th > 0 ? 1.0 : (th < 0 ? -1.0 : 0.0), ang = rp.alpha - fabs(th);
    double fh = rp.mass * (S * rp.R * om * om * sin(ang) + rp.R * al * cos(ang));
    double fv = rp.mass * (g - rp.R * om * om * cos(ang) + S * rp.R * al * sin(ang));
    ft[i] = sqrt(fh * fh + fv * fv);
    double row[16] = {rec->t[i], th, om, al, fh, fv, ft[i]};
    if (c_na >= 0) {
      double dy[WR_RECORD_MAX_LEDS];
      for (int l = 0; l < rec->n_leds; ++l) dy[l] = rec->led_dy[l][i];
      row[c_na] = wr_led_neutral_axis(rec->led_x, dy, rec->n_leds, 10 * def->body.half_width);
    }
    if (c_td >= 0) row[c_td] = rec->tendon[i];
    st = wr_table_push(s, row);
  }

  /* impacts: first-phase peak force and the slopes s1, s2 */
  wr_table *it = &a->impacts;
  wr_table_add_col(it, "t", "s");
  wr_table_add_col(it, "theta_dot_approach", "rad/s");
  wr_table_add_col(it, "theta_dot_depart", "rad/s");
  wr_table_add_col(it, "cor", "1");
  wr_table_add_col(it, "dK", u->energy);
  wr_table_add_col(it, "Ft_impact", u->force);
  wr_table_add_col(it, "theta_before", "rad");
  wr_table_add_col(it, "cor_eq3_23", "1");
  size_t ni = a->sum.n_impacts;
  double sxy1 = 0, sxx1 = 0, sxy2 = 0, sxx2 = 0, cor_sum = 0;
  int ncor = 0;
  double *fimp = calloc(ni ? ni : 1, sizeof *fimp), *thb = calloc(ni ? ni : 1, sizeof *thb);
  if (!fimp || !thb) st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  for (size_t k = 0; k < ni && st == WR_OK; ++k) {
    const wr_impact *im = &a->sum.impacts[k];
    /* the half cycle that ends at this impact */
    double tpk = rec->t[0], thpk = rec->theta0;
    for (size_t h = 0; h < a->sum.n_half; ++h)
      if (fabs(a->sum.half[h].t_zero - im->t) < 1e-12) tpk = a->sum.half[h].t_peak, thpk = a->sum.half[h].theta_peak;
    size_t ic = wr_first_at_or_after(rec->t, n, im->t);
    /* first phase: from the approach-velocity sample to the crossing, +-1 sample */
    size_t lo = wr_first_at_or_after(rec->t, n, tpk), iv = lo;
    for (size_t i = lo; i < ic && i < n; ++i)
      if (fabs(rec->theta_dot[i]) > fabs(rec->theta_dot[iv])) iv = i;
    size_t from = iv > 0 ? iv - 1 : 0, to = ic + 1 < n ? ic + 1 : n - 1;
    double fmx = 0;
    for (size_t i = from; i <= to; ++i) fmx = fmax(fmx, ft[i]);
    fimp[k] = body ? fmx : NAN;
    thb[k] = thpk;
    if (isfinite(im->cor)) cor_sum += im->cor, ++ncor;
    if (body && fabs(thpk) > o.slope_theta_min) {
      double v = fabs(im->theta_dot_approach);
      sxy1 += fmx * v, sxx1 += v * v;
      sxy2 += im->dK * fmx, sxx2 += fmx * fmx;
      a->n_slope++;
    }
  }
  if (a->n_slope >= 2 && sxx1 > 0 && sxx2 > 0) {
    a->s1 = sxy1 / sxx1;
    a->s2 = sxy2 / sxx2;
  }
  if (ncor) a->cor_mean = cor_sum / ncor;
  for (size_t k = 0; k < ni && st == WR_OK; ++k) {
    const wr_impact *im = &a->sum.impacts[k];
    double v = fabs(im->theta_dot_approach);
    double r323 = isfinite(a->s1) && v > 0 ? 1 - 2 * a->s1 * a->s2 / (rp.I_o * v) : NAN;
    double row[8] = {im->t, im->theta_dot_approach, im->theta_dot_depart, im->cor, im->dK, fimp[k], thb[k], r323};
    st = wr_table_push(it, row);
  }
  free(fimp);
  free(thb);
  free(ft);

  /* half cycles with the per-half-cycle damping (Eq 2-17, n = 1) and the
   * record's xi and decay-equivalent COR (Eq 2-17, 2-19) */
  wr_table *hc = &a->half;
  wr_table_add_col(hc, "t_peak", "s");
  wr_table_add_col(hc, "theta_peak", "rad");
  wr_table_add_col(hc, "t_zero", "s");
  wr_table_add_col(hc, "quarter_period", "s");
  wr_table_add_col(hc, "xi", "1");
  for (size_t h = 0; h < a->sum.n_half && st == WR_OK; ++h) {
    const wr_half_cycle *c = &a->sum.half[h];
    double xi = NAN;
    if (h + 1 < a->sum.n_peaks) xi = log(fabs(a->sum.theta_peaks[h] / a->sum.theta_peaks[h + 1])) / M_PI;
    double row[5] = {c->t_peak, c->theta_peak, c->t_zero, c->quarter_period, xi};
    st = wr_table_push(hc, row);
  }
  size_t np = a->sum.n_peaks;
  if (np >= 2) {
    double th0 = fabs(a->sum.theta_peaks[0]), thn = fabs(a->sum.theta_peaks[np - 1]);
    double nh = (double)(np - 1);
    a->xi = log(th0 / thn) / (M_PI * nh);
    double e0 = 1 - pow(1 - th0 / rp.alpha, 2), en = 1 - pow(1 - thn / rp.alpha, 2);
    if (e0 > 0 && en > 0) a->cor_decay = pow(en / e0, 1.0 / nh);
  }
  if (st != WR_OK) /* a push failed: out of memory */
    return wr_error_set(err, st, "", NAN, "analysis of '%s': out of memory for its tables", rec->source);
  return st;
}
