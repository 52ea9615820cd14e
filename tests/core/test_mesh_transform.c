/* test_mesh_transform: affine changes in place: the matrix is row-major and applied as p' = M [p; 1],
 * rotations are right-handed about an axis through a centre, a reflection (by a matrix, a negative scale
 * or a mirror) reverses the faces so that normals stay outward, and every change bumps the version. */
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "test.h"

/* A third of a turn about (1, 1, 1) takes x to y, y to z and z to x. */
static void rotationIsRightHandedAboutItsAxis(void) {
  double M[16];
  mesh_rotation_matrix((const double[3]){2, 2, 2}, 120, NULL, M); /* the axis need not be unit */
  const double want[16] = {0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1};
  for (int k = 0; k < 16; k++) CHECK_NEAR(M[k], want[k], 1e-15);
  mesh_rotation_matrix((const double[3]){0, 0, 1}, 90, NULL, M); /* x to y: counter-clockwise from +z */
  CHECK_NEAR(M[4], 1, 1e-15);
  CHECK_NEAR(M[1], -1, 1e-15);
}

/* The centre is the one point a rotation keeps. */
static void rotationKeepsItsCentre(void) {
  const double centre[3] = {3, -2, 5};
  double M[16];
  mesh_rotation_matrix((const double[3]){0.3, -0.4, 0.866}, 73, centre, M);
  const double v[] = {3, -2, 5, 4, -2, 5};
  const uint32_t f[] = {0, 1, 0};
  mesh_t *m = mesh_from_arrays(v, 2, f, 1, NULL);
  mesh_transform(m, M);
  for (int k = 0; k < 3; k++) CHECK_NEAR(m->vertices[k], centre[k], 1e-14);
  double d = 0;
  for (int k = 0; k < 3; k++) d += (m->vertices[3 + k] - centre[k]) * (m->vertices[3 + k] - centre[k]);
  CHECK_NEAR(d, 1, 1e-14); /* distances from it are kept */
  mesh_free(m);
}

/* Translation and scale are what they say; the volume scales by the determinant. */
static void translateAndScaleMoveEveryVertex(void) {
  mesh_t *m = mesh_box(1, 2, 3);
  mesh_translate(m, 10, 20, 30);
  double lo[3], hi[3];
  mesh_bbox(m, lo, hi);
  CHECK_NEAR(lo[0], 9.5, 1e-15);
  CHECK_NEAR(hi[2], 31.5, 1e-15);
  mesh_scale(m, 2, 3, 0.5);
  mesh_bbox(m, lo, hi);
  CHECK_NEAR(lo[0], 19, 1e-14);
  CHECK_NEAR(hi[1], 63, 1e-14);
  CHECK_NEAR(mesh_volume(m), 6 * 3, 1e-12);
  mesh_free(m);
}

/* A reflection keeps the mesh outward: the volume stays positive, whichever way it is made. */
static void reflectionsKeepNormalsOutward(void) {
  mesh_t *m = mesh_icosphere(2, 2);
  double v0 = mesh_volume(m);
  uint32_t f0[3];
  memcpy(f0, m->faces, sizeof f0);
  mesh_scale(m, -1, 1, 1);
  CHECK_NEAR(mesh_volume(m), v0, 1e-12);
  CHECK(m->faces[0] == f0[0] && m->faces[1] == f0[2] && m->faces[2] == f0[1]); /* reversed */
  mesh_mirror(m, 2);
  CHECK_NEAR(mesh_volume(m), v0, 1e-12);
  const double M[16] = {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; /* x and y swapped */
  mesh_transform(m, M);
  CHECK_NEAR(mesh_volume(m), v0, 1e-12);
  mesh_rotate(m, (const double[3]){1, 0, 0}, 180, NULL); /* proper: faces unchanged */
  CHECK_NEAR(mesh_volume(m), v0, 1e-12);
  mesh_free(m);
}

/* Every change bumps the version (a closest-point index must see it); fields describe vertices, not
 * coordinates, and stay. */
static void changesBumpTheVersionAndKeepFields(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  double values[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  CHECK(mesh_set_field(m, "deviation", values, NULL) == 0);
  uint64_t v = m->version;
  mesh_translate(m, 1, 0, 0);
  CHECK(m->version > v);
  v = m->version;
  mesh_mirror(m, 1);
  CHECK(m->version > v);
  v = m->version;
  mesh_rotate(m, (const double[3]){0, 1, 0}, 10, NULL);
  CHECK(m->version > v);
  CHECK(mesh_get_field(m, "deviation") != NULL && mesh_get_field(m, "deviation")->values[7] == 8);
  mesh_free(m);
}

static void rotationKeepsShapeAndMovesPoints(void) {
  mesh_t *m = mesh_box(1, 2, 3);
  double axis[3] = {0, 0, 1}, centre[3] = {1, 0, 0};
  uint64_t v0 = m->version;
  mesh_rotate(m, axis, 90, centre);
  CHECK(m->version > v0);
  double lo[3], hi[3];
  mesh_bbox(m, lo, hi);
  CHECK_NEAR(hi[0] - lo[0], 2, 1e-12); /* x and y extents swapped */
  CHECK_NEAR((hi[0] + lo[0]) / 2, 1, 1e-12);
  CHECK_NEAR((hi[1] + lo[1]) / 2, -1, 1e-12); /* the centre (0,0) went to (1,-1) about (1,0) */
  CHECK_NEAR(mesh_volume(m), 6, 1e-12);
  mesh_free(m);
}

static void mirrorKeepsNormalsOutward(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  mesh_translate(m, 5, 0, 0);
  mesh_mirror(m, 0);
  CHECK(mesh_volume(m) > 0);
  mesh_report_t r = report(m);
  CHECK(r.oriented);
  double c[3];
  mesh_centroid(m, c);
  CHECK_NEAR(c[0], -5, 1e-9);
  mesh_free(m);
}

static void transformAppliesRowMajorMatrix(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  const double M[16] = {2, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  mesh_transform(m, M);
  CHECK_NEAR(mesh_volume(m), 2, 1e-12);
  double c[3];
  mesh_centroid(m, c);
  CHECK_NEAR(c[0], 1, 1e-12);
  mesh_free(m);
}

int main(void) {
  RUN(rotationIsRightHandedAboutItsAxis);
  RUN(rotationKeepsItsCentre);
  RUN(translateAndScaleMoveEveryVertex);
  RUN(reflectionsKeepNormalsOutward);
  RUN(changesBumpTheVersionAndKeepFields);
  RUN(rotationKeepsShapeAndMovesPoints);
  RUN(mirrorKeepsNormalsOutward);
  RUN(transformAppliesRowMajorMatrix);
  return TEST_SUMMARY();
}
