/* fixtures.h: what several core tests start from: a synthetic long bone, a random rigid pose, the
 * determinant of a pose's rotation, and a mesh's validity report. static inline, so that a test using one
 * of them is not warned about the others. */
#ifndef BONELAB_TEST_FIXTURES_H
#define BONELAB_TEST_FIXTURES_H

#include <math.h>
#include <stdio.h>

#include "mesh_check.h"
#include "mesh_transform.h"
#include "rng.h"
#include "synth_long_bone.h"
#include "test.h"

/* The typical bone of a style scaled to `length` mm, with `n` vertices; NULL (with the reason on stderr)
 * when the generator fails. */
static inline mesh_t *synth_bone(synth_style_t style, double length, size_t n, double variation, uint64_t seed) {
  double P[LONG_BONE_NPARAMS];
  synth_options_t o;
  synth_options_defaults(&o);
  o.style = style;
  o.vertices = n;
  o.variation = variation;
  o.seed = seed;
  synth_long_bone_defaults(style, length, P);
  char err[BL_ERRLEN] = "";
  mesh_t *m = synth_long_bone(P, &o, err);
  if (!m) fprintf(stderr, "synth_long_bone: %s\n", err);
  return m;
}

/* A rotation about a random axis by a random angle, and a translation of about 100 mm. */
static inline void random_pose(rng_t *r, double M[16]) {
  double ax[3] = {rng_normal(r), rng_normal(r), rng_normal(r)};
  double n = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
  for (int k = 0; k < 3; k++) ax[k] /= n;
  mesh_rotation_matrix(ax, 360 * rng_uniform(r) - 180, NULL, M);
  for (int k = 0; k < 3; k++) M[4 * k + 3] = 100 * rng_normal(r);
}

/* The determinant of the upper-left 3 by 3 of a 4 by 4 row-major matrix: negative for a reflection. */
static inline double det3(const double M[16]) {
  return M[0] * (M[5] * M[10] - M[6] * M[9]) - M[1] * (M[4] * M[10] - M[6] * M[8]) +
         M[2] * (M[4] * M[9] - M[5] * M[8]);
}

/* The validity report of m (a failed check, only when out of memory, counts as a failed CHECK). */
static inline mesh_report_t report(const mesh_t *m) {
  mesh_report_t r;
  char err[BL_ERRLEN];
  CHECK(mesh_check(m, &r, err) == 0);
  return r;
}

#endif
