/* Case-file reader on libyaml's document API.  The schema lives in
 * docs/case-format.md; each section's allowed keys are listed here once and
 * any other key is an error naming it. */
#include "winkrock/case.h"
#include "winkrock/record.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

typedef struct parser {
  yaml_document_t doc;
  wr_error *err;
  wr_case *c;
  /* byte offsets of the scalars that carry an explicit tag (`!!str 6000`):
   * the document API gives an untagged plain scalar the str tag too, so
   * only the event stream tells them apart (collect_tagged) */
  size_t *tagged;
  size_t n_tagged;
  const char *path;  /* the case file (relative record paths are from its folder), or NULL */
} parser;

static yaml_node_t *node(parser *p, int id) { return yaml_document_get_node(&p->doc, id); }

#define TRY_DUP(x)                                                                                 \
  do {                                                                                             \
    wr_status st_ = (x);                                                                           \
    if (st_ != WR_OK) return st_;                                                                  \
  } while (0)

static const char *scalar(yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static yaml_node_t *map_get(parser *p, yaml_node_t *map, const char *key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; ++pr) {
    const char *k = scalar(node(p, pr->key));
    if (k && strcmp(k, key) == 0) return node(p, pr->value);
  }
  return NULL;
}

/* Duplicate keys anywhere in the document are errors naming both lines
 * (libyaml keeps both; map_get would take the first silently: a later
 * `modulus:` or a second `initial:` section was ignored).  `path` is the
 * section the mapping sits in. */
static wr_status check_duplicates(parser *p, yaml_node_t *n, const char *path, int depth) {
  if (!n || depth > 64) return WR_OK;
  if (n->type == YAML_SEQUENCE_NODE) {
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; ++it)
      TRY_DUP(check_duplicates(p, node(p, *it), path, depth + 1));
    return WR_OK;
  }
  if (n->type != YAML_MAPPING_NODE) return WR_OK;
  for (yaml_node_pair_t *a = n->data.mapping.pairs.start; a < n->data.mapping.pairs.top; ++a) {
    const char *ka = scalar(node(p, a->key));
    char sub[160];
    snprintf(sub, sizeof sub, "%s%s%s", path, *path ? "." : "", ka ? ka : "?");
    for (yaml_node_pair_t *b = a + 1; ka && b < n->data.mapping.pairs.top; ++b) {
      const char *kb = scalar(node(p, b->key));
      if (kb && strcmp(ka, kb) == 0)
        return wr_error_set(p->err, WR_ERR_CASE, sub, NAN,
                            "duplicate key '%s'%s%s%s (lines %lu and %lu): give it once", ka,
                            *path ? " in '" : "", path, *path ? "'" : "",
                            (unsigned long)node(p, a->key)->start_mark.line + 1,
                            (unsigned long)node(p, b->key)->start_mark.line + 1);
    }
    TRY_DUP(check_duplicates(p, node(p, a->value), sub, depth + 1));
  }
  return WR_OK;
}

/* every key of `map` must be in the NULL-terminated list */
static wr_status check_keys(parser *p, yaml_node_t *map, const char *section, const char *const *allowed) {
  if (!map) return WR_OK;
  if (map->type != YAML_MAPPING_NODE)
    return wr_error_set(p->err, WR_ERR_CASE, section, NAN, "'%s' must be a mapping", section);
  for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; ++pr) {
    const char *k = scalar(node(p, pr->key));
    int ok = 0;
    for (const char *const *a = allowed; k && *a; ++a)
      if (strcmp(k, *a) == 0) ok = 1;
    if (!ok) {
      char f[96];
      snprintf(f, sizeof f, "%s%s%s", section, *section ? "." : "", k ? k : "?");
      return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "unknown key '%s' in '%s' (line %lu)",
                          k ? k : "?", *section ? section : "top level",
                          (unsigned long)node(p, pr->key)->start_mark.line + 1);
    }
  }
  return WR_OK;
}

/* number at map[key]; *present = 0 if absent.  NaN/inf/garbage are errors. */
static wr_status get_num(parser *p, yaml_node_t *map, const char *section, const char *key,
                         double *out, int *present) {
  char f[96];
  snprintf(f, sizeof f, "%s.%s", section, key);
  yaml_node_t *n = map_get(p, map, key);
  if (present) *present = n != NULL;
  if (!n) return WR_OK;
  const char *s = scalar(n);
  if (!s)
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "'%s' must be a number (line %lu)", f,
                        (unsigned long)n->start_mark.line + 1);
  if (n->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
      n->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE)
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN,
                        "'%s' must be a number, got the quoted string '%s' (line %lu): drop the quotes", f,
                        s, (unsigned long)n->start_mark.line + 1);
  for (size_t k = 0; k < p->n_tagged; ++k) {
    const char *tag = n->tag ? (const char *)n->tag : "";
    if (p->tagged[k] != n->start_mark.index || !strcmp(tag, YAML_INT_TAG) || !strcmp(tag, YAML_FLOAT_TAG)) continue;
    const char *yp = "tag:yaml.org,2002:";
    int core = !strncmp(tag, yp, strlen(yp));
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN,
                        "'%s' must be a number, got '%s' tagged %s%s (line %lu): drop the tag", f, s,
                        core ? "!!" : "", core ? tag + strlen(yp) : tag, (unsigned long)n->start_mark.line + 1);
  }
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  while (*end == ' ') ++end;
  if (end == s || *end || errno == ERANGE || !isfinite(v))
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN,
                        "'%s' must be a finite number, got '%s' (line %lu)", f, s,
                        (unsigned long)n->start_mark.line + 1);
  *out = v;
  return WR_OK;
}

static wr_status get_req(parser *p, yaml_node_t *map, const char *section, const char *key,
                         double *out) {
  int present;
  wr_status st = get_num(p, map, section, key, out, &present);
  if (st != WR_OK) return st;
  if (!present) {
    char f[96];
    snprintf(f, sizeof f, "%s.%s", section, key);
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "missing required field '%s'", f);
  }
  return WR_OK;
}

static wr_status get_int(parser *p, yaml_node_t *map, const char *section, const char *key,
                         int *out) {
  double v;
  int present;
  wr_status st = get_num(p, map, section, key, &v, &present);
  if (st != WR_OK || !present) return st;
  if (v != floor(v) || fabs(v) > 2e9) {
    char f[96];
    snprintf(f, sizeof f, "%s.%s", section, key);
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "'%s' must be a whole number, got %g", f, v);
  }
  *out = (int)v;
  return WR_OK;
}

static wr_status get_bool(parser *p, yaml_node_t *map, const char *section, const char *key,
                          int *out) {
  yaml_node_t *n = map_get(p, map, key);
  if (!n) return WR_OK;
  const char *s = scalar(n);
  if (s && (!strcasecmp(s, "true") || !strcasecmp(s, "yes") || !strcmp(s, "1"))) *out = 1;
  else if (s && (!strcasecmp(s, "false") || !strcasecmp(s, "no") || !strcmp(s, "0"))) *out = 0;
  else {
    char f[96];
    snprintf(f, sizeof f, "%s.%s", section, key);
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "'%s' must be true or false", f);
  }
  return WR_OK;
}

/* mass from `mass` or `weight` (weight / g) */
static wr_status get_mass(parser *p, yaml_node_t *map, const char *section, double g, double *out) {
  int pm, pw;
  double m = NAN, w = NAN;
  wr_status st = get_num(p, map, section, "mass", &m, &pm);
  if (st == WR_OK) st = get_num(p, map, section, "weight", &w, &pw);
  if (st != WR_OK) return st;
  if (pm && pw)
    return wr_error_set(p->err, WR_ERR_CASE, section, NAN, "'%s': give mass or weight, not both",
                        section);
  if (!pm && !pw)
    return wr_error_set(p->err, WR_ERR_CASE, section, NAN, "'%s': missing mass (or weight)",
                        section);
  *out = pm ? m : w / g;
  return WR_OK;
}

#define TRY(x)                        \
  do {                                \
    wr_status s_ = (x);               \
    if (s_ != WR_OK) return s_;       \
  } while (0)

static wr_status parse_body(parser *p, yaml_node_t *bn) {
  wr_case *c = p->c;
  wr_model_def *d = &c->model;
  double g = d->units.g;
  static const char *const keys[] = {"column", "blocks", "rigid", "rayleigh_alpha",
                                     "falling_damping", "falling_gate", NULL};
  TRY(check_keys(p, bn, "body", keys));
  TRY(get_num(p, bn, "body", "rayleigh_alpha", &d->body.rayleigh_alpha, NULL));
  TRY(get_num(p, bn, "body", "falling_damping", &d->body.falling_damping, NULL));
  TRY(get_num(p, bn, "body", "falling_gate", &d->body.falling_gate, NULL));
  yaml_node_t *col = map_get(p, bn, "column"), *rig = map_get(p, bn, "rigid");
  if ((col != NULL) == (rig != NULL))
    return wr_error_set(p->err, WR_ERR_CASE, "body", NAN,
                        "'body' needs exactly one of 'column' (geometry) or 'rigid' (M, I, CG)");
  if (col) {
    static const char *const ck[] = {"width", "height", "depth", "mass", "weight", NULL};
    TRY(check_keys(p, col, "body.column", ck));
    wr_geometry_def *ge = &c->geometry;
    memset(ge, 0, sizeof *ge);
    TRY(get_req(p, col, "body.column", "width", &ge->width));
    TRY(get_req(p, col, "body.column", "height", &ge->height));
    TRY(get_req(p, col, "body.column", "depth", &ge->depth));
    TRY(get_mass(p, col, "body.column", g, &ge->mass));
    yaml_node_t *bl = map_get(p, bn, "blocks");
    if (bl) {
      if (bl->type != YAML_SEQUENCE_NODE)
        return wr_error_set(p->err, WR_ERR_CASE, "body.blocks", NAN, "'body.blocks' must be a list");
      for (yaml_node_item_t *it = bl->data.sequence.items.start; it < bl->data.sequence.items.top; ++it) {
        if (ge->n_blocks >= WR_MAX_BLOCKS)
          return wr_error_set(p->err, WR_ERR_CASE, "body.blocks", NAN, "at most %d blocks", WR_MAX_BLOCKS);
        yaml_node_t *b = node(p, *it);
        char sec[32];
        snprintf(sec, sizeof sec, "body.blocks[%d]", ge->n_blocks);
        static const char *const bk[] = {"width", "height", "depth", "mass", "weight", "bottom", "x", NULL};
        TRY(check_keys(p, b, sec, bk));
        wr_block_def *k = &ge->blocks[ge->n_blocks];
        memset(k, 0, sizeof *k);
        TRY(get_req(p, b, sec, "width", &k->width));
        TRY(get_req(p, b, sec, "height", &k->height));
        TRY(get_num(p, b, sec, "depth", &k->depth, NULL));
        TRY(get_mass(p, b, sec, g, &k->mass));
        TRY(get_req(p, b, sec, "bottom", &k->y_bottom));
        TRY(get_num(p, b, sec, "x", &k->x_centre, NULL));
        ge->n_blocks++;
      }
    }
    double alpha = d->body.rayleigh_alpha, fc = d->body.falling_damping,
           fg = d->body.falling_gate;
    TRY(wr_body_from_geometry(ge, &d->body, p->err));
    d->body.rayleigh_alpha = alpha;
    d->body.falling_damping = fc;
    d->body.falling_gate = fg;
    c->has_geometry = 1;
    d->has_geometry = 1;
    d->geometry = *ge;
  } else {
    static const char *const rk[] = {"mass", "weight", "inertia_cg", "inertia_o", "cg_x", "cg_y",
                                     "width", "height", "depth", NULL};
    TRY(check_keys(p, rig, "body.rigid", rk));
    TRY(get_mass(p, rig, "body.rigid", g, &d->body.mass));
    int has_cg = 0, has_o = 0;
    double io = NAN;
    TRY(get_num(p, rig, "body.rigid", "inertia_cg", &d->body.inertia_cg, &has_cg));
    TRY(get_num(p, rig, "body.rigid", "inertia_o", &io, &has_o));
    if (has_cg == has_o)
      return wr_error_set(p->err, WR_ERR_CASE, "body.rigid.inertia_cg", NAN,
                          "'body.rigid' needs exactly one of inertia_cg (about the CG) or "
                          "inertia_o (about the corner it rocks on for theta > 0, the -x one)");
    TRY(get_num(p, rig, "body.rigid", "cg_x", &d->body.cg_x, NULL));
    TRY(get_req(p, rig, "body.rigid", "cg_y", &d->body.cg_y));
    double w = NAN;
    TRY(get_req(p, rig, "body.rigid", "width", &w));
    d->body.half_width = w / 2;
    if (has_o) {
      /* parallel axes: I_cg = I_o - M ((b + xc)^2 + yc^2) */
      double bx = d->body.half_width + d->body.cg_x, yc = d->body.cg_y;
      d->body.inertia_cg = io - d->body.mass * (bx * bx + yc * yc);
      if (!(d->body.inertia_cg > 0))
        return wr_error_set(p->err, WR_ERR_CASE, "body.rigid.inertia_o", NAN,
                            "inertia_o = %g is not above M R^2 = %g: no body has it", io,
                            d->body.mass * (bx * bx + yc * yc));
    }
    TRY(get_req(p, rig, "body.rigid", "height", &d->body.height));
    TRY(get_req(p, rig, "body.rigid", "depth", &d->body.depth));
  }
  return WR_OK;
}

static wr_status parse_enum(parser *p, yaml_node_t *map, const char *section, const char *key,
                            const char *const *names, int *out) {
  yaml_node_t *n = map_get(p, map, key);
  if (!n) return WR_OK;
  const char *s = scalar(n);
  for (int i = 0; s && names[i]; ++i)
    if (strcasecmp(s, names[i]) == 0) {
      *out = i;
      return WR_OK;
    }
  char f[96], list[200] = "";
  snprintf(f, sizeof f, "%s.%s", section, key);
  for (int i = 0; names[i]; ++i) {
    strncat(list, names[i], sizeof list - strlen(list) - 3);
    if (names[i + 1]) strncat(list, ", ", sizeof list - strlen(list) - 1);
  }
  return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "'%s' must be one of: %s (got '%s')", f, list,
                      s ? s : "?");
}

static wr_status parse_pad(parser *p, yaml_node_t *pn) {
  wr_pad_def *pd = &p->c->model.pad;
  static const char *const keys[] = {"modulus", "thickness", "depth", "springs", "spacing",
                                     "spacing_power", "integration", "damping_law", "damping_ratio", "hc_alpha",
                                     "tangential_ratio", "tangential_damping_ratio", "friction", "slip_time", "inclination",
                                     "left_factor", "right_factor", "profile", "strength", "plastic",
                                     "yield_time", "compliance", NULL};
  TRY(check_keys(p, pn, "pad", keys));
  TRY(get_req(p, pn, "pad", "modulus", &pd->modulus));
  TRY(get_req(p, pn, "pad", "thickness", &pd->thickness));
  int has_depth = 0;
  TRY(get_num(p, pn, "pad", "depth", &pd->depth, &has_depth));
  if (has_depth && !(pd->depth > 0))
    return wr_error_set(p->err, WR_ERR_CASE, "pad.depth", NAN,
                        "'pad.depth' must be positive, got %g (leave it out for the column's depth)", pd->depth);
  TRY(get_int(p, pn, "pad", "springs", &pd->n_springs));
  static const char *const sp[] = {"uniform", "cosine", "power", NULL};
  int v = (int)pd->spacing;
  TRY(parse_enum(p, pn, "pad", "spacing", sp, &v));
  pd->spacing = (wr_spacing)v;
  TRY(get_num(p, pn, "pad", "spacing_power", &pd->spacing_power, NULL));
  static const char *const integ[] = {"point", "cell", NULL};
  v = (int)pd->integration;
  TRY(parse_enum(p, pn, "pad", "integration", integ, &v));
  pd->integration = (wr_pad_integration)v;
  static const char *const law[] = {"none", "kelvin-voigt", "hunt-crossley", NULL};
  v = (int)pd->law;
  TRY(parse_enum(p, pn, "pad", "damping_law", law, &v));
  pd->law = (wr_dashpot_law)v;
  TRY(get_num(p, pn, "pad", "damping_ratio", &pd->damping_ratio, NULL));
  TRY(get_num(p, pn, "pad", "hc_alpha", &pd->hc_alpha, NULL));
  TRY(get_num(p, pn, "pad", "tangential_ratio", &pd->tangential_ratio, NULL));
  TRY(get_num(p, pn, "pad", "tangential_damping_ratio", &pd->tangential_damping_ratio, NULL));
  TRY(get_num(p, pn, "pad", "friction", &pd->friction, NULL));
  TRY(get_num(p, pn, "pad", "slip_time", &pd->slip_time, NULL));
  TRY(get_num(p, pn, "pad", "inclination", &pd->inclination, NULL));
  TRY(get_num(p, pn, "pad", "left_factor", &pd->left_factor, NULL));
  TRY(get_num(p, pn, "pad", "right_factor", &pd->right_factor, NULL));
  TRY(get_num(p, pn, "pad", "strength", &pd->strength, NULL));
  TRY(get_bool(p, pn, "pad", "plastic", &pd->plastic));
  TRY(get_num(p, pn, "pad", "yield_time", &pd->yield_time, NULL));
  yaml_node_t *cn = map_get(p, pn, "compliance");
  if (cn) {
    /* the column's toe and the foundation as half-planes (docs/compliance.md) */
    static const char *const ckeys[] = {"modulus", "poisson", "foundation_modulus", "foundation_poisson",
                                        "foundation_depth", NULL};
    if (cn->type != YAML_MAPPING_NODE)
      return wr_error_set(p->err, WR_ERR_CASE, "pad.compliance", NAN,
                          "'pad.compliance' must be a mapping: {modulus, poisson, foundation_depth, ...}");
    TRY(check_keys(p, cn, "pad.compliance", ckeys));
    TRY(get_req(p, cn, "pad.compliance", "modulus", &pd->compliance_modulus));
    TRY(get_req(p, cn, "pad.compliance", "foundation_depth", &pd->foundation_depth));
    TRY(get_num(p, cn, "pad.compliance", "poisson", &pd->compliance_poisson, NULL));
    TRY(get_num(p, cn, "pad.compliance", "foundation_modulus", &pd->foundation_modulus, NULL));
    int has_fp = 0;
    TRY(get_num(p, cn, "pad.compliance", "foundation_poisson", &pd->foundation_poisson, &has_fp));
    if (has_fp && !(pd->foundation_poisson >= 0 && pd->foundation_poisson < 0.5))
      return wr_error_set(p->err, WR_ERR_CASE, "pad.compliance.foundation_poisson", NAN,
                          "Poisson's ratio must lie in [0, 0.5), got %g", pd->foundation_poisson);
    if (!(pd->compliance_modulus > 0))
      return wr_error_set(p->err, WR_ERR_CASE, "pad.compliance.modulus", NAN,
                          "'pad.compliance.modulus' must be positive (a stress [F/L^2]), got %g",
                          pd->compliance_modulus);
  }
  yaml_node_t *pr = map_get(p, pn, "profile");
  if (pr) {
    if (pr->type != YAML_SEQUENCE_NODE)
      return wr_error_set(p->err, WR_ERR_CASE, "pad.profile", NAN,
                          "'pad.profile' must be a list of [s/b, factor] pairs");
    for (yaml_node_item_t *it = pr->data.sequence.items.start; it < pr->data.sequence.items.top; ++it) {
      yaml_node_t *pair = node(p, *it);
      if (pd->n_profile >= WR_MAX_PROFILE || pair->type != YAML_SEQUENCE_NODE ||
          pair->data.sequence.items.top - pair->data.sequence.items.start != 2)
        return wr_error_set(p->err, WR_ERR_CASE, "pad.profile", NAN,
                            "'pad.profile' entries must be [s/b, factor] pairs (at most %d)",
                            WR_MAX_PROFILE);
      for (int j = 0; j < 2; ++j) {
        const char *s = scalar(node(p, pair->data.sequence.items.start[j]));
        char *end;
        double x = s ? strtod(s, &end) : NAN;
        if (!s || end == s || *end || !isfinite(x))
          return wr_error_set(p->err, WR_ERR_CASE, "pad.profile", NAN,
                              "'pad.profile' point %d: not a finite number", pd->n_profile);
        if (j == 0) pd->profile_s[pd->n_profile] = x;
        else pd->profile_factor[pd->n_profile] = x;
      }
      pd->n_profile++;
    }
  }
  return WR_OK;
}

static wr_status parse_solver(parser *p, yaml_node_t *sn) {
  wr_solver_def *s = &p->c->model.solver;
  static const char *const keys[] = {"rtol", "atol", "duration", "output_rate", "max_steps",
                                     "ordering", "suppress_alg", "body_weighting",
                                     "max_nonlin_iters", "balance_tolerance", "formulation",
                                     "tangential", NULL};
  TRY(check_keys(p, sn, "solver", keys));
  static const char *const form[] = {"full", "condensed", NULL};
  int fv = (int)s->formulation;
  TRY(parse_enum(p, sn, "solver", "formulation", form, &fv));
  s->formulation = (wr_formulation)fv;
  static const char *const tang[] = {"springs", "lumped", NULL};
  int tv = (int)s->tangential;
  TRY(parse_enum(p, sn, "solver", "tangential", tang, &tv));
  s->tangential = (wr_tangential_element)tv;
  TRY(get_num(p, sn, "solver", "rtol", &s->rtol, NULL));
  TRY(get_num(p, sn, "solver", "atol", &s->atol_angle, NULL));
  TRY(get_num(p, sn, "solver", "duration", &s->duration, NULL));
  TRY(get_num(p, sn, "solver", "output_rate", &s->output_rate, NULL));
  int ms = (int)s->max_steps;
  TRY(get_int(p, sn, "solver", "max_steps", &ms));
  s->max_steps = ms;
  static const char *const ord[] = {"amd", "colamd", "natural", NULL};
  TRY(parse_enum(p, sn, "solver", "ordering", ord, &s->klu_ordering));
  TRY(get_bool(p, sn, "solver", "suppress_alg", &s->suppress_alg));
  TRY(get_bool(p, sn, "solver", "body_weighting", &s->body_weighting));
  TRY(get_int(p, sn, "solver", "max_nonlin_iters", &s->max_nonlin_iters));
  TRY(get_num(p, sn, "solver", "balance_tolerance", &s->balance_tolerance, NULL));
  return WR_OK;
}

/* attached: a mass on a flexible connection, from a block of body.blocks
 * (1-based) or given by mass (or weight), x, y; frequency required.  Which
 * combinations are allowed is checked at the door (model.c). */
static wr_status parse_attached(parser *p, yaml_node_t *an) {
  wr_attached_def *a = &p->c->model.attached;
  static const char *const keys[] = {"block", "mass", "weight", "x", "y", "frequency", "damping",
                                     NULL};
  TRY(check_keys(p, an, "attached", keys));
  a->enabled = 1;
  TRY(get_int(p, an, "attached", "block", &a->block));
  int pm, pw;
  double w = NAN;
  TRY(get_num(p, an, "attached", "mass", &a->mass, &pm));
  TRY(get_num(p, an, "attached", "weight", &w, &pw));
  if (pm && pw)
    return wr_error_set(p->err, WR_ERR_CASE, "attached.mass", NAN,
                        "'attached': give mass or weight, not both");
  if (pw) a->mass = w / p->c->model.units.g;
  TRY(get_num(p, an, "attached", "x", &a->x, NULL));
  TRY(get_num(p, an, "attached", "y", &a->y, NULL));
  TRY(get_req(p, an, "attached", "frequency", &a->frequency));
  TRY(get_num(p, an, "attached", "damping", &a->damping, NULL));
  return WR_OK;
}

/* tendons: a list; EA given as ea [F] or area [L^2] x modulus [F/L^2]; the
 * yield force as yield_force [F] or yield_stress [F/L^2] x area */
static wr_status parse_tendons(parser *p, yaml_node_t *tn) {
  wr_model_def *d = &p->c->model;
  if (tn->type != YAML_SEQUENCE_NODE)
    return wr_error_set(p->err, WR_ERR_CASE, "tendons", NAN, "'tendons' must be a list");
  for (yaml_node_item_t *it = tn->data.sequence.items.start; it < tn->data.sequence.items.top; ++it) {
    if (d->n_tendons >= WR_MAX_TENDONS)
      return wr_error_set(p->err, WR_ERR_CASE, "tendons", NAN, "at most %d tendons", WR_MAX_TENDONS);
    yaml_node_t *tv = node(p, *it);
    char sec[32];
    snprintf(sec, sizeof sec, "tendons[%d]", d->n_tendons);
    static const char *const tk[] = {"body_x", "body_y", "found_x", "found_y", "ea", "area",
                                     "modulus", "free_length", "prestress", "yield_force",
                                     "yield_stress", "yield_time", NULL};
    TRY(check_keys(p, tv, sec, tk));
    wr_tendon_def *t = &d->tendons[d->n_tendons];
    memset(t, 0, sizeof *t);
    TRY(get_num(p, tv, sec, "body_x", &t->body_x, NULL));
    TRY(get_req(p, tv, sec, "body_y", &t->body_y));
    TRY(get_num(p, tv, sec, "found_x", &t->found_x, NULL));
    TRY(get_req(p, tv, sec, "found_y", &t->found_y));
    int has_ea, has_a, has_e;
    double area = NAN, mod = NAN;
    TRY(get_num(p, tv, sec, "ea", &t->ea, &has_ea));
    TRY(get_num(p, tv, sec, "area", &area, &has_a));
    TRY(get_num(p, tv, sec, "modulus", &mod, &has_e));
    char f[64];
    snprintf(f, sizeof f, "%s.ea", sec);
    if (has_ea == (has_a && has_e) || (has_a != has_e))
      return wr_error_set(p->err, WR_ERR_CASE, f, NAN,
                          "'%s' needs either ea or both area and modulus", sec);
    if (!has_ea) {
      if (!(area > 0)) {
        snprintf(f, sizeof f, "%s.area", sec);
        return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "'%s.area' must be positive, got %g",
                            sec, area);
      }
      t->ea = area * mod;
    }
    TRY(get_num(p, tv, sec, "free_length", &t->free_length, NULL));
    TRY(get_req(p, tv, sec, "prestress", &t->prestress));
    int has_fy, has_sy;
    double sy = NAN;
    TRY(get_num(p, tv, sec, "yield_force", &t->yield_force, &has_fy));
    TRY(get_num(p, tv, sec, "yield_stress", &sy, &has_sy));
    if (has_fy && has_sy) {
      snprintf(f, sizeof f, "%s.yield_force", sec);
      return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "give yield_force or yield_stress, not both");
    }
    if (has_sy) {
      if (!has_a) {
        snprintf(f, sizeof f, "%s.yield_stress", sec);
        return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "yield_stress needs area");
      }
      t->yield_force = sy * area;
    }
    TRY(get_num(p, tv, sec, "yield_time", &t->yield_time, NULL));
    d->n_tendons++;
  }
  return WR_OK;
}

/* one ground motion (docs/ground.md) */
static wr_status parse_motion(parser *p, yaml_node_t *n, const char *sec, wr_motion_def *m) {
  static const char *const keys[] = {"record", "csv", "pulse", "amplitude", "amplitude_unit", "frequency",
                                     "frequency_unit", "cycles", "gamma", "phase", "scale", "start", "sign", NULL};
  if (n->type != YAML_MAPPING_NODE)
    return wr_error_set(p->err, WR_ERR_CASE, sec, NAN, "'%s' must be a mapping (record:, csv: or pulse:)", sec);
  TRY(check_keys(p, n, sec, keys));
  const wr_model_def *d = &p->c->model;
  const char *rec = scalar(map_get(p, n, "record")), *csv = scalar(map_get(p, n, "csv"));
  yaml_node_t *pn = map_get(p, n, "pulse");
  char f[128];
  if ((rec != NULL) + (csv != NULL) + (pn != NULL) != 1)
    return wr_error_set(p->err, WR_ERR_CASE, sec, NAN, "'%s' needs exactly one of record: (a PEER .AT2 file), "
                        "csv: (t, a columns) or pulse: (one-sine, one-cosine, ricker, mavroeidis-papageorgiou)", sec);
  TRY(get_num(p, n, sec, "scale", &m->scale, NULL));
  TRY(get_num(p, n, sec, "start", &m->start, NULL));
  TRY(get_num(p, n, sec, "sign", &m->sign, NULL));
  if (rec || csv) {
    const char *file = rec ? rec : csv;
    m->kind = WR_MOTION_SAMPLES;
    m->csv = csv != NULL;
    /* relative to the case file's folder */
    const char *slash = p->path ? strrchr(p->path, '/') : NULL;
    if (file[0] != '/' && slash)
      snprintf(m->path, sizeof m->path, "%.*s/%s", (int)(slash - p->path), p->path, file);
    else
      snprintf(m->path, sizeof m->path, "%s", file);
    m->to_accel = d->units.g; /* .AT2 files are in g; a CSV says its unit in its header */
    if (csv) {
      wr_table t;
      wr_error e2;
      snprintf(f, sizeof f, "%s.csv", sec);
      if (wr_csv_read_table(m->path, &t, &e2) != WR_OK) {
        wr_table_free(&t);
        return wr_error_set(p->err, e2.status, f, NAN, "%s", e2.message);
      }
      char acc[64];
      snprintf(acc, sizeof acc, "%s/s^2", d->units.length);
      const char *un = t.ncols >= 2 ? t.units[1] : "";
      int ok_t = t.ncols >= 2 && !strcmp(t.units[0], "s");
      wr_table_free(&t);
      if (!ok_t)
        return wr_error_set(p->err, WR_ERR_DATA, f, NAN, "'%s': the first column must be t [s], the second a [g] or a [%s]",
                            m->path, acc);
      if (!strcmp(un, "g")) m->to_accel = d->units.g;
      else if (!strcmp(un, acc)) m->to_accel = 1.0;
      else
        return wr_error_set(p->err, WR_ERR_DATA, f, NAN, "'%s': acceleration unit '%s' is neither g nor %s", m->path,
                            un, acc);
    }
    return WR_OK;
  }
  m->kind = WR_MOTION_PULSE;
  static const char *const shapes[] = {"one-sine", "one-cosine", "ricker", "mavroeidis-papageorgiou", NULL};
  int v = 0;
  TRY(parse_enum(p, n, sec, "pulse", shapes, &v));
  m->shape = (wr_pulse_shape)v;
  snprintf(f, sizeof f, "%s.amplitude", sec);
  if (!map_get(p, n, "amplitude") || !map_get(p, n, "frequency"))
    return wr_error_set(p->err, WR_ERR_CASE, sec, NAN, "a pulse needs amplitude: and frequency:");
  TRY(get_num(p, n, sec, "amplitude", &m->amplitude, NULL));
  TRY(get_num(p, n, sec, "frequency", &m->frequency, NULL));
  TRY(get_num(p, n, sec, "cycles", &m->cycles, NULL));
  double phase_deg = 0;
  TRY(get_num(p, n, sec, "gamma", &m->gamma, NULL));
  TRY(get_num(p, n, sec, "phase", &phase_deg, NULL));
  if ((map_get(p, n, "gamma") || map_get(p, n, "phase")) && m->shape != WR_PULSE_MP)
    return wr_error_set(p->err, WR_ERR_CASE, sec, NAN, "gamma: and phase: are the mavroeidis-papageorgiou pulse's");
  snprintf(f, sizeof f, "%s.gamma", sec);
  if (m->shape == WR_PULSE_MP && !(m->gamma > 1) )
    return wr_error_set(p->err, WR_ERR_CASE, f, NAN, "the Mavroeidis-Papageorgiou pulse needs gamma > 1 (got %g)",
                        m->gamma);
  m->phase = phase_deg * M_PI / 180.0; /* phase: [deg] in the case file */
  snprintf(f, sizeof f, "%s.amplitude", sec);
  static const char *const aunits[] = {"g", "g_tan_alpha", "accel", NULL};
  static const char *const funits[] = {"Hz", "p", NULL};
  int au = 0, fu = 0;
  TRY(parse_enum(p, n, sec, "amplitude_unit", aunits, &au));
  TRY(parse_enum(p, n, sec, "frequency_unit", funits, &fu));
  wr_rigid_props rp = wr_body_rigid_props(&d->body, d->units.g);
  /* amplitude in g, in g tan(alpha) (the rigid block's uplift acceleration), or in L/s^2 */
  m->amplitude *= au == 0 ? d->units.g : (au == 1 ? d->units.g * tan(rp.alpha) : 1.0);
  /* frequency in Hz or as a multiple of the block's p (Eq 2-11) */
  if (fu == 1) m->frequency *= rp.p / (2 * M_PI);
  snprintf(m->path, sizeof m->path, "%s", "");
  return WR_OK;
}

static wr_status parse_ground(parser *p, yaml_node_t *gn) {
  static const char *const keys[] = {"horizontal", "vertical", NULL};
  if (gn->type != YAML_MAPPING_NODE)
    return wr_error_set(p->err, WR_ERR_CASE, "ground", NAN, "'ground' must be a mapping (horizontal:, vertical:)");
  TRY(check_keys(p, gn, "ground", keys));
  yaml_node_t *h = map_get(p, gn, "horizontal"), *v = map_get(p, gn, "vertical");
  if (!h) return wr_error_set(p->err, WR_ERR_CASE, "ground.horizontal", NAN, "'ground' needs a horizontal motion");
  TRY(parse_motion(p, h, "ground.horizontal", &p->c->model.ground.h));
  if (v) TRY(parse_motion(p, v, "ground.vertical", &p->c->model.ground.v));
  return WR_OK;
}

static wr_status parse_doc(parser *p) {
  wr_case *c = p->c;
  wr_model_def *d = &c->model;
  yaml_node_t *root = yaml_document_get_root_node(&p->doc);
  if (!root || root->type != YAML_MAPPING_NODE)
    return wr_error_set(p->err, WR_ERR_CASE, "", NAN, "the case file must be a YAML mapping");
  static const char *const keys[] = {"units", "name", "source", "body", "pad", "initial",
                                     "solver", "sensors", "rigid", "tendons", "flexible", "attached",
                                     "ground", NULL};
  TRY(check_duplicates(p, root, "", 0));
  TRY(check_keys(p, root, "", keys));
  static const char *const text_keys[] = {"units", "name", "source", NULL};
  for (const char *const *k = text_keys; *k; ++k) {
    yaml_node_t *tn = map_get(p, root, *k);
    if (tn && tn->type != YAML_SCALAR_NODE)
      return wr_error_set(p->err, WR_ERR_CASE, *k, NAN, "'%s' must be a single value (line %lu)", *k,
                          (unsigned long)tn->start_mark.line + 1);
  }
  const char *u = scalar(map_get(p, root, "units"));
  wr_unit_system us;
  if (!u)
    return wr_error_set(p->err, WR_ERR_CASE, "units", NAN,
                        "missing 'units': every case must declare kip-in-s or N-m-s");
  if (wr_units_parse(u, &us) != 0)
    return wr_error_set(p->err, WR_ERR_CASE, "units", NAN,
                        "unknown unit system '%s' (use kip-in-s or N-m-s)", u);
  d->units = wr_units_get(us);
  const char *nm = scalar(map_get(p, root, "name"));
  if (nm) {
    /* the name is the output folder's (out/NAME): one plain path component */
    if (!*nm || strchr(nm, '/') || strchr(nm, '\\') || !strcmp(nm, ".") || !strcmp(nm, "..") ||
        nm[0] == '-' || strlen(nm) >= sizeof d->name)
      return wr_error_set(p->err, WR_ERR_CASE, "name", NAN,
                          "'name' must be a plain file name of 1 to %zu characters, without '/', '\\', a "
                          "leading '-', '.' or '..' (it names the output folder out/NAME), got '%s'",
                          sizeof d->name - 1, nm);
    snprintf(d->name, sizeof d->name, "%s", nm);
  }
  const char *src = scalar(map_get(p, root, "source"));
  if (src) snprintf(c->source, sizeof c->source, "%s", src);
  yaml_node_t *bn = map_get(p, root, "body");
  if (!bn) return wr_error_set(p->err, WR_ERR_CASE, "body", NAN, "missing section 'body'");
  TRY(parse_body(p, bn));
  yaml_node_t *pn = map_get(p, root, "pad");
  if (!pn) return wr_error_set(p->err, WR_ERR_CASE, "pad", NAN, "missing section 'pad'");
  TRY(parse_pad(p, pn));
  yaml_node_t *in = map_get(p, root, "initial");
  static const char *const ik[] = {"drift", NULL};
  TRY(check_keys(p, in, "initial", ik));
  if (!in) return wr_error_set(p->err, WR_ERR_CASE, "initial", NAN, "missing section 'initial'");
  TRY(get_req(p, in, "initial", "drift", &d->initial.drift));
  yaml_node_t *sn = map_get(p, root, "solver");
  if (sn) TRY(parse_solver(p, sn));
  yaml_node_t *rn = map_get(p, root, "rigid");
  static const char *const rk[] = {"cor", "mfrm_c", "mfrm_r", "r_pt", NULL};
  TRY(check_keys(p, rn, "rigid", rk));
  TRY(get_num(p, rn, "rigid", "cor", &d->cor_rigid, NULL));
  TRY(get_num(p, rn, "rigid", "mfrm_c", &d->mfrm_c, NULL));
  TRY(get_num(p, rn, "rigid", "mfrm_r", &d->mfrm_r, NULL));
  TRY(get_num(p, rn, "rigid", "r_pt", &d->r_pt, NULL));
  yaml_node_t *fx = map_get(p, root, "flexible");
  if (fx) {
    static const char *const fk[] = {"modulus", "ei_factor", "elements", "modes", "damping",
                                     "damping_law", "axial_modes", "axial_damping", NULL};
    TRY(check_keys(p, fx, "flexible", fk));
    TRY(get_req(p, fx, "flexible", "modulus", &d->flex.modulus));
    TRY(get_num(p, fx, "flexible", "ei_factor", &d->flex.ei_factor, NULL));
    TRY(get_int(p, fx, "flexible", "elements", &d->flex.elements));
    TRY(get_int(p, fx, "flexible", "modes", &d->flex.modes));
    TRY(get_int(p, fx, "flexible", "axial_modes", &d->flex.axial_modes));
    TRY(get_num(p, fx, "flexible", "axial_damping", &d->flex.axial_damping, NULL));
    yaml_node_t *dlaw = map_get(p, fx, "damping_law");
    if (dlaw) {
      const char *s = scalar(dlaw);
      if (s && !strcmp(s, "modal")) d->flex.damping_law = WR_MODAL_DAMPING_RATIOS;
      else if (s && !strcmp(s, "stiffness")) d->flex.damping_law = WR_MODAL_DAMPING_STIFFNESS;
      else
        return wr_error_set(p->err, WR_ERR_CASE, "flexible.damping_law", NAN,
                            "'flexible.damping_law' must be modal (a ratio per mode) or stiffness "
                            "(stiffness-proportional: the first mode's ratio scaled by omega_k / omega_1)");
    }
    yaml_node_t *dl = map_get(p, fx, "damping");
    if (dl && dl->type == YAML_SEQUENCE_NODE && d->flex.damping_law == WR_MODAL_DAMPING_STIFFNESS)
      return wr_error_set(p->err, WR_ERR_CASE, "flexible.damping", NAN,
                          "'flexible.damping' with damping_law: stiffness is the first mode's ratio, not a list");
    if (dl) {
      if (dl->type == YAML_SCALAR_NODE) {
        double z;
        TRY(get_num(p, fx, "flexible", "damping", &z, NULL));
        for (int k = 0; k < WR_MAX_MODES; ++k) d->flex.damping[k] = z;
      } else if (dl->type == YAML_SEQUENCE_NODE) {
        int k = 0;
        for (yaml_node_item_t *it = dl->data.sequence.items.start;
             it < dl->data.sequence.items.top && k < WR_MAX_MODES; ++it, ++k) {
          const char *s = scalar(node(p, *it));
          char *end;
          double z = s ? strtod(s, &end) : NAN;
          if (!s || end == s || *end || !isfinite(z) || z < 0)
            return wr_error_set(p->err, WR_ERR_CASE, "flexible.damping", NAN,
                                "'flexible.damping' entry %d must be a ratio >= 0", k);
          d->flex.damping[k] = z;
        }
        for (; k < WR_MAX_MODES; ++k) d->flex.damping[k] = d->flex.damping[k - 1 > 0 ? k - 1 : 0];
      } else {
        return wr_error_set(p->err, WR_ERR_CASE, "flexible.damping", NAN,
                            "'flexible.damping' must be a ratio or a list of ratios");
      }
    }
  }
  yaml_node_t *tn = map_get(p, root, "tendons");
  if (tn) TRY(parse_tendons(p, tn));
  yaml_node_t *an = map_get(p, root, "attached");
  if (an) TRY(parse_attached(p, an));
  yaml_node_t *gn = map_get(p, root, "ground");
  if (gn) TRY(parse_ground(p, gn));
  yaml_node_t *se = map_get(p, root, "sensors");
  if (se) {
    if (se->type != YAML_SEQUENCE_NODE)
      return wr_error_set(p->err, WR_ERR_CASE, "sensors", NAN, "'sensors' must be a list");
    for (yaml_node_item_t *it = se->data.sequence.items.start; it < se->data.sequence.items.top; ++it) {
      if (d->n_sensors >= WR_MAX_SENSORS)
        return wr_error_set(p->err, WR_ERR_CASE, "sensors", NAN, "at most %d sensors", WR_MAX_SENSORS);
      yaml_node_t *sv = node(p, *it);
      char sec[32];
      snprintf(sec, sizeof sec, "sensors[%d]", d->n_sensors);
      static const char *const sk[] = {"name", "x", "y", "bottom", NULL};
      TRY(check_keys(p, sv, sec, sk));
      wr_sensor_def *s = &d->sensors[d->n_sensors];
      const char *sname = scalar(map_get(p, sv, "name"));
      if (!sname || !*sname || strlen(sname) >= sizeof s->name || strpbrk(sname, ", \"\n"))
        return wr_error_set(p->err, WR_ERR_CASE, sec, NAN,
                            "'%s.name' must be a short name without commas or spaces", sec);
      snprintf(s->name, sizeof s->name, "%s", sname);
      TRY(get_req(p, sv, sec, "x", &s->x));
      TRY(get_req(p, sv, sec, "y", &s->y));
      TRY(get_bool(p, sv, sec, "bottom", &s->bottom));
      d->n_sensors++;
    }
  }
  return WR_OK;
}

/* the explicitly tagged scalars' offsets, from libyaml's event stream (a
 * malformed stream stops the scan; the document load then reports it) */
static void collect_tagged(const char *text, size_t len, parser *p) {
  yaml_parser_t ep;
  if (!yaml_parser_initialize(&ep)) return;
  yaml_parser_set_input_string(&ep, (const unsigned char *)text, len);
  size_t cap = 0;
  for (;;) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&ep, &ev)) break;
    int done = ev.type == YAML_STREAM_END_EVENT;
    if (ev.type == YAML_SCALAR_EVENT && ev.data.scalar.tag) {
      if (p->n_tagged == cap) {
        size_t nc = cap ? 2 * cap : 16;
        size_t *nt = realloc(p->tagged, nc * sizeof *nt);
        if (!nt) {
          yaml_event_delete(&ev);
          break;
        }
        p->tagged = nt, cap = nc;
      }
      p->tagged[p->n_tagged++] = ev.start_mark.index;
    }
    yaml_event_delete(&ev);
    if (done) break;
  }
  yaml_parser_delete(&ep);
}

static wr_status parse_with(yaml_parser_t *yp, const char *text, size_t len, wr_case *out, wr_error *err,
                            const char *what) {
  parser p = {.err = err, .c = out, .path = strcmp(what, "case") ? what : NULL};
  collect_tagged(text, len, &p);
  memset(out, 0, sizeof *out);
  out->model = wr_default_model_def();
  if (!yaml_parser_load(yp, &p.doc)) {
    free(p.tagged);
    return wr_error_set(err, WR_ERR_CASE, "", NAN, "%s: YAML error at line %lu: %s", what,
                        (unsigned long)yp->problem_mark.line + 1,
                        yp->problem ? yp->problem : "malformed");
  }
  wr_status st = parse_doc(&p);
  yaml_document_delete(&p.doc);
  free(p.tagged);
  if (st == WR_OK) {
    /* one document per case file: a second `---` would be ignored */
    yaml_document_t d2;
    if (!yaml_parser_load(yp, &d2))
      return wr_error_set(err, WR_ERR_CASE, "", NAN, "%s: YAML error at line %lu: %s", what,
                          (unsigned long)yp->problem_mark.line + 1, yp->problem ? yp->problem : "malformed");
    int second = yaml_document_get_root_node(&d2) != NULL;
    unsigned long line = (unsigned long)d2.start_mark.line + 1;
    yaml_document_delete(&d2);
    if (second)
      return wr_error_set(err, WR_ERR_CASE, "", NAN,
                          "%s: a second YAML document at line %lu: a case file holds one", what, line);
  }
  return st;
}

wr_status wr_case_parse_string(const char *text, wr_case *out, wr_error *err) {
  wr_error_clear(err);
  yaml_parser_t yp;
  if (!yaml_parser_initialize(&yp)) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "libyaml init failed");
  yaml_parser_set_input_string(&yp, (const unsigned char *)text, strlen(text));
  wr_status st = parse_with(&yp, text, strlen(text), out, err, "case");
  yaml_parser_delete(&yp);
  return st;
}

wr_status wr_case_load(const char *path, wr_case *out, wr_error *err) {
  wr_error_clear(err);
  FILE *f = fopen(path, "rb");
  if (!f)
    return wr_error_set(err, WR_ERR_IO, path, NAN, "cannot open case file '%s': %s", path,
                        strerror(errno));
  /* read whole (the tag scan and the document load each read it) */
  size_t cap = 1 << 16, len = 0, got;
  char *text = malloc(cap + 1);
  while (text && (got = fread(text + len, 1, cap - len, f)) > 0) {
    len += got;
    if (len == cap) {
      if (cap >= (size_t)1 << 26) { /* 64 MB: no case file is that long */
        free(text), fclose(f);
        return wr_error_set(err, WR_ERR_CASE, path, NAN, "case file '%s' is over 64 MB", path);
      }
      char *nt = realloc(text, 2 * cap + 1);
      if (!nt) {
        free(text), fclose(f);
        return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory reading '%s'", path);
      }
      text = nt, cap *= 2;
    }
  }
  int rerr = ferror(f);
  fclose(f);
  if (!text) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory reading '%s'", path);
  if (rerr) {
    free(text);
    return wr_error_set(err, WR_ERR_IO, path, NAN, "cannot read case file '%s'", path);
  }
  text[len] = 0;
  yaml_parser_t yp;
  if (!yaml_parser_initialize(&yp)) {
    free(text);
    return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "libyaml init failed");
  }
  yaml_parser_set_input_string(&yp, (const unsigned char *)text, len);
  wr_status st = parse_with(&yp, text, len, out, err, path);
  yaml_parser_delete(&yp);
  free(text);
  return st;
}
