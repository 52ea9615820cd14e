/* test_mesh_subdivide: counts, the kept shape and orientation of midpoint subdivision. */
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_subdivide.h"
#include "test.h"

static void a_closed_mesh_stays_closed_outward_with_four_times_the_faces(void) {
  mesh_t *m = mesh_icosphere(3, 1);
  char err[BL_ERRLEN];
  mesh_t *s = mesh_subdivide(m, err);
  CHECK(s != NULL);
  CHECK(s->nfaces == 4 * m->nfaces);
  CHECK(s->nvertices == m->nvertices + 3 * m->nfaces / 2);
  mesh_report_t r;
  CHECK(mesh_check(s, &r, err) == 0);
  CHECK(r.closed && r.outward && r.components == 1 && r.degenerate_faces == 0);
  CHECK_NEAR(mesh_area(s), mesh_area(m), 1e-9);
  CHECK_NEAR(mesh_volume(s), mesh_volume(m), 1e-9);
  for (size_t i = 0; i < 3 * m->nvertices; i++) CHECK(s->vertices[i] == m->vertices[i]);
  mesh_free(s);
  mesh_free(m);
}

int main(void) {
  RUN(a_closed_mesh_stays_closed_outward_with_four_times_the_faces);
  return TEST_SUMMARY();
}
