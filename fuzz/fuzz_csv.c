/* libFuzzer harness: the CSV record reader and the record's preparation
 * (src/record.c: libcsv, headers with units, release detection, offset,
 * noise, Savitzky-Golay).  Seeds: fuzz/corpus/csv/. */
#include "fuzz_record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_init(".csv");
  fz_read(data, size);
  return 0;
}
