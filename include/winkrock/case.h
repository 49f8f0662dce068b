/* winkrock: case files (YAML, parsed by libyaml).  See docs/case-format.md.
 * Every case declares its unit system; unknown keys are errors (typos must
 * not be silently ignored); each error names the field. */
#ifndef WINKROCK_CASE_H
#define WINKROCK_CASE_H

#include "winkrock/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_case {
  wr_model_def model;
  int has_geometry;          /* body given by column + blocks */
  wr_geometry_def geometry;
  char source[256];          /* the table/section it comes from */
} wr_case;

wr_status wr_case_load(const char *path, wr_case *out, wr_error *err);
wr_status wr_case_parse_string(const char *text, wr_case *out, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
