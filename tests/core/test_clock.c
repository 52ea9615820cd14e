/* test_clock: the monotonic seconds that reports time their work with. */
#include <time.h>

#include "clock.h"
#include "test.h"

static void secondsNeverGoBack(void) {
  double prev = clock_seconds();
  int back = 0;
  for (int i = 0; i < 100000; i++) {
    double t = clock_seconds();
    back += t < prev;
    prev = t;
  }
  CHECK(back == 0);
}

static void differenceIsElapsedTime(void) {
  double t0 = clock_seconds();
  struct timespec d = {0, 20000000}; /* 20 ms */
  while (nanosleep(&d, &d) != 0) {}
  double dt = clock_seconds() - t0;
  CHECK(dt >= 0.02);
  CHECK(dt < 5); /* seconds, not milliseconds or nanoseconds */
}

int main(void) {
  RUN(secondsNeverGoBack);
  RUN(differenceIsElapsedTime);
  return TEST_SUMMARY();
}
