/* The model handle: defaults, validation at the door, create/destroy. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dae.h"
#include "winkrock/modes.h"
#include "winkrock/record.h"

wr_solver_def wr_default_solver_def(void) {
  wr_solver_def s;
  memset(&s, 0, sizeof s);
  s.formulation = WR_FORMULATION_CONDENSED; /* test_condensed: within the contract on every bundled case */
  s.rtol = 1e-6;
  s.atol_angle = 1e-9;
  s.duration = 5.0;
  s.output_rate = 1000.0;
  s.max_steps = 50000;
  s.klu_ordering = 0;
  s.suppress_alg = 1;
  s.body_weighting = 1;
  s.max_nonlin_iters = 8;
  s.balance_tolerance = 1e-3;
  return s;
}

wr_model_def wr_default_model_def(void) {
  wr_model_def d;
  memset(&d, 0, sizeof d);
  d.units = wr_units_get(WR_UNITS_KIP_IN_S);
  d.body = wr_default_body_def();
  d.pad = wr_default_pad_def();
  d.solver = wr_default_solver_def();
  d.flex.ei_factor = 1.0;
  d.flex.elements = 40;
  for (int k = 0; k < WR_MAX_MODES; ++k) d.flex.damping[k] = 0.02;
  d.flex.axial_modes = 0;
  d.flex.axial_damping = 0.02;
  d.attached = wr_default_attached_def();
  d.ground.h = wr_default_motion_def();
  d.ground.v = wr_default_motion_def();
  d.initial.drift = 0.0;
  d.cor_rigid = 0.0;
  d.mfrm_r = 0.0;
  return d;
}

#define REQUIRE(cond, field, ...)                                             \
  do {                                                                        \
    if (!(cond)) return wr_error_set(err, WR_ERR_INPUT, field, NAN, __VA_ARGS__); \
  } while (0)

static wr_status validate(const wr_model_def *d, wr_error *err) {
  const wr_body_def *b = &d->body;
  const wr_pad_def *p = &d->pad;
  const wr_solver_def *s = &d->solver;
  REQUIRE(isfinite(d->units.g) && d->units.g > 0, "units", "gravity must be positive");
  REQUIRE(isfinite(b->mass) && b->mass > 0, "body.mass", "mass must be positive, got %g", b->mass);
  REQUIRE(isfinite(b->inertia_cg) && b->inertia_cg > 0, "body.inertia_cg",
          "inertia about the CG must be positive, got %g", b->inertia_cg);
  REQUIRE(isfinite(b->half_width) && b->half_width > 0, "body.width",
          "base width must be positive, got %g", 2 * b->half_width);
  REQUIRE(isfinite(b->cg_y) && b->cg_y > 0, "body.cg_y", "CG height must be positive, got %g",
          b->cg_y);
  REQUIRE(isfinite(b->cg_x) && fabs(b->cg_x) < b->half_width, "body.cg_x",
          "CG offset %g must lie within the base half-width %g", b->cg_x, b->half_width);
  REQUIRE(isfinite(b->height) && b->height > 0, "body.height", "height must be positive, got %g",
          b->height);
  REQUIRE(isfinite(b->rayleigh_alpha) && b->rayleigh_alpha >= 0, "body.rayleigh_alpha",
          "Rayleigh ALPHA must be >= 0, got %g", b->rayleigh_alpha);
  REQUIRE(isfinite(b->falling_damping) && b->falling_damping >= 0, "body.falling_damping",
          "falling damping c must be >= 0, got %g", b->falling_damping);
  REQUIRE(isfinite(b->falling_gate) && b->falling_gate >= 0, "body.falling_gate",
          "falling gate theta_s must be >= 0 (0: the pad's uplift rotation), got %g",
          b->falling_gate);
  double depth = p->depth > 0 ? p->depth : b->depth;
  REQUIRE(isfinite(depth) && depth > 0, "pad.depth",
          "pad depth must be positive (give pad.depth or the column depth), got %g", depth);
  REQUIRE(isfinite(p->modulus) && p->modulus > 0, "pad.modulus",
          "pad modulus must be positive, got %g", p->modulus);
  REQUIRE(isfinite(p->thickness) && p->thickness > 0, "pad.thickness",
          "pad thickness must be positive, got %g", p->thickness);
  REQUIRE(p->n_springs >= 2 && p->n_springs <= 1000000, "pad.springs",
          "need 2 to 1e6 springs, got %d", p->n_springs);
  REQUIRE(p->spacing >= WR_SPACING_UNIFORM && p->spacing <= WR_SPACING_POWER, "pad.spacing",
          "unknown spacing");
  REQUIRE(isfinite(p->spacing_power) && p->spacing_power >= 1, "pad.spacing_power",
          "spacing power must be >= 1, got %g", p->spacing_power);
  REQUIRE(p->integration == WR_INTEGRATION_POINT || p->integration == WR_INTEGRATION_CELL,
          "pad.integration", "unknown integration (point or cell)");
  REQUIRE(p->law >= WR_DASHPOT_NONE && p->law <= WR_DASHPOT_HUNT_CROSSLEY, "pad.damping_law",
          "unknown damping law");
  REQUIRE(isfinite(p->damping_ratio) && p->damping_ratio >= 0, "pad.damping_ratio",
          "damping ratio must be >= 0, got %g", p->damping_ratio);
  REQUIRE(isfinite(p->hc_alpha) && p->hc_alpha >= 0, "pad.hc_alpha",
          "Hunt-Crossley alpha must be >= 0, got %g", p->hc_alpha);
  REQUIRE(p->hc_alpha == 0 || p->law == WR_DASHPOT_HUNT_CROSSLEY, "pad.hc_alpha",
          "hc_alpha needs damping_law: hunt-crossley");
  REQUIRE(isfinite(p->tangential_ratio) && p->tangential_ratio >= 0, "pad.tangential_ratio",
          "tangential stiffness ratio must be >= 0, got %g", p->tangential_ratio);
  REQUIRE(isfinite(p->tangential_damping_ratio), "pad.tangential_damping_ratio",
          "tangential damping ratio must be finite");
  REQUIRE(isfinite(p->friction) && p->friction >= 0, "pad.friction",
          "friction coefficient must be >= 0, got %g", p->friction);
  REQUIRE(isfinite(p->slip_time) && p->slip_time >= 0, "pad.slip_time",
          "slip time must be >= 0, got %g", p->slip_time);
  {
    double aL = atan2(b->half_width + b->cg_x, b->cg_y), aR = atan2(b->half_width - b->cg_x, b->cg_y);
    REQUIRE(isfinite(p->inclination) && p->inclination < aL && -p->inclination < aR,
            "pad.inclination",
            "inclination %g rad must be finite and smaller than the slenderness angles (%.4f, "
            "%.4f rad): the body could not stand",
            p->inclination, aL, aR);
  }
  REQUIRE(isfinite(p->left_factor) && p->left_factor > 0, "pad.left_factor",
          "stiffness factor must be positive, got %g", p->left_factor);
  REQUIRE(isfinite(p->right_factor) && p->right_factor > 0, "pad.right_factor",
          "stiffness factor must be positive, got %g", p->right_factor);
  REQUIRE(isfinite(p->strength) && p->strength >= 0, "pad.strength",
          "pad strength must be >= 0 (0: not given), got %g", p->strength);
  REQUIRE(!p->plastic || p->strength > 0, "pad.plastic",
          "a plastic pad needs its strength: give pad.strength (> 0, a stress [F/L^2])");
  REQUIRE(isfinite(p->yield_time) && p->yield_time >= 0, "pad.yield_time",
          "pad yield time must be >= 0, got %g", p->yield_time);
  REQUIRE(!p->plastic || !(d->solver.formulation == WR_FORMULATION_CONDENSED &&
                           d->solver.tangential == WR_TANGENTIAL_LUMPED),
          "pad.plastic", "a plastic pad has a permanent set per spring; the lumped tangential element "
          "(solver.tangential: lumped) is not available with it: use tangential: springs");
  if (p->compliance_modulus != 0) {
    double ef = p->foundation_modulus > 0 ? p->foundation_modulus : p->compliance_modulus;
    double nf = p->foundation_poisson >= 0 ? p->foundation_poisson : p->compliance_poisson;
    REQUIRE(isfinite(p->compliance_modulus) && p->compliance_modulus > 0, "pad.compliance.modulus",
            "the toe's modulus must be positive, got %g", p->compliance_modulus);
    REQUIRE(isfinite(p->foundation_modulus) && p->foundation_modulus >= 0, "pad.compliance.foundation_modulus",
            "the foundation's modulus must be positive (or left out: the toe's), got %g", p->foundation_modulus);
    REQUIRE(isfinite(ef) && ef > 0, "pad.compliance.foundation_modulus", "the foundation's modulus must be positive");
    REQUIRE(isfinite(p->compliance_poisson) && p->compliance_poisson >= 0 && p->compliance_poisson < 0.5,
            "pad.compliance.poisson", "Poisson's ratio must lie in [0, 0.5), got %g", p->compliance_poisson);
    REQUIRE(isfinite(nf) && nf < 0.5, "pad.compliance.foundation_poisson",
            "Poisson's ratio must lie in [0, 0.5), got %g", nf);
    /* the log kernel ln(R/|x - s|) is positive definite on the base (length 2b)
     * only while 2b < 4R (the interval's logarithmic capacity is 2b/4) */
    REQUIRE(isfinite(p->foundation_depth) && p->foundation_depth > 0.5 * b->half_width,
            "pad.compliance.foundation_depth",
            "the foundation's reference depth must exceed a quarter of the base width (%g), got %g: the "
            "half-plane's compliance is not positive definite below it",
            0.5 * b->half_width, p->foundation_depth);
    REQUIRE(!p->plastic, "pad.compliance",
            "the compliance is not available with a plastic pad (pad.plastic) yet");
    REQUIRE(p->integration == WR_INTEGRATION_CELL, "pad.integration",
            "the compliance needs cell integration (pad.integration: cell): with point springs, whose "
            "elastic forces are piecewise linear, the sinks' Newton stalls on soft foundations (a 20 ksi "
            "foundation's static state did not converge)");
    REQUIRE(!(d->solver.formulation == WR_FORMULATION_CONDENSED && d->solver.tangential == WR_TANGENTIAL_LUMPED),
            "pad.compliance", "the compliance is not available with the lumped tangential element "
            "(solver.tangential: lumped) yet: use tangential: springs");
    REQUIRE(p->n_springs <= 1024, "pad.springs",
            "with pad.compliance the springs are coupled through a dense %d x %d matrix: at most 1024 springs",
            p->n_springs, p->n_springs);
  }
  REQUIRE(p->n_profile >= 0 && p->n_profile <= WR_MAX_PROFILE, "pad.profile",
          "at most %d profile points", WR_MAX_PROFILE);
  for (int i = 0; i < p->n_profile; ++i) {
    REQUIRE(isfinite(p->profile_s[i]) && fabs(p->profile_s[i]) <= 1 &&
                (i == 0 || p->profile_s[i] > p->profile_s[i - 1]),
            "pad.profile", "profile positions s/b must increase within [-1, 1] (point %d)", i);
    REQUIRE(isfinite(p->profile_factor[i]) && p->profile_factor[i] > 0, "pad.profile",
            "profile factors must be positive (point %d)", i);
  }
  REQUIRE(isfinite(d->initial.drift) && fabs(d->initial.drift) < 0.5, "initial.drift",
          "initial drift must be finite and below 0.5, got %g", d->initial.drift);
  REQUIRE(isfinite(s->rtol) && s->rtol > 0 && s->rtol < 1, "solver.rtol",
          "rtol must be in (0, 1), got %g", s->rtol);
  REQUIRE(isfinite(s->atol_angle) && s->atol_angle > 0, "solver.atol",
          "atol must be positive, got %g", s->atol_angle);
  REQUIRE(isfinite(s->duration) && s->duration > 0, "solver.duration",
          "duration must be positive, got %g", s->duration);
  /* at least one output interval (2 rows: fit's start-up run takes exactly 2) */
  REQUIRE(isfinite(s->output_rate) && s->output_rate > 0 && s->duration * s->output_rate < 5e7 &&
              s->duration * s->output_rate >= 1 - 1e-9,
          "solver.output_rate",
          "output rate must give 1 to 5e7 output intervals over solver.duration, got %g /s over %g s",
          s->output_rate, s->duration);
  REQUIRE(s->max_steps > 0, "solver.max_steps", "max_steps must be positive");
  REQUIRE(s->max_nonlin_iters >= 1 && s->max_nonlin_iters <= 100, "solver.max_nonlin_iters",
          "max_nonlin_iters must be 1..100");
  REQUIRE(isfinite(s->balance_tolerance) && s->balance_tolerance > 0, "solver.balance_tolerance",
          "balance tolerance must be positive");
  REQUIRE(isfinite(d->mfrm_c) && d->mfrm_c >= 0, "rigid.mfrm_c", "MFRM c must be >= 0, got %g", d->mfrm_c);
  REQUIRE(isfinite(d->mfrm_r) && d->mfrm_r >= 0 && d->mfrm_r <= 1, "rigid.mfrm_r",
          "MFRM recovery r' must be in [0, 1] (a fraction, Eq 3-25), got %g", d->mfrm_r);
  REQUIRE(s->formulation == WR_FORMULATION_FULL || s->formulation == WR_FORMULATION_CONDENSED,
          "solver.formulation", "formulation must be full or condensed");
  REQUIRE(s->tangential == WR_TANGENTIAL_SPRINGS ||
              (s->tangential == WR_TANGENTIAL_LUMPED && s->formulation == WR_FORMULATION_CONDENSED),
          "solver.tangential",
          "a lumped tangential element needs solver.formulation: condensed (got %s)",
          s->formulation == WR_FORMULATION_FULL ? "full" : "condensed");
  REQUIRE(s->klu_ordering >= 0 && s->klu_ordering <= 2, "solver.ordering",
          "KLU ordering must be amd, colamd or natural");
  REQUIRE(d->n_sensors >= 0 && d->n_sensors <= WR_MAX_SENSORS, "sensors", "at most %d sensors",
          WR_MAX_SENSORS);
  for (int i = 0; i < d->n_sensors; ++i)
    REQUIRE(isfinite(d->sensors[i].x) && isfinite(d->sensors[i].y), "sensors",
            "sensor %d position must be finite", i);
  REQUIRE(isfinite(d->cor_rigid) && d->cor_rigid <= 1, "rigid.cor", "COR must be <= 1");
  REQUIRE(isfinite(d->r_pt) && d->r_pt <= 1, "rigid.r_pt", "r_PT must be <= 1 (<= 0: from the Winkler model)");
  REQUIRE(d->flex.modes >= 0 && d->flex.modes <= WR_MAX_MODES, "flexible.modes",
          "flexible.modes must be 0..%d", WR_MAX_MODES);
  if (d->flex.modes > 0) {
    REQUIRE(d->has_geometry, "flexible.modes",
            "flexible modes need the body by geometry (body.column and blocks)");
    REQUIRE(isfinite(d->flex.modulus) && d->flex.modulus > 0, "flexible.modulus",
            "flexible.modulus must be positive, got %g", d->flex.modulus);
    for (int k = 0; k < d->flex.modes; ++k)
      REQUIRE(isfinite(d->flex.damping[k]) && d->flex.damping[k] >= 0, "flexible.damping",
              "modal damping ratio %d must be >= 0", k + 1);
  }
  REQUIRE(d->flex.axial_modes >= 0 && d->flex.modes + d->flex.axial_modes <= WR_MAX_MODES,
          "flexible.axial_modes", "flexible.axial_modes must be >= 0, with flexible.modes at most %d in all",
          WR_MAX_MODES);
  if (d->flex.axial_modes > 0) {
    REQUIRE(d->has_geometry, "flexible.axial_modes",
            "axial modes need the body by geometry (body.column and blocks)");
    REQUIRE(isfinite(d->flex.modulus) && d->flex.modulus > 0, "flexible.modulus",
            "flexible.modulus must be positive, got %g", d->flex.modulus);
    REQUIRE(isfinite(d->flex.axial_damping) && d->flex.axial_damping >= 0, "flexible.axial_damping",
            "axial modal damping ratio must be >= 0, got %g", d->flex.axial_damping);
    REQUIRE(d->n_tendons == 0, "flexible.axial_modes",
            "axial modes with tendons are not modelled yet (the strand's anchor would ride on the "
            "axial deflection): leave out flexible.axial_modes or the tendons");
  }
  for (int c = 0; c < 2; ++c) {
    const wr_motion_def *g = c ? &d->ground.v : &d->ground.h;
    const char *fld = c ? "ground.vertical" : "ground.horizontal";
    if (g->kind == WR_MOTION_NONE) continue;
    REQUIRE(g->kind == WR_MOTION_SAMPLES || g->kind == WR_MOTION_PULSE, fld, "unknown kind of ground motion");
    REQUIRE(isfinite(g->scale), fld, "ground motion scale must be finite, got %g", g->scale);
    REQUIRE(g->sign == 1 || g->sign == -1, fld, "ground motion sign must be 1 or -1, got %g", g->sign);
    REQUIRE(isfinite(g->start) && g->start >= 0, fld, "ground motion start must be >= 0 s, got %g", g->start);
    if (g->kind == WR_MOTION_PULSE) {
      REQUIRE(isfinite(g->amplitude), fld, "pulse amplitude must be finite, got %g", g->amplitude);
      REQUIRE(isfinite(g->frequency) && g->frequency > 0, fld, "pulse frequency must be > 0 Hz, got %g",
              g->frequency);
      REQUIRE(isfinite(g->cycles) && g->cycles > 0, fld, "pulse cycles must be > 0, got %g", g->cycles);
      REQUIRE(g->shape >= WR_PULSE_ONE_SINE && g->shape <= WR_PULSE_MP, fld, "unknown pulse shape");
      REQUIRE(g->shape != WR_PULSE_MP || (isfinite(g->gamma) && g->gamma > 1 && isfinite(g->phase)), fld,
              "the Mavroeidis-Papageorgiou pulse needs gamma > 1 and a finite phase, got %g, %g", g->gamma, g->phase);
    } else if (!g->path[0]) {
      REQUIRE(g->a && g->n >= 2 && isfinite(g->dt) && g->dt > 0, fld,
              "a sampled ground motion needs >= 2 samples at a step > 0");
    } else {
      REQUIRE(isfinite(g->to_accel) && g->to_accel > 0, fld,
              "a ground motion file needs its acceleration unit (to_accel: g for .AT2, g or 1 for a CSV)");
    }
  }
  if (d->ground.h.kind != WR_MOTION_NONE || d->ground.v.kind != WR_MOTION_NONE)
    REQUIRE(!d->attached.enabled, "ground", "ground motion with an attached mass is not modelled yet");
  if (d->attached.enabled) {
    const wr_attached_def *a = &d->attached;
    int given = isfinite(a->mass) || isfinite(a->x) || isfinite(a->y);
    REQUIRE(d->flex.modes == 0 && d->flex.axial_modes == 0, "attached",
            "an attached mass cannot be combined with flexible.modes: the block's mass is in the "
            "column's fixed-base modes, and a mass riding on the deflection is not modelled");
    if (a->block != 0) {
      REQUIRE(d->has_geometry, "attached.block",
              "attached.block needs the body by geometry (body.column and blocks); with a rigid "
              "body give attached.mass, x and y");
      REQUIRE(a->block >= 1 && a->block <= d->geometry.n_blocks, "attached.block",
              "unknown block %d: body.blocks has %d (counted from 1)", a->block,
              d->geometry.n_blocks);
      REQUIRE(!given, "attached.block", "give attached.block or mass, x and y, not both");
    } else {
      REQUIRE(isfinite(a->mass), "attached.mass",
              "attached needs mass (or weight), x and y, or a block of body.blocks");
      REQUIRE(isfinite(a->x), "attached.x", "attached.x (body-frame position [L]) is missing");
      REQUIRE(isfinite(a->y), "attached.y", "attached.y (body-frame position [L]) is missing");
    }
    double ma = a->block != 0 ? d->geometry.blocks[a->block - 1].mass : a->mass;
    REQUIRE(ma > 0 && ma < b->mass, "attached.mass",
            "the attached mass must be positive and below the body's mass %g, got %g", b->mass, ma);
    REQUIRE(isfinite(a->frequency) && a->frequency > 0, "attached.frequency",
            "attached.frequency f_a must be positive [Hz], got %g", a->frequency);
    REQUIRE(isfinite(a->damping) && a->damping >= 0, "attached.damping",
            "attached.damping zeta_a must be >= 0, got %g", a->damping);
  }
  REQUIRE(d->n_tendons >= 0 && d->n_tendons <= WR_MAX_TENDONS, "tendons", "at most %d tendons",
          WR_MAX_TENDONS);
  for (int j = 0; j < d->n_tendons; ++j) {
    const wr_tendon_def *t = &d->tendons[j];
    char f[40];
    snprintf(f, sizeof f, "tendons[%d]", j);
    REQUIRE(isfinite(t->body_x) && isfinite(t->body_y) && isfinite(t->found_x) &&
                isfinite(t->found_y),
            f, "tendon %d: anchor positions must be finite", j);
    REQUIRE(t->body_y > 0, f,
            "tendon %d: the body anchor (y = %g) must lie above the base (y > 0), inside the body",
            j, t->body_y);
    REQUIRE(t->found_y < 0, f,
            "tendon %d: the foundation anchor (y = %g) must lie below the pad surface (y < 0): it "
            "cannot sit inside the body's base",
            j, t->found_y);
    REQUIRE(isfinite(t->ea) && t->ea > 0, f, "tendon %d: EA (area x modulus) must be positive, got %g",
            j, t->ea);
    REQUIRE(isfinite(t->free_length) && t->free_length >= 0, f,
            "tendon %d: free length must be >= 0, got %g", j, t->free_length);
    REQUIRE(isfinite(t->prestress) && t->prestress >= 0, f,
            "tendon %d: prestress F_PT must be >= 0, got %g", j, t->prestress);
    REQUIRE(isfinite(t->yield_force) && (t->yield_force <= 0 || t->yield_force > t->prestress), f,
            "tendon %d: prestress %g is at or beyond the yield force %g", j, t->prestress,
            t->yield_force);
    REQUIRE(isfinite(t->yield_time) && t->yield_time >= 0, f, "tendon %d: yield_time must be >= 0", j);
  }
  return WR_OK;
}

/* the ground motion's samples into the model (read from its file if it has one) */
static wr_status load_ground(wr_model *m, wr_error *err) {
  for (int c = 0; c < 2; ++c) {
    const wr_motion_def *g = c ? &m->def.ground.v : &m->def.ground.h;
    wr_status st = wr_motion_load(g, c ? "ground.vertical" : "ground.horizontal", &m->gm[c], &m->gbuf[c], err);
    if (st != WR_OK) return st;
    if (g->kind != WR_MOTION_NONE) m->ground = 1;
  }
  return WR_OK;
}

void wr_model_set_time(wr_model *m, double t) {
  if (!m->ground) return;
  double ah = wr_motion_acc(&m->gm[0], t), av = wr_motion_acc(&m->gm[1], t);
  double beta = m->def.pad.inclination, g = m->def.units.g;
  /* the foundation frame is the world's turned by beta (gravity (0, -g) ->
   * (-g sin beta, -g cos beta)); the inertial load -a_g joins gravity */
  m->ag_h = ah;
  m->ag_v = av;
  m->gx = -ah * cos(beta) - (g + av) * sin(beta);
  m->gy = ah * sin(beta) - (g + av) * cos(beta);
}

wr_status wr_model_create(const wr_model_def *def, wr_model **out, wr_error *err) {
  wr_error_clear(err);
  if (!def || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  *out = NULL;
  wr_status st = validate(def, err);
  if (st != WR_OK) return st;
  wr_model *m = calloc(1, sizeof *m);
  if (!m) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  m->def = *def;
  double beta = def->pad.inclination, g = def->units.g;
  m->gx = m->gx0 = -g * sin(beta);
  m->gy = m->gy0 = -g * cos(beta);
  st = load_ground(m, err);
  if (st != WR_OK) goto fail;
  st = wr_foundation_build(m, err);
  if (st != WR_OK) goto fail;
  /* the upright rest pose, with the tendons pulling exactly F_PT; it defines
   * the tendons' rest lengths (zero elongation) */
  m->tdn.n = def->n_tendons;
  for (int j = 0; j < def->n_tendons; ++j) {
    m->tdn.ax[j] = def->tendons[j].found_x; /* base centre at x = 0 at rest */
    m->tdn.ay[j] = def->tendons[j].found_y;
  }
  m->rest_xg = def->body.cg_x;
  m->rest_yg = wr_static_vertical(m, 0.0, m->rest_xg, 0.0, 1);
  if (!isfinite(m->rest_yg)) {
    st = wr_error_set(err, WR_ERR_STATIC, "pad.compliance", NAN,
                      "the upright rest on the pad could not be solved (the sinks of the toe and the "
                      "foundation did not converge)");
    goto fail;
  }
  st = wr_tendons_build(m, m->rest_xg, m->rest_yg, err);
  if (st != WR_OK) goto fail;
  st = wr_flex_build(m, err);
  if (st != WR_OK) goto fail;
  m->flx.off = WR_NBODY + m->fnd.nunk + (long)m->tdn.per * m->tdn.n;
  st = wr_attached_build(m, err);
  if (st != WR_OK) goto fail;
  m->att.off = m->flx.off + 2L * m->flx.n;
  st = wr_falling_build(m, err);
  if (st != WR_OK) goto fail;
  m->neq = m->att.off + (m->att.on ? 2 : 0);
  st = wr_dae_build_pattern(m, err);
  if (st != WR_OK) goto fail;
  /* overturning: well past the tipping angle about either corner */
  const wr_body_def *b = &def->body;
  double aL = atan2(b->half_width + b->cg_x, b->cg_y), aR = atan2(b->half_width - b->cg_x, b->cg_y);
  m->theta_over_pos = aL - beta + 0.25 * aL;
  m->theta_over_neg = aR + beta + 0.25 * aR;
  /* under a ground motion a body can come back from beyond its static
   * tipping angle: it has overturned when it lies past pi/2 (docs/ground.md) */
  if (m->ground) m->theta_over_pos = m->theta_over_neg = M_PI / 2;
  *out = m;
  return WR_OK;
fail:
  wr_model_destroy(m);
  return st;
}

void wr_model_destroy(wr_model *m) {
  if (!m) return;
  free(m->gbuf[0]);
  free(m->gbuf[1]);
  wr_foundation_free(&m->fnd);
  wr_flex_free(&m->flx);
  free(m->colptr);
  free(m->rowval);
  free(m->slot);
  free(m);
}

const wr_model_def *wr_model_get_def(const wr_model *m) { return m ? &m->def : NULL; }
long wr_model_neq(const wr_model *m) { return m ? m->neq : 0; }

void wr_result_free(wr_result *r) {
  if (!r) return;
  wr_table_free(&r->series);
  wr_table_free(&r->solver_log);
}

void wr_model_impact_windows(const wr_model_def *d, double *guard, double *window) {
  wr_rigid_props p = wr_body_rigid_props(&d->body, d->units.g);
  double depth = d->pad.depth > 0 ? d->pad.depth : d->body.depth;
  double kwB = d->pad.modulus * depth / d->pad.thickness * 2 * d->body.half_width;
  double Tv = kwB > 0 && p.mass > 0 ? 2 * M_PI * sqrt(p.mass / kwB) : 0.0;
  if (!(Tv > 0) || !isfinite(Tv)) Tv = 1e-3; /* no pad (rigid models alone): 1 ms */
  *guard = 4 * Tv;
  *window = 20 * Tv;
  /* a flexible column vibrates in its first mode after every impact, lightly
   * damped, over the whole half cycle: the fit then spans two of its periods */
  if (d->flex.modes > 0 && d->has_geometry && d->flex.modulus > 0) {
    wr_modes md;
    wr_error e;
    if (wr_column_modes(&d->geometry, &d->flex, 1, &md, &e) == WR_OK) {
      if (md.omega[0] > 0) *window = fmax(*window, 2 * (2 * M_PI / md.omega[0]));
      wr_modes_free(&md);
    }
  }
}
