/* test_mesh: the core mesh type (its arrays, fields and label sets, the empty mesh) and, until they have
 * their own file, the geometry of a box. */
#include <stdlib.h>

#include "fixtures.h"
#include "mesh.h"
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_stl.h"
#include "mesh_transform.h"
#include "test.h"

static void boxMeasuresItsSides(void) {
  mesh_t *m = mesh_box(1, 2, 3);
  CHECK_NEAR(mesh_area(m), 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-12);
  CHECK_NEAR(mesh_volume(m), 6, 1e-12);
  double lo[3], hi[3], c[3];
  mesh_bbox(m, lo, hi);
  CHECK_NEAR(hi[2] - lo[2], 3, 0);
  mesh_centroid(m, c);
  CHECK_NEAR(c[0], 0, 1e-12);
  double emin, emean, emax;
  mesh_edge_lengths(m, &emin, &emean, &emax);
  CHECK_NEAR(emin, 1, 1e-12);
  CHECK_NEAR(emax, sqrt(13), 1e-12);
  mesh_free(m);
}

static void fromArraysRejectsOutOfRangeIndex(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t f[] = {0, 1, 3};
  char err[BL_ERRLEN];
  CHECK(mesh_from_arrays(v, 3, f, 1, err) == NULL);
  CHECK_CONTAINS(err, "face 1 refers to vertex 4, but there are 3 vertices");
}

static void emptyMeshIsSafeEverywhere(void) {
  mesh_t *m = mesh_new(0, 0);
  double lo[3], hi[3], c[3], a, b, d;
  mesh_bbox(m, lo, hi);
  mesh_centroid(m, c);
  mesh_edge_lengths(m, &a, &b, &d);
  CHECK(mesh_area(m) == 0 && mesh_volume(m) == 0 && a == 0 && d == 0);
  mesh_report_t r = report(m);
  CHECK(!r.closed && r.components == 0);
  mesh_repair_options_t o;
  mesh_repair_log_t log;
  char err[BL_ERRLEN];
  mesh_repair_defaults(&o);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  mesh_free(m);
}

static void fieldsAreCopiedAndReplaced(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  double v[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  CHECK(mesh_set_field(m, "deviation", v, NULL) == 0);
  v[0] = 100;
  CHECK(mesh_get_field(m, "deviation")->values[0] == 1);
  CHECK(mesh_set_field(m, "deviation", v, NULL) == 0);
  CHECK(m->nfields == 1 && mesh_get_field(m, "deviation")->values[0] == 100);
  mesh_t *c = mesh_copy(m);
  CHECK(mesh_get_field(c, "deviation")->values[7] == 8);
  CHECK(mesh_get_field(c, "labels") == NULL);
  mesh_free(c);
  mesh_free(m);
}

static const int32_t box_labels[8] = {1, 1, 1, 1, 2, 2, 2, 7};

static void labelsAreCopiedReplacedAndNamed(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  int32_t v[8];
  memcpy(v, box_labels, sizeof v);
  mesh_label_name_t names[] = {{2, "neck"}, {1, "head"}}; /* any order: kept ascending */
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "regions", v, names, 2, err) == 0);
  v[0] = 100;
  const mesh_labels_t *l = mesh_get_labels(m, "regions");
  CHECK(l && l->values[0] == 1 && l->values[7] == 7 && l->nnames == 2);
  CHECK(l->names[0].value == 1 && strcmp(l->names[0].name, "head") == 0);
  CHECK(strcmp(mesh_label_name(l, 2), "neck") == 0 && mesh_label_name(l, 7) == NULL);
  int32_t x = 0;
  CHECK(mesh_label_value(l, "neck", &x) == 0 && x == 2);
  CHECK(mesh_label_value(l, "tail", &x) == -1);
  CHECK(mesh_set_labels(m, "regions", v, NULL, 0, err) == 0); /* replaced, names and all */
  l = mesh_get_labels(m, "regions");
  CHECK(m->nlabels == 1 && l->values[0] == 100 && l->nnames == 0);
  CHECK(mesh_set_labels(m, "side", box_labels, names, 1, err) == 0);
  mesh_t *c = mesh_copy(m);
  CHECK(c->nlabels == 2 && mesh_get_labels(c, "regions")->values[0] == 100);
  CHECK(strcmp(mesh_label_name(mesh_get_labels(c, "side"), 2), "neck") == 0);
  CHECK(mesh_get_labels(c, "side")->names[0].name != names[0].name); /* copies, not the caller's */
  CHECK(mesh_get_labels(c, "nothing") == NULL && mesh_get_field(c, "side") == NULL);
  mesh_free(c);
  mesh_free(m);
}

static void labelsRefuseBadNames(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "", box_labels, NULL, 0, err) == -1);
  CHECK_CONTAINS(err, "label set name '' is not one word");
  CHECK(mesh_set_labels(m, "my regions", box_labels, NULL, 0, err) == -1);
  CHECK_CONTAINS(err, "label set name 'my regions' is not one word (no spaces nor control characters)");
  mesh_label_name_t twice[] = {{1, "head"}, {1, "neck"}};
  CHECK(mesh_set_labels(m, "r", box_labels, twice, 2, err) == -1);
  CHECK_CONTAINS(err, "label set 'r': label 1 has two names ('head' and 'neck')");
  mesh_label_name_t shared[] = {{1, "head"}, {2, "head"}};
  CHECK(mesh_set_labels(m, "r", box_labels, shared, 2, err) == -1);
  CHECK_CONTAINS(err, "label set 'r': the name 'head' is given to labels 1 and 2");
  mesh_label_name_t empty[] = {{3, ""}};
  CHECK(mesh_set_labels(m, "r", box_labels, empty, 1, err) == -1);
  CHECK_CONTAINS(err, "label set 'r': the name of label 3 is empty");
  CHECK(m->nlabels == 0); /* nothing half-made */
  mesh_label_name_t fine[] = {{1, "left head"}}; /* value names may have spaces */
  CHECK(mesh_set_labels(m, "r", box_labels, fine, 1, err) == 0);
  CHECK(mesh_set_labels(m, "r", box_labels, shared, 2, err) == -1);
  CHECK(strcmp(mesh_label_name(mesh_get_labels(m, "r"), 1), "left head") == 0); /* a failed set changes nothing */
  mesh_free(m);
}

static void repairAndWeldDropLabels(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "regions", box_labels, NULL, 0, err) == 0);
  mesh_translate(m, 1, 2, 3); /* coordinates change, vertices stay: the labels stay */
  CHECK(mesh_get_labels(m, "regions") != NULL);
  mesh_repair_options_t o;
  mesh_repair_log_t log;
  mesh_repair_defaults(&o);
  CHECK(mesh_repair(m, &o, &log, err) == 0);
  CHECK(m->nlabels == 0 && mesh_get_labels(m, "regions") == NULL);
  mesh_free(m);
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0}; /* vertex 4 repeats vertex 2 */
  const uint32_t f[] = {0, 1, 2, 0, 3, 2};
  m = mesh_from_arrays(v, 4, f, 2, err);
  CHECK(mesh_set_labels(m, "regions", box_labels, NULL, 0, err) == 0);
  CHECK(mesh_weld(m) == 0 && m->nvertices == 3 && m->nlabels == 0);
  mesh_free(m);
}

int main(void) {
  RUN(boxMeasuresItsSides);
  RUN(fromArraysRejectsOutOfRangeIndex);
  RUN(emptyMeshIsSafeEverywhere);
  RUN(fieldsAreCopiedAndReplaced);
  RUN(labelsAreCopiedReplacedAndNamed);
  RUN(labelsRefuseBadNames);
  RUN(repairAndWeldDropLabels);
  return TEST_SUMMARY();
}
