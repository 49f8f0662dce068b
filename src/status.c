#include "winkrock/status.h"

#include <signal.h>

static volatile sig_atomic_t interrupt_flag = 0;
void wr_request_interrupt(void) { interrupt_flag = 1; }
int wr_interrupt_requested(void) { return interrupt_flag != 0; }
void wr_interrupt_clear(void) { interrupt_flag = 0; }

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *wr_status_name(wr_status s) {
  switch (s) {
  case WR_OK: return "WR_OK";
  case WR_OVERTURNED: return "WR_OVERTURNED";
  case WR_INTERRUPTED: return "WR_INTERRUPTED";
  case WR_ERR_INPUT: return "WR_ERR_INPUT";
  case WR_ERR_CASE: return "WR_ERR_CASE";
  case WR_ERR_IO: return "WR_ERR_IO";
  case WR_ERR_SOLVER: return "WR_ERR_SOLVER";
  case WR_ERR_NOMEM: return "WR_ERR_NOMEM";
  case WR_ERR_STATIC: return "WR_ERR_STATIC";
  case WR_ERR_DATA: return "WR_ERR_DATA";
  }
  return "WR_UNKNOWN_STATUS";
}

void wr_error_clear(wr_error *err) {
  if (!err) return;
  err->status = WR_OK;
  err->time = NAN;
  err->field[0] = '\0';
  err->message[0] = '\0';
}

wr_status wr_error_set(wr_error *err, wr_status status, const char *field,
                       double time, const char *fmt, ...) {
  if (!err) return status;
  err->status = status;
  err->time = time;
  snprintf(err->field, sizeof err->field, "%s", field ? field : "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
  return status;
}
