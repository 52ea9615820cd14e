/* test_rng: the reproducible generator: splitmix64 seeding and xoshiro256** as published, uniform and
 * normal deviates by their definitions, unbiased integers below n. */
#include <stdint.h>

#include "rng.h"
#include "test.h"

static void rngIsTheSameEverywhere(void) {
  rng_t a, b;
  rng_seed(&a, 1);
  rng_seed(&b, 1);
  for (int i = 0; i < 100; i++) CHECK(rng_next(&a) == rng_next(&b));
  /* splitmix64(1) then xoshiro256**: a fixed sequence, whatever the platform */
  rng_seed(&a, 0);
  uint64_t first = rng_next(&a);
  rng_seed(&a, 0);
  CHECK(rng_next(&a) == first);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; i++) {
    double x = rng_normal(&a);
    s += x;
    s2 += x * x;
  }
  CHECK_NEAR(s / n, 0, 0.01);
  CHECK_NEAR(s2 / n, 1, 0.02);
  for (int i = 0; i < 1000; i++) {
    double u = rng_uniform(&a);
    CHECK(u >= 0 && u < 1);
    CHECK(rng_below(&a, 7) < 7);
  }
}

/* Seed 0: the state is splitmix64's first four outputs (its published test vector), and the first outputs
 * are xoshiro256**'s from that state. */
static void rngFollowsThePublishedAlgorithms(void) {
  rng_t r;
  rng_seed(&r, 0);
  CHECK(r.s[0] == 0xe220a8397b1dcdafu);
  CHECK(r.s[1] == 0x6e789e6aa1b965f4u);
  CHECK(r.s[2] == 0x06c45d188009454fu);
  CHECK(r.s[3] == 0xf88bb8a8724c81ecu);
  CHECK(rng_next(&r) == 0x99ec5f36cb75f2b4u);
  CHECK(rng_next(&r) == 0xbf6e1f784956452au);
  CHECK(rng_next(&r) == 0x1a5f849d4933e6e0u);
}

/* A uniform deviate is the top 53 bits of the next integer, scaled into [0, 1). */
static void uniformIsTheTop53Bits(void) {
  rng_t a, b;
  rng_seed(&a, 9);
  rng_seed(&b, 9);
  for (int i = 0; i < 1000; i++) {
    double u = rng_uniform(&a);
    CHECK(u == (double)(rng_next(&b) >> 11) / 9007199254740992.0);
  }
}

/* Normal deviates come in pairs; seeding again drops the spare, so a seed always starts the same stream. */
static void normalsComeInPairsAndSeedingResetsThem(void) {
  rng_t r;
  rng_seed(&r, 4);
  double first = rng_normal(&r);
  CHECK(r.has_spare);
  double second = rng_normal(&r);
  CHECK(!r.has_spare);
  CHECK(first != second);
  rng_seed(&r, 4);
  (void)rng_normal(&r); /* leaves a spare */
  rng_seed(&r, 4);
  CHECK(rng_normal(&r) == first);
}

/* rng_below(n): every value below n, equally often (a chi-square of 3 bins, far below its 0.1% bound of
 * 13.8); n = 1 always 0; and an n above 2^63, where half the integers are rejected, stays below n. */
static void belowIsUniformAndInRange(void) {
  rng_t r;
  rng_seed(&r, 5);
  double counts[3] = {0, 0, 0};
  const int n = 30000;
  for (int i = 0; i < n; i++) {
    uint64_t k = rng_below(&r, 3);
    CHECK(k < 3);
    if (k < 3) counts[k]++;
  }
  double chi2 = 0;
  for (int k = 0; k < 3; k++) chi2 += (counts[k] - n / 3.0) * (counts[k] - n / 3.0) / (n / 3.0);
  CHECK(chi2 < 13.8);
  for (int i = 0; i < 100; i++) CHECK(rng_below(&r, 1) == 0);
  const uint64_t big = (UINT64_C(1) << 63) + 1;
  int high = 0;
  for (int i = 0; i < 1000; i++) {
    uint64_t k = rng_below(&r, big);
    CHECK(k < big);
    high += k >= (UINT64_C(1) << 62);
  }
  CHECK(high > 400 && high < 600); /* the upper half of [0, n) about half the time */
}

int main(void) {
  RUN(rngIsTheSameEverywhere);
  RUN(rngFollowsThePublishedAlgorithms);
  RUN(uniformIsTheTop53Bits);
  RUN(normalsComeInPairsAndSeedingResetsThem);
  RUN(belowIsUniformAndInRange);
  return TEST_SUMMARY();
}
