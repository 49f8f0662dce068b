/* libFuzzer harness: the MATLAB .mat record reader (src/record.c through
 * libmatio: dimensions checked against the file's size before matio is asked
 * for memory).  Seeds: fuzz/corpus/mat/ (v5 files made by scipy). */
#include "fuzz_record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_init(".mat");
  fz_read(data, size);
  return 0;
}
