/* smooth_noise: a smooth random scalar field on R^3, for shape variation that no parameter explains.
 *
 * A sum of `nmodes` random plane waves (random directions, frequencies and phases) drawn from rng.h, scaled
 * so that the field has mean 0 and standard deviation 1 over space. Frequencies lie in [fmin, fmax] cycles
 * per unit length, so the field is as smooth as fmax says and the same seed gives the same field on every
 * platform. */
#ifndef BONELAB_SMOOTH_NOISE_H
#define BONELAB_SMOOTH_NOISE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SMOOTH_NOISE_MAXMODES 64

typedef struct smooth_noise {
  int nmodes;
  double k[SMOOTH_NOISE_MAXMODES][3]; /* wave vectors, radians per unit length */
  double phase[SMOOTH_NOISE_MAXMODES];
  double amp; /* sqrt(2 / nmodes): unit variance */
} smooth_noise_t;

/* nmodes is clamped to [1, SMOOTH_NOISE_MAXMODES]. */
void smooth_noise_init(smooth_noise_t *n, uint64_t seed, int nmodes, double fmin, double fmax);
double smooth_noise_eval(const smooth_noise_t *n, const double p[3]);

#ifdef __cplusplus
}
#endif
#endif
