/* test_hausdorff: one-sided and symmetric deviations against analytic cases and brute force; statistics,
 * sampling, regions and bad input. */
#include <stdlib.h>

#include "closest.h"
#include "hausdorff.h"
#include "mesh_geometry.h"
#include "mesh_io.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "surface_sampling.h"
#include "test.h"

static hd_result_t *compute(mesh_t *a, mesh_t *b, const hd_options_t *o) {
  char err[BL_ERRLEN] = "";
  hd_result_t *r = hd_compute(a, b, o, err);
  if (!r) fprintf(stderr, "hd_compute: %s\n", err);
  return r;
}

/* A sphere with a smooth random bump field: a closed mesh unlike any primitive. */
static mesh_t *bumpy_sphere(int level, double amp, double phase) {
  mesh_t *m = mesh_icosphere(1, level);
  for (size_t i = 0; i < m->nvertices; i++) {
    double *v = m->vertices + 3 * i;
    double s = 1 + amp * sin(3 * v[0] + phase) * cos(2 * v[1] - phase) + 0.5 * amp * sin(5 * v[2]);
    for (int k = 0; k < 3; k++) v[k] *= s;
  }
  mesh_touch(m);
  return m;
}

static void boxes_one_inside_the_other(void) {
  mesh_t *a = mesh_box(2, 2, 2), *b = mesh_box(4, 4, 4);
  hd_options_t o;
  hd_options_init(&o);
  hd_result_t *r = compute(a, b, &o);
  CHECK(r != NULL);
  if (!r) return;
  CHECK_NEAR(r->forward.summary.max, 1, 1e-15);     /* a's corners to b's faces */
  CHECK_NEAR(r->backward.summary.max, sqrt(3), 1e-15); /* b's corners to a's corners */
  CHECK_NEAR(r->summary.max, sqrt(3), 1e-15);
  CHECK_NEAR(r->summary.mean, (8 * 1 + 8 * sqrt(3)) / 16, 1e-15);
  CHECK(r->backward.argmax_from[0] == 2 || r->backward.argmax_from[0] == -2);
  CHECK_NEAR(fabs(r->backward.argmax_to[0]), 1, 0);
  hd_result_free(r);
  o.mode = HD_MODE_VERTEX; /* nearest vertices only: corner to corner both ways */
  r = compute(a, b, &o);
  CHECK_NEAR(r->forward.summary.max, sqrt(3), 1e-15);
  CHECK_NEAR(r->backward.summary.max, sqrt(3), 1e-15);
  hd_result_free(r);
  mesh_free(a);
  mesh_free(b);
}

static void concentric_spheres(void) {
  /* b's vertices are at radius 2 and a lies inside the unit ball, touching it at its vertices: every
   * backward distance is exactly 1. a's vertices are inside b, at most 1 from it. */
  mesh_t *a = mesh_icosphere(1, 3), *b = mesh_icosphere(2, 3);
  hd_options_t o;
  hd_options_init(&o);
  o.signed_distance = 1;
  hd_result_t *r = compute(a, b, &o);
  CHECK(r != NULL);
  if (!r) return;
  CHECK_NEAR(r->backward.summary.max, 1, 1e-14);
  CHECK_NEAR(r->backward.summary.min, 1, 1e-14);
  CHECK(r->forward.summary.max <= 1 + 1e-14 && r->forward.summary.min > 0.95);
  CHECK(r->forward.signed_summary.max < 0);   /* a is inside b */
  CHECK(r->backward.signed_summary.min > 0);  /* b is outside a */
  CHECK_NEAR(r->summary.max, 1, 1e-14);
  hd_result_free(r);
  mesh_free(a);
  mesh_free(b);
}

static void translated_copy(void) {
  mesh_t *a = mesh_box(2, 2, 2), *b = mesh_box(2, 2, 2);
  mesh_translate(b, 0, 0, 0.3);
  hd_options_t o;
  hd_options_init(&o);
  hd_result_t *r = compute(a, b, &o);
  CHECK_NEAR(r->forward.summary.max, 0.3, 1e-15);
  CHECK_NEAR(r->backward.summary.max, 0.3, 1e-15);
  CHECK_NEAR(r->forward.summary.mean, 0.15, 1e-15); /* 4 corners off by 0.3, 4 on b's side edges */
  hd_result_free(r);
  mesh_t *c = bumpy_sphere(3, 0.1, 0);
  mesh_t *d = mesh_copy(c);
  r = compute(c, d, &o); /* a mesh against its copy, and against itself */
  CHECK(r->summary.max == 0);
  hd_result_free(r);
  r = compute(c, c, &o);
  CHECK(r->summary.max == 0 && r->summary.rms == 0);
  hd_result_free(r);
  mesh_free(a);
  mesh_free(b);
  mesh_free(c);
  mesh_free(d);
}

static void point_above_a_plane(void) {
  double v[] = {-10, -10, 0, 10, -10, 0, 10, 10, 0, -10, 10, 0};
  uint32_t f[] = {0, 1, 2, 0, 2, 3};
  char err[BL_ERRLEN];
  mesh_t *plane = mesh_from_arrays(v, 4, f, 2, err);
  double p[] = {1, 2, 3, 15, 0, 4, 13, 14, -4};
  uint32_t none[3] = {0, 0, 0};
  mesh_t *pts = mesh_from_arrays(p, 3, none, 0, err);
  hd_options_t o;
  hd_options_init(&o);
  o.symmetric = 0; /* a point cloud has no surface to measure back to */
  o.signed_distance = 1;
  hd_result_t *r = compute(pts, plane, &o);
  CHECK(r != NULL);
  if (!r) return;
  CHECK_NEAR(r->forward.values[0], 3, 1e-15);   /* above the interior: outside, along +z */
  CHECK_NEAR(r->forward.values[1], sqrt(41), 1e-14);  /* beyond an edge, above: (5, 0, 4) away */
  CHECK_NEAR(r->forward.values[2], -sqrt(41), 1e-14); /* beyond a corner, below: (3, 4, -4) away */
  CHECK(r->backward.n == 0 && hd_summary(r, HD_BACKWARD, 0) == NULL);
  hd_result_free(r);
  mesh_free(plane);
  mesh_free(pts);
}

static void matches_brute_force_on_random_meshes(void) {
  mesh_t *a = bumpy_sphere(4, 0.15, 0.3), *b = bumpy_sphere(3, 0.2, 1.1);
  mesh_rotate(b, (double[]){1, 2, 3}, 17, (double[]){0.1, 0, 0});
  hd_options_t o;
  hd_options_init(&o);
  hd_result_t *r = compute(a, b, &o);
  CHECK(r != NULL);
  if (!r) return;
  int bad = 0;
  double fmax_ref = 0, bmax_ref = 0;
  for (int side = 0; side < 2; side++) {
    const mesh_t *from = side ? b : a, *to = side ? a : b;
    const double *vals = side ? r->backward.values : r->forward.values;
    for (size_t i = 0; i < from->nvertices; i++) {
      closest_hit_t h;
      double best = INFINITY;
      for (size_t f = 0; f < to->nfaces; f++) {
        const uint32_t *t = to->faces + 3 * f;
        closest_on_triangle(from->vertices + 3 * i, to->vertices + 3 * t[0], to->vertices + 3 * t[1],
                            to->vertices + 3 * t[2], &h);
        best = fmin(best, h.distance);
      }
      if (fabs(vals[i] - best) > 1e-9 * fmax(best, 1e-12)) bad++;
      if (side) bmax_ref = fmax(bmax_ref, best);
      else fmax_ref = fmax(fmax_ref, best);
    }
  }
  CHECK(bad == 0);
  CHECK_NEAR(r->forward.summary.max, fmax_ref, 1e-9 * fmax_ref);
  CHECK_NEAR(r->backward.summary.max, bmax_ref, 1e-9 * bmax_ref);
  hd_result_free(r);
  mesh_free(a);
  mesh_free(b);
}

static void symmetric_statistics_are_over_the_union(void) {
  mesh_t *a = bumpy_sphere(3, 0.1, 0), *b = bumpy_sphere(2, 0.1, 2);
  hd_options_t o;
  hd_options_init(&o);
  o.weighted = 1;
  hd_result_t *r = compute(a, b, &o);
  double *wa = malloc(a->nvertices * sizeof *wa), *wb = malloc(b->nvertices * sizeof *wb);
  surface_vertex_areas(a, wa);
  surface_vertex_areas(b, wb);
  double sw = 0, swd = 0;
  for (size_t i = 0; i < a->nvertices; i++) sw += wa[i], swd += wa[i] * r->forward.values[i];
  for (size_t i = 0; i < b->nvertices; i++) sw += wb[i], swd += wb[i] * r->backward.values[i];
  CHECK_NEAR(r->summary.mean, swd / sw, 1e-12);
  CHECK_NEAR(sw, mesh_area(a) + mesh_area(b), 1e-12);
  double p;
  char err[BL_ERRLEN];
  CHECK(hd_percentile(r, HD_SYMMETRIC, 100, &p, err) == 0 && p == r->summary.max);
  CHECK(hd_percentile(r, HD_FORWARD, 100, &p, err) == 0 && p == r->forward.summary.max);
  hd_result_free(r);
  free(wa);
  free(wb);
  mesh_free(a);
  mesh_free(b);
}

static void surface_samples_are_reproducible(void) {
  mesh_t *a = bumpy_sphere(3, 0.1, 0), *b = bumpy_sphere(3, 0.1, 1);
  hd_options_t o;
  hd_options_init(&o);
  o.sampling = HD_SAMPLE_SURFACE;
  o.samples = 5000;
  o.seed = 42;
  hd_result_t *r1 = compute(a, b, &o), *r2 = compute(a, b, &o);
  o.seed = 43;
  hd_result_t *r3 = compute(a, b, &o);
  CHECK(r1->forward.n == 5000 && r1->backward.n == 5000);
  CHECK(memcmp(r1->forward.values, r2->forward.values, 5000 * sizeof(double)) == 0);
  CHECK(memcmp(r1->forward.values, r3->forward.values, 5000 * sizeof(double)) != 0);
  CHECK(fabs(r1->summary.mean - r3->summary.mean) < 0.1 * r1->summary.mean);
  hd_result_free(r1);
  hd_result_free(r2);
  hd_result_free(r3);
  o.samples = 0;
  o.density = 100; /* points per unit area */
  r1 = compute(a, b, &o);
  CHECK(r1->forward.n == (size_t)ceil(100 * mesh_area(a)));
  hd_result_free(r1);
  /* the samples are uniform: the mean distance from the unit sphere's samples to the origin */
  mesh_t *s = mesh_icosphere(1, 4);
  double *pts = malloc(3 * 20000 * sizeof *pts);
  char err[BL_ERRLEN];
  CHECK(surface_sample(s, 20000, 7, pts, NULL, NULL, err) == 0);
  double zmean = 0;
  for (int i = 0; i < 20000; i++) zmean += pts[3 * i + 2] / 20000;
  CHECK(fabs(zmean) < 0.02);
  free(pts);
  mesh_free(s);
  mesh_free(a);
  mesh_free(b);
}

static void regions_and_weighted_total(void) {
  mesh_t *a = mesh_box(2, 2, 2), *b = mesh_box(4, 2, 2);
  int64_t la[8], lb[8];
  for (int i = 0; i < 8; i++) la[i] = a->vertices[3 * i] > 0 ? 1 : 2, lb[i] = b->vertices[3 * i] > 0 ? 1 : 2;
  hd_options_t o;
  hd_options_init(&o);
  o.labels_a = la;
  o.labels_b = lb;
  hd_result_t *r = compute(a, b, &o);
  CHECK(r != NULL && r->nregions == 2);
  if (!r || r->nregions != 2) return;
  CHECK(r->region_labels[0] == 1 && r->region_labels[1] == 2);
  /* region 1: a's corners at x = 1 lie on b's side faces; b's corners at x = 2 are 1 from a's x = 1 end.
   * By symmetry both regions are alike. */
  CHECK(r->regions[0]->forward.summary.max == 0);
  CHECK_NEAR(r->regions[0]->backward.summary.max, 1, 1e-15);
  CHECK_NEAR(r->regions[0]->summary.max, r->regions[1]->summary.max, 1e-15);
  int64_t labels[2] = {1, 2};
  double w[2] = {0.25, 0.5}, total;
  char err[BL_ERRLEN];
  CHECK(hd_weighted_total(r, labels, w, 2, &total, err) == 0);
  CHECK_NEAR(total, 0.75 * r->regions[0]->summary.max, 1e-15);
  labels[1] = 9;
  CHECK(hd_weighted_total(r, labels, w, 2, &total, err) != 0);
  CHECK_CONTAINS(err, "label 9, which is not a region");
  hd_result_free(r);
  la[0] = 7; /* a label b does not have */
  CHECK(hd_compute(a, b, &o, err) == NULL);
  CHECK_CONTAINS(err, "region 7 has samples in mesh a but no faces in mesh b");
  mesh_free(a);
  mesh_free(b);
}

static void regions_from_a_label_set_are_named(void) {
  mesh_t *a = mesh_box(2, 2, 2), *b = mesh_box(4, 2, 2);
  int32_t la[8], lb[8];
  int64_t wa[8], wb[8];
  for (int i = 0; i < 8; i++) {
    la[i] = a->vertices[3 * i] > 0 ? 1 : 2, lb[i] = b->vertices[3 * i] > 0 ? 1 : 2;
    wa[i] = la[i], wb[i] = lb[i];
  }
  mesh_label_name_t right[] = {{1, "right"}}, left[] = {{2, "left"}}, other[] = {{1, "east"}};
  char err[BL_ERRLEN] = "";
  CHECK(mesh_set_labels(a, "side", la, right, 1, err) == 0);
  CHECK(mesh_set_labels(b, "side", lb, left, 1, err) == 0);
  hd_options_t o;
  hd_options_init(&o);
  o.label_set = "side";
  hd_result_t *r = compute(a, b, &o);
  o.label_set = NULL, o.labels_a = wa, o.labels_b = wb;
  hd_result_t *arrays = compute(a, b, &o);
  CHECK(r && arrays && r->nregions == 2 && r->region_names);
  if (r && arrays && r->nregions == 2 && r->region_names) {
    /* the names of both sets, each where it names a label; the same results as from the arrays */
    CHECK(strcmp(r->region_names[0], "right") == 0 && strcmp(r->region_names[1], "left") == 0);
    CHECK(r->region_labels[1] == 2 && arrays->region_names == NULL);
    CHECK(r->regions[0]->summary.max == arrays->regions[0]->summary.max);
    CHECK(r->regions[1]->backward.summary.max == arrays->regions[1]->backward.summary.max);
  }
  hd_result_free(r);
  hd_result_free(arrays);
  o.label_set = "side"; /* with the arrays too */
  CHECK(hd_compute(a, b, &o, err) == NULL);
  CHECK_CONTAINS(err, "regions come from label arrays or from a label set, not both");
  o.labels_a = o.labels_b = NULL, o.label_set = "sides";
  CHECK(hd_compute(a, b, &o, err) == NULL);
  CHECK_CONTAINS(err, "mesh a has no label set 'sides'");
  mesh_t *bare = mesh_box(4, 2, 2);
  o.label_set = "side";
  CHECK(hd_compute(a, bare, &o, err) == NULL);
  CHECK_CONTAINS(err, "mesh b has no label set 'side'");
  CHECK(mesh_set_labels(b, "side", lb, other, 1, err) == 0);
  CHECK(hd_compute(a, b, &o, err) == NULL);
  CHECK_CONTAINS(err, "label 1 is 'right' in mesh a but 'east' in mesh b");
  mesh_label_name_t same[] = {{2, "right"}};
  CHECK(mesh_set_labels(b, "side", lb, same, 1, err) == 0);
  CHECK(hd_compute(a, b, &o, err) == NULL);
  CHECK_CONTAINS(err, "labels 1 and 2 are both named 'right' (one in mesh a, one in mesh b)");
  mesh_free(a);
  mesh_free(b);
  mesh_free(bare);
}

static void bad_input_gives_clear_errors(void) {
  char err[BL_ERRLEN];
  hd_options_t o;
  hd_options_init(&o);
  mesh_t *e = mesh_new(0, 0), *m = mesh_box(1, 1, 1);
  CHECK(hd_compute(e, m, &o, err) == NULL);
  CHECK_CONTAINS(err, "mesh a has no vertices");
  CHECK(hd_compute(m, e, &o, err) == NULL);
  CHECK_CONTAINS(err, "mesh b has no vertices");
  double p[3] = {0, 0, 0};
  uint32_t none[3] = {0, 0, 0};
  mesh_t *pt = mesh_from_arrays(p, 1, none, 0, err);
  CHECK(hd_compute(m, pt, &o, err) == NULL);
  CHECK_CONTAINS(err, "mesh b has no faces");
  mesh_t *n = mesh_box(1, 1, 1);
  n->vertices[4] = NAN;
  CHECK(hd_compute(m, n, &o, err) == NULL);
  CHECK_CONTAINS(err, "mesh b has a non-finite coordinate (vertex 2)");
  o.signed_distance = 1;
  o.mode = HD_MODE_VERTEX;
  CHECK(hd_compute(m, m, &o, err) == NULL);
  CHECK_CONTAINS(err, "signed distances need mode 'surface'");
  mesh_free(e);
  mesh_free(m);
  mesh_free(pt);
  mesh_free(n);
}

/* Real femurs, when the shared data is there: symmetric agrees with its sides, a femur against itself is 0. */
static void real_femurs(void) {
  const char *root = getenv("BONELAB_SHARED_DATA");
  char pa[1024], pb[1024], err[BL_ERRLEN];
  snprintf(pa, sizeof pa, "%s/femur-pca/femur_train_00.off", root ? root : "../shared/data");
  snprintf(pb, sizeof pb, "%s/femur-pca/femur_train_01.off", root ? root : "../shared/data");
  mesh_t *a = mesh_load(pa, NULL, err), *b = a ? mesh_load(pb, NULL, err) : NULL;
  if (!a || !b) {
    fprintf(stderr, "real_femurs skipped: %s\n", err);
    mesh_free(a);
    return;
  }
  hd_options_t o;
  hd_options_init(&o);
  hd_result_t *r = compute(a, b, &o);
  CHECK(r->summary.max == fmax(r->forward.summary.max, r->backward.summary.max));
  CHECK(r->summary.max > 1 && r->summary.max < 100);
  /* spot-check 200 samples against brute force */
  int bad = 0;
  for (size_t i = 0; i < a->nvertices; i += a->nvertices / 200) {
    double best = INFINITY;
    closest_hit_t h;
    for (size_t f = 0; f < b->nfaces; f++) {
      const uint32_t *t = b->faces + 3 * f;
      closest_on_triangle(a->vertices + 3 * i, b->vertices + 3 * t[0], b->vertices + 3 * t[1],
                          b->vertices + 3 * t[2], &h);
      best = fmin(best, h.distance);
    }
    if (fabs(best - r->forward.values[i]) > 1e-9 * fmax(best, 1e-12)) bad++;
  }
  CHECK(bad == 0);
  hd_result_free(r);
  r = compute(a, a, &o);
  CHECK(r->summary.max == 0);
  hd_result_free(r);
  mesh_free(a);
  mesh_free(b);
}

int main(void) {
  RUN(boxes_one_inside_the_other);
  RUN(concentric_spheres);
  RUN(translated_copy);
  RUN(point_above_a_plane);
  RUN(matches_brute_force_on_random_meshes);
  RUN(symmetric_statistics_are_over_the_union);
  RUN(surface_samples_are_reproducible);
  RUN(regions_and_weighted_total);
  RUN(regions_from_a_label_set_are_named);
  RUN(bad_input_gives_clear_errors);
  RUN(real_femurs);
  return TEST_SUMMARY();
}
