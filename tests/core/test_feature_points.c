/* test_feature_points: local depth on spheres (known: -radius^2 / (2 R)), on a dented plane and on an
 * inward-oriented sphere; salient points at the tips of an ellipsoid; boundary points in a groove. */
#include <stdlib.h>

#include "feature_points.h"
#include "mesh_primitives.h"
#include "test.h"
#include "test_grid.h"

static void a_sphere_has_the_depth_of_its_curvature(void) {
  mesh_t *m = mesh_icosphere(20, 5);
  char err[BL_ERRLEN];
  mesh_adjacency_t a;
  mesh_adjacency_build(m, &a, err);
  double *d = malloc(m->nvertices * sizeof *d), lo = INFINITY, hi = -INFINITY;
  CHECK(feature_local_depth(m, &a, 4, 0, d, err) == 0);
  for (size_t v = 0; v < m->nvertices; v++) lo = fmin(lo, d[v]), hi = fmax(hi, d[v]);
  /* the farthest neighbour within 4 lies at most 4 away: depth -16 / 40 = -0.4, a little less at the edge */
  CHECK(hi < -0.3 && lo > -0.45);
  /* the same sphere turned inside out has the same depth: the normals are reversed with the orientation */
  for (size_t f = 0; f < m->nfaces; f++) {
    uint32_t t = m->faces[3 * f + 1];
    m->faces[3 * f + 1] = m->faces[3 * f + 2], m->faces[3 * f + 2] = t;
  }
  double *e = malloc(m->nvertices * sizeof *e), worst = 0;
  CHECK(feature_local_depth(m, &a, 4, 0, e, err) == 0);
  for (size_t v = 0; v < m->nvertices; v++) worst = fmax(worst, fabs(e[v] - d[v]));
  CHECK(worst < 1e-12);
  CHECK(feature_local_depth(m, &a, 0, 0, e, err) == -1);
  CHECK_CONTAINS(err, "local depth radius must be finite and positive (got 0)");
  free(d), free(e);
  mesh_adjacency_free(&a);
  mesh_free(m);
}

/* z = amp exp(-x^2 / 16): a ridge along y for amp > 0, a groove for amp < 0 */
static double ridge(double x, double y, void *amp) { return *(double *)amp * exp(-x * x / 16); }

static void a_groove_is_concave_and_a_ridge_convex(void) {
  char err[BL_ERRLEN];
  for (int sign = -1; sign <= 1; sign += 2) {
    double amp = sign * 3.0;
    mesh_t *m = test_grid(40, 1, 0, ridge, &amp);
    mesh_adjacency_t a;
    mesh_adjacency_build(m, &a, err);
    double *d = malloc(m->nvertices * sizeof *d);
    CHECK(feature_local_depth(m, &a, 3, 1, d, err) == 0);
    size_t middle = 20 * 41 + 20, flat = 20 * 41 + 2;
    CHECK(sign < 0 ? d[middle] > 0.5 : d[middle] < -0.5);
    CHECK(fabs(d[flat]) < 0.1);
    free(d);
    mesh_adjacency_free(&a);
    mesh_free(m);
  }
}

static void an_ellipsoid_has_two_salient_tips_and_a_groove_boundary_points(void) {
  mesh_t *m = mesh_icosphere(10, 4);
  for (size_t v = 0; v < m->nvertices; v++) m->vertices[3 * v + 2] *= 4;
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  feature_options_t o;
  feature_options_defaults(&o);
  features_t f;
  CHECK(feature_points(g, &o, &f, err) == 0);
  CHECK(fabs(m->vertices[3 * (size_t)f.centre + 2]) < 2);
  /* the two tips first (farthest); the antipode of the centre on the middle ring may follow (a flat maximum:
   * the rings beside it are shorter) */
  CHECK(f.nsalient >= 2 && f.nsalient <= 3);
  for (size_t i = 0; i < 2; i++) CHECK(fabs(m->vertices[3 * (size_t)f.salient[i] + 2]) > 35);
  CHECK(m->vertices[3 * (size_t)f.salient[0] + 2] * m->vertices[3 * (size_t)f.salient[1] + 2] < 0);
  CHECK(f.nboundary == 0);
  CHECK(f.distance[f.centre] == 0);
  features_free(&f);
  geodesic_free(g);
  mesh_free(m);
  double amp = -3;
  m = test_grid(40, 1, 0, ridge, &amp);
  g = geodesic_new(m, err);
  o.radius = 3;
  CHECK(feature_points(g, &o, &f, err) == 0);
  CHECK(f.nboundary > 40);
  for (size_t i = 0; i < f.nboundary; i++) CHECK(fabs(m->vertices[3 * (size_t)f.boundary[i]]) < 4);
  features_free(&f);
  o.smooth = -1;
  CHECK(feature_points(g, &o, &f, err) == -1);
  CHECK_CONTAINS(err, "must be finite, not negative");
  geodesic_free(g);
  mesh_free(m);
}

int main(void) {
  RUN(a_sphere_has_the_depth_of_its_curvature);
  RUN(a_groove_is_concave_and_a_ridge_convex);
  RUN(an_ellipsoid_has_two_salient_tips_and_a_groove_boundary_points);
  return TEST_SUMMARY();
}
