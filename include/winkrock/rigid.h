/* winkrock: rigid-body rocking models of the thesis (Kalliontzis 2014).
 *
 *   WR_RIGID_SRM         Housner's simple rocking model, Eq 2-6 / 3-1 (sin),
 *                        impacts by a coefficient of restitution (Eq 2-14, 2-15).
 *   WR_RIGID_SRM_LINEAR  the same, linearised: Eq 2-9 / 3-3 (closed forms
 *                        Eq 2-10, 2-12, 3-7 are exact for it).
 *   WR_RIGID_MFRM        modified free rocking model, Eq 3-24 / 3-25: the
 *                        nonlinear SRM plus continuous dissipation c*theta_dot
 *                        while the block falls towards the base, and recovery
 *                        -r'*c*theta_dot while it rises; impacts as SRM.
 *   WR_RIGID_SRM_CR      SRM-CR, controlled rocking (Appendix Eq A-2): the
 *                        nonlinear SRM plus an unbonded post-tensioned strand
 *                        whose force F_PT + F_el acts along the column
 *                        centreline at the constant lever arm b about the
 *                        rocking corner, F_el = r_PT k b sin|theta| (Eq A-1,
 *                        4-16, 4-17); impacts as SRM (Eq 4-9 = A-8).
 *   WR_RIGID_SRM_CR_LINEAR  the same, linearised: Eq 4-11 / A-3 (closed
 *                        forms Eq 4-12..4-15 are exact for it).
 *
 * The CR kinds with r_PT < 1 are the thesis's "modified SRM-CR" (Eq 4-16,
 * 4-17); with simplified_cor = 1 the COR of each impact follows the
 * simplified approach of Fig 4-23.  With k_pt = f_pt = 0 they are SRM and
 * SRM_LINEAR exactly.
 *
 * All kinds take a base inclination beta (Eq 3-8..3-12): on the corner with
 * sign S = sign(theta) the effective slenderness is alpha_S = alpha - S*beta.
 * Sign convention: theta > 0 rocks on one corner (O, effective angle
 * alpha - beta), theta < 0 on the other (O', alpha + beta).  See
 * docs/rigid-models.md.
 *
 * Units are the caller's, consistently: mass [m], length [L], time [s],
 * force [F = m*L/s^2]; the thesis uses kip, in, s (mass in kip*s^2/in,
 * g = 386.09 in/s^2, energy in kip*in). */
#ifndef WINKROCK_RIGID_H
#define WINKROCK_RIGID_H

#include "winkrock/ground.h"
#include "winkrock/status.h"
#include "winkrock/table.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_rigid_kind {
  WR_RIGID_SRM = 0,
  WR_RIGID_SRM_LINEAR = 1,
  WR_RIGID_MFRM = 2,
  WR_RIGID_SRM_CR = 3,
  WR_RIGID_SRM_CR_LINEAR = 4
} wr_rigid_kind;

typedef struct wr_rigid_def {
  wr_rigid_kind kind;
  double mass;       /* M [m]; default NaN (must be set) */
  double I_o;        /* inertia about the rocking corner [m*L^2]; >= M*R^2; default NaN */
  double R;          /* corner to centre of gravity [L]; default NaN */
  double alpha;      /* slenderness angle [rad], 0 < alpha < pi/2; default NaN */
  double g;          /* gravity [L/s^2]; default 386.09 (in/s^2) */
  double beta;       /* base inclination [rad], |beta| < alpha (Eq 3-8..3-12); default 0 */
  double cor;        /* COR per impact, energy ratio (theta_dot2/theta_dot1)^2 (Eq 2-14),
                        0 < cor <= 1; <= 0 selects Housner's Eq 2-15 (default -1) */
  double theta0;     /* initial rotation [rad], released from rest, |theta0| <= pi/2;
                        default NaN (must be set) */
  double duration;   /* [s]; default 10 */
  double output_dt;  /* output interval [s]; default 1e-3 */
  double c_mfrm;     /* MFRM continuous dissipation c [F*L*s] (Eq 3-24); >= 0; default 0 */
  double r_mfrm;     /* MFRM recovery fraction r' (Eq 3-25), 0..1; default 0 */
  /* Controlled rocking (used by the SRM_CR kinds; validated always, ignored by
   * SRM, SRM_LINEAR and MFRM, so a case's free-rocking comparison can keep
   * its strand data): */
  double k_pt;       /* strand axial stiffness k = EA / L_u [F/L], >= 0; default 0 */
  double f_pt;       /* initial prestress F_PT [F], >= 0; default 0 */
  double r_pt;       /* elongation reduction factor r_PT of the modified SRM-CR
                        (Eq 4-16, 4-17: x = r_PT b theta), 0 < r_pt <= 1; default 1 */
  double b_pt;       /* horizontal lever arm b of the strand about the rocking corner [L],
                        > 0; NaN (default): R sin(alpha), the strand on the centreline */
  double h_pt;       /* height of the block's top edge [L] (the point mass of the
                        simplified COR, Fig 4-23), > 0; NaN (default): 2 R cos(alpha),
                        the top of a block with its CG at mid-height */
  int simplified_cor; /* 1: COR of each impact by the simplified approach (Fig 4-23):
                        Eq 2-15 for the block plus a point mass (F_PT + F_el(peak)) / g
                        at (b_pt, h_pt), F_el at the preceding displacement peak;
                        requires cor <= 0.  0 (default): constant COR */
  double rtol;       /* CVODE relative tolerance, 1e-14..1e-3; default 1e-10 */
  double stop_below; /* stop at a displacement peak with |theta| < stop_below [rad];
                        > 0 (prevents the Zeno pile-up of impacts); default 1e-6 */
  const char *energy_unit; /* unit label of the energy columns; default "kip*in" */
  /* ground motion (docs/ground.md): horizontal (toward +x) and vertical (up)
   * accelerations [L/s^2], samples loaded (wr_motion_load); NULL: none.  Then the
   * block starts from rest (or theta0), rocks when the overturning moment
   * exceeds the restoring one, comes to rest again, and has overturned only
   * past pi/2. */
  const wr_motion_def *ground_h, *ground_v;
} wr_rigid_def;

/* Defaults as documented above; the body properties and theta0 are NaN and
 * must be set by the caller. */
wr_rigid_def wr_default_rigid_def(void);

/* Housner's COR, Eq 2-15: [1 - (M R^2 / I_o)(1 - cos 2 alpha)]^2.  The
 * bracket is theta_dot2/theta_dot1 (Eq 2-13); when it is negative the
 * squared value no longer describes rocking onto the opposite corner
 * (wr_rigid_run rejects that case).  NaN on non-finite or non-positive input. */
double wr_srm_cor_housner(double mass, double R, double I_o, double alpha);

/* Dynamic parameter p = sqrt(M g R / I_o), Eq 2-11 [1/s]. */
double wr_srm_p(double mass, double R, double I_o, double g);

/* Quarter period (release from rest at theta0 to the first impact) of the
 * linearised SRM, Eq 2-12 / 3-10: (1/p) acosh(1 / (1 - |theta0|/a)) with
 * a = alpha - S(theta0)*beta.  Returns 0 for theta0 = 0, +INFINITY when
 * |theta0| >= a (no return), NaN on invalid input. */
double wr_srm_quarter_period_linear(double p, double alpha, double beta, double theta0);

/* Exact quarter period of the nonlinear SRM, Eq 2-6 with a = alpha - S*beta,
 * from the energy integral
 *   T/4 = (1/p) int_0^|theta0| dtheta / sqrt(2 (cos(a - |theta0|) - cos(a - theta)))
 * made regular by theta = |theta0| (1 - u^2), u = k sinh(w) and integrated
 * by composite Gauss-Legendre, panels doubled to ~1e-14 relative.  Same special values as
 * the linear form. */
double wr_srm_quarter_period_nonlinear(double p, double alpha, double beta, double theta0);

/* Eq 3-7 (Housner 1963) in its normalised form:
 *   theta_n/alpha = 1 - sqrt(1 - cor^n (1 - (1 - theta0/alpha)^2)),
 * exact for the linearised SRM (Eq 2-9) on a level base, where the energy
 * at a peak is M g R (alpha |theta| - theta^2/2).  n >= 0,
 * 0 <= cor <= 1, 0 <= theta0_over_alpha <= 1; NaN otherwise. */
double wr_srm_amplitude_after(int n, double cor, double theta0_over_alpha);

/* Controlled-rocking dynamic parameter p_c = sqrt((k b^2 - M g R) / I_o),
 * Eq 4-14 / A-6 [1/s].  For the modified SRM-CR pass r_PT * k as k
 * (Eq 4-17: F_el = k r_PT b theta).  NaN when k b^2 <= M g R (the linearised
 * motion is then not harmonic) or on invalid input. */
double wr_srm_cr_p(double I_o, double M, double g, double R, double k, double b);

/* Quarter period (release from rest at theta0 to the first impact) of the
 * linearised SRM-CR, Eq 4-11 with F_el = r_PT k b theta (Eq 4-16, 4-17):
 *   s = (r_PT k b^2 - M g R) / I_o,  beta_c = (M g R alpha + F_PT b) / I_o (Eq 4-13),
 *   s > 0:  (1/p_c) acos(beta_c / (beta_c + |theta0| p_c^2)),  p_c^2 = s   (Eq 4-15),
 *   s = 0:  sqrt(2 |theta0| / beta_c),
 *   s < 0:  (1/q) acosh(1 / (1 - |theta0| q^2 / beta_c)),  q^2 = -s
 * (the last two solve the same linear equation when the strand is softer
 * than Eq 4-15 assumes).  Evaluated as atan / atanh forms that stay accurate
 * as s -> 0.  alpha is the slenderness on the rocking corner (alpha - S beta
 * on an inclined base).  Returns 0 for theta0 = 0, +INFINITY when s < 0 and
 * |theta0| >= beta_c / q^2 (no return), NaN on invalid input (I_o, M, g,
 * R, b > 0; 0 < alpha < pi/2; k, f_pt >= 0; 0 < r_pt <= 1). */
double wr_srm_cr_quarter_period(double I_o, double M, double g, double R, double alpha,
                                double k, double f_pt, double b, double r_pt, double theta0);

/* Integrate the model with CVODE (Adams, dense Newton, analytic Jacobian)
 * from release until `duration`, or until a displacement peak smaller than
 * `stop_below` (WR_OK), or until the block overturns (WR_OVERTURNED; the
 * series so far is kept; err->time is the overturning time).
 *
 * `out` is initialised here (any previous rows must have been freed) and
 * must be freed by the caller with wr_table_free, also after an error.
 * Columns:
 *   t [s], theta [rad], theta_dot [rad/s],
 *   energy   [energy_unit]  K + U (Eq 3-13 + Eq 3-11/3-12; for SRM_LINEAR the
 *                           consistent linearised U, see docs); the SRM_CR
 *                           kinds add U_PT + U_el (Eq A-9..A-12),
 *   e_impact [energy_unit]  cumulative impact loss, sum of dK (Eq 3-15),
 *   e_cont   [energy_unit]  cumulative net continuous dissipation (MFRM),
 *   so energy + e_impact + e_cont = energy at release (the balance).
 * Rows: release, every output_dt, each displacement peak (theta_dot = 0),
 * and two rows at each impact (theta = 0, same t: before and after the
 * velocity jump), plus the last time.
 *
 * Errors: WR_ERR_INPUT with err->field naming the field ("mass", ...),
 * WR_ERR_SOLVER with err->time, WR_ERR_NOMEM. */
wr_status wr_rigid_run(const wr_rigid_def *def, wr_table *out, wr_error *err);

/* The rigid-model definition of a case: M, I_o, R, alpha about the corner the
 * body rocks on for theta > 0 (a centred CG makes both corners equal), beta
 * from the pad inclination, COR from the case (rigid.cor) or Eq 2-15,
 * theta0 = initial drift, duration and output rate from the solver section,
 * MFRM c and r' from rigid.mfrm_c / rigid.mfrm_r, and the strands summed:
 * k_pt = sum EA / L_u (L_u <= 0: the anchor distance at rest), f_pt = sum
 * F_PT; b_pt = NaN (R sin alpha), h_pt = the column height (body.height),
 * r_pt = 1, simplified_cor = 0.  The strands' yield is not modelled. */
struct wr_model_def;
wr_rigid_def wr_model_rigid_def(const struct wr_model_def *d, wr_rigid_kind kind);

/* The rigid kind matching a case: WR_RIGID_SRM_CR (linear != 0:
 * WR_RIGID_SRM_CR_LINEAR) when it has tendons, else WR_RIGID_SRM
 * (WR_RIGID_SRM_LINEAR). */
wr_rigid_kind wr_model_rigid_kind(const struct wr_model_def *d, int linear);

#ifdef __cplusplus
}
#endif
#endif
