/* test_mesh_primitives: the solids' sizes and counts: a box centred with its edge lengths, an icosphere of
 * 10 * 4^level + 2 vertices all on its sphere, a cylinder whose volume is its polygon prism's; and the
 * arguments they refuse. */
#include <math.h>
#include <stdlib.h>

#include "fixtures.h"
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "test.h"

static void boxIsCentredWithItsEdgeLengths(void) {
  mesh_t *m = mesh_box(2, 4, 6);
  CHECK(m->nvertices == 8 && m->nfaces == 12);
  for (size_t i = 0; i < 8; i++) {
    CHECK(fabs(m->vertices[3 * i]) == 1);
    CHECK(fabs(m->vertices[3 * i + 1]) == 2);
    CHECK(fabs(m->vertices[3 * i + 2]) == 3);
  }
  CHECK_NEAR(mesh_volume(m), 48, 1e-12);
  mesh_free(m);
}

/* Every vertex on the sphere (to rounding), at every level; level 0 is the icosahedron, whose 30 edges
 * are all as long as each other. */
static void icosphereVerticesLieOnTheSphere(void) {
  for (int level = 0; level <= 4; level++) {
    mesh_t *m = mesh_icosphere(2.5, level);
    CHECK(m->nvertices == 10 * ((size_t)1 << (2 * level)) + 2);
    CHECK(m->nfaces == 20 * ((size_t)1 << (2 * level)));
    double worst = 0;
    for (size_t i = 0; i < m->nvertices; i++) {
      const double *p = m->vertices + 3 * i;
      worst = fmax(worst, fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 2.5));
    }
    CHECK(worst < 1e-14);
    if (level == 0) {
      double lo, mean, hi;
      mesh_edge_lengths(m, &lo, &mean, &hi);
      CHECK_NEAR(lo, hi, 1e-14);
      CHECK_NEAR(lo, 2.5 / sin(2 * M_PI / 5), 1e-14); /* the icosahedron's edge over its circumradius */
    }
    mesh_free(m);
  }
}

/* A cylinder of n segments is the prism of the regular n-gon: volume (n / 2) sin(2 pi / n) r^2 h, z from 0
 * to h, ring vertices at radius r. */
static void cylinderIsItsPolygonPrism(void) {
  mesh_t *m = mesh_cylinder(2, 5, 12);
  CHECK(m->nvertices == 2 * 12 + 2 && m->nfaces == 4 * 12);
  CHECK_NEAR(mesh_volume(m), 6 * sin(2 * M_PI / 12) * 4 * 5, 1e-12);
  double lo[3], hi[3];
  mesh_bbox(m, lo, hi);
  CHECK(lo[2] == 0 && hi[2] == 5);
  for (size_t i = 0; i < 24; i++) CHECK_NEAR(hypot(m->vertices[3 * i], m->vertices[3 * i + 1]), 2, 1e-15);
  mesh_free(m);
}

static void badArgumentsGiveNoMesh(void) {
  CHECK(mesh_cylinder(1, 1, 2) == NULL); /* fewer than 3 segments */
  CHECK(mesh_icosphere(1, -1) == NULL);
  CHECK(mesh_icosphere(1, 11) == NULL);
}

static void primitivesAreClosedOrientedManifolds(void) {
  mesh_t *ms[] = {mesh_box(1, 1, 1), mesh_icosphere(2, 3), mesh_cylinder(1, 3, 24)};
  for (int i = 0; i < 3; i++) {
    mesh_report_t r = report(ms[i]);
    CHECK(r.closed && r.oriented && r.outward);
    CHECK(r.components == 1 && r.boundary_loops == 0 && r.nonmanifold_edges == 0);
    CHECK(r.nonmanifold_vertices == 0 && r.degenerate_faces == 0 && r.duplicate_vertices == 0);
    CHECK(mesh_volume(ms[i]) > 0);
    /* Euler: V - E + F = 2 for a sphere; E = 3F/2 */
    CHECK(2 * ms[i]->nvertices + ms[i]->nfaces == 4 + 2 * ms[i]->nfaces);
    mesh_free(ms[i]);
  }
}

static void icosphereConvergesToTheSphere(void) {
  mesh_t *m = mesh_icosphere(10, 5);
  CHECK(m->nvertices == 10 * 1024 + 2);
  CHECK_NEAR(mesh_area(m), 4 * M_PI * 100, 4 * M_PI * 100 * 1e-3);
  CHECK_NEAR(mesh_volume(m), 4.0 / 3 * M_PI * 1000, 4.0 / 3 * M_PI * 1000 * 2e-3);
  double n[3 * 10242];
  mesh_vertex_normals(m, n);
  for (size_t i = 0; i < m->nvertices; i += 97) /* normals point outward, along the radius */
    CHECK_NEAR(n[3 * i] * m->vertices[3 * i] + n[3 * i + 1] * m->vertices[3 * i + 1] +
                   n[3 * i + 2] * m->vertices[3 * i + 2], 10, 1e-2);
  mesh_free(m);
}

int main(void) {
  RUN(boxIsCentredWithItsEdgeLengths);
  RUN(icosphereVerticesLieOnTheSphere);
  RUN(cylinderIsItsPolygonPrism);
  RUN(badArgumentsGiveNoMesh);
  RUN(primitivesAreClosedOrientedManifolds);
  RUN(icosphereConvergesToTheSphere);
  return TEST_SUMMARY();
}
