/* Fixed-base bending modes of the column (issue 4).  Independent answers:
 *  - a uniform Euler-Bernoulli cantilever: omega_k = beta_k^2 sqrt(EI/(m L^4))
 *    with beta = 1.875104, 4.694091, 7.854757 (roots of 1 + cos b cosh b = 0);
 *  - a cantilever with a tip mass M_t and tip rotary inertia J_t: the roots of
 *    the frequency equation from W = A(cosh - cos) + B(sinh - sin) (clamped
 *    base) and the tip conditions EI W'' = J_t omega^2 W', EI W''' =
 *    -M_t omega^2 W, written as a 2x2 determinant in beta and solved here by
 *    bisection (mu = M_t/(m L), j = J_t/(m L^3)):
 *      | ch+c - j b^3 (sh+s)    sh+s - j b^3 (ch-c) |
 *      | sh-s + mu b (ch-c)     ch+c + mu b (sh-s)  | = 0. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "winkrock/modes.h"

static double freq_det(double b, double mu, double j) {
  double ch = cosh(b), sh = sinh(b), c = cos(b), s = sin(b);
  double a11 = ch + c - j * b * b * b * (sh + s), a12 = sh + s - j * b * b * b * (ch - c);
  double a21 = sh - s + mu * b * (ch - c), a22 = ch + c + mu * b * (sh - s);
  return (a11 * a22 - a12 * a21) / (ch * ch); /* scaled: the cosh^2 growth divided out */
}

static int roots(double mu, double j, double *out, int nmax) {
  int n = 0;
  double h = 1e-3, prev = freq_det(h, mu, j);
  for (double b = 2 * h; b < 14 && n < nmax; b += h) {
    double cur = freq_det(b, mu, j);
    if (prev * cur < 0) {
      double lo = b - h, hi = b;
      for (int it = 0; it < 100; ++it) {
        double mid = 0.5 * (lo + hi);
        if (freq_det(lo, mu, j) * freq_det(mid, mu, j) <= 0) hi = mid; else lo = mid;
      }
      out[n++] = 0.5 * (lo + hi);
    }
    prev = cur;
  }
  return n;
}

int main(void) {
  const double g = 386.0886, E = 3825.0, H = 66.0;
  wr_geometry_def col;
  memset(&col, 0, sizeof col);
  col.width = 14;
  col.height = H;
  col.depth = 14;
  col.mass = 1.18 / g;
  wr_flex_def f = wr_default_flex_def();
  f.modulus = E;
  double EI = E * 14 * pow(14, 3) / 12, mu_l = col.mass / H;
  wr_modes m;
  wr_error err;
  /* ---- uniform cantilever ---- */
  const double beta[3] = {1.8751040687, 4.6940911330, 7.8547574382};
  double e10 = 0, e40 = 0;
  for (int pass = 0; pass < 2; ++pass) {
    f.elements = pass ? 40 : 10;
    if (wr_column_modes(&col, &f, 3, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    for (int k = 0; k < 3; ++k) {
      double ex = beta[k] * beta[k] * sqrt(EI / (mu_l * pow(H, 4)));
      double e = fabs(m.omega[k] - ex) / ex;
      if (pass) {
        char what[96];
        snprintf(what, sizeof what, "uniform cantilever mode %d (beta %.4f)", k + 1, beta[k]);
        /* cubic Hermite elements converge as h^4: mode 3 (beta h = 0.2) is ~1e-6 off */
        CHECK_REL(m.omega[k], ex, 1e-5, what);
        e40 = fmax(e40, e);
      } else {
        e10 = fmax(e10, e);
      }
    }
    wr_modes_free(&m);
  }
  printf("     max error 10 elements %.2e, 40 elements %.2e\n", e10, e40);
  CHECK_TRUE(e40 < e10 / 50, "FE error falls with the element count (O(h^4): 256x for 4x)");
  /* ---- tip mass with rotary inertia (a 50x12 in block centred at the top) ---- */
  {
    wr_geometry_def gt = col;
    gt.n_blocks = 1;
    double mb = 2.38 / g;
    gt.blocks[0] = (wr_block_def){50, 12, 50, mb, 0, H - 6};
    double J = mb * (50 * 50 + 12 * 12) / 12;
    double r[3];
    int nr = roots(mb / (mu_l * H), J / (mu_l * H * H * H), r, 3);
    f.elements = 40;
    CHECK_TRUE(nr == 3 && wr_column_modes(&gt, &f, 3, &m, &err) == WR_OK, "tip-mass case solved");
    for (int k = 0; k < 3; ++k) {
      double ex = r[k] * r[k] * sqrt(EI / (mu_l * pow(H, 4)));
      char what[120];
      snprintf(what, sizeof what, "tip mass + rotary inertia, mode %d (beta %.5f)", k + 1, r[k]);
      CHECK_REL(m.omega[k], ex, 1e-5, what);
    }
    printf("     tip-mass frequencies: %.3f %.3f %.3f Hz\n", m.omega[0] / (2 * M_PI),
           m.omega[1] / (2 * M_PI), m.omega[2] / (2 * M_PI));
    CHECK_NEAR(m.shape[m.n_nodes - 1], 1.0, 1e-12, "mode shapes normalised to a unit top deflection");
    CHECK_NEAR(m.shape[0], 0.0, 0.0, "fixed base: no deflection at the base");
    wr_modes_free(&m);
  }
  /* ---- errors ---- */
  f.modulus = -1;
  CHECK_TRUE(wr_column_modes(&col, &f, 3, &m, &err) == WR_ERR_INPUT &&
                 !strcmp(err.field, "flexible.modulus"),
             "negative modulus -> WR_ERR_INPUT naming flexible.modulus");
  CHECK_DONE();
}
