/* winkrock internals: the DAE state layout, the element interface and the
 * model handle.  Every element (body.c, foundation.c, later tendon.c,
 * modes.c) offers the same four things: residual rows, Jacobian entries
 * (through one emitter that first records the sparsity pattern, then writes
 * values in the same order), energy terms and dissipation powers. */
#ifndef WR_DAE_H
#define WR_DAE_H

#include "winkrock/model.h"

/* Body unknowns: CG position, rotation, and their rates. */
enum { Y_XG = 0, Y_YG = 1, Y_TH = 2, Y_VX = 3, Y_VY = 4, Y_OM = 5, WR_NBODY = 6 };

/* ---- Jacobian emitter --------------------------------------------------- */
typedef struct wr_emitter {
  int values;         /* 0: record (row, col); 1: accumulate values */
  long n, cap;        /* recorded entries */
  long *rows, *cols;  /* pattern mode */
  const long *slot;   /* value mode: data index of the k-th emitted entry */
  double *data;
  long k;
  int oom;
} wr_emitter;

void wr_emit_grow(wr_emitter *e);
static inline void wr_emit(wr_emitter *e, long row, long col, double v) {
  if (e->values) {
    e->data[e->slot[e->k++]] += v;
    return;
  }
  if (e->n == e->cap) wr_emit_grow(e);
  if (e->oom) return;
  e->rows[e->n] = row;
  e->cols[e->n] = col;
  e->n++;
}

/* ---- the Winkler foundation element ------------------------------------- */
/* pad.compliance: a workspace of the sinks' solve (src/foundation.c) */
typedef struct wr_sink_ws {
  double *cache;      /* the last pose's sinks, then Newton's work arrays (12 n) */
  int valid;          /* cache holds the sinks of the pose `pose` (yg, theta) */
  double pose[2];
  int lu;             /* J, piv hold an LU factorisation near that pose (chord steps reuse it) */
  double *J;          /* the dense Newton matrix, column-major n x n (LAPACK) */
  int *piv;
} wr_sink_ws;

typedef struct wr_foundation {
  int n;              /* springs */
  double *s;          /* body-frame position along the base [L] */
  double *w;          /* tributary width [L] */
  double *k;          /* normal stiffness [F/L] */
  double *c;          /* normal dashpot [F s/L] (KV), or Hunt-Crossley c/d_st [F s/L^2] */
  double *kt;         /* tangential stiffness [F/L] */
  double *ct;         /* tangential dashpot [F s/L] */
  double *sa, *sb;    /* cell of spring i (cell integration): [sa_i, sb_i], width w_i [L] */
  wr_dashpot_law law;
  int cell;           /* cell integration (else point springs at s_i) */
  int tangential;     /* tangential springs present (per-spring f_t and e unknowns) */
  double mu, tau;     /* friction coefficient, slip relaxation time [s] */
  double k_total;     /* sum of k_i [F/L] */
  double omega_v;     /* vertical pad mode of the body [rad/s] */
  double d_static;    /* static penetration under the weight [L] */
  long off;           /* index of spring 0's first unknown */
  int per;            /* unknowns per spring: full 1 (f_n) or 3 (f_n, f_t, e);
                         condensed 0, or 1 (e) with per-spring tangential elements */
  int condensed;      /* forces are explicit functions of the state (no f_n, f_t unknowns) */
  int lumped;         /* condensed, one base tangential element: its e at off + per n */
  long nunk;          /* the foundation's unknowns: per n + lumped */
  double kt_sum, ct_sum; /* the lumped element's stiffness and dashpot (sums over the springs) */
  int plastic;        /* pad.plastic: a permanent set p_i per spring (differential, the last of
                         the spring's unknowns) */
  double *dy;         /* yield penetration of spring i, strength depth w_i / k_i [L] */
  double tau_p;       /* the pad's yield relaxation time [s] */
  double depth;       /* the pad's depth [L]: stress = pressure per length / depth */
  int compliant;      /* pad.compliance: the column's toe and the foundation as elastic
                         half-planes in series with the pad; the sink g_i of each spring
                         is solved from the body's pose inside each evaluation */
  wr_sink_ws gws[2];  /* the sinks' workspaces: the integration's, the outputs' (owned) */
  int gsel;           /* 1 while the outputs are written: the outputs' workspace */
  double crow;        /* max_k sum_j |C_kj| (the stopping floor's coupling bound) */
  double *Cabs;       /* |C_kj| (the floor's exact coupling near convergence; owned) */
  double *C;          /* n x n cell-averaged Flamant compliance [L/F], row-major (owned) */
  double *Cs;         /* n_sensors x n: the toe's surface field at each bottom sensor's x
                         [L/F] (rows of zeros for the other sensors; owned) */
} wr_foundation;

/* Kinematics of a base point at body-frame s: vector from CG to the point. */
typedef struct wr_basepoint { double rx, ry; } wr_basepoint;

/* ---- tendons (src/tendon.c) ---------------------------------------------- */
typedef struct wr_tendons {
  int n;
  long off;          /* index of tendon 0's force */
  int per;           /* unknowns per tendon: 1 (T) or 2 (T, plastic elongation p) */
  int yielding;      /* some tendon has a yield force */
  double k[WR_MAX_TENDONS];      /* EA / L_u [F/L] */
  double l_rest[WR_MAX_TENDONS]; /* anchor distance at rest [L] */
  double ax[WR_MAX_TENDONS], ay[WR_MAX_TENDONS]; /* foundation anchors (foundation frame) */
  double tau;        /* yield relaxation time [s] */
} wr_tendons;

/* Geometry of tendon j at pose (xg, yg, theta): unit vector u from the body
 * anchor toward the foundation anchor, length L, CG-to-anchor (rx, ry), and
 * the partials of L and u in (xg, yg, theta). */
typedef struct wr_tendon_geom {
  double L, ux, uy, rx, ry;
  double dL[3], dux[3], duy[3];
  double dL_a, dux_a, duy_a; /* partials in the anchor's lateral deflection u_a */
} wr_tendon_geom;

/* ---- flexible column (src/flex.c) ---------------------------------------- */
typedef struct wr_flex {
  int n;                       /* modes coupled */
  long off;                    /* index of mode 0's coordinate q (then its rate r) */
  double S[WR_MAX_MODES];      /* int phi dm */
  double c[WR_MAX_MODES];      /* rotation coupling about the CG */
  double mk[WR_MAX_MODES], kk[WR_MAX_MODES], dk[WR_MAX_MODES]; /* modal mass, stiffness, damping */
  double phi_top[WR_MAX_MODES], slope_top[WR_MAX_MODES];       /* at the column top */
  double phi_anchor[WR_MAX_TENDONS][WR_MAX_MODES];             /* at each tendon's body anchor */
  int n_nodes;
  double *height, *shape;      /* node shapes for the sensors (owned) */
  int nb;                      /* the first nb modes bend (body x); the rest are axial (body y) */
  int axial[WR_MAX_MODES];     /* mode k is axial */
  double *ashape;              /* axial modes' node shapes (owned; the same heights) */
} wr_flex;

/* ---- attached mass on a flexible connection (src/attached.c) ------------- */
typedef struct wr_attached {
  int on;
  long off;                    /* index of u (then its rate r = u') */
  double m;                    /* m_a [M] */
  double px, py;               /* its rest position from the body's reference point G0 (the
                                  total CG at u = 0), body frame [L] */
  double k, c, omega;          /* k_a [F/L], c_a [F s/L], 2 pi f_a [rad/s] */
  double carrier_mass, carrier_cg_x, carrier_cg_y, carrier_inertia; /* body without it */
} wr_attached;

/* ---- dissipation while falling (src/falling.c) --------------------------- */
typedef struct wr_falling {
  double c;                    /* rotational dashpot [F L s]; 0 = off */
  double theta_s;              /* gate width [rad] */
} wr_falling;

struct wr_model {
  wr_model_def def;
  double gx, gy;               /* gravity components in the foundation frame [L/s^2] */
  double theta_over_pos, theta_over_neg; /* overturning thresholds [rad] */
  wr_foundation fnd;
  wr_tendons tdn;
  wr_flex flx;
  wr_attached att;
  wr_falling fall;
  double rest_xg, rest_yg;     /* upright rest pose on the springs (tendons at F_PT) */
  /* ground motion (docs/ground.md): gx, gy above are the effective gravity
   * g0 - a_g(t) in the foundation frame, set by wr_model_set_time before each
   * evaluation; gx0, gy0 the gravity itself (the potential energy's) */
  double gx0, gy0;
  int ground;                  /* a ground motion is given */
  wr_motion_def gm[2];         /* horizontal, vertical (samples in gbuf, owned) */
  double *gbuf[2];
  double ag_h, ag_v;           /* the current ground acceleration, world frame [L/s^2] */
  long neq;
  /* CSC pattern built once from the elements' connectivity */
  long nnz;
  long *colptr, *rowval;
  long n_emit;                 /* entries emitted per Jacobian evaluation */
  long *slot;                  /* emitted entry k -> data index */
  /* scratch for tolerance weights */
  double atol_len, atol_angle, atol_vel, atol_om, atol_force;
  double atol_vel_xy;          /* CG velocity (energy-consistent with atol_len in the pad mode) */
  double atol_e;               /* tangential deformation (force-consistent with atol_len) */
  /* an observer of the run (tests): called at t = 0 and after each output
   * row with the state and its rate (NULL: none) */
  void (*observe)(const wr_model *m, double t, const double *y, const double *yp, void *ctx);
  void *observe_ctx;
};

/* model.c: the ground's acceleration at t into the effective gravity (no-op without one) */
void wr_model_set_time(wr_model *m, double t);

/* foundation.c */
/* index of the tangential deformation of spring i (or of the lumped element) */
static inline long wr_foundation_e_index(const wr_foundation *f, int i) {
  if (f->lumped) return f->off + (long)f->per * f->n;
  return f->off + (long)f->per * i + (f->condensed ? 0 : 2);
}
wr_status wr_foundation_build(wr_model *m, wr_error *err);
void wr_foundation_free(wr_foundation *f);
/* 1: recoverable (pad.compliance's sinks did not converge at this pose) */
int wr_foundation_residual(const wr_model *m, const double *y, const double *yp, double *res);
void wr_foundation_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                            wr_emitter *e);
double wr_foundation_normal_law(const wr_foundation *f, int i, double pen, double pen_rate,
                                double *d_pen, double *d_rate);
/* Static or current normal force of spring i at state y (its velocities are
 * used): the law at s_i, or the cell's integral.  first_moment: int (s - s_i)
 * p ds over the cell (0 for a point spring), so the moment about the CG is
 * rx(s_i) F + cos th first_moment; d_yg: dF/dyg.  Either may be NULL. */
double wr_foundation_force(const wr_model *m, int i, const double *y, double *first_moment,
                           double *d_yg);
/* The same at a static pose yb = (xg, yg, th, 0, 0, 0) after monotonic loading from the
 * rest: a plastic pad's set is then p_i = max(0, d_i - d_y,i) at the node (returned in
 * *pset when not NULL), and d_yg is the total derivative (0 for a yielded cell). */
double wr_foundation_static_force(const wr_model *m, int i, const double *yb, double *first_moment,
                                  double *d_yg, double *pset);
/* The static forces of all springs at a pose yb (velocities 0): fn, first
 * moments q, and with pad.compliance the sinks g solved from g = C F(g)
 * (zeros without it); any output may be NULL.  Returns the sum of fn, or NaN
 * when the sinks' Newton iteration fails. */
double wr_foundation_static_all(const wr_model *m, const double *yb, double *fn, double *q,
                                double *g);
/* The toe's surface displacement (up, into the column) at sensor j's x from
 * the pad's elastic forces in a state (0 without pad.compliance or for a
 * sensor that is not at the bottom). */
double wr_foundation_sensor_field(const wr_model *m, int j, const double *y);
/* Length of the base in contact (a cell's loaded part; the pad's compression
 * is linear over a cell), with the compliance's sinks. */
double wr_foundation_contact_length(const wr_model *m, const double *y);
/* Put spring i's permanent set into a state (no-op without pad.plastic). */
void wr_foundation_set_plastic(const wr_model *m, int i, double p, double *y);
/* Spring i's normal force in a DAE state: the unknown f_n (full formulation)
 * or the law at the state (condensed). */
double wr_foundation_fn(const wr_model *m, int i, const double *y);
/* the lumped tangential element's point: the centre of pressure (body-frame s) */
double wr_foundation_lumped_point(const wr_model *m, const double *y);
/* Put the static forces of spring i and the common tangential deformation e
 * into a state (what each formulation keeps as unknowns; the lumped element
 * gets e once). */
void wr_foundation_set_static(const wr_model *m, int i, double fn, double ft, double e, double *y);
typedef struct wr_foundation_energy {
  double spring_n, spring_t;   /* stored elastic energy [F L] */
  double power_pad, power_friction; /* dissipation rates [F L/s] */
  double fh, fv, moment_base;  /* base forces on the body and moment about the base centre */
  double cop;                  /* centre of pressure (body-frame s) [L], NaN if no force */
  double power_plastic;        /* the pad's yielding: sum F_el,i p_i' >= 0 [F L/s] */
  double peak_stress;          /* largest contact stress on the base [F/L^2] (pressure / depth) */
  double max_set;              /* largest permanent set of the pad [L] (0 if elastic) */
} wr_foundation_energy;
void wr_foundation_energy_eval(const wr_model *m, const double *y, const double *yp,
                               wr_foundation_energy *out);
wr_basepoint wr_body_point(const wr_model *m, double sx, double sy, double theta);

/* tendon.c */
wr_status wr_tendons_build(wr_model *m, double rest_xg, double rest_yg, wr_error *err);
wr_tendon_geom wr_tendon_geometry(const wr_model *m, int j, double xg, double yg, double th);
/* the same in a DAE state: the body anchor also moves with the column's deflection */
wr_tendon_geom wr_tendon_geometry_y(const wr_model *m, int j, const double *y);
/* force for a given elongation over rest and plastic elongation: max(0, F_PT + k (dl - p)) */
double wr_tendon_force_law(const wr_model *m, int j, double dl, double p);
/* quasi-static loading from rest: the law, capped at the yield force */
double wr_tendon_static_force(const wr_model *m, int j, double dl);
void wr_tendons_residual(const wr_model *m, const double *y, const double *yp, double *res);
void wr_tendons_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                         wr_emitter *e);
typedef struct wr_tendon_energy {
  double stored;       /* int T dL, relative to rest [F L] */
  double power_yield;  /* T p' [F L/s] */
} wr_tendon_energy;
void wr_tendons_energy_eval(const wr_model *m, const double *y, const double *yp,
                            wr_tendon_energy *out);
/* total tendon force on the body and its moment about the CG at a pose, with
 * the forces given by the law at plastic elongation 0 (static states) */
void wr_tendons_static_load(const wr_model *m, double xg, double yg, double th, double *fx,
                            double *fy, double *mom);

/* flex.c */
wr_status wr_flex_build(wr_model *m, wr_error *err);
void wr_flex_free(wr_flex *f);
void wr_flex_residual(const wr_model *m, const double *y, const double *yp, double *res);
void wr_flex_jacobian(const wr_model *m, double cj, const double *y, const double *yp, wr_emitter *e);
typedef struct wr_flex_energy {
  double modal;     /* coupling kinetic + modal kinetic + strain [F L] */
  double gravity;   /* -(g . e) (S . q): gravity potential of the deflection [F L] */
  double power;     /* modal damping dissipation rate [F L/s] */
  double rayleigh;  /* Rayleigh damping's rate on the modes and their coupling [F L/s]
                       (the rigid rows' is wr_body_power's) */
} wr_flex_energy;
void wr_flex_energy_eval(const wr_model *m, const double *y, wr_flex_energy *out);
/* lateral deflection (body x) at height h and the top rotation of the column */
double wr_flex_deflection(const wr_model *m, const double *y, double h);
/* the body's momentum in the foundation frame: M v + sum_k S_k (r_k u_k +
 * q_k om w_k) (the rate of the modes' share of the mass moment, S_k q_k
 * u_k(theta)); what a ground motion's inertial load -a_g works on */
void wr_model_momentum(const wr_model *m, const double *y, double *px, double *py);
/* axial displacement (body y, up positive) at height h (axial modes; 0 without) */
double wr_flex_axial_displacement(const wr_model *m, const double *y, double h);
/* static deflection under the jack (horizontal force at the top) and gravity,
 * then consistent accelerations of the coupled body and modes */
wr_status wr_flex_initial(const wr_model *m, double jack, double *y, double *yp, wr_error *err);

/* attached.c */
wr_status wr_attached_build(wr_model *m, wr_error *err);
void wr_attached_residual(const wr_model *m, const double *y, const double *yp, double *res);
void wr_attached_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                          wr_emitter *e);
typedef struct wr_attached_energy {
  double kinetic;   /* kinetic energy beyond the rigid body's 1/2 M v^2 + 1/2 I om^2 [F L] */
  double gravity;   /* -m_a u (g . e): gravity potential of the offset [F L] */
  double spring;    /* 1/2 k_a u^2 [F L] */
  double power;     /* c_a u'^2 [F L/s] */
  double rayleigh;  /* Rayleigh damping's rate beyond the rigid body's: 2 alpha kinetic [F L/s] */
} wr_attached_energy;
void wr_attached_energy_eval(const wr_model *m, const double *y, wr_attached_energy *out);
/* static offset on the connection with the body held at rotation theta:
 * k_a u = m_a (g . e); and the moment of the offset mass's weight about G0 */
double wr_attached_static_offset(const wr_model *m, double theta, double *moment);

/* falling.c */
wr_status wr_falling_build(wr_model *m, wr_error *err);
void wr_falling_residual(const wr_model *m, const double *y, double *res);
void wr_falling_jacobian(const wr_model *m, const double *y, wr_emitter *e);
double wr_falling_power(const wr_model *m, const double *y);   /* c g om^2 >= 0 */
double wr_falling_gate(const wr_model *m, double theta, double om);

/* body.c */
void wr_body_residual(const wr_model *m, const double *y, const double *yp, double *res);
void wr_body_jacobian(const wr_model *m, double cj, const double *y, wr_emitter *e);
double wr_body_kinetic(const wr_model *m, const double *y);
double wr_body_gravity(const wr_model *m, const double *y);   /* -M g . r_cg */
double wr_body_power(const wr_model *m, const double *y);     /* Rayleigh dissipation rate */

/* dae.c */
int wr_dae_residual(const wr_model *m, const double *y, const double *yp, double *res);
void wr_dae_jacobian(const wr_model *m, double cj, const double *y, const double *yp,
                     wr_emitter *e);
wr_status wr_dae_build_pattern(wr_model *m, wr_error *err);
/* Consistent rates at a state whose velocities are set: the residual is
 * linear in the accelerations (vx', vy', om', the modal and attached rates'
 * derivatives); solve the coupled mass matrix for them, the other y' kept. */
wr_status wr_dae_accelerations(const wr_model *m, const double *y, double *yp, wr_error *err);

/* static.c */
typedef struct wr_static_solution {
  double yg, xg, jack;         /* jack: horizontal force at the top (or couple) */
  int jack_is_couple;
} wr_static_solution;
/* Fill y, yp (length neq) with the static state at rotation theta held by a
 * jack at the top centre, released at t = 0 (velocities 0, yp consistent). */
wr_status wr_static_initial(const wr_model *m, double theta, double *y, double *yp,
                            wr_static_solution *sol, wr_error *err);
/* Vertical equilibrium at rotation theta (CG at xg): yg such that springs +
 * tendons + gravity balance an extra downward load.  With
 * tendons_at_prestress the tendons pull exactly F_PT (the rest pose).  NaN
 * when a residual is not a number (pad.compliance's sinks did not converge). */
double wr_static_vertical(const wr_model *m, double theta, double xg, double extra,
                          int tendons_at_prestress);

#endif
