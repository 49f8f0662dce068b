/* Dissipation while falling: the MFRM's continuous dissipation (thesis
 * Eq 3-24, docs/rigid-models.md) as a rotational dashpot on the body,
 * acting while it falls toward the upright (theta theta_dot < 0) and not
 * while it rises (the MFRM with r' = 0):
 *   M_d = -c g(theta, om) om,   g = (1 - tanh(theta sgn(om) / theta_s)) / 2
 * g -> 1 falling, -> 0 rising, 1/2 at theta = 0.  A sharp gate would jump
 * the moment at every impact (theta through 0 with om != 0); tanh spreads the
 * switch over |theta| ~ theta_s.  At om = 0 g jumps between its two values,
 * but M_d carries om and is continuous there (Lipschitz, as the rigid
 * MFRM's own switch, which CVODE restarts at).
 * Default theta_s: the pad's uplift rotation theta_u = 2W/(k_w B^2)
 * (k_w B = sum k_i): below it the base is in full contact and the body does
 * not rock on a corner, so "falling toward the upright" has no meaning there;
 * as the pad stiffens theta_u -> 0 and the gate becomes the rigid MFRM's
 * sign test.  System 1 on grout: 4.3e-7 rad.
 * Row (the body's rotation row holds I om' - moments):
 *   R5 += c g om
 * Jacobian: R5: om c g (the branch of sgn(om), sgn(0) = +1);
 *           th c om dg/dth = -c |om| sech^2(z) / (2 theta_s),  z = theta sgn(om)/theta_s
 * Energy: dissipation rate c g om^2 >= 0 (quadrature D_falling). */
#include <math.h>

#include "dae.h"

wr_status wr_falling_build(wr_model *m, wr_error *err) {
  const wr_body_def *b = &m->def.body;
  m->fall.c = b->falling_damping;
  double W = -b->mass * m->gy, B = 2 * b->half_width;
  double theta_u = m->fnd.k_total > 0 ? 2 * W / (m->fnd.k_total * B) : 0.0;
  m->fall.theta_s = b->falling_gate > 0 ? b->falling_gate : theta_u;
  if (m->fall.c > 0 && !(m->fall.theta_s > 0))
    return wr_error_set(err, WR_ERR_INPUT, "body.falling_gate", NAN,
                        "the falling gate needs a positive width (got %g)", m->fall.theta_s);
  return WR_OK;
}

double wr_falling_gate(const wr_model *m, double theta, double om) {
  double sg = om >= 0 ? 1.0 : -1.0;
  return 0.5 * (1.0 - tanh(theta * sg / m->fall.theta_s));
}

void wr_falling_residual(const wr_model *m, const double *y, double *res) {
  if (!(m->fall.c > 0)) return;
  double om = y[Y_OM];
  res[Y_OM] += m->fall.c * wr_falling_gate(m, y[Y_TH], om) * om;
}

void wr_falling_jacobian(const wr_model *m, const double *y, wr_emitter *e) {
  if (!(m->fall.c > 0)) return;
  double om = y[Y_OM], th = y[Y_TH], c = m->fall.c, ts = m->fall.theta_s;
  double sg = om >= 0 ? 1.0 : -1.0, t = tanh(th * sg / ts);
  wr_emit(e, Y_OM, Y_OM, c * 0.5 * (1.0 - t));
  wr_emit(e, Y_OM, Y_TH, -c * fabs(om) * (1.0 - t * t) / (2 * ts));
}

double wr_falling_power(const wr_model *m, const double *y) {
  if (!(m->fall.c > 0)) return 0.0;
  double om = y[Y_OM];
  return m->fall.c * wr_falling_gate(m, y[Y_TH], om) * om * om;
}
