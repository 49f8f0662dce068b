/* winkrock: the Winkler rocking model.
 *
 * A rigid planar body (column plus attached blocks) stands on N compression-
 * only spring-dashpots spread along its base width 2b.  Each spring also has
 * a tangential elastic element capped by Coulomb friction mu*f_n.  The
 * equations are a DAE F(t, y, y') = 0 solved by SUNDIALS IDA with the KLU
 * sparse direct solver; see docs/model.md for the residual and Jacobian.
 *
 * Units: every length, force and mass is in the case's unit system
 * (kip-in-s or N-m-s); angles in rad; time in s.  Each field's comment names
 * its dimension: [L] length, [F] force, [M] mass = F s^2/L.
 *
 * Usage (Box2D-style definitions with defaults, checked at the door):
 *   wr_model_def def = wr_default_model_def();
 *   def.body = ...; def.pad.modulus = 6000; ...
 *   wr_model *m; wr_model_create(&def, &m, &err);
 *   wr_result r; wr_model_run(m, &r, &err);   // r keeps what was computed
 *   wr_result_free(&r); wr_model_destroy(m);
 */
#ifndef WINKROCK_MODEL_H
#define WINKROCK_MODEL_H

#include <stddef.h>

#include "winkrock/ground.h"
#include "winkrock/status.h"
#include "winkrock/table.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_MAX_BLOCKS 8
#define WR_MAX_SENSORS 16
#define WR_MAX_PROFILE 32

/* ---- units ------------------------------------------------------------ */
typedef enum wr_unit_system { WR_UNITS_KIP_IN_S = 0, WR_UNITS_N_M_S = 1 } wr_unit_system;
typedef struct wr_units {
  wr_unit_system system;
  double g;            /* gravity [L/s^2]: 386.0886 in/s^2 or 9.80665 m/s^2 */
  const char *length;  /* "in" or "m" */
  const char *force;   /* "kip" or "N" */
  const char *mass;    /* "kip*s^2/in" or "kg" */
  const char *inertia; /* "kip*s^2*in" or "kg*m^2" */
  const char *stress;  /* "ksi" or "Pa" */
  const char *energy;  /* "kip*in" or "J" */
  const char *moment;  /* "kip*in" or "N*m" */
} wr_units;
wr_units wr_units_get(wr_unit_system s);
/* Parse "kip-in-s" / "N-m-s" (case-insensitive).  Returns 0 on success. */
int wr_units_parse(const char *name, wr_unit_system *out);

/* ---- body --------------------------------------------------------------- */
/* A rectangular block attached to the column, centred at x_centre. */
typedef struct wr_block_def {
  double width;     /* in-plane width [L] */
  double height;    /* [L] */
  double depth;     /* out of plane [L] (only for the record) */
  double mass;      /* [M] */
  double x_centre;  /* horizontal offset of its centre from the column axis [L] */
  double y_bottom;  /* height of its bottom face above the base [L] */
} wr_block_def;

/* Geometry of the thesis specimens: a rectangular column plus blocks. */
typedef struct wr_geometry_def {
  double width;     /* column in-plane width 2b [L] */
  double height;    /* column height H [L] */
  double depth;     /* column out-of-plane depth d [L] */
  double mass;      /* column mass [M] */
  int n_blocks;
  wr_block_def blocks[WR_MAX_BLOCKS];
} wr_geometry_def;

/* The rigid body as the DAE sees it.  Body frame: origin at the centre of the
 * base, x along the base, y up the column axis. */
typedef struct wr_body_def {
  double mass;        /* M [M] */
  double inertia_cg;  /* I about the CG [M L^2] */
  double cg_x;        /* CG offset from the column axis [L] (0 = centred) */
  double cg_y;        /* CG height above the base [L] */
  double half_width;  /* b, half the base width [L] */
  double height;      /* H, top of the column [L]: drift = top displacement / H */
  double depth;       /* out-of-plane depth of the base [L] (pad depth default) */
  double rayleigh_alpha; /* mass-proportional damping ALPHA [1/s] (Table 4-2); 0 = off */
  double falling_damping; /* MFRM-form rotational dashpot c [F L s] acting while the body falls
                             toward the upright (theta theta_dot < 0), Eq 3-24; 0 = off */
  double falling_gate;    /* theta_s [rad], width of the smooth falling/rising gate;
                             <= 0: the pad's uplift rotation theta_u = 2W/(k_w B^2) */
} wr_body_def;
wr_body_def wr_default_body_def(void);
/* Mass, CG and inertia of a column with blocks (parallel-axis sums). */
wr_status wr_body_from_geometry(const wr_geometry_def *g, wr_body_def *out, wr_error *err);

/* Rigid-model view of a body: I_o about the corner (the one it rocks on for
 * theta > 0), R, slenderness alpha, Housner's COR (Eq 2-15). */
typedef struct wr_rigid_props {
  double mass, I_o, R, alpha, cg_height, cor_housner, p;
} wr_rigid_props;
wr_rigid_props wr_body_rigid_props(const wr_body_def *b, double g);

/* ---- pad (the Winkler foundation) -------------------------------------- */
typedef enum wr_dashpot_law {
  WR_DASHPOT_NONE = 0,
  WR_DASHPOT_KELVIN_VOIGT = 1,  /* f = max(0, k d + c d')       while d > 0 */
  WR_DASHPOT_HUNT_CROSSLEY = 2  /* f = max(0, k d + (c/d_st) d d') while d > 0 */
} wr_dashpot_law;
typedef enum wr_spacing {
  WR_SPACING_UNIFORM = 0,
  WR_SPACING_COSINE = 1,   /* cell edges at -b cos(pi j/N): clustered at corners */
  WR_SPACING_POWER = 2     /* edges b*(1-(1-|t|)^p) sign(t), t uniform: stronger clustering */
} wr_spacing;
typedef enum wr_pad_integration {
  WR_INTEGRATION_POINT = 0, /* spring i is a point spring at s_i (force kinks at touchdown) */
  WR_INTEGRATION_CELL = 1   /* spring i is the exact integral of the Winkler bed over its cell
                               (the trapezoid cell around s_i): C1 in the state */
} wr_pad_integration;

typedef struct wr_pad_def {
  double modulus;        /* E_pad [F/L^2]; k_w = E d / t  [F/L^2 per L of base] */
  double thickness;      /* t_pad [L] */
  double depth;          /* d [L]; <= 0: the body's depth */
  int n_springs;         /* N >= 2 */
  wr_spacing spacing;
  double spacing_power;  /* p for WR_SPACING_POWER (default 3) */
  wr_pad_integration integration; /* point springs or cell integrals (default cell) */
  wr_dashpot_law law;
  double damping_ratio;  /* zeta of the pad's vertical mode (M on k_w B); c_i = 2 zeta k_i/omega_v
                            (Hunt-Crossley: divided by the static penetration d_st) */
  double hc_alpha;       /* Hunt-Crossley alpha [s/L]: f = k d (1 + alpha d'); > 0 overrides damping_ratio */
  double tangential_ratio; /* k_t / k_n per spring (default 0.4 ~ G/E for nu = 0.25); 0 = no tangential springs */
  double tangential_damping_ratio; /* zeta of the sway mode (M on sum kt); < 0: damping_ratio */
  double friction;       /* mu; Coulomb cap mu f_n on each tangential spring's elastic part */
  double slip_time;      /* viscoplastic relaxation time of the slip [s]; <= 0: T_v/20 */
  double inclination;    /* beta [rad]: the foundation is tilted so that gravity leans toward -x */
  double left_factor;    /* stiffness multiplier for s < 0 (default 1) */
  double right_factor;   /* stiffness multiplier for s > 0 (default 1) */
  int n_profile;         /* optional piecewise-linear factor along the base: */
  double profile_s[WR_MAX_PROFILE];      /* positions s/b in [-1, 1], increasing */
  double profile_factor[WR_MAX_PROFILE]; /* multipliers (> 0) */
  double strength;       /* compressive strength of the pad [F/L^2]; 0: not given.  The peak
                            contact stress is reported in every run and checked against it */
  int plastic;           /* 1: the pad yields at `strength` (elastic-perfectly plastic bed with
                            a permanent set per spring, viscoplastic; docs/pad-strength.md) */
  double yield_time;     /* relaxation time of the pad's yielding [s]; <= 0: T_v / 20 */
  /* pad.compliance (docs/compliance.md): the column's toe and the foundation as
   * elastic half-planes (plane strain, Flamant) in series with the pad */
  double compliance_modulus; /* E of the column's toe [F/L^2]; 0: no compliance */
  double compliance_poisson; /* its Poisson ratio (default 0.2) */
  double foundation_modulus; /* the foundation's E [F/L^2]; 0: compliance_modulus */
  double foundation_poisson; /* < 0: compliance_poisson */
  double foundation_depth;   /* the foundation half-plane's reference depth R [L] (required);
                                the toe's is the column's width */
} wr_pad_def;
wr_pad_def wr_default_pad_def(void);

/* ---- unbonded post-tensioned tendons ------------------------------------ */
#define WR_MAX_TENDONS 8
typedef struct wr_tendon_def {
  double body_x, body_y;   /* body anchor, body frame [L] (e.g. the top centre (0, H)) */
  double found_x, found_y; /* foundation anchor, foundation frame, from the base centre at
                              rest [L]; found_y < 0 lies below the pad surface */
  double ea;               /* axial rigidity E A [F] (or area x modulus in the case file) */
  double free_length;      /* unbonded length L_u [L] (stiffness EA/L_u); <= 0: the anchor
                              distance at rest */
  double prestress;        /* F_PT [F], the force at rest (upright) */
  double yield_force;      /* F_y [F]; <= 0: elastic.  Beyond it the strand yields and loses
                              prestress (elastic-plastic, viscoplastic regularisation) */
  double yield_time;       /* relaxation time of yielding [s]; <= 0: T_v / 20 */
} wr_tendon_def;

/* ---- flexible column (bending modes; include/winkrock/modes.h) ---------- */
#define WR_MAX_MODES 16

enum { WR_MODAL_DAMPING_RATIOS = 0, WR_MODAL_DAMPING_STIFFNESS = 1 };

typedef struct wr_flex_def {
  double modulus;     /* column Young's modulus E [F/L^2]; <= 0: rigid column */
  double ei_factor;   /* effective EI / gross EI (cracked section), default 1 */
  int elements;       /* beam elements over the height (default 40) */
  int modes;          /* modes kept (default 0 = rigid) */
  double damping[WR_MAX_MODES]; /* modal damping ratios (default 0.02) */
  int damping_law;    /* WR_MODAL_DAMPING_RATIOS (default): damping[k] is mode k's ratio;
                         WR_MODAL_DAMPING_STIFFNESS: stiffness-proportional (Rayleigh beta),
                         zeta_k = damping[0] omega_k / omega_1 (wr_modal_damping) */
  int axial_modes;    /* fixed-base axial modes of the column kept (default 0; docs/axial.md) */
  double axial_damping; /* their modal damping ratio (default 0.02) */
} wr_flex_def;

/* ---- attached mass on a flexible connection (src/attached.c) ----------- */
/* A point mass that belongs to the body but moves relative to it along the
 * body's x axis by u (body frame: (x + u, y)) on a spring-dashpot.  The
 * body's mass, CG and inertia (wr_body_def) are the totals with u = 0; the
 * carrier is the body without the point mass. */
typedef struct wr_attached_def {
  int enabled;        /* 0: no attached mass (default) */
  int block;          /* 1-based index into the geometry's blocks (its mass and centre);
                         0: mass, x, y given */
  double mass;        /* m_a [M] (NaN: not given) */
  double x, y;        /* body-frame position of the mass at u = 0 [L] (NaN: not given) */
  double frequency;   /* f_a [Hz] with the body held fixed: k_a = m_a (2 pi f_a)^2 (required) */
  double damping;     /* zeta_a: c_a = 2 zeta_a m_a 2 pi f_a (default 0.02) */
} wr_attached_def;
wr_attached_def wr_default_attached_def(void);

/* ---- sensors, initial state, solver ------------------------------------ */
typedef struct wr_sensor_def {
  char name[24];
  double x, y;   /* body-frame position [L] */
  int bottom;    /* a bottom-edge LED: used for the LED-style neutral axis (na_led) */
} wr_sensor_def;

typedef struct wr_initial_def {
  double drift;  /* initial top lateral drift (ITLD) as a fraction: theta0 = drift [rad] */
} wr_initial_def;

typedef enum wr_formulation {
  WR_FORMULATION_FULL = 0,      /* spring forces f_n, f_t as algebraic unknowns */
  WR_FORMULATION_CONDENSED = 1  /* spring forces explicit functions of the state */
} wr_formulation;
typedef enum wr_tangential_element {
  WR_TANGENTIAL_SPRINGS = 0,    /* one tangential spring-dashpot per spring (its e an unknown) */
  WR_TANGENTIAL_LUMPED = 1      /* one for the base, capped by mu times the total normal force
                                   (condensed only) */
} wr_tangential_element;

typedef struct wr_solver_def {
  wr_formulation formulation;   /* full (default) or condensed: docs/condensed.md */
  wr_tangential_element tangential; /* springs (default) or lumped */
  double rtol;          /* IDA relative tolerance (default 1e-6) */
  double atol_angle;    /* absolute tolerance on theta [rad] (default 1e-9) */
  double duration;      /* [s] */
  double output_rate;   /* rows per second (default 1000) */
  long max_steps;       /* IDA steps per output interval (default 50000) */
  int klu_ordering;     /* 0 AMD (default), 1 COLAMD, 2 natural */
  int suppress_alg;     /* exclude the algebraic forces from the error test (default 1) */
  int body_weighting;   /* body states weigh as if alone in the WRMS norm (default 1) */
  int max_nonlin_iters; /* Newton iterations per step before IDA cuts h (default 8) */
  double balance_tolerance; /* energy balance error (of the released energy) above which a run is flagged (default 1e-3) */
  int no_energy;        /* 1: no energy quadratures (the fits' runs, which read theta, forces and
                           sensors only): the dissipated-energy columns (D_*, W_input) and balance_error, every row,
                           are NaN and stats.max_balance_error is NaN (default 0) */
} wr_solver_def;
wr_solver_def wr_default_solver_def(void);

typedef struct wr_model_def {
  wr_units units;
  wr_body_def body;
  wr_pad_def pad;
  wr_initial_def initial;
  wr_solver_def solver;
  int n_sensors;
  wr_sensor_def sensors[WR_MAX_SENSORS];
  int n_tendons;
  wr_tendon_def tendons[WR_MAX_TENDONS];
  wr_flex_def flex;      /* column flexibility: modes > 0 couples bending modes to the rocking */
  wr_attached_def attached; /* a mass on a flexible connection (enabled = 1) */
  int has_geometry;      /* the body was given by geometry (needed for the modes) */
  wr_geometry_def geometry;
  double cor_rigid;      /* COR for the rigid models; <= 0: Housner Eq 2-15 */
  double mfrm_c;         /* MFRM c [F L s] (Eq 3-24) */
  double mfrm_r;         /* MFRM recovery r' (Eq 3-25) */
  double r_pt;           /* r_PT for the modified SRM-CR (Eq 4-16/4-17); <= 0: the Winkler
                            model's static value at the initial drift (compare) */
  wr_ground_def ground;  /* ground motion (include/winkrock/ground.h); none by default */
  char name[64];
} wr_model_def;
wr_model_def wr_default_model_def(void);

/* ---- the model handle --------------------------------------------------- */
typedef struct wr_model wr_model;

wr_status wr_model_create(const wr_model_def *def, wr_model **out, wr_error *err);
void wr_model_destroy(wr_model *m);

/* Solver statistics of one run. */
typedef struct wr_stats {
  long steps, res_evals, jac_evals, nonlin_iters, err_test_fails, conv_fails;
  long nnz;          /* Jacobian non-zeros */
  long neq;          /* unknowns */
  double wall_seconds;
  double energy_released; /* energy available at release above the upright rest state [F L] */
  double energy_ref; /* what the balance is relative to: the released energy, at least the
                        weight times one position tolerance [F L] */
  double max_balance_error; /* max |E(t) - E(0)| / energy_ref */
  double peak_stress;      /* largest contact stress on the base over the outputs [F/L^2] */
  double peak_stress_t;    /* when [s] */
  double max_set;          /* a plastic pad's largest permanent set at the end [L] */
} wr_stats;

typedef struct wr_result {
  wr_status status;  /* WR_OK, WR_OVERTURNED or the error that stopped the run */
  wr_table series;   /* one row per output time (see docs/outputs.md) */
  wr_table solver_log; /* one row per output time: IDA's cumulative counters (steps,
                          residuals, Jacobians, Newton iterations, convergence and
                          error-test failures) and its last step size and order,
                          to see where a run spends its steps (docs/performance.md) */
  wr_stats stats;
  double t_end;      /* last time reached */
  int overturn_impacts; /* WR_OVERTURNED: the sign changes of theta before it (0: without an impact) */
} wr_result;
void wr_result_free(wr_result *r);

/* Windows for wr_series_impacts_fitted on this model's output (and on the
 * rigid models' run from the same case, so that compare reads both alike):
 * guard = 4 T_v, window = 20 T_v [s], T_v = 2 pi sqrt(M / (k_w B)) the
 * period of the pad's vertical mode (System 1 on grout: 2.2 and 11 ms).
 * The impact pulse lasts well under T_v; the ringing it leaves is averaged
 * over ~20 periods by the line fit.  With flexible-column modes the window
 * is at least two periods of the first mode, whose lightly damped vibration
 * rides on theta_dot for the whole half cycle (System 2: 86 ms; the SRM's
 * own COR 0.9376 still reads back to four digits). */
void wr_model_impact_windows(const wr_model_def *d, double *guard, double *window);

/* Integrate from the static equilibrium at the initial drift.  On failure the
 * rows computed so far stay in r->series and r->status/err say what stopped
 * the run (with the time). */
wr_status wr_model_run(wr_model *m, wr_result *r, wr_error *err);

/* Static response on the springs (no dynamics): the body held at rotation
 * theta (base centre held at x = 0) under its weight, its tendons and an
 * extra downward force `extra_load` [F] through the base centre.  Returns contact length [L], centre of pressure
 * (body-frame s) [L] and the base moment about the base centre [F L]. */
typedef struct wr_static_state {
  double theta, yg, contact_length, cop, moment, vertical_force;
  double tendon_force;      /* sum of the tendon forces [F] */
  double tendon_elongation; /* elongation of tendon 0 over rest [L] (NaN without tendons) */
} wr_static_state;
wr_status wr_model_static_tilt(const wr_model *m, double theta, double extra_load,
                               wr_static_state *out, wr_error *err);

/* Quasi-static pushover: the jack-held static equilibrium at each drift
 * (theta = drift), as the dynamic runs start from.  Writes one row per drift:
 * drift, theta, top_disp, jack_force (horizontal, at the top centre; for a
 * frictionless pad the moment of the holding couple), base_moment (pad
 * forces about the base centre), Fv, Fh, contact_length, na_edge, cop,
 * rot_centre (the base-line point that did not move vertically since the
 * previous drift: the rotation centre of that step), tendon_force (sum),
 * tendon_elong and r_pt = elong/(b theta) of tendon 1, peak_stress, pad_set
 * and na_led (the zero of the least-squares line through the bottom LEDs'
 * vertical displacements from the upright rest, as the series' na_led and
 * the tests' LEDs: a secant from rest, where rot_centre is a step's).
 * `out` is initialised here and must be freed with wr_table_free. */
wr_status wr_model_pushover(const wr_model *m, const double *drifts, int n, wr_table *out,
                            wr_error *err);

/* Elongation of tendon j for a rigid body rotating by theta about its corner
 * on a rigid base (the rigid-corner reference of Eq 4-10, with the strand's
 * true geometry: b theta to first order) [L]. NaN for a bad index. */
double wr_tendon_rigid_elongation(const wr_model_def *d, int j, double theta);

const wr_model_def *wr_model_get_def(const wr_model *m);
long wr_model_neq(const wr_model *m);

#ifdef __cplusplus
}
#endif
#endif
