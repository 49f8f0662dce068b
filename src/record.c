/* Measured records: reading (libcsv, libmatio), units, release, offset,
 * rotation from the top displacement, Savitzky-Golay differentiation.
 * The definitions are in include/winkrock/record.h. */
#include "winkrock/record.h"

#include "matcheck.h"

#include <csv.h>
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <matio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* LAPACK: least squares for the Savitzky-Golay coefficients */
extern void dgels_(const char *trans, const int *m, const int *n, const int *nrhs, double *a,
                   const int *lda, double *b, const int *ldb, double *work, const int *lwork,
                   int *info);

wr_record_opts wr_default_record_opts(void) {
  wr_record_opts o = {.detect_release = 1, .remove_offset = 1, .sg_half_window = 3, .sg_order = 2,
                      .duration = 0};
  return o;
}

void wr_record_free(wr_record *r) {
  if (!r) return;
  free(r->t);
  free(r->theta);
  free(r->theta_dot);
  free(r->theta_ddot);
  free(r->tendon);
  for (int i = 0; i < WR_RECORD_MAX_LEDS; ++i) free(r->led_dy[i]);
  memset(r, 0, sizeof *r);
}

wr_record wr_record_fold(const wr_record *rec, const unsigned char *mask) {
  wr_record f = *rec;
  f.mask = mask;
  return f;
}

/* ---- units ---------------------------------------------------------------- */
typedef struct unit_entry {
  const char *name;
  char kind;
  double si; /* value in s, rad, m, N */
} unit_entry;

static const unit_entry UNITS[] = {
    {"s", 'T', 1.0},        {"ms", 'T', 1e-3},        {"rad", 'A', 1.0},
    {"deg", 'A', M_PI / 180}, {"mrad", 'A', 1e-3},    {"1", 'A', 1.0},
    {"in", 'L', 0.0254},    {"mm", 'L', 1e-3},        {"cm", 'L', 1e-2},
    {"m", 'L', 1.0},        {"ft", 'L', 0.3048},      {"kip", 'F', 4448.2216152605},
    {"lb", 'F', 4.4482216152605}, {"lbf", 'F', 4.4482216152605}, {"N", 'F', 1.0},
    {"kN", 'F', 1e3},
};

int wr_unit_factor(const char *unit, char kind, wr_unit_system sys, double *factor) {
  if (!unit || !factor) return 0;
  if (unit[0] == '\0') {
    if (kind == 'A') { /* a bare angle column: rad */
      *factor = 1.0;
      return 1;
    }
    return 0;
  }
  for (size_t i = 0; i < sizeof UNITS / sizeof UNITS[0]; ++i) {
    if (strcmp(UNITS[i].name, unit) != 0 || UNITS[i].kind != kind) continue;
    double to = 1.0; /* the case unit in SI */
    if (kind == 'L') to = sys == WR_UNITS_KIP_IN_S ? 0.0254 : 1.0;
    if (kind == 'F') to = sys == WR_UNITS_KIP_IN_S ? 4448.2216152605 : 1.0;
    *factor = UNITS[i].si / to;
    return 1;
  }
  return 0;
}

/* ---- CSV via libcsv --------------------------------------------------------- */
typedef struct csv_ctx {
  wr_table *tab;
  int header_done;
  int field;          /* index in the current row */
  double row[WR_TABLE_MAX_COLS];
  long line;          /* file line of the current row */
  wr_status st;
  wr_error *err;
  const char *path;
} csv_ctx;

static void split_header(const char *s, size_t len, char *name, char *unit) {
  char buf[256];
  if (len >= sizeof buf) len = sizeof buf - 1;
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *p = buf;
  while (isspace((unsigned char)*p)) ++p;
  char *lb = strchr(p, '['), *rb = lb ? strchr(lb, ']') : NULL;
  unit[0] = '\0';
  if (lb && rb) {
    size_t ul = (size_t)(rb - lb - 1);
    if (ul >= WR_NAME_LEN) ul = WR_NAME_LEN - 1;
    memcpy(unit, lb + 1, ul);
    unit[ul] = '\0';
    *lb = '\0';
  }
  size_t nl = strlen(p);
  while (nl > 0 && isspace((unsigned char)p[nl - 1])) p[--nl] = '\0';
  snprintf(name, WR_NAME_LEN, "%.47s", p);
}

static void csv_field_cb(void *s, size_t len, void *data) {
  csv_ctx *c = data;
  if (c->st != WR_OK) return;
  if (!c->header_done) {
    char name[WR_NAME_LEN], unit[WR_NAME_LEN];
    /* a UTF-8 byte-order mark before the first header field is not part of its name */
    if (c->tab->ncols == 0 && len >= 3 && !memcmp(s, "\xEF\xBB\xBF", 3)) s = (char *)s + 3, len -= 3;
    split_header(s, len, name, unit);
    if (name[0] == '\0') {
      c->st = wr_error_set(c->err, WR_ERR_DATA, "", NAN, "%s line %ld: empty column name (column %d)",
                           c->path, c->line, c->tab->ncols + 1);
    } else if (wr_table_add_col(c->tab, name, unit) < 0) {
      c->st = wr_error_set(c->err, WR_ERR_DATA, name, NAN, "%s line %ld: too many columns (at most %d)",
                           c->path, c->line, WR_TABLE_MAX_COLS);
    }
    return;
  }
  if (c->field >= c->tab->ncols) {
    c->st = wr_error_set(c->err, WR_ERR_DATA, "", NAN, "%s line %ld: more fields than the %d header columns",
                         c->path, c->line, c->tab->ncols);
    return;
  }
  char sbuf[128], *buf = sbuf;
  if (len >= sizeof sbuf) { /* a long field is read whole (it was cut at 127 bytes: read as 0) */
    buf = malloc(len + 1);
    if (!buf) {
      c->st = wr_error_set(c->err, WR_ERR_NOMEM, "", NAN, "%s line %ld: out of memory", c->path, c->line);
      return;
    }
  }
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *end;
  double v = strtod(buf, &end);
  while (isspace((unsigned char)*end)) ++end;
  if (end == buf || *end != '\0') {
    c->st = wr_error_set(c->err, WR_ERR_DATA, c->tab->names[c->field], NAN,
                         "%s line %ld, column '%s': '%.60s%s' is not a number", c->path, c->line,
                         c->tab->names[c->field], buf, len > 60 ? "..." : "");
  } else {
    c->row[c->field++] = v;
  }
  if (buf != sbuf) free(buf);
}

static void csv_row_cb(int ch, void *data) {
  csv_ctx *c = data;
  if (c->st != WR_OK) return;
  if (!c->header_done) {
    c->header_done = 1;
    return;
  }
  if (c->field != c->tab->ncols) {
    c->st = wr_error_set(c->err, WR_ERR_DATA, "", NAN, "%s line %ld: %d fields, the header has %d",
                         c->path, c->line, c->field, c->tab->ncols);
    return;
  }
  c->field = 0;
  if (wr_table_push(c->tab, c->row) != WR_OK)
    c->st = wr_error_set(c->err, WR_ERR_NOMEM, "", NAN, "%s: out of memory", c->path);
}

static wr_status read_csv(const char *path, wr_table *tab, wr_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) return wr_error_set(err, WR_ERR_IO, "", NAN, "cannot open record '%s'", path);
  struct csv_parser p;
  if (csv_init(&p, CSV_APPEND_NULL) != 0) {
    fclose(f);
    return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "csv_init failed");
  }
  csv_ctx c = {.tab = tab, .st = WR_OK, .err = err, .path = path};
  char line[1 << 16];
  while (c.st == WR_OK && fgets(line, sizeof line, f)) {
    ++c.line;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      c.st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s line %ld: line too long", path, c.line);
      break;
    }
    const char *q = line;
    while (*q == ' ' || *q == '\t') ++q;
    if (*q == '#' || *q == '\n' || *q == '\r' || *q == '\0') continue; /* comment or blank */
    if (csv_parse(&p, line, len, csv_field_cb, csv_row_cb, &c) != len)
      c.st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s line %ld: %s", path, c.line,
                          csv_strerror(csv_error(&p)));
  }
  if (c.st == WR_OK) csv_fini(&p, csv_field_cb, csv_row_cb, &c);
  if (c.st == WR_OK && ferror(f)) c.st = wr_error_set(err, WR_ERR_IO, "", NAN, "error reading '%s'", path);
  csv_free(&p);
  fclose(f);
  if (c.st == WR_OK && tab->ncols == 0)
    c.st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: no header line", path);
  return c.st;
}

wr_status wr_csv_read_table(const char *path, wr_table *tab, wr_error *err) {
  wr_table_init(tab);
  return read_csv(path, tab, err);
}

/* ---- .mat via libmatio ---------------------------------------------------- */
/* Every real numeric vector of the file is a channel named after its
 * variable; a char variable NAME_unit gives its unit (else none: the case's
 * units, seconds and radians are assumed).  All channels must have the
 * length of the time vector. */
/* element i of a real numeric matio buffer as a double (the buffer holds the
 * variable's class type: double, single or an integer type) */
static double mat_elem(const matvar_t *v, size_t i) {
  switch (v->class_type) {
  case MAT_C_DOUBLE: return ((const double *)v->data)[i];
  case MAT_C_SINGLE: return ((const float *)v->data)[i];
  case MAT_C_INT8: return ((const int8_t *)v->data)[i];
  case MAT_C_UINT8: return ((const uint8_t *)v->data)[i];
  case MAT_C_INT16: return ((const int16_t *)v->data)[i];
  case MAT_C_UINT16: return ((const uint16_t *)v->data)[i];
  case MAT_C_INT32: return ((const int32_t *)v->data)[i];
  case MAT_C_UINT32: return ((const uint32_t *)v->data)[i];
  case MAT_C_INT64: return (double)((const int64_t *)v->data)[i];
  case MAT_C_UINT64: return (double)((const uint64_t *)v->data)[i];
  default: return NAN;
  }
}

static size_t mat_class_size(enum matio_classes c) {
  switch (c) {
  case MAT_C_DOUBLE: case MAT_C_INT64: case MAT_C_UINT64: return 8;
  case MAT_C_SINGLE: case MAT_C_INT32: case MAT_C_UINT32: return 4;
  case MAT_C_INT16: case MAT_C_UINT16: return 2;
  case MAT_C_INT8: case MAT_C_UINT8: return 1;
  default: return 0;
  }
}

static wr_status read_mat(const char *path, wr_table *tab, wr_error *err) {
  /* a variable may claim more samples than the file could hold (a 255-byte
   * file asked for 8.5 GB): its size is checked from its header, before its
   * data are read, against 1000x the file (zlib compresses a smooth channel
   * by far less) */
  FILE *fsz = fopen(path, "rb");
  if (!fsz) return wr_error_set(err, WR_ERR_IO, "", NAN, "cannot open MATLAB file '%s'", path);
  fseek(fsz, 0, SEEK_END);
  long fbytes = ftell(fsz);
  fclose(fsz);
  /* and every variable's header, before libmatio allocates what it claims */
  wr_status pst = wr_mat_precheck(path, err);
  if (pst != WR_OK) return pst;
  mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
  if (!mat) return wr_error_set(err, WR_ERR_IO, "", NAN, "cannot open MATLAB file '%s'", path);
  wr_status st = WR_OK;
  double *cols[WR_TABLE_MAX_COLS] = {0};
  size_t len = 0;
  int nc = 0;
  char units[WR_TABLE_MAX_COLS][WR_NAME_LEN] = {{0}};
  char names[WR_TABLE_MAX_COLS][WR_NAME_LEN] = {{0}};
  matvar_t *v;
  /* first pass: numeric vectors (the header first, then the data) */
  while (st == WR_OK && (v = Mat_VarReadNextInfo(mat)) != NULL) {
    size_t esz = mat_class_size(v->class_type);
    if (!esz || v->rank != 2 || !v->dims || (v->dims[0] != 1 && v->dims[1] != 1) || v->isComplex ||
        v->isLogical || !v->name) {
      Mat_VarFree(v);
      continue; /* not a channel (text, structure, matrix, complex) */
    }
    size_t n = v->dims[0] * v->dims[1];
    if (v->dims[0] && n / v->dims[0] != v->dims[1]) n = SIZE_MAX;
    if (n > (SIZE_MAX / 8) / 1000 || (double)n * (double)esz > 1000.0 * (double)fbytes + 1e6) {
      st = wr_error_set(err, WR_ERR_DATA, v->name, NAN,
                        "%s: channel '%s' claims %zu x %zu samples, more than the %ld-byte file can hold", path,
                        v->name, v->dims[0], v->dims[1], fbytes);
      Mat_VarFree(v);
      break;
    }
    if (Mat_VarReadDataAll(mat, v) != 0 || !v->data || v->nbytes < n * esz) {
      /* the info's data could not be read: read the variable by name */
      char nm[WR_NAME_LEN];
      snprintf(nm, sizeof nm, "%s", v->name);
      Mat_VarFree(v);
      v = Mat_VarRead(mat, nm);
      if (!v || !v->data || v->nbytes < n * mat_class_size(v->class_type) || mat_class_size(v->class_type) == 0) {
        st = wr_error_set(err, WR_ERR_DATA, nm, NAN, "%s: channel '%s': its data cannot be read", path, nm);
        if (v) Mat_VarFree(v);
        break;
      }
    }
    if (nc == WR_TABLE_MAX_COLS) {
      st = wr_error_set(err, WR_ERR_DATA, v->name ? v->name : "", NAN, "%s: too many channels", path);
    } else if (nc > 0 && n != len) { /* (not `len &&`: a first channel of 0 samples let a longer one overrun it) */
      st = wr_error_set(err, WR_ERR_DATA, v->name ? v->name : "", NAN,
                        "%s: channel '%s' has %zu samples, the first has %zu", path,
                        v->name ? v->name : "?", n, len);
    } else {
      len = n;
      cols[nc] = malloc((n ? n : 1) * sizeof(double));
      if (!cols[nc]) {
        st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
      } else {
        for (size_t i = 0; i < n; ++i) cols[nc][i] = mat_elem(v, i);
        snprintf(names[nc], WR_NAME_LEN, "%s", v->name ? v->name : "");
        ++nc;
      }
    }
    Mat_VarFree(v);
  }
  /* units: char variables NAME_unit */
  for (int j = 0; st == WR_OK && j < nc; ++j) {
    char uname[WR_NAME_LEN + 8];
    snprintf(uname, sizeof uname, "%.47s_unit", names[j]);
    matvar_t *u = Mat_VarRead(mat, uname);
    if (u && u->class_type == MAT_C_CHAR && u->data && u->rank == 2 && u->dims) {
      size_t n = u->dims[0] * u->dims[1], k = 0;
      /* no more characters than the data hold (dims larger than the data
       * were a heap over-read) */
      size_t csz = u->data_type == MAT_T_UINT16 || u->data_type == MAT_T_UTF16 ? 2 : 1;
      if (n > u->nbytes / csz) n = u->nbytes / csz;
      for (size_t i = 0; i < n && k + 1 < WR_NAME_LEN; ++i) { /* 8- or 16-bit characters */
        unsigned c = u->data_type == MAT_T_UINT16 || u->data_type == MAT_T_UTF16 ? ((const unsigned short *)u->data)[i]
                                                                                : ((const unsigned char *)u->data)[i];
        if (c && c < 128) units[j][k++] = (char)c;
      }
      units[j][k] = '\0';
    }
    if (u) Mat_VarFree(u);
  }
  Mat_Close(mat);
  if (st == WR_OK && nc == 0) st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: no numeric vectors", path);
  for (int j = 0; st == WR_OK && j < nc; ++j)
    if (wr_table_add_col(tab, names[j], units[j]) < 0)
      st = wr_error_set(err, WR_ERR_DATA, names[j], NAN, "%s: bad channel '%s'", path, names[j]);
  double row[WR_TABLE_MAX_COLS];
  for (size_t i = 0; st == WR_OK && i < len; ++i) {
    for (int j = 0; j < nc; ++j) row[j] = cols[j][i];
    st = wr_table_push(tab, row);
    if (st != WR_OK) st = wr_error_set(err, st, "", NAN, "%s: out of memory after %zu of %zu samples", path, i, len);
  }
  for (int j = 0; j < nc; ++j) free(cols[j]);
  return st;
}

/* ---- Savitzky-Golay ------------------------------------------------------------ */
/* Weights w[k], k = 0..2m, for the derivative `deriv` at position `at`
 * (sample index within the window, 0..2m) of the order-`order` least-squares
 * polynomial, in units of 1/dt^deriv.  Column j of the pseudo-inverse of the
 * Vandermonde matrix V (V_kj = (k - at)^j) gives the coefficient c_j. */
static int sg_weights(int m, int order, int deriv, int at, double *w) {
  int np = 2 * m + 1, nc = order + 1, info = 0;
  double V[64 * 8], B[64 * 64];
  if (np > 64 || nc > 8) return -1;
  for (int k = 0; k < np; ++k)
    for (int j = 0; j < nc; ++j) V[k + j * np] = pow((double)(k - at), j);
  /* solve V c = e_k for every k: B = identity (np x np) */
  for (int k = 0; k < np * np; ++k) B[k] = 0;
  for (int k = 0; k < np; ++k) B[k + k * np] = 1;
  double work[4096];
  int lwork = 4096;
  dgels_("N", &np, &nc, &np, V, &np, B, &np, work, &lwork, &info);
  if (info != 0) return -1;
  double fact = 1;
  for (int j = 2; j <= deriv; ++j) fact *= j;
  for (int k = 0; k < np; ++k) w[k] = fact * B[deriv + k * np]; /* row `deriv` of the solution */
  return 0;
}

wr_status wr_savgol(const double *y, size_t n, double dt, int m, int order, int deriv,
                    double *out, wr_error *err) {
  if (!y || !out || m < 1 || m > 31 || order < deriv || order >= 2 * m + 1 || order > 6 || deriv < 0 ||
      deriv > 2 || !(dt > 0) || n < (size_t)(2 * m + 1))
    return wr_error_set(err, WR_ERR_INPUT, "savgol", NAN,
                        "Savitzky-Golay: need n >= 2m+1, order < 2m+1, deriv <= order (n=%zu m=%d order=%d)",
                        n, m, order);
  int np = 2 * m + 1;
  double w[64], scale = pow(dt, -deriv);
  if (sg_weights(m, order, deriv, m, w) != 0)
    return wr_error_set(err, WR_ERR_INPUT, "savgol", NAN, "Savitzky-Golay weights failed");
  for (size_t i = (size_t)m; i + (size_t)m < n; ++i) {
    double s = 0;
    for (int k = 0; k < np; ++k) s += w[k] * y[i - (size_t)m + (size_t)k];
    out[i] = s * scale;
  }
  for (int at = 0; at < m; ++at) { /* ends: the first / last window, evaluated off-centre */
    double wl[64], wr[64];
    if (sg_weights(m, order, deriv, at, wl) != 0 || sg_weights(m, order, deriv, np - 1 - at, wr) != 0)
      return wr_error_set(err, WR_ERR_INPUT, "savgol", NAN, "Savitzky-Golay weights failed");
    double sl = 0, sr = 0;
    for (int k = 0; k < np; ++k) {
      sl += wl[k] * y[k];
      sr += wr[k] * y[n - (size_t)np + (size_t)k];
    }
    out[at] = sl * scale;
    out[n - 1 - (size_t)at] = sr * scale;
  }
  return WR_OK;
}

/* ---- geometry ---------------------------------------------------------------- */
double wr_theta_from_top(double u, double y_s, double b) {
  /* u(th) = -y_s sin th - sgn(th) b (1 - cos th): odd and decreasing */
  double th = -u / y_s;
  for (int it = 0; it < 50; ++it) {
    double s = th >= 0 ? 1.0 : -1.0;
    double f = -y_s * sin(th) - s * b * (1 - cos(th)) - u;
    double fp = -y_s * cos(th) - s * b * sin(th);
    double d = f / fp;
    th -= d;
    if (fabs(d) < 1e-15 * (1 + fabs(th))) break;
  }
  return th;
}

/* ---- channels ----------------------------------------------------------------- */
static int name_is(const char *col, const char *want) { return strcasecmp(col, want) == 0; }

static int find_col(const wr_table *tab, const char *given, const char *const *defaults) {
  for (int j = 0; j < tab->ncols; ++j) {
    if (given && given[0]) {
      if (name_is(tab->names[j], given)) return j;
      continue;
    }
    for (const char *const *d = defaults; *d; ++d)
      if (name_is(tab->names[j], *d)) return j;
  }
  return -1;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, size_t n) {
  if (n == 0) return NAN;
  qsort(v, n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* a sample noise's sigma from n absolute first differences (reordered):
 * their robust scale, a difference of two samples having sqrt(2) sigma */
static double sigma_from_diffs(double *absdiff, size_t n) { return 1.4826 * median(absdiff, n) / sqrt(2.0); }

/* the sample noise of channels cols[0..nc) (scaled by fac) from their first
 * differences over the first i0 rows (the rest before the release), pooled;
 * NaN without 8 finite differences */
static double rest_noise(const wr_table *tab, const int *cols, const double *fac, int nc, size_t i0) {
  if (nc <= 0 || i0 < 9) return NAN;
  double *dif = malloc((i0 - 1) * (size_t)nc * sizeof *dif);
  if (!dif) return NAN;
  size_t k = 0;
  for (int l = 0; l < nc; ++l)
    for (size_t i = 0; i + 1 < i0; ++i) {
      double a = wr_table_at(tab, i, cols[l]) * fac[l], b = wr_table_at(tab, i + 1, cols[l]) * fac[l];
      if (isfinite(a) && isfinite(b)) dif[k++] = fabs(b - a);
    }
  double sg = k >= 8 ? sigma_from_diffs(dif, k) : NAN;
  free(dif);
  return sg;
}

/* release detection on theta (times in t); returns the index of the first
 * sample kept and sets *t_r, *sigma, *theta0.  The quiet stretch before the
 * release is found by growing it from the first 8 samples: rest value
 * (median) and noise (from the first differences' median) over the stretch,
 * then the first sample farther than max(6 sigma, 2% of the rest value) from
 * it ends the stretch; repeated with the longer stretch until it stops
 * growing.  Nothing depends on the record's length (it used the first n/20
 * samples, which on a 30 s record with 0.3 s of rest reached into the motion:
 * "release at 0 s; theta0 nan"). */
static wr_status find_release(const double *t, const double *th, size_t n, const char *label,
                              double *t_r, double *sigma, double *theta0, double *drift,
                              wr_error *err) {
  size_t lead = n < 8 ? n : 8;
  double *tmp = malloc(n * sizeof *tmp);
  if (!tmp) return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  double rest = NAN, thresh = NAN;
  size_t i1 = 0;
  for (int pass = 0; pass < 50; ++pass) {
    for (size_t i = 0; i < lead; ++i) tmp[i] = th[i];
    rest = median(tmp, lead);
    for (size_t i = 0; i + 1 < lead; ++i) tmp[i] = fabs(th[i + 1] - th[i]);
    *sigma = lead > 1 ? sigma_from_diffs(tmp, lead - 1) : 0;
    thresh = fmax(6 * *sigma, 0.02 * fabs(rest));
    i1 = 0;
    while (i1 < n && fabs(th[i1] - rest) <= thresh) ++i1;
    if (i1 <= lead || i1 == n) break;
    lead = i1;
  }
  if (fabs(rest) < 10 * *sigma || i1 == n || i1 == 0) {
    free(tmp);
    return wr_error_set(err, WR_ERR_DATA, "theta", NAN,
                        "%s: no release found: the record must start at rest at the imposed drift "
                        "(rest value %.4g rad, noise %.2g rad); use --no-release to keep the file's clock",
                        label, rest, *sigma);
  }
  /* refine from the leading quiet samples: rest value over all of them */
  size_t q = 0;
  for (size_t i = 0; i < i1; ++i) tmp[q++] = th[i];
  rest = median(tmp, q);
  /* sqrt|theta - rest| ~ linear in t after the release: fit until it moved 15% */
  size_t i2 = i1;
  while (i2 < n && fabs(th[i2] - rest) < 0.15 * fabs(rest)) ++i2;
  if (i2 >= n) i2 = n - 1;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (size_t i = i1; i <= i2; ++i) {
    double x = t[i], y = sqrt(fabs(th[i] - rest));
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++k;
  }
  double tr = i1 > 0 ? t[i1 - 1] : t[0];
  if (k >= 2) {
    double den = k * sxx - sx * sx, slope = (k * sxy - sx * sy) / den, icp = (sy - slope * sx) / k;
    if (den > 0 && slope > 0) tr = -icp / slope;
  }
  /* clamp to the quiet stretch before the detected motion */
  double tmin = t[0], tmax = t[i1];
  if (tr < tmin) tr = tmin;
  if (tr > tmax) tr = tmax;
  /* over the samples before the release (the quiet stretch's last few hold
   * the motion's start): the noise from their first differences, and the
   * drift of the rest value, their least-squares slope */
  size_t nr = 0;
  while (nr < i1 && t[nr] < tr) ++nr;
  if (nr >= 8) {
    for (size_t i = 0; i + 1 < nr; ++i) tmp[i] = fabs(th[i + 1] - th[i]);
    *sigma = sigma_from_diffs(tmp, nr - 1);
  }
  double ux = 0, uy = 0, uxx = 0, uxy = 0;
  for (size_t i = 0; i < nr; ++i) ux += t[i], uy += th[i], uxx += t[i] * t[i], uxy += t[i] * th[i];
  double kk = (double)nr, dd = kk * uxx - ux * ux;
  *drift = nr >= 3 && dd > 0 ? (kk * uxy - ux * uy) / dd : 0.0;
  free(tmp);
  *t_r = tr;
  *theta0 = rest;
  return WR_OK;
}

wr_status wr_record_from_table(const wr_table *tab, const char *label, const wr_model_def *def,
                               const wr_record_map *map, const wr_record_opts *opts_in,
                               wr_record *out, wr_error *err) {
  static const char *const t_names[] = {"t", "time", NULL};
  static const char *const th_names[] = {"theta", "rotation", NULL};
  static const char *const top_names[] = {"top", "top_disp", "top_dx", "u_top", NULL};
  static const char *const tdn_names[] = {"tendon_force", "tendon1_force", "F_PT", NULL};
  wr_record_map mp = map ? *map : (wr_record_map){0};
  wr_record_opts opts = opts_in ? *opts_in : wr_default_record_opts();
  if (!tab || !def || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(out, 0, sizeof *out);
  snprintf(out->source, sizeof out->source, "%s", label ? label : "record");
  label = out->source;
  wr_unit_system sys = def->units.system;
  int ct = find_col(tab, mp.time, t_names);
  if (ct < 0)
    return wr_error_set(err, WR_ERR_DATA, mp.time ? mp.time : "t", NAN,
                        "%s: missing the time column ('%s')", label, mp.time ? mp.time : "t [s]");
  int cth = find_col(tab, mp.theta, th_names);
  int ctop = cth < 0 ? find_col(tab, mp.top, top_names) : -1;
  if (cth < 0 && ctop < 0)
    return wr_error_set(err, WR_ERR_DATA, "theta", NAN,
                        "%s: missing the rotation: need a column 'theta [rad]' or a top "
                        "displacement 'top [%s]' (or name it with --theta / --top)",
                        label, def->units.length);
  int ctd = find_col(tab, mp.tendon, tdn_names);
  if (mp.tendon && mp.tendon[0] && ctd < 0)
    return wr_error_set(err, WR_ERR_DATA, mp.tendon, NAN, "%s: missing the tendon column '%s'", label, mp.tendon);
  double ft, fth, ftd = 1;
  if (!wr_unit_factor(tab->units[ct], 'T', sys, &ft))
    return wr_error_set(err, WR_ERR_DATA, tab->names[ct], NAN, "%s: column '%s': unknown time unit '%s' (s or ms)",
                        label, tab->names[ct], tab->units[ct]);
  int cang = cth >= 0 ? cth : ctop;
  if (!wr_unit_factor(tab->units[cang], cth >= 0 ? 'A' : 'L', sys, &fth))
    return wr_error_set(err, WR_ERR_DATA, tab->names[cang], NAN, "%s: column '%s': unit '%s' is not %s",
                        label, tab->names[cang], tab->units[cang],
                        cth >= 0 ? "an angle (rad, deg, mrad)" : "a length (in, mm, cm, m, ft)");
  if (ctd >= 0 && !wr_unit_factor(tab->units[ctd], 'F', sys, &ftd))
    return wr_error_set(err, WR_ERR_DATA, tab->names[ctd], NAN, "%s: column '%s': unit '%s' is not a force",
                        label, tab->names[ctd], tab->units[ctd]);
  size_t n = tab->nrows;
  int m = opts.sg_half_window;
  if (n < 2) return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: %zu samples: too short", label, n);
  /* LEDs from the case's bottom sensors */
  int cled[WR_RECORD_MAX_LEDS];
  double fled[WR_RECORD_MAX_LEDS];
  for (int s = 0; s < def->n_sensors && out->n_leds < WR_RECORD_MAX_LEDS; ++s) {
    if (!def->sensors[s].bottom) continue;
    char want[40];
    snprintf(want, sizeof want, "%s_dy", def->sensors[s].name);
    static const char *const none[] = {NULL};
    int c = find_col(tab, want, none);
    if (c < 0) continue;
    if (!wr_unit_factor(tab->units[c], 'L', sys, &fled[out->n_leds]))
      return wr_error_set(err, WR_ERR_DATA, tab->names[c], NAN, "%s: column '%s': unit '%s' is not a length",
                          label, tab->names[c], tab->units[c]);
    cled[out->n_leds] = c;
    out->led_x[out->n_leds] = def->sensors[s].x;
    snprintf(out->led_name[out->n_leds], sizeof out->led_name[0], "%s", def->sensors[s].name);
    out->n_leds++;
  }
  /* raw channels, checked */
  double *t = malloc(n * sizeof *t), *th = malloc(n * sizeof *th);
  if (!t || !th) {
    free(t), free(th);
    return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  }
  wr_status st = WR_OK;
  double ys = def->body.height, bw = def->body.half_width;
  if (cth < 0 && !(ys > 0 && bw >= 0)) {
    free(t), free(th);
    return wr_error_set(err, WR_ERR_DATA, tab->names[ctop], NAN,
                        "%s: the rotation from the top displacement '%s' needs the specimen's height and "
                        "width: give the case (--case CASE)", label, tab->names[ctop]);
  }
  for (int s = 0; s < def->n_sensors; ++s)
    if (strcmp(def->sensors[s].name, "top") == 0) ys = def->sensors[s].y;
  for (size_t i = 0; i < n && st == WR_OK; ++i) {
    t[i] = wr_table_at(tab, i, ct) * ft;
    double a = wr_table_at(tab, i, cang) * fth;
    if (!isfinite(t[i]) || !isfinite(a))
      st = wr_error_set(err, WR_ERR_DATA, tab->names[isfinite(t[i]) ? cang : ct], t[i],
                        "%s: data row %zu, column '%s': not a finite number", label, i + 1,
                        tab->names[isfinite(t[i]) ? cang : ct]);
    else if (i > 0 && !(t[i] > t[i - 1]))
      st = wr_error_set(err, WR_ERR_DATA, tab->names[ct], t[i],
                        "%s: data row %zu: time %.9g s does not increase (previous %.9g s)", label, i + 1,
                        t[i], t[i - 1]);
    th[i] = cth >= 0 ? a : wr_theta_from_top(a, ys, bw);
  }
  if (st == WR_OK && (n < (size_t)(2 * m + 1) || n < 16))
    st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: %zu samples: too short", label, n);
  if (st == WR_OK) {
    double *dts = malloc((n - 1) * sizeof *dts);
    if (!dts) st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
    for (size_t i = 0; dts && i + 1 < n; ++i) dts[i] = t[i + 1] - t[i];
    if (dts) out->dt = median(dts, n - 1);
    free(dts);
    for (size_t i = 0; st == WR_OK && i + 1 < n; ++i)
      if (t[i + 1] - t[i] > 3 * out->dt || t[i + 1] - t[i] < 0.5 * out->dt)
        st = wr_error_set(err, WR_ERR_DATA, tab->names[ct], t[i],
                          "%s: data row %zu: sampling gap of %.4g s at t = %.6g s (median interval %.4g s); "
                          "the analysis needs uniform sampling",
                          label, i + 2, t[i + 1] - t[i], t[i], out->dt);
  }
  /* release and offset */
  size_t i0 = 0;
  double tr = t[0];
  if (st == WR_OK && opts.detect_release) {
    st = find_release(t, th, n, label, &tr, &out->noise, &out->theta0, &out->rest_drift, err);
    while (st == WR_OK && i0 < n && t[i0] < tr) ++i0;
  } else if (st == WR_OK) {
    out->theta0 = th[0];
  }
  size_t i_end = n;
  if (opts.duration > 0)
    while (i_end > i0 && t[i_end - 1] - tr > opts.duration) --i_end;
  if (st == WR_OK && i_end - i0 < (size_t)(2 * m + 1) + 8)
    st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: only %zu samples after the release", label, i_end - i0);
  if (st == WR_OK && opts.remove_offset) {
    size_t nt = (i_end - i0) / 20;
    if (nt < 8) nt = 8;
    double mean = 0, var = 0;
    for (size_t i = i_end - nt; i < i_end; ++i) mean += th[i];
    mean /= (double)nt;
    for (size_t i = i_end - nt; i < i_end; ++i) var += (th[i] - mean) * (th[i] - mean);
    var /= (double)nt;
    if (sqrt(var) < 0.02 * fabs(out->theta0) && fabs(mean) < 0.2 * fabs(out->theta0)) {
      out->offset = mean;
      out->offset_removed = 1;
      /* at rest: the tail's spread is within a few times the sensor's noise
       * (when the release gave it); the mean of a tail still rocking by a
       * fraction of a milliradian is biased (3.4 sigma on the bed's free
       * control, whose tail spreads by 28 sigma; the controlled-rocking
       * records at rest spread by 2.6-3.6 sigma) */
      out->offset_at_rest = !(out->noise > 0) || sqrt(var) < 5 * out->noise;
    }
  }
  if (st == WR_OK && opts.detect_release && i_end - i0 >= 64) {
    /* the noise from the rest before the release and, when the record ends
     * at rest, from its tail too: a short rest (0.1 s at 120 Hz: 12 samples)
     * gives the noise to ~40%, a long record's quiet tail to a few percent.
     * The tail (the last tenth after the release, at least 32 samples) is at
     * rest when its spread about its own line is within 1.5x the noise its
     * first differences give (a tail still rocking slowly is smooth: its
     * spread is many times that) */
    size_t nt = (i_end - i0) / 10, a = i_end - nt;
    if (nt < 32) nt = 32, a = i_end - nt;
    double *dif = malloc((i0 + nt) * sizeof *dif);
    if (dif) {
      size_t k = 0;
      for (size_t i = a; i + 1 < i_end; ++i) dif[k++] = fabs(th[i + 1] - th[i]);
      double s_tail = sigma_from_diffs(dif, k);
      double ux = 0, uy = 0, uxx = 0, uxy = 0, nk = (double)nt;
      for (size_t i = a; i < i_end; ++i) ux += t[i], uy += th[i], uxx += t[i] * t[i], uxy += t[i] * th[i];
      double den = nk * uxx - ux * ux, b = den > 0 ? (nk * uxy - ux * uy) / den : 0, c = (uy - b * ux) / nk;
      double ss = 0;
      for (size_t i = a; i < i_end; ++i) ss += (th[i] - c - b * t[i]) * (th[i] - c - b * t[i]);
      double spread = sqrt(ss / nk);
      /* ... and when its noise agrees with the rest's within 3x (the rest's
       * own estimate is good to ~50% at 12 samples: 0.44x on test_record's
       * 10 s record with 0.1 s of rest): a tail that vibrates
       * faster than the sampling resolves (full-contact rocking on the pad)
       * looks like noise to both tests above, at several times its level
       * (test_record's 6 s top-displacement record: 4.8x) */
      if (s_tail > 0 && spread < 1.5 * s_tail && s_tail < 3 * out->noise && s_tail > out->noise / 3) {
        /* dif[0..k) still holds the tail's differences (median only reorders them) */
        for (size_t i = 0; i + 1 < i0 && t[i + 1] < tr; ++i) dif[k++] = fabs(th[i + 1] - th[i]);
        out->noise = sigma_from_diffs(dif, k);
        out->noise_from_tail = 1;
      }
      free(dif);
    }
  }
  size_t nn = st == WR_OK ? i_end - i0 : 0;
  if (st == WR_OK) {
    out->n = nn;
    out->t = malloc(nn * sizeof(double));
    out->theta = malloc(nn * sizeof(double));
    out->theta_dot = malloc(nn * sizeof(double));
    out->theta_ddot = malloc(nn * sizeof(double));
    if (ctd >= 0) out->tendon = malloc(nn * sizeof(double));
    for (int l = 0; l < out->n_leds; ++l) out->led_dy[l] = malloc(nn * sizeof(double));
    int bad = !out->t || !out->theta || !out->theta_dot || !out->theta_ddot || (ctd >= 0 && !out->tendon);
    for (int l = 0; l < out->n_leds; ++l) bad |= !out->led_dy[l];
    if (bad) st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  }
  for (size_t i = 0; st == WR_OK && i < nn; ++i) {
    size_t r = i0 + i;
    out->t[i] = t[r] - tr;
    out->theta[i] = th[r] - out->offset;
    if (out->tendon) {
      out->tendon[i] = wr_table_at(tab, r, ctd) * ftd;
      if (!isfinite(out->tendon[i]))
        st = wr_error_set(err, WR_ERR_DATA, tab->names[ctd], t[r], "%s: data row %zu, column '%s': not finite",
                          label, r + 1, tab->names[ctd]);
    }
    for (int l = 0; st == WR_OK && l < out->n_leds; ++l) {
      out->led_dy[l][i] = wr_table_at(tab, r, cled[l]) * fled[l];
      if (!isfinite(out->led_dy[l][i]))
        st = wr_error_set(err, WR_ERR_DATA, tab->names[cled[l]], t[r], "%s: data row %zu, column '%s': not finite",
                          label, r + 1, tab->names[cled[l]]);
    }
  }
  /* the tendon channel's noise: from the first differences over the rest
   * before the release (robust, as theta's), when there are 8 rows of it */
  out->tendon_noise = st == WR_OK && ctd >= 0 ? rest_noise(tab, &ctd, &ftd, 1, i0) : NAN;
  /* the LED channels' noise, pooled over all of them, the same way */
  out->led_noise = st == WR_OK ? rest_noise(tab, cled, fled, out->n_leds, i0) : NAN;
  /* LED channels keep the file's zero: vertical displacement from the upright rest */
  if (st == WR_OK) st = wr_savgol(out->theta, nn, out->dt, m, opts.sg_order, 1, out->theta_dot, err);
  if (st == WR_OK) st = wr_savgol(out->theta, nn, out->dt, m, opts.sg_order < 2 ? 2 : opts.sg_order, 2,
                                  out->theta_ddot, err);
  out->t_release_raw = tr;
  out->from_top = cth < 0;
  if (out->theta0 != 0 && opts.remove_offset) out->theta0 -= out->offset;
  free(t);
  free(th);
  if (st != WR_OK) wr_record_free(out);
  return st;
}

wr_status wr_record_read(const char *path, const wr_model_def *def, const wr_record_map *map,
                         const wr_record_opts *opts, wr_record *out, wr_error *err) {
  if (!path || !def || !out) return wr_error_set(err, WR_ERR_INPUT, "", NAN, "null argument");
  memset(out, 0, sizeof *out);
  wr_table tab;
  wr_table_init(&tab);
  size_t len = strlen(path);
  int is_mat = len > 4 && strcasecmp(path + len - 4, ".mat") == 0;
  wr_status st = is_mat ? read_mat(path, &tab, err) : read_csv(path, &tab, err);
  if (st == WR_OK) st = wr_record_from_table(&tab, path, def, map, opts, out, err);
  wr_table_free(&tab);
  return st;
}
