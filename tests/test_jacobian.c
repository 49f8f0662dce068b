/* The analytic sparse Jacobian dF/dy + cj dF/dy' against central difference
 * quotients of the residual, at states that exercise every branch: springs in
 * and out of contact, Kelvin-Voigt and Hunt-Crossley laws active and clamped,
 * tangential springs sticking and slipping, for point springs and for cell
 * integrals (with cells partially loaded: the zero crossing of the
 * penetration, or of a law's clip, inside the cell). Independent answer: the
 * difference quotient of the residual function itself. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "common.h"
#include "dae.h"
#include "jacobian_check.h"

int main(void) {
  const char *law_name[] = {"none", "kelvin-voigt", "hunt-crossley"};
  const char *integ_name[] = {"point", "cell"};
  /* formulations: full (f_n, f_t unknowns), condensed with a tangential
   * element per spring, condensed with one lumped element (docs/condensed.md) */
  const char *form_name[] = {"full", "condensed", "condensed-lumped"};
  for (int form = 0; form <= 2; ++form)
  for (int integ = 0; integ <= 1; ++integ)
  for (int law = 0; law <= 2; ++law) {
    for (int tang = 0; tang <= 1; ++tang) {
      if (form == 2 && !tang) continue; /* the same as condensed without tangential springs */
      wr_model_def d = system1_def(0.01, 12);
      d.solver.formulation = form ? WR_FORMULATION_CONDENSED : WR_FORMULATION_FULL;
      d.solver.tangential = form == 2 ? WR_TANGENTIAL_LUMPED : WR_TANGENTIAL_SPRINGS;
      d.pad.integration = (wr_pad_integration)integ;
      d.pad.law = (wr_dashpot_law)law;
      d.pad.damping_ratio = 0.1;
      d.pad.tangential_ratio = tang ? 0.4 : 0.0;
      wr_model *m;
      wr_error err;
      if (wr_model_create(&d, &m, &err) != WR_OK) { printf("create: %s\n", err.message); return 1; }
      double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
      wr_static_solution sol;
      wr_static_initial(m, 0.01, y, yp, &sol, &err);
      /* a moving state: rocking back with some bounce and sliding, so that
       * some springs are clamped (separating fast) and some slip */
      perturb_state(m, y, yp);
      if (integ && law != WR_DASHPOT_NONE) {
        /* put the dashpot's clip (d' = -k'/h' = -d_st omega_v/(2 zeta), the
         * same rate for both laws' onset) in the middle of the contact zone,
         * with a steep d'(s) so that its root lies inside one cell */
        double a = 0;
        for (int i = 0; i < m->fnd.n; ++i)
          if (-(y[Y_YG] + wr_body_point(m, m->fnd.sb[i], 0.0, y[Y_TH]).ry) > 0) a = m->fnd.sb[i] + d.body.half_width;
        double s_mid = -d.body.half_width + 0.5 * a;
        double r_clip = -m->fnd.d_static * m->fnd.omega_v / (2 * d.pad.damping_ratio);
        y[Y_OM] = -0.3;
        y[Y_VY] = -r_clip - y[Y_OM] * wr_body_point(m, s_mid, 0.0, y[Y_TH]).rx;
        int clip_inside = 0;
        for (int i = 0; i < m->fnd.n; ++i) {
          double ra = -(y[Y_VY] + y[Y_OM] * wr_body_point(m, m->fnd.sa[i], 0.0, y[Y_TH]).rx);
          double rb = -(y[Y_VY] + y[Y_OM] * wr_body_point(m, m->fnd.sb[i], 0.0, y[Y_TH]).rx);
          double da = -(y[Y_YG] + wr_body_point(m, m->fnd.sa[i], 0.0, y[Y_TH]).ry);
          clip_inside += da > 0 && (ra > r_clip) != (rb > r_clip);
        }
        printf("     %d loaded cell(s) with the dashpot clip inside\n", clip_inside);
        CHECK_TRUE(clip_inside >= 1, "the state has a cell clipped in part");
      }
      /* which branches does this state exercise? (lifted, sticking, slipping) */
      int lifted = 0, stick = 0, slip = 0;
      for (int i = 0; i < m->fnd.n; ++i) {
        long r = m->fnd.off + (long)m->fnd.per * i;
        double fn = wr_foundation_fn(m, i, y);
        double ev = tang && !m->fnd.lumped ? y[r + (m->fnd.condensed ? 0 : 2)] : 0.0;
        if (!(fn > 0)) ++lifted;
        else if (tang && !m->fnd.lumped && m->fnd.kt[i] * fabs(ev) > m->fnd.mu * fn) ++slip;
        else ++stick;
      }
      /* (the cell states above are set for the dashpot's clip instead) */
      if (!(integ && law != WR_DASHPOT_NONE))
        CHECK_TRUE(lifted >= 1 && stick >= 1 && (slip >= 1 || !tang || m->fnd.lumped),
                 "the state has lifted, sticking and (per-spring tangential) slipping springs");
      printf("     state: %d lifted, %d loaded within the slip limit, %d beyond it\n", lifted, stick, slip);
      if (integ) {
        /* cells whose penetration or law changes branch inside the cell */
        int partial = 0;
        for (int i = 0; i < m->fnd.n; ++i) {
          double da = -(y[Y_YG] + wr_body_point(m, m->fnd.sa[i], 0.0, y[Y_TH]).ry);
          double db = -(y[Y_YG] + wr_body_point(m, m->fnd.sb[i], 0.0, y[Y_TH]).ry);
          partial += (da > 0) != (db > 0);
        }
        printf("     %d cell(s) partly in contact\n", partial);
        CHECK_TRUE(partial >= 1, "the state has a partly loaded cell");
      }
      double scale, err_rel = max_jac_error(m, y, yp, 1e3, &scale);
      char what[96];
      snprintf(what, sizeof what, "Jacobian vs difference quotient (%s, %s, %s, tangential %d)",
               form_name[form], integ_name[integ], law_name[law], tang);
      /* central differences with h ~ 1e-7 relative: truncation + roundoff ~1e-6 */
      CHECK_NEAR(err_rel, 0.0, 1e-5, what);
      if (m->fnd.lumped) {
        /* the lumped element on its Coulomb cap (slipping) as well */
        double sfn = 0;
        for (int i = 0; i < m->fnd.n; ++i) sfn += wr_foundation_fn(m, i, y);
        y[m->fnd.off] = -3.0 * m->fnd.mu * sfn / m->fnd.kt_sum;
        err_rel = max_jac_error(m, y, yp, 1e3, &scale);
        snprintf(what, sizeof what, "Jacobian vs difference quotient (%s, %s, %s, on the cap)",
                 form_name[form], integ_name[integ], law_name[law]);
        CHECK_NEAR(err_rel, 0.0, 1e-5, what);
      }
      free(y); free(yp);
      wr_model_destroy(m);
    }
  }
  /* kind 0, a plastic pad (pad.plastic, docs/pad-strength.md): released from
   * 3% (the corner yielded by the jack), moving, with the sets moved off the
   * flow rule's kink so that some springs flow (d - p - d_y > 0) and some are
   * elastic with a set (loaded or lifted): the set's own row and its column in
   * the force rows (it enters F and Q as yg does).
   * kind 1, the toe's and the foundation's compliance (pad.compliance,
   * docs/compliance.md): the sinks g(yg, th) solved inside every evaluation,
   * coupled to all the springs' elastic forces through the dense Flamant
   * matrix, their derivatives carried into the yg and theta columns; from 1%,
   * moving slowly (no dashpot clipped), springs loaded and lifted. */
  const char *kind_name[] = {"plastic pad", "compliance"};
  for (int kind = 0; kind <= 1; ++kind)
  for (int form = 0; form <= 1; ++form)
  for (int integ = 0; integ <= 1; ++integ)
  for (int law = 1; law <= 2; ++law) {
    if (kind && integ == WR_INTEGRATION_POINT) continue; /* the compliance needs cells (model.c) */
    double th0 = kind ? 0.01 : 0.03;
    wr_model_def d = system1_def(th0, kind ? 16 : 24);
    d.solver.formulation = form ? WR_FORMULATION_CONDENSED : WR_FORMULATION_FULL;
    d.pad.integration = (wr_pad_integration)integ;
    d.pad.law = (wr_dashpot_law)law;
    d.pad.damping_ratio = 0.1;
    if (kind) {
      d.pad.compliance_modulus = 3825.0;
      d.pad.foundation_depth = 24.0;
    } else {
      d.pad.strength = 6.0;
      d.pad.plastic = 1;
    }
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("create: %s\n", err.message); return 1; }
    double *y = calloc((size_t)m->neq, sizeof *y), *yp = calloc((size_t)m->neq, sizeof *yp);
    wr_static_solution sol;
    char what[112];
    snprintf(what, sizeof what, "%s: static state at %g%%", kind_name[kind], 100 * th0);
    CHECK_TRUE(wr_static_initial(m, th0, y, yp, &sol, &err) == WR_OK, what);
    perturb_state(m, y, yp);
    if (kind) { /* slow rates (no dashpot clipped: G != 0 in every compressed spring, full or condensed) */
      y[Y_OM] = -0.01; y[Y_VY] = 0.0015; y[Y_VX] = 0.02;
    }
    int n1 = 0, n2 = 0;
    for (int i = 0; i < m->fnd.n; ++i) {
      double dn = -(y[Y_YG] + wr_body_point(m, m->fnd.s[i], 0.0, y[Y_TH]).ry);
      if (kind) {
        if (wr_foundation_force(m, i, y, NULL, NULL) > 0) ++n1; /* loaded (the sinks solved at this pose) */
        else ++n2;
        continue;
      }
      long rp = m->fnd.off + (long)m->fnd.per * i + m->fnd.per - 1;
      double over = dn - m->fnd.dy[i];
      if (over > 0) {
        /* flowing (set 0.6 of the excess) or elastic with a set past it (1.5) */
        y[rp] = (i % 2 ? 0.6 : 1.5) * over;
        yp[rp] = 0.01;
        n1 += i % 2;
        n2 += !(i % 2);
      }
    }
    printf(kind ? "     compliance: %d spring(s) with the pad compressed, %d lifted\n"
                : "     plastic pad: %d spring(s) flowing, %d with a set and elastic\n", n1, n2);
    CHECK_TRUE(n1 >= 1 && n2 >= 1, kind ? "compliance: the state has compressed and lifted springs"
                                        : "plastic pad: the state has flowing and elastic sets");
    double scale, err_rel = max_jac_error(m, y, yp, 1e3, &scale);
    snprintf(what, sizeof what, "Jacobian vs difference quotient (%s, %s, %s, %s)", kind_name[kind],
             form_name[form], integ_name[integ], law_name[law]);
    CHECK_NEAR(err_rel, 0.0, 1e-5, what);
    if (kind) {
      /* the body rows at their own scale: the sinks' chain (dg/dq) enters
       * their yg and theta entries */
      err_rel = jac_error(m, y, yp, 1e3, &scale, 0);
      snprintf(what, sizeof what, "Jacobian vs difference quotient, row-scaled (%s, %s, %s)", form_name[form],
               integ_name[integ], law_name[law]);
      CHECK_NEAR(err_rel, 0.0, 1e-5, what);
    }
    free(y); free(yp);
    wr_model_destroy(m);
  }
  /* Pattern: the arrow structure has O(N) non-zeros (the cost of a KLU
   * factorisation with AMD is O(N) for it). */
  for (int form = 0; form <= 1; ++form) {
    long nnz[2];
    int ns[2] = {64, 4096};
    for (int k = 0; k < 2; ++k) {
      wr_model_def d = system1_def(0.03, ns[k]);
      d.solver.formulation = form ? WR_FORMULATION_CONDENSED : WR_FORMULATION_FULL;
      wr_model *m; wr_error err;
      wr_model_create(&d, &m, &err);
      nnz[k] = m->nnz;
      wr_model_destroy(m);
    }
    /* full, per spring: Rn 5 + Rt 6 + Re 5 + body rows (R3,R4,R5: 4) = 20 entries;
     * condensed: Re 6 (e, vx, and yg, th, vy, om through F) + R3, R5 on e = 8
     * (the forces' partials fall in the dense body block) */
    CHECK_NEAR((double)(nnz[1] - nnz[0]) / (4096 - 64), form ? 8.0 : 20.0, 1e-9,
               form ? "non-zeros per spring (condensed)" : "non-zeros per spring (full)");
  }
  CHECK_DONE();
}
