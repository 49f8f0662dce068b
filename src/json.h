/* Minimal JSON emission for the reports (strings escaped, non-finite
 * numbers as null).  Private to the library and the CLI. */
#ifndef WR_JSON_H
#define WR_JSON_H
#include <math.h>
#include <stdio.h>

static inline void wr_json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; ++s) {
    if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
    else fputc(*s, f);
  }
  fputc('"', f);
}

static inline void wr_json_num(FILE *f, double x) {
  if (isfinite(x)) fprintf(f, "%.10g", x);
  else fputs("null", f);
}
#endif
