/* Shared fixtures for the tests: the thesis System 1 specimen built from
 * geometry (Kalliontzis 2014, section 3.5.1 and Table 3-1). */
#ifndef WR_TEST_COMMON_H
#define WR_TEST_COMMON_H
#include <stdlib.h>
#include <string.h>

#include "winkrock/model.h"

static inline wr_model_def system1_def(double drift, int n_springs) {
  wr_model_def d = wr_default_model_def();
  wr_geometry_def g;
  memset(&g, 0, sizeof g);
  double grav = d.units.g;
  g.width = 14; g.height = 66; g.depth = 14; g.mass = 1.18 / grav;
  g.n_blocks = 1;
  g.blocks[0] = (wr_block_def){50, 12, 50, 2.38 / grav, 0.0, 36.5};
  wr_error err;
  if (wr_body_from_geometry(&g, &d.body, &err) != WR_OK) abort();
  d.pad.modulus = 6000; d.pad.thickness = 1; d.pad.depth = 14;
  d.pad.n_springs = n_springs;
  d.initial.drift = drift;
  return d;
}

/* a column (14 x 66 x 14 in, 1.18 kip) with the 50 x 12 x 50 in, 2.38 kip
 * block at `block_bottom` (System 1: 36.5; System 2: 54), by geometry, on the
 * grout pad (N = 32), with `modes` bending and `axial` axial modes of a
 * column of modulus E */
static inline wr_model_def column_block_def(double block_bottom, int modes, int axial, double modulus) {
  wr_model_def d = wr_default_model_def();
  double g = d.units.g;
  wr_geometry_def ge;
  memset(&ge, 0, sizeof ge);
  ge.width = 14; ge.height = 66; ge.depth = 14; ge.mass = 1.18 / g;
  ge.n_blocks = 1;
  ge.blocks[0] = (wr_block_def){50, 12, 50, 2.38 / g, 0.0, block_bottom};
  wr_error err;
  if (wr_body_from_geometry(&ge, &d.body, &err) != WR_OK) abort();
  d.has_geometry = 1;
  d.geometry = ge;
  d.pad.modulus = 6000; d.pad.thickness = 1; d.pad.depth = 14; d.pad.n_springs = 32;
  d.initial.drift = 0.02;
  d.flex.modulus = modulus;
  d.flex.modes = modes;
  d.flex.axial_modes = axial;
  return d;
}

#include <stdio.h>

#include "winkrock/case.h"

/* a bundled case with its geometry carried into the definition */
static inline wr_model_def load_case_def(const char *path) {
  wr_case c;
  wr_error e;
  if (wr_case_load(path, &c, &e) != WR_OK) {
    printf("FAIL loading %s: %s\n", path, e.message);
    exit(1);
  }
  c.model.has_geometry = c.has_geometry;
  c.model.geometry = c.geometry;
  return c.model;
}
#include "winkrock/rigid.h"

/* d upright at rest under the PEER record at `path` (g), scaled */
static inline void set_record(wr_model_def *d, const char *path, double scale) {
  d->initial.drift = 0;
  d->ground.h = wr_default_motion_def();
  d->ground.h.kind = WR_MOTION_SAMPLES;
  snprintf(d->ground.h.path, sizeof d->ground.h.path, "%s", path);
  d->ground.h.to_accel = d->units.g;
  d->ground.h.scale = scale;
}

/* max |theta| / alpha of Housner's SRM (upright at rest) under the model's
 * horizontal ground motion, its samples loaded from its file */
static inline double srm_ground_peak(const wr_model_def *d, double duration) {
  wr_rigid_def rd = wr_model_rigid_def(d, WR_RIGID_SRM);
  wr_motion_def gm;
  double *buf = NULL;
  wr_error e;
  if (wr_motion_load(&d->ground.h, "ground.horizontal", &gm, &buf, &e) != WR_OK) return NAN;
  rd.ground_h = &gm;
  rd.theta0 = 0.0;
  rd.duration = duration;
  wr_table t;
  wr_rigid_run(&rd, &t, &e);
  double pk = 0;
  int ct = wr_table_col(&t, "theta");
  for (size_t i = 0; ct >= 0 && i < t.nrows; ++i) pk = fmax(pk, fabs(wr_table_at(&t, i, ct)));
  wr_table_free(&t);
  free(buf);
  return pk / wr_body_rigid_props(&d->body, d->units.g).alpha;
}

#endif
