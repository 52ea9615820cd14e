/* test_geodesic: Dijkstra, fast marching and the heat method against known distances: great circles on a sphere (at three
 * resolutions, printing both methods' errors), straight lines on a plane of obtuse triangles, and the
 * labels, limits, slowness and errors of a march. */
#include <stdlib.h>

#include "geodesic.h"
#include "mesh_primitives.h"
#include "test.h"
#include "test_grid.h"

#define PI 3.14159265358979323846

/* The largest error of dist against the great-circle distance from vertex s on a sphere of radius r about
 * the origin, as a fraction of the half circumference. */
static double sphere_error(const mesh_t *m, uint32_t s, const double *dist, double r, double *mean) {
  const double *p = m->vertices + 3 * (size_t)s;
  double worst = 0, sum = 0;
  for (size_t v = 0; v < m->nvertices; v++) {
    const double *q = m->vertices + 3 * v;
    double c = (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) / (r * r);
    double truth = r * acos(c > 1 ? 1 : c < -1 ? -1 : c);
    double e = fabs(dist[v] - truth) / (PI * r);
    sum += e;
    if (e > worst) worst = e;
  }
  *mean = sum / (double)m->nvertices;
  return worst;
}

static double sphere_run(int level, geodesic_method_t method, double *mean) {
  mesh_t *m = mesh_icosphere(50, level);
  double *d = malloc(m->nvertices * sizeof *d);
  char err[BL_ERRLEN];
  uint32_t s = 7;
  CHECK(geodesic_distance(m, method, &s, 1, d, err) == 0);
  double e = sphere_error(m, s, d, 50, mean);
  free(d);
  mesh_free(m);
  return e;
}

static void fmm_errs_under_one_percent_on_a_10k_sphere_and_less_when_refined(void) {
  double prev = 1, mean;
  for (int level = 5; level <= 7; level++) {
    double fmm = sphere_run(level, GEODESIC_FMM, &mean);
    double fmean = mean;
    double dij = sphere_run(level, GEODESIC_DIJKSTRA, &mean);
    fprintf(stderr, "sphere %7zu vertices: fmm max %.3f%% mean %.3f%%, dijkstra max %.3f%% mean %.3f%% "
            "(of the half circumference)\n", (size_t)(10 * (1 << (2 * level)) + 2), 100 * fmm, 100 * fmean,
            100 * dij, 100 * mean);
    CHECK(fmm < 0.01);
    CHECK(fmm < prev);
    CHECK(dij > 2 * fmm); /* the zig-zag of edge paths */
    prev = fmm;
  }
}

static void the_heat_method_errs_under_one_percent_and_reuses_its_factors(void) {
  double prev = 1, mean;
  for (int level = 4; level <= 5; level++) {
    double heat = sphere_run(level, GEODESIC_HEAT, &mean);
    fprintf(stderr, "sphere %7zu vertices: heat max %.3f%% mean %.3f%%\n", (size_t)(10 * (1 << (2 * level)) + 2),
            100 * heat, 100 * mean);
    CHECK(heat < 0.01 && heat < prev);
    prev = heat;
  }
  mesh_t *m = mesh_icosphere(10, 3);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  double *a = malloc(m->nvertices * sizeof *a), *b = malloc(m->nvertices * sizeof *b), s = 1;
  uint32_t src[2] = {0, 5};
  geodesic_query_t q = {GEODESIC_HEAT, src, 1, NULL, NULL, 0}, q2 = {GEODESIC_HEAT, src + 1, 1, NULL, NULL, 0};
  CHECK(geodesic_march(g, &q, a, NULL, err) == 0 && a[0] == 0);
  CHECK(geodesic_march(g, &q2, b, NULL, err) == 0 && b[5] == 0);
  CHECK(fabs(a[5] - b[0]) < 0.05 * a[5]); /* symmetric, to the method's accuracy */
  double *slow = malloc(m->nvertices * sizeof *slow);
  for (size_t v = 0; v < m->nvertices; v++) slow[v] = s;
  q.slowness = slow;
  CHECK(geodesic_march(g, &q, a, NULL, err) == -1);
  CHECK_CONTAINS(err, "the heat method takes no slowness nor labels");
  free(a), free(b), free(slow);
  geodesic_free(g);
  mesh_free(m);
}

static void dijkstra_error_does_not_vanish_under_refinement(void) {
  double mean, coarse = sphere_run(4, GEODESIC_DIJKSTRA, &mean), fine = sphere_run(7, GEODESIC_DIJKSTRA, &mean);
  CHECK(fine > 0.5 * coarse);
  CHECK(fine > 0.01);
}

static void fmm_splits_obtuse_corners_and_stays_accurate_on_a_plane(void) {
  mesh_t *m = test_grid(60, 1, 1.5, NULL, NULL);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  CHECK(g != NULL);
  size_t split, unsplit;
  geodesic_splits(g, &split, &unsplit);
  CHECK(split > 3000);          /* one obtuse corner in each triangle */
  CHECK(unsplit < split / 10);  /* those at the border of the grid */
  uint32_t s = 30 * 61 + 30;
  double *d = malloc(m->nvertices * sizeof *d);
  geodesic_query_t q = {GEODESIC_FMM, &s, 1, NULL, NULL, 0};
  CHECK(geodesic_march(g, &q, d, NULL, err) == 0);
  double worst = 0;
  const double *p = m->vertices + 3 * (size_t)s;
  for (size_t v = 0; v < m->nvertices; v++) {
    const double *x = m->vertices + 3 * v;
    double truth = hypot(x[0] - p[0], x[1] - p[1]);
    if (truth < 20) worst = fmax(worst, fabs(d[v] - truth) / truth * (truth > 0));
  }
  fprintf(stderr, "sheared grid: %zu splits, %zu unsplit, fmm worst relative error within 20 cells %.4f\n",
          split, unsplit, worst);
  CHECK(worst < 0.02);
  free(d);
  geodesic_free(g);
  mesh_free(m);
}

static void several_sources_give_the_nearest_and_its_label(void) {
  mesh_t *m = mesh_icosphere(10, 4);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  /* vertices 0 and 5 of the icosahedron are not antipodal; find the antipode of 0 */
  uint32_t src[2] = {0, 0};
  for (size_t v = 0; v < m->nvertices; v++)
    if (m->vertices[3 * v] * m->vertices[0] + m->vertices[3 * v + 1] * m->vertices[1] +
            m->vertices[3 * v + 2] * m->vertices[2] < -99.9)
      src[1] = (uint32_t)v;
  int32_t lab[2] = {3, 8};
  size_t n = m->nvertices;
  double *d = malloc(n * sizeof *d), *d0 = malloc(n * sizeof *d0), *d1 = malloc(n * sizeof *d1);
  int32_t *l = malloc(n * sizeof *l);
  for (int method = 0; method < 2; method++) {
    geodesic_query_t q = {(geodesic_method_t)method, src, 2, lab, NULL, 0};
    CHECK(geodesic_march(g, &q, d, l, err) == 0);
    geodesic_query_t q0 = {(geodesic_method_t)method, src, 1, NULL, NULL, 0};
    geodesic_query_t q1 = {(geodesic_method_t)method, src + 1, 1, NULL, NULL, 0};
    geodesic_march(g, &q0, d0, NULL, err);
    geodesic_march(g, &q1, d1, NULL, err);
    size_t wrong = 0;
    double worst = 0;
    for (size_t v = 0; v < n; v++) {
      worst = fmax(worst, fabs(d[v] - fmin(d0[v], d1[v])));
      if (fabs(d0[v] - d1[v]) > 0.5) wrong += l[v] != (d0[v] < d1[v] ? 3 : 8);
    }
    CHECK(wrong == 0);
    if (method == GEODESIC_DIJKSTRA) CHECK(worst < 1e-12);
    else CHECK(worst < 0.05 * 10); /* two fronts meeting: a fraction of an edge */
    CHECK(d[src[0]] == 0 && l[src[0]] == 3 && l[src[1]] == 8);
  }
  free(d), free(d0), free(d1), free(l);
  geodesic_free(g);
  mesh_free(m);
}

static void a_limit_leaves_far_vertices_unreached(void) {
  mesh_t *m = mesh_icosphere(10, 4);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  double *d = malloc(m->nvertices * sizeof *d);
  uint32_t s = 0;
  geodesic_query_t q = {GEODESIC_FMM, &s, 1, NULL, NULL, 5};
  CHECK(geodesic_march(g, &q, d, NULL, err) == 0);
  size_t reached = 0;
  for (size_t v = 0; v < m->nvertices; v++) {
    CHECK(isinf(d[v]) || d[v] <= 5);
    reached += !isinf(d[v]);
  }
  CHECK(reached > 50 && reached < m->nvertices / 2);
  free(d);
  geodesic_free(g);
  mesh_free(m);
}

static void a_uniform_slowness_scales_the_times(void) {
  mesh_t *m = mesh_icosphere(10, 3);
  size_t n = m->nvertices;
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  double *d = malloc(n * sizeof *d), *d2 = malloc(n * sizeof *d2), *s = malloc(n * sizeof *s);
  for (size_t v = 0; v < n; v++) s[v] = 2;
  uint32_t src = 0;
  for (int method = 0; method < 2; method++) {
    geodesic_query_t q = {(geodesic_method_t)method, &src, 1, NULL, NULL, 0}, q2 = q;
    q2.slowness = s;
    geodesic_march(g, &q, d, NULL, err);
    CHECK(geodesic_march(g, &q2, d2, NULL, err) == 0);
    double worst = 0;
    for (size_t v = 0; v < n; v++) worst = fmax(worst, fabs(d2[v] - 2 * d[v]));
    CHECK(worst < 1e-9);
  }
  free(d), free(d2), free(s);
  geodesic_free(g);
  mesh_free(m);
}

static void another_component_is_unreached(void) {
  for (int method = 0; method < 3; method++) {
  mesh_t *a = mesh_icosphere(1, 1);
  mesh_t *m = mesh_new(2 * a->nvertices, 2 * a->nfaces);
  memcpy(m->vertices, a->vertices, 3 * a->nvertices * sizeof *m->vertices);
  for (size_t i = 0; i < 3 * a->nvertices; i++) m->vertices[3 * a->nvertices + i] = a->vertices[i] + 5;
  for (size_t i = 0; i < 3 * a->nfaces; i++)
    m->faces[i] = a->faces[i], m->faces[3 * a->nfaces + i] = a->faces[i] + (uint32_t)a->nvertices;
  double *d = malloc(m->nvertices * sizeof *d);
  char err[BL_ERRLEN];
  uint32_t s = 0;
  CHECK(geodesic_distance(m, (geodesic_method_t)method, &s, 1, d, err) == 0);
  CHECK(isfinite(d[a->nvertices - 1]) && isinf(d[a->nvertices]));
  free(d);
  mesh_free(a);
  mesh_free(m);
  }
}

static void bad_queries_are_refused_with_a_message(void) {
  mesh_t *m = mesh_icosphere(1, 1);
  char err[BL_ERRLEN];
  double d[42], s[42];
  uint32_t src = 42;
  CHECK(geodesic_distance(m, GEODESIC_FMM, &src, 1, d, err) == -1);
  CHECK_CONTAINS(err, "source vertex 43 out of range 1..42");
  CHECK(geodesic_distance(m, GEODESIC_FMM, &src, 0, d, err) == -1);
  CHECK_CONTAINS(err, "at least one source");
  geodesic_t *g = geodesic_new(m, err);
  for (int v = 0; v < 42; v++) s[v] = 1;
  s[9] = 0;
  src = 0;
  geodesic_query_t q = {GEODESIC_FMM, &src, 1, NULL, s, 0};
  CHECK(geodesic_march(g, &q, d, NULL, err) == -1);
  CHECK_CONTAINS(err, "slowness of vertex 10 must be finite and positive (got 0)");
  geodesic_free(g);
  mesh_t *empty = mesh_new(3, 0);
  CHECK(geodesic_new(empty, err) == NULL);
  CHECK_CONTAINS(err, "a mesh with faces");
  mesh_free(empty);
  mesh_free(m);
}

int main(void) {
  RUN(fmm_errs_under_one_percent_on_a_10k_sphere_and_less_when_refined);
  RUN(dijkstra_error_does_not_vanish_under_refinement);
  RUN(the_heat_method_errs_under_one_percent_and_reuses_its_factors);
  RUN(fmm_splits_obtuse_corners_and_stays_accurate_on_a_plane);
  RUN(several_sources_give_the_nearest_and_its_label);
  RUN(a_limit_leaves_far_vertices_unreached);
  RUN(a_uniform_slowness_scales_the_times);
  RUN(another_component_is_unreached);
  RUN(bad_queries_are_refused_with_a_message);
  return TEST_SUMMARY();
}
