/* test_fit_primitive: the least-squares sphere and its residual. */
#include <math.h>
#include <stdlib.h>

#include "fit_primitive.h"
#include "mesh_primitives.h"
#include "rng.h"
#include "test.h"

static void fitSphereIsExactOnPointsOfASphere(void) {
  mesh_t *s = mesh_icosphere(23, 3);
  for (size_t i = 0; i < s->nvertices; i++) s->vertices[3 * i] += 100, s->vertices[3 * i + 2] -= 40;
  double c[3], r;
  char err[BL_ERRLEN];
  CHECK(fit_sphere(s->vertices, NULL, s->nvertices, c, &r, err) == 0);
  CHECK_NEAR(r, 23, 1e-9);
  CHECK_NEAR(c[0], 100, 1e-9);
  CHECK_NEAR(c[1], 0, 1e-9);
  CHECK_NEAR(c[2], -40, 1e-9);
  mesh_free(s);
}

/* A cap of a sphere (a femoral head's articular part) determines it as well as the whole. */
static void fitSphereIsExactOnACap(void) {
  mesh_t *s = mesh_icosphere(20, 4);
  double *P = malloc(3 * s->nvertices * sizeof *P);
  size_t n = 0;
  for (size_t i = 0; i < s->nvertices; i++)
    if (s->vertices[3 * i + 2] > 8) {
      for (int k = 0; k < 3; k++) P[3 * n + k] = s->vertices[3 * i + k] + (k == 1 ? 5 : 0);
      n++;
    }
  double c[3], r;
  char err[BL_ERRLEN];
  CHECK(fit_sphere(P, NULL, n, c, &r, err) == 0);
  CHECK_NEAR(r, 20, 1e-9);
  CHECK_NEAR(c[1], 5, 1e-9);
  CHECK_NEAR(c[2], 0, 1e-9);
  free(P);
  mesh_free(s);
}

/* With noise the geometric fit is unbiased: the radius within a few thousandths of the noise. */
static void fitSphereAveragesNoise(void) {
  mesh_t *s = mesh_icosphere(25, 4);
  rng_t g;
  rng_seed(&g, 3);
  for (size_t i = 0; i < s->nvertices; i++) {
    double f = 1 + 0.1 / 25 * rng_normal(&g);
    for (int k = 0; k < 3; k++) s->vertices[3 * i + k] *= f;
  }
  double c[3], r;
  char err[BL_ERRLEN];
  CHECK(fit_sphere(s->vertices, NULL, s->nvertices, c, &r, err) == 0);
  CHECK_NEAR(r, 25, 0.01);
  CHECK_NEAR(fit_sphere_rms(s->vertices, NULL, s->nvertices, c, r), 0.1, 0.01); /* the noise's sigma */
  mesh_free(s);
}

/* Points of zero weight do not count: an outlier so weighted leaves the fit exact. */
static void fitSphereIgnoresZeroWeights(void) {
  mesh_t *s = mesh_icosphere(10, 2);
  double *W = malloc(s->nvertices * sizeof *W);
  for (size_t i = 0; i < s->nvertices; i++) W[i] = 1 + (double)(i % 3);
  s->vertices[0] += 50;
  W[0] = 0;
  double c[3], r;
  char err[BL_ERRLEN];
  CHECK(fit_sphere(s->vertices, W, s->nvertices, c, &r, err) == 0);
  CHECK_NEAR(r, 10, 1e-9);
  free(W);
  mesh_free(s);
}

/* The residual: 0 on the sphere, the offset of points all off it by the same amount, weights respected. */
static void fitSphereRmsMeasuresTheDistanceToTheSphere(void) {
  mesh_t *s = mesh_icosphere(10, 2);
  double c[3] = {0, 0, 0};
  CHECK_NEAR(fit_sphere_rms(s->vertices, NULL, s->nvertices, c, 10), 0, 1e-12);
  CHECK_NEAR(fit_sphere_rms(s->vertices, NULL, s->nvertices, c, 9.5), 0.5, 1e-12);
  double *W = calloc(s->nvertices, sizeof *W);
  for (int k = 0; k < 3; k++) s->vertices[k] *= 2; /* vertex 0 at radius 20: 10 from the sphere */
  CHECK_NEAR(fit_sphere_rms(s->vertices, W, s->nvertices, c, 10), 0, 1e-12); /* no weight: 0 */
  W[0] = 1, W[1] = 3;
  CHECK_NEAR(fit_sphere_rms(s->vertices, W, s->nvertices, c, 10), sqrt(100.0 / 4), 1e-12);
  CHECK(fit_sphere_rms(s->vertices, NULL, s->nvertices, c, 10) > 0.1);
  free(W);
  mesh_free(s);
}

static void fitSphereRejectsTooFewOrFlatPoints(void) {
  double P[3 * 5] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 3, 0};
  double c[3], r;
  char err[BL_ERRLEN] = "";
  CHECK(fit_sphere(P, NULL, 3, c, &r, err) == -1);
  CHECK_CONTAINS(err, "cannot fit a sphere to 3 points (4 needed)");
  CHECK(fit_sphere(P, NULL, 5, c, &r, err) == -1);
  CHECK_CONTAINS(err, "the points lie on a plane or a line");
  double W[5] = {1, 1, 1, 0, 0};
  P[2] = 5; /* off the plane, but weighted out with another: three points count */
  CHECK(fit_sphere(P, W, 5, c, &r, err) == -1);
  CHECK_CONTAINS(err, "cannot fit a sphere to 3 points (4 needed)");
}

int main(void) {
  RUN(fitSphereIsExactOnPointsOfASphere);
  RUN(fitSphereIsExactOnACap);
  RUN(fitSphereAveragesNoise);
  RUN(fitSphereIgnoresZeroWeights);
  RUN(fitSphereRmsMeasuresTheDistanceToTheSphere);
  RUN(fitSphereRejectsTooFewOrFlatPoints);
  return TEST_SUMMARY();
}
