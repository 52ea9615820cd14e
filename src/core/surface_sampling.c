/* surface_sampling: sample points of a mesh's surface. See surface_sampling.h. */
#include "surface_sampling.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "mesh_geometry.h"

static uint64_t splitmix64(uint64_t *state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

static double uniform01(uint64_t *state) { /* in [0, 1) with 53 random bits */
  return (double)(splitmix64(state) >> 11) * 0x1.0p-53;
}

void surface_vertex_areas(const mesh_t *m, double *areas) {
  for (size_t i = 0; i < m->nvertices; i++) areas[i] = 0;
  for (size_t f = 0; f < m->nfaces; f++) {
    double a3 = mesh_face_area(m, f) / 3;
    for (int k = 0; k < 3; k++) areas[m->faces[3 * f + k]] += a3;
  }
}

int surface_sample(const mesh_t *m, size_t n, uint64_t seed, double *points, uint32_t *faces,
                   double *bary, char err[BL_ERRLEN]) {
  double *cum = malloc((m->nfaces ? m->nfaces : 1) * sizeof(double));
  if (!cum) {
    snprintf(err, BL_ERRLEN, "cannot sample the surface: out of memory");
    return -1;
  }
  double total = 0;
  for (size_t f = 0; f < m->nfaces; f++) cum[f] = (total += mesh_face_area(m, f));
  if (!(total > 0) || !isfinite(total)) {
    free(cum);
    snprintf(err, BL_ERRLEN, "cannot sample the surface: mesh has no area");
    return -1;
  }
  /* Sorted uniform draws, as normalised partial sums of n + 1 exponential variates (the spacings of
   * uniform order statistics): the faces come out in ascending order, so consecutive samples are near
   * each other and the closest-point queries of their batch start warm. */
  uint64_t state = seed;
  double s = 0;
  for (size_t i = 0; i < n; i++) points[3 * i] = (s += -log1p(-uniform01(&state)));
  s += -log1p(-uniform01(&state));
  size_t f = 0;
  for (size_t i = 0; i < n; i++) {
    double u = points[3 * i] / s * total;
    while (f + 1 < m->nfaces && cum[f] <= u) f++;
    /* Uniform in the triangle: the square root folds the unit square onto it (Turk 1990). */
    double sq = sqrt(uniform01(&state)), r = uniform01(&state);
    double w[3] = {1 - sq, sq * (1 - r), sq * r};
    const uint32_t *t = m->faces + 3 * f;
    for (int k = 0; k < 3; k++)
      points[3 * i + k] = w[0] * m->vertices[3 * (size_t)t[0] + k] + w[1] * m->vertices[3 * (size_t)t[1] + k] +
                          w[2] * m->vertices[3 * (size_t)t[2] + k];
    if (faces) faces[i] = (uint32_t)f;
    if (bary)
      for (int k = 0; k < 3; k++) bary[3 * i + k] = w[k];
  }
  free(cum);
  return 0;
}
