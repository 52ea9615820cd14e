/* test_watershed: Voronoi cells without barriers, a boundary pulled onto a groove by its concavity, regions
 * made connected, and the errors. */
#include <stdlib.h>

#include "feature_points.h"
#include "mesh_primitives.h"
#include "test.h"
#include "test_grid.h"
#include "watershed.h"

/* a groove of depth 3 along y at x = *x0 */
static double groove(double x, double y, void *x0) {
  double d = x - *(double *)x0;
  return -3 * exp(-d * d / 9);
}

/* The mean x of the vertices of row y = 0 where the label changes from 1 to 2. */
static double border_x(const mesh_t *m, const int32_t *labels, int n) {
  size_t row = (size_t)(n / 2) * (n + 1);
  for (int i = 0; i < n; i++)
    if (labels[row + i] != labels[row + i + 1]) return m->vertices[3 * (row + i)] + 0.5;
  return NAN;
}

static void fronts_meet_halfway_without_barriers_and_at_a_groove_with_them(void) {
  int n = 60;
  double x0 = 8;
  mesh_t *m = test_grid(n, 1, 0, groove, &x0);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  feature_options_t fo;
  feature_options_defaults(&fo);
  fo.radius = 3;
  features_t f;
  CHECK(feature_points(g, &fo, &f, err) == 0);
  /* two lines of markers at x = -20 and x = +25 */
  size_t row = (size_t)(n / 2) * (n + 1);
  uint32_t mk[2 * 61];
  int32_t lab[2 * 61];
  for (int j = 0; j <= n; j++) {
    mk[2 * j] = (uint32_t)(j * (n + 1) + 10), lab[2 * j] = 1;
    mk[2 * j + 1] = (uint32_t)(j * (n + 1) + 55), lab[2 * j + 1] = 2;
  }
  int32_t *labels = malloc(m->nvertices * sizeof *labels);
  watershed_options_t o;
  watershed_options_defaults(&o);
  CHECK(watershed(g, mk, lab, 2 * 61, &o, 0, labels, NULL, err) == 0); /* no depth given: no barriers */
  double plain = border_x(m, labels, n);
  o.depth = f.depth;
  o.boundary_depth = f.boundary_depth;
  CHECK(watershed(g, mk, lab, 2 * 61, &o, 0, labels, NULL, err) == 0);
  double barred = border_x(m, labels, n);
  fprintf(stderr, "border at x = %.1f without barriers, %.1f with (groove at 8)\n", plain, barred);
  CHECK(fabs(plain - 2.5) < 3); /* half-way in surface distance, a little off for the groove's slopes */
  CHECK(fabs(barred - 8) <= 1.5);
  CHECK(labels[row + 10] == 1 && labels[row + 55] == 2);
  features_free(&f);
  free(labels);
  geodesic_free(g);
  mesh_free(m);
}

static void a_piece_without_its_marker_joins_its_neighbour(void) {
  mesh_t *m = mesh_icosphere(1, 3);
  char err[BL_ERRLEN];
  mesh_adjacency_t a;
  mesh_adjacency_build(m, &a, err);
  int32_t *labels = malloc(m->nvertices * sizeof *labels);
  for (size_t v = 0; v < m->nvertices; v++) labels[v] = m->vertices[3 * v + 2] > 0 ? 1 : 2;
  /* an island of label 1 in the lower half: a vertex and its ring */
  uint32_t island = 0;
  for (size_t v = 0; v < m->nvertices; v++)
    if (m->vertices[3 * v + 2] < m->vertices[3 * (size_t)island + 2]) island = (uint32_t)v;
  labels[island] = 1;
  for (uint32_t j = a.vv_start[island]; j < a.vv_start[island + 1]; j++) labels[a.vv[j]] = 1;
  uint32_t mk[2] = {0, island};
  for (size_t v = 0; v < m->nvertices; v++) {
    if (m->vertices[3 * v + 2] > 0.99) mk[0] = (uint32_t)v;
    if (m->vertices[3 * v + 2] < 0 && m->vertices[3 * v] < -0.9) mk[1] = (uint32_t)v; /* far from the island */
  }
  int32_t lab[2] = {1, 2};
  long moved = watershed_connect(&a, mk, lab, 2, labels);
  CHECK(moved == (long)(1 + a.vv_start[island + 1] - a.vv_start[island]));
  CHECK(labels[island] == 2);
  free(labels);
  mesh_adjacency_free(&a);
  mesh_free(m);
}

static void bad_watersheds_are_refused(void) {
  mesh_t *m = mesh_icosphere(1, 1);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  int32_t labels[42], lab = 1;
  uint32_t mk = 50;
  watershed_options_t o;
  watershed_options_defaults(&o);
  CHECK(watershed(g, &mk, &lab, 0, &o, 0, labels, NULL, err) == -1);
  CHECK_CONTAINS(err, "at least one marker");
  CHECK(watershed(g, &mk, &lab, 1, &o, 0, labels, NULL, err) == -1);
  CHECK_CONTAINS(err, "source vertex 51 out of range 1..42");
  o.barrier = -1;
  mk = 0;
  CHECK(watershed(g, &mk, &lab, 1, &o, 0, labels, NULL, err) == -1);
  CHECK_CONTAINS(err, "barrier must be finite and not negative");
  geodesic_free(g);
  mesh_free(m);
}

int main(void) {
  RUN(fronts_meet_halfway_without_barriers_and_at_a_groove_with_them);
  RUN(a_piece_without_its_marker_joins_its_neighbour);
  RUN(bad_watersheds_are_refused);
  return TEST_SUMMARY();
}
