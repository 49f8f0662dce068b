/* The Winkler foundation: N compression-only spring-dashpots along the base,
 * each with an optional tangential spring-dashpot capped by Coulomb friction.
 *
 * Derivation (docs/model.md has the long form).  Spring i sits at body-frame
 * s_i on the base line (y = 0 of the body frame).  With the CG at (xc, yc) in
 * the body frame and rotation theta, the vector from the CG to the point is
 *   rx = (s-xc) cos th + yc sin th,   ry = (s-xc) sin th - yc cos th,
 * so d rx/d th = -ry, d ry/d th = rx.  The point is at (xg+rx, yg+ry); the pad
 * surface is y = 0 of the foundation frame.
 *   penetration  d  = -(yg + ry)          d' = -(vy + om rx)
 *   tangential velocity  X' = vx - om ry  (d X'/d th = -om rx)
 * Unknowns per spring: f_n (algebraic), and if tangential springs are on,
 * f_t (algebraic, force ON the body along x) and e (differential: elastic
 * tangential deformation).  H, the tracking, is below (Re).
 *   Rn = f_n - phi(d, d')      phi = 0 for d <= 0, else max(0, k d + c d')
 *                              (Kelvin-Voigt) or max(0, k d + h d d')
 *                              (Hunt-Crossley): never a tensile force.
 *   Rt = f_t + clamp(kt e + ct g X', -mu f_n, mu f_n),   g = f_n/f_st
 *        The whole tangential force is capped by Coulomb, so a lifted spring
 *        carries none.  f_st = k d_st is the spring's static force: the
 *        dashpot is Hunt-Crossley-like, vanishing with f_n (no jump at
 *        touchdown), and acts on the contact-point velocity X'.
 *   Re = e' - H X' + psi(e, f_n)/tau,   H = min(1, f_n/f_st) for f_n > 0, else 0
 *        psi = sign(e) max(0, |e| - mu f_n/kt) while loaded (viscoplastic
 *        Coulomb slip: stick while kt|e| < mu f_n, relax to the cap with time
 *        tau beyond); psi = e when lifted (the deformation relaxes to zero and
 *        no longer follows the point).  H ramps in over the spring's static
 *        force: a step at f_n = 0 made Newton fail (IDA_CONV_FAIL at h = 6e-11,
 *        controlled rocking, N = 16); below f_st the spring slips anyway.
 * Forces on the body rows: R3 -= f_t, R4 -= f_n, R5 -= rx f_n - ry f_t.
 * Jacobian entries (dR/dy + cj dR/dy'), with phi_d, phi_r the partials of phi:
 *   Rn: f_n 1; yg phi_d; th phi_d rx - phi_r om ry; vy phi_r; om phi_r rx
 *   Rt (inside the cap): f_t 1; e kt; vx ct g; om -ct g ry; th -ct g om rx;
 *                        f_n ct X'/f_st
 *   Rt (on the cap):     f_t 1; f_n +-mu
 *   Re: e cj + psi_e/tau; vx -H; om H ry; th H om rx; f_n psi_fn/tau - X' dH/df_n
 *   R3: f_t -1     R4: f_n -1
 *   R5: f_n -rx; f_t ry; th ry f_n + rx f_t
 * Energy: stored 1/2 k d+^2 and 1/2 kt e^2; dissipation rates
 *   pad: (f_n - k d+) d' >= 0 (both laws; clipped force: -k d d' > 0),
 *   tangential (dashpot + slip): -f_t X' - kt e e'; loaded and inside the cap
 *   this is ct g X'^2 + kt e (1 - H) X': the second, below the static force
 *   (H < 1), of either sign (the ramp is not passive: tests/test_friction_loss.c
 *   measures its share); on the cap (-f_t - H kt e) X' + kt e psi/tau, the
 *   slip's kt e psi/tau >= 0; lifted, kt e^2/tau >= 0.
 *
 * Cell integration (pad.integration: cell).  Spring i owns the cell
 * [sa_i, sb_i] of the base: the trapezoid cell around s_i (edges half-way to
 * the neighbours, the corners closing the first and last), of width w_i, so
 * the cells tile [-b, b].  Over it the bed has the constant per-length
 * stiffness k' = k_i / w_i and dashpot c' = c_i / w_i (the same law, per unit
 * length).  The base is rigid, so along the cell
 *   d(s) = -(yg + ry(s)),  d'(s) = -(vy + om rx(s)),  rx, ry linear in s,
 * and the pressure p(s) = phi'(d(s), d'(s)) (phi' = the point law with k', c')
 * is, between its kinks, a polynomial of degree <= 2 in s.  The kinks are the
 * roots of linear functions of s: d = 0 (all laws); k' + h' d' = 0
 * (Hunt-Crossley clip); d = d_st, k' + c' d'/d_st = 0 and k' d + c' d' = 0
 * (Kelvin-Voigt ramp end and clips).  The cell is split at those roots that
 * fall inside it, and on each piece a 2-point Gauss rule (exact to degree 3)
 * integrates exactly
 *   F_i = int p ds,   Q_i = int (s - s_i) p ds,
 * so the cell's moment about the CG is int rx(s) p ds = rx(s_i) F_i + cos th Q_i
 * (rx(s) - rx(s_i) = (s - s_i) cos th).  With uniform k' the cells sum to the
 * continuous Winkler integral at any N.  F and Q are C1 in the state: p is
 * continuous in s and y (zero on both sides of every clip), so by Leibniz
 * the moving piece boundaries add nothing to the derivatives, which are the
 * piecewise integrals of dp/dy, again exact by the same Gauss rule:
 *   dF/dyg = -int p_d,  dF/dth = int (-p_d rx + p_r om ry),
 *   dF/dvy = -int p_r,  dF/dom = -int p_r rx      (p_d, p_r: partials in d, d')
 * and the same with the weight (s - s_i) for Q.  (A point spring's force is
 * only C0 in the state; the kink at each touchdown is what made IDA cut its
 * order and step.)  Unknowns: f_n stays (the cell's resultant); the moment
 * needs no second unknown, since Q_i(y) is a closed form of the state put
 * straight into the moment row:
 *   Rn = f_n - F_i(y)
 *   R4 -= f_n,   R5 -= rx(s_i) f_n + cos th Q_i(y)
 * Jacobian: Rn: f_n 1; yg int p_d; th int (p_d rx - p_r om ry); vy int p_r;
 *               om int p_r rx
 *           R5: f_n -rx_i; th ry_i f_n + sin th Q + cos th int (s-s_i)(p_d rx - p_r om ry);
 *               yg cos th int (s-s_i) p_d; vy cos th int (s-s_i) p_r;
 *               om cos th int (s-s_i) p_r rx
 * The extra R5 entries fall in the body block (shared slots): nnz per spring
 * is unchanged.  The tangential spring of the cell sits at its node s_i (X'
 * and the arm ry are taken there, so its power balance is unchanged), capped
 * by mu f_n of the cell.  Energy: stored int k' d+^2/2; pad dissipation
 * int (p - k' d+) d' ds, the law's own viscous power on the state (>= 0, and
 * exactly 0 without a dashpot).  Unlike a point spring's, the cell's force is
 * nonlinear in the state, so IDA's Newton leaves f_n - F(y) at its tolerance;
 * that mismatch (the work of f_n - F) is numerical and shows in the balance
 * error, not in the dissipation.
 *
 * Condensed formulation (solver.formulation: condensed; docs/condensed.md).
 * f_n = F_i(y) and f_t = -T_i(e, X', F_i) are not unknowns: they are put
 * straight into the body rows, and only e stays (differential).  With
 * G_q = dRn/dq = -dF/dq for q in (yg, th, vy, om) (the full rows' entries
 * above) and T = clamp(kt e + ct g X', -mu F, mu F), t_e, t_x, t_F its partials:
 *   R3 += T       R4 -= F       R5 -= rx F + cos th Q + ry T
 *   R3: q -t_F G_q; e t_e; vx t_x; om -t_x ry; th -t_x om rx
 *   R4: q G_q        R5: q rx G_q + (Q entries as above) + ry t_F G_q;
 *       e -ry t_e; vx -ry t_x; om ry^2 t_x; th ry F + ry t_x om rx - rx T
 *   Re = e' - H(F) X' + psi(e, F)/tau: as above, with its f_n entry
 *       (psi_F/tau - X' dH/dF) carried to q through -G_q.
 * Lumped tangential element (solver.tangential: lumped, condensed only): one
 * e for the whole base, at the centre of pressure s_c = sum (F_i s_i + Q_i) /
 * sum F_i (X' = vx - om ry(s_c), arm ry(s_c); at the base centre it pinned
 * the wrong point of a body rocking on its corner: T/4 0.3% off), kt = sum kt_i, ct = sum ct_i, capped by mu sum F_i, its dashpot
 * scaled by g = sum F_i / W; its tracking H ramps in over the first 0.1 W of
 * the total normal force (over W itself, as a spring's does, the total force
 * of a rocking body, swinging about W, would cross the ramp's end at every
 * swing).  Its entries are those of one spring with F -> sum F_i and
 * G -> sum G_i.  Stored energy 1/2 kt e^2, dissipation -f_t X' - kt e e', as
 * a spring's.
 *
 * Compliance of the toe and the foundation (pad.compliance; docs/compliance.md).
 * The column's toe and the foundation are elastic half-planes (plane strain)
 * each side of the pad; under the pad's elastic forces Fe (k' d+ integrated
 * over each cell) their surfaces move by the Flamant field, cell-averaged:
 * g = C Fe (C symmetric positive definite, [L/F]).  Spring i's pad spring is
 * compressed by u_i = d_i - g_i: the sink g_i enters the law exactly as yg does
 * (d = -(yg + g_i + ry)).  The dashpot spans the pad and the half-planes (in
 * parallel with the series springs, to the ground): it works on the body's
 * own rate d', and only the elastic force loads the half-planes, so the sinks
 * are a function of the body's pose alone, g(yg, th): sinks_solve finds them
 * inside every evaluation (Newton / chord steps with LAPACK's LU, warm from the
 * last pose), and they are not unknowns of the DAE.  (As algebraic unknowns,
 * rows g - C Fe, IDA's corrector failed at impacts with point springs, a soft
 * foundation or the axial modes: its Newton on the dense coupled rows does not
 * get easier as h shrinks; and with the dashpot in series, on u' = d' - g', it
 * failed at every first impact.)
 * Jacobian: F_i(q, g_i(q)) for q = yg, th: the total G_q + G_yg dg_i/dq (and so
 * MQ, QG), with dg/dq = -(I + C diag(FeG_yg))^-1 C FeG_q by the implicit function
 * theorem (FeG = -dFe/dq: k' [u > 0] and k' rx [u > 0] integrated); vy, om as
 * before.  The pattern is the bed's.
 * Energy: sum F_i d_i' = sum Fe_i (u_i' + g_i') + (F_i - Fe_i) d_i', with
 * sum Fe_i g_i' = d/dt (1/2 Fe^T C Fe) while g = C Fe: stored 1/2 k' u+^2
 * and 1/2 sum Fe_i g_i; dissipated (F - Fe) d' >= 0 (the pad's, as before). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"

/* LAPACK and BLAS (Debian's liblapack, libblas): the sinks' dense LU and
 * products (pad.compliance) */
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
extern void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a, const int *lda,
                    const int *ipiv, double *b, const int *ldb, int *info);
extern void dgemv_(const char *trans, const int *m, const int *n, const double *alpha, const double *a,
                   const int *lda, const double *x, const int *incx, const double *beta, double *y,
                   const int *incy);

wr_pad_def wr_default_pad_def(void) {
  wr_pad_def p;
  memset(&p, 0, sizeof p);
  p.modulus = NAN;
  p.thickness = NAN;
  p.depth = 0;
  p.n_springs = 64;
  p.spacing = WR_SPACING_POWER;
  p.spacing_power = 3.0;
  p.integration = WR_INTEGRATION_CELL;
  p.law = WR_DASHPOT_HUNT_CROSSLEY;
  p.damping_ratio = 0.0;
  p.tangential_ratio = 0.4;
  p.tangential_damping_ratio = -1.0;
  p.friction = 0.6;
  p.slip_time = 0.0;
  p.inclination = 0.0;
  p.left_factor = 1.0;
  p.right_factor = 1.0;
  p.strength = 0.0;
  p.plastic = 0;
  p.yield_time = 0.0;
  p.compliance_modulus = 0.0;
  p.compliance_poisson = 0.2;
  p.foundation_modulus = 0.0;
  p.foundation_poisson = -1.0;
  p.foundation_depth = 0.0;
  return p;
}

static double stiffness_factor(const wr_pad_def *p, double s, double b) {
  double f = s < 0 ? p->left_factor : (s > 0 ? p->right_factor : 0.5 * (p->left_factor + p->right_factor));
  if (p->n_profile > 0) {
    double u = s / b, pf = p->profile_factor[p->n_profile - 1];
    if (u <= p->profile_s[0]) {
      pf = p->profile_factor[0];
    } else {
      for (int j = 0; j + 1 < p->n_profile; ++j) {
        if (u <= p->profile_s[j + 1]) {
          double a = (u - p->profile_s[j]) / (p->profile_s[j + 1] - p->profile_s[j]);
          pf = (1 - a) * p->profile_factor[j] + a * p->profile_factor[j + 1];
          break;
        }
      }
    }
    f *= pf;
  }
  return f;
}

/* G(u) = u^2/2 ln|u| - 3u^2/4 (G'' = ln|u|) and F(u) = u ln|u| - u (F' = ln|u|) */
static double g_log2(double u) { return u == 0 ? 0.0 : 0.5 * u * u * log(fabs(u)) - 0.75 * u * u; }
static double f_log1(double u) { return u == 0 ? 0.0 : u * log(fabs(u)) - u; }

/* Add a half-plane's cell-averaged Flamant compliance to C: the mean surface
 * displacement over cell i from spring j's force spread uniformly over cell j
 * and the depth D,
 *   C_ij += c / (D w_i w_j) int_i int_j ln(R / |x - s|) ds dx,  c = 2 (1 - nu^2) / (pi E)
 * (the double integral of ln|x - s| is G(b-c) - G(a-c) - G(b-d) + G(a-d) for
 * cells [a, b] and [c, d]); with `sensors`, the field at each bottom sensor's x
 * into Cs (the toe's: what an LED on the column reads beyond its rigid motion). */
static void compliance_add(wr_foundation *f, double E, double nu, double R, double D, int toe,
                           const wr_sensor_def *sensors, int ns) {
  int n = f->n;
  double c = 2.0 * (1.0 - nu * nu) / (M_PI * E * D);
  for (int i = 0; i < n; ++i) {
    double a = f->sa[i], b = f->sb[i], wi = b - a;
    for (int j = 0; j < n; ++j) {
      double cc = f->sa[j], d = f->sb[j], wj = d - cc;
      double II = g_log2(b - cc) - g_log2(a - cc) - g_log2(b - d) + g_log2(a - d);
      f->C[(size_t)i * n + j] += c * (wi * wj * log(R) - II) / (wi * wj);
    }
  }
  for (int s = 0; toe && s < ns; ++s) {
    if (!sensors[s].bottom) continue;
    double x = sensors[s].x;
    for (int j = 0; j < n; ++j) {
      double cc = f->sa[j], d = f->sb[j], wj = d - cc;
      double I = f_log1(x - cc) - f_log1(x - d);
      f->Cs[(size_t)s * n + j] += c * (wj * log(R) - I) / wj;
    }
  }
}

void wr_foundation_free(wr_foundation *f) {
  free(f->s);
  free(f->C);
  free(f->Cs);
  for (int w = 0; w < 2; ++w) {
    free(f->gws[w].cache);
    free(f->gws[w].J);
    free(f->gws[w].piv);
  }
  free(f->Cabs);
  memset(f, 0, sizeof *f);
}

wr_status wr_foundation_build(wr_model *m, wr_error *err) {
  const wr_pad_def *p = &m->def.pad;
  const wr_body_def *b = &m->def.body;
  wr_foundation *f = &m->fnd;
  int n = p->n_springs;
  double B = 2 * b->half_width;
  double depth = p->depth > 0 ? p->depth : b->depth;
  f->n = n;
  f->s = calloc((size_t)9 * (size_t)n, sizeof(double));
  if (!f->s) return wr_error_set(err, WR_ERR_NOMEM, "pad.springs", NAN, "out of memory");
  f->w = f->s + n;
  f->k = f->w + n;
  f->c = f->k + n;
  f->kt = f->c + n;
  f->ct = f->kt + n;
  f->sa = f->ct + n;
  f->sb = f->sa + n;
  f->dy = f->sb + n;
  /* node positions: cell edges of the chosen spacing, corners included */
  for (int j = 0; j < n; ++j) {
    double t = -1.0 + 2.0 * j / (n - 1), s;
    switch (p->spacing) {
    case WR_SPACING_UNIFORM: s = t; break;
    case WR_SPACING_COSINE: s = -cos(M_PI * j / (n - 1)); break;
    case WR_SPACING_POWER: s = copysign(1.0 - pow(1.0 - fabs(t), p->spacing_power), t); break;
    default: s = t; break;
    }
    if (2 * j == n - 1) s = 0.0;
    f->s[j] = s * b->half_width;
  }
  f->s[0] = -b->half_width;
  f->s[n - 1] = b->half_width;
  /* trapezoid weights */
  for (int j = 0; j < n; ++j) {
    double lo = j > 0 ? f->s[j - 1] : f->s[0];
    double hi = j + 1 < n ? f->s[j + 1] : f->s[n - 1];
    f->w[j] = 0.5 * (hi - lo);
    /* the cell of spring j (cell integration): half-way to the neighbours */
    f->sa[j] = 0.5 * (lo + f->s[j]);
    f->sb[j] = 0.5 * (f->s[j] + hi);
  }
  double kw = p->modulus * depth / p->thickness; /* [F/L^2]: force per length of base per penetration */
  f->k_total = 0;
  for (int j = 0; j < n; ++j) {
    f->k[j] = kw * f->w[j] * stiffness_factor(p, f->s[j], b->half_width);
    f->k_total += f->k[j];
  }
  double W = b->mass * (-m->gy);
  f->omega_v = sqrt(f->k_total / b->mass);
  f->d_static = W / f->k_total;
  /* the weight must leave the pad within its linear range: a static
   * penetration of its thickness or more (a 1e300 kip body: 8.5e293 in) is
   * not a Winkler pad, and overflowed the run into NaN */
  if (!(isfinite(f->d_static) && f->d_static < p->thickness && isfinite(f->omega_v) && f->omega_v > 0)) {
    free(f->s);
    memset(f, 0, sizeof *f);
    return wr_error_set(err, WR_ERR_INPUT, "pad.modulus", NAN,
                        "the weight (%g %s) presses the pad %g %s deep under its own weight, not less than its "
                        "thickness %g %s: raise pad.modulus or check the body's weight",
                        W, m->def.units.force, W / (p->modulus * depth / p->thickness * B), m->def.units.length,
                        p->thickness, m->def.units.length);
  }
  f->law = p->law;
  f->cell = p->integration == WR_INTEGRATION_CELL;
  for (int j = 0; j < n; ++j) {
    double c = 2.0 * p->damping_ratio * f->k[j] / f->omega_v;
    f->c[j] = p->law == WR_DASHPOT_HUNT_CROSSLEY
                  ? (p->hc_alpha > 0 ? p->hc_alpha * f->k[j] : c / f->d_static)
                  : c;
    f->kt[j] = p->tangential_ratio * f->k[j];
  }
  /* tangential dashpots: ratio of the horizontal (sway) mode of the body */
  double zt = p->tangential_damping_ratio >= 0 ? p->tangential_damping_ratio : p->damping_ratio;
  double omega_h = sqrt(p->tangential_ratio * f->k_total / b->mass);
  for (int j = 0; j < n; ++j) f->ct[j] = omega_h > 0 ? 2.0 * zt * f->kt[j] / omega_h : 0.0;
  f->tangential = p->tangential_ratio > 0 && p->friction > 0;
  f->mu = p->friction;
  f->tau = p->slip_time > 0 ? p->slip_time : (2 * M_PI / f->omega_v) / 20.0;
  f->off = WR_NBODY;
  f->condensed = m->def.solver.formulation == WR_FORMULATION_CONDENSED;
  f->lumped = f->condensed && m->def.solver.tangential == WR_TANGENTIAL_LUMPED;
  if (!f->condensed) f->per = f->tangential ? 3 : 1;
  else f->per = (f->tangential && !f->lumped) ? 1 : 0;
  /* a plastic pad: the yield penetration at which a spring's elastic stress
   * k_i d / (w_i depth) reaches the strength, and the set p_i as the last of
   * the spring's unknowns */
  f->depth = depth;
  f->plastic = p->plastic && p->strength > 0;
  f->tau_p = p->yield_time > 0 ? p->yield_time : (2 * M_PI / f->omega_v) / 20.0;
  for (int j = 0; j < n; ++j) f->dy[j] = p->strength * depth * f->w[j] / f->k[j];
  if (f->plastic) f->per += 1;
  f->nunk = (long)f->per * n + ((f->lumped && f->tangential) ? 1 : 0);
  f->kt_sum = f->ct_sum = 0;
  for (int j = 0; j < n; ++j) {
    f->kt_sum += f->kt[j];
    f->ct_sum += f->ct[j];
  }
  f->compliant = p->compliance_modulus > 0;
  if (f->compliant) {
    int ns = m->def.n_sensors;
    f->C = calloc((size_t)n * (size_t)n, sizeof *f->C);
    f->Cs = calloc((size_t)(ns > 0 ? ns : 1) * (size_t)n, sizeof *f->Cs);
    int wok = 1;
    for (int w = 0; w < 2; ++w) {
      f->gws[w].cache = calloc((size_t)n * 12, sizeof(double));
      f->gws[w].J = malloc((size_t)n * (size_t)n * sizeof(double));
      f->gws[w].piv = malloc((size_t)n * sizeof(int));
      wok &= f->gws[w].cache && f->gws[w].J && f->gws[w].piv;
    }
    if (!f->C || !f->Cs || !wok) return wr_error_set(err, WR_ERR_NOMEM, "pad.compliance", NAN, "out of memory");
    double et = p->compliance_modulus, nt = p->compliance_poisson;
    double ef = p->foundation_modulus > 0 ? p->foundation_modulus : et;
    double nf = p->foundation_poisson >= 0 ? p->foundation_poisson : nt;
    compliance_add(f, et, nt, B, depth, 1, m->def.sensors, ns);         /* the toe: R = the width */
    compliance_add(f, ef, nf, p->foundation_depth, depth, 0, NULL, 0); /* the foundation */
    f->crow = 0;
    f->Cabs = malloc((size_t)n * (size_t)n * sizeof *f->Cabs);
    if (!f->Cabs) return wr_error_set(err, WR_ERR_NOMEM, "pad.compliance", NAN, "out of memory");
    for (int i = 0; i < n; ++i) {
      double a = 0;
      for (int j = 0; j < n; ++j) a += (f->Cabs[(size_t)i * n + j] = fabs(f->C[(size_t)i * n + j]));
      f->crow = fmax(f->crow, a);
    }
  }
  return WR_OK;
}

wr_basepoint wr_body_point(const wr_model *m, double sx, double sy, double theta) {
  double px = sx - m->def.body.cg_x, py = sy - m->def.body.cg_y;
  double c = cos(theta), s = sin(theta);
  return (wr_basepoint){px * c - py * s, px * s + py * c};
}

/* the normal law for stiffness k and dashpot c (per spring, or per unit
 * length in a cell) and its partials in d and d' */
static double law_eval(wr_dashpot_law law, double k, double c, double d_st, double pen,
                       double pen_rate, double *d_pen, double *d_rate) {
  double val, dp, dr;
  *d_pen = *d_rate = 0.0;
  if (pen <= 0) return 0.0;
  switch (law) {
  case WR_DASHPOT_KELVIN_VOIGT:
    if (pen < d_st) { /* onset ramp: the dashpot engages over the first d_st */
      double g = pen / d_st;
      val = k * pen + c * g * pen_rate; dp = k + c * pen_rate / d_st; dr = c * g;
    } else {
      val = k * pen + c * pen_rate; dp = k; dr = c;
    }
    break;
  case WR_DASHPOT_HUNT_CROSSLEY:
    val = k * pen + c * pen * pen_rate; dp = k + c * pen_rate; dr = c * pen; break;
  case WR_DASHPOT_NONE:
  default: val = k * pen; dp = k; dr = 0; break;
  }
  if (val <= 0) return 0.0;
  *d_pen = dp;
  *d_rate = dr;
  return val;
}

double wr_foundation_normal_law(const wr_foundation *f, int i, double pen, double pen_rate,
                                double *d_pen, double *d_rate) {
  return law_eval(f->law, f->k[i], f->c[i], f->d_static, pen, pen_rate, d_pen, d_rate);
}

/* a tangential element's constants: one spring's, or the lumped base's */
typedef struct tpar {
  double kt, ct, fst, mu;
  double framp;      /* normal force over which the tracking H ramps in */
} tpar;
static tpar spring_tpar(const wr_foundation *f, int i) {
  double fst = f->k[i] * f->d_static;
  return (tpar){f->kt[i], f->ct[i], fst, f->mu, fst};
}
/* the lumped element: its static force is the weight W; H ramps in over the
 * first LUMPED_RAMP W of the total normal force (over W itself, rocking,
 * whose total normal force swings about W, would cross the ramp's end at
 * every step of the swing) */
#define LUMPED_RAMP 0.1
static tpar lumped_tpar(const wr_foundation *f) {
  double fst = f->k_total * f->d_static;
  return (tpar){f->kt_sum, f->ct_sum, fst, f->mu, LUMPED_RAMP * fst};
}

/* slip excess psi(e, f_n) and its partials */
static double slip_excess(const tpar *p, double e, double fn, double *d_e, double *d_fn) {
  *d_e = *d_fn = 0.0;
  if (!(fn > 0)) { /* lifted: the elastic part relaxes linearly to zero */
    *d_e = 1.0;
    return e;
  }
  double lim = p->mu * fn / p->kt;
  if (fabs(e) <= lim) return 0.0;
  *d_e = 1.0;
  *d_fn = -copysign(p->mu / p->kt, e);
  return copysign(fabs(e) - lim, e);
}

/* H(f_n): how far the elastic deformation follows the contact point */
static double tracking(const tpar *p, double fn, double *d_fn) {
  double h = fn / p->framp;
  if (d_fn) *d_fn = (fn > 0 && h < 1) ? 1.0 / p->framp : 0.0;
  return fn > 0 ? (h < 1 ? h : 1.0) : 0.0;
}

/* clamp(kt e + ct g X', -mu fn, mu fn) and its partials in e, X' and fn */
typedef struct tforce { double v, d_e, d_x, d_fn; } tforce;
static tforce tangential_force(const tpar *p, double e, double xd, double fn) {
  tforce t = {0, 0, 0, 0};
  if (!(fn > 0)) return t; /* no normal force, no tangential force */
  double g = fn / p->fst, cap = p->mu * fn;
  double trial = p->kt * e + p->ct * g * xd;
  if (trial > cap) {
    t.v = cap;
    t.d_fn = p->mu;
  } else if (trial < -cap) {
    t.v = -cap;
    t.d_fn = -p->mu;
  } else {
    t.v = trial;
    t.d_e = p->kt;
    t.d_x = p->ct * g;
    t.d_fn = p->ct * xd / p->fst;
  }
  return t;
}

/* one spring's kinematics, with cos/sin of theta computed once per call */
typedef struct kin {
  double c, s, xc, yc;
} kin;
static inline kin kin_of(const wr_model *m, const double *y) {
  return (kin){cos(y[Y_TH]), sin(y[Y_TH]), m->def.body.cg_x, m->def.body.cg_y};
}
static inline wr_basepoint kin_point(const kin *k, double s) {
  double px = s - k->xc, py = -k->yc;
  return (wr_basepoint){px * k->c - py * k->s, px * k->s + py * k->c};
}

/* ---- cell integration ---------------------------------------------------- */
/* Integrals over cell i (weights 1 and s - s_i) of the pressure and of its
 * partials; see the header comment. */
typedef struct cell_sums {
  double F, Q;                       /* int p, int (s - s_i) p */
  double Fd, Fdx, Fr, Frx, Fry;      /* int p_d, p_d rx, p_r, p_r rx, p_r ry */
  double Qd, Qdx, Qr, Qrx, Qry;      /* the same with the weight (s - s_i) */
  double E, D;                       /* int k' d+^2/2, int (p - k' d+) d' */
  double Fe;                         /* int k' d+ (the elastic part of F) */
} cell_sums;

/* interior root t in (0, 1) of the linear function with end values fa, fb */
static int lin_root(double fa, double fb, double *t) {
  if ((fa > 0) == (fb > 0) || fa == fb) return 0;
  *t = fa / (fa - fb);
  return *t > 0 && *t < 1;
}

/* pset: the cell's permanent set (a plastic pad; else 0) and its sink (the
 * compliance), which the bed's penetration is measured from: d(s) = -(yg +
 * ry(s)) - pset (its rate stays the body's: the dashpot spans the pad and the
 * half-planes, see the header) */
static void cell_integrate(const wr_foundation *f, const kin *k, int i, const double *y,
                           double pset, int want_jac, cell_sums *o) {
  memset(o, 0, sizeof *o);
  double yg = y[Y_YG] + pset, vy = y[Y_VY], om = y[Y_OM];
  double sa = f->sa[i], w = f->sb[i] - sa;
  wr_basepoint pa = kin_point(k, sa), pb = kin_point(k, f->sb[i]);
  double da = -(yg + pa.ry), db = -(yg + pb.ry);
  if (!(da > 0) && !(db > 0)) return; /* lifted cell */
  double ra = -(vy + om * pa.rx), rb = -(vy + om * pb.rx);
  double kp = f->k[i] / f->w[i], cp = f->c[i] / f->w[i], dst = f->d_static;
  /* piece boundaries (local t in [0, 1]): roots of the law's kink functions */
  double t[6], r;
  int nt = 0;
  t[nt++] = 0.0;
  if (lin_root(da, db, &r)) t[nt++] = r;
  if (cp > 0 && f->law == WR_DASHPOT_HUNT_CROSSLEY) {
    if (lin_root(kp + cp * ra, kp + cp * rb, &r)) t[nt++] = r;
  } else if (cp > 0 && f->law == WR_DASHPOT_KELVIN_VOIGT) {
    if (lin_root(da - dst, db - dst, &r)) t[nt++] = r;
    if (lin_root(kp + cp * ra / dst, kp + cp * rb / dst, &r)) t[nt++] = r;
    if (lin_root(kp * da + cp * ra, kp * db + cp * rb, &r)) t[nt++] = r;
  }
  for (int a = 2; a < nt; ++a) /* insertion sort of the interior roots */
    for (int b = a; b > 1 && t[b] < t[b - 1]; --b) {
      double tmp = t[b]; t[b] = t[b - 1]; t[b - 1] = tmp;
    }
  t[nt++] = 1.0;
  const double g = 0.5 / sqrt(3.0); /* 2-point Gauss abscissae: mid +- g (v - u) */
  for (int j = 0; j + 1 < nt; ++j) {
    double u = t[j], v = t[j + 1];
    if (!(v > u)) continue;
    double W = 0.5 * (v - u) * w; /* each point's weight [L] */
    for (int q = -1; q <= 1; q += 2) {
      double tg = 0.5 * (u + v) + q * g * (v - u);
      double pen = da + tg * (db - da);
      if (!(pen > 0)) continue;
      double rate = ra + tg * (rb - ra), dp, dr;
      double val = law_eval(f->law, kp, cp, dst, pen, rate, &dp, &dr);
      double ds = tg * w + sa - f->s[i];
      o->F += W * val;
      o->Q += W * ds * val;
      o->E += W * 0.5 * kp * pen * pen;
      o->D += W * (val - kp * pen) * rate;
      o->Fe += W * kp * pen;
      if (!want_jac) continue;
      double rx = pa.rx + tg * (pb.rx - pa.rx), ry = pa.ry + tg * (pb.ry - pa.ry);
      double a1 = W * dp, a2 = W * dr;
      o->Fd += a1; o->Fdx += a1 * rx;
      o->Fr += a2; o->Frx += a2 * rx; o->Fry += a2 * ry;
      a1 *= ds; a2 *= ds;
      o->Qd += a1; o->Qdx += a1 * rx;
      o->Qr += a2; o->Qrx += a2 * rx; o->Qry += a2 * ry;
    }
  }
}

/* index of the permanent set of spring i (a plastic pad): the last of its unknowns */
static inline long p_index(const wr_foundation *f, int i) {
  return f->off + (long)f->per * i + f->per - 1;
}
static inline double set_of(const wr_foundation *f, int i, const double *y) {
  return f->plastic ? y[p_index(f, i)] : 0.0;
}
static int sinks_solve(const wr_model *m, const double *y, double *g, double *dg, int cold);

/* Spring i's elastic force Fe (k' d+ over its cell, or k d+ at a point) with
 * the sink gi at the pose yb (rates 0), and -dFe/dyg, -dFe/dth (NULL: not
 * wanted) */
static double elastic_at(const wr_foundation *f, const kin *k, int i, const double *yb, double gi,
                         double *feg0, double *feg1) {
  if (f->cell) {
    /* closed form: the penetration is linear over the cell, so its positive
     * part integrates to a trapezoid or a triangle (what cell_integrate's
     * Gauss rule gives for the elastic part, at a fraction of its cost) */
    double kp = f->k[i] / f->w[i], w = f->sb[i] - f->sa[i];
    wr_basepoint pa = kin_point(k, f->sa[i]), pb = kin_point(k, f->sb[i]);
    double da = -(yb[Y_YG] + pa.ry) - gi, db = -(yb[Y_YG] + pb.ry) - gi, L, fe, rxm;
    if (da > 0 && db > 0) {
      L = w;
      fe = 0.5 * (da + db) * w;
      rxm = 0.5 * (pa.rx + pb.rx);
    } else if (da > 0 || db > 0) {
      double t = da > 0 ? da / (da - db) : db / (db - da); /* loaded fraction, from the loaded end */
      double rx0 = da > 0 ? pa.rx : pb.rx, rx1 = da > 0 ? pb.rx : pa.rx;
      L = t * w;
      fe = 0.5 * (da > 0 ? da : db) * L;
      rxm = rx0 + 0.5 * t * (rx1 - rx0);
    } else {
      L = fe = rxm = 0.0;
    }
    if (feg0) *feg0 = kp * L;
    if (feg1) *feg1 = kp * L * rxm;
    return kp * fe;
  }
  wr_basepoint bp = kin_point(k, f->s[i]);
  double pen = -(yb[Y_YG] + bp.ry) - gi;
  if (feg0) *feg0 = pen > 0 ? f->k[i] : 0.0;
  if (feg1) *feg1 = pen > 0 ? f->k[i] * bp.rx : 0.0;
  return pen > 0 ? f->k[i] * pen : 0.0;
}

/* the normal force of spring i with the set pset (body rows of y only) */
static double force_with_set(const wr_model *m, int i, const double *y, double pset,
                             double *first_moment, double *d_yg) {
  const wr_foundation *f = &m->fnd;
  kin k = kin_of(m, y);
  if (f->cell) {
    cell_sums c;
    cell_integrate(f, &k, i, y, pset, 1, &c);
    if (first_moment) *first_moment = c.Q;
    if (d_yg) *d_yg = -c.Fd;
    return c.F;
  }
  wr_basepoint bp = kin_point(&k, f->s[i]);
  double dp, dr;
  double v = wr_foundation_normal_law(f, i, -(y[Y_YG] + bp.ry) - pset, -(y[Y_VY] + y[Y_OM] * bp.rx),
                                      &dp, &dr);
  if (first_moment) *first_moment = 0.0;
  if (d_yg) *d_yg = -dp;
  return v;
}

double wr_foundation_force(const wr_model *m, int i, const double *y, double *first_moment,
                           double *d_yg) {
  const wr_foundation *f = &m->fnd;
  double gi = 0.0;
  if (f->compliant) { /* the sinks at this pose (the cache makes a repeated pose cheap) */
    double gs[f->n];
    if (!sinks_solve(m, y, gs, NULL, 0)) return NAN;
    gi = gs[i];
  }
  return force_with_set(m, i, y, set_of(f, i, y) + gi, first_moment, d_yg);
}

double wr_foundation_static_force(const wr_model *m, int i, const double *yb, double *first_moment,
                                  double *d_yg, double *pset) {
  const wr_foundation *f = &m->fnd;
  double p = 0.0;
  if (f->plastic) {
    /* monotonic loading from the rest: the node's set is its penetration beyond yield */
    double dn = -(yb[Y_YG] + wr_body_point(m, f->s[i], 0.0, yb[Y_TH]).ry);
    p = dn > f->dy[i] ? dn - f->dy[i] : 0.0;
  }
  if (pset) *pset = p;
  double v = force_with_set(m, i, yb, p, first_moment, d_yg);
  if (d_yg && p > 0) *d_yg = 0.0; /* d(yg + p)/dyg = 0 while yielded */
  return v;
}

/* The sinks at the body's pose in y (its height and rotation; the rates do not
 * enter: the half-planes carry the pad's elastic force): g = C Fe(g), Fe_i
 * decreasing in g_i, by Newton on r(g) = g - C Fe(g) with J = I + C diag(FeG0)
 * (nonsingular: C is positive definite, the diagonal >= 0), Armijo
 * backtracking on max|r|; LAPACK's LU.  The root is the minimum of the
 * convex 1/2 g^T C^-1 g + sum P_i(g_i) (P_i' = -Fe_i), so it is unique.  It
 * starts from the last pose's sinks (cached in the model, which a run owns).
 * With dg (2n): dg/dyg and dg/dth at the root, -J^-1 C FeG_q (the implicit
 * function theorem).  Returns 1 when converged (to the roundoff floor of the
 * penetration, amplified by the coupling's row sums). */
/* The sinks' residual at g: F = Fe(g), dF, dFx its partials -dFe/d(yg, th),
 * r = g - C F; returns max |r| */
static double sinks_eval(const wr_foundation *f, const kin *k, const double *yb, const double *g, double *F,
                         double *dF, double *dFx, double *r) {
  int n = f->n, one = 1;
  const double d1 = 1.0, d0 = 0.0;
  for (int i = 0; i < n; ++i) F[i] = elastic_at(f, k, i, yb, g[i], &dF[i], &dFx[i]);
  dgemv_("N", &n, &n, &d1, f->C, &n, F, &one, &d0, r, &one); /* C is symmetric */
  double rn = 0;
  for (int kk = 0; kk < n; ++kk) {
    r[kk] = g[kk] - r[kk];
    rn = fmax(rn, fabs(r[kk]));
  }
  return rn;
}

/* The LU of J = I + C diag(dF) into the workspace; 0 when singular */
static int sinks_factor(const wr_foundation *f, wr_sink_ws *ws, const double *dF) {
  int n = f->n, info;
  for (int j = 0; j < n; ++j)
    for (int kk = 0; kk < n; ++kk) ws->J[(size_t)j * n + kk] = (kk == j) + f->C[(size_t)kk * n + j] * dF[j];
  dgetrf_(&n, &n, ws->J, &n, ws->piv, &info);
  return ws->lu = info == 0;
}

static int sinks_solve(const wr_model *m, const double *y, double *g, double *dg, int cold) {
  const wr_foundation *f = &m->fnd;
  /* the workspace: the integration's (residual, Jacobian, quadrature, static
   * states), or, while the outputs are written (gsel), the outputs' own, warm
   * from the integration's sinks but never writing them: the integration does
   * not depend on the output grid */
  wr_sink_ws *ws = (wr_sink_ws *)&f->gws[f->gsel ? 1 : 0];
  const wr_sink_ws *w0 = &f->gws[0];
  int n = f->n, ok = 0;
  double *gc = ws->cache, *F = gc + n, *dF = gc + 2 * n, *r = gc + 3 * n, *gt = gc + 4 * n, *dFx = gc + 5 * n;
  double *J = ws->J; /* column-major n x n */
  int *piv = ws->piv, info, one = 1;
  const double d1 = 1.0, d0 = 0.0;
  const double yb[WR_NBODY] = {y[Y_XG], y[Y_YG], y[Y_TH], 0.0, 0.0, 0.0}; /* the pose, no rates */
  kin k = kin_of(m, yb);
  /* this pose's sinks, as solved before (in this workspace or the integration's) */
  const wr_sink_ws *src = ws->valid && ws->pose[0] == yb[Y_YG] && ws->pose[1] == yb[Y_TH] ? ws : w0;
  int same = src->valid && !cold && src->pose[0] == yb[Y_YG] && src->pose[1] == yb[Y_TH];
  for (int i = 0; i < n; ++i) g[i] = w0->valid && !cold ? src->cache[i] : 0.0;
  if (same && !dg) return 1;
  if (cold) ws->lu = 0; /* a cold solve takes no chord step on an older factorisation */
  /* F, dF, dFx, r, rn: g's; the line search's trial point's (Ft ... rt) become
   * the next iterate's when accepted */
  double *Ft = gc + 8 * n, *dFt = gc + 9 * n, *dFxt = gc + 10 * n, *rt = gc + 11 * n;
  double rn = sinks_eval(f, &k, yb, g, F, dF, dFx, r), rn_prev = INFINITY;
  for (int it = 0; it < 200; ++it) {
    double gmax = 0, dmax = 0;
    for (int i = 0; i < n; ++i) {
      gmax = fmax(gmax, fabs(g[i]));
      dmax = fmax(dmax, dF[i]);
    }
    /* the penetration -(yg + ry) - g_i is a difference of lengths of the
     * body's size: its roundoff, amplified by the coupling (the row sums of
     * |C dF|, bounded by max_k sum_j |C_kj| max dF: ~7 for concrete under the
     * 1 in grout pad, ~270 for a 100 ksi foundation), not the sink's, sets the
     * floor */
    double amp = f->crow * dmax;
    double base = 1e-15 * sqrt((double)n) * (fabs(yb[Y_YG]) + 2 * m->def.body.half_width + gmax);
    if (rn <= base * (1 + amp)) { /* near the floor: the coupling's exact row sums, max_k (|C| dF)_k */
      double *cf = gc + 7 * n;
      dgemv_("N", &n, &n, &d1, f->Cabs, &n, dF, &one, &d0, cf, &one);
      amp = 0;
      for (int kk = 0; kk < n; ++kk) amp = fmax(amp, cf[kk]);
    }
    if (rn <= base * (1 + amp)) {
      ok = 1;
      break;
    }
    /* a chord step on the last factorisation while it contracts well (the
     * poses of successive evaluations are close), else a Newton step on a
     * fresh one */
    int fresh = !ws->lu || rn > 0.1 * rn_prev;
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (fresh && !sinks_factor(f, ws, dF)) return 0;
      double *st = gc + 6 * n; /* the step (the workspace has 12 n) */
      for (int kk = 0; kk < n; ++kk) st[kk] = -r[kk];
      dgetrs_("N", &n, &one, J, &n, piv, st, &n, &info);
      double lam = 1.0;
      int accepted = 0;
      double tn = 0;
      for (int ls = 0; ls < (fresh ? 40 : 4) && !accepted; ++ls, lam *= 0.5) {
        for (int i = 0; i < n; ++i) gt[i] = g[i] + lam * st[i];
        tn = sinks_eval(f, &k, yb, gt, Ft, dFt, dFxt, rt);
        accepted = tn <= (1.0 - 1e-4 * lam) * rn;
      }
      if (accepted) {
        memcpy(F, Ft, (size_t)n * sizeof *F);
        memcpy(dF, dFt, (size_t)n * sizeof *dF);
        memcpy(dFx, dFxt, (size_t)n * sizeof *dFx);
        memcpy(r, rt, (size_t)n * sizeof *r);
        rn_prev = rn;
        rn = tn;
        break;
      }
      if (!fresh) { /* the old factorisation does not descend: refactor here */
        fresh = 1;
        continue;
      }
      /* no sufficient decrease on a fresh Newton step: at the roundoff floor, or failed */
      ok = rn <= 1e-10 * (gmax + f->d_static);
      goto out;
    }
    for (int i = 0; i < n; ++i) g[i] = gt[i];
  }
out:
  if (!ok) return 0;
  for (int i = 0; i < n; ++i) gc[i] = g[i];
  ws->valid = 1;
  ws->pose[0] = yb[Y_YG];
  ws->pose[1] = yb[Y_TH];
  if (dg) {
    /* J at the root (dF, dFx are the root's), and dg/dq = -J^-1 C FeG_q for q = yg, th */
    if (!sinks_factor(f, ws, dF)) return 0;
    const double dm1 = -1.0;
    for (int q = 0; q < 2; ++q) {
      double *d = dg + (size_t)q * n;
      dgemv_("N", &n, &n, &dm1, f->C, &n, q ? dFx : dF, &one, &d0, d, &one);
      dgetrs_("N", &n, &one, J, &n, piv, d, &n, &info);
    }
  }
  return 1;
}

double wr_foundation_static_all(const wr_model *m, const double *yb, double *fn, double *q,
                                double *g) {
  const wr_foundation *f = &m->fnd;
  double sum = 0, qi;
  double *gs = NULL;
  if (f->compliant) {
    gs = g ? g : malloc((size_t)f->n * sizeof *gs);
    if (!gs || !sinks_solve(m, yb, gs, NULL, 1)) { /* cold: a static state owes nothing to history */
      if (gs != g) free(gs);
      return NAN;
    }
  } else if (g) {
    for (int i = 0; i < f->n; ++i) g[i] = 0.0;
  }
  for (int i = 0; i < f->n; ++i) {
    double v = f->compliant ? force_with_set(m, i, yb, gs[i], &qi, NULL)
                            : wr_foundation_static_force(m, i, yb, &qi, NULL, NULL);
    if (fn) fn[i] = v;
    if (q) q[i] = qi;
    sum += v;
  }
  if (gs != g) free(gs);
  return sum;
}

void wr_foundation_set_plastic(const wr_model *m, int i, double p, double *y) {
  if (m->fnd.plastic) y[p_index(&m->fnd, i)] = p;
}

/* Spring i's normal force from the state and its partials.  The columns of
 * G and MQ are (yg, th, vy, om): G = dRn/dq = -dF/dq (Rn = f_n - F), and, for
 * a cell, MQ = the moment row's entries of -cos th Q(y) (zero for a point
 * spring). */
static const long NCOL[4] = {Y_YG, Y_TH, Y_VY, Y_OM};
typedef struct normal_eval {
  double F, Q, G[4], MQ[4];
  double QG[4]; /* -dQ/dq (a cell's first moment about its node; 0 for a point spring) */
} normal_eval;

/* gi: the compliance's sink of spring i (0 without) */
static void normal_at(const wr_foundation *f, const kin *k, int i, const double *y, double gi,
                      wr_basepoint bp, int want_jac, normal_eval *o) {
  double om = y[Y_OM], pset = set_of(f, i, y) + gi;
  if (f->cell) {
    cell_sums c;
    cell_integrate(f, k, i, y, pset, want_jac, &c);
    o->F = c.F;
    o->Q = c.Q;
    if (!want_jac) return;
    o->G[0] = c.Fd;
    o->G[1] = c.Fdx - om * c.Fry;
    o->G[2] = c.Fr;
    o->G[3] = c.Frx;
    o->MQ[0] = k->c * c.Qd;
    o->MQ[1] = k->s * c.Q + k->c * (c.Qdx - om * c.Qry);
    o->MQ[2] = k->c * c.Qr;
    o->MQ[3] = k->c * c.Qrx;
    o->QG[0] = c.Qd;
    o->QG[1] = c.Qdx - om * c.Qry;
    o->QG[2] = c.Qr;
    o->QG[3] = c.Qrx;
    return;
  }
  double pd, pr;
  double pen = -(y[Y_YG] + bp.ry) - pset;
  o->F = wr_foundation_normal_law(f, i, pen, -(y[Y_VY] + om * bp.rx), &pd, &pr);
  o->Q = 0.0;
  if (!want_jac) return;
  o->G[0] = pd;
  o->G[1] = pd * bp.rx - pr * om * bp.ry;
  o->G[2] = pr;
  o->G[3] = pr * bp.rx;
  for (int q = 0; q < 4; ++q) o->MQ[q] = o->QG[q] = 0.0;
}

/* The compliance: the sink g_i moves with the pose (dg_i/dyg = d0, dg_i/dth =
 * d1), and enters F, Q as yg does: the totals G_q + G_yg dg_i/dq for q = yg,
 * th (and so MQ, QG) */
static void sink_chain(normal_eval *o, double d0, double d1) {
  double g0 = o->G[0], m0 = o->MQ[0], q0 = o->QG[0];
  o->G[0] += g0 * d0;
  o->G[1] += g0 * d1;
  o->MQ[0] += m0 * d0;
  o->MQ[1] += m0 * d1;
  o->QG[0] += q0 * d0;
  o->QG[1] += q0 * d1;
}

double wr_foundation_fn(const wr_model *m, int i, const double *y) {
  const wr_foundation *f = &m->fnd;
  if (!f->condensed) return y[f->off + (long)f->per * i];
  return wr_foundation_force(m, i, y, NULL, NULL);
}

void wr_foundation_set_static(const wr_model *m, int i, double fn, double ft, double e, double *y) {
  const wr_foundation *f = &m->fnd;
  long r = f->off + (long)f->per * i;
  if (!f->condensed) {
    y[r] = fn;
    if (f->tangential) {
      y[r + 1] = ft;
      y[r + 2] = e;
    }
  } else if (f->tangential && !f->lumped) {
    y[r] = e;
  } else if (f->lumped) {
    y[f->off] = e;
  }
}


/* the set's rate max(0, d_i - p_i - d_y,i)/tau_p of a plastic pad's spring i,
 * the node's penetration d_i = -(yg + ry_i); *active: 1 while it flows */
static double yield_rate(const wr_foundation *f, int i, const double *y, wr_basepoint bp,
                         int *active) {
  double over = -(y[Y_YG] + bp.ry) - y[p_index(f, i)] - f->dy[i];
  if (active) *active = over > 0;
  return over > 0 ? over / f->tau_p : 0.0;
}

/* the residual of a tangential element (e at index re, its force T on the
 * body along x with the contact point's velocity xd) */
static double tangential_row(const tpar *p, double tau, double e, double ep, double xd,
                             double fn) {
  double pe, pf;
  return ep - tracking(p, fn, NULL) * xd + slip_excess(p, e, fn, &pe, &pf) / tau;
}

int wr_foundation_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  const wr_foundation *f = &m->fnd;
  kin k = kin_of(m, y);
  double om = y[Y_OM], vx = y[Y_VX];
  double sfn = 0, sft = 0, mom = 0, s1 = 0;
  int per_spring_t = f->tangential && !f->lumped;
  /* the compliance's sinks at this pose (on the stack: at most 1024 springs with it, model.c) */
  double gbuf[f->compliant ? f->n : 1];
  const double *gs = f->compliant ? gbuf : NULL;
  if (gs && !sinks_solve(m, y, gbuf, NULL, 0)) return 1; /* recoverable: IDA cuts the step */
  for (int i = 0; i < f->n; ++i) {
    long r = f->off + (long)f->per * i;
    wr_basepoint bp = kin_point(&k, f->s[i]);
    normal_eval ne;
    normal_at(f, &k, i, y, gs ? gs[i] : 0.0, bp, 0, &ne);
    double fn = f->condensed ? ne.F : y[r];
    if (!f->condensed) res[r] = fn - ne.F;
    if (f->cell) mom += k.c * ne.Q; /* (two sums, in this order: the full DAE's results of before) */
    sfn += fn;
    mom += bp.rx * fn;
    s1 += fn * f->s[i] + ne.Q;
    if (f->plastic) {
      long rp = p_index(f, i);
      res[rp] = yp[rp] - yield_rate(f, i, y, bp, NULL);
    }
    if (per_spring_t) {
      tpar tp = spring_tpar(f, i);
      long re = wr_foundation_e_index(f, i);
      double e = y[re], xd = vx - om * bp.ry;
      double T = tangential_force(&tp, e, xd, fn).v;
      double ft = f->condensed ? -T : y[r + 1];
      if (!f->condensed) res[r + 1] = ft + T;
      res[re] = tangential_row(&tp, f->tau, e, yp[re], xd, fn);
      sft += ft;
      mom -= bp.ry * ft;
    }
  }
  if (f->lumped && f->tangential) {
    /* at the centre of pressure s_c = sum (F_i s_i + Q_i) / sum F_i */
    tpar tp = lumped_tpar(f);
    long re = wr_foundation_e_index(f, 0);
    wr_basepoint b0 = kin_point(&k, sfn > 0 ? s1 / sfn : 0.0);
    double e = y[re], xd = vx - om * b0.ry;
    double ft = -tangential_force(&tp, e, xd, sfn).v;
    res[re] = tangential_row(&tp, f->tau, e, yp[re], xd, sfn);
    sft += ft;
    mom -= b0.ry * ft;
  }
  res[Y_VX] -= sft;
  res[Y_VY] -= sfn;
  res[Y_OM] -= mom;
  return 0;
}

/* Jacobian of a condensed tangential element: its force T(e, X', F) enters
 * R3 (+T) and R5 (-ry T); F depends on the state through dF/dq = -G[q].  The
 * row of e: Re = e' - H(F) X' + psi(e, F)/tau. */
static void condensed_tangential_jac(wr_emitter *e, double cj, const tpar *p, double tau,
                                     long re, double ev, double xd, double fn, const double *G,
                                     long pcol, wr_basepoint bp, double om, double *th_entry) {
  double dH, H = tracking(p, fn, &dH), pe, pf;
  (void)slip_excess(p, ev, fn, &pe, &pf);
  tforce t = tangential_force(p, ev, xd, fn);
  /* dT/dq: e, vx, om, th directly; the normal force's path for every q */
  wr_emit(e, Y_VX, re, t.d_e);
  wr_emit(e, Y_VX, Y_VX, t.d_x);
  wr_emit(e, Y_VX, Y_OM, -t.d_x * bp.ry);
  wr_emit(e, Y_VX, Y_TH, -t.d_x * om * bp.rx);
  wr_emit(e, Y_OM, re, -bp.ry * t.d_e);
  wr_emit(e, Y_OM, Y_VX, -bp.ry * t.d_x);
  wr_emit(e, Y_OM, Y_OM, bp.ry * t.d_x * bp.ry);
  *th_entry += bp.ry * t.d_x * om * bp.rx - bp.rx * t.v;
  double a = pf / tau - dH * xd;
  for (int q = 0; q < 4; ++q) {
    wr_emit(e, Y_VX, NCOL[q], -t.d_fn * G[q]);
    wr_emit(e, Y_OM, NCOL[q], bp.ry * t.d_fn * G[q]);
    wr_emit(e, re, NCOL[q], -a * G[q]);
  }
  if (pcol >= 0) { /* a plastic pad's set moves F as yg does */
    wr_emit(e, Y_VX, pcol, -t.d_fn * G[0]);
    wr_emit(e, Y_OM, pcol, bp.ry * t.d_fn * G[0]);
    wr_emit(e, re, pcol, -a * G[0]);
  }
  wr_emit(e, re, re, cj + pe / tau);
  wr_emit(e, re, Y_VX, -H);
  wr_emit(e, re, Y_OM, H * bp.ry);
  wr_emit(e, re, Y_TH, H * om * bp.rx);
}

/* Jacobian of the lumped element at the centre of pressure s_c = S/F
 * (S = sum F_i s_i + Q_i, F = sum F_i; dF/dq = -sG_q, dS/dq = -sSG_q):
 *   ds_c/dq = -(sSG_q - s_c sG_q) / F
 *   X' = vx - om ry_c,  dry_c/dq = sin th ds_c/dq (+ rx_c for th)
 *   dX'/dq = [vx] - [om] ry_c - om dry_c/dq
 *   R3 += T: dT/dq = t_e [e] + t_x dX'/dq + t_F dF/dq
 *   R5 -= ry_c T: -ry_c dT/dq - T dry_c/dq
 *   Re = e' - H(F) X' + psi(e, F)/tau: [e](cj + psi_e/tau) - H dX'/dq
 *        + (psi_F/tau - X' dH/dF) dF/dq */
static void lumped_jac(const wr_foundation *f, const kin *k, double cj, const double *y, double F,
                       double S, const double *sG, const double *sSG, wr_emitter *e) {
  tpar tp = lumped_tpar(f);
  long re = wr_foundation_e_index(f, 0);
  double sc = F > 0 ? S / F : 0.0, om = y[Y_OM], ev = y[re];
  wr_basepoint bc = kin_point(k, sc);
  double xd = y[Y_VX] - om * bc.ry;
  double dH, H = tracking(&tp, F, &dH), pe, pf;
  (void)slip_excess(&tp, ev, F, &pe, &pf);
  tforce t = tangential_force(&tp, ev, xd, F);
  double a = pf / f->tau - dH * xd;
  /* the state columns q = (yg, th, vy, om), then vx and e */
  for (int q = 0; q < 4; ++q) {
    double dsc = F > 0 ? -(sSG[q] - sc * sG[q]) / F : 0.0;
    double dry = k->s * dsc + (NCOL[q] == Y_TH ? bc.rx : 0.0);
    double dxd = -om * dry - (NCOL[q] == Y_OM ? bc.ry : 0.0);
    double dF = -sG[q];
    double dT = t.d_x * dxd + t.d_fn * dF;
    wr_emit(e, Y_VX, NCOL[q], dT);
    wr_emit(e, Y_OM, NCOL[q], -bc.ry * dT - t.v * dry);
    wr_emit(e, re, NCOL[q], -H * dxd + a * dF);
  }
  wr_emit(e, Y_VX, Y_VX, t.d_x);
  wr_emit(e, Y_OM, Y_VX, -bc.ry * t.d_x);
  wr_emit(e, re, Y_VX, -H);
  wr_emit(e, Y_VX, re, t.d_e);
  wr_emit(e, Y_OM, re, -bc.ry * t.d_e);
  wr_emit(e, re, re, cj + pe / f->tau);
}

double wr_foundation_lumped_point(const wr_model *m, const double *y) {
  const wr_foundation *f = &m->fnd;
  double F = 0, S = 0, q;
  for (int i = 0; i < f->n; ++i) {
    double fi = wr_foundation_force(m, i, y, &q, NULL);
    F += fi;
    S += fi * f->s[i] + q;
  }
  return F > 0 ? S / F : 0.0;
}

void wr_foundation_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                            wr_emitter *e) {
  const wr_foundation *f = &m->fnd;
  (void)yp;
  kin k = kin_of(m, y);
  double om = y[Y_OM], vx = y[Y_VX];
  int per_spring_t = f->tangential && !f->lumped;
  double sfn = 0, sG[4] = {0, 0, 0, 0}, s1 = 0, sSG[4] = {0, 0, 0, 0};
  /* the compliance: the sinks at this pose and their derivatives dg/d(yg, th),
   * on the stack (at most 1024 springs with it, model.c); if they do not
   * converge the entries lack the chain (IDA's Newton then cuts the step) */
  double gbuf[f->compliant ? 3 * f->n : 1];
  double *gs = f->compliant ? gbuf : NULL, *dg = gs ? gs + f->n : NULL;
  if (gs && !sinks_solve(m, y, gs, dg, 0))
    for (int i = 0; i < 3 * f->n; ++i) gbuf[i] = 0.0;
  for (int i = 0; i < f->n; ++i) {
    long r = f->off + (long)f->per * i;
    wr_basepoint bp = kin_point(&k, f->s[i]);
    normal_eval ne;
    normal_at(f, &k, i, y, gs ? gs[i] : 0.0, bp, 1, &ne);
    if (gs) sink_chain(&ne, dg[i], dg[f->n + i]);
    double fn = f->condensed ? ne.F : y[r];
    double th_entry = bp.ry * fn;
    /* a plastic pad: the set p_i enters F and Q exactly as yg does (d - p_i =
     * -(yg + p_i + ry)), so its column repeats the yg column of this cell's
     * force; its own row Rp = p' - max(0, d_i - p_i - d_y)/tau_p */
    long pc = f->plastic ? p_index(f, i) : -1;
    if (!f->condensed) {
      wr_emit(e, r, r, 1.0);
      for (int q = 0; q < 4; ++q) wr_emit(e, r, NCOL[q], ne.G[q]);
      if (pc >= 0) wr_emit(e, r, pc, ne.G[0]);
      wr_emit(e, Y_VY, r, -1.0);
      wr_emit(e, Y_OM, r, -bp.rx);
    } else {
      /* R4 -= F, R5 -= rx F: the normal force's partials straight into the body rows */
      for (int q = 0; q < 4; ++q) {
        wr_emit(e, Y_VY, NCOL[q], ne.G[q]);
        wr_emit(e, Y_OM, NCOL[q], bp.rx * ne.G[q]);
      }
      if (pc >= 0) {
        wr_emit(e, Y_VY, pc, ne.G[0]);
        wr_emit(e, Y_OM, pc, bp.rx * ne.G[0]);
      }
    }
    if (f->cell) {
      /* the cell's moment about its node, cos th Q(y), in the moment row */
      wr_emit(e, Y_OM, Y_YG, ne.MQ[0]);
      wr_emit(e, Y_OM, Y_VY, ne.MQ[2]);
      wr_emit(e, Y_OM, Y_OM, ne.MQ[3]);
      if (pc >= 0) wr_emit(e, Y_OM, pc, ne.MQ[0]);
      th_entry += ne.MQ[1];
    }
    if (pc >= 0) {
      int act;
      (void)yield_rate(f, i, y, bp, &act);
      double h = act ? 1.0 / f->tau_p : 0.0;
      wr_emit(e, pc, pc, cj + h);
      wr_emit(e, pc, Y_YG, h);
      wr_emit(e, pc, Y_TH, h * bp.rx);
    }
    sfn += fn;
    s1 += fn * f->s[i] + ne.Q;
    for (int q = 0; q < 4; ++q) {
      sG[q] += ne.G[q];
      sSG[q] += f->s[i] * ne.G[q] + ne.QG[q];
    }
    if (per_spring_t && f->condensed) {
      tpar tp = spring_tpar(f, i);
      long re = wr_foundation_e_index(f, i);
      condensed_tangential_jac(e, cj, &tp, f->tau, re, y[re], vx - om * bp.ry, fn, ne.G, pc, bp, om,
                               &th_entry);
    } else if (per_spring_t) {
      tpar tp = spring_tpar(f, i);
      double ft = y[r + 1], ev = y[r + 2], pe, pf, xd = vx - om * bp.ry;
      double dH, H = tracking(&tp, fn, &dH);
      (void)slip_excess(&tp, ev, fn, &pe, &pf);
      tforce t = tangential_force(&tp, ev, xd, fn);
      wr_emit(e, r + 1, r + 1, 1.0);
      wr_emit(e, r + 1, r + 2, t.d_e);
      wr_emit(e, r + 1, r, t.d_fn);
      wr_emit(e, r + 1, Y_VX, t.d_x);
      wr_emit(e, r + 1, Y_OM, -t.d_x * bp.ry);
      wr_emit(e, r + 1, Y_TH, -t.d_x * om * bp.rx);
      wr_emit(e, r + 2, r + 2, cj + pe / f->tau);
      wr_emit(e, r + 2, Y_VX, -H);
      wr_emit(e, r + 2, Y_OM, H * bp.ry);
      wr_emit(e, r + 2, Y_TH, H * om * bp.rx);
      wr_emit(e, r + 2, r, pf / f->tau - dH * xd);
      wr_emit(e, Y_VX, r + 1, -1.0);
      wr_emit(e, Y_OM, r + 1, bp.ry);
      th_entry += bp.rx * ft;
    }
    wr_emit(e, Y_OM, Y_TH, th_entry);
  }
  if (f->lumped && f->tangential) lumped_jac(f, &k, cj, y, sfn, s1, sG, sSG, e);
}

void wr_foundation_energy_eval(const wr_model *m, const double *y, const double *yp,
                               wr_foundation_energy *out) {
  const wr_foundation *f = &m->fnd;
  memset(out, 0, sizeof *out);
  kin k = kin_of(m, y);
  double fs = 0, vx = y[Y_VX], om = y[Y_OM];
  int per_spring_t = f->tangential && !f->lumped;
  /* vector from the CG to the base centre, to take moments about it */
  wr_basepoint c0 = kin_point(&k, 0.0);
  double gbuf[f->compliant ? f->n : 1];
  if (f->compliant && !sinks_solve(m, y, gbuf, NULL, 0)) { /* (the run's own residual converged them here) */
    out->spring_n = out->fv = out->cop = out->power_pad = out->power_friction = NAN;
    return;
  }
  for (int i = 0; i < f->n; ++i) {
    long r = f->off + (long)f->per * i;
    wr_basepoint bp = kin_point(&k, f->s[i]);
    double pset = set_of(f, i, y), gs = f->compliant ? gbuf[i] : 0.0;
    double pen = -(y[Y_YG] + bp.ry) - pset - gs, rate = -(y[Y_VY] + om * bp.rx);
    double pp = pen > 0 ? pen : 0.0, q = 0.0, fn, fel;
    if (f->cell) {
      cell_sums c;
      cell_integrate(f, &k, i, y, pset + gs, 0, &c);
      q = c.Q;
      fn = f->condensed ? c.F : y[r];
      fel = c.Fe;
      out->spring_n += c.E;
      out->power_pad += c.D;
      /* the contact stress: the pressure at the cell's edges, where the
       * elastic part (linear in s) peaks; with a plastic pad at the nodes
       * instead: the set is uniform over a cell, so a yielded cell's edges
       * (and a neighbour's edge next to it) read up to k' sin th w/2 above
       * the node, an artefact of the discretisation (the resultant is
       * second-order accurate: the halves cancel), while the node is where
       * the flow rule holds the stress at the strength */
      double kp = f->k[i] / f->w[i], cp = f->c[i] / f->w[i], dd, dr;
      const double at[2] = {f->sa[i], f->sb[i]};
      const double at_node[1] = {f->s[i]};
      const double *pts = f->plastic ? at_node : at;
      for (int j = 0; j < (f->plastic ? 1 : 2); ++j) {
        wr_basepoint pq = kin_point(&k, pts[j]);
        double v = law_eval(f->law, kp, cp, f->d_static, -(y[Y_YG] + pq.ry) - pset - gs,
                            -(y[Y_VY] + om * pq.rx), &dd, &dr);
        out->peak_stress = fmax(out->peak_stress, v / f->depth);
      }
    } else {
      double pd, pr;
      fn = f->condensed ? wr_foundation_normal_law(f, i, pen, rate, &pd, &pr) : y[r];
      fel = f->k[i] * pp;
      out->spring_n += 0.5 * f->k[i] * pp * pp;
      out->power_pad += (fn - f->k[i] * pp) * rate;
      out->peak_stress = fmax(out->peak_stress, fn / (f->w[i] * f->depth));
    }
    if (f->plastic) {
      /* the yielding's power F_el,i p_i' (d/dt of the stored int k'(d - p)+^2/2
       * is int k'(d - p)+ d' - F_el p') */
      out->power_plastic += fel * yield_rate(f, i, y, bp, NULL);
      out->max_set = fmax(out->max_set, pset);
    }
    /* the half-planes' stored energy 1/2 Fe^T C Fe = 1/2 sum Fe_i g_i (g = C Fe) */
    out->spring_n += 0.5 * fel * gs;
    out->fv += fn;
    fs += fn * f->s[i] + q;
    double ft = 0;
    if (per_spring_t) {
      tpar tp = spring_tpar(f, i);
      long re = wr_foundation_e_index(f, i);
      double ev = y[re], xd = vx - om * bp.ry;
      ft = f->condensed ? -tangential_force(&tp, ev, xd, fn).v : y[r + 1];
      out->spring_t += 0.5 * f->kt[i] * ev * ev;
      out->power_friction += -ft * xd - f->kt[i] * ev * yp[re];
      out->fh += ft;
    }
    double dx = bp.rx - c0.rx, dy = bp.ry - c0.ry;
    out->moment_base += dx * fn + k.c * q - dy * ft;
  }
  if (f->lumped && f->tangential) {
    /* the lumped element acts at the centre of pressure */
    tpar tp = lumped_tpar(f);
    long re = wr_foundation_e_index(f, 0);
    wr_basepoint bc = kin_point(&k, out->fv > 0 ? fs / out->fv : 0.0);
    double ev = y[re], xd = vx - om * bc.ry;
    double ft = -tangential_force(&tp, ev, xd, out->fv).v;
    out->spring_t += 0.5 * f->kt_sum * ev * ev;
    out->power_friction += -ft * xd - f->kt_sum * ev * yp[re];
    out->fh += ft;
    out->moment_base -= (bc.ry - c0.ry) * ft;
  }
  out->cop = out->fv > 0 ? fs / out->fv : NAN;
}

double wr_foundation_sensor_field(const wr_model *m, int j, const double *y) {
  const wr_foundation *f = &m->fnd;
  if (!f->compliant || !m->def.sensors[j].bottom) return 0.0;
  kin k = kin_of(m, y);
  const double *Cs = f->Cs + (size_t)j * f->n;
  double gs[f->n], w = 0;
  if (!sinks_solve(m, y, gs, NULL, 0)) return NAN;
  for (int i = 0; i < f->n; ++i)
    w += Cs[i] * elastic_at(f, &k, i, y, gs[i], NULL, NULL); /* the toe carries the pad's elastic force */
  return w;
}

double wr_foundation_contact_length(const wr_model *m, const double *y) {
  const wr_foundation *f = &m->fnd;
  kin k = kin_of(m, y);
  double len = 0, gs[f->compliant ? f->n : 1];
  if (f->compliant && !sinks_solve(m, y, gs, NULL, 0)) return NAN;
  for (int i = 0; i < f->n; ++i) {
    /* the pad's compression u(s) = -(yg + ry(s)) - g_i is linear over the cell */
    double off = set_of(f, i, y) + (f->compliant ? gs[i] : 0.0);
    double ua = -(y[Y_YG] + kin_point(&k, f->sa[i]).ry) - off, ub = -(y[Y_YG] + kin_point(&k, f->sb[i]).ry) - off;
    double w = f->sb[i] - f->sa[i];
    if (ua > 0 && ub > 0) len += w;
    else if (ua > 0 || ub > 0) len += w * (ua > 0 ? ua : ub) / fabs(ua - ub);
  }
  return len;
}
