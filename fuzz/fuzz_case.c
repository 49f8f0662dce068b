/* libFuzzer harness: the case parser (src/case.c) on arbitrary bytes.  It
 * must accept or reject every input with a message, never crash, leak or
 * read out of bounds (ASan + UBSan).  Seeds: cases/ and fuzz/corpus/case/. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "winkrock/case.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  wr_case c;
  wr_error err;
  wr_status st = wr_case_parse_string(text, &c, &err);
  if (st != WR_OK && !err.message[0]) abort(); /* a rejection says why */
  if (getenv("WR_FUZZ_VERBOSE")) fprintf(stderr, "%s\n", st == WR_OK ? "accepted" : err.message);
  free(text);
  return 0;
}
