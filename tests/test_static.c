/* Static tilt on a tensionless linear Winkler bed (MODEL.md section 5).
 * Independent answer (closed form for a rigid strip of width B = 2b on a
 * bed of modulus k_w per unit length, vertical load W through the centre):
 *   full contact while theta <= theta_u = 2W/(k_w B^2), with
 *     contact length B and moment k_w theta B^3/12;
 *   after uplift the contact length is a = sqrt(2W/(k_w theta)) and the
 *     moment about the base centre is W (b - a/3).
 * (Vertical equilibrium: k_w theta a^2/2 = W; the resultant sits a/3 from
 * the corner.)  The discrete bed converges to it as N grows. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "dae.h"

static void tilt_with(wr_pad_integration integ, wr_spacing sp, int n, double theta, double *a,
                      double *mom, double *W, double *kw) {
  wr_model_def d = system1_def(0.0, n);
  d.pad.spacing = sp;
  d.pad.integration = integ;
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) abort();
  wr_static_state s;
  wr_model_static_tilt(m, theta, 0.0, &s, &err);
  *a = s.contact_length;
  *mom = fabs(s.moment);
  *W = d.body.mass * d.units.g;
  *kw = d.pad.modulus * d.pad.depth / d.pad.thickness;
  wr_model_destroy(m);
}

static void tilt(wr_spacing sp, int n, double theta, double *a, double *mom, double *W,
                 double *kw) {
  tilt_with(WR_INTEGRATION_POINT, sp, n, theta, a, mom, W, kw);
}

int main(void) {
  double a, mom, W, kw, b = 7.0, B = 14.0;
  tilt(WR_SPACING_UNIFORM, 11, 1e-3, &a, &mom, &W, &kw);
  double th_u = 2 * W / (kw * B * B);
  printf("uplift angle theta_u = 2W/(k_w B^2) = %.6g rad\n", th_u);

  /* full contact, below uplift: exact for any N whose quadrature integrates
   * linear and quadratic moments - trapezoid is exact for the force, and
   * its moment error is O(h^2); use N = 2001 uniform. */
  tilt(WR_SPACING_UNIFORM, 2001, 0.5 * th_u, &a, &mom, &W, &kw);
  CHECK_NEAR(a, B, 1e-12, "full contact below uplift: contact length = B");
  CHECK_REL(mom, kw * 0.5 * th_u * B * B * B / 12, 1e-5, "full contact moment k_w th B^3/12");
  tilt(WR_SPACING_UNIFORM, 2001, 0.999 * th_u, &a, &mom, &W, &kw);
  CHECK_NEAR(a, B, 1e-9, "still full contact at 0.999 theta_u");
  tilt(WR_SPACING_UNIFORM, 2001, 1.02 * th_u, &a, &mom, &W, &kw);
  CHECK_TRUE(a < B, "uplift has begun at 1.02 theta_u");

  /* after uplift: a and the moment, and their convergence in N */
  const double thetas[] = {4 * th_u, 100 * th_u, 1e-3, 1e-2};
  for (int k = 0; k < 4; ++k) {
    double th = thetas[k];
    double a_ex = sqrt(2 * W / (kw * th)), m_ex = W * (b - a_ex / 3);
    double errs[3];
    const int ns[3] = {64, 256, 1024};
    for (int j = 0; j < 3; ++j) {
      tilt(WR_SPACING_COSINE, ns[j], th, &a, &mom, &W, &kw);
      errs[j] = fabs(a - a_ex) / a_ex;
    }
    char what[96];
    snprintf(what, sizeof what, "theta=%.3g: contact length sqrt(2W/(k th)), N=1024", th);
    CHECK_REL(a, a_ex, 2e-3, what);
    snprintf(what, sizeof what, "theta=%.3g: moment W(b - a/3), N=1024", th);
    CHECK_REL(mom, m_ex, 1e-4, what);
    printf("     contact-length error N=64/256/1024: %.3g %.3g %.3g\n", errs[0], errs[1], errs[2]);
    snprintf(what, sizeof what, "theta=%.3g: error falls as N grows", th);
    CHECK_TRUE(errs[2] < errs[0] || errs[0] < 1e-6, what);
  }
  /* Cell integration: each spring is the exact integral of the bed over its
   * cell and the cells tile the base, so the static tilt is the continuous
   * bed's at any N (here N = 4, every spacing).  Closed form with the exact
   * kinematics of the tilted base line (the model's, at finite theta): the
   * penetration is linear in the body coordinate s with slope sin(theta),
   * and the arm of a force at s about the base centre is s cos(theta), so
   *   full contact: moment k_w sin(th) cos(th) B^3/12,
   *   after uplift: a = sqrt(2W/(k_w sin th)),  moment W cos(th) (b - a/3).
   * (To first order in theta these are the forms above.)  Where the corner
   * penetration is large (theta >= 1e-3: 3e-4 in and more) the check is to
   * 1e-10; below, the penetration d = -(yg + ry) of a few d_st = 3e-6 in
   * is a difference of O(40 in) numbers, so the round-off floor is
   * ulp(40)/d_st ~ 2e-9, and the check there is to 1e-8. */
  {
    const double th_c[] = {0.5 * th_u, 0.999 * th_u, 4 * th_u, 100 * th_u, 1e-3, 1e-2};
    const char *spn[] = {"uniform", "cosine", "power"};
    for (int sp = 0; sp < 3; ++sp)
      for (int k = 0; k < 6; ++k) {
        double th = th_c[k], sn = sin(th), cs = cos(th), a_ex, m_ex;
        if (th <= th_u) {
          a_ex = B;
          m_ex = kw * sn * cs * B * B * B / 12;
        } else {
          a_ex = sqrt(2 * W / (kw * sn));
          m_ex = W * cs * (b - a_ex / 3);
        }
        double tol = th >= 1e-3 ? 1e-10 : 1e-8, ap, mp;
        tilt_with(WR_INTEGRATION_CELL, (wr_spacing)sp, 4, th, &a, &mom, &W, &kw);
        tilt_with(WR_INTEGRATION_POINT, (wr_spacing)sp, 4, th, &ap, &mp, &W, &kw);
        char what[120];
        snprintf(what, sizeof what, "cells, N=4 %s, theta=%.3g: contact length", spn[sp], th);
        CHECK_REL(a, a_ex, tol, what);
        snprintf(what, sizeof what, "cells, N=4 %s, theta=%.3g: moment", spn[sp], th);
        CHECK_REL(mom, m_ex, tol, what);
        printf("     (point springs at N=4: moment error %.2g)\n", fabs(mp - m_ex) / m_ex);
      }
  }
  /* off-centre CG: at rest the centre of pressure must sit under the CG
   * (moment balance), so the bed tilts until the linear pressure's centroid
   * has moved by x_cg: theta_rest = 12 W x_cg / (k_w B^3) (closed form, full
   * contact).  The tilt is found here by bisection on the centre of pressure. */
  {
    wr_model_def d = system1_def(0.0, 2001);
    d.pad.spacing = WR_SPACING_UNIFORM;
    d.body.cg_x = 1.0;
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) abort();
    double lo = -1e-5, hi = 1e-5, W2 = d.body.mass * d.units.g;
    wr_static_state s;
    for (int it = 0; it < 100; ++it) {
      double mid = 0.5 * (lo + hi);
      wr_model_static_tilt(m, mid, 0.0, &s, &err);
      /* moment of the pad about the CG must vanish: cop (body s) = x_cg */
      if (s.cop > d.body.cg_x) lo = mid; else hi = mid;
    }
    double kw2 = d.pad.modulus * d.pad.depth / d.pad.thickness;
    CHECK_REL(fabs(0.5 * (lo + hi)), 12 * W2 * 1.0 / (kw2 * B * B * B), 1e-4,
              "off-centre CG: rest tilt 12 W x_cg/(k_w B^3)");
    wr_model_destroy(m);
  }
  CHECK_DONE();
}
