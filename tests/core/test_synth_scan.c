/* test_synth_scan: the defects of a scan: noise along the normals, reproducible from its seed; holes that
 * open the mesh where a scanner cannot see, and the holes that would leave nothing; the label sets that holes
 * keep. */
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "synth_scan.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, double length, size_t n, double variation, uint64_t seed) {
  return synth_bone(style, length, n, variation, seed);
}

static void holesOpenTheMeshAndNoiseMovesIt(void) {
  mesh_t *m = bone(SYNTH_STYLE_METATARSUS, 80, 10000, 0, 1);
  CHECK(m != NULL);
  if (!m) return;
  char err[BL_ERRLEN];
  mesh_t *h = synth_punch_holes(m, 3, 2.0, 5, err);
  CHECK(h != NULL);
  if (h) {
    mesh_report_t r;
    CHECK(mesh_check(h, &r, err) == 0);
    CHECK(!r.closed);
    CHECK(r.boundary_loops >= 1 && r.boundary_loops <= 3);
    CHECK(r.unreferenced_vertices == 0);
    CHECK(h->nfaces < m->nfaces);
    mesh_t *h2 = synth_punch_holes(m, 3, 2.0, 5, err);
    CHECK(h2 && h2->nfaces == h->nfaces &&
          memcmp(h2->vertices, h->vertices, h->nvertices * 3 * sizeof(double)) == 0);
    mesh_free(h2);
  }
  mesh_free(h);
  CHECK(synth_punch_holes(m, 1, 1000, 5, err) == NULL);
  CHECK_CONTAINS(err, "would remove the whole mesh");
  mesh_t *n = mesh_copy(m);
  CHECK(synth_add_noise(n, 0.05, 3, err) == 0);
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < 3 * m->nvertices; i++) {
    double d = n->vertices[i] - m->vertices[i];
    sum += d;
    sum2 += d * d;
  }
  double rms = sqrt(sum2 / (double)m->nvertices); /* per vertex displacement length */
  CHECK_NEAR(rms, 0.05, 0.005);
  mesh_free(n);
  mesh_free(m);
}

/* Holes fall where a scanner turning the bone about z cannot see: the ends (faces along z) lose a larger
 * share of their area than the shaft. */
static void holesFavourTheEnds(void) {
  char err[BL_ERRLEN];
  mesh_t *m = bone(SYNTH_STYLE_FEMUR, 200, 20000, 0, 1);
  double lo[3], hi[3];
  mesh_bbox(m, lo, hi);
  double L = hi[2] - lo[2];
  mesh_t *h = synth_punch_holes(m, 60, 0.01 * L, 3, err);
  CHECK(h != NULL);
  /* the area of the ends (outer 15% of the length) before and after, against the whole */
  double end_before = 0, end_after = 0, n[3];
  for (int pass = 0; pass < 2; pass++) {
    const mesh_t *x = pass ? h : m;
    for (size_t f = 0; x && f < x->nfaces; f++) {
      double z = 0;
      for (int j = 0; j < 3; j++) z += x->vertices[3 * (size_t)x->faces[3 * f + j] + 2] / 3;
      if (z < lo[2] + 0.15 * L || z > hi[2] - 0.15 * L) *(pass ? &end_after : &end_before) += 0.5 * mesh_face_normal(x, f, n);
    }
  }
  double total_before = mesh_area(m), total_after = h ? mesh_area(h) : 0;
  double end_loss = (end_before - end_after) / end_before;
  double shaft_loss = ((total_before - end_before) - (total_after - end_after)) / (total_before - end_before);
  CHECK(end_loss > 2 * shaft_loss);
  fprintf(stderr, "holes: ends lose %.2f%% of their area, the shaft %.2f%%\n", 100 * end_loss, 100 * shaft_loss);
  mesh_free(h);
  mesh_free(m);
}

/* Each vertex moves along its own unit normal; the same seed moves it alike, another seed not; a sigma of
 * 0 moves nothing. */
static void noiseMovesAlongTheNormalsBySeed(void) {
  mesh_t *m = mesh_icosphere(10, 3), *a = mesh_copy(m), *b = mesh_copy(m), *c = mesh_copy(m), *z = mesh_copy(m);
  char err[BL_ERRLEN];
  double field[642];
  for (size_t i = 0; i < 642; i++) field[i] = (double)i;
  CHECK(m->nvertices == 642 && mesh_set_field(a, "deviation", field, NULL) == 0);
  CHECK(synth_add_noise(a, 0.1, 7, err) == 0);
  CHECK(mesh_get_field(a, "deviation") == NULL); /* a field of the old surface would be wrong */
  CHECK(synth_add_noise(b, 0.1, 7, err) == 0);
  CHECK(synth_add_noise(c, 0.1, 8, err) == 0);
  CHECK(synth_add_noise(z, 0, 7, err) == 0);
  double *n = malloc(3 * m->nvertices * sizeof *n);
  mesh_vertex_normals(m, n);
  double worst_across = 0, moved = 0;
  for (size_t i = 0; i < m->nvertices; i++) {
    const double *p = m->vertices + 3 * i, *q = a->vertices + 3 * i, *u = n + 3 * i;
    double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    double along = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
    double x[3] = {d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]};
    double across = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    worst_across = fmax(worst_across, across);
    moved = fmax(moved, fabs(along));
  }
  CHECK(worst_across < 1e-9);
  CHECK(moved > 0.1);
  size_t bytes = 3 * m->nvertices * sizeof(double);
  CHECK(memcmp(a->vertices, b->vertices, bytes) == 0);
  CHECK(memcmp(a->vertices, c->vertices, bytes) != 0);
  CHECK(memcmp(z->vertices, m->vertices, bytes) == 0);
  free(n);
  mesh_free(m);
  mesh_free(a);
  mesh_free(b);
  mesh_free(c);
  mesh_free(z);
}

/* A label set follows the vertices that holes leave: each kept vertex keeps its label, and the names stay. */
static void holesKeepLabelSets(void) {
  mesh_t *m = bone(SYNTH_STYLE_FEMUR, 200, 6000, 0, 1);
  CHECK(m != NULL);
  if (!m) return;
  int32_t *values = malloc(m->nvertices * sizeof *values);
  for (size_t i = 0; i < m->nvertices; i++) values[i] = m->vertices[3 * i + 2] > 100 ? 1 : 2;
  mesh_label_name_t names[2] = {{1, "top"}, {2, "bottom"}};
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "halves", values, names, 2, err) == 0);
  mesh_t *h = synth_punch_holes(m, 8, 6.0, 3, err);
  CHECK(h != NULL);
  const mesh_labels_t *l = h ? mesh_get_labels(h, "halves") : NULL;
  CHECK(l != NULL && h->nvertices < m->nvertices);
  if (l) {
    for (size_t i = 0; i < h->nvertices; i++) CHECK(l->values[i] == (h->vertices[3 * i + 2] > 100 ? 1 : 2));
    CHECK(l->nnames == 2 && strcmp(mesh_label_name(l, 2), "bottom") == 0);
  }
  mesh_free(h);
  free(values);
  mesh_free(m);
}

/* No hole: a copy with every face; m itself is never changed. */
static void noHolesIsACopy(void) {
  mesh_t *m = mesh_icosphere(10, 2), *before = mesh_copy(m);
  char err[BL_ERRLEN];
  mesh_t *h = synth_punch_holes(m, 0, 1, 1, err);
  CHECK(h != NULL && h != m);
  if (h) {
    CHECK(h->nvertices == m->nvertices && h->nfaces == m->nfaces);
    CHECK(memcmp(h->faces, m->faces, 3 * m->nfaces * sizeof(uint32_t)) == 0);
  }
  mesh_t *g = synth_punch_holes(m, 2, 3, 1, err);
  CHECK(g != NULL && g->nfaces < m->nfaces);
  CHECK(memcmp(m->vertices, before->vertices, 3 * m->nvertices * sizeof(double)) == 0);
  mesh_free(g);
  mesh_free(h);
  mesh_free(before);
  mesh_free(m);
}

int main(void) {
  RUN(holesOpenTheMeshAndNoiseMovesIt);
  RUN(holesFavourTheEnds);
  RUN(noiseMovesAlongTheNormalsBySeed);
  RUN(noHolesIsACopy);
  RUN(holesKeepLabelSets);
  return TEST_SUMMARY();
}
