/* smooth_noise: random plane waves; see smooth_noise.h. */
#include "smooth_noise.h"

#include <math.h>

#include "rng.h"
#include "vec3.h"

void smooth_noise_init(smooth_noise_t *n, uint64_t seed, int nmodes, double fmin, double fmax) {
  const double two_pi = 6.283185307179586;
  rng_t r;
  rng_seed(&r, seed ^ 0x6e6f697365u); /* "noise": a stream apart from other users of the same seed */
  if (nmodes < 1) nmodes = 1;
  if (nmodes > SMOOTH_NOISE_MAXMODES) nmodes = SMOOTH_NOISE_MAXMODES;
  n->nmodes = nmodes;
  for (int i = 0; i < nmodes; i++) {
    /* an isotropic direction: a normalised normal vector */
    double d[3], len;
    do {
      for (int c = 0; c < 3; c++) d[c] = rng_normal(&r);
      len = vec3_norm(d);
    } while (len < 1e-9);
    double f = fmin + (fmax - fmin) * rng_uniform(&r);
    for (int c = 0; c < 3; c++) n->k[i][c] = two_pi * f * d[c] / len;
    n->phase[i] = two_pi * rng_uniform(&r);
  }
  n->amp = sqrt(2.0 / nmodes);
}

double smooth_noise_eval(const smooth_noise_t *n, const double p[3]) {
  double s = 0;
  for (int i = 0; i < n->nmodes; i++)
    s += cos(vec3_dot(n->k[i], p) + n->phase[i]);
  return n->amp * s;
}
