/* Unbonded post-tensioned tendons (MODEL.md section 1, 5; thesis Chapter 4).
 * Independent answers, each named where it is used:
 *  - the analytic Jacobian against difference quotients;
 *  - rigid-limit elongation from the geometry of a rigid rotation about the
 *    corner (closed form below), whose slope at theta -> 0 is b (Eq 4-10);
 *  - with the thesis pad the elongation falls below it, more for larger F_PT
 *    (the trend of Fig 4-16): the contact zone moves the rotation centre in;
 *  - contact length under weight + tendon: sqrt(2 V/(k_w theta)), V the total
 *    vertical load (vertical equilibrium of a tensionless bed);
 *  - energy conservation with the tendon and no damping or friction;
 *  - yield: a strand pulled past F_y flows to F_y and keeps its plastic
 *    elongation, so it comes back with F_PT - k p (elastic-plastic law). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"
#include "winkrock/case.h"
#include "winkrock/rigid.h"

static const double H = 66.0, D = 30.0, b = 7.0;

static wr_model_def with_tendon(double drift, int n, double fpt) {
  wr_model_def d = system1_def(drift, n);
  d.n_tendons = 1;
  d.tendons[0] = (wr_tendon_def){0, H, 0, -D, 0.153 * 28500, 0, fpt, 0, 0};
  return d;
}

/* tendon elongation for a rigid rotation theta about the -x corner, the base
 * centre held at x = 0: the top anchor is at (-H sin th, b sin th + H cos th),
 * the foundation anchor at (0, -D) */
static double rigid_elongation(double th) {
  double ax = -H * sin(th), ay = b * sin(th) + H * cos(th) + D;
  return hypot(ax, ay) - (H + D);
}

static double static_elongation(wr_model_def d, double th, double *tforce, double *cl) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_static_state s;
  wr_model_static_tilt(m, th, 0.0, &s, &err);
  if (tforce) *tforce = s.tendon_force;
  if (cl) *cl = s.contact_length;
  wr_model_destroy(m);
  return s.tendon_elongation;
}

/* Rigid limit, controlled rocking: the quarter period of a rigid body rocking
 * about its corner with the strand, from the energy integral
 *   I_o th'^2/2 = U(th0) - U(th),  U = M g R cos(alpha - th) + F_PT e + k e^2/2,
 * e(th) the exact elongation for rotation about the corner (-b, 0); by
 * quadrature after th = th0 - u^2 (the nonlinear SRM-CR, Eq A-2, with the
 * strand's true geometry). */
static double strand_e(double th, double Hh, double Dd) {
  double ax = -b + b * cos(th) - Hh * sin(th), ay = b * sin(th) + Hh * cos(th) + Dd;
  return hypot(ax, ay) - (Hh + Dd);
}
static double srm_cr_quarter(double M, double g, double R, double alpha, double Io, double fpt,
                             double k, double Hh, double Dd, double th0) {
  const int n = 20000;
  double U0 = M * g * R * cos(alpha - th0) + fpt * strand_e(th0, Hh, Dd) +
              0.5 * k * pow(strand_e(th0, Hh, Dd), 2);
  double Us = sqrt(th0), sum = 0;
  for (int i = 0; i < n; ++i) {
    double u = (i + 0.5) * Us / n, th = th0 - u * u, e = strand_e(th, Hh, Dd);
    double U = M * g * R * cos(alpha - th) + fpt * e + 0.5 * k * e * e;
    sum += 2 * u / sqrt(2 * (U0 - U) / Io);
  }
  return sum * Us / n;
}

int main(void) {
  /* ---- Jacobian with a tendon, elastic and yielding ---- */
  for (int yield = 0; yield <= 1; ++yield) {
    wr_model_def d = with_tendon(0.02, 12, 5.5);
    d.pad.damping_ratio = 0.1;
    if (yield) d.tendons[0].yield_force = 8.0;
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
    wr_static_solution sol;
    wr_static_initial(m, 0.02, y, yp, &sol, &err);
    perturb_state(m, y, yp);
    long r = m->tdn.off;
    y[r] *= 1.05;                  /* off its law */
    if (yield) y[r + 1] = 0.001;   /* some plastic elongation; the trial force is beyond F_y */
    double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
    CHECK_NEAR(e, 0.0, 1e-5, yield ? "Jacobian with a yielding tendon vs difference quotients"
                                   : "Jacobian with an elastic tendon vs difference quotients");
    free(y); free(yp);
    wr_model_destroy(m);
  }
  /* ---- elongation: rigid limit, slope b, finite pad, F_PT trend ---- */
  {
    wr_model_def stiff = with_tendon(0.0, 256, 5.5);
    stiff.pad.modulus = 6e6; /* 1000 x the grout: contact length ~ 1e-3 in */
    double th = 0.01, ex = rigid_elongation(th);
    double el = static_elongation(stiff, th, NULL, NULL);
    printf("     theta %.3g: rigid-geometry elongation %.6f in, Winkler (E = 6e6 ksi) %.6f in\n", th, ex, el);
    CHECK_REL(el, ex, 2e-3, "stiff pad: elongation -> rigid rotation about the corner");
    /* the rigid geometry's slope at theta -> 0 is b exactly (Eq 4-10): at
     * theta = 1e-3 it is b - theta H D/(2(H + D)) to second order */
    stiff.pad.modulus = 6e8;
    double el3 = static_elongation(stiff, 1e-3, NULL, NULL);
    CHECK_REL(rigid_elongation(1e-3) / 1e-3, b - 1e-3 * H * D / (2 * (H + D)), 1e-5,
              "rigid geometry: elongation per radian = b - theta H D/(2(H+D))");
    CHECK_REL(el3 / 1e-3, rigid_elongation(1e-3) / 1e-3, 1e-3,
              "very stiff pad, theta = 1e-3: elongation per radian -> the rigid value (~ b)");
    double r_lo = static_elongation(with_tendon(0.0, 256, 0.18), th, NULL, NULL) / ex;
    double r_hi = static_elongation(with_tendon(0.0, 256, 10.85), th, NULL, NULL) / ex;
    printf("     thesis pad: elongation / rigid at F_PT 0.18 kip %.4f, at 10.85 kip %.4f\n", r_lo, r_hi);
    CHECK_TRUE(r_lo < 1.0 && r_hi < r_lo, "finite pad: elongation below the rigid value, falling as F_PT rises");
  }
  /* ---- contact length with the tendon's vertical load ---- */
  {
    wr_model_def d = with_tendon(0.0, 1024, 10.85);
    double th = 2e-3, T, cl;
    (void)static_elongation(d, th, &T, &cl);
    double W = d.body.mass * d.units.g, kw = d.pad.modulus * d.pad.depth / d.pad.thickness;
    /* the tendon is within 0.2 deg of vertical here: its vertical part is T cos(~0) */
    double ux = H * sin(th) / (H + D), V = W + T * sqrt(1 - ux * ux);
    CHECK_REL(cl, sqrt(2 * V / (kw * th)), 2e-3, "contact length sqrt(2(W + T_v)/(k_w theta))");
  }
  /* ---- the pushover (jack-held, with friction) gives the same contact length ---- */
  {
    wr_model_def d = with_tendon(0.0, 1024, 10.85);
    wr_model *m;
    wr_error err;
    wr_model_create(&d, &m, &err);
    double dr[3] = {1e-3, 1e-2, 3e-2};
    wr_table t;
    wr_status st = wr_model_pushover(m, dr, 3, &t, &err);
    double W = d.body.mass * d.units.g, kw = d.pad.modulus * d.pad.depth / d.pad.thickness, worst = 0;
    for (size_t i = 0; st == WR_OK && i < t.nrows; ++i) {
      double th = wr_table_at(&t, i, 1), T = wr_table_at(&t, i, wr_table_col(&t, "tendon_force"));
      double cl = wr_table_at(&t, i, wr_table_col(&t, "contact_length"));
      double ux = H * sin(th) / (H + D), V = W + T * sqrt(1 - ux * ux);
      worst = fmax(worst, fabs(cl / sqrt(2 * V / (kw * th)) - 1));
    }
    CHECK_TRUE(st == WR_OK && t.nrows == 3, "pushover runs at 0.1%, 1%, 3% drift");
    CHECK_NEAR(worst, 0.0, 3e-3, "pushover contact length = sqrt(2(W + T_v)/(k_w theta)) at each drift");
    wr_table_free(&t);
    wr_model_destroy(m);
  }
  /* ---- the pushover's na_led: the bottom LEDs' neutral axis from rest ----
   * A rigid base on the bed: at rest it sinks uniformly by d0 = V0/(k_w 2b)
   * (V0 = W + F_PT); at theta (uplift) the corner -b has sunk theta a, so the
   * base line moved, since rest, by theta (x + b) - theta a + d0, zero at
   * x0 = -b + a - d0/theta (a = sqrt(2V/(k_w theta))).  LEDs 1 in above the
   * base add (cos theta - 1) y_s: x0 moves by ~y_s theta/2 (0.5e-3 in at
   * 1e-3 rad, 1.5e-3 in at 3e-3: the tolerance) */
  {
    wr_model_def d = with_tendon(0.0, 1024, 10.85);
    d.n_sensors = 3;
    const double xs[3] = {-6, -2, 2};
    for (int i = 0; i < 3; ++i) {
      snprintf(d.sensors[i].name, sizeof d.sensors[i].name, "led%d", i + 1);
      d.sensors[i].x = xs[i], d.sensors[i].y = 1, d.sensors[i].bottom = 1;
    }
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
    double dr[3] = {0.0, 1e-3, 3e-3};
    wr_table t;
    wr_status st = wr_model_pushover(m, dr, 3, &t, &err);
    double W = d.body.mass * d.units.g, kw = d.pad.modulus * d.pad.depth / d.pad.thickness;
    double T0 = st == WR_OK ? wr_table_at(&t, 0, wr_table_col(&t, "tendon_force")) : NAN, d0 = (W + T0) / (kw * 2 * b);
    for (size_t i = 1; st == WR_OK && i < t.nrows; ++i) {
      double th = wr_table_at(&t, i, 1), T = wr_table_at(&t, i, wr_table_col(&t, "tendon_force"));
      double ux = H * sin(th) / (H + D), V = W + T * sqrt(1 - ux * ux), a = sqrt(2 * V / (kw * th));
      char what[160];
      snprintf(what, sizeof what, "pushover na_led at %g rad = -b + a - d0/theta (rigid base on the bed, from rest)", th);
      CHECK_NEAR(wr_table_at(&t, i, wr_table_col(&t, "na_led")), -b + a - d0 / th, 2e-3, what);
    }
    wr_table_free(&t);
    wr_model_destroy(m);
  }
  /* ---- energy with the tendon, no damping or friction ---- */
  {
    wr_model_def d = with_tendon(0.02, 32, 5.5);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 1.0;
    wr_model *m;
    wr_error err;
    wr_model_create(&d, &m, &err);
    wr_result res;
    wr_status st = wr_model_run(m, &res, &err);
    CHECK_TRUE(st == WR_OK, "tendon run completes");
    printf("     released %.5g kip*in, %ld steps\n", res.stats.energy_ref, res.stats.steps);
    CHECK_NEAR(res.stats.max_balance_error, 0.0, 1e-4, "energy conserved with a tendon (1 s, rtol 1e-10)");
    wr_result_free(&res);
    wr_model_destroy(m);
  }
  /* ---- yield and loss of prestress ---- */
  {
    wr_model_def d = with_tendon(0.03, 64, 5.5);
    double fy = 12.0;
    d.tendons[0].yield_force = fy;
    d.solver.duration = 1.0;
    wr_model *m;
    wr_error err;
    wr_model_create(&d, &m, &err);
    double k = m->tdn.k[0];
    wr_result res;
    wr_status st = wr_model_run(m, &res, &err);
    const wr_table *t = &res.series;
    int cf = wr_table_col(t, "tendon1_force"), ce = wr_table_col(t, "tendon1_elong");
    double dl0 = wr_table_at(t, 0, ce), p0 = (5.5 + k * dl0 - fy) / k;
    printf("     k = %.4g kip/in, elongation at release %.5f in, trial force %.4g kip\n", k, dl0,
           5.5 + k * dl0);
    CHECK_TRUE(st == WR_OK, "yielding run completes");
    CHECK_NEAR(wr_table_at(t, 0, cf), fy, 1e-9, "pulled past yield: the force at release is F_y");
    /* the plastic elongation read back from the outputs, p = dl - (T - F_PT)/k,
     * stays at p0 afterwards (later peaks are lower: no more yielding) */
    double worst = 0;
    for (size_t i = 0; i < t->nrows; ++i) {
      double T = wr_table_at(t, i, cf), dl = wr_table_at(t, i, ce);
      if (T > 0) worst = fmax(worst, fabs(dl - (T - 5.5) / k - p0));
    }
    CHECK_NEAR(worst, 0.0, 1e-6, "plastic elongation kept: p = (F_PT + k dl0 - F_y)/k throughout");
    printf("     prestress after yielding: %.4f kip (was 5.5)\n", 5.5 - k * p0);
    CHECK_TRUE(5.5 - k * p0 < 5.5 && p0 > 0, "prestress lost: F_PT - k p < F_PT");
    wr_result_free(&res);
    wr_model_destroy(m);
  }
  /* ---- the library's rigid-corner reference elongation = the test's own ---- */
  {
    wr_model_def d = with_tendon(0.03, 16, 5.5);
    d.tendons[0].found_y = -114;
    CHECK_REL(wr_tendon_rigid_elongation(&d, 0, 0.03), strand_e(0.03, H, 114), 1e-12,
              "wr_tendon_rigid_elongation = rotation about the corner (test's formula)");
  }
  /* ---- rigid limit of the controlled-rocking quarter period ---- */
  {
    const double Dd = 114.0, fpt = 5.5;
    const double E[3] = {600, 6000, 60000};
    double errs[3], tq[3], q = NAN;
    for (int k = 0; k < 3; ++k) {
      wr_model_def d = system1_def(0.03, 128);
      d.n_tendons = 1;
      d.tendons[0] = (wr_tendon_def){0, H, 0, -Dd, 0.217 * 29000, 0, fpt, 0, 0};
      d.pad.modulus = E[k];
      d.pad.law = WR_DASHPOT_NONE;
      d.solver.rtol = 1e-8;
      d.solver.atol_angle = 1e-12;
      d.solver.duration = 0.13;
      d.solver.output_rate = 50000;
      wr_model *m;
      wr_error err;
      wr_model_create(&d, &m, &err);
      wr_rigid_props p = wr_body_rigid_props(&d.body, d.units.g);
      if (k == 0)
        q = srm_cr_quarter(p.mass, d.units.g, p.R, p.alpha, p.I_o, fpt, m->tdn.k[0], H, Dd, 0.03);
      wr_result res;
      wr_model_run(m, &res, &err);
      const wr_table *s = &res.series;
      int ct = wr_table_col(s, "theta");
      double tz = NAN;
      for (size_t i = 1; i < s->nrows && isnan(tz); ++i) {
        double a = wr_table_at(s, i - 1, ct), c2 = wr_table_at(s, i, ct);
        if (a * c2 < 0) {
          double ta = wr_table_at(s, i - 1, 0), tb = wr_table_at(s, i, 0);
          tz = ta + (tb - ta) * a / (a - c2);
        }
      }
      errs[k] = fabs(tz - q) / q;
      tq[k] = tz;
      printf("     E_pad %6g ksi: T/4 = %.6f s vs rigid SRM-CR %.6f s, error %.3e\n", E[k], tz, q, errs[k]);
      wr_result_free(&res);
      wr_model_destroy(m);
    }
    CHECK_TRUE(errs[0] > errs[1] && errs[1] > errs[2],
               "controlled rocking: T/4 error falls as the pad stiffens");
    double order = log10(errs[1] / errs[2]);
    printf("     observed order per decade of stiffness %.3f\n", order);
    CHECK_TRUE(order > 0.4 && order < 0.7, "order about 1/2 (contact length ~ k^-1/2)");
    /* Richardson with the error ~ k^-1/2: T_inf = T3 - (T2 - T3)/(sqrt(10) - 1) */
    double tinf = tq[2] - (tq[1] - tq[2]) / (sqrt(10.0) - 1.0);
    CHECK_REL(tinf, q, 3e-4, "extrapolated rigid limit = the rigid SRM-CR quarter period");
  }
  /* ---- rigid limit vs the thesis's SRM-CR (Eq 4-12, 4-15, A-2) ----
   * SRM-CR takes the strand force along the centreline with lever arm b and
   * elongation b sin(theta) (Eq 4-10).  The true geometry drops below that by
   * theta H D/(2(H+D)) per radian (see rigid_elongation), so the comparison
   * uses a short anchor below the base (D = 1 in: 0.49 theta per radian) and
   * a small drift (0.5%), where the two agree to ~1e-4 in the elongation. The
   * stiffness is kept at 35 kip/in (free length 180 in). */
  {
    const double Dd = 1.0, fpt = 5.5, th0 = 0.005;
    const double E[3] = {600, 6000, 60000};
    double tq[3], qa2 = NAN, q415 = NAN, dev = NAN;
    for (int k = 0; k < 3; ++k) {
      wr_model_def d = system1_def(th0, 128);
      d.n_tendons = 1;
      d.tendons[0] = (wr_tendon_def){0, H, 0, -Dd, 0.217 * 29000, 180.0, fpt, 0, 0};
      d.pad.modulus = E[k];
      d.pad.law = WR_DASHPOT_NONE;
      d.solver.rtol = 1e-8;
      d.solver.atol_angle = 1e-12;
      d.solver.duration = 0.08;
      d.solver.output_rate = 50000;
      wr_model *m;
      wr_error err;
      wr_model_create(&d, &m, &err);
      wr_result res;
      wr_model_run(m, &res, &err);
      const wr_table *s = &res.series;
      int ct = wr_table_col(s, "theta");
      tq[k] = NAN;
      for (size_t i = 1; i < s->nrows && isnan(tq[k]); ++i) {
        double a = wr_table_at(s, i - 1, ct), c2 = wr_table_at(s, i, ct);
        if (a * c2 < 0) {
          double ta = wr_table_at(s, i - 1, 0), tb = wr_table_at(s, i, 0);
          tq[k] = ta + (tb - ta) * a / (a - c2);
        }
      }
      if (k == 2) {
        wr_rigid_props p = wr_body_rigid_props(&d.body, d.units.g);
        wr_rigid_def rd = wr_model_rigid_def(&d, WR_RIGID_SRM_CR);
        wr_table rt;
        if (wr_rigid_run(&rd, &rt, &err) == WR_OK) {
          int cr = wr_table_col(&rt, "theta");
          for (size_t i = 1; i < rt.nrows && isnan(qa2); ++i) {
            double a = wr_table_at(&rt, i - 1, cr), c2 = wr_table_at(&rt, i, cr);
            if (a * c2 <= 0 && a != 0) {
              double ta = wr_table_at(&rt, i - 1, 0), tb = wr_table_at(&rt, i, 0);
              qa2 = ta + (tb - ta) * a / (a - c2);
            }
          }
        }
        wr_table_free(&rt);
        /* Eq 4-12..4-15 evaluated here: beta = (M g R alpha + F_PT b)/I_o,
         * p_c^2 = (k b^2 - M g R)/I_o, theta(t) = -beta/p_c^2 + (th0 + beta/p_c^2) cos(p_c t) */
        double bb = p.R * sin(p.alpha), kk = m->tdn.k[0], g = d.units.g;
        double beta = (p.mass * g * p.R * p.alpha + fpt * bb) / p.I_o;
        double pc = sqrt((kk * bb * bb - p.mass * g * p.R) / p.I_o);
        q415 = acos(beta / (beta + th0 * pc * pc)) / pc;
        dev = 0;
        for (size_t i = 0; i < s->nrows; ++i) {
          double tt = wr_table_at(s, i, 0);
          if (tt > q415) break;
          double eq = -beta / (pc * pc) + (th0 + beta / (pc * pc)) * cos(pc * tt);
          dev = fmax(dev, fabs(wr_table_at(s, i, ct) - eq) / th0);
        }
      }
      wr_result_free(&res);
      wr_model_destroy(m);
    }
    double tinf = tq[2] - (tq[1] - tq[2]) / (sqrt(10.0) - 1.0);
    printf("     0.5%% drift, short anchor: Winkler T/4 %.6f %.6f %.6f -> %.6f; SRM-CR A-2 %.6f, Eq 4-15 %.6f\n",
           tq[0], tq[1], tq[2], tinf, qa2, q415);
    /* budget: elongation geometry 1e-4, the linearised gravity of Eq 4-11 ~ alpha^2/6 of its
     * share of the restoring moment (~2e-3 here) */
    CHECK_REL(tinf, qa2, 1e-3, "rigid limit = SRM-CR (nonlinear Eq A-2) quarter period");
    CHECK_REL(tinf, q415, 3e-3, "rigid limit = SRM-CR closed form Eq 4-15");
    CHECK_NEAR(dev, 0.0, 0.02, "first quarter theta(t) of the stiffest pad vs Eq 4-12 (max / theta0)");
  }
  /* ---- bad tendon definitions ---- */
  {
    const char *cases[3][2] = {
        {"found_y: 0.5", "tendons[0]"}, /* foundation anchor above the pad: inside the base */
        {"area: -0.153", "tendons[0].area"},
        {"yield_force: 5.0", "tendons[0]"}, /* F_PT 5.5 beyond yield */
    };
    for (int k = 0; k < 3; ++k) {
      char txt[1024];
      snprintf(txt, sizeof txt,
               "units: kip-in-s\nbody:\n  column: {width: 14, height: 66, depth: 14, weight: 1.18}\n"
               "pad: {modulus: 6000, thickness: 1}\ninitial: {drift: 0.01}\ntendons:\n"
               "  - {body_y: 66, %s, %s, %s, prestress: 5.5}\n",
               k == 0 ? cases[0][0] : "found_y: -30", k == 1 ? cases[1][0] : "area: 0.153",
               k == 2 ? "modulus: 28500, yield_force: 5.0" : "modulus: 28500");
      wr_case c;
      wr_error err;
      wr_status st = wr_case_parse_string(txt, &c, &err);
      wr_model *m = NULL;
      if (st == WR_OK) st = wr_model_create(&c.model, &m, &err);
      wr_model_destroy(m);
      char what[600];
      snprintf(what, sizeof what, "bad tendon (%s) -> error naming %s: %s", cases[k][0], cases[k][1], err.message);
      CHECK_TRUE(st < 0 && !strcmp(err.field, cases[k][1]), what);
    }
  }
  CHECK_DONE();
}
