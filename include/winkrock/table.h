/* winkrock: a growable table of named, unit-labelled columns.
 *
 * Every time series winkrock produces (Winkler model, rigid models, measured
 * records after import) is a wr_table: row-major doubles, one name and one
 * unit string per column.  CSV headers are written as "name [unit]". */
#ifndef WINKROCK_TABLE_H
#define WINKROCK_TABLE_H

#include <stddef.h>
#include <stdio.h>

#include "winkrock/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_TABLE_MAX_COLS 96
#define WR_NAME_LEN 48

typedef struct wr_table {
  int ncols;
  char names[WR_TABLE_MAX_COLS][WR_NAME_LEN];
  char units[WR_TABLE_MAX_COLS][WR_NAME_LEN];
  size_t nrows;
  size_t cap;     /* rows allocated */
  double *data;   /* data[row * ncols + col] */
} wr_table;

/* An empty table with no columns. */
void wr_table_init(wr_table *t);
/* Free the rows (columns are kept; the struct may be reused). */
void wr_table_free(wr_table *t);
/* Append a column (only while nrows == 0).  Returns its index or -1. */
int wr_table_add_col(wr_table *t, const char *name, const char *unit);
/* Index of the column called `name`, or -1. */
int wr_table_col(const wr_table *t, const char *name);
/* Append one row of t->ncols values. */
wr_status wr_table_push(wr_table *t, const double *row);
/* Value at (row, col). */
static inline double wr_table_at(const wr_table *t, size_t row, int col) {
  return t->data[row * (size_t)t->ncols + (size_t)col];
}
/* Copy column `col` into out[0..nrows).  out must hold nrows doubles. */
void wr_table_column(const wr_table *t, int col, double *out);
/* Write as CSV with a "name [unit]" header.  %.10g numbers. */
wr_status wr_table_write_csv(const wr_table *t, const char *path, wr_error *err);
wr_status wr_table_fprint_csv(const wr_table *t, FILE *f);

#ifdef __cplusplus
}
#endif
#endif
