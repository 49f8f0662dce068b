/* cli_impacts: the impacts and half cycles of a model's output series, read
 * alike by run, compare, bench and sweep (cli.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

double cli_theta_floor(const wr_table *t, double theta0) {
  int ct = wr_table_col(t, "theta");
  double m = fabs(theta0);
  for (size_t i = 0; ct >= 0 && i < t->nrows; ++i) m = fmax(m, fabs(wr_table_at(t, i, ct)));
  return 0.01 * m;
}

wr_status cli_impacts(const wr_table *t, const wr_model_def *d, double I_o, double floor, wr_series_summary *s,
                      wr_error *err) {
  memset(s, 0, sizeof *s);
  int ct = wr_table_col(t, "theta"), cw = wr_table_col(t, "theta_dot");
  size_t n = t->nrows;
  if (n < 3 || ct < 0) return wr_error_set(err, WR_ERR_DATA, "theta", NAN, "fewer than 3 rows of theta");
  double *tt = malloc(n * sizeof *tt), *th = malloc(n * sizeof *th), *om = malloc(n * sizeof *om);
  wr_status st;
  if (!tt || !th || !om) {
    st = wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  } else {
    wr_table_column(t, 0, tt);
    wr_table_column(t, ct, th);
    if (cw >= 0) wr_table_column(t, cw, om);
    double guard, window;
    wr_model_impact_windows(d, &guard, &window);
    st = cw >= 0 ? wr_series_impacts_fitted(tt, th, om, n, I_o, floor, guard, window, s, err)
                 : wr_series_impacts(tt, th, NULL, n, I_o, floor, s, err);
  }
  free(tt);
  free(th);
  free(om);
  return st;
}
