/* winkrock: rigid rocking models (SRM, linearised SRM, MFRM, SRM-CR and its
 * linearisation) on CVODE.
 * Models and conventions: include/winkrock/rigid.h, docs/rigid-models.md. */
#include "winkrock/rigid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#define WR_PI 3.14159265358979323846

/* State vector: y = (theta, theta_dot, e_cont, w_input): e_cont the
 * continuous dissipation, w_input the work of the ground's inertial loads,
 * int I_o theta''_ground theta' dt (theta''_ground: ground_acc's share of
 * theta''), so that E + e_impact + e_cont - w_input = E(0) (docs/ground.md).
 * w_input is a state only under a ground motion (NEQ_FREE otherwise: a free
 * run's error norm and steps are those of the three states). */
enum { IY_TH = 0, IY_W = 1, IY_E = 2, IY_WIN = 3, NEQ = 4, NEQ_FREE = 3 };
/* Root functions. */
enum { IR_IMPACT = 0, IR_PEAK = 1, IR_TIP = 2, NROOT = 3 };

/* Solver-side state of one run (the description stays in wr_rigid_def). */
typedef struct rigid_sim {
  wr_rigid_kind kind;
  int linear;           /* SRM_LINEAR or SRM_CR_LINEAR */
  double I_o, MgR, p2;  /* p2 = MgR / I_o (Eq 2-11 squared) */
  double alpha, beta;
  double S;             /* +1 rocking on corner O (theta > 0), -1 on O' */
  double a_s;           /* effective slenderness alpha - S*beta */
  double tip;           /* tipping angle on the current corner (a_s without a strand) */
  double c, bc, r;      /* MFRM c, c / I_o, r' */
  /* Strand (SRM_CR kinds with k_pt or f_pt > 0; tendon = 0 otherwise, and
   * then every strand term is skipped, so the path is the SRM's exactly). */
  int tendon;
  double Fb;            /* F_PT b: moment of the prestress [F L] (Eq 4-11, A-2) */
  double K;             /* r_PT k b^2: moment stiffness of F_el [F L] (Eq 4-16, 4-17) */
  double f_pt, k_el;    /* F_PT and r_PT k b: F_T = F_PT + k_el sin|theta| (or |theta|) */
  /* Simplified COR (Fig 4-23): block properties and the point-mass position. */
  int simplified;
  double mass, g, R, b_pt, h_pt;
  double peak;          /* |theta| at the preceding displacement peak */
  double sqrt_cor;      /* velocity ratio at an impact */
  double e_impact;      /* cumulative impact loss */
  const wr_motion_def *gh, *gv; /* ground motion (NULL: none) */
  double gg;            /* g [L/s^2], to read the ground's accelerations in g */
  char solver_msg[256]; /* last CVODE error message (the library never prints) */
} rigid_sim;

/* the ground's accelerations at t over g: horizontal (toward +x) and vertical (up) */
static void ground_over_g(const rigid_sim *s, double t, double *ah, double *av) {
  *ah = s->gh ? wr_motion_acc(s->gh, t) / s->gg : 0.0;
  *av = s->gv ? wr_motion_acc(s->gv, t) / s->gg : 0.0;
}

/* ---------------------------------------------------------------- closed forms */

double wr_srm_cor_housner(double mass, double R, double I_o, double alpha) {
  if (!(isfinite(mass) && isfinite(R) && isfinite(I_o) && isfinite(alpha)) ||
      mass <= 0.0 || R <= 0.0 || I_o <= 0.0)
    return NAN;
  double q = 1.0 - mass * R * R / I_o * (1.0 - cos(2.0 * alpha)); /* Eq 2-13 */
  return q * q;                                                   /* Eq 2-15 */
}

double wr_srm_p(double mass, double R, double I_o, double g) {
  if (!(isfinite(mass) && isfinite(R) && isfinite(I_o) && isfinite(g)) ||
      mass <= 0.0 || R <= 0.0 || I_o <= 0.0 || g <= 0.0)
    return NAN;
  return sqrt(mass * g * R / I_o);
}

/* Common argument handling of the quarter-period forms: the amplitude x and
 * the effective slenderness a on the side of theta0.  Returns 0 when the
 * caller should return *early (0, INFINITY or NaN). */
static int quarter_args(double p, double alpha, double beta, double theta0, double *x,
                        double *a, double *early) {
  if (!(isfinite(p) && isfinite(alpha) && isfinite(beta) && isfinite(theta0)) ||
      p <= 0.0 || alpha <= 0.0 || alpha >= 0.5 * WR_PI) {
    *early = NAN;
    return 0;
  }
  double S = theta0 >= 0.0 ? 1.0 : -1.0;
  *x = fabs(theta0);
  *a = alpha - S * beta;
  if (*a <= 0.0) {
    *early = NAN;
    return 0;
  }
  if (*x == 0.0) {
    *early = 0.0;
    return 0;
  }
  if (*x >= *a) {
    *early = INFINITY;
    return 0;
  }
  return 1;
}

double wr_srm_quarter_period_linear(double p, double alpha, double beta, double theta0) {
  double x, a, early;
  if (!quarter_args(p, alpha, beta, theta0, &x, &a, &early)) return early;
  return acosh(1.0 / (1.0 - x / a)) / p; /* Eq 2-12, Eq 3-10 */
}

static double sinc(double z) {
  if (fabs(z) < 1e-4) return 1.0 - z * z / 6.0 * (1.0 - z * z / 20.0);
  return sin(z) / z;
}

/* Integrand of the regularised energy integral (see the header): with
 * theta = x (1 - u^2) and u = k sinh(w),
 *   dt/dw = sqrt(2x) k cosh(w) / sqrt(sin(a - x + x u^2/2) sinc(x u^2/2)) / p. */
static double quarter_integrand(double w, double x, double a, double k) {
  double u = k * sinh(w);
  double h = 0.5 * x * u * u;
  return sqrt(2.0 * x) * k * cosh(w) / sqrt(sin(a - x + h) * sinc(h));
}

/* Composite 8-point Gauss-Legendre on m panels of [0, W]. */
static double gauss_panels(double W, int m, double x, double a, double k) {
  static const double xg[4] = {0.1834346424956498, 0.5255324099163290,
                               0.7966664774136267, 0.9602898564975363};
  static const double wg[4] = {0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};
  double sum = 0.0, hw = 0.5 * W / m;
  for (int j = 0; j < m; ++j) {
    double mid = (j + 0.5) * (W / m);
    for (int q = 0; q < 4; ++q)
      sum += wg[q] * (quarter_integrand(mid - hw * xg[q], x, a, k) +
                      quarter_integrand(mid + hw * xg[q], x, a, k));
  }
  return sum * hw;
}

double wr_srm_quarter_period_nonlinear(double p, double alpha, double beta, double theta0) {
  double x, a, early;
  if (!quarter_args(p, alpha, beta, theta0, &x, &a, &early)) return early;
  /* k from the linearised integrand 2/sqrt(k^2 + u^2), which the
   * substitution makes constant: the nonlinear one is then smooth and
   * nearly constant in w even for x -> a. */
  double k = sqrt(2.0 * (a - x) / x);
  double W = asinh(1.0 / k);
  double prev = gauss_panels(W, 2, x, a, k), cur = prev;
  for (int m = 4; m <= 4096; m *= 2) {
    cur = gauss_panels(W, m, x, a, k);
    if (fabs(cur - prev) <= 1e-14 * fabs(cur)) break;
    prev = cur;
  }
  return cur / p;
}

double wr_srm_amplitude_after(int n, double cor, double theta0_over_alpha) {
  double x0 = theta0_over_alpha;
  if (n < 0 || !isfinite(cor) || cor < 0.0 || cor > 1.0 || !isfinite(x0) || x0 < 0.0 ||
      x0 > 1.0)
    return NAN;
  double e = 1.0 - (1.0 - x0) * (1.0 - x0); /* peak energy / (MgR alpha^2 / 2) */
  return 1.0 - sqrt(1.0 - pow(cor, n) * e);  /* Eq 3-7, normalised */
}

static int positive(double v) { return isfinite(v) && v > 0.0; }

double wr_srm_cr_p(double I_o, double M, double g, double R, double k, double b) {
  if (!(positive(I_o) && positive(M) && positive(g) && positive(R) && positive(b) &&
        isfinite(k) && k >= 0.0))
    return NAN;
  double d = k * b * b - M * g * R;
  return d > 0.0 ? sqrt(d / I_o) : NAN; /* Eq 4-14 */
}

double wr_srm_cr_quarter_period(double I_o, double M, double g, double R, double alpha,
                                double k, double f_pt, double b, double r_pt, double theta0) {
  if (!(positive(I_o) && positive(M) && positive(g) && positive(R) && positive(b) &&
        isfinite(alpha) && alpha > 0.0 && alpha < 0.5 * WR_PI && isfinite(k) && k >= 0.0 &&
        isfinite(f_pt) && f_pt >= 0.0 && isfinite(r_pt) && r_pt > 0.0 && r_pt <= 1.0 &&
        isfinite(theta0)))
    return NAN;
  double x = fabs(theta0);
  if (x == 0.0) return 0.0;
  double MgR = M * g * R;
  double beta_c = (MgR * alpha + f_pt * b) / I_o;   /* Eq 4-13 */
  double s = (r_pt * k * b * b - MgR) / I_o;        /* p_c^2, Eq 4-14 with Eq 4-17 */
  if (s == 0.0) return sqrt(2.0 * x / beta_c);      /* theta = theta0 - beta_c t^2 / 2 */
  double z = x * s / beta_c;
  /* acos(1/(1+z)) = atan(sqrt(z (2+z))): Eq 4-15 without its cancellation */
  if (s > 0.0) return atan(sqrt(z * (2.0 + z))) / sqrt(s);
  if (z <= -1.0) return INFINITY; /* at or past the unstable equilibrium beta_c / q^2 */
  return atanh(sqrt(-z * (2.0 + z))) / sqrt(-s); /* acosh(1/(1+z)) */
}

/* ---------------------------------------------------------------- definition */

wr_rigid_def wr_default_rigid_def(void) {
  wr_rigid_def d;
  memset(&d, 0, sizeof d);
  d.kind = WR_RIGID_SRM;
  d.mass = NAN;
  d.I_o = NAN;
  d.R = NAN;
  d.alpha = NAN;
  d.g = 386.09;
  d.beta = 0.0;
  d.cor = -1.0;
  d.theta0 = NAN;
  d.duration = 10.0;
  d.output_dt = 1e-3;
  d.c_mfrm = 0.0;
  d.r_mfrm = 0.0;
  d.k_pt = 0.0;
  d.f_pt = 0.0;
  d.r_pt = 1.0;
  d.b_pt = NAN;
  d.h_pt = NAN;
  d.simplified_cor = 0;
  d.rtol = 1e-10;
  d.stop_below = 1e-6;
  d.energy_unit = "kip*in";
  return d;
}

#define REQUIRE(cond, field, ...)                                                 \
  do {                                                                            \
    if (!(cond)) return wr_error_set(err, WR_ERR_INPUT, field, NAN, __VA_ARGS__); \
  } while (0)

/* Does the strand enter the equations (a CR kind with a strand)? */
static int strand_acts(const wr_rigid_def *d) {
  return (d->kind == WR_RIGID_SRM_CR || d->kind == WR_RIGID_SRM_CR_LINEAR) &&
         (d->k_pt > 0.0 || d->f_pt > 0.0);
}

/* Check every field; on success *cor is the COR to apply. */
static wr_status validate(const wr_rigid_def *d, double *cor, wr_error *err) {
  REQUIRE(d->kind == WR_RIGID_SRM || d->kind == WR_RIGID_SRM_LINEAR ||
              d->kind == WR_RIGID_MFRM || d->kind == WR_RIGID_SRM_CR ||
              d->kind == WR_RIGID_SRM_CR_LINEAR,
          "kind", "unknown rigid model kind %d", (int)d->kind);
  REQUIRE(isfinite(d->mass) && d->mass > 0.0, "mass",
          "mass must be finite and > 0 (got %g)", d->mass);
  REQUIRE(isfinite(d->R) && d->R > 0.0, "R", "R must be finite and > 0 (got %g)", d->R);
  REQUIRE(isfinite(d->I_o) && d->I_o > 0.0, "I_o", "I_o must be finite and > 0 (got %g)",
          d->I_o);
  REQUIRE(d->I_o >= d->mass * d->R * d->R * (1.0 - 1e-12), "I_o",
          "I_o = %g is below M*R^2 = %g (parallel-axis theorem)", d->I_o,
          d->mass * d->R * d->R);
  REQUIRE(isfinite(d->alpha) && d->alpha > 0.0 && d->alpha < 0.5 * WR_PI, "alpha",
          "alpha must be in (0, pi/2) rad (got %g)", d->alpha);
  REQUIRE(isfinite(d->g) && d->g > 0.0, "g", "g must be finite and > 0 (got %g)", d->g);
  REQUIRE(isfinite(d->beta) && fabs(d->beta) < d->alpha, "beta",
          "|beta| must be < alpha = %g (got %g)", d->alpha, d->beta);
  REQUIRE(isfinite(d->cor) && d->cor <= 1.0, "cor",
          "cor must be finite and <= 1 (got %g; <= 0 selects Eq 2-15)", d->cor);
  REQUIRE(isfinite(d->theta0) && fabs(d->theta0) <= 0.5 * WR_PI, "theta0",
          "theta0 must be finite with |theta0| <= pi/2 (got %g)", d->theta0);
  REQUIRE(isfinite(d->duration) && d->duration > 0.0, "duration",
          "duration must be finite and > 0 (got %g)", d->duration);
  REQUIRE(isfinite(d->output_dt) && d->output_dt > 0.0, "output_dt",
          "output_dt must be finite and > 0 (got %g)", d->output_dt);
  REQUIRE(d->duration / d->output_dt <= 1e8, "output_dt",
          "duration / output_dt = %g rows exceeds 1e8", d->duration / d->output_dt);
  REQUIRE(isfinite(d->c_mfrm) && d->c_mfrm >= 0.0, "c_mfrm",
          "c_mfrm must be finite and >= 0 (got %g)", d->c_mfrm);
  REQUIRE(isfinite(d->r_mfrm) && d->r_mfrm >= 0.0 && d->r_mfrm <= 1.0, "r_mfrm",
          "r_mfrm must be in [0, 1] (got %g)", d->r_mfrm);
  REQUIRE(isfinite(d->k_pt) && d->k_pt >= 0.0, "k_pt",
          "k_pt must be finite and >= 0 (got %g)", d->k_pt);
  REQUIRE(isfinite(d->f_pt) && d->f_pt >= 0.0, "f_pt",
          "f_pt must be finite and >= 0 (got %g)", d->f_pt);
  REQUIRE(isfinite(d->r_pt) && d->r_pt > 0.0 && d->r_pt <= 1.0, "r_pt",
          "r_pt must be in (0, 1] (got %g)", d->r_pt);
  REQUIRE(isnan(d->b_pt) || (isfinite(d->b_pt) && d->b_pt > 0.0), "b_pt",
          "b_pt must be > 0, or NaN for R sin(alpha) (got %g)", d->b_pt);
  REQUIRE(isnan(d->h_pt) || (isfinite(d->h_pt) && d->h_pt > 0.0), "h_pt",
          "h_pt must be > 0, or NaN for 2 R cos(alpha) (got %g)", d->h_pt);
  REQUIRE(d->simplified_cor == 0 || d->simplified_cor == 1, "simplified_cor",
          "simplified_cor must be 0 or 1 (got %d)", d->simplified_cor);
  REQUIRE(!(d->simplified_cor && d->cor > 0.0), "simplified_cor",
          "simplified_cor = 1 computes the COR of every impact; it cannot be combined with "
          "cor = %g (leave cor <= 0)",
          d->cor);
  REQUIRE(isfinite(d->rtol) && d->rtol >= 1e-14 && d->rtol <= 1e-3, "rtol",
          "rtol must be in [1e-14, 1e-3] (got %g)", d->rtol);
  REQUIRE(isfinite(d->stop_below) && d->stop_below > 0.0, "stop_below",
          "stop_below must be finite and > 0 (got %g)", d->stop_below);
  if (d->cor > 0.0) {
    *cor = d->cor;
  } else if (d->simplified_cor && strand_acts(d)) {
    *cor = 1.0; /* replaced at every impact (checked there) */
  } else {
    double q = 1.0 - d->mass * d->R * d->R / d->I_o * (1.0 - cos(2.0 * d->alpha));
    REQUIRE(q > 0.0, "cor",
            "Housner's velocity ratio (Eq 2-13) is %g <= 0: the block would not rock "
            "onto the opposite corner; give cor explicitly",
            q);
    *cor = q * q;
  }
  return WR_OK;
}

/* ---------------------------------------------------------------- equations */

/* Tipping angle on the current corner: the first zero in (0, pi/2] of the
 * restoring moment m(x), x = S theta, or pi/2 (the end of the model's range)
 * when m stays positive.  Without a strand it is a_s.
 *   SRM-CR (A-2):  m = MgR sin(a_s - x) + Fb + K sin x
 *                    = A cos x + B sin x + Fb,  A = MgR sin a_s, B = K - MgR cos a_s
 *                    = C cos(x + phi) + Fb,     C = hypot(A, B), phi = atan2(-B, A)
 *   linear (A-3):  m = MgR a_s + Fb + (K - MgR) x */
static double tipping_angle(const rigid_sim *s) {
  /* under a ground motion the block can come back from beyond a_s: it has
   * overturned past pi/2 (docs/ground.md) */
  if (s->gh || s->gv) return 0.5 * WR_PI;
  if (!s->tendon) return s->a_s;
  double x = 0.5 * WR_PI;
  if (s->linear) {
    if (s->K < s->MgR) x = (s->MgR * s->a_s + s->Fb) / (s->MgR - s->K);
  } else {
    double A = s->MgR * sin(s->a_s), B = s->K - s->MgR * cos(s->a_s);
    double C = hypot(A, B);
    if (B < 0.0 && s->Fb <= C) x = acos(-s->Fb / C) - atan2(-B, A);
  }
  return x < 0.5 * WR_PI ? x : 0.5 * WR_PI;
}

static void set_side(rigid_sim *s, double S) {
  s->S = S;
  s->a_s = s->alpha - S * s->beta;
  s->tip = tipping_angle(s);
}

/* MFRM: is the block falling towards the base (theta*theta_dot < 0)? */
static int approaching(const rigid_sim *s, double w) { return s->S * w < 0.0; }

/* Gravity: theta'' = -(MgR/I_o) S sin(a_s - S theta) (Eq 2-6, 3-8 with S beta),
 * linearised -(MgR/I_o)(S a_s - theta) (Eq 2-9, 3-3). */
static double gravity_acc(const rigid_sim *s, double th) {
  if (s->linear) return -s->p2 * (s->S * s->a_s - th);
  return -s->p2 * s->S * sin(s->a_s - s->S * th);
}

/* Strand: theta'' = -S (F_PT b + r_PT k b^2 sin(S theta)) / I_o (Eq A-2, the
 * force along the centreline at the constant lever arm b, F_el = r_PT k b
 * sin|theta|), linearised -S (F_PT b + r_PT k b^2 S theta) / I_o (Eq 4-11,
 * A-3).  S sin(S theta) = sin(theta). */
static double tendon_acc(const rigid_sim *s, double th) {
  return -(s->S * s->Fb + s->K * (s->linear ? th : sin(th))) / s->I_o;
}

/* d(tendon_acc)/d(theta) */
static double tendon_jac(const rigid_sim *s, double th) {
  return -s->K * (s->linear ? 1.0 : cos(th)) / s->I_o;
}

/* 1 - cos(x) without cancellation */
static double one_minus_cos(double x) {
  double h = sin(0.5 * x);
  return 2.0 * h * h;
}

/* Potential energy relative to theta = 0 on the current corner: Eq 3-11 /
 * 3-12 with the constant made continuous at theta = 0 (see docs), or its
 * linearised form, consistent with the equation of motion. */
static double potential(const rigid_sim *s, double th) {
  double x = s->S * th;
  if (s->linear) return s->MgR * (s->a_s * x - 0.5 * x * x);
  return s->MgR * (cos(s->a_s - x) - cos(s->a_s));
}

/* Strand energy, U_PT + U_el: Eq A-11 F_PT b |theta| and Eq A-12
 * r_PT k b^2 (1 - cos theta), or k b^2 theta^2 / 2 for the linearised
 * model; zero at theta = 0, so it is continuous through an impact. */
static double tendon_potential(const rigid_sim *s, double th) {
  double x = s->S * th;
  return s->Fb * x + s->K * (s->linear ? 0.5 * x * x : one_minus_cos(x));
}

static double energy(const rigid_sim *s, double th, double w) {
  double E = 0.5 * s->I_o * w * w + potential(s, th);
  return s->tendon ? E + tendon_potential(s, th) : E;
}

/* The ground motion's share of theta'' (docs/ground.md): the vertical
 * acceleration scales gravity by (1 + a_v/g), the horizontal one's inertial
 * load -M a_h at the CG turns the block by p^2 (a_h/g) cos(a_s - S theta)
 * (Zhang & Makris 2001; theta > 0 rocks on the corner the load -M a_h, a_h > 0,
 * pushes it onto), linearised p^2 a_h/g. */
static double ground_acc(const rigid_sim *s, double t, double th, double *d_th) {
  double ah, av;
  ground_over_g(s, t, &ah, &av);
  double x = s->a_s - s->S * th;
  if (s->linear) {
    *d_th = s->p2 * av;
    return -s->p2 * s->S * av * x + s->p2 * ah;
  }
  *d_th = s->p2 * av * cos(x) + s->p2 * ah * s->S * sin(x);
  return -s->p2 * s->S * av * sin(x) + s->p2 * ah * cos(x);
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  const rigid_sim *s = user;
  const sunrealtype *Y = N_VGetArrayPointer(y);
  sunrealtype *D = N_VGetArrayPointer(ydot);
  double th = Y[IY_TH], w = Y[IY_W], dg;
  double acc = gravity_acc(s, th), power = 0.0, ga = 0.0;
  if (s->gh || s->gv) ga = ground_acc(s, t, th, &dg), acc += ga;
  if (s->tendon) acc += tendon_acc(s, th);
  if (s->kind == WR_RIGID_MFRM) {
    if (approaching(s, w)) { /* Eq 3-24: + c theta_dot */
      acc -= s->bc * w;
      power = s->c * w * w;
    } else { /* Eq 3-25: - r' c theta_dot (recovery) */
      acc += s->r * s->bc * w;
      power = -s->r * s->c * w * w;
    }
  }
  D[IY_TH] = w;
  D[IY_W] = acc;
  D[IY_E] = power;
  if (s->gh || s->gv) D[IY_WIN] = s->I_o * ga * w;
  return isfinite(acc) ? 0 : 1;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
               N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  const rigid_sim *s = user;
  const sunrealtype *Y = N_VGetArrayPointer(y);
  double th = Y[IY_TH], w = Y[IY_W];
  SUNMatZero(J);
  SM_ELEMENT_D(J, IY_TH, IY_W) = 1.0;
  SM_ELEMENT_D(J, IY_W, IY_TH) = s->linear ? s->p2 : s->p2 * cos(s->a_s - s->S * th);
  if (s->gh || s->gv) {
    double dg, ga = ground_acc(s, t, th, &dg);
    SM_ELEMENT_D(J, IY_W, IY_TH) += dg;
    SM_ELEMENT_D(J, IY_WIN, IY_TH) = s->I_o * dg * w;
    SM_ELEMENT_D(J, IY_WIN, IY_W) = s->I_o * ga;
  }
  if (s->tendon) SM_ELEMENT_D(J, IY_W, IY_TH) += tendon_jac(s, th);
  if (s->kind == WR_RIGID_MFRM) {
    if (approaching(s, w)) {
      SM_ELEMENT_D(J, IY_W, IY_W) = -s->bc;
      SM_ELEMENT_D(J, IY_E, IY_W) = 2.0 * s->c * w;
    } else {
      SM_ELEMENT_D(J, IY_W, IY_W) = s->r * s->bc;
      SM_ELEMENT_D(J, IY_E, IY_W) = -2.0 * s->r * s->c * w;
    }
  }
  return 0;
}

/* g0: impact (S theta falls through 0); g1: displacement peak (theta_dot = 0);
 * g2: tipping (S theta reaches tip: a_s = alpha - S beta without a strand). */
static int roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user) {
  (void)t;
  const rigid_sim *s = user;
  const sunrealtype *Y = N_VGetArrayPointer(y);
  g[IR_IMPACT] = s->S * Y[IY_TH];
  g[IR_PEAK] = Y[IY_W];
  g[IR_TIP] = s->tip - s->S * Y[IY_TH];
  return 0;
}

static void silent_handler(int code, const char *module, const char *function, char *msg,
                           void *user) {
  rigid_sim *s = user;
  if (code < 0)
    snprintf(s->solver_msg, sizeof s->solver_msg, "%s/%s: %s", module ? module : "",
             function ? function : "", msg ? msg : "");
}

/* Simplified COR (Fig 4-23): the total strand force at the preceding peak,
 * F_T = F_PT + F_el(peak), as a point mass F_T / g at the top of the block
 * (b_pt, h_pt from the rocking corner) added to the block; Housner's Eq 2-15
 * with those fictitious M, R, alpha, I_o.  Returns the velocity ratio
 * (Eq 2-13); <= 0 means the fictitious block would not rock on. */
static double simplified_ratio(const rigid_sim *s) {
  double F_T = s->f_pt + s->k_el * (s->linear ? s->peak : sin(s->peak));
  double m = F_T / s->g, M2 = s->mass + m;
  double X = (s->mass * s->R * sin(s->alpha) + m * s->b_pt) / M2;
  double Y = (s->mass * s->R * cos(s->alpha) + m * s->h_pt) / M2;
  double R2 = hypot(X, Y), a2 = atan2(X, Y);
  double I2 = s->I_o + m * (s->b_pt * s->b_pt + s->h_pt * s->h_pt);
  return 1.0 - M2 * R2 * R2 / I2 * (1.0 - cos(2.0 * a2)); /* Eq 2-13 (2-15 squared) */
}

/* ---------------------------------------------------------------- driver */

/* What the tipping angle is, for the messages. */
static const char *tip_what(const rigid_sim *s) {
  if (s->gh || s->gv) return "pi/2: under a ground motion it may come back from beyond alpha";
  if (!s->tendon) return "alpha - S*beta";
  if (s->tip >= 0.5 * WR_PI) return "pi/2, the end of the model's range";
  return "restoring moment of gravity and strand zero";
}

static wr_status push_row(wr_table *out, const rigid_sim *s, double t, double th, double w,
                          const sunrealtype *Y, wr_error *err) {
  double row[7] = {t, th, w, energy(s, th, w), s->e_impact, Y[IY_E], s->gh || s->gv ? Y[IY_WIN] : 0.0};
  if (wr_table_push(out, row) != WR_OK)
    return wr_error_set(err, WR_ERR_NOMEM, "", t, "out of memory at row %zu", out->nrows);
  return WR_OK;
}

/* Absolute tolerances scaled to the current half cycle: theta by the
 * amplitude the energy E can reach, theta_dot by sqrt(2E/I_o), e_cont by
 * the energy at release. */
static void scale_atol(const rigid_sim *s, double E, double E0, double rtol,
                       double floor_amp, N_Vector atol) {
  sunrealtype *A = N_VGetArrayPointer(atol);
  double amp = E / (s->MgR * sin(s->a_s));
  if (s->tendon) {
    /* U ~ m0 x + c2 x^2 near the base (m0 the moment at theta = 0); solve
     * U = E for x, or take E / m0 when U is concave there (an underestimate). */
    double m0 = s->MgR * sin(s->a_s) + s->Fb, c2 = 0.5 * (s->K - s->MgR);
    amp = c2 > 0.0 ? 2.0 * E / (m0 + sqrt(m0 * m0 + 4.0 * c2 * E)) : E / m0;
  }
  if (!(amp <= s->tip)) amp = s->tip;
  if (amp < floor_amp) amp = floor_amp;
  if ((s->gh || s->gv) && amp < s->a_s) amp = s->a_s; /* driven: its scale is alpha, not its energy */
  double wsc = sqrt(2.0 * E / s->I_o);
  if ((s->gh || s->gv) && wsc < sqrt(s->p2) * s->a_s) wsc = sqrt(s->p2) * s->a_s;
  if (!(wsc >= sqrt(s->p2) * floor_amp)) wsc = sqrt(s->p2) * floor_amp;
  A[IY_TH] = rtol * amp;
  A[IY_W] = rtol * wsc;
  A[IY_E] = rtol * (E0 > 0.0 ? E0 : 1.0);
  /* the input work on the scale of the energy that tips the block */
  if (s->gh || s->gv) A[IY_WIN] = rtol * fmax(E0, s->MgR * (1.0 - cos(s->a_s)));
}

/* CVODE return value check: fill err and jump to cleanup. */
#define CV_CHECK(call, tnow)                                                     \
  do {                                                                           \
    int flag_ = (call);                                                          \
    if (flag_ < 0) {                                                             \
      st = wr_error_set(err, WR_ERR_SOLVER, "", (tnow), "%s failed (%d): %s",    \
                        #call, flag_, sim.solver_msg);                           \
      goto cleanup;                                                              \
    }                                                                            \
  } while (0)

/* At rest on its base at time t: the angular acceleration it would take on
 * either corner; > 0 returned (and *S set) when the ground's overturning
 * moment exceeds the restoring one on corner S (rocking initiates:
 * |a_h| > (g + a_v) tan(alpha) for a symmetric block), else <= 0. */
static double initiation(const rigid_sim *s0, double t, double *S) {
  double best = -INFINITY;
  for (int k = 0; k < 2; ++k) {
    rigid_sim s = *s0;
    double side = k ? -1.0 : 1.0, dg;
    set_side(&s, side);
    double acc = gravity_acc(&s, 0.0) + ground_acc(&s, t, 0.0, &dg);
    if (s.tendon) acc += tendon_acc(&s, 0.0);
    if (side * acc > best) {
      best = side * acc;
      *S = side;
    }
  }
  return best;
}

/* the step of the rest phase's search for initiation: a quarter of the
 * record's sample step, 1/200 of a pulse's period, at most the output step */
static double rest_step(const rigid_sim *s, double dt_out) {
  double h = dt_out;
  const wr_motion_def *m[2] = {s->gh, s->gv};
  for (int k = 0; k < 2; ++k) {
    if (!m[k]) continue;
    if (m[k]->kind == WR_MOTION_SAMPLES && m[k]->dt > 0) h = fmin(h, 0.25 * m[k]->dt);
    if (m[k]->kind == WR_MOTION_PULSE && m[k]->frequency > 0) h = fmin(h, 0.005 / m[k]->frequency);
  }
  return h;
}

/* Output times at (or a hair after) tnow are represented by its rows (and
 * CVODE refuses a tout too close to a restart time): move tout past tnow.
 * Returns 1 when the run's end has been reached. */
static int skip_outputs(long *k, double *tout, double dt, double T, double tnow) {
  while (*tout <= tnow + 1e-9 * dt) {
    if (*tout >= T) return 1;
    ++*k;
    *tout = (double)*k * dt;
    if (*tout > T * (1.0 - 1e-12)) *tout = T;
  }
  return 0;
}

wr_status wr_rigid_run(const wr_rigid_def *def, wr_table *out, wr_error *err) {
  wr_status st = WR_OK;
  SUNContext ctx = NULL;
  N_Vector y = NULL, atol = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  void *mem = NULL;
  rigid_sim sim;
  double cor = 1.0;
  memset(&sim, 0, sizeof sim);

  wr_error_clear(err);
  if (!out) return wr_error_set(err, WR_ERR_INPUT, "out", NAN, "no output table");
  wr_table_init(out);
  if (!def) return wr_error_set(err, WR_ERR_INPUT, "def", NAN, "no definition");
  st = validate(def, &cor, err);
  if (st != WR_OK) return st;

  const char *eu = def->energy_unit ? def->energy_unit : "";
  if (wr_table_add_col(out, "t", "s") < 0 || wr_table_add_col(out, "theta", "rad") < 0 ||
      wr_table_add_col(out, "theta_dot", "rad/s") < 0 ||
      wr_table_add_col(out, "energy", eu) < 0 || wr_table_add_col(out, "e_impact", eu) < 0 ||
      wr_table_add_col(out, "e_cont", eu) < 0 || wr_table_add_col(out, "w_input", eu) < 0)
    return wr_error_set(err, WR_ERR_INPUT, "out", NAN, "cannot add the output columns");

  sim.kind = def->kind;
  sim.linear = def->kind == WR_RIGID_SRM_LINEAR || def->kind == WR_RIGID_SRM_CR_LINEAR;
  sim.I_o = def->I_o;
  sim.MgR = def->mass * def->g * def->R;
  sim.p2 = sim.MgR / def->I_o;
  sim.alpha = def->alpha;
  sim.beta = def->beta;
  sim.c = def->kind == WR_RIGID_MFRM ? def->c_mfrm : 0.0;
  sim.bc = sim.c / def->I_o;
  sim.r = def->r_mfrm;
  sim.sqrt_cor = sqrt(cor);
  if (strand_acts(def)) {
    double b = isnan(def->b_pt) ? def->R * sin(def->alpha) : def->b_pt;
    sim.tendon = 1;
    sim.f_pt = def->f_pt;
    sim.Fb = def->f_pt * b;
    sim.k_el = def->r_pt * def->k_pt * b;
    sim.K = sim.k_el * b;
    sim.simplified = def->simplified_cor;
    sim.mass = def->mass;
    sim.g = def->g;
    sim.R = def->R;
    sim.b_pt = b;
    sim.h_pt = isnan(def->h_pt) ? 2.0 * def->R * cos(def->alpha) : def->h_pt;
  }
  sim.gh = def->ground_h && def->ground_h->kind != WR_MOTION_NONE ? def->ground_h : NULL;
  sim.gv = def->ground_v && def->ground_v->kind != WR_MOTION_NONE ? def->ground_v : NULL;
  sim.gg = def->g;
  const int driven = sim.gh || sim.gv;
  sim.peak = fabs(def->theta0);
  set_side(&sim, def->theta0 >= 0.0 ? 1.0 : -1.0);
  /* The phase switch at theta_dot = 0 only has a kink to restart at when
   * the MFRM terms are non-zero; with c = 0 MFRM takes the SRM path exactly. */
  int restart_at_peaks = sim.c > 0.0;

  const double th0 = def->theta0, T = def->duration, dt = def->output_dt;
  const double E0 = energy(&sim, th0, 0.0);
  const double floor_amp = 0.01 * def->stop_below;
  const sunrealtype Y0[NEQ] = {th0, 0.0, 0.0, 0.0};
  st = push_row(out, &sim, 0.0, th0, 0.0, Y0, err);
  if (st != WR_OK) goto cleanup;
  if (!driven && fabs(th0) < def->stop_below) goto cleanup; /* at rest */
  if (sim.S * th0 >= sim.tip) {
    st = wr_error_set(err, WR_OVERTURNED, "theta0", 0.0,
                      "overturned at t = 0 s: |theta0| = %g rad is not below the tipping "
                      "angle %g rad (%s)",
                      fabs(th0), sim.tip, tip_what(&sim));
    goto cleanup;
  }

  if (SUNContext_Create(NULL, &ctx) != 0) {
    st = wr_error_set(err, WR_ERR_SOLVER, "", 0.0, "SUNContext_Create failed");
    goto cleanup;
  }
  const int neq = driven ? NEQ : NEQ_FREE;
  y = N_VNew_Serial(neq, ctx);
  atol = N_VNew_Serial(neq, ctx);
  A = SUNDenseMatrix(neq, neq, ctx);
  if (!y || !atol || !A) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "cannot allocate the CVODE vectors");
    goto cleanup;
  }
  sunrealtype *Y = N_VGetArrayPointer(y);
  Y[IY_TH] = th0;
  Y[IY_W] = 0.0;
  Y[IY_E] = 0.0;
  if (driven) Y[IY_WIN] = 0.0;
  LS = SUNLinSol_Dense(y, A, ctx);
  mem = CVodeCreate(CV_ADAMS, ctx);
  if (!LS || !mem) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", 0.0, "cannot create CVODE");
    goto cleanup;
  }
  CV_CHECK(CVodeSetErrHandlerFn(mem, silent_handler, &sim), 0.0);
  CV_CHECK(CVodeInit(mem, rhs, 0.0, y), 0.0);
  CV_CHECK(CVodeSetUserData(mem, &sim), 0.0);
  scale_atol(&sim, E0, E0, def->rtol, floor_amp, atol);
  CV_CHECK(CVodeSVtolerances(mem, def->rtol, atol), 0.0);
  CV_CHECK(CVodeSetLinearSolver(mem, LS, A), 0.0);
  CV_CHECK(CVodeSetJacFn(mem, jac), 0.0);
  CV_CHECK(CVodeSetMaxNumSteps(mem, 200000), 0.0);
  CV_CHECK(CVodeRootInit(mem, NROOT, roots), 0.0);
  int dirs[NROOT] = {-1, 0, -1};
  CV_CHECK(CVodeSetRootDirection(mem, dirs), 0.0);

  double tnow = 0.0;
  long k = 1;
  double tout = dt < T ? dt : T;
  int resting = driven && fabs(th0) < def->stop_below;
  for (;;) {
    if (resting) {
      /* on its base: wait for the ground to tip it (rows at the output times) */
      double h = rest_step(&sim, dt), S = 1.0, ta = tnow, fa = initiation(&sim, ta, &S);
      for (;;) {
        double tb = fa > 0 ? ta : fmin(ta + h, T), Sb = S, fb = fa > 0 ? fa : initiation(&sim, tb, &Sb);
        /* the onset between ta and tb (fa <= 0 < fb), by bisection */
        for (int it = 0; fb > 0 && it < 60 && tb - ta > 1e-12; ++it) {
          double tm = 0.5 * (ta + tb), Sm = Sb;
          if (initiation(&sim, tm, &Sm) > 0) tb = tm, Sb = Sm; else ta = tm;
        }
        /* rows at rest up to it (or to tb) */
        while (tout < tb || (fb <= 0 && tout <= tb)) {
          st = push_row(out, &sim, tout, 0.0, 0.0, Y, err);
          if (st != WR_OK || tout >= T) goto cleanup;
          ++k;
          tout = (double)k * dt;
          if (tout > T * (1.0 - 1e-12)) tout = T;
        }
        if (fb > 0) {
          tnow = tb;
          set_side(&sim, Sb);
          st = push_row(out, &sim, tnow, 0.0, 0.0, Y, err); /* the onset */
          if (st != WR_OK) goto cleanup;
          if (skip_outputs(&k, &tout, dt, T, tnow)) goto cleanup;
          break;
        }
        if (tb >= T) goto cleanup;
        ta = tb, fa = fb, S = Sb;
      }
      Y[IY_TH] = 0.0;
      Y[IY_W] = 0.0;
      CV_CHECK(CVodeReInit(mem, tnow, y), tnow);
      scale_atol(&sim, 0.0, E0, def->rtol, floor_amp, atol);
      CV_CHECK(CVodeSVtolerances(mem, def->rtol, atol), tnow);
      resting = 0;
    }
    sunrealtype tret = tnow;
    int flag = CVode(mem, tout, y, &tret, CV_NORMAL);
    if (flag < 0) {
      char *name = CVodeGetReturnFlagName(flag);
      st = wr_error_set(err, WR_ERR_SOLVER, "", tnow, "CVODE failed after t = %.9g s: %s %s",
                        tnow, name ? name : "", sim.solver_msg);
      free(name);
      goto cleanup;
    }
    tnow = tret;
    if (flag != CV_ROOT_RETURN) {
      st = push_row(out, &sim, tnow, Y[IY_TH], Y[IY_W], Y, err);
      if (st != WR_OK || tout >= T) goto cleanup;
      ++k;
      tout = (double)k * dt;
      if (tout > T * (1.0 - 1e-12)) tout = T;
      continue;
    }

    int found[NROOT] = {0, 0, 0};
    CV_CHECK(CVodeGetRootInfo(mem, found), tnow);
    if (found[IR_TIP]) {
      st = push_row(out, &sim, tnow, Y[IY_TH], Y[IY_W], Y, err);
      if (st != WR_OK) goto cleanup;
      st = wr_error_set(err, WR_OVERTURNED, "", tnow,
                        "overturned at t = %.9g s: |theta| reached the tipping angle "
                        "%g rad (%s, S = %+g)",
                        tnow, sim.tip, tip_what(&sim), sim.S);
      goto cleanup;
    }
    if (found[IR_IMPACT]) {
      /* Eq 2-14: theta_dot2 = sqrt(COR) theta_dot1; the block continues in
       * the same direction onto the opposite corner. */
      if (sim.simplified) {
        double q = simplified_ratio(&sim);
        if (!(q > 0.0)) {
          st = wr_error_set(err, WR_ERR_INPUT, "simplified_cor", tnow,
                            "at the impact at t = %.9g s the simplified COR's velocity ratio "
                            "(Eq 2-13 for the block plus the point mass) is %g <= 0",
                            tnow, q);
          goto cleanup;
        }
        sim.sqrt_cor = q;
      }
      double w1 = Y[IY_W], w2 = w1 * sim.sqrt_cor;
      st = push_row(out, &sim, tnow, 0.0, w1, Y, err);
      if (st != WR_OK) goto cleanup;
      sim.e_impact += 0.5 * sim.I_o * (w1 * w1 - w2 * w2); /* Eq 3-15 */
      set_side(&sim, -sim.S);
      st = push_row(out, &sim, tnow, 0.0, w2, Y, err);
      if (st != WR_OK) goto cleanup;
      if (w2 == 0.0) { /* no rate left: at rest on its base (until the ground tips it again) */
        if (!driven) goto cleanup;
        resting = 1;
        continue;
      }
      Y[IY_TH] = 0.0;
      Y[IY_W] = w2;
      CV_CHECK(CVodeReInit(mem, tnow, y), tnow);
      scale_atol(&sim, energy(&sim, 0.0, w2), E0, def->rtol, floor_amp, atol);
      CV_CHECK(CVodeSVtolerances(mem, def->rtol, atol), tnow);
    } else if (found[IR_PEAK]) {
      sim.peak = fabs(Y[IY_TH]);
      st = push_row(out, &sim, tnow, Y[IY_TH], Y[IY_W], Y, err);
      if (st != WR_OK) goto cleanup;
      if (fabs(Y[IY_TH]) < def->stop_below) {
        if (!driven) goto cleanup;
        /* settled: on its base again, waiting for the ground.  What energy it
         * still has (the strand's F_PT b |theta| is first order in theta) goes
         * the way of the impacts it would make settling (infinitely many, in a
         * finite time), so the balance stays closed */
        sim.e_impact += energy(&sim, Y[IY_TH], Y[IY_W]);
        resting = 1;
        if (skip_outputs(&k, &tout, dt, T, tnow)) goto cleanup;
        continue;
      }
      if (restart_at_peaks) { /* MFRM phase switch (Eq 3-24 -> 3-25) */
        Y[IY_W] = 0.0;
        CV_CHECK(CVodeReInit(mem, tnow, y), tnow);
        scale_atol(&sim, energy(&sim, Y[IY_TH], 0.0), E0, def->rtol, floor_amp, atol);
        CV_CHECK(CVodeSVtolerances(mem, def->rtol, atol), tnow);
      }
    }
    /* Output times at (or a hair after) a root are represented by its rows;
     * CVODE also refuses a tout too close to a restart time. */
    if (skip_outputs(&k, &tout, dt, T, tnow)) goto cleanup;
  }

cleanup:
  if (mem) CVodeFree(&mem);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (atol) N_VDestroy(atol);
  if (y) N_VDestroy(y);
  if (ctx) SUNContext_Free(&ctx);
  return st;
}
