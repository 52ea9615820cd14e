/* test_femur_segment: the seven regions on real femurs (skipped, exit 77, when ../shared/data is absent):
 * found, connected, a spherical head, the side; the caller's markers; not a femur. */
#include <stdlib.h>

#include "femur_segment.h"
#include "mesh_io.h"
#include "mesh_primitives.h"
#include "test.h"

/* The number of connected pieces of label l. */
static size_t pieces(const mesh_adjacency_t *a, const int32_t *labels, int32_t l) {
  size_t nv = a->nvertices, n = 0;
  unsigned char *seen = calloc(nv, 1);
  uint32_t *queue = malloc(nv * sizeof *queue);
  for (size_t s = 0; s < nv; s++) {
    if (seen[s] || labels[s] != l) continue;
    size_t head = 0, tail = 0;
    seen[s] = 1, queue[tail++] = (uint32_t)s, n++;
    while (head < tail) {
      uint32_t v = queue[head++];
      for (uint32_t j = a->vv_start[v]; j < a->vv_start[v + 1]; j++)
        if (!seen[a->vv[j]] && labels[a->vv[j]] == l) seen[a->vv[j]] = 1, queue[tail++] = a->vv[j];
    }
  }
  free(seen), free(queue);
  return n;
}

static mesh_t *load_shared(const char *rel, double scale) {
  const char *root = getenv("BONELAB_SHARED_DATA");
  char path[1024], err[BL_ERRLEN];
  snprintf(path, sizeof path, "%s/%s", root ? root : "../shared/data", rel);
  mesh_load_options_t o = {.scale = scale};
  return mesh_load(path, &o, err);
}

static void segment(mesh_t *m, const femur_segment_options_t *o, femur_segmentation_t *s, geodesic_t **g,
                    features_t *f) {
  char err[BL_ERRLEN];
  *g = geodesic_new(m, err);
  feature_options_t fo;
  feature_options_defaults(&fo);
  CHECK(feature_points(*g, &fo, f, err) == 0);
  int status = femur_segment(*g, f, o, s, err);
  if (status != 0) fprintf(stderr, "femur_segment: %s\n", err);
  CHECK(status == 0);
}

static void real_femurs_have_seven_connected_regions_and_a_spherical_head(void) {
  static const struct { const char *path; double scale; femur_side_t side; } bones[] = {
    {"femur-pca/femur_train_00.off", 1, FEMUR_SIDE_LEFT},
    {"femur-ct/2008_0051_l.stl", 1, FEMUR_SIDE_LEFT}, /* a deep fovea on the head */
    {"vhp-female/FemurL.stl", 1000, FEMUR_SIDE_LEFT}, /* inward-oriented */
    {"vhp-female/FemurR.stl", 1000, FEMUR_SIDE_RIGHT},
  };
  for (size_t b = 0; b < sizeof bones / sizeof *bones; b++) {
    mesh_t *m = load_shared(bones[b].path, bones[b].scale);
    CHECK(m != NULL);
    if (!m) continue;
    femur_segment_options_t o;
    femur_segment_options_defaults(&o);
    femur_segmentation_t s;
    geodesic_t *g;
    features_t f;
    segment(m, &o, &s, &g, &f);
    if (s.labels) {
      for (int32_t l = 1; l <= FEMUR_NREGIONS; l++) CHECK(pieces(geodesic_adjacency(g), s.labels, l) == 1);
      CHECK(s.head_rms < 1);
      CHECK(s.head_radius > 18 && s.head_radius < 30);
      CHECK(s.side == bones[b].side);
      CHECK(s.labels[s.landmarks[FEMUR_LM_HEAD_TOP]] == 1 && s.labels[s.landmarks[FEMUR_LM_LESSER_TROCHANTER_TIP]] == 4);
      fprintf(stderr, "%s: head radius %.2f mm, rms %.3f mm\n", bones[b].path, s.head_radius, s.head_rms);
    }
    femur_segmentation_free(&s);
    features_free(&f);
    geodesic_free(g);
    mesh_free(m);
  }
}

static void markers_of_the_caller_replace_and_add_regions(void) {
  mesh_t *m = load_shared("femur-pca/femur_train_00.off", 1);
  if (!m) return;
  femur_segment_options_t o;
  femur_segment_options_defaults(&o);
  femur_segmentation_t s;
  geodesic_t *g;
  features_t f;
  segment(m, &o, &s, &g, &f);
  /* move the lesser trochanter's marker to the shaft's middle, and add a region at the centre point */
  uint32_t lt[1] = {s.landmarks[FEMUR_LM_LESSER_TROCHANTER_TIP]}, mid[1] = {f.centre};
  femur_segmentation_free(&s);
  femur_markers_t mk[2] = {{"lesser_trochanter", mid, 1}, {"nutrient_foramen", lt, 1}};
  o.markers = mk, o.nmarkers = 2;
  char err[BL_ERRLEN];
  CHECK(femur_segment(g, &f, &o, &s, err) == 0);
  CHECK(s.nregions == 8);
  CHECK(s.labels[f.centre] == 4 && s.labels[lt[0]] == 8);
  femur_segmentation_free(&s);
  femur_markers_t empty = {"head", mid, 0};
  o.markers = &empty, o.nmarkers = 1;
  CHECK(femur_segment(g, &f, &o, &s, err) == -1);
  CHECK_CONTAINS(err, "markers of region 'head': an empty list");
  features_free(&f);
  geodesic_free(g);
  mesh_free(m);
}

static void a_sphere_is_not_a_femur(void) {
  mesh_t *m = mesh_icosphere(20, 3);
  char err[BL_ERRLEN];
  geodesic_t *g = geodesic_new(m, err);
  feature_options_t fo;
  feature_options_defaults(&fo);
  features_t f;
  feature_points(g, &fo, &f, err);
  femur_segment_options_t o;
  femur_segment_options_defaults(&o);
  femur_segmentation_t s;
  CHECK(femur_segment(g, &f, &o, &s, err) == -1);
  CHECK_CONTAINS(err, "not a femur");
  CHECK(s.labels == NULL);
  features_free(&f);
  geodesic_free(g);
  mesh_free(m);
}

int main(void) {
  mesh_t *probe = load_shared("femur-pca/femur_train_00.off", 1);
  RUN(a_sphere_is_not_a_femur);
  if (!probe) {
    fprintf(stderr, "skipped: the real femurs of ../shared/data are absent (set BONELAB_SHARED_DATA)\n");
    return TEST_SUMMARY() ? 1 : 77;
  }
  mesh_free(probe);
  RUN(real_femurs_have_seven_connected_regions_and_a_spherical_head);
  RUN(markers_of_the_caller_replace_and_add_regions);
  return TEST_SUMMARY();
}
