/* test_arena: pieces aligned like malloc's, one failure flag for many allocations, everything freed at once
 * (LeakSanitizer, in the sanitizer build, sees any piece left behind). */
#include <stdint.h>
#include <stdlib.h>

#include "arena.h"
#include "test.h"

static void piecesAreAlignedAndUsable(void) {
  arena_t a = ARENA_INIT;
  for (size_t n = 1; n < 200; n += 7) {
    double *x = arena_alloc(&a, n, sizeof *x);
    CHECK(x != NULL);
    if (!x) break;
    CHECK((uintptr_t)x % _Alignof(max_align_t) == 0);
    for (size_t i = 0; i < n; i++) x[i] = (double)i;
    CHECK(x[n - 1] == (double)(n - 1));
  }
  char *c = arena_alloc(&a, 3, 1);
  long double *l = arena_alloc(&a, 2, sizeof *l);
  CHECK(c && l && (uintptr_t)l % _Alignof(long double) == 0);
  CHECK(!a.failed);
  arena_free(&a);
  CHECK(a.last == NULL && !a.failed);
}

static void zeroBytesGiveAPointer(void) {
  arena_t a = ARENA_INIT;
  CHECK(arena_alloc(&a, 0, sizeof(double)) != NULL);
  CHECK(arena_alloc(&a, 5, 0) != NULL);
  CHECK(!a.failed);
  arena_free(&a);
}

static void callocZeroes(void) {
  arena_t a = ARENA_INIT;
  int *p = arena_calloc(&a, 1000, sizeof *p), sum = 0;
  CHECK(p != NULL);
  for (int i = 0; p && i < 1000; i++) sum |= p[i];
  CHECK(sum == 0);
  arena_free(&a);
}

static void overflowFailsAndTheFlagStays(void) {
  arena_t a = ARENA_INIT;
  double *x = arena_alloc(&a, 10, sizeof *x);
  CHECK(x != NULL && !a.failed);
  CHECK(arena_alloc(&a, SIZE_MAX / 4, 8) == NULL);
  CHECK(arena_calloc(&a, SIZE_MAX, SIZE_MAX) == NULL);
  CHECK(a.failed);
  CHECK(arena_alloc(&a, 10, sizeof *x) != NULL); /* a later success does not clear it */
  CHECK(a.failed);
  arena_free(&a);
  CHECK(!a.failed);
}

#ifndef __SANITIZE_ADDRESS__ /* AddressSanitizer aborts on a request beyond its limit instead of failing it */
static void requestBeyondMemoryFails(void) {
  arena_t a = ARENA_INIT;
  CHECK(arena_alloc(&a, SIZE_MAX / 2, 1) == NULL);
  CHECK(a.failed);
  arena_free(&a);
}
#endif

static void arenaIsReusableAfterFree(void) {
  arena_t a = ARENA_INIT;
  for (int round = 0; round < 3; round++) {
    for (int i = 0; i < 100; i++) CHECK(arena_alloc(&a, (size_t)i, 16) != NULL);
    CHECK(a.last != NULL);
    arena_free(&a);
    CHECK(a.last == NULL);
  }
}

int main(void) {
  RUN(piecesAreAlignedAndUsable);
  RUN(zeroBytesGiveAPointer);
  RUN(callocZeroes);
  RUN(overflowFailsAndTheFlagStays);
#ifndef __SANITIZE_ADDRESS__
  RUN(requestBeyondMemoryFails);
#endif
  RUN(arenaIsReusableAfterFree);
  return TEST_SUMMARY();
}
