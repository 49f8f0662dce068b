/* Shared by the record harnesses: the bytes go to a file with the reader's
 * extension (the readers take a path: libcsv and libmatio read files), then
 * wr_record_read prepares them against System 1 with post-tensioning (four
 * bottom LEDs, a tendon), so every column kind is exercised. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "winkrock/case.h"
#include "winkrock/record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static wr_case fz_case;
static int fz_ready;
static char fz_path[128];

static void fz_init(const char *ext) {
  if (fz_ready) return;
  wr_error err;
  if (wr_case_load("cases/system1_cr_5p5kip_3pct.yaml", &fz_case, &err) != WR_OK) {
    fprintf(stderr, "fuzz: run from the source tree (cases/system1_cr_5p5kip_3pct.yaml): %s\n", err.message);
    abort();
  }
  snprintf(fz_path, sizeof fz_path, "/tmp/wr_fuzz_%ld%s", (long)getpid(), ext);
  fz_ready = 1;
}

static void fz_read(const uint8_t *data, size_t size) {
  FILE *f = fopen(fz_path, "wb");
  if (!f) return;
  fwrite(data, 1, size, f);
  fclose(f);
  wr_record_map map = {0};
  wr_record_opts ro = wr_default_record_opts();
  wr_record rec;
  wr_error err;
  if (wr_record_read(fz_path, &fz_case.model, &map, &ro, &rec, &err) != WR_OK && !err.message[0]) abort();
  wr_record_free(&rec);
  remove(fz_path);
}
