/* Ground motion (issue 14; docs/ground.md).  Independent answers:
 *  - the PEER records' own headers and values (El Centro 1940, 8F10.5; Northridge
 *    Arleta, E-format): NPTS, DT, first and last samples; bad files named;
 *  - the pulses' closed forms (one-sine, Ricker's peak);
 *  - rocking initiation: a horizontal acceleration ramped to 0.95 g tan(alpha)
 *    and held leaves the Winkler body at the static tilt of a rigid base on the
 *    bed under the load M a at the CG (closed form below) and the SRM at rest;
 *    at 1.05 g tan(alpha) both rock, onto the same corner, the SRM from the
 *    instant a_h = g tan(alpha);
 *  - the linearised SRM under a one-sine pulse against its closed form;
 *  - energy: the rigid models' balance with their input work under El Centro
 *    (E + e_impact + e_cont - w_input = E(0), 1e-6);
 *  - energy: on El Centro the balance with the input work closes to 1e-3 of
 *    the input work; the same samples given as a CSV give the same run;
 *  - overturning: a one-sine pulse of 3 g tan(alpha) at 2 Hz overturns System 1
 *    (status, time, direction); one of 6 g tan(alpha) takes it past its tipping
 *    angle alpha and it comes back (the non-monotonic overturning spectrum of
 *    Zhang & Makris 2001, here on the Winkler model). */
#include <math.h>
#include <sys/wait.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "winkrock/record.h"
#include "winkrock/series.h"
#include "common.h"
#include "winkrock/ground.h"
#include "winkrock/rigid.h"

static double max_abs_theta(const wr_result *r, double *t_at) {
  int ct = wr_table_col(&r->series, "theta");
  double m = 0;
  for (size_t i = 0; i < r->series.nrows; ++i) {
    double v = fabs(wr_table_at(&r->series, i, ct));
    if (v > m) {
      m = v;
      if (t_at) *t_at = wr_table_at(&r->series, i, 0);
    }
  }
  return m;
}

/* the mean of a series column over t > t0 */
static double mean_after(const wr_result *r, const char *col, double t0) {
  int c = wr_table_col(&r->series, col), n = 0;
  double s = 0;
  for (size_t i = 0; i < r->series.nrows; ++i)
    if (wr_table_at(&r->series, i, 0) > t0) s += wr_table_at(&r->series, i, c), ++n;
  return n > 0 ? s / n : NAN;
}

static wr_status run_def(const wr_model_def *d, wr_result *r, wr_error *err) {
  wr_model *m;
  wr_status st = wr_model_create(d, &m, err);
  if (st != WR_OK) {
    memset(r, 0, sizeof *r);
    return st;
  }
  st = wr_model_run(m, r, err);
  wr_model_destroy(m);
  return st;
}

/* a CLI spectrum's CSV: its rows' (freq, accel, peak, overturned) */
static int read_spectrum(const char *path, double rows[][4], int nmax) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[512];
  int n = 0;
  if (!fgets(line, sizeof line, f)) n = -1;
  while (n >= 0 && n < nmax && fgets(line, sizeof line, f))
    if (sscanf(line, "%lf,%lf,%lf,%lf", &rows[n][0], &rows[n][1], &rows[n][2], &rows[n][3]) == 4) ++n;
  fclose(f);
  return n;
}

static int run_spectrum(const char *case_path, const char *args, const char *dir) {
  const char *cli = getenv("WR_CLI");
  if (!cli) return -1;
  char cmd[2000];
  snprintf(cmd, sizeof cmd, "'%s' spectrum '%s' %s --out '%s' > /dev/null 2>&1", cli, case_path, args, dir);
  return system(cmd);
}

int main(void) {
  /* ---- records ---- */
  {
    double *a;
    size_t n;
    double dt;
    wr_error err;
    CHECK_TRUE(wr_at2_read("cases/ground/elCentro.AT2", &a, &n, &dt, &err) == WR_OK, "El Centro read");
    CHECK_TRUE(n == 1559 && fabs(dt - 0.02) < 1e-12, "El Centro: NPTS 1559, DT 0.02 s (its header)");
    CHECK_TRUE(a[0] == 0.00630 && a[1] == 0.00364 && a[8] == -0.00128 && a[n - 2] == -0.00006 && a[n - 1] == 0.0,
               "El Centro: 8F10.5 rows, first, ninth and last values as printed");
    free(a);
    CHECK_TRUE(wr_at2_read("cases/ground/ARL360.at2", &a, &n, &dt, &err) == WR_OK, "Arleta read");
    CHECK_TRUE(n == 2000 && fabs(dt - 0.02) < 1e-12 && a[0] == 0.1297983E-02 && a[n - 1] == -.1822073E-03,
               "Arleta: NPTS 2000, DT 0.02 s, E-format first and last values");
    free(a);
    const char *bad[][2] = {
        {"h1\nh2\nh3\nNPTS=    5, DT= .01 SEC\n 0.1 0.2 0.3 0.4\n", "4 values, NPTS says 5"},
        {"h1\nh2\nh3\nNPTS=    3, DT= .01 SEC\n 0.1 0.2 0.3 0.4\n", "more values than NPTS"},
        {"h1\nh2\nh3\n 0.1 0.2 0.3 0.4\n", "no 'NPTS= n, DT= dt'"},
        {"h1\nh2\nh3\nNPTS= 3, DT= .01\n 0.1 zz 0.3\n", "is not a number"},
        {"h1\nh2\n", "4 header lines"},
    };
    for (int k = 0; k < 5; ++k) {
      char path[] = "/tmp/wr_test_ground_XXXXXX";
      int fd = mkstemp(path);
      FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
      if (!f) return 1;
      fputs(bad[k][0], f);
      fclose(f);
      wr_status st = wr_at2_read(path, &a, &n, &dt, &err);
      char what[700];
      snprintf(what, sizeof what, "a bad record is refused, naming it: \"%s\" (%.500s)", bad[k][1], err.message);
      CHECK_TRUE(st == WR_ERR_DATA && strstr(err.message, bad[k][1]) && strstr(err.message, path), what);
      remove(path);
    }
  }
  /* ---- pulses ---- */
  {
    wr_motion_def m = wr_default_motion_def();
    m.kind = WR_MOTION_PULSE;
    m.shape = WR_PULSE_ONE_SINE;
    m.amplitude = 100;
    m.frequency = 2;
    m.start = 0.5;
    CHECK_NEAR(wr_motion_acc(&m, 0.5 + 0.1), 100 * sin(2 * M_PI * 2 * 0.1), 1e-12, "one-sine a_p sin(w t')");
    CHECK_NEAR(wr_motion_acc(&m, 0.4), 0.0, 0.0, "nothing before the start");
    CHECK_NEAR(wr_motion_acc(&m, 1.01), 0.0, 0.0, "nothing after one cycle");
    m.shape = WR_PULSE_RICKER;
    CHECK_NEAR(wr_motion_acc(&m, 0.5 + 0.5), 100.0, 1e-12, "Ricker: its peak a_p at t' = 1/f");
    /* Mavroeidis & Papageorgiou (2003, Eq 1) define the pulse by its velocity,
     * v = (A/2)(1 + cos(2 pi f tau / gamma)) cos(2 pi f tau + nu), |tau| <= gamma/(2f):
     * the acceleration, integrated (Simpson, 20000 panels), gives it back */
    m.shape = WR_PULSE_MP;
    m.gamma = 2.3;
    m.phase = 0.7;
    double f = m.frequency, A = m.amplitude / (2 * M_PI * f), T = m.gamma / f, worst = 0, v = 0, prev = 0.5;
    int np = 20000;
    double h = T / np;
    for (int k = 1; k <= np; ++k) {
      double t0 = 0.5 + (k - 1) * h, t1 = t0 + h;
      v += h / 6 * (wr_motion_acc(&m, t0) + 4 * wr_motion_acc(&m, t0 + h / 2) + wr_motion_acc(&m, t1));
      double tau = t1 - 0.5 - T / 2;
      double want = 0.5 * A * (1 + cos(2 * M_PI * f * tau / m.gamma)) * cos(2 * M_PI * f * tau + m.phase);
      worst = fmax(worst, fabs(v - want));
      prev = t1;
    }
    printf("     Mavroeidis-Papageorgiou: velocity from the acceleration vs Eq 1: worst %.2e of A = %.4g (to t = %.4g)\n",
           worst / A, A, prev);
    CHECK_TRUE(worst < 1e-9 * A, "Mavroeidis-Papageorgiou: the acceleration integrates to the published velocity (1e-9 A)");
    CHECK_NEAR(wr_motion_acc(&m, 0.5 + T + 1e-9), 0.0, 0.0, "Mavroeidis-Papageorgiou: nothing after gamma / f_p");
    CHECK_NEAR(wr_motion_end(&m), 0.5 + T, 1e-15, "Mavroeidis-Papageorgiou: it lasts gamma / f_p");
  }
  /* the case file's pulse: gamma and phase [deg], refused where they do not belong */
  {
    /* System 1's case file with a ground: section added */
    static char head[8000];
    FILE *cf = fopen("cases/system1_free_3pct.yaml", "r");
    size_t hn = cf ? fread(head, 1, sizeof head - 200, cf) : 0;
    if (cf) fclose(cf);
    snprintf(head + hn, sizeof head - hn, "ground:\n  horizontal: ");
    const char *tails[][2] = {
        {"{pulse: mavroeidis-papageorgiou, amplitude: 0.3, frequency: 2, gamma: 2.5, phase: 90}", ""},
        {"{pulse: mavroeidis-papageorgiou, amplitude: 0.3, frequency: 2, gamma: 0.5}", "ground.horizontal.gamma"},
        {"{pulse: one-sine, amplitude: 0.3, frequency: 2, gamma: 2}", "ground.horizontal"},
    };
    for (int k = 0; k < 3; ++k) {
      static char text[9000];
      snprintf(text, sizeof text, "%s%s\n", head, tails[k][0]);
      wr_case c;
      wr_error e;
      wr_status st = wr_case_parse_string(text, &c, &e);
      char what[300];
      if (!tails[k][1][0]) {
        snprintf(what, sizeof what, "a Mavroeidis-Papageorgiou pulse in a case file: gamma 2.5, phase 90 deg (%.100s)",
                 st == WR_OK ? "read" : e.message);
        CHECK_TRUE(st == WR_OK && c.model.ground.h.shape == WR_PULSE_MP && fabs(c.model.ground.h.gamma - 2.5) < 1e-15 &&
                       fabs(c.model.ground.h.phase - M_PI / 2) < 1e-15,
                   what);
      } else {
        snprintf(what, sizeof what, "refused, naming %s: %s (%.120s)", tails[k][1], tails[k][0], e.message);
        CHECK_TRUE(st != WR_OK && !strcmp(e.field, tails[k][1]), what);
      }
    }
  }
  wr_model_def base = load_case_def("cases/system1_free_3pct.yaml");
  base.initial.drift = 0.0;
  wr_rigid_props rp = wr_body_rigid_props(&base.body, base.units.g);
  double g = base.units.g, ga = g * tan(rp.alpha);
  /* ---- the SRM under a Mavroeidis-Papageorgiou pulse: at rest while the
   * pulse's largest |a| stays below g tan(alpha), rocking above (Housner) ---- */
  {
    wr_model_def d = base;
    d.ground.h = wr_default_motion_def();
    d.ground.h.kind = WR_MOTION_PULSE;
    d.ground.h.shape = WR_PULSE_MP;
    d.ground.h.frequency = 1.0;
    d.ground.h.gamma = 2.0;
    d.ground.h.phase = 0.3;
    d.ground.h.amplitude = 1.0;
    double amax = 0;
    for (int k = 0; k <= 200000; ++k) amax = fmax(amax, fabs(wr_motion_acc(&d.ground.h, 2.0 * k / 200000)));
    double pk[2];
    for (int k = 0; k < 2; ++k) {
      d.ground.h.amplitude = (k ? 1.05 : 0.95) * ga / amax;
      pk[k] = srm_ground_peak(&d, 4.0);
    }
    printf("     SRM under a Mavroeidis-Papageorgiou pulse (gamma 2, nu 0.3): max |theta|/alpha %.3g at 0.95, %.3g at 1.05 "
           "g tan(alpha)\n", pk[0], pk[1]);
    CHECK_TRUE(pk[0] == 0 && pk[1] > 1e-4,
               "SRM under a Mavroeidis-Papageorgiou pulse: at rest below g tan(alpha), rocking above");
  }
  /* ---- initiation: a ramp to 0.95 g tan(alpha), held ---- */
  {
    static double acc[400];
    double dt = 0.01;
    for (int i = 0; i < 400; ++i) acc[i] = (i * dt < 1.5 ? i * dt / 1.5 : 1.0) * 0.95 * ga;
    wr_model_def d = base;
    d.ground.h.kind = WR_MOTION_SAMPLES;
    d.ground.h.a = acc;
    d.ground.h.n = 400;
    d.ground.h.dt = dt;
    d.solver.duration = 3.5;
    /* a body damping that settles the ramp's rocking transient by the
     * evaluation (ALPHA 0.5/s decays it over 4 s; it does not act at rest) */
    d.body.rayleigh_alpha = 10.0;
    wr_result r;
    wr_error err;
    wr_status st = run_def(&d, &r, &err);
    CHECK_TRUE(st == WR_OK, "0.95 g tan(alpha): runs");
    /* closed form: the body tips toward -x (the load -M a at the CG); with
     * contact a = sqrt(2W/(k_w th)) from the corner, the bed's resultant W
     * sits a/3 from it, and moments about the base centre give
     *   W (b - a/3) = M a_g h + W h th      (h the CG height; P-Delta) */
    double W = d.body.mass * g, b = d.body.half_width, h = d.body.cg_y;
    double kw = d.pad.modulus * d.pad.depth / d.pad.thickness, F = d.body.mass * 0.95 * ga;
    double lo = 1e-12, hi = 0.1;
    for (int it = 0; it < 200; ++it) {
      double th = sqrt(lo * hi), a = sqrt(2 * W / (kw * th));
      if (W * (b - a / 3) - F * h - W * h * th < 0) lo = th; else hi = th;
    }
    double th_ex = sqrt(lo * hi);
    int ct = wr_table_col(&r.series, "theta");
    double mean = mean_after(&r, "theta", 3.0);
    printf("     0.95 g tan(alpha): tilt %.6g rad (closed form %.6g), max |theta| %.3g rad\n", mean, th_ex,
           max_abs_theta(&r, NULL));
    CHECK_REL(mean, th_ex, 5e-3, "0.95 g tan(alpha): the static tilt W(b - a/3) = M a h + W h th (0.5%)");
    CHECK_TRUE(max_abs_theta(&r, NULL) < 0.05 * rp.alpha, "0.95 g tan(alpha): no rocking (|theta| < 0.05 alpha)");
    /* held on the ground, the body moves with it: its absolute acceleration is the ground's */
    double amean = mean_after(&r, "acc_abs_x", 3.0);
    CHECK_REL(amean, 0.95 * ga, 1e-3, "0.95 g tan(alpha): the CG's absolute acceleration is the ground's");
    wr_result_free(&r);
    /* the SRM under the same ramp: at rest all along (its initiation is at g tan(alpha)) */
    wr_rigid_def rd = wr_model_rigid_def(&d, WR_RIGID_SRM);
    rd.duration = 3.5;
    rd.ground_h = &d.ground.h;
    wr_table rs;
    CHECK_TRUE(wr_rigid_run(&rd, &rs, &err) == WR_OK, "SRM, 0.95 g tan(alpha): runs");
    double srm_max = 0;
    int cts = wr_table_col(&rs, "theta");
    for (size_t i = 0; i < rs.nrows; ++i) srm_max = fmax(srm_max, fabs(wr_table_at(&rs, i, cts)));
    CHECK_TRUE(srm_max == 0.0 && rs.nrows > 3000, "SRM, 0.95 g tan(alpha): at rest on its base (theta = 0 in every row)");
    wr_table_free(&rs);
    wr_result_free(&r);
    for (int i = 0; i < 400; ++i) acc[i] *= 1.05 / 0.95;
    d.body.rayleigh_alpha = base.body.rayleigh_alpha;
    st = run_def(&d, &r, &err);
    double mx = max_abs_theta(&r, NULL), t_on = NAN, sgn_w = 0;
    for (size_t i = 0; i < r.series.nrows && sgn_w == 0; ++i)
      if (fabs(wr_table_at(&r.series, i, ct)) > 0.01 * rp.alpha) sgn_w = copysign(1.0, wr_table_at(&r.series, i, ct));
    printf("     1.05 g tan(alpha): status %s, max |theta| %.3g rad\n", wr_status_name(st), mx);
    CHECK_TRUE((st == WR_OK || st == WR_OVERTURNED) && mx > 0.5 * rp.alpha, "1.05 g tan(alpha): it rocks (past alpha/2)");
    wr_result_free(&r);
    /* the SRM starts when a_h reaches g tan(alpha) on the ramp: t = 1.5 s / 1.05,
     * toward the same side (theta > 0: the load -M a_h, a_h > 0, tips it onto the -x corner) */
    CHECK_TRUE(wr_rigid_run(&rd, &rs, &err) == WR_OK || err.status == WR_OVERTURNED, "SRM, 1.05 g tan(alpha): runs");
    double sgn_s = 0;
    for (size_t i = 0; i < rs.nrows; ++i) {
      double th = wr_table_at(&rs, i, cts);
      if (isnan(t_on) && th != 0.0) t_on = wr_table_at(&rs, i > 0 ? i - 1 : 0, 0);
      if (sgn_s == 0 && fabs(th) > 0.01 * rp.alpha) sgn_s = copysign(1.0, th);
    }
    printf("     SRM, 1.05 g tan(alpha): onset %.4f s (a_h = g tan(alpha) at %.4f s), side %+g (Winkler %+g)\n", t_on,
           1.5 / 1.05, sgn_s, sgn_w);
    CHECK_NEAR(t_on, 1.5 / 1.05, 2e-3, "SRM: rocking starts when a_h = g tan(alpha) (to the output step)");
    CHECK_TRUE(sgn_s == sgn_w && sgn_s > 0, "SRM and Winkler rock onto the same corner (theta > 0 for a_h > 0)");
    wr_table_free(&rs);
  }
  /* ---- El Centro: energy with the input work; the same samples as a CSV ---- */
  {
    wr_model_def d = base;
    d.ground.h = wr_default_motion_def();
    d.ground.h.kind = WR_MOTION_SAMPLES;
    snprintf(d.ground.h.path, sizeof d.ground.h.path, "cases/ground/elCentro.AT2");
    d.ground.h.to_accel = g;
    d.solver.duration = 8.0;
    wr_result r;
    wr_error err;
    CHECK_TRUE(run_def(&d, &r, &err) == WR_OK, "El Centro x 1: runs");
    double t1, m1 = max_abs_theta(&r, &t1);
    int cw = wr_table_col(&r.series, "W_input");
    double win = wr_table_at(&r.series, r.series.nrows - 1, cw);
    printf("     El Centro: max |theta| %.4f rad at %.2f s, input work %.4g kip in, balance %.3g\n", m1, t1, win,
           r.stats.max_balance_error);
    CHECK_TRUE(r.stats.max_balance_error < 1e-3 && win > 0, "El Centro: balance with the input work below 1e-3 of it");
    CHECK_TRUE(m1 > 0.05 * rp.alpha && m1 < rp.alpha, "El Centro x 1: it rocks and does not overturn");
    wr_result_free(&r);
    /* the same samples as a CSV (t [s], a [g]) */
    double *a;
    size_t n;
    double dt;
    wr_at2_read("cases/ground/elCentro.AT2", &a, &n, &dt, &err);
    char path[] = "/tmp/wr_test_ground_XXXXXX";
    int fd = mkstemp(path);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) return 1;
    fprintf(f, "t [s],a [g]\n");
    for (size_t i = 0; i < n; ++i) fprintf(f, "%.10g,%.10g\n", i * dt, a[i]);
    fclose(f);
    free(a);
    snprintf(d.ground.h.path, sizeof d.ground.h.path, "%s", path);
    d.ground.h.csv = 1;
    CHECK_TRUE(run_def(&d, &r, &err) == WR_OK, "El Centro as a CSV: runs");
    double m2 = max_abs_theta(&r, NULL);
    CHECK_REL(m2, m1, 1e-9, "El Centro: the CSV of the same samples gives the same peak");
    wr_result_free(&r);
    remove(path);
    /* the two formulations under the record (test_condensed's contract is
     * for releases; a record's first second is below its rocking) */
    d.solver.formulation = d.solver.formulation == WR_FORMULATION_FULL ? WR_FORMULATION_CONDENSED : WR_FORMULATION_FULL;
    snprintf(d.ground.h.path, sizeof d.ground.h.path, "cases/ground/elCentro.AT2");
    d.ground.h.csv = 0;
    CHECK_TRUE(run_def(&d, &r, &err) == WR_OK, "El Centro, the other formulation: runs");
    double t3, m3 = max_abs_theta(&r, &t3);
    printf("     El Centro, the other formulation: max |theta| %.6f rad at %.3f s (%.6f at %.3f)\n", m3, t3, m1, t1);
    CHECK_REL(m3, m1, 5e-3, "El Centro: full and condensed peaks within 0.5%");
    wr_result_free(&r);
  }
  /* ---- the linearised SRM under a one-sine pulse: its closed form ----
   * On corner S = +1 with theta'' = -p^2 (alpha - theta) + p^2 a(t)/g,
   * a = A sin(w t), from rest at the onset t_i (A sin(w t_i) = g alpha, the
   * linear initiation): theta = alpha + B sin(w t) + c1 cosh p(t - t_i) +
   * c2 sinh p(t - t_i), B = -p^2 (A/g)/(w^2 + p^2), c1 = -(alpha + B sin w t_i),
   * c2 = -B w cos(w t_i)/p (derived in docs/ground.md), until the first impact. */
  {
    wr_rigid_def rd = wr_model_rigid_def(&base, WR_RIGID_SRM_LINEAR);
    wr_motion_def m = wr_default_motion_def();
    m.kind = WR_MOTION_PULSE;
    m.shape = WR_PULSE_ONE_SINE;
    m.frequency = 1.0;
    m.amplitude = 2.0 * g * rp.alpha; /* twice the linear uplift acceleration */
    rd.ground_h = &m;
    rd.duration = 1.0;
    rd.output_dt = 1e-3;
    wr_table rs;
    wr_error err;
    wr_status st = wr_rigid_run(&rd, &rs, &err);
    CHECK_TRUE(st == WR_OK || st == WR_OVERTURNED, "linear SRM under a one-sine pulse: runs");
    double p = rp.p, w = 2 * M_PI, A = m.amplitude, al = rp.alpha, ti = asin(g * al / A) / w;
    double B = -p * p * (A / g) / (w * w + p * p), c1 = -(al + B * sin(w * ti)), c2 = -B * w * cos(w * ti) / p;
    int ct = wr_table_col(&rs, "theta");
    double worst = 0;
    int n = 0;
    for (size_t i = 0; i < rs.nrows; ++i) {
      double t = wr_table_at(&rs, i, 0), th = wr_table_at(&rs, i, ct);
      if (t <= ti + 1e-6) continue;
      if (th <= 0) break; /* the first impact */
      double ex = al + B * sin(w * t) + c1 * cosh(p * (t - ti)) + c2 * sinh(p * (t - ti));
      worst = fmax(worst, fabs(th - ex));
      ++n;
    }
    printf("     linear SRM, one-sine 2 g alpha at 1 Hz: onset %.4f s, %d rows against the closed form, worst %.3g rad\n",
           ti, n, worst);
    CHECK_TRUE(n > 50 && worst < 1e-6, "linear SRM under a one-sine pulse: the closed form to 1e-6 rad");
    wr_table_free(&rs);
  }
  /* ---- sliding: on a pad of friction mu = 0.05 a held ground acceleration
   * of 0.1 g (below g tan(alpha) = 0.178 g: no rocking) exceeds what
   * friction can carry, so the body slides and its absolute acceleration is
   * the Coulomb limit mu g (Coulomb's law; the pad's tangential springs
   * saturate) ---- */
  {
    static double acc[300];
    for (int i = 0; i < 300; ++i) acc[i] = (i < 50 ? i / 50.0 : 1.0) * 0.1 * g;
    wr_model_def d = base;
    d.pad.friction = 0.05;
    /* Rayleigh ALPHA acts on the velocity relative to the foundation frame: it
     * drags a sliding body (0.5/s x 25 in/s: +55% here); off for this check */
    d.body.rayleigh_alpha = 0.0;
    d.ground.h = wr_default_motion_def();
    d.ground.h.kind = WR_MOTION_SAMPLES;
    d.ground.h.a = acc;
    d.ground.h.n = 300;
    d.ground.h.dt = 0.01;
    d.solver.duration = 2.5;
    wr_result r;
    wr_error err;
    wr_status st = run_def(&d, &r, &err);
    double a_abs = mean_after(&r, "acc_abs_x", 1.5);
    int cbx = wr_table_col(&r.series, "base_x");
    double slip = wr_table_at(&r.series, r.series.nrows - 1, cbx);
    printf("     sliding (mu 0.05, a_g 0.1 g): %s, absolute acceleration %.5g (mu g = %.5g), base moved %.4g in\n",
           wr_status_name(st), a_abs, 0.05 * g, slip);
    CHECK_TRUE(st == WR_OK && max_abs_theta(&r, NULL) < 0.05 * rp.alpha, "sliding: runs, no rocking");
    CHECK_REL(a_abs, 0.05 * g, 1e-3, "sliding: the absolute acceleration is the Coulomb limit mu g (0.1%)");
    CHECK_TRUE(slip < -1.0, "sliding: the base slides back relative to the foundation (> 1 in by 2.5 s)");
    wr_result_free(&r);
  }
  /* ---- SRM-CR under a horizontal acceleration: rocking starts when the
   * overturning moment M a_h R cos(alpha) exceeds gravity's M g R sin(alpha)
   * plus the prestress's F_PT b (Eq A-2 at theta = 0, b = R sin(alpha)): a_h >
   * g tan(alpha) + F_PT b / (M R cos(alpha)) ---- */
  {
    wr_model_def dc = load_case_def("cases/system1_cr_5p5kip_3pct.yaml");
    dc.initial.drift = 0.0;
    wr_rigid_props pc = wr_body_rigid_props(&dc.body, dc.units.g);
    wr_rigid_def rd = wr_model_rigid_def(&dc, WR_RIGID_SRM_CR);
    double Fb = rd.f_pt * pc.R * sin(pc.alpha);
    double a_on = g * tan(pc.alpha) + Fb / (pc.mass * pc.R * cos(pc.alpha));
    static double acc[400];
    for (int i = 0; i < 400; ++i) acc[i] = (i * 0.01 < 3.0 ? i * 0.01 / 3.0 : 1.0) * 1.2 * a_on;
    wr_motion_def m = wr_default_motion_def();
    m.kind = WR_MOTION_SAMPLES;
    m.a = acc;
    m.n = 400;
    m.dt = 0.01;
    rd.ground_h = &m;
    rd.theta0 = 0.0;
    rd.duration = 3.5;
    wr_table rs;
    wr_error err;
    wr_status st = wr_rigid_run(&rd, &rs, &err);
    int cts = wr_table_col(&rs, "theta");
    double t_on = NAN;
    for (size_t i = 1; i < rs.nrows && isnan(t_on); ++i)
      if (wr_table_at(&rs, i, cts) != 0.0) t_on = wr_table_at(&rs, i - 1, 0);
    printf("     SRM-CR (5.5 kip): onset %.4f s, closed form %.4f s (a_h = %.4g g: g tan(alpha) %.4g g + prestress)\n", t_on,
           3.0 / 1.2, a_on / g, tan(pc.alpha));
    CHECK_TRUE(st == WR_OK || st == WR_OVERTURNED, "SRM-CR under a ramp: runs");
    CHECK_NEAR(t_on, 3.0 / 1.2, 2e-3, "SRM-CR: rocking starts at a_h = g tan(alpha) + F_PT b/(M R cos(alpha))");
    wr_table_free(&rs);
  }
  /* ---- the input work with column modes: -a_g on the rate of the mass
   * moment M r_G + sum S_k q_k u_k(theta), whose modal part has the term
   * S_k q_k om w_k (without it the balance missed by 6e-5; review of this
   * session) ---- */
  {
    wr_model_def d = column_block_def(36.5, 2, 1, 300.0); /* a soft column: large modal coordinates */
    d.pad.law = WR_DASHPOT_HUNT_CROSSLEY;
    d.pad.damping_ratio = 0.05; /* (friction stays: the ground's push reaches the body through it) */
    d.flex.damping[0] = d.flex.damping[1] = 0.0;
    d.flex.axial_damping = 0.0;
    d.initial.drift = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 1.5;
    wr_rigid_props rq = wr_body_rigid_props(&d.body, d.units.g);
    d.ground.h = wr_default_motion_def();
    d.ground.h.kind = WR_MOTION_PULSE;
    d.ground.h.shape = WR_PULSE_ONE_SINE;
    d.ground.h.frequency = 2.0;
    d.ground.h.amplitude = 2.5 * g * tan(rq.alpha);
    wr_result r;
    wr_error err;
    wr_status st = run_def(&d, &r, &err);
    printf("     modes under a pulse (rtol 1e-10): %s, max |theta| %.3g rad, input work %.4g, balance %.3g of it\n",
           wr_status_name(st), max_abs_theta(&r, NULL),
           wr_table_at(&r.series, r.series.nrows - 1, wr_table_col(&r.series, "W_input")), r.stats.max_balance_error);
    CHECK_TRUE((st == WR_OK || st == WR_OVERTURNED) && r.stats.max_balance_error < 1e-6,
               "2 bending + 1 axial modes under a pulse: the balance with the input work closes (1e-6)");
    wr_result_free(&r);
  }
  /* ---- overturning and coming back ---- */
  {
    wr_model_def d = base;
    d.ground.h = wr_default_motion_def();
    d.ground.h.kind = WR_MOTION_PULSE;
    d.ground.h.shape = WR_PULSE_ONE_SINE;
    d.ground.h.frequency = 2.0;
    d.ground.h.amplitude = 3 * ga;
    d.solver.duration = 4.0;
    wr_result r;
    wr_error err;
    wr_status st = run_def(&d, &r, &err);
    printf("     one-sine 3 g tan(alpha), 2 Hz: %s (%s)\n", wr_status_name(st), err.message);
    CHECK_TRUE(st == WR_OVERTURNED && err.time > 0.5 && strstr(err.message, "pi/2") &&
                   (strstr(err.message, "-x") || strstr(err.message, "+x")),
               "one-sine 3 g tan(alpha): WR_OVERTURNED, its time and direction");
    CHECK_TRUE(r.series.nrows > 100 && fabs(wr_table_at(&r.series, r.series.nrows - 1, 0) - err.time) < 2e-3,
               "overturned: the series up to that time is kept");
    wr_result_free(&r);
    d.ground.h.amplitude = 6 * ga;
    st = run_def(&d, &r, &err);
    double mx = max_abs_theta(&r, NULL);
    printf("     one-sine 6 g tan(alpha): %s, max |theta| %.4f rad (alpha %.4f)\n", wr_status_name(st), mx, rp.alpha);
    CHECK_TRUE(st == WR_OK && mx > rp.alpha, "one-sine 6 g tan(alpha): past alpha and back (no overturning)");
    wr_result_free(&r);
  }
  /* ---- winkrock spectrum (CLI): the SRM below g tan(alpha) never rocks (its
   * initiation condition); the table does not depend on the threads; the
   * Winkler model's cells classified as the SRM's (an independent model) ---- */
  {
    char dir[] = "/tmp/wr_test_ground_spec_XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char d1[700], d2[700], p1[800], p2[800], cs[800];
    snprintf(d1, sizeof d1, "%s/j1", dir);
    snprintf(d2, sizeof d2, "%s/j2", dir);
    /* the bundled System 1 without ALPHA (the SRM has no continuous damping) */
    snprintf(cs, sizeof cs, "%s/case.yaml", dir);
    FILE *in = fopen("cases/system1_free_3pct.yaml", "r"), *out = fopen(cs, "w");
    if (!in || !out) return 1;
    char line[1024];
    while (fgets(line, sizeof line, in))
      if (strncmp(line, "  rayleigh_alpha:", 17)) fputs(line, out);
    fclose(in);
    fclose(out);
    const char *grid = "--model both --freq 1:12:5 --accel 0.6:8:6 --springs 16";
    char a1[300], a2[300];
    snprintf(a1, sizeof a1, "%s --jobs 1", grid);
    snprintf(a2, sizeof a2, "%s --jobs 2", grid);
    CHECK_TRUE(run_spectrum(cs, a1, d1) == 0 && run_spectrum(cs, a2, d2) == 0, "spectrum: runs on 1 and 2 threads");
    static double w1[64][4], w2[64][4], s1[64][4];
    snprintf(p1, sizeof p1, "%s/spectrum_winkler.csv", d1);
    snprintf(p2, sizeof p2, "%s/spectrum_winkler.csv", d2);
    int nw1 = read_spectrum(p1, w1, 64), nw2 = read_spectrum(p2, w2, 64);
    snprintf(p1, sizeof p1, "%s/spectrum_srm.csv", d1);
    int ns = read_spectrum(p1, s1, 64);
    CHECK_TRUE(nw1 == 30 && nw2 == 30 && ns == 30, "spectrum: 5 x 6 cells per model");
    int same = nw1 == nw2, below = 1, agree = 0, nb = 0;
    for (int i = 0; i < nw1 && i < nw2; ++i)
      same &= !memcmp(w1[i], w2[i], sizeof w1[i]);
    for (int i = 0; i < ns; ++i) {
      if (s1[i][1] < 1.0) below &= s1[i][2] == 0.0 && s1[i][3] == 0.0, ++nb;
      agree += i < nw1 && w1[i][3] == s1[i][3];
    }
    printf("     spectrum: %d SRM cells below g tan(alpha), Winkler and SRM agree on %d of %d cells\n", nb, agree, ns);
    CHECK_TRUE(same, "spectrum: the same table on 1 and 2 threads");
    CHECK_TRUE(nb == 5 && below, "spectrum: the SRM does not rock below a_p = g tan(alpha) (its initiation)");
    CHECK_TRUE(agree >= 28, "spectrum: Winkler and SRM classify (overturned or not) at least 28 of 30 cells alike");
    /* an IDA curve over El Centro's scale factors (--scales): below the scale
     * whose PGA is g tan(alpha) (0.178 / 0.3188 g = 0.56) the SRM never rocks;
     * at scale 1 the cell is the SRM's own run of the case */
    char d3[700], p3[800];
    snprintf(d3, sizeof d3, "%s/ida", dir);
    CHECK_TRUE(run_spectrum("cases/system1_elcentro.yaml", "--model srm --scales 0.25:1:4 --duration 8", d3) == 0,
               "spectrum --scales (an IDA curve) runs");
    snprintf(p3, sizeof p3, "%s/ida_srm.csv", d3);
    static double ida[8][4];
    int ni = read_spectrum(p3, ida, 8);
    wr_model_def de = load_case_def("cases/system1_elcentro.yaml");
    double direct = srm_ground_peak(&de, 8.0);
    printf("     IDA (SRM, El Centro): scales 0.25, 0.5, 0.75, 1 -> max |theta|/alpha %.3g %.3g %.3g %.4f (direct run %.4f)\n",
           ni > 0 ? ida[0][2] : NAN, ni > 1 ? ida[1][2] : NAN, ni > 2 ? ida[2][2] : NAN, ni > 3 ? ida[3][2] : NAN, direct);
    CHECK_TRUE(ni == 4 && ida[0][2] == 0 && ida[1][2] == 0 && ida[2][2] > 0,
               "IDA: no rocking below the scale whose PGA is g tan(alpha), rocking above it");
    CHECK_REL(ni == 4 ? ida[3][2] : NAN, direct, 1e-9, "IDA: the cell at scale 1 is the case's own SRM run");
    char cmd[800];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) printf("     (could not remove %s)\n", dir);
  }
  /* ---- the rigid models' energy balance under a record: E + e_impact +
   * e_cont - w_input = E(0) (the work of the ground's inertial loads), to 1e-6
   * of the input work (a block that settles gives what it still has to its
   * impacts), for the SRM, its linearised form, the MFRM (El
   * Centro) and the SRM-CR (System 1 with 5.5 kip, El Centro x 2) ---- */
  {
    const char *cases[2] = {"cases/system1_elcentro.yaml", "cases/system1_cr_5p5kip_3pct.yaml"};
    const wr_rigid_kind kinds[2][3] = {{WR_RIGID_SRM, WR_RIGID_SRM_LINEAR, WR_RIGID_MFRM}, {WR_RIGID_SRM_CR}};
    const char *names[2][3] = {{"SRM", "linear SRM", "MFRM"}, {"SRM-CR"}};
    for (int c = 0; c < 2; ++c) {
      wr_model_def d = load_case_def(cases[c]);
      if (c == 1) set_record(&d, "cases/ground/elCentro.AT2", 2.0);
      wr_motion_def gm;
      double *buf = NULL;
      wr_error e;
      if (wr_motion_load(&d.ground.h, "ground.horizontal", &gm, &buf, &e) != WR_OK) continue;
      for (int k = 0; k < (c ? 1 : 3); ++k) {
        wr_rigid_def rd = wr_model_rigid_def(&d, kinds[c][k]);
        rd.ground_h = &gm;
        rd.theta0 = 0;
        rd.duration = 12.0;
        wr_table t;
        wr_status st = wr_rigid_run(&rd, &t, &e);
        int cE = wr_table_col(&t, "energy"), cI = wr_table_col(&t, "e_impact"), cC = wr_table_col(&t, "e_cont"),
            cW = wr_table_col(&t, "w_input");
        double worst = 0, wmax = 0, impacts = 0;
        for (size_t i = 0; cW >= 0 && i < t.nrows; ++i) {
          double b = wr_table_at(&t, i, cE) + wr_table_at(&t, i, cI) + wr_table_at(&t, i, cC) -
                     wr_table_at(&t, i, cW) - wr_table_at(&t, 0, cE);
          worst = fmax(worst, fabs(b));
          wmax = fmax(wmax, fabs(wr_table_at(&t, i, cW)));
          impacts = wr_table_at(&t, i, cI);
        }
        printf("     %s under El Centro%s: %s, input work up to %.4g kip in, impacts lost %.4g, balance %.2e of it\n",
               names[c][k], c ? " x 2" : "", wr_status_name(st), wmax, impacts, wmax > 0 ? worst / wmax : NAN);
        char what[200];
        snprintf(what, sizeof what, "%s under a record: E + e_impact + e_cont - w_input = E(0) to 1e-6 of the input work",
                 names[c][k]);
        CHECK_TRUE((st == WR_OK || st == WR_OVERTURNED) && cW >= 0 && wmax > 0 && impacts > 0 && worst < 1e-6 * wmax, what);
        wr_table_free(&t);
      }
      free(buf);
    }
  }
  /* ---- compare of a controlled-rocking case from rest under a record: the
   * SRM-CR with r_PT takes the Winkler model's static r_PT at 1% drift (at
   * theta = 0 it is 0/0), the pushover's value, and writes its series ---- */
  {
    char dir[] = "/tmp/wr_test_ground_cmp_XXXXXX";
    if (mkdtemp(dir) && getenv("WR_CLI")) {
      static char text[9000];
      FILE *cf = fopen("cases/system1_cr_5p5kip_3pct.yaml", "r");
      size_t hn = cf ? fread(text, 1, sizeof text - 300, cf) : 0;
      if (cf) fclose(cf);
      text[hn] = 0;
      char *dr = strstr(text, "drift: 0.0300");
      if (dr) memcpy(dr, "drift: 0.0000", 13);
      char cwd[600], cpath[800], cmd[2600], out[900];
      if (!getcwd(cwd, sizeof cwd)) cwd[0] = 0;
      snprintf(text + strlen(text), sizeof text - strlen(text),
               "ground:\n  horizontal:\n    record: %s/cases/ground/elCentro.AT2\n    scale: 2.0\n", cwd);
      snprintf(cpath, sizeof cpath, "%s/cr_ec.yaml", dir);
      FILE *f = fopen(cpath, "w");
      if (f) fputs(text, f), fclose(f);
      snprintf(out, sizeof out, "%s/out", dir);
      snprintf(cmd, sizeof cmd, "'%s' compare '%s' --duration 3 --springs 16 --out '%s' > '%s/log' 2>&1", getenv("WR_CLI"),
               cpath, out, dir);
      int rc = system(cmd);
      char lp[1200], line[600];
      snprintf(lp, sizeof lp, "%s/log", dir);
      double used = NAN;
      FILE *lf = fopen(lp, "r");
      while (lf && fgets(line, sizeof line, lf)) {
        char *q = strstr(line, "with r_PT = ");
        if (q) used = strtod(q + 12, NULL);
      }
      if (lf) fclose(lf);
      wr_model_def d = load_case_def("cases/system1_cr_5p5kip_3pct.yaml");
      d.pad.n_springs = 16;
      wr_model *m;
      wr_error e;
      wr_table t;
      double th = 0.01, want = NAN;
      if (wr_model_create(&d, &m, &e) == WR_OK) {
        if (wr_model_pushover(m, &th, 1, &t, &e) == WR_OK) want = wr_table_at(&t, 0, wr_table_col(&t, "r_pt")), wr_table_free(&t);
        wr_model_destroy(m);
      }
      snprintf(lp, sizeof lp, "%s/srm-cr-rpt_series.csv", out);
      wr_table rs;
      size_t rows = 0;
      if (wr_csv_read_table(lp, &rs, &e) == WR_OK) rows = rs.nrows, wr_table_free(&rs);
      printf("     compare from rest under El Centro x 2: exit %d, r_PT used %.4f (pushover at 1%%: %.4f), "
             "srm-cr-rpt rows %zu\n", WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, used, want, rows);
      CHECK_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0 && rows > 100 && fabs(used - want) < 1e-4,
                 "compare from rest: the SRM-CR with r_PT runs on the Winkler model's static r_PT at 1% drift");
      snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
      if (system(cmd) != 0) printf("     (could not remove %s)\n", dir);
    }
  }
  /* ---- the rigid limit under pulses: on a 100x stiffer pad (ALPHA 0) the
   * Winkler peaks are the SRM's once the SRM is given the Winkler model's own
   * impact loss (its COR measured from a free release); with Housner's COR
   * they stay 5% apart (docs/ground.md) ---- */
  {
    wr_model_def dw = load_case_def("cases/system1_free_3pct.yaml");
    dw.body.rayleigh_alpha = 0;
    dw.pad.modulus *= 100;
    dw.pad.n_springs = 16;
    dw.solver.duration = 2.0;
    wr_model *m;
    wr_result res;
    wr_error e;
    double cor = NAN;
    if (wr_model_create(&dw, &m, &e) == WR_OK) {
      if (wr_model_run(m, &res, &e) == WR_OK) {
        size_t n = res.series.nrows;
        double *tt = malloc(n * sizeof *tt), *th = malloc(n * sizeof *th), *om = malloc(n * sizeof *om);
        wr_table_column(&res.series, 0, tt);
        wr_table_column(&res.series, wr_table_col(&res.series, "theta"), th);
        wr_table_column(&res.series, wr_table_col(&res.series, "theta_dot"), om);
        double guard, window;
        wr_model_impact_windows(&dw, &guard, &window);
        wr_series_summary sm;
        wr_rigid_props p = wr_body_rigid_props(&dw.body, dw.units.g);
        if (wr_series_impacts_fitted(tt, th, om, n, p.I_o, 1e-4, guard, window, &sm, &e) == WR_OK && sm.n_impacts >= 3) {
          cor = 0;
          for (int k = 0; k < 3; ++k) cor += sm.impacts[k].cor / 3;
        }
        wr_series_summary_free(&sm);
        free(tt), free(th), free(om);
      }
      wr_result_free(&res);
      wr_model_destroy(m);
    }
    printf("     stiff pad: the Winkler model's COR (first 3 impacts) %.4f, Housner's %.4f\n", cor,
           wr_srm_cor_housner(rp.mass, rp.R, rp.I_o, rp.alpha));
    const double cells[][2] = {{8.414, 2.0}, {8.414, 5.0}, {12.0, 2.75}, {12.0, 8.0}, {5.9, 2.0}};
    double worst = 0, worst_h = 0;
    for (int c = 0; c < 5; ++c) {
      wr_model_def d = dw;
      d.initial.drift = 0;
      d.ground.h = wr_default_motion_def();
      d.ground.h.kind = WR_MOTION_PULSE;
      d.ground.h.shape = WR_PULSE_ONE_SINE;
      d.ground.h.amplitude = cells[c][1] * ga;
      d.ground.h.frequency = cells[c][0] * rp.p / (2 * M_PI);
      d.solver.duration = 1 / d.ground.h.frequency + 3.0;
      double pw = NAN;
      if (wr_model_create(&d, &m, &e) == WR_OK) {
        if (wr_model_run(m, &res, &e) == WR_OK) {
          int ct = wr_table_col(&res.series, "theta");
          pw = 0;
          for (size_t k = 0; k < res.series.nrows; ++k) pw = fmax(pw, fabs(wr_table_at(&res.series, k, ct)));
          pw /= rp.alpha;
        }
        wr_result_free(&res);
        wr_model_destroy(m);
      }
      wr_model_def dr = d;
      dr.cor_rigid = cor;
      double ps = srm_ground_peak(&dr, d.solver.duration);
      dr.cor_rigid = 0; /* Housner's */
      double ph = srm_ground_peak(&dr, d.solver.duration);
      printf("     omega_p/p %.3f, a_p %.2f g tan(alpha): Winkler %.4f, SRM with its COR %.4f (%+.2f%%), with Housner's "
             "%.4f (%+.2f%%)\n", cells[c][0], cells[c][1], pw, ps, 100 * (pw / ps - 1), ph, 100 * (pw / ph - 1));
      worst = isfinite(pw / ps) ? fmax(worst, fabs(pw / ps - 1)) : INFINITY;
      worst_h = fmax(worst_h, fabs(pw / ph - 1));
    }
    CHECK_TRUE(worst < 0.02, "stiff pad under one-sine pulses: Winkler peaks within 2% of the SRM's with the "
                             "Winkler model's own COR (5 safe cells)");
    CHECK_TRUE(worst_h > 0.02, "... and not with Housner's COR (the difference is the impact law)");
  }
  CHECK_DONE();
}
