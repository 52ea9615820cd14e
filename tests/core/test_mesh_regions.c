/* test_mesh_regions: the faces of two hemispheres partition a sphere; their border; the submesh. */
#include <stdlib.h>

#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_regions.h"
#include "test.h"

static void two_hemispheres_partition_the_sphere(void) {
  mesh_t *m = mesh_icosphere(1, 3);
  int32_t *l = malloc(m->nvertices * sizeof *l);
  for (size_t v = 0; v < m->nvertices; v++) l[v] = m->vertices[3 * v + 2] > 0.01 ? 1 : 2;
  double a1 = mesh_regions_area(m, l, 1), a2 = mesh_regions_area(m, l, 2);
  CHECK_NEAR(a1 + a2, mesh_area(m), 1e-12);
  CHECK(fabs(a1 - a2) < 0.2 * a1 && mesh_regions_area(m, l, 3) == 0);
  char err[BL_ERRLEN];
  uint32_t *map = malloc(m->nvertices * sizeof *map);
  size_t n;
  mesh_t *s1 = mesh_regions_submesh(m, l, 1, map, &n, err), *s2 = mesh_regions_submesh(m, l, 2, NULL, NULL, err);
  CHECK(s1 && s2 && s1->nfaces + s2->nfaces == m->nfaces && n == s1->nvertices);
  CHECK_NEAR(mesh_area(s1), a1, 1e-12);
  for (size_t v = 0; v < n; v++)
    for (int k = 0; k < 3; k++) CHECK(s1->vertices[3 * v + k] == m->vertices[3 * (size_t)map[v] + k]);
  mesh_report_t r;
  mesh_check(s1, &r, err);
  CHECK(!r.closed && r.components == 1 && r.boundary_loops == 1);
  CHECK(mesh_regions_submesh(m, l, 5, NULL, NULL, err) == NULL);
  CHECK_CONTAINS(err, "region 5 has no faces");
  uint32_t *b = malloc(m->nvertices * sizeof *b);
  size_t nb = mesh_regions_border(m, l, 1, 2, b);
  CHECK(nb > 10);
  for (size_t i = 0; i < nb; i++) CHECK(l[b[i]] == 1 && m->vertices[3 * (size_t)b[i] + 2] < 0.3);
  CHECK(mesh_regions_border(m, l, 1, 3, b) == 0);
  free(l), free(map), free(b);
  mesh_free(s1), mesh_free(s2), mesh_free(m);
}

static void a_face_of_three_regions_goes_to_the_lowest(void) {
  double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  uint32_t f[3] = {0, 1, 2};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_from_arrays(v, 3, f, 1, err);
  int32_t l[3] = {5, 3, 4};
  CHECK(mesh_regions_face_label(m, l, 0) == 3);
  l[0] = 4;
  CHECK(mesh_regions_face_label(m, l, 0) == 4);
  mesh_free(m);
}

int main(void) {
  RUN(two_hemispheres_partition_the_sphere);
  RUN(a_face_of_three_regions_goes_to_the_lowest);
  return TEST_SUMMARY();
}
