/* Ground motion: records and pulses (include/winkrock/ground.h, docs/ground.md). */
#include "winkrock/ground.h"
#include "winkrock/record.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

wr_motion_def wr_default_motion_def(void) {
  wr_motion_def m;
  memset(&m, 0, sizeof m);
  m.kind = WR_MOTION_NONE;
  m.scale = 1.0;
  m.sign = 1.0;
  m.cycles = 1.0;
  m.gamma = 2.0;
  return m;
}

double wr_motion_end(const wr_motion_def *m) {
  switch (m->kind) {
  case WR_MOTION_SAMPLES: return m->start + (m->n > 0 ? (double)(m->n - 1) * m->dt : 0.0);
  case WR_MOTION_PULSE:
    if (!(m->frequency > 0)) return m->start;
    return m->start + (m->shape == WR_PULSE_RICKER ? 2.0 : m->shape == WR_PULSE_MP ? m->gamma : m->cycles) /
                          m->frequency;
  default: return 0.0;
  }
}

double wr_motion_acc(const wr_motion_def *m, double t) {
  double s = m->scale * m->sign, u = t - m->start;
  if (m->kind == WR_MOTION_NONE || u < 0 || t > wr_motion_end(m)) return 0.0;
  if (m->kind == WR_MOTION_SAMPLES) {
    if (m->n == 0) return 0.0;
    double x = u / m->dt;
    size_t i = (size_t)x;
    if (i + 1 >= m->n) return s * m->a[m->n - 1];
    double f = x - (double)i;
    return s * ((1 - f) * m->a[i] + f * m->a[i + 1]);
  }
  double w = 2 * M_PI * m->frequency;
  switch (m->shape) {
  case WR_PULSE_ONE_SINE: return s * m->amplitude * sin(w * u);
  case WR_PULSE_ONE_COSINE: return s * m->amplitude * cos(w * u);
  case WR_PULSE_RICKER: {
    double z = M_PI * m->frequency * (u - 1.0 / m->frequency);
    return s * m->amplitude * (1 - 2 * z * z) * exp(-z * z);
  }
  case WR_PULSE_MP: {
    /* d/dt of (A/2)(1 + cos(w tau / gamma)) cos(w tau + nu), A = a_p / w */
    double g = m->gamma, tau = u - g / (2 * m->frequency), A = m->amplitude / w;
    return -s * 0.5 * A * w *
           (sin(w * tau / g) / g * cos(w * tau + m->phase) + (1 + cos(w * tau / g)) * sin(w * tau + m->phase));
  }
  }
  return 0.0;
}

/* the value after "KEY" (case-insensitive, then '=' or ':' or spaces) in line */
static int header_value(const char *line, const char *key, double *v) {
  size_t kl = strlen(key);
  for (const char *p = line; *p; ++p) {
    if (strncasecmp(p, key, kl) != 0) continue;
    const char *q = p + kl;
    while (*q == ' ' || *q == '=' || *q == ':' || *q == '\t') ++q;
    char *end;
    errno = 0;
    double x = strtod(q, &end);
    if (end == q || errno != 0 || !isfinite(x)) return 0;
    *v = x;
    return 1;
  }
  return 0;
}

wr_status wr_at2_read(const char *path, double **a_out, size_t *n_out, double *dt_out, wr_error *err) {
  *a_out = NULL;
  *n_out = 0;
  FILE *f = fopen(path, "r");
  if (!f) return wr_error_set(err, WR_ERR_IO, "ground", NAN, "cannot open ground-motion record '%s': %s", path,
                              strerror(errno));
  char line[4096];
  int ln = 0;
  double npts = NAN, dt = NAN;
  wr_status st = WR_OK;
  double *a = NULL;
  size_t n = 0, cap = 0;
  /* three header lines, then the NPTS / DT line */
  while (ln < 4 && fgets(line, sizeof line, f)) ++ln;
  if (ln < 4) {
    st = wr_error_set(err, WR_ERR_DATA, "ground", NAN, "'%s': a PEER record has 4 header lines, this file has %d",
                      path, ln);
    goto done;
  }
  if (!header_value(line, "NPTS", &npts) || !header_value(line, "DT", &dt)) {
    st = wr_error_set(err, WR_ERR_DATA, "ground", NAN,
                      "'%s' line 4: no 'NPTS= n, DT= dt' (a PEER .AT2 record's fourth line)", path);
    goto done;
  }
  if (!(npts >= 2) || npts != floor(npts) || npts > 1e8 || !(dt > 0)) {
    st = wr_error_set(err, WR_ERR_DATA, "ground", NAN, "'%s' line 4: NPTS %g and DT %g must be a count >= 2 and a step > 0",
                      path, npts, dt);
    goto done;
  }
  cap = (size_t)npts;
  a = malloc(cap * sizeof *a);
  if (!a) {
    st = wr_error_set(err, WR_ERR_NOMEM, "ground", NAN, "out of memory for %zu samples", cap);
    goto done;
  }
  while (fgets(line, sizeof line, f)) {
    ++ln;
    char *p = line;
    for (;;) {
      while (*p && isspace((unsigned char)*p)) ++p;
      if (!*p) break;
      char *end;
      errno = 0;
      double x = strtod(p, &end);
      if (end == p || errno == ERANGE || !isfinite(x)) {
        st = wr_error_set(err, WR_ERR_DATA, "ground", NAN, "'%s' line %d: '%.20s' is not a number", path, ln, p);
        goto done;
      }
      if (n == cap) {
        st = wr_error_set(err, WR_ERR_DATA, "ground", NAN, "'%s': more values than NPTS = %zu (line %d)", path, cap, ln);
        goto done;
      }
      a[n++] = x;
      p = end;
    }
  }
  if (n != cap)
    st = wr_error_set(err, WR_ERR_DATA, "ground", NAN, "'%s': %zu values, NPTS says %zu", path, n, cap);
done:
  fclose(f);
  if (st != WR_OK) {
    free(a);
    return st;
  }
  *a_out = a;
  *n_out = n;
  *dt_out = dt;
  return WR_OK;
}

wr_status wr_motion_load(const wr_motion_def *in, const char *field, wr_motion_def *out, double **owned,
                         wr_error *err) {
  *out = *in;
  *owned = NULL;
  if (in->kind != WR_MOTION_SAMPLES) return WR_OK;
  double *a = NULL;
  size_t n = 0;
  double dt = 0, to = in->path[0] ? in->to_accel : 1.0;
  if (in->path[0] && !in->csv) {
    wr_status st = wr_at2_read(in->path, &a, &n, &dt, err);
    if (st != WR_OK) {
      snprintf(err->field, sizeof err->field, "%s.record", field);
      return st;
    }
  } else if (in->path[0]) {
    wr_table t;
    wr_status st = wr_csv_read_table(in->path, &t, err);
    if (st == WR_OK && (t.ncols < 2 || t.nrows < 2))
      st = wr_error_set(err, WR_ERR_DATA, "", NAN, "'%s': a ground motion CSV needs t and a columns and >= 2 rows",
                        in->path);
    if (st == WR_OK) {
      n = t.nrows;
      dt = (wr_table_at(&t, n - 1, 0) - wr_table_at(&t, 0, 0)) / (double)(n - 1);
      out->start += wr_table_at(&t, 0, 0); /* its first sample plays at its own time (after `start`) */
      a = malloc(n * sizeof *a);
      if (!a) st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
      for (size_t i = 0; st == WR_OK && i < n; ++i) {
        double ti = wr_table_at(&t, i, 0), ai = wr_table_at(&t, i, 1);
        double want = wr_table_at(&t, 0, 0) + (double)i * dt;
        if (!isfinite(ti) || !isfinite(ai) || !(dt > 0) || fabs(ti - want) > 1e-6 * dt + 1e-9 * fabs(want))
          st = wr_error_set(err, WR_ERR_DATA, "", ti,
                            "'%s' row %zu: t = %g s: the samples must be finite and at one uniform step (%g s)",
                            in->path, i + 1, ti, dt);
        else
          a[i] = ai;
      }
    }
    wr_table_free(&t);
    if (st != WR_OK) {
      free(a);
      snprintf(err->field, sizeof err->field, "%s.csv", field);
      return st;
    }
  } else {
    n = in->n;
    dt = in->dt;
    a = malloc(n * sizeof *a);
    if (!a) return wr_error_set(err, WR_ERR_NOMEM, field, NAN, "out of memory");
    memcpy(a, in->a, n * sizeof *a);
  }
  for (size_t i = 0; i < n; ++i) a[i] *= to;
  *owned = a;
  out->a = a;
  out->n = n;
  out->dt = dt;
  return WR_OK;
}
