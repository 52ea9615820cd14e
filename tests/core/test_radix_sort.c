/* test_radix_sort: 64-bit keys sorted ascending in place, the indices carried along (or none), across all
 * four 16-bit digits, with duplicates, extremes and the smallest inputs. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "radix_sort.h"
#include "rng.h"
#include "test.h"

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

/* Random keys, some sharing a value and some differing only in one digit: the same order as qsort's, and
 * idx[i] the original place of key[i]. */
static void randomKeysAreSortedWithTheirIndices(void) {
  enum { N = 20000 };
  uint64_t *key = malloc(N * sizeof *key), *orig = malloc(N * sizeof *orig), *want = malloc(N * sizeof *want);
  uint32_t *idx = malloc(N * sizeof *idx);
  rng_t r;
  rng_seed(&r, 3);
  for (size_t i = 0; i < N; i++) {
    uint64_t k = rng_next(&r);
    if (i % 5 == 1) k = orig[i - 1];                        /* a duplicate */
    if (i % 7 == 2) k = orig[i - 1] ^ (UINT64_C(1) << 60); /* only the top digit differs */
    if (i % 11 == 3) k = orig[i - 1] ^ 1;                  /* only the bottom digit differs */
    orig[i] = key[i] = k;
    idx[i] = (uint32_t)i;
  }
  key[10] = orig[10] = 0;
  key[11] = orig[11] = UINT64_MAX;
  memcpy(want, orig, N * sizeof *want);
  qsort(want, N, sizeof *want, cmp_u64);
  CHECK(radix_sort_u64(key, idx, N) == 0);
  CHECK(memcmp(key, want, N * sizeof *key) == 0);
  int carried = 1;
  for (size_t i = 0; i < N; i++) carried = carried && idx[i] < N && orig[idx[i]] == key[i];
  CHECK(carried);
  CHECK(key[0] == 0 && key[N - 1] == UINT64_MAX);
  free(key), free(orig), free(want), free(idx);
}

static void indicesMayBeLeftOut(void) {
  uint64_t key[5] = {UINT64_C(0xffff000000000000), 3, UINT64_C(0x0000ffff00000000), 3, 0};
  const uint64_t want[5] = {0, 3, 3, UINT64_C(0x0000ffff00000000), UINT64_C(0xffff000000000000)};
  CHECK(radix_sort_u64(key, NULL, 5) == 0);
  CHECK(memcmp(key, want, sizeof want) == 0);
}

static void emptyAndSingleInputsAreSorted(void) {
  uint64_t one = 42;
  uint32_t i = 7;
  CHECK(radix_sort_u64(NULL, NULL, 0) == 0);
  CHECK(radix_sort_u64(&one, &i, 1) == 0);
  CHECK(one == 42 && i == 7);
}

int main(void) {
  RUN(randomKeysAreSortedWithTheirIndices);
  RUN(indicesMayBeLeftOut);
  RUN(emptyAndSingleInputsAreSorted);
  return TEST_SUMMARY();
}
