/* Minimal test harness: each check prints its expected value, its source and
 * the value obtained; the program's exit status is the number of failures. */
#ifndef WR_TEST_CHECK_H
#define WR_TEST_CHECK_H
#include <math.h>
#include <stdio.h>

static int wr_check_failures = 0;
static int wr_check_count = 0;

/* |got - want| <= tol (absolute) */
#define CHECK_NEAR(got, want, tol, what)                                          \
  do {                                                                            \
    double g_ = (got), w_ = (want), t_ = (tol);                                   \
    int ok_ = isfinite(g_) && fabs(g_ - w_) <= t_;                                \
    ++wr_check_count;                                                             \
    if (!ok_) ++wr_check_failures;                                                \
    printf("%s %-52s got %.8g want %.8g (tol %.3g)\n", ok_ ? "ok  " : "FAIL", what, \
           g_, w_, t_);                                                           \
  } while (0)

/* relative: |got - want| <= rtol * |want| */
#define CHECK_REL(got, want, rtol, what) CHECK_NEAR(got, want, (rtol) * fabs(want), what)

#define CHECK_TRUE(cond, what)                                                    \
  do {                                                                            \
    int ok_ = (cond);                                                             \
    ++wr_check_count;                                                             \
    if (!ok_) ++wr_check_failures;                                                \
    printf("%s %s\n", ok_ ? "ok  " : "FAIL", what);                               \
  } while (0)

#define CHECK_DONE()                                                              \
  do {                                                                            \
    printf("%d checks, %d failed\n", wr_check_count, wr_check_failures);          \
    return wr_check_failures ? 1 : 0;                                             \
  } while (0)
#endif
