/* winkrock: bending modes of the column with its attached blocks.
 *
 * The column is an Euler-Bernoulli beam (no shear deformation, no rotary
 * inertia of the column section) of height H and stiffness EI = ei_factor *
 * E * d w^3 / 12 (w the in-plane width, d the depth; ei_factor < 1 for a
 * cracked section), discretised by cubic Hermite elements with consistent
 * mass.  Each attached block is a rigid body on the column at its centroid
 * height: its mass on the lateral displacement and its rotary inertia
 * m (w^2 + h^2)/12 on the rotation of the node placed there.  Fixed base.
 * The generalised eigenproblem K phi = omega^2 M phi is solved by LAPACK
 * (dsygv). */
#ifndef WINKROCK_MODES_H
#define WINKROCK_MODES_H

#include "winkrock/model.h"

#ifdef __cplusplus
extern "C" {
#endif

wr_flex_def wr_default_flex_def(void);

typedef struct wr_modes {
  int n_modes;
  double omega[WR_MAX_MODES];   /* fixed-base circular frequencies [rad/s] */
  double modal_mass[WR_MAX_MODES]; /* phi^T M phi with the top deflection normalised to 1 [M] */
  double s_trans[WR_MAX_MODES]; /* int phi dm: coupling with the body's translation [M] */
  double c_rot[WR_MAX_MODES];   /* int -(y - y_cg) phi dm - sum J_b phi'(y_b): coupling with the
                                   body's rotation about the CG [M L] */
  int n_nodes;                  /* nodes from the base (node 0, fixed) to the top */
  double *height;               /* node heights [L], n_nodes */
  double *shape;                /* shape[k * n_nodes + i]: lateral deflection of mode k at node i (top = 1) */
  double *slope;                /* shape rotation [1/L] likewise */
} wr_modes;

/* Fixed-base modes of a column with blocks.  `cg_y` is the CG height of the
 * whole body (for c_rot).  `n_modes` <= WR_MAX_MODES.
 * Errors name the field ("flexible.modulus", ...). */
wr_status wr_column_modes(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                          wr_modes *out, wr_error *err);
/* the same with the coupling integrals about a CG at height cg_y */
wr_status wr_column_modes_cg(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                             double cg_y, wr_modes *out, wr_error *err);
void wr_modes_free(wr_modes *m);
/* the damping ratio of bending mode k of m under f's damping law
 * (flexible.damping_law): damping[k], or damping[0] omega_k / omega_0 */
double wr_modal_damping(const wr_flex_def *f, const wr_modes *m, int k);

/* Fixed-base axial modes of the column with its blocks (docs/axial.md): a bar
 * of axial rigidity EA = E w d (the section uncracked: flexible.ei_factor is
 * for bending) with consistent mass, each block a point mass at its centroid
 * height; the nodes are wr_column_modes'.  shape: the axial displacement
 * (along the body's y axis, up positive) of mode k at node i, top = 1; slope
 * is 0.  s_trans = int psi dm (coupling with the body's translation along its
 * axis); c_rot = int (x - cg_x) psi dm = -cg_x s_trans (every mass on the
 * column's axis, x = 0). */
wr_status wr_column_axial_modes(const wr_geometry_def *g, const wr_flex_def *f, int n_modes,
                                double cg_x, wr_modes *out, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
