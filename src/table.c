#include "winkrock/table.h"

#include "winkrock/atomic.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void wr_table_init(wr_table *t) { memset(t, 0, sizeof *t); }

void wr_table_free(wr_table *t) {
  free(t->data);
  t->data = NULL;
  t->nrows = t->cap = 0;
}

int wr_table_add_col(wr_table *t, const char *name, const char *unit) {
  if (t->nrows != 0 || t->ncols >= WR_TABLE_MAX_COLS) return -1;
  snprintf(t->names[t->ncols], WR_NAME_LEN, "%s", name);
  snprintf(t->units[t->ncols], WR_NAME_LEN, "%s", unit ? unit : "");
  return t->ncols++;
}

int wr_table_col(const wr_table *t, const char *name) {
  for (int c = 0; c < t->ncols; ++c)
    if (strcmp(t->names[c], name) == 0) return c;
  return -1;
}

wr_status wr_table_push(wr_table *t, const double *row) {
  if (t->nrows == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 1024;
    double *d = realloc(t->data, cap * (size_t)t->ncols * sizeof *d);
    if (!d) return WR_ERR_NOMEM;
    t->data = d;
    t->cap = cap;
  }
  memcpy(t->data + t->nrows * (size_t)t->ncols, row, (size_t)t->ncols * sizeof *row);
  t->nrows++;
  return WR_OK;
}

void wr_table_column(const wr_table *t, int col, double *out) {
  for (size_t r = 0; r < t->nrows; ++r) out[r] = wr_table_at(t, r, col);
}

wr_status wr_table_fprint_csv(const wr_table *t, FILE *f) {
  for (int c = 0; c < t->ncols; ++c)
    fprintf(f, "%s%s [%s]", c ? "," : "", t->names[c], t->units[c]);
  fputc('\n', f);
  for (size_t r = 0; r < t->nrows; ++r) {
    for (int c = 0; c < t->ncols; ++c)
      fprintf(f, "%s%.10g", c ? "," : "", wr_table_at(t, r, c));
    fputc('\n', f);
  }
  return ferror(f) ? WR_ERR_IO : WR_OK;
}

wr_status wr_table_write_csv(const wr_table *t, const char *path, wr_error *err) {
  /* whole or not at all (atomic.h): a full disk keeps the earlier file */
  wr_atomic a;
  FILE *f = wr_atomic_open(&a, path, err);
  if (!f) return WR_ERR_IO;
  if (wr_table_fprint_csv(t, f) != WR_OK) {
    wr_atomic_abort(&a);
    return wr_error_set(err, WR_ERR_IO, path, NAN, "write error on '%s': the earlier file, if any, is kept", path);
  }
  return wr_atomic_commit(&a, err);
}
