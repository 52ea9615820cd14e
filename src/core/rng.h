/* rng: a reproducible, platform-independent random generator for synthetic data.
 *
 * xoshiro256** (Blackman and Vigna), seeded through splitmix64, so that a seed gives the same integer
 * sequence on every platform and compiler. Uniform deviates take the top 53 bits; normal deviates use the
 * polar (Marsaglia) method on those uniforms, so they too depend only on the integer sequence and on
 * IEEE-754 log and sqrt. */
#ifndef BONELAB_RNG_H
#define BONELAB_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rng {
  uint64_t s[4];
  int has_spare;  /* the polar method makes normal deviates in pairs */
  double spare;
} rng_t;

void rng_seed(rng_t *r, uint64_t seed);
uint64_t rng_next(rng_t *r);
double rng_uniform(rng_t *r);              /* in [0, 1) */
double rng_normal(rng_t *r);               /* mean 0, standard deviation 1 */
uint64_t rng_below(rng_t *r, uint64_t n);  /* uniform in [0, n), unbiased; n > 0 */

#ifdef __cplusplus
}
#endif
#endif
