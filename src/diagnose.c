/* The diagnose loop: fit the declared model, read the residual, try each
 * catalogued effect, keep what the BIC supports.  include/winkrock/diagnose.h
 * states the procedure; docs/measured.md the reasoning. */
#include "winkrock/diagnose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "winkrock/modes.h"
#include "json.h"
#include "winkrock/series.h"

static const char *const EFFECT_NAMES[WR_EFF_COUNT] = {
    [WR_EFF_INCLINATION] = "base inclination",
    [WR_EFF_CG_OFFSET] = "centre-of-mass offset",
    [WR_EFF_PAD_LEFT] = "left pad stiffness",
    [WR_EFF_PAD_RIGHT] = "right pad stiffness",
    [WR_EFF_FLEX_MODE] = "flexible column mode",
    [WR_EFF_VISCOUS] = "continuous viscous dissipation",
    [WR_EFF_FRICTION] = "friction / sliding",
    [WR_EFF_TENDON_EA] = "tendon stiffness EA",
    [WR_EFF_TENDON_PRESTRESS] = "tendon prestress",
    [WR_EFF_SENSOR] = "sensor offset",
    [WR_EFF_SENSOR_DRIFT] = "sensor drift",
};

const char *wr_effect_name(wr_effect_id e) { return (int)e >= 0 && e < WR_EFF_COUNT ? EFFECT_NAMES[e] : "?"; }

static int effect_params(wr_effect_id e, wr_param_id *ids) {
  switch (e) {
  case WR_EFF_INCLINATION: ids[0] = WR_PAR_PAD_INCLINATION; return 1;
  case WR_EFF_CG_OFFSET: ids[0] = WR_PAR_CG_X; return 1;
  case WR_EFF_PAD_LEFT: ids[0] = WR_PAR_PAD_LEFT; return 1;
  case WR_EFF_PAD_RIGHT: ids[0] = WR_PAR_PAD_RIGHT; return 1;
  case WR_EFF_FLEX_MODE: ids[0] = WR_PAR_EI_FACTOR, ids[1] = WR_PAR_MODE_DAMPING; return 2;
  case WR_EFF_VISCOUS: ids[0] = WR_PAR_RAYLEIGH; return 1;
  case WR_EFF_FRICTION: ids[0] = WR_PAR_PAD_FRICTION; return 1;
  case WR_EFF_TENDON_EA: ids[0] = WR_PAR_TENDON_EA; return 1;
  case WR_EFF_TENDON_PRESTRESS: ids[0] = WR_PAR_TENDON_PRESTRESS; return 1;
  case WR_EFF_SENSOR: ids[0] = WR_PAR_OFFSET; return 1;
  case WR_EFF_SENSOR_DRIFT: ids[0] = WR_PAR_DRIFT; return 1;
  default: return 0;
  }
}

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
  int cr = wr_table_col(res, "residual"), cm = wr_table_col(res, "theta_model");
  double *r = malloc(n * sizeof *r), *thm = malloc(n * sizeof *thm);
  if (!r || !thm) {
    free(r), free(thm);
    return;
  }
  for (size_t i = 0; i < n; ++i) r[i] = wr_table_at(res, i, cr), thm[i] = wr_table_at(res, i, cm);
  /* half-cycle asymmetry and amplitude trends */
  wr_series_summary sd, sm;
  wr_error e;
  double floor = fmax(0.01 * fabs(rec->theta0), 4 * rec->noise), th0 = fabs(rec->theta0);
  memset(&sd, 0, sizeof sd), memset(&sm, 0, sizeof sm);
  if (wr_series_impacts(rec->t, rec->theta, rec->theta_dot, n, 0, floor, &sd, &e) == WR_OK &&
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
  free(r), free(thm);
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

static void evidence_text(wr_effect_id e, const wr_residual_features *f, char *buf, size_t n) {
  switch (e) {
  case WR_EFF_INCLINATION:
  case WR_EFF_CG_OFFSET:
  case WR_EFF_PAD_LEFT:
  case WR_EFF_PAD_RIGHT:
    snprintf(buf, n, "half-cycle asymmetry (pos - neg): T/4 error %+.2f%%, peak error %+.2f%% (record's own T/4 asymmetry %+.2f%%)%s",
             100 * f->asym_qp, 100 * f->asym_peak, 100 * f->data_asym_qp,
             fabs(f->asym_qp) > 0.01 || fabs(f->asym_peak) > 0.01 ? ": points to it" : ": weak");
    break;
  case WR_EFF_FLEX_MODE:
    snprintf(buf, n, "residual spectral peak at %.3g Hz, %.3g x the median power above the rocking band%s",
             f->spec_freq, f->spec_ratio, f->spec_ratio > 30 ? ": points to it" : ": weak");
    break;
  case WR_EFF_VISCOUS:
    snprintf(buf, n, "peak error at small amplitudes %+.2f%% vs large %+.2f%% of theta0%s", 100 * f->decay_small,
             100 * f->decay_large, f->decay_small - f->decay_large > 0.005 ? ": model decays too slowly when small: points to it" : ": weak");
    break;
  case WR_EFF_FRICTION:
    snprintf(buf, n, "peak error at large amplitudes %+.2f%% of theta0%s", 100 * f->decay_large,
             fabs(f->decay_large) > 0.005 ? ": points to it" : ": weak");
    break;
  case WR_EFF_TENDON_EA:
  case WR_EFF_TENDON_PRESTRESS:
    snprintf(buf, n, "tendon channel NRMS %.3g; T/4 error vs amplitude slope %+.3g /rad%s", f->nrms_tendon, f->qp_trend,
             (isfinite(f->nrms_tendon) && f->nrms_tendon > 0.05) || fabs(f->qp_trend) > 1 ? ": points to it" : ": weak");
    break;
  case WR_EFF_SENSOR:
  case WR_EFF_SENSOR_DRIFT:
    snprintf(buf, n, "residual mean over the last third %+.3g rad, trend %+.3g rad/s", f->mean_resid, f->trend_resid);
    break;
  default: snprintf(buf, n, "-");
  }
}

/* the EI factor whose first fixed-base mode is at f_hz (EI scales omega^2) */
static double ei_for_frequency(const wr_model_def *d, double f_hz) {
  if (!d->has_geometry || !(f_hz > 0)) return NAN;
  wr_flex_def fx = d->flex;
  if (!(fx.modulus > 0)) fx.modulus = d->units.system == WR_UNITS_KIP_IN_S ? 3825.0 : 3825.0 * 6894757.29;
  if (fx.elements <= 0) fx.elements = 20;
  fx.ei_factor = 1;
  wr_modes m;
  wr_error e;
  memset(&m, 0, sizeof m);
  double ei = NAN;
  if (wr_column_modes(&d->geometry, &fx, 1, &m, &e) == WR_OK && m.n_modes >= 1) {
    double f1 = m.omega[0] / (2 * M_PI);
    ei = (f_hz / f1) * (f_hz / f1);
  }
  wr_modes_free(&m);
  return ei;
}

static int applicable(wr_effect_id e, const wr_model_def *d, const wr_diagnose_opts *o) {
  wr_param_id ids[2];
  int k = effect_params(e, ids);
  for (int j = 0; j < k; ++j)
    for (int b = 0; b < o->n_base; ++b)
      if (o->base[b] == ids[j]) return 0; /* already fitted */
  if ((e == WR_EFF_TENDON_EA || e == WR_EFF_TENDON_PRESTRESS) && d->n_tendons == 0) return 0;
  if (e == WR_EFF_FLEX_MODE && (!d->has_geometry || d->flex.modes > 0)) return 0;
  return 1;
}

/* BIC change for Gaussian errors of known level sigma_j (in units of J):
 * -2 ln L = n J^2 / sigma_j^2 + const, so dBIC = n (J_a^2 - J_b^2) / sigma_j^2 + k ln n */
static double dbic(double j_after, double j_before, double sigma_j, size_t n, int k) {
  return (double)n * (j_after * j_after - j_before * j_before) / (sigma_j * sigma_j) + k * log((double)n);
}

/* RMS difference of theta between the definition at its tolerance and at a
 * tenth of it: the model's own numerical noise at the record's samples */
static double numerical_noise(const wr_model_def *d, const wr_fit_extra *x, const wr_record *rec) {
  wr_model_def fine = *d;
  fine.solver.rtol = d->solver.rtol / 10;
  fine.solver.atol_angle = d->solver.atol_angle / 10;
  wr_table a, b;
  wr_fit_metrics m;
  wr_error e;
  double out = NAN;
  if (wr_fit_evaluate(d, x, rec, 0, &m, &a, &e) == WR_OK && wr_fit_evaluate(&fine, x, rec, 0, &m, &b, &e) == WR_OK) {
    double ss = 0;
    int c = wr_table_col(&a, "theta_model");
    for (size_t i = 0; i < a.nrows && i < b.nrows; ++i) {
      double dd = wr_table_at(&a, i, c) - wr_table_at(&b, i, c);
      ss += dd * dd;
    }
    out = a.nrows ? sqrt(ss / (double)a.nrows) : NAN;
  }
  wr_table_free(&a);
  wr_table_free(&b);
  return out;
}

wr_status wr_diagnose(const wr_model_def *def, const wr_record *rec, const wr_diagnose_opts *oin,
                      wr_diagnosis *out, wr_error *err) {
  if (!def || !rec || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(out, 0, sizeof *out);
  wr_table_init(&out->series);
  wr_diagnose_opts o = oin ? *oin : wr_default_diagnose_opts();
  if (o.bic_threshold >= 0) o.bic_threshold = -10;
  double t_start = now_s();
  /* a record that ends still rocking has an unknown sensor offset: a
   * nuisance of the declared fit, not an effect to discover */
  if (!rec->offset_removed && o.n_base < WR_FIT_MAX_PARAMS) {
    int has = 0;
    for (int k = 0; k < o.n_base; ++k) has |= o.base[k] == WR_PAR_OFFSET;
    if (!has) o.base[o.n_base++] = WR_PAR_OFFSET;
  }
  /* 1. the declared model */
  wr_fit_spec spec;
  memset(&spec, 0, sizeof spec);
  spec.np = o.n_base;
  for (int k = 0; k < o.n_base; ++k) spec.ids[k] = o.base[k], spec.lo[k] = spec.hi[k] = NAN;
  spec.use_channels = o.use_channels;
  wr_status st = wr_fit(def, NULL, rec, &spec, &out->declared, err);
  if (st != WR_OK) return st;
  out->runs += out->declared.runs;
  wr_fit_result cur = out->declared;
  size_t n = rec->n;
  /* the noise an effect has to beat: sensor noise and the model's numerical noise */
  double thmax = 0;
  for (size_t i = 0; i < n; ++i) thmax = fmax(thmax, fabs(rec->theta[i]));
  out->numerical_noise = numerical_noise(&cur.def, &cur.extra, rec);
  out->runs += 2;
  double sig = sqrt(rec->noise * rec->noise + (isfinite(out->numerical_noise) ? out->numerical_noise * out->numerical_noise : 0));
  if (!(sig > 0)) sig = 1e-6 * thmax;
  out->sigma_j = sig / thmax;
  /* 2. residual features */
  residual_features(&cur, rec, o.use_channels, &out->features, err);
  /* 3-4. the catalogue, greedy by BIC */
  /* screening runs on the first half of the record (at least 2 s): it only
   * ranks the effects; each screened value is then scored on the whole
   * record, and the joint refits use the whole record */
  wr_record shortrec = *rec;
  {
    size_t ns = n / 2;
    while (ns < n && rec->t[ns] - rec->t[0] < 2.0) ++ns;
    shortrec.n = ns;
  }
  const wr_record *srec = shortrec.n < n ? &shortrec : rec;
  unsigned base_profile = 0;
  double t0_lo = NAN, t0_hi = NAN;
  for (int k = 0; k < spec.np; ++k) {
    base_profile |= wr_param_profile_bit(spec.ids[k]);
    if (spec.ids[k] == WR_PAR_T0) wr_param_bounds(def, rec, WR_PAR_T0, &t0_lo, &t0_hi);
  }
  int used[WR_EFF_COUNT] = {0};
  double cand[WR_EFF_COUNT], cand_best = 0;
  for (int e = 0; e < WR_EFF_COUNT; ++e) cand[e] = NAN;
  int kept_ids_n = 0;
  wr_param_id kept_ids[WR_FIT_MAX_PARAMS];
  for (int round = 1; round <= o.max_effects; ++round) {
    int best = -1;
    double best_dbic = 0;
    int first_trial = out->n_trials;
    for (int e = 0; e < WR_EFF_COUNT && out->n_trials < WR_DIAG_MAX_TRIALS; ++e) {
      if (used[e] || !applicable((wr_effect_id)e, def, &o)) continue;
      /* later rounds: only the first round's candidates that explained at
       * least 2% of what the best one did (a weak screening gain against a
       * misfit that large is the effect bending the phase, not evidence) */
      if (round > 1 && !(cand[e] < o.bic_threshold && cand[e] < 0.02 * cand_best)) continue;
      wr_effect_trial *tr = &out->trials[out->n_trials];
      memset(tr, 0, sizeof *tr);
      tr->effect = (wr_effect_id)e;
      tr->applicable = 1;
      tr->round = round;
      evidence_text((wr_effect_id)e, &out->features, tr->evidence, sizeof tr->evidence);
      tr->np = effect_params((wr_effect_id)e, tr->ids);
      wr_fit_spec es;
      memset(&es, 0, sizeof es);
      es.np = tr->np;
      es.use_channels = o.use_channels;
      es.max_evals = o.max_evals > 0 ? o.max_evals : 4 + 6 * tr->np;
      /* one-parameter effects are often multimodal through the phase (an
       * inclination and an offset both shift half cycles): a DIRECT-L pass
       * over the bounds first */
      es.global_evals = tr->np == 1 ? 7 : 0;
      for (int k = 0; k < tr->np; ++k) es.ids[k] = tr->ids[k], es.lo[k] = es.hi[k] = NAN;
      wr_model_def start = cur.def;
      if (e == WR_EFF_FLEX_MODE) {
        /* the mode's stiffness first, alone (its damping at the default):
         * a 1-D DIRECT-L scan from the EI whose fixed-base mode sits at the
         * residual's spectral peak up to 100x it (the rocking column's
         * coupled frequency is below its fixed-base one); then both */
        double ei = ei_for_frequency(def, out->features.spec_freq);
        wr_error e2;
        if (!(isfinite(ei) && ei > 1e-3 && ei < 100)) ei = 1;
        wr_param_set(&start, NULL, WR_PAR_EI_FACTOR, ei, &e2);
        wr_fit_spec s1;
        memset(&s1, 0, sizeof s1);
        s1.np = 1;
        s1.ids[0] = WR_PAR_EI_FACTOR;
        s1.lo[0] = fmax(1e-3, ei / 3), s1.hi[0] = fmin(100, ei * 100);
        s1.global_evals = 10;
        s1.max_evals = 8;
        s1.use_channels = o.use_channels;
        wr_fit_result f1;
        if (wr_fit(&start, &cur.extra, srec, &s1, &f1, &e2) == WR_OK) {
          out->runs += f1.runs;
          tr->runs += f1.runs;
          start = f1.def;
        }
        es.global_evals = 0;
      }
      wr_fit_result fr;
      wr_error e2;
      tr->j_before = cur.after.objective;
      tr->error_before = cur.after.nrms_theta;
      if (wr_fit(&start, &cur.extra, srec, &es, &fr, &e2) != WR_OK) {
        snprintf(tr->evidence + strlen(tr->evidence), sizeof tr->evidence - strlen(tr->evidence),
                 "; refit failed: %.80s", e2.message);
        tr->j_after = tr->j_before, tr->error_after = tr->error_before, tr->dbic = 0;
        out->n_trials++;
        continue;
      }
      out->runs += fr.runs;
      tr->runs += fr.runs;
      tr->j_after = fr.after.objective;
      tr->error_after = fr.after.nrms_theta;
      for (int k = 0; k < tr->np; ++k) tr->value[k] = fr.value[k];
      if (srec != rec) { /* the screened values on the whole record */
        wr_fit_extra xx = fr.extra;
        xx.profile = base_profile;
        xx.t0_lo = t0_lo, xx.t0_hi = t0_hi;
        for (int k = 0; k < tr->np; ++k) xx.profile |= wr_param_profile_bit(tr->ids[k]);
        wr_fit_metrics mf;
        if (wr_fit_evaluate(&fr.def, &xx, rec, o.use_channels, &mf, NULL, &e2) == WR_OK) {
          tr->j_after = mf.objective;
          tr->error_after = mf.nrms_theta;
          for (int k = 0; k < tr->np; ++k) tr->value[k] = wr_param_get(&fr.def, &mf.used, tr->ids[k]);
        } else {
          tr->j_after = tr->j_before, tr->error_after = tr->error_before;
        }
        out->runs++, tr->runs++;
      }
      tr->dbic = dbic(tr->j_after, tr->j_before, out->sigma_j, n, tr->np);
      if (round == 1) cand[e] = tr->dbic, cand_best = fmin(cand_best, tr->dbic);
      if (tr->dbic < best_dbic) best_dbic = tr->dbic, best = out->n_trials;
      out->n_trials++;
    }
    if (best < 0 || best_dbic >= o.bic_threshold) break;
    /* the three best screened candidates get a joint refit with the base
     * parameters (and the kept ones) from the declared values: the declared
     * fit may have bent the base parameters to mimic the missing effect */
    int cands[2], nc = 0;
    for (int pass = 0; pass < 2; ++pass) {
      int pick = -1;
      for (int t = first_trial; t < out->n_trials; ++t) {
        int taken = 0;
        for (int q = 0; q < nc; ++q) taken |= cands[q] == t;
        if (taken || !(out->trials[t].dbic < o.bic_threshold)) continue;
        if (pick < 0 || out->trials[t].dbic < out->trials[pick].dbic) pick = t;
      }
      /* a second joint refit only for a runner-up with at least half the best screening gain */
      if (pick >= 0 && (nc == 0 || out->trials[pick].dbic < 0.5 * out->trials[cands[0]].dbic)) cands[nc++] = pick;
    }
    best = -1;
    wr_fit_result best_fit;
    for (int q = 0; q < nc; ++q) {
      wr_effect_trial *tr = &out->trials[cands[q]];
      wr_fit_spec js = spec;
      wr_model_def start = *def;
      wr_fit_extra xs = {0};
      for (int k = 0; k < kept_ids_n; ++k) { /* kept effects at their fitted values */
        wr_error e2;
        wr_param_set(&start, &xs, kept_ids[k], wr_param_get(&cur.def, &cur.extra, kept_ids[k]), &e2);
        js.ids[js.np] = kept_ids[k], js.lo[js.np] = js.hi[js.np] = NAN, js.np++;
      }
      for (int k = 0; k < tr->np && js.np < WR_FIT_MAX_PARAMS; ++k) {
        wr_error e2;
        wr_param_set(&start, &xs, tr->ids[k], tr->value[k], &e2);
        js.ids[js.np] = tr->ids[k], js.lo[js.np] = js.hi[js.np] = NAN, js.np++;
      }
      js.max_evals = 10 + 5 * js.np;
      wr_fit_result jr;
      wr_error e2;
      /* stage A: the effect (and the kept ones) with the nuisances, the
       * physical base parameters at their declared values -- the declared
       * fit bent them to mimic the effect, and from the bent values the
       * joint search stalls in the valleys they make (soft pad + high
       * damping mimic an impact loss); stage B: everything */
      {
        wr_fit_spec as = js;
        as.np = 0;
        for (int k = 0; k < js.np; ++k) {
          int physical_base = 0;
          for (int b = 0; b < spec.np; ++b)
            physical_base |= js.ids[k] == spec.ids[b] && !wr_param_profile_bit(js.ids[k]);
          if (!physical_base) as.ids[as.np] = js.ids[k], as.lo[as.np] = as.hi[as.np] = NAN, as.np++;
        }
        as.max_evals = 8 + 6 * as.np;
        wr_fit_result ar;
        if (as.np > 0 && as.np < js.np && wr_fit(&start, &xs, rec, &as, &ar, &e2) == WR_OK) {
          out->runs += ar.runs;
          tr->runs += ar.runs;
          start = ar.def;
          xs = ar.extra;
        }
      }
      if (wr_fit(&start, &xs, rec, &js, &jr, &e2) != WR_OK) continue;
      out->runs += jr.runs;
      tr->runs += jr.runs;
      if (jr.after.objective < tr->j_after) { /* the joint fit is the trial's result */
        tr->j_after = jr.after.objective;
        tr->error_after = jr.after.nrms_theta;
        for (int k = 0; k < tr->np; ++k) tr->value[k] = wr_param_get(&jr.def, &jr.extra, tr->ids[k]);
        tr->dbic = dbic(tr->j_after, tr->j_before, out->sigma_j, n, tr->np);
        tr->joint = 1;
      } else {
        continue;
      }
      if (best < 0 || tr->dbic < out->trials[best].dbic) best = cands[q], best_fit = jr;
    }
    if (best < 0 || !(out->trials[best].dbic < o.bic_threshold)) {
      /* no joint fit improved: keep the best screened one with its own fit */
      best = cands[0];
      wr_effect_trial *tr = &out->trials[best];
      wr_fit_spec es;
      memset(&es, 0, sizeof es);
      es.np = tr->np;
      for (int k = 0; k < tr->np; ++k) es.ids[k] = tr->ids[k], es.lo[k] = es.hi[k] = NAN;
      es.max_evals = 1;
      es.use_channels = o.use_channels;
      wr_model_def st2 = cur.def;
      wr_fit_extra xs = cur.extra;
      wr_error e2;
      for (int k = 0; k < tr->np; ++k) wr_param_set(&st2, &xs, tr->ids[k], tr->value[k], &e2);
      if (wr_fit(&st2, &xs, rec, &es, &best_fit, &e2) != WR_OK) break;
      out->runs += best_fit.runs;
      /* carry the base and kept parameter list for the final table */
    }
    /* polish the winner: a second joint fit from where the first stopped */
    {
      wr_fit_spec ps;
      memset(&ps, 0, sizeof ps);
      ps.np = best_fit.np;
      for (int k = 0; k < ps.np; ++k) ps.ids[k] = best_fit.ids[k], ps.lo[k] = best_fit.lo[k], ps.hi[k] = best_fit.hi[k];
      ps.max_evals = 10 + 5 * ps.np;
      ps.use_channels = o.use_channels;
      wr_fit_result pr;
      wr_error e2;
      if (wr_fit(&best_fit.def, &best_fit.extra, rec, &ps, &pr, &e2) == WR_OK) {
        out->runs += pr.runs;
        if (pr.after.objective < best_fit.after.objective) {
          /* keep the declared starting values in the record of the fit */
          for (int k = 0; k < ps.np; ++k) pr.start[k] = best_fit.start[k];
          best_fit = pr;
          wr_effect_trial *tr = &out->trials[best];
          tr->j_after = pr.after.objective;
          tr->error_after = pr.after.nrms_theta;
          for (int k = 0; k < tr->np; ++k) tr->value[k] = wr_param_get(&pr.def, &pr.extra, tr->ids[k]);
          tr->dbic = dbic(tr->j_after, tr->j_before, out->sigma_j, n, tr->np);
        }
      }
    }
    best_dbic = out->trials[best].dbic;
    wr_effect_trial *bt = &out->trials[best];
    bt->kept = 1;
    used[bt->effect] = 1;
    out->kept[out->n_kept++] = bt->effect;
    for (int k = 0; k < bt->np && kept_ids_n < WR_FIT_MAX_PARAMS; ++k) kept_ids[kept_ids_n++] = bt->ids[k];
    cur = best_fit;
    /* effects this record cannot tell apart from the kept one */
    for (int t = first_trial; t < out->n_trials; ++t) {
      if (t == best || !(out->trials[t].dbic < o.bic_threshold)) continue;
      if (out->trials[t].dbic - best_dbic < 10 && strlen(out->ambiguity) < 150) {
        size_t l = strlen(out->ambiguity);
        snprintf(out->ambiguity + l, sizeof out->ambiguity - l, "%s%s explains the record about as well as %s (dBIC %.1f vs %.1f)",
                 l ? "; " : "", wr_effect_name(out->trials[t].effect), wr_effect_name(bt->effect),
                 out->trials[t].dbic, best_dbic);
      }
    }
    /* the evidence for the next round comes from the new residual */
    residual_features(&cur, rec, o.use_channels, &out->features, err);
  }
  /* final check (backward): an effect kept in a later round may only be
   * making up for an earlier joint fit that had not converged.  Refit
   * without it, from the final values, and drop it unless it still beats
   * the criterion. */
  for (int q = out->n_kept - 1; q >= 1; --q) {
    wr_effect_id e = out->kept[q];
    int ti = -1;
    for (int t = 0; t < out->n_trials; ++t)
      if (out->trials[t].kept && out->trials[t].effect == e) ti = t;
    if (ti < 0) continue;
    wr_effect_trial *tr = &out->trials[ti];
    wr_fit_spec ws = spec;
    wr_model_def start = cur.def;
    wr_fit_extra xs = cur.extra;
    for (int k = 0; k < tr->np; ++k) {
      wr_error e2;
      if (tr->ids[k] == WR_PAR_EI_FACTOR || tr->ids[k] == WR_PAR_MODE_DAMPING) start.flex = def->flex;
      else wr_param_set(&start, &xs, tr->ids[k], wr_param_get(def, NULL, tr->ids[k]), &e2);
    }
    for (int k = 0; k < kept_ids_n && ws.np < WR_FIT_MAX_PARAMS; ++k) {
      int mine = 0;
      for (int j = 0; j < tr->np; ++j) mine |= kept_ids[k] == tr->ids[j];
      if (!mine) ws.ids[ws.np] = kept_ids[k], ws.lo[ws.np] = ws.hi[ws.np] = NAN, ws.np++;
    }
    ws.max_evals = 10 + 5 * ws.np;
    wr_fit_result wr;
    wr_error e2;
    if (wr_fit(&start, &xs, rec, &ws, &wr, &e2) != WR_OK) continue;
    out->runs += wr.runs;
    tr->dbic_final = dbic(cur.after.objective, wr.after.objective, out->sigma_j, n, tr->np);
    if (tr->dbic_final < o.bic_threshold) continue; /* still needed */
    tr->kept = 0;
    tr->dropped = 1;
    for (int j = q; j + 1 < out->n_kept; ++j) out->kept[j] = out->kept[j + 1];
    out->n_kept--;
    int nk = 0;
    for (int k = 0; k < kept_ids_n; ++k) {
      int mine = 0;
      for (int j = 0; j < tr->np; ++j) mine |= kept_ids[k] == tr->ids[j];
      if (!mine) kept_ids[nk++] = kept_ids[k];
    }
    kept_ids_n = nk;
    cur = wr;
  }
  out->final = cur;
  /* 5. verdict */
  double noise_nrms = rec->noise > 0 ? rec->noise / fabs(rec->theta0) : 0;
  double r_final = out->final.after.nrms_theta;
  if (out->n_kept == 0) {
    if (noise_nrms > 0 && r_final < 2 * noise_nrms)
      snprintf(out->verdict, sizeof out->verdict,
               "The declared model explains the record to the noise level (NRMS %.4f, sensor noise %.4f): nothing added.",
               r_final, noise_nrms);
    else
      snprintf(out->verdict, sizeof out->verdict,
               "No catalogued effect explains the residual (NRMS %.4f, %.1f x the sensor noise %.4f): the missing "
               "physics is outside the catalogue.", r_final, noise_nrms > 0 ? r_final / noise_nrms : INFINITY, noise_nrms);
  } else {
    size_t l = 0;
    l += (size_t)snprintf(out->verdict + l, sizeof out->verdict - l, "Added:");
    for (int k = 0; k < out->n_kept && l < sizeof out->verdict; ++k)
      l += (size_t)snprintf(out->verdict + l, sizeof out->verdict - l, "%s %s", k ? "," : "", wr_effect_name(out->kept[k]));
    if (l < sizeof out->verdict)
      l += (size_t)snprintf(out->verdict + l, sizeof out->verdict - l,
                            ". NRMS of theta %.4f -> %.4f (sensor noise %.4f)%s", out->declared.after.nrms_theta, r_final,
                            noise_nrms, r_final < 2 * noise_nrms ? ": the residual is now at the noise level." : ": a residual above the noise remains.");
  }
  /* series for the report */
  wr_table r1, r2;
  wr_fit_metrics m1, m2;
  wr_fit_evaluate(&out->declared.def, &out->declared.extra, rec, o.use_channels, &m1, &r1, err);
  wr_fit_evaluate(&out->final.def, &out->final.extra, rec, o.use_channels, &m2, &r2, err);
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
  out->noise = rec->noise;
  out->seconds = now_s() - t_start;
  wr_error_clear(err);
  return WR_OK;
}

/* ---- reports ----------------------------------------------------------------------------- */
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
  fprintf(f, "\nNRMS(theta) %.4f, peak envelope %.4f, T/4 error rms %.4f (max %+.4f)", a->nrms_theta, a->peak_env,
          a->qp_rms, a->qp_max);
  if (isfinite(a->rms_tendon)) fprintf(f, ", tendon rms %.4g %s", a->rms_tendon, def->units.force);
  if (isfinite(a->rms_led)) fprintf(f, ", LED rms %.4g %s", a->rms_led, def->units.length);
  fprintf(f, "\n\n## Effects tried\n\nInformation criterion: BIC change for Gaussian errors of the known noise level, "
             "dBIC = n (J_after^2 - J_before^2) / sigma^2 + k ln n, sigma^2 = sensor noise^2 + the model's numerical noise^2 "
             "(%.3g and %.3g rad: the declared fit rerun at a tenth of its tolerances); kept when dBIC < -10 (very strong "
             "evidence on Kass and Raftery's scale). Rounds after the first try only the first round's candidates.\n\n",
          d->noise, d->numerical_noise);
  fprintf(f, "| round | effect | evidence | error before | error after | dBIC | fitted value | kept |\n"
             "|---:|---|---|---:|---:|---:|---|---|\n");
  for (int t = 0; t < d->n_trials; ++t) {
    const wr_effect_trial *tr = &d->trials[t];
    char v[200];
    fmt_values(tr, def, v, sizeof v);
    fprintf(f, "| %d | %s | %s | %.4f | %.4f | %.1f | %s | %s |\n", tr->round, wr_effect_name(tr->effect), tr->evidence,
            tr->error_before, tr->error_after, tr->dbic, v,
            tr->kept ? "**yes**" : (tr->dropped ? "dropped: not needed once the others were refitted" : "no"));
  }
  if (d->ambiguity[0]) fprintf(f, "\nNot distinguishable by this record: %s.\n", d->ambiguity);
  fprintf(f, "\n## Final\n\n| parameter | value | unit |\n|---|---:|---|\n");
  for (int k = 0; k < d->final.np; ++k)
    fprintf(f, "| %s | %.6g | %s |\n", wr_param_describe(d->final.ids[k])->name, d->final.value[k],
            wr_param_unit(d->final.ids[k], &def->units));
  fprintf(f, "\nError before/after: NRMS(theta) %.4f -> %.4f; peak envelope %.4f -> %.4f; T/4 rms %.4f -> %.4f\n\n%s\n",
          d->declared.after.nrms_theta, d->final.after.nrms_theta, d->declared.after.peak_env, d->final.after.peak_env,
          d->declared.after.qp_rms, d->final.after.qp_rms, d->verdict);
}


void wr_diagnosis_write_json(const wr_diagnosis *d, const wr_model_def *def, const char *case_path,
                             const char *data_path, FILE *f) {
  fputs("{\"case\": ", f); wr_json_str(f, case_path);
  fputs(", \"data\": ", f); wr_json_str(f, data_path);
  fprintf(f, ", \"runs\": %d, \"seconds\": %.3f, \"criterion\": \"BIC with known noise, keep when dBIC < -10\"", d->runs, d->seconds);
  fputs(", \"sensor_noise\": ", f); wr_json_num(f, d->noise);
  fputs(", \"numerical_noise\": ", f); wr_json_num(f, d->numerical_noise);
  fputs(", \"steps\": [", f);
  for (int t = 0; t < d->n_trials; ++t) {
    const wr_effect_trial *tr = &d->trials[t];
    fprintf(f, "%s{\"round\": %d, \"effect\": ", t ? ", " : "", tr->round);
    wr_json_str(f, wr_effect_name(tr->effect));
    fputs(", \"evidence\": ", f); wr_json_str(f, tr->evidence);
    fputs(", \"error_before\": ", f); wr_json_num(f, tr->error_before);
    fputs(", \"error_after\": ", f); wr_json_num(f, tr->error_after);
    fputs(", \"dbic\": ", f); wr_json_num(f, tr->dbic);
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
    fprintf(f, "}, \"runs\": %d, \"kept\": %s, \"dropped\": %s}", tr->runs, tr->kept ? "true" : "false",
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
  fputs(", \"verdict\": ", f); wr_json_str(f, d->verdict);
  fputs(", \"ambiguity\": ", f); wr_json_str(f, d->ambiguity);
  fputs("}\n", f);
}
