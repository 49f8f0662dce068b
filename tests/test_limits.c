/* Two limits of the Winkler model with known answers (MODEL.md section 5).
 *
 * 1. Full contact, small oscillation: a rigid strip on a linear bed, held
 *    horizontally at its base centre, rocks about the base centre with
 *      omega^2 = (k_w B^3/12 - W h_cg) / I_centre,
 *    I_centre = I_cg + M (h_cg^2 + x_cg^2)   (closed form: rotational spring
 *    k_w B^3/12 minus the P-delta term W h_cg).  Run below the uplift angle.
 *
 * 2. Rigid limit: as the pad stiffness grows the first quarter period (from
 *    release at theta0 to the first zero crossing) converges to the
 *    nonlinear SRM value, computed here by quadrature of Housner's energy
 *    integral of Eq 2-6:
 *      T/4 = int_0^theta0 dtheta / sqrt(2 p^2 (cos(alpha-theta0) - cos(alpha-theta))),
 *    p^2 = M g R / I_o.  The observed order of convergence is printed and
 *    checked. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"

/* Housner's nonlinear quarter period by Gauss-Legendre after theta = theta0 - u^2 */
static double srm_quarter_nonlinear(double p, double alpha, double theta0) {
  const int n = 4000;
  double U = sqrt(theta0), sum = 0;
  for (int i = 0; i < n; ++i) { /* midpoint rule on a smooth integrand */
    double u = (i + 0.5) * U / n, th = theta0 - u * u;
    double den = 2 * p * p * (cos(alpha - theta0) - cos(alpha - th));
    sum += 2 * u / sqrt(den);
  }
  return sum * U / n;
}

/* time of the first sign change of theta (linear interpolation) and the
 * mean period of the first k full cycles */
static void crossings(const wr_table *t, double *first, double *period, int cycles) {
  int ct = wr_table_col(t, "theta");
  double tz[64];
  int nz = 0;
  for (size_t i = 1; i < t->nrows && nz < 64; ++i) {
    double a = wr_table_at(t, i - 1, ct), b = wr_table_at(t, i, ct);
    if (a * b < 0 || (b == 0 && a != 0)) {
      double ta = wr_table_at(t, i - 1, 0), tb = wr_table_at(t, i, 0);
      tz[nz++] = ta + (tb - ta) * a / (a - b);
    }
  }
  *first = nz > 0 ? tz[0] : NAN;
  *period = nz > 2 * cycles ? (tz[2 * cycles] - tz[0]) / cycles : NAN;
}

static wr_table run(wr_model_def d) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_result r;
  if (wr_model_run(m, &r, &err) != WR_OK) { printf("run: %s\n", err.message); exit(1); }
  wr_model_destroy(m);
  wr_table_free(&r.solver_log);
  return r.series;
}

int main(void) {
  /* ---- 1. full-contact rocking frequency ---- */
  {
    wr_model_def d = system1_def(0.0, 101);
    double kw = 36.0; /* soft bed so that uplift needs ~1e-3 rad */
    d.pad.modulus = kw * d.pad.thickness / d.pad.depth;
    d.pad.spacing = WR_SPACING_UNIFORM;
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.tangential_ratio = 1e4; /* base centre held horizontally */
    d.pad.friction = 100;
    /* damp the (stiff, separate) sway mode that the release excites, so it
     * does not ring for the whole run; it does not couple at this order */
    d.pad.tangential_damping_ratio = 0.5;
    double M = d.body.mass, W = M * d.units.g, B = 2 * d.body.half_width, h = d.body.cg_y;
    double th_u = 2 * W / (kw * B * B);
    d.initial.drift = 0.4 * th_u;
    d.solver.rtol = 1e-9;
    d.solver.atol_angle = 1e-13;
    d.solver.duration = 1.5;
    d.solver.output_rate = 5000;
    double Ic = d.body.inertia_cg + M * (h * h + d.body.cg_x * d.body.cg_x);
    double omega = sqrt((kw * B * B * B / 12 - W * h) / Ic);
    wr_table s = run(d);
    double first, T;
    crossings(&s, &first, &T, 4);
    printf("     theta_u = %.4g rad, theta0 = %.4g rad, omega closed form %.6g rad/s\n", th_u,
           d.initial.drift, omega);
    /* trapezoid quadrature of the bed: B^3/12 has O(h^2) error ~ 1e-4 at N = 101 */
    CHECK_REL(2 * M_PI / T, omega, 5e-4, "full-contact omega = sqrt((k B^3/12 - W h)/I_c)");
    wr_table_free(&s);
  }
  /* ---- 2. rigid limit of the first quarter period ---- */
  {
    const double E[4] = {60, 600, 6000, 60000};
    double err[4];
    wr_model_def d0 = system1_def(0.03, 128);
    wr_rigid_props rp = wr_body_rigid_props(&d0.body, d0.units.g);
    double q_srm = srm_quarter_nonlinear(rp.p, rp.alpha, 0.03);
    printf("     SRM nonlinear T/4 = %.6f s (p = %.5f 1/s, alpha = %.5f rad)\n", q_srm, rp.p, rp.alpha);
    for (int k = 0; k < 4; ++k) {
      wr_model_def d = d0;
      d.pad.modulus = E[k];
      d.pad.law = WR_DASHPOT_NONE;
      d.solver.rtol = 1e-8;
      d.solver.atol_angle = 1e-12;
      d.solver.duration = 0.23;
      d.solver.output_rate = 50000;
      wr_table s = run(d);
      double first, T;
      crossings(&s, &first, &T, 0);
      err[k] = fabs(first - q_srm) / q_srm;
      printf("     E_pad = %6g: T/4 = %.6f s, relative error %.3e%s\n", E[k], first, err[k],
             k ? "" : "");
      if (k) printf("       observed order (per decade of stiffness) %.3f\n", log10(err[k - 1] / err[k]));
      wr_table_free(&s);
    }
    double order = log10(err[2] / err[3]);
    CHECK_TRUE(err[0] > err[1] && err[1] > err[2] && err[2] > err[3],
               "T/4 error falls monotonically as the pad stiffens");
    /* the contact length scales as k^-1/2, the pad compression as k^-1:
     * the quarter-period error is expected to fall at order 1/2 to 1 */
    CHECK_TRUE(order > 0.4 && order < 1.2, "observed convergence order in [0.4, 1.2]");
    CHECK_NEAR(err[3], 0.0, 1e-3, "E = 60000 ksi: T/4 within 0.1% of nonlinear SRM");
  }
  CHECK_DONE();
}
