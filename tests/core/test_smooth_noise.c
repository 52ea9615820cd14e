/* test_smooth_noise: a field of plane waves: the same seed the same field, mean 0 and standard deviation 1
 * over space, frequencies within [fmin, fmax] (so it is as smooth as fmax says), modes clamped to their
 * range. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"
#include "smooth_noise.h"
#include "test.h"

static void seedGivesTheField(void) {
  smooth_noise_t a, b, c;
  smooth_noise_init(&a, 5, 32, 0.5, 2);
  smooth_noise_init(&b, 5, 32, 0.5, 2);
  smooth_noise_init(&c, 6, 32, 0.5, 2);
  const double p[3] = {0.3, -1.7, 2.2};
  CHECK(smooth_noise_eval(&a, p) == smooth_noise_eval(&b, p));
  CHECK(smooth_noise_eval(&a, p) != smooth_noise_eval(&c, p));
  CHECK(a.nmodes == 32 && memcmp(a.k, b.k, 32 * sizeof a.k[0]) == 0);
}

/* 40000 points spread over a cube 200 wavelengths wide: the field's mean and variance over space. */
static void fieldHasMeanZeroAndUnitVariance(void) {
  smooth_noise_t n;
  smooth_noise_init(&n, 11, SMOOTH_NOISE_MAXMODES, 0.8, 1.2);
  rng_t r;
  rng_seed(&r, 1);
  double s = 0, s2 = 0;
  const int N = 40000;
  for (int i = 0; i < N; i++) {
    double p[3] = {200 * rng_uniform(&r), 200 * rng_uniform(&r), 200 * rng_uniform(&r)};
    double v = smooth_noise_eval(&n, p);
    s += v, s2 += v * v;
  }
  CHECK_NEAR(s / N, 0, 0.03);
  CHECK_NEAR(s2 / N, 1, 0.05);
}

/* |k| is 2 pi f with f in [fmin, fmax]: the field changes by at most amp * sum |k| per unit length. */
static void frequenciesStayInTheirBand(void) {
  smooth_noise_t n;
  smooth_noise_init(&n, 2, 16, 0.25, 0.5);
  double slope = 0;
  for (int i = 0; i < n.nmodes; i++) {
    double k = sqrt(n.k[i][0] * n.k[i][0] + n.k[i][1] * n.k[i][1] + n.k[i][2] * n.k[i][2]);
    CHECK(k >= 2 * M_PI * 0.25 - 1e-12 && k <= 2 * M_PI * 0.5 + 1e-12);
    CHECK(n.phase[i] >= 0 && n.phase[i] < 2 * M_PI);
    slope += n.amp * k;
  }
  const double h = 1e-3;
  for (int i = 0; i < 100; i++) {
    double p[3] = {0.1 * i, 0.05 * i, -0.02 * i}, q[3] = {p[0] + h, p[1], p[2]};
    CHECK(fabs(smooth_noise_eval(&n, q) - smooth_noise_eval(&n, p)) <= slope * h);
  }
}

static void modesAreClampedAndScaled(void) {
  smooth_noise_t n;
  smooth_noise_init(&n, 1, 0, 1, 1);
  CHECK(n.nmodes == 1);
  CHECK_NEAR(n.amp, sqrt(2.0), 1e-15);
  smooth_noise_init(&n, 1, 1000, 1, 1);
  CHECK(n.nmodes == SMOOTH_NOISE_MAXMODES);
  CHECK_NEAR(n.amp, sqrt(2.0 / SMOOTH_NOISE_MAXMODES), 1e-15);
  /* one mode: a cosine of amplitude sqrt 2 */
  smooth_noise_init(&n, 9, 1, 1, 1);
  const double o[3] = {0, 0, 0};
  CHECK_NEAR(smooth_noise_eval(&n, o), sqrt(2.0) * cos(n.phase[0]), 1e-15);
}

int main(void) {
  RUN(seedGivesTheField);
  RUN(fieldHasMeanZeroAndUnitVariance);
  RUN(frequenciesStayInTheirBand);
  RUN(modesAreClampedAndScaled);
  return TEST_SUMMARY();
}
