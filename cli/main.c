#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "winkrock/case.h"
#include "winkrock/model.h"

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: winkrock run CASE\n");
    return 2;
  }
  wr_case c;
  wr_error err;
  if (wr_case_load(argv[2], &c, &err) != WR_OK) {
    fprintf(stderr, "winkrock: %s [%s]\n", err.message, err.field);
    return 3;
  }
  wr_model *m;
  if (wr_model_create(&c.model, &m, &err) != WR_OK) {
    fprintf(stderr, "winkrock: %s [%s]\n", err.message, err.field);
    return 3;
  }
  wr_result r;
  wr_status st = wr_model_run(m, &r, &err);
  printf("status %s %s; rows %zu t_end %g steps %ld res %ld jac %ld wall %.3f s maxbal %.3g\n",
         wr_status_name(st), err.message, r.series.nrows, r.t_end, r.stats.steps,
         r.stats.res_evals, r.stats.jac_evals, r.stats.wall_seconds, r.stats.max_balance_error);
  wr_table_write_csv(&r.series, "out.csv", &err);
  wr_result_free(&r);
  wr_model_destroy(m);
  return 0;
}
