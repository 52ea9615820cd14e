/* clock: seconds on the monotonic clock, for the timings that reports give (never for a result). Header
 * only: one static inline function. */
#ifndef BONELAB_CLOCK_H
#define BONELAB_CLOCK_H

#include <time.h>

/* Seconds since an unspecified start; differences of two calls are elapsed wall time, unaffected by changes
 * of the system's date. */
static inline double clock_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
