/* The rigid body: definitions, derived properties and its DAE rows.
 *
 * Unknowns: CG position (xg, yg) in the foundation frame, rotation theta
 * (counter-clockwise positive: theta > 0 lifts the +x side and rocks on the
 * -x corner), and their rates (vx, vy, om).  Rows (forces from the elements,
 * e.g. the pad, are added by those elements):
 *   R0 = xg' - vx                R1 = yg' - vy            R2 = theta' - om
 *   R3 = M vx' - M gx + a M vx   R4 = M vy' - M gy + a M vy
 *   R5 = I om' + a I om          (a = Rayleigh ALPHA, mass-proportional)
 * Jacobian (dR/dy + cj dR/dy'): R0: xg cj, vx -1; R1: yg cj, vy -1;
 * R2: th cj, om -1; R3: vx cj M + a M; R4: vy cj M + a M; R5: om cj I + a I. */
#include <math.h>
#include <string.h>
#include <strings.h>

#include "dae.h"

wr_units wr_units_get(wr_unit_system s) {
  wr_units u;
  if (s == WR_UNITS_N_M_S) {
    u = (wr_units){WR_UNITS_N_M_S, 9.80665, "m", "N", "kg", "kg*m^2", "Pa", "J", "N*m"};
  } else {
    /* standard gravity 9.80665 m/s^2 = 386.0886 in/s^2 */
    u = (wr_units){WR_UNITS_KIP_IN_S, 386.0886, "in", "kip", "kip*s^2/in", "kip*s^2*in", "ksi",
                   "kip*in", "kip*in"};
  }
  return u;
}

int wr_units_parse(const char *name, wr_unit_system *out) {
  if (!name) return -1;
  if (strcasecmp(name, "kip-in-s") == 0) {
    *out = WR_UNITS_KIP_IN_S;
    return 0;
  }
  if (strcasecmp(name, "N-m-s") == 0) {
    *out = WR_UNITS_N_M_S;
    return 0;
  }
  return -1;
}

wr_body_def wr_default_body_def(void) {
  wr_body_def b;
  memset(&b, 0, sizeof b);
  return b;
}

wr_status wr_body_from_geometry(const wr_geometry_def *g, wr_body_def *out, wr_error *err) {
  if (!(g->width > 0) || !isfinite(g->width))
    return wr_error_set(err, WR_ERR_INPUT, "body.column.width", NAN,
                        "column width must be a positive number, got %g", g->width);
  if (!(g->height > 0) || !isfinite(g->height))
    return wr_error_set(err, WR_ERR_INPUT, "body.column.height", NAN,
                        "column height must be a positive number, got %g", g->height);
  if (!(g->mass > 0) || !isfinite(g->mass))
    return wr_error_set(err, WR_ERR_INPUT, "body.column.mass", NAN,
                        "column mass (or weight) must be positive, got %g", g->mass);
  if (!(g->depth > 0) || !isfinite(g->depth))
    return wr_error_set(err, WR_ERR_INPUT, "body.column.depth", NAN,
                        "column depth must be a positive number, got %g", g->depth);
  if (g->n_blocks < 0 || g->n_blocks > WR_MAX_BLOCKS)
    return wr_error_set(err, WR_ERR_INPUT, "body.blocks", NAN, "at most %d blocks",
                        WR_MAX_BLOCKS);
  /* column: uniform rectangle, centre (0, H/2) */
  double m = g->mass, mx = 0.0, my = g->mass * g->height / 2;
  for (int i = 0; i < g->n_blocks; ++i) {
    const wr_block_def *bk = &g->blocks[i];
    if (!(bk->width > 0) || !(bk->height > 0) || !(bk->mass > 0) || !isfinite(bk->y_bottom) ||
        !isfinite(bk->x_centre) || !isfinite(bk->mass))
      return wr_error_set(err, WR_ERR_INPUT, "body.blocks", NAN,
                          "block %d needs positive width, height, mass and finite position", i);
    if (bk->depth < 0 || !isfinite(bk->depth))
      return wr_error_set(err, WR_ERR_INPUT, "body.blocks", NAN, "block %d: depth must be positive, got %g", i + 1,
                          bk->depth);
    if (bk->y_bottom < 0)
      return wr_error_set(err, WR_ERR_INPUT, "body.blocks", NAN,
                          "block %d: its bottom (%g) is below the column's base (0): inside the foundation", i + 1,
                          bk->y_bottom);
    m += bk->mass;
    mx += bk->mass * bk->x_centre;
    my += bk->mass * (bk->y_bottom + bk->height / 2);
  }
  double xc = mx / m, yc = my / m;
  /* inertia about the CG: own centroidal inertia + parallel axis */
  double I = g->mass * (g->width * g->width + g->height * g->height) / 12.0 +
             g->mass * (xc * xc + (g->height / 2 - yc) * (g->height / 2 - yc));
  for (int i = 0; i < g->n_blocks; ++i) {
    const wr_block_def *bk = &g->blocks[i];
    double dx = bk->x_centre - xc, dy = bk->y_bottom + bk->height / 2 - yc;
    I += bk->mass * (bk->width * bk->width + bk->height * bk->height) / 12.0 +
         bk->mass * (dx * dx + dy * dy);
  }
  out->mass = m;
  out->inertia_cg = I;
  out->cg_x = xc;
  out->cg_y = yc;
  out->half_width = g->width / 2;
  out->height = g->height;
  out->depth = g->depth;
  return WR_OK;
}

wr_rigid_props wr_body_rigid_props(const wr_body_def *b, double g) {
  wr_rigid_props p;
  /* rocking on the -x corner (theta > 0): lever arm b + cg_x */
  double bx = b->half_width + b->cg_x;
  p.mass = b->mass;
  p.cg_height = b->cg_y;
  p.R = sqrt(bx * bx + b->cg_y * b->cg_y);
  p.alpha = atan2(bx, b->cg_y);
  p.I_o = b->inertia_cg + b->mass * p.R * p.R;
  p.cor_housner = pow(1.0 - b->mass * p.R * p.R / p.I_o * (1.0 - cos(2.0 * p.alpha)), 2.0);
  p.p = sqrt(b->mass * g * p.R / p.I_o);
  return p;
}

void wr_body_residual(const wr_model *m, const double *y, const double *yp, double *res) {
  const wr_body_def *b = &m->def.body;
  double M = b->mass, I = b->inertia_cg, a = b->rayleigh_alpha;
  res[Y_XG] = yp[Y_XG] - y[Y_VX];
  res[Y_YG] = yp[Y_YG] - y[Y_VY];
  res[Y_TH] = yp[Y_TH] - y[Y_OM];
  res[Y_VX] = M * yp[Y_VX] - M * m->gx + a * M * y[Y_VX];
  res[Y_VY] = M * yp[Y_VY] - M * m->gy + a * M * y[Y_VY];
  res[Y_OM] = I * yp[Y_OM] + a * I * y[Y_OM];
}

void wr_body_jacobian(const wr_model *m, double cj, const double *y, wr_emitter *e) {
  const wr_body_def *b = &m->def.body;
  double M = b->mass, I = b->inertia_cg, a = b->rayleigh_alpha;
  wr_emit(e, Y_XG, Y_XG, cj);
  wr_emit(e, Y_XG, Y_VX, -1.0);
  wr_emit(e, Y_YG, Y_YG, cj);
  wr_emit(e, Y_YG, Y_VY, -1.0);
  wr_emit(e, Y_TH, Y_TH, cj);
  wr_emit(e, Y_TH, Y_OM, -1.0);
  wr_emit(e, Y_VX, Y_VX, cj * M + a * M);
  wr_emit(e, Y_VY, Y_VY, cj * M + a * M);
  wr_emit(e, Y_OM, Y_OM, cj * I + a * I);
}

double wr_body_kinetic(const wr_model *m, const double *y) {
  const wr_body_def *b = &m->def.body;
  return 0.5 * b->mass * (y[Y_VX] * y[Y_VX] + y[Y_VY] * y[Y_VY]) +
         0.5 * b->inertia_cg * y[Y_OM] * y[Y_OM];
}

double wr_body_gravity(const wr_model *m, const double *y) {
  return -m->def.body.mass * (m->gx0 * y[Y_XG] + m->gy0 * y[Y_YG]); /* gravity's, not the ground's load */
}

double wr_body_power(const wr_model *m, const double *y) {
  const wr_body_def *b = &m->def.body;
  return b->rayleigh_alpha * (b->mass * (y[Y_VX] * y[Y_VX] + y[Y_VY] * y[Y_VY]) +
                              b->inertia_cg * y[Y_OM] * y[Y_OM]);
}
