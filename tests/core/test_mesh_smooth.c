/* test_mesh_smooth: Taubin's lambda|mu smoothing: each step moves a vertex by its weight towards the mean
 * of its neighbours (exact on an octahedron), noise goes while the size stays, isolated vertices and zero
 * passes change nothing. */
#include <stdlib.h>
#include <string.h>

#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_smooth.h"
#include "synth_scan.h"
#include "test.h"

/* Every vertex of an octahedron has the centre as the mean of its 4 neighbours: a lambda step scales it
 * by 1 - lambda, the mu step by 1 - mu, so one pass of (0.5, -0.53) leaves a radius of 0.5 * 1.53. */
static void passScalesAnOctahedronByOneMinusEachWeight(void) {
  const double v[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  const uint32_t f[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  mesh_t *m = mesh_from_arrays(v, 6, f, 8, NULL);
  char err[BL_ERRLEN];
  uint64_t version = m->version;
  CHECK(mesh_smooth_taubin(m, 1, 0.5, -0.53, err) == 0);
  CHECK(m->version > version);
  for (size_t i = 0; i < 18; i++) CHECK_NEAR(m->vertices[i], v[i] * 0.5 * 1.53, 1e-15);
  CHECK(mesh_smooth_taubin(m, 2, 0.5, -0.53, err) == 0);
  CHECK_NEAR(m->vertices[0], pow(0.5 * 1.53, 3), 1e-15);
  mesh_free(m);
}

/* Noise on a sphere of radius 10: the radial scatter more than halves in 10 passes, the mean radius stays
 * within 0.5%. */
static void noiseGoesAndSizeStays(void) {
  mesh_t *m = mesh_icosphere(10, 4);
  char err[BL_ERRLEN];
  CHECK(synth_add_noise(m, 0.2, 3, err) == 0);
  double before[2] = {0, 0}, after[2] = {0, 0};
  for (int pass = 0; pass < 2; pass++) {
    if (pass) CHECK(mesh_smooth_taubin(m, 10, 0.5, -0.53, err) == 0);
    double *s = pass ? after : before, sum = 0, sum2 = 0;
    for (size_t i = 0; i < m->nvertices; i++) {
      const double *p = m->vertices + 3 * i;
      double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      sum += r, sum2 += r * r;
    }
    double n = (double)m->nvertices;
    s[0] = sum / n;
    s[1] = sqrt(fmax(0, sum2 / n - s[0] * s[0]));
  }
  CHECK(before[1] > 0.15);
  CHECK(after[1] < before[1] / 2); /* measured: 0.195 to 0.074 mm */
  CHECK_NEAR(after[0], 10, 0.05);
  mesh_free(m);
}

/* A vertex in no face has no neighbours and stays; no pass changes nothing, not even the version. */
static void isolatedVerticesAndZeroPassesStay(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 7, 7, 7};
  const uint32_t f[] = {0, 1, 2};
  mesh_t *m = mesh_from_arrays(v, 4, f, 1, NULL);
  char err[BL_ERRLEN];
  uint64_t version = m->version;
  CHECK(mesh_smooth_taubin(m, 0, 0.5, -0.53, err) == 0);
  CHECK(memcmp(m->vertices, v, sizeof v) == 0 && m->version == version);
  CHECK(mesh_smooth_taubin(m, 3, 0.5, -0.53, err) == 0);
  CHECK(m->vertices[9] == 7 && m->vertices[10] == 7 && m->vertices[11] == 7);
  CHECK(m->vertices[0] != 0); /* the triangle's corners moved */
  mesh_t *e = mesh_new(0, 0);
  CHECK(mesh_smooth_taubin(e, 3, 0.5, -0.53, err) == 0);
  mesh_free(e);
  mesh_free(m);
}

int main(void) {
  RUN(passScalesAnOctahedronByOneMinusEachWeight);
  RUN(noiseGoesAndSizeStays);
  RUN(isolatedVerticesAndZeroPassesStay);
  return TEST_SUMMARY();
}
