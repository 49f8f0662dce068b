/* Binary searches over sorted sample times (private to the library and the
 * CLI). */
#ifndef WR_SEARCH_H
#define WR_SEARCH_H
#include <stddef.h>

/* index of the first sample with t[i] >= x (n if none) */
static inline size_t wr_first_at_or_after(const double *t, size_t n, double x) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (t[mid] < x) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/* index of the first sample with t[i] > x (n if none) */
static inline size_t wr_first_after(const double *t, size_t n, double x) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (t[mid] <= x) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}
#endif
