/* test_mesh_geometry: one definition of a face's area, shared by mesh_area and the surface sampling. */
#include <stdlib.h>

#include "mesh.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "surface_sampling.h"
#include "test.h"

static mesh_t *triangle(double x, double y) {
  const double v[9] = {0, 0, 0, x, 0, 0, 0, y, 0};
  const uint32_t f[3] = {0, 1, 2};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_from_arrays(v, 3, f, 1, err);
  CHECK(m != NULL);
  return m;
}

static void faceAreaIsHalfTheFaceNormalsLength(void) {
  mesh_t *m = triangle(4, 3);
  double n[3];
  CHECK(mesh_face_area(m, 0) == 6);
  CHECK(mesh_face_normal(m, 0, n) == 12);
  CHECK(n[0] == 0 && n[1] == 0 && n[2] == 1);
  mesh_free(m);
}

static void degenerateFaceHasNoArea(void) {
  mesh_t *m = triangle(4, 0);
  CHECK(mesh_face_area(m, 0) == 0);
  CHECK(mesh_area(m) == 0);
  mesh_free(m);
}

static void faceWhoseAreaOverflowsCountsForNothing(void) {
  /* finite corners, a cross product beyond the largest double: like mesh_face_normal, no area */
  mesh_t *m = triangle(1e200, 1e200);
  CHECK(mesh_face_area(m, 0) == 0);
  CHECK(mesh_area(m) == 0);
  mesh_free(m);
}

static void meshAreaIsTheSumOfTheFaceAreas(void) {
  mesh_t *m = mesh_icosphere(2, 2);
  double s = 0;
  for (size_t f = 0; f < m->nfaces; f++) s += mesh_face_area(m, f);
  CHECK(mesh_area(m) == s);
  mesh_free(m);
}

static void vertexAreasSumToTheMeshArea(void) {
  mesh_t *m = mesh_box(1, 2, 3);
  mesh_rotate(m, (const double[3]){1, 2, 3}, 30, NULL);
  double *a = malloc(m->nvertices * sizeof *a), s = 0;
  surface_vertex_areas(m, a);
  for (size_t i = 0; i < m->nvertices; i++) s += a[i];
  CHECK_NEAR(s, mesh_area(m), 1e-12);
  CHECK_NEAR(s, 22, 1e-12);
  free(a);
  mesh_free(m);
}

int main(void) {
  RUN(faceAreaIsHalfTheFaceNormalsLength);
  RUN(degenerateFaceHasNoArea);
  RUN(faceWhoseAreaOverflowsCountsForNothing);
  RUN(meshAreaIsTheSumOfTheFaceAreas);
  RUN(vertexAreasSumToTheMeshArea);
  return TEST_SUMMARY();
}
