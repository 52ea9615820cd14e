/* test_surface_sampling: points uniform over the area (on the surface, at their barycentric coordinates,
 * in ascending face order, each face's share its share of the area), reproducible from the seed; vertex
 * areas that share every face's area in thirds; the refusal of a mesh without area. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "surface_sampling.h"
#include "test.h"

/* 60000 points on a 1 by 2 by 3 box: each on a side, at its face's barycentric combination, the faces in
 * ascending order, and each triangle's share of the points its share of the area (1, 1.5 or 3 over 22). */
static void pointsAreUniformOverTheArea(void) {
  enum { N = 60000 };
  mesh_t *m = mesh_box(1, 2, 3);
  double *p = malloc(3 * N * sizeof *p), *bary = malloc(3 * N * sizeof *bary);
  uint32_t *faces = malloc(N * sizeof *faces);
  char err[BL_ERRLEN];
  CHECK(surface_sample(m, N, 17, p, faces, bary, err) == 0);
  double share[12] = {0}, worst = 0;
  int ascending = 1, on_side = 1, weights = 1;
  for (size_t i = 0; i < N; i++) {
    const double *x = p + 3 * i, *w = bary + 3 * i;
    const uint32_t *t = m->faces + 3 * (size_t)faces[i];
    if (i) ascending = ascending && faces[i] >= faces[i - 1];
    on_side = on_side && (fabs(fabs(x[0]) - 0.5) < 1e-12 || fabs(fabs(x[1]) - 1) < 1e-12 ||
                          fabs(fabs(x[2]) - 1.5) < 1e-12);
    weights = weights && w[0] >= 0 && w[1] >= 0 && w[2] >= 0 && fabs(w[0] + w[1] + w[2] - 1) < 1e-12;
    for (int k = 0; k < 3; k++) {
      double y = w[0] * m->vertices[3 * (size_t)t[0] + k] + w[1] * m->vertices[3 * (size_t)t[1] + k] +
                 w[2] * m->vertices[3 * (size_t)t[2] + k];
      worst = fmax(worst, fabs(y - x[k]));
    }
    share[faces[i]] += 1.0 / N;
  }
  CHECK(ascending && on_side && weights);
  CHECK(worst < 1e-12);
  double n[3];
  for (size_t f = 0; f < 12; f++) {
    double want = 0.5 * mesh_face_normal(m, f, n) / 22;
    CHECK_NEAR(share[f], want, 4 * sqrt(want * (1 - want) / N)); /* 4 standard deviations of a share */
  }
  free(p), free(bary), free(faces);
  mesh_free(m);
}

static void seedGivesThePoints(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  double a[300], b[300], c[300];
  char err[BL_ERRLEN];
  CHECK(surface_sample(m, 100, 5, a, NULL, NULL, err) == 0);
  CHECK(surface_sample(m, 100, 5, b, NULL, NULL, err) == 0);
  CHECK(surface_sample(m, 100, 6, c, NULL, NULL, err) == 0);
  CHECK(memcmp(a, b, sizeof a) == 0);
  CHECK(memcmp(a, c, sizeof a) != 0);
  mesh_free(m);
}

/* A third of each face's area to each of its corners: on a box every corner touches 4, 5 or 6 of the 12
 * triangles, and the areas sum to the mesh's. */
static void vertexAreasShareEachFaceInThirds(void) {
  mesh_t *m = mesh_box(1, 2, 3);
  double areas[8], want[8] = {0}, sum = 0, n[3];
  surface_vertex_areas(m, areas);
  for (size_t f = 0; f < m->nfaces; f++)
    for (int k = 0; k < 3; k++) want[m->faces[3 * f + k]] += 0.5 * mesh_face_normal(m, f, n) / 3;
  for (int i = 0; i < 8; i++) {
    CHECK_NEAR(areas[i], want[i], 1e-12);
    sum += areas[i];
  }
  CHECK_NEAR(sum, 22, 1e-12);
  CHECK_NEAR(sum, mesh_area(m), 1e-12);
  /* a vertex in no face has none */
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 4, 4, 4};
  const uint32_t f[] = {0, 1, 2};
  mesh_t *t = mesh_from_arrays(v, 4, f, 1, NULL);
  double ta[4];
  surface_vertex_areas(t, ta);
  CHECK_NEAR(ta[0], 1 / 6.0, 1e-15);
  CHECK(ta[3] == 0);
  mesh_free(t);
  mesh_free(m);
}

static void meshWithoutAreaIsRefused(void) {
  char err[BL_ERRLEN];
  double p[3];
  mesh_t *e = mesh_new(0, 0);
  CHECK(surface_sample(e, 1, 1, p, NULL, NULL, err) == -1);
  CHECK_CONTAINS(err, "cannot sample the surface: mesh has no area");
  const double v[] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  const uint32_t f[] = {0, 1, 2};
  mesh_t *line = mesh_from_arrays(v, 3, f, 1, NULL); /* collinear corners */
  CHECK(surface_sample(line, 1, 1, p, NULL, NULL, err) == -1);
  CHECK_CONTAINS(err, "mesh has no area");
  mesh_free(line);
  mesh_free(e);
}

int main(void) {
  RUN(pointsAreUniformOverTheArea);
  RUN(seedGivesThePoints);
  RUN(vertexAreasShareEachFaceInThirds);
  RUN(meshWithoutAreaIsRefused);
  return TEST_SUMMARY();
}
