/* test_mesh_check: the validity report counts what it names (boundary loops, components, duplicate faces
 * in any vertex order, unreferenced vertices, outward orientation), and each repair does only what its
 * option asks, logging it. */
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "test.h"

/* Two faces taken out far apart on a sphere: two loops of three edges; the sphere stays one component. */
static void holesAreCountedAsLoops(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  size_t last = m->nfaces - 1;
  memcpy(m->faces, m->faces + 3 * last, 3 * sizeof *m->faces); /* face 0 goes, the last takes its place */
  m->nfaces--;
  mesh_report_t one = report(m);
  CHECK(!one.closed && one.boundary_edges == 3 && one.boundary_loops == 1);
  size_t far = 0; /* the face whose centroid is farthest from vertex 0's side */
  double best = 1e300;
  for (size_t f = 0; f < m->nfaces; f++) {
    double z = 0;
    for (int k = 0; k < 3; k++) z += m->vertices[3 * (size_t)m->faces[3 * f + k] + 1];
    if (z < best) best = z, far = f;
  }
  memcpy(m->faces + 3 * far, m->faces + 3 * (m->nfaces - 1), 3 * sizeof *m->faces);
  m->nfaces--;
  mesh_report_t r = report(m);
  CHECK(r.boundary_edges == 6 && r.boundary_loops == 2);
  CHECK(r.components == 1 && r.oriented && !r.outward); /* outward needs a closed mesh */
  mesh_free(m);
}

/* Two boxes side by side in one mesh: two components, closed and outward. */
static void separatePartsAreComponents(void) {
  mesh_t *a = mesh_box(1, 1, 1);
  mesh_t *m = mesh_new(16, 24);
  memcpy(m->vertices, a->vertices, 24 * sizeof(double));
  for (int i = 0; i < 8; i++) {
    m->vertices[24 + 3 * i] = a->vertices[3 * i] + 5;
    m->vertices[24 + 3 * i + 1] = a->vertices[3 * i + 1];
    m->vertices[24 + 3 * i + 2] = a->vertices[3 * i + 2];
  }
  for (int i = 0; i < 36; i++) m->faces[i] = a->faces[i], m->faces[36 + i] = a->faces[i] + 8;
  mesh_report_t r = report(m);
  CHECK(r.components == 2 && r.closed && r.outward && r.duplicate_vertices == 0);
  CHECK(r.vertices == 16 && r.faces == 24);
  mesh_free(a);
  mesh_free(m);
}

/* A face is a duplicate of an earlier one with the same three vertices, rotated or reversed; a vertex in
 * no face is unreferenced. */
static void duplicateFacesAndUnreferencedVerticesAreCounted(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 9, 9, 9};
  const uint32_t f[] = {0, 1, 2, 1, 2, 0, 2, 1, 0, 0, 1, 3};
  mesh_t *m = mesh_from_arrays(v, 5, f, 4, NULL);
  mesh_report_t r = report(m);
  CHECK(r.duplicate_faces == 2);
  CHECK(r.unreferenced_vertices == 1);
  CHECK(r.degenerate_faces == 0);
  mesh_free(m);
}

/* With every option off, a repair changes nothing; each option alone does its own part. */
static void eachRepairDoesOnlyItsOwnPart(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 5, 5, 5, 1, 1e-9, 0};
  const uint32_t f[] = {0, 1, 2, 3, 2, 1, 1, 1, 2};
  char err[BL_ERRLEN];
  mesh_repair_options_t o;
  mesh_repair_log_t log;
  memset(&o, 0, sizeof o);
  mesh_t *m = mesh_from_arrays(v, 6, f, 3, NULL);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(m->nvertices == 6 && m->nfaces == 3 && memcmp(m->faces, f, sizeof f) == 0);
  CHECK(log.welded_vertices == 0 && log.removed_degenerate == 0 && log.removed_unreferenced == 0);
  o.remove_unreferenced = 1;
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(log.removed_unreferenced == 2 && m->nvertices == 4 && m->nfaces == 3);
  mesh_free(m);
  memset(&o, 0, sizeof o);
  o.remove_degenerate = 1;
  m = mesh_from_arrays(v, 6, f, 3, NULL);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(log.removed_degenerate == 1 && m->nfaces == 2 && m->nvertices == 6);
  mesh_free(m);
  /* a weld within a tolerance merges the vertex 1e-9 away, exact welding does not */
  mesh_repair_defaults(&o);
  m = mesh_from_arrays(v, 6, f, 3, NULL);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(log.welded_vertices == 1);
  mesh_free(m);
  o.weld_tolerance = 1e-6;
  m = mesh_from_arrays(v, 6, f, 3, NULL);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(log.welded_vertices == 2);
  mesh_free(m);
}

static void defaultsRepairEverythingExactly(void) {
  mesh_repair_options_t o;
  memset(&o, 0xff, sizeof o);
  mesh_repair_defaults(&o);
  CHECK(o.weld == 1 && o.weld_tolerance == 0 && o.remove_degenerate == 1 && o.remove_duplicate_faces == 1);
  CHECK(o.remove_unreferenced == 1 && o.orient == 1);
}

/* Two triangles of a square, as an STL gives them: 6 corners, none shared. */
static mesh_t *unwelded_square(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
  const uint32_t f[] = {0, 1, 2, 3, 4, 5};
  return mesh_from_arrays(v, 6, f, 2, NULL);
}

static void checkCountsOpenAndDuplicateVertices(void) {
  mesh_t *m = unwelded_square();
  mesh_report_t r = report(m);
  CHECK(!r.closed);
  CHECK(r.duplicate_vertices == 2);
  CHECK(r.components == 2);
  CHECK(r.boundary_loops == 2);
  mesh_free(m);
}

static void repairWeldsAndDropsDegenerateAndDuplicateFaces(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0, 9, 9, 9};
  const uint32_t f[] = {0, 1, 2, 3, 4, 5, 0, 2, 1, 1, 1, 2};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_from_arrays(v, 7, f, 4, err);
  mesh_repair_options_t o;
  mesh_repair_log_t log;
  mesh_repair_defaults(&o);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(log.welded_vertices == 2);
  CHECK(log.removed_degenerate == 1);
  CHECK(log.removed_duplicate_faces == 1); /* 0 2 1 is 0 1 2 reversed */
  CHECK(log.removed_unreferenced == 1);
  CHECK(m->nvertices == 4 && m->nfaces == 2);
  mesh_report_t r = report(m);
  CHECK(r.components == 1 && r.boundary_loops == 1 && r.oriented);
  mesh_free(m);
}

static void repairOrientsInsideOutAndMixedFaces(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  for (size_t f = 0; f < m->nfaces; f += 3) { /* flip a third of the faces */
    uint32_t t = m->faces[3 * f + 1];
    m->faces[3 * f + 1] = m->faces[3 * f + 2];
    m->faces[3 * f + 2] = t;
  }
  CHECK(!report(m).oriented);
  mesh_repair_options_t o;
  mesh_repair_log_t log;
  char err[BL_ERRLEN];
  mesh_repair_defaults(&o);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(log.flipped_faces == (m->nfaces + 2) / 3);
  CHECK(report(m).oriented);
  CHECK(mesh_volume(m) > 0);
  /* a fully inside-out sphere is turned outward */
  mesh_t *s = mesh_icosphere(1, 1);
  mesh_t *inv = mesh_copy(s);
  for (size_t f = 0; f < inv->nfaces; f++) {
    uint32_t t = inv->faces[3 * f + 1];
    inv->faces[3 * f + 1] = inv->faces[3 * f + 2];
    inv->faces[3 * f + 2] = t;
  }
  CHECK(mesh_volume(inv) < 0);
  CHECK(report(inv).oriented && !report(inv).outward);
  CHECK(mesh_repair(inv, &o, &log, err) == 0);
  CHECK(log.flipped_faces == inv->nfaces);
  CHECK_NEAR(mesh_volume(inv), mesh_volume(s), 1e-12);
  CHECK(report(inv).outward);
  mesh_free(s);
  mesh_free(inv);
  mesh_free(m);
}

static void checkFindsNonManifoldEdgesAndVertices(void) {
  /* three triangles on one edge (0,1): a fin */
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  const uint32_t f[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  mesh_t *m = mesh_from_arrays(v, 5, f, 3, NULL);
  mesh_report_t r = report(m);
  CHECK(r.nonmanifold_edges == 1);
  CHECK(!r.closed);
  mesh_free(m);
  /* two triangles touching at one vertex: a bow tie */
  const double w[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
  const uint32_t g[] = {0, 1, 2, 0, 3, 4};
  m = mesh_from_arrays(w, 5, g, 2, NULL);
  r = report(m);
  CHECK(r.nonmanifold_vertices == 1);
  CHECK(r.nonmanifold_edges == 0);
  CHECK(r.components == 1);
  mesh_free(m);
}

static void checkCountsNonFiniteAndDegenerate(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  m->vertices[4] = NAN;
  m->faces[0] = m->faces[1];
  mesh_report_t r = report(m);
  CHECK(r.nonfinite == 1);
  CHECK(r.degenerate_faces >= 1);
  mesh_free(m);
}

int main(void) {
  RUN(holesAreCountedAsLoops);
  RUN(separatePartsAreComponents);
  RUN(duplicateFacesAndUnreferencedVerticesAreCounted);
  RUN(eachRepairDoesOnlyItsOwnPart);
  RUN(defaultsRepairEverythingExactly);
  RUN(checkCountsOpenAndDuplicateVertices);
  RUN(repairWeldsAndDropsDegenerateAndDuplicateFaces);
  RUN(repairOrientsInsideOutAndMixedFaces);
  RUN(checkFindsNonManifoldEdgesAndVertices);
  RUN(checkCountsNonFiniteAndDegenerate);
  return TEST_SUMMARY();
}
