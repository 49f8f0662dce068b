/* Attached mass on a flexible connection (src/attached.c).  Independent
 * answers:
 *  (a) the analytic Jacobian against central difference quotients of the
 *      residual (body lifted, in contact, with a strand);
 *  (b) conservation of energy with every damping off; the balance closes
 *      with damping on, and with Rayleigh's alone (its terms on the mass's
 *      motion checked in the Jacobian at their own scale too);
 *  (c) the stiff limit f_a -> 1e4 f_a reproduces the rigid body's theta(t)
 *      (the same case without `attached`);
 *  (d) small oscillations in full contact on a linear Winkler bed: the two
 *      frequencies of the coupled system against the eigenvalues of the 2x2
 *      linearised M, K that this test derives by hand (below);
 *  (e) the carrier's properties add back to the case's exactly, the release
 *      state is static (residual at roundoff) with the mass at its static
 *      offset k_a u0 = m_a (g . e), and bad inputs name their field. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"
#include "winkrock/case.h"

/* System 1 with block 1 on a connection of f_a, zeta_a */
static wr_model_def with_block(double drift, int n, double fa, double zeta) {
  wr_model_def d = system1_def(drift, n);
  d.has_geometry = 1;
  double g = d.units.g;
  memset(&d.geometry, 0, sizeof d.geometry);
  d.geometry.width = 14; d.geometry.height = 66; d.geometry.depth = 14; d.geometry.mass = 1.18 / g;
  d.geometry.n_blocks = 1;
  d.geometry.blocks[0] = (wr_block_def){50, 12, 50, 2.38 / g, 0.0, 36.5};
  d.attached.enabled = 1;
  d.attached.block = 1;
  d.attached.frequency = fa;
  d.attached.damping = zeta;
  return d;
}

static wr_model *create(const wr_model_def *d) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(d, &m, &err) != WR_OK) { printf("create: %s\n", err.message); exit(1); }
  return m;
}

static wr_result run(const wr_model_def *d) {
  wr_model *m = create(d);
  wr_result r;
  wr_error err;
  if (wr_model_run(m, &r, &err) != WR_OK) { printf("run: %s\n", err.message); exit(1); }
  printf("     run: %ld steps, %.2f s, max balance %.3g\n", r.stats.steps, r.stats.wall_seconds,
         r.stats.max_balance_error);
  wr_model_destroy(m);
  return r;
}

/* (a) Jacobian at a state: lifted = all springs off the pad */
static double jac_at(wr_model_def d, int lifted, const char *label) {
  wr_model *m = create(&d);
  double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
  wr_static_solution sol;
  wr_error err;
  wr_static_initial(m, d.initial.drift, y, yp, &sol, &err);
  if (lifted) {
    y[Y_YG] += 0.5;
    for (int i = 0; i < m->fnd.n; ++i) y[m->fnd.off + (long)m->fnd.per * i] = 0.0;
  }
  perturb_state(m, y, yp);
  y[m->att.off] = 2e-3;
  y[m->att.off + 1] = 0.05;
  yp[m->att.off] = 0.04;
  yp[m->att.off + 1] = 3.0;
  yp[Y_VX] = 2.0; yp[Y_VY] = -1.0; yp[Y_OM] = 0.5;
  double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
  CHECK_NEAR(e, 0.0, 1e-5, label);
  free(y); free(yp);
  wr_model_destroy(m);
  return e;
}

/* the state of the Rayleigh check: jac_at's, in contact, but faster and
 * further out on the connection so that every Rayleigh term is of its own
 * size (the pad's terms cancel exactly in R(alpha) - R(0)) */
static int att_state(wr_model *m, double **y_out, double **yp_out) {
  double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
  wr_static_solution sol;
  wr_error err;
  if (!y || !yp || wr_static_initial(m, m->def.initial.drift, y, yp, &sol, &err) != WR_OK) {
    free(y), free(yp);
    return -1;
  }
  perturb_state(m, y, yp);
  y[m->att.off] = 0.05;
  y[m->att.off + 1] = 0.3;
  y[Y_VX] = 0.5; y[Y_VY] = -0.2; y[Y_OM] = 0.4;
  yp[m->att.off] = 0.04;
  yp[m->att.off + 1] = 3.0;
  yp[Y_VX] = 2.0; yp[Y_VY] = -1.0; yp[Y_OM] = 0.5;
  *y_out = y;
  *yp_out = yp;
  return 0;
}

/* Prony: theta(t) = sum of two undamped sinusoids obeys, at any lag h,
 *   x(t) + x(t-4h) - c1 (x(t-h) + x(t-3h)) + c2 x(t-2h) = 0,
 * c1 = 2 (C1 + C2), c2 = 2 + 4 C1 C2, Ck = cos(omega_k h); least squares for
 * (c1, c2) over every t, then C1, C2 as the roots of z^2 - (c1/2) z + (c2 - 2)/4.
 * The lag is `stride` samples: with omega h ~ 0.5 rad the normal equations
 * are well conditioned (at h = dt they lose ~1/(omega dt)^8 to roundoff: 6e-5
 * relative on exact sinusoids sampled at 2 kHz). */
static void prony2(const double *x, size_t n, double dt, size_t stride, double *f1, double *f2) {
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0, h = stride * dt;
  for (size_t i = 4 * stride; i < n; ++i) {
    double p = x[i - stride] + x[i - 3 * stride], q = -x[i - 2 * stride], r = x[i] + x[i - 4 * stride];
    a11 += p * p; a12 += p * q; a22 += q * q; b1 += p * r; b2 += q * r;
  }
  double det = a11 * a22 - a12 * a12;
  double c1 = (b1 * a22 - b2 * a12) / det, c2 = (a11 * b2 - a12 * b1) / det;
  double s = c1 / 2, pr = (c2 - 2) / 4, disc = sqrt(s * s - 4 * pr);
  double C1 = (s + disc) / 2, C2 = (s - disc) / 2; /* C1 > C2: f1 < f2 */
  *f1 = acos(C1) / h / (2 * M_PI);
  *f2 = acos(C2) / h / (2 * M_PI);
}

static void expect_error(const char *attached_yaml, int rigid_body, int modes, const char *field,
                         const char *label) {
  char text[2048];
  snprintf(text, sizeof text,
           "units: kip-in-s\nname: t\nbody:\n%s"
           "pad: {modulus: 6000, thickness: 1, depth: 14, springs: 8}\n"
           "initial: {drift: 0.01}\n%s%s",
           rigid_body ? "  rigid: {weight: 3.56, inertia_cg: 2.7, cg_y: 39.35, width: 14, height: 66, depth: 14}\n"
                      : "  column: {width: 14, height: 66, depth: 14, weight: 1.18}\n"
                        "  blocks: [{width: 50, height: 12, depth: 50, weight: 2.38, bottom: 36.5}]\n",
           modes ? "flexible: {modulus: 3825, modes: 1}\n" : "", attached_yaml);
  wr_case c;
  wr_error err;
  wr_status st = wr_case_parse_string(text, &c, &err);
  if (st == WR_OK) {
    wr_model *m = NULL;
    c.model.has_geometry = c.has_geometry;
    c.model.geometry = c.geometry;
    st = wr_model_create(&c.model, &m, &err);
    wr_model_destroy(m);
  }
  char what[1024];
  snprintf(what, sizeof what, "%s -> '%s' (%s)", label, field, st < 0 ? err.message : "accepted");
  CHECK_TRUE(st < 0 && strcmp(err.field, field) == 0, what);
}

int main(void) {
  /* ---- (e) the carrier and the release state ---- */
  {
    wr_model_def d = with_block(0.03, 16, 12, 0.03);
    wr_model *m = create(&d);
    const wr_attached *a = &m->att;
    const wr_body_def *b = &d.body;
    double mc = a->carrier_mass, ma = a->m;
    double ccx = a->carrier_cg_x - b->cg_x, ccy = a->carrier_cg_y - b->cg_y;
    /* totals at u = 0: mass, first moment about G0, inertia about G0 (parallel axes) */
    CHECK_REL(mc + ma, b->mass, 1e-14, "carrier + mass = the case's mass");
    CHECK_NEAR(mc * ccx + ma * a->px, 0.0, 1e-14, "the total CG at u = 0 is the case's (x)");
    CHECK_NEAR((mc * ccy + ma * a->py) / (b->mass * b->cg_y), 0.0, 1e-14,
               "the total CG at u = 0 is the case's (y)");
    double Itot = a->carrier_inertia + mc * (ccx * ccx + ccy * ccy) + ma * (a->px * a->px + a->py * a->py);
    CHECK_REL(Itot, b->inertia_cg, 1e-14, "carrier inertia + parallel axes = the case's I_cg");
    CHECK_REL(ma, 2.38 / d.units.g, 1e-15, "block 1's mass taken as the point mass");
    CHECK_NEAR(a->py, 42.5 - b->cg_y, 1e-12, "block 1's centre (y = 36.5 + 12/2) taken as its position");
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
    double *res = calloc((size_t)m->neq, sizeof *res);
    wr_static_solution sol;
    wr_error err;
    wr_static_initial(m, 0.03, y, yp, &sol, &err);
    double ge = -d.units.g * sin(0.03); /* g . e on a level pad */
    CHECK_REL(y[a->off], ma * ge / a->k, 1e-12, "static offset u0 = m_a (g . e) / k_a at release");
    wr_dae_residual(m, y, yp, res);
    double worst = 0;
    for (long i = 0; i < m->neq; ++i) worst = fmax(worst, fabs(res[i]));
    /* forces of order W = 3.56 kip, springs at 84000 kip/in: roundoff ~1e-9 */
    CHECK_NEAR(worst / (b->mass * d.units.g), 0.0, 1e-9, "release state consistent: max |R| / W");
    CHECK_TRUE(yp[Y_OM] < 0 && yp[a->off + 1] != 0.0,
               "released: the body falls back (om' < 0) and the mass is accelerated");
    free(y); free(yp); free(res);
    wr_model_destroy(m);
  }

  /* ---- (a) Jacobian ---- */
  {
    wr_model_def d = with_block(0.01, 12, 12, 0.05);
    d.pad.damping_ratio = 0.1;
    jac_at(d, 0, "Jacobian, in contact (sticking and slipping springs)");
    jac_at(d, 1, "Jacobian, body lifted off the pad");
    d.attached.block = 0; /* an off-axis mass given by mass, x, y: px != 0 */
    d.attached.mass = 1.0 / d.units.g;
    d.attached.x = 5.0;
    d.attached.y = 50.0;
    jac_at(d, 0, "Jacobian, off-axis mass (px, py != 0), in contact");
    CHECK_NEAR(rayleigh_jac_error(d, 2.0, att_state), 0.0, 1e-6,
               "Rayleigh's terms of the Jacobian (off-axis mass) vs difference quotients");
    d.n_tendons = 1;
    d.tendons[0] = (wr_tendon_def){0, 66, 0, -114, 0.217 * 29000, 180, 5.5, 8.0, 0};
    jac_at(d, 0, "Jacobian, with a yielding strand");
  }

  /* ---- (b) energy ---- */
  {
    wr_model_def d = with_block(0.03, 32, 12, 0.0);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 1.0;
    wr_result r = run(&d);
    int cu = wr_table_col(&r.series, "att_u"), cd = wr_table_col(&r.series, "D_attached");
    double umax = 0;
    for (size_t i = 0; i < r.series.nrows; ++i) umax = fmax(umax, fabs(wr_table_at(&r.series, i, cu)));
    printf("     max |u| %.3g in\n", umax);
    /* test_energy's level for the conservative model (1e-4 over 5 s at rtol 1e-10) */
    CHECK_NEAR(r.stats.max_balance_error, 0.0, 1e-4, "energy conserved, undamped (1 s, rtol 1e-10)");
    CHECK_NEAR(wr_table_at(&r.series, r.series.nrows - 1, cd), 0.0, 1e-15,
               "nothing dissipated by the undamped connection");
    CHECK_TRUE(umax > 1e-3, "the mass moved on its connection (|u| > 1e-3 in)");
    wr_result_free(&r);

    /* Rayleigh's the only loss: alpha times the whole mass matrix, the
     * mass's share of it counted in D_body (src/attached.c) */
    d.body.rayleigh_alpha = 3.0;
    r = run(&d);
    CHECK_NEAR(r.stats.max_balance_error, 0.0, 1e-4, "balance closes with Rayleigh damping on the mass too (1 s, rtol 1e-10)");
    wr_result_free(&r);
    d.body.rayleigh_alpha = 0.0;

    /* with an elastic strand (controlled rocking), still undamped */
    d.n_tendons = 1;
    d.tendons[0] = (wr_tendon_def){0, 66, 0, -114, 0.217 * 29000, 180, 5.5, 0, 0};
    d.solver.duration = 0.5;
    r = run(&d);
    CHECK_NEAR(r.stats.max_balance_error, 0.0, 1e-4, "energy conserved with a strand (0.5 s, rtol 1e-10)");
    wr_result_free(&r);

    d = with_block(0.03, 32, 12, 0.05);
    d.pad.damping_ratio = 0.2;
    d.solver.rtol = 1e-8;
    d.solver.atol_angle = 1e-11;
    d.solver.duration = 1.0;
    r = run(&d);
    cd = wr_table_col(&r.series, "D_attached");
    double Da = wr_table_at(&r.series, r.series.nrows - 1, cd);
    printf("     D_attached %.4g of E_ref %.4g kip*in\n", Da, r.stats.energy_ref);
    CHECK_NEAR(r.stats.max_balance_error, 0.0, 1e-4, "balance closes with pad, friction and connection damping");
    CHECK_TRUE(Da > 1e-3 * r.stats.energy_ref, "the connection dissipated (> 1e-3 E_ref)");
    wr_result_free(&r);
  }

  /* ---- (c) stiff limit: f_a x 1e4 = the rigid body ---- */
  {
    /* The mass follows the body to (omega_rock/omega_a)^2 ~ 1e-10 (the
     * 0.1 ms impact pulse is 12x the 8 us period of a 120 kHz connection:
     * quasi-static), so what is left is the two runs' integration error.
     * The tolerance is the sum of the two runs' own errors, each measured
     * as how far its theta(t) moves between rtol 1e-8 and 1e-9 (the
     * difference of two approximations is bounded by the sum of their
     * errors; the rigid run's alone, the earlier tolerance, depended on
     * where its steps fell: 1.2e-5 rad, or 3e-7 with the same run
     * condensed, while the stiff run's own is the larger).  (At
     * 1e3 x, 12 kHz, the pulse excites the connection and the difference is
     * 3.7e-5 rad: real dynamics, not a limit.) */
    wr_model_def rigid = system1_def(0.03, 16);
    rigid.solver.duration = 1.0;
    rigid.solver.rtol = 1e-8;
    rigid.solver.atol_angle = 1e-11;
    wr_model_def rigid9 = rigid;
    rigid9.solver.rtol = 1e-9;
    rigid9.solver.atol_angle = 1e-12;
    wr_model_def stiff = with_block(0.03, 16, 12e4, 0.03);
    stiff.solver = rigid.solver;
    wr_model_def stiff9 = stiff;
    stiff9.solver = rigid9.solver;
    wr_result a = run(&rigid), a9 = run(&rigid9), b = run(&stiff), b9 = run(&stiff9);
    int ca = wr_table_col(&a.series, "theta"), cb = wr_table_col(&b.series, "theta");
    double worst = 0, own_a = 0, own_b = 0;
    size_t n = a.series.nrows < b.series.nrows ? a.series.nrows : b.series.nrows;
    for (size_t i = 0; i < n && i < a9.series.nrows && i < b9.series.nrows; ++i) {
      worst = fmax(worst, fabs(wr_table_at(&a.series, i, ca) - wr_table_at(&b.series, i, cb)));
      own_a = fmax(own_a, fabs(wr_table_at(&a.series, i, ca) - wr_table_at(&a9.series, i, ca)));
      own_b = fmax(own_b, fabs(wr_table_at(&b.series, i, cb) - wr_table_at(&b9.series, i, cb)));
    }
    printf("     max |theta_stiff - theta_rigid| = %.3g rad over 1 s (%zu rows); the runs' own "
           "rtol 1e-8 -> 1e-9 changes %.3g (rigid), %.3g rad (stiff)\n", worst, n, own_a, own_b);
    CHECK_TRUE(n == 1001 && a9.series.nrows == 1001 && b9.series.nrows == 1001,
               "the four runs reached 1 s");
    CHECK_NEAR(worst, 0.0, own_a + own_b,
               "f_a x 1e4: theta(t) = the rigid body's, to the two runs' own errors");
    wr_result_free(&a);
    wr_result_free(&a9);
    wr_result_free(&b9);
    wr_result_free(&b);
  }

  /* ---- (d) full contact: coupled small-oscillation frequencies ---- */
  {
    /* Linearised about the upright rest, frictionless (x free), centred CG
     * (x_cg = 0, so y decouples), in (x, th, u):
     *   T = M x'^2/2 + I th'^2/2 + m_a (u' x' - py u' th' + u'^2/2)
     *   V = K_th th^2/2 + m_a g u th + k_a u^2/2,   K_th = k_w B^3/12 - W y_cg
     * (K_th: the bed's rotational stiffness about the CG minus P-delta, as
     * test_limits; m_a g u th: the offset mass's weight, -m_a u (g . e)).
     * x has no stiffness: M x'' = -m_a u'' eliminates it, leaving
     *   M2 = [[I, -m_a py], [-m_a py, m_a (1 - m_a/M)]],  K2 = [[K_th, m_a g], [m_a g, k_a]]
     * and det(K2 - w^2 M2) = 0, a quadratic in w^2. */
    double E = 8.0, fa = 12.0, theta0 = 5e-5;
    wr_model_def d = with_block(theta0, 16, fa, 0.0);
    d.pad.modulus = E;
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-14;
    d.solver.duration = 1.0;
    d.solver.output_rate = 2000;
    wr_model *m = create(&d);
    double M = d.body.mass, I = d.body.inertia_cg, g = d.units.g, B = 14.0, kw = E * 14.0;
    double ma = m->att.m, py = m->att.py, ka = m->att.k;
    double theta_u = 2 * M * g / (kw * B * B);
    wr_model_destroy(m);
    double Kth = kw * B * B * B / 12 - M * g * d.body.cg_y;
    double M11 = I, M12 = -ma * py, M22 = ma * (1 - ma / M), K11 = Kth, K12 = ma * g, K22 = ka;
    double qa = M11 * M22 - M12 * M12, qb = -(K11 * M22 + K22 * M11 - 2 * K12 * M12),
           qc = K11 * K22 - K12 * K12;
    double disc = sqrt(qb * qb - 4 * qa * qc);
    double f1 = sqrt((-qb - disc) / (2 * qa)) / (2 * M_PI), f2 = sqrt((-qb + disc) / (2 * qa)) / (2 * M_PI);
    double f_rock = sqrt(Kth / I) / (2 * M_PI);
    printf("     uncoupled: rocking %.4f Hz, mass %.4f Hz; coupled (closed form): %.5f, %.5f Hz; "
           "theta0 %.1e < theta_u %.2e\n", f_rock, fa, f1, f2, theta0, theta_u);
    wr_result r = run(&d);
    int ct = wr_table_col(&r.series, "theta"), cl = wr_table_col(&r.series, "contact_length");
    double *th = malloc(r.series.nrows * sizeof *th), clmin = 1e300;
    for (size_t i = 0; i < r.series.nrows; ++i) {
      th[i] = wr_table_at(&r.series, i, ct);
      clmin = fmin(clmin, wr_table_at(&r.series, i, cl));
    }
    double p1, p2;
    /* a synthetic pair at the closed-form frequencies first: the estimator's own error */
    {
      size_t n = r.series.nrows;
      double *x = malloc(n * sizeof *x), s1, s2;
      for (size_t i = 0; i < n; ++i) {
        double t = i / d.solver.output_rate;
        x[i] = 0.7 * cos(2 * M_PI * f1 * t) + 0.3 * cos(2 * M_PI * f2 * t + 0.4);
      }
      prony2(x, n, 1.0 / d.solver.output_rate, 10, &s1, &s2);
      CHECK_REL(s1, f1, 1e-9, "Prony estimator on exact sinusoids (lower)");
      CHECK_REL(s2, f2, 1e-9, "Prony estimator on exact sinusoids (upper)");
      free(x);
    }
    prony2(th, r.series.nrows, 1.0 / d.solver.output_rate, 10, &p1, &p2);
    printf("     simulated (Prony on theta): %.5f, %.5f Hz\n", p1, p2);
    CHECK_NEAR(clmin, 14.0, 1e-9, "full contact throughout (contact length = B)");
    printf("     relative errors %.2e, %.2e\n", p1 / f1 - 1, p2 / f2 - 1);
    /* the neglected terms are quadratic in the amplitude (theta0 = 5e-5 rad,
     * |u| ~ 1e-5 in): a frequency shift ~1e-9; IDA's phase error at rtol
     * 1e-10 over 1 s ~1e-8 (measured: 1e-7 both); 1e-5 */
    CHECK_REL(p1, f1, 1e-5, "lower coupled frequency = 2x2 eigenvalue");
    CHECK_REL(p2, f2, 1e-5, "upper coupled frequency = 2x2 eigenvalue");
    CHECK_TRUE(fabs(f1 - f_rock) > 0.02 * f_rock && fabs(f2 - fa) > 0.02 * fa,
               "the coupling matters (both frequencies > 2% off the uncoupled ones)");
    free(th);
    wr_result_free(&r);
  }

  /* ---- (e) bad inputs name their field ---- */
  expect_error("attached: {block: 1, frequency: 0}\n", 0, 0, "attached.frequency", "frequency 0");
  expect_error("attached: {block: 1, frequency: -3}\n", 0, 0, "attached.frequency", "negative frequency");
  expect_error("attached: {block: 1}\n", 0, 0, "attached.frequency", "frequency missing");
  expect_error("attached: {block: 2, frequency: 12}\n", 0, 0, "attached.block", "unknown block 2");
  expect_error("attached: {block: 0.5, frequency: 12}\n", 0, 0, "attached.block", "block not a whole number");
  expect_error("attached: {block: 1, frequency: 12, damping: -0.1}\n", 0, 0, "attached.damping",
               "negative damping");
  expect_error("attached: {weight: 3.56, x: 0, y: 42.5, frequency: 12}\n", 0, 0, "attached.mass",
               "mass = the body's");
  expect_error("attached: {mass: 0, x: 0, y: 42.5, frequency: 12}\n", 0, 0, "attached.mass", "mass 0");
  expect_error("attached: {mass: -0.001, x: 0, y: 42.5, frequency: 12}\n", 0, 0, "attached.mass",
               "negative mass");
  expect_error("attached: {block: 1, frequency: 12}\n", 1, 0, "attached.block",
               "block with a rigid body");
  expect_error("attached: {weight: 1, y: 42.5, frequency: 12}\n", 1, 0, "attached.x",
               "rigid body, x missing");
  expect_error("attached: {frequency: 12}\n", 1, 0, "attached.mass", "rigid body, no mass");
  expect_error("attached: {block: 1, weight: 1, frequency: 12}\n", 0, 0, "attached.block",
               "block and mass both");
  expect_error("attached: {block: 1, frequency: 12, zeta: 0.1}\n", 0, 0, "attached.zeta", "unknown key");
  expect_error("attached: {weight: 1, x: 0, y: 500, frequency: 12}\n", 1, 0, "attached.mass",
               "more inertia than the body");
  expect_error("attached: {block: 1, frequency: 12}\n", 0, 1, "attached", "with flexible modes");
  CHECK_DONE();
}
