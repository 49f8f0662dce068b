/* A MATLAB file's layout checked before libmatio reads it (src/matcheck.c). */
#ifndef WR_MATCHECK_H
#define WR_MATCHECK_H
#include "winkrock/status.h"

/* WR_OK when every variable's header fits in the file and claims no more
 * than it could hold (v5/v7; 7.3 passes unchecked); else WR_ERR_DATA naming
 * the variable's index and byte offset. */
wr_status wr_mat_precheck(const char *path, wr_error *err);
#endif
