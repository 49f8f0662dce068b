/* winkrock: status codes and error records.
 *
 * Convention (after SUNDIALS): 0 is success, positive values are normal
 * outcomes that still end a run early (the body overturned), negative values
 * are errors.  The library never prints; every entry point that can fail
 * fills a wr_error with the field or the time that failed. */
#ifndef WINKROCK_STATUS_H
#define WINKROCK_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_status {
  WR_OK = 0,
  WR_OVERTURNED = 1,       /* the body tipped past its overturning angle */
  WR_INTERRUPTED = 2,      /* stopped on request (wr_request_interrupt: SIGINT/SIGTERM) */
  WR_ERR_INPUT = -1,       /* a definition field is missing, NaN or out of range */
  WR_ERR_CASE = -2,        /* the case file is malformed (YAML syntax, wrong type) */
  WR_ERR_IO = -3,          /* a file could not be read or written */
  WR_ERR_SOLVER = -4,      /* IDA/CVODE/KLU failed; see wr_error.time and .message */
  WR_ERR_NOMEM = -5,       /* allocation failed */
  WR_ERR_STATIC = -6,      /* no static equilibrium at the imposed drift */
  WR_ERR_DATA = -7         /* a series is too short or malformed for analysis */
} wr_status;

/* What failed, where and when.  `field` names the case-file field
 * (e.g. "pad.modulus") or is empty; `time` is the simulated time of a solver
 * failure or NaN. */
typedef struct wr_error {
  wr_status status;
  double time;
  char field[96];
  char message[512];
} wr_error;

/* Ask every running integration to stop at its next output time, keeping
 * what it computed (status WR_INTERRUPTED).  Async-signal-safe: a SIGINT or
 * SIGTERM handler may call it.  wr_interrupt_requested() reads the flag. */
void wr_request_interrupt(void);
int wr_interrupt_requested(void);
/* Clear the request (to finish writing what an interrupted fit found). */
void wr_interrupt_clear(void);

/* Short stable name of a status, e.g. "WR_ERR_INPUT". */
const char *wr_status_name(wr_status s);

/* Reset an error record to WR_OK (time = NaN, empty strings). */
void wr_error_clear(wr_error *err);

/* Fill err (if non-NULL) and return `status`.  printf-style message. */
wr_status wr_error_set(wr_error *err, wr_status status, const char *field,
                       double time, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
