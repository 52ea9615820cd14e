/* test_mesh_ply_labels: label sets in PLY files, written by mesh_save and read back by mesh_load: int
 * vertex properties, the names of values in bonelab's header comment, integer properties of other
 * programs' files, and what fails. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* mkdtemp */
#endif
#include <stdint.h>
#include <stdlib.h>

#include "mesh.h"
#include "mesh_io.h"
#include "mesh_ply_labels.h"
#include "test.h"
#include "scratch.h"

/* A tetrahedron: 4 vertices, 4 faces */
static mesh_t *tetrahedron(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t f[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return mesh_from_arrays(v, 4, f, 4, NULL);
}

static const int32_t regions[4] = {1, 2, 2, -7};

static mesh_t *labelled(void) {
  mesh_t *m = tetrahedron();
  mesh_label_name_t names[] = {{1, "head"}, {2, "left neck"}, {-7, "100%"}};
  CHECK(mesh_set_labels(m, "regions", regions, names, 3, NULL) == 0);
  CHECK(mesh_set_labels(m, "side", (const int32_t[]){0, 0, 1, 1}, NULL, 0, NULL) == 0);
  return m;
}

static mesh_t *load(const char *path) {
  char err[BL_ERRLEN] = "";
  mesh_t *m = mesh_load(path, NULL, err);
  if (!m) fprintf(stderr, "  %s\n", err);
  return m;
}

/* mesh_load of path fails with a message that contains problem */
static void check_load_fails_with(const char *path, const char *problem) {
  char err[BL_ERRLEN] = "";
  mesh_t *m = mesh_load(path, NULL, err);
  CHECK(m == NULL);
  mesh_free(m);
  CHECK_CONTAINS(err, problem);
}

static void check_same_labels(const mesh_t *a, const mesh_t *b) {
  CHECK(a && b && a->nlabels == b->nlabels);
  if (!a || !b) return;
  for (size_t i = 0; i < a->nlabels; i++) {
    const mesh_labels_t *x = &a->labels[i], *y = mesh_get_labels(b, x->name);
    CHECK(y != NULL);
    if (!y) continue;
    CHECK(memcmp(x->values, y->values, a->nvertices * sizeof *x->values) == 0);
    CHECK(x->nnames == y->nnames);
    for (size_t k = 0; k < x->nnames && k < y->nnames; k++)
      CHECK(x->names[k].value == y->names[k].value && strcmp(x->names[k].name, y->names[k].name) == 0);
  }
}

static void roundTrip(int binary) {
  mesh_t *m = labelled();
  mesh_save_options_t o = {.binary = binary};
  char err[BL_ERRLEN];
  const char *path = at(binary ? "labels-binary.ply" : "labels-ascii.ply");
  CHECK(mesh_save(m, path, &o, err) == 0);
  size_t n;
  char *text = slurp(path, &n);
  CHECK_CONTAINS(text, "property int regions\nproperty int side\n");
  /* the names in the header, the space and the '%' escaped, ascending by value */
  CHECK_CONTAINS(text, "\ncomment bonelab labels regions -7 100%25 1 head 2 left%20neck\nelement vertex 4\n");
  if (!binary) CHECK_CONTAINS(text, "end_header\n0 0 0 1 0\n1 0 0 2 0\n0 1 0 2 1\n0 0 1 -7 1\n");
  free(text);
  mesh_t *back = load(path);
  check_same_labels(m, back);
  mesh_free(back);
  mesh_free(m);
}

static void asciiRoundTripKeepsValuesAndNames(void) { roundTrip(0); }
static void binaryRoundTripKeepsValuesAndNames(void) { roundTrip(1); }

static void labelsAsColoursOnRequest(void) {
  mesh_t *m = labelled();
  mesh_save_options_t o = {.binary = 0, .labels = "regions", .colors = 1};
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("colours.ply"), &o, err) == 0);
  size_t n;
  char *text = slurp(at("colours.ply"), &n);
  /* label 1 is orange, 2 sky blue, -7 ((-8 mod 7) = 6) reddish purple, after the coordinates */
  CHECK_CONTAINS(text, "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int regions\n");
  CHECK_CONTAINS(text, "end_header\n0 0 0 230 159 0 1 0\n1 0 0 86 180 233 2 0\n");
  CHECK_CONTAINS(text, "0 0 1 204 121 167 -7 1\n");
  free(text);
  mesh_t *back = load(at("colours.ply"));
  check_same_labels(m, back); /* the colours are not a label set */
  mesh_free(back);
  o.colors = 0;
  CHECK(mesh_save(m, at("plain.ply"), &o, err) == 0);
  text = slurp(at("plain.ply"), &n);
  CHECK(text && !strstr(text, "red"));
  free(text);
  mesh_free(m);
}

static void labelsBesideAField(void) {
  mesh_t *m = labelled();
  CHECK(mesh_set_field(m, "deviation", (const double[]){0.5, 1, 1.5, 2}, NULL) == 0);
  mesh_save_options_t o = {.binary = 1, .field = "deviation"};
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("field.ply"), &o, err) == 0);
  size_t n;
  char *text = slurp(at("field.ply"), &n);
  CHECK_CONTAINS(text, "property float deviation\nproperty int regions\nproperty int side\n");
  free(text);
  mesh_t *back = load(at("field.ply"));
  check_same_labels(m, back);
  CHECK(back && back->nfields == 0); /* fields are not read back (as before) */
  mesh_free(back);
  mesh_free(m);
}

static void otherProgramsIntegerPropertiesAreLabelSets(void) {
  /* uchar, short: label sets; uint beyond int32: not; float: not; colours: not */
  const char *ply = "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\n"
                    "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                    "property uchar green\nproperty uchar blue\nproperty uchar quality\nproperty short part\n"
                    "property uint big\nproperty float confidence\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n"
                    "0 0 0 255 0 0 200 -3 1 0.5\n1 0 0 0 255 0 7 4 3000000000 0.25\n0 1 0 0 0 255 0 -32768 2 1\n"
                    "3 0 1 2\n";
  mesh_t *m = load(write_file("foreign.ply", ply, strlen(ply)));
  CHECK(m && m->nlabels == 2);
  if (!m) return;
  const mesh_labels_t *q = mesh_get_labels(m, "quality"), *p = mesh_get_labels(m, "part");
  CHECK(q && q->values[0] == 200 && q->values[1] == 7 && q->values[2] == 0 && q->nnames == 0);
  CHECK(p && p->values[0] == -3 && p->values[1] == 4 && p->values[2] == -32768);
  CHECK(mesh_get_labels(m, "big") == NULL && mesh_get_labels(m, "red") == NULL);
  CHECK(mesh_get_labels(m, "confidence") == NULL);
  CHECK(m->vertices[3] == 1 && m->vertices[7] == 1); /* the coordinates as before */
  mesh_free(m);
}

/* A binary PLY of 3 vertices (x y z, then an int "part") and one face, in either byte order. */
static size_t binary_ply(unsigned char *buf, int big_endian, const int32_t part[3]) {
  char header[300];
  snprintf(header, sizeof header,
           "ply\nformat binary_%s_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nproperty int part\nelement face 1\nproperty list uchar int vertex_indices\n"
           "end_header\n",
           big_endian ? "big" : "little");
  size_t n = strlen(header);
  memcpy(buf, header, n);
  const float xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  uint32_t words[13];
  size_t k = 0;
  for (int i = 0; i < 3; i++) {
    for (int c = 0; c < 3; c++) memcpy(&words[k++], &xyz[i][c], 4);
    memcpy(&words[k++], &part[i], 4);
  }
  for (size_t w = 0; w < k; w++)
    for (int b = 0; b < 4; b++) buf[n++] = (unsigned char)(words[w] >> (8 * (big_endian ? 3 - b : b)));
  buf[n++] = 3;
  for (uint32_t v = 0; v < 3; v++)
    for (int b = 0; b < 4; b++) buf[n++] = (unsigned char)(v >> (8 * (big_endian ? 3 - b : b)));
  return n;
}

static void binaryLabelsInEitherByteOrder(void) {
  const int32_t part[3] = {-2, 70000, 5};
  unsigned char buf[512];
  for (int big = 0; big <= 1; big++) {
    size_t n = binary_ply(buf, big, part);
    mesh_t *m = load(write_file(big ? "big-endian.ply" : "little-endian.ply", buf, n));
    const mesh_labels_t *p = m ? mesh_get_labels(m, "part") : NULL;
    CHECK(p && p->values[0] == -2 && p->values[1] == 70000 && p->values[2] == 5);
    CHECK(m && m->nlabels == 1 && m->vertices[3] == 1);
    mesh_free(m);
  }
}

static const char *with_comment(const char *name, const char *comment) {
  static char ply[1024];
  snprintf(ply, sizeof ply,
           "ply\nformat ascii 1.0\n%s\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nproperty int regions\nelement face 1\nproperty list uchar int vertex_indices\n"
           "end_header\n0 0 0 1\n1 0 0 2\n0 1 0 2\n3 0 1 2\n",
           comment);
  return write_file(name, ply, strlen(ply));
}

static void commentsOfOtherSetsAndProgramsAreIgnored(void) {
  mesh_t *m = load(with_comment("other.ply", "comment bonelab labels side 1 left\ncomment bonelab says hello"));
  const mesh_labels_t *l = m ? mesh_get_labels(m, "regions") : NULL;
  CHECK(l && l->nnames == 0 && l->values[1] == 2);
  mesh_free(m);
  m = load(with_comment("names.ply", "comment bonelab labels regions 2 neck 1 %68ead"));
  l = m ? mesh_get_labels(m, "regions") : NULL;
  CHECK(l && l->nnames == 2 && strcmp(mesh_label_name(l, 1), "head") == 0);
  mesh_free(m);
}

static void brokenCommentsFailTheLoad(void) {
  check_load_fails_with(with_comment("odd.ply", "comment bonelab labels regions 1"),
                   "PLY comment 'bonelab labels regions 1' is not understood (bonelab labels <set> <value> <name> ...)");
  check_load_fails_with(with_comment("nan.ply", "comment bonelab labels regions one head"),
                   "PLY comment 'bonelab labels regions one head' is not understood");
  check_load_fails_with(with_comment("escape.ply", "comment bonelab labels regions 1 he%2"), "is not understood");
  check_load_fails_with(with_comment("nul.ply", "comment bonelab labels regions 1 he%00ad"), "is not understood");
  check_load_fails_with(with_comment("huge.ply", "comment bonelab labels regions 4294967296 head"), "is not understood");
  check_load_fails_with(with_comment("twice.ply", "comment bonelab labels regions 1 head 1 neck"),
                   "label set 'regions': label 1 has two names ('head' and 'neck')");
  check_load_fails_with(with_comment("shared.ply", "comment bonelab labels regions 1 head 2 head"),
                   "label set 'regions': the name 'head' is given to labels 1 and 2");
}

static void saveRefusesWhatCannotBeAPlyProperty(void) {
  mesh_t *m = tetrahedron();
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "red", regions, NULL, 0, NULL) == 0);
  CHECK(mesh_save(m, at("red.ply"), NULL, err) == -1);
  CHECK_CONTAINS(err, "': label set 'red' cannot be a PLY vertex property (a PLY reader takes that name for a "
                      "coordinate, a normal or a colour)");
  CHECK(mesh_save(m, at("red.vtp"), NULL, err) == 0); /* VTP names anything */
  mesh_clear_labels(m);
  CHECK(mesh_set_labels(m, "deviation", regions, NULL, 0, NULL) == 0);
  CHECK(mesh_set_field(m, "deviation", (const double[]){1, 2, 3, 4}, NULL) == 0);
  mesh_save_options_t o = {.binary = 1, .field = "deviation"};
  CHECK(mesh_save(m, at("clash.ply"), &o, err) == -1);
  CHECK_CONTAINS(err, "': label set 'deviation' has the name of the field saved with it");
  mesh_free(m);
}

static void saveOptionErrors(void) {
  mesh_t *m = labelled();
  char err[BL_ERRLEN];
  mesh_save_options_t o = {.binary = 1, .labels = "nothing"};
  CHECK(mesh_save(m, at("x.ply"), &o, err) == -1);
  CHECK_CONTAINS(err, "': no label set 'nothing' on this mesh");
  o.labels = "regions";
  CHECK(mesh_save(m, at("x.off"), &o, err) == -1);
  CHECK_CONTAINS(err, "': labels can only be saved to PLY or VTP, not off");
  CHECK(mesh_set_field(m, "deviation", (const double[]){1, 2, 3, 4}, NULL) == 0);
  o.field = "deviation";
  CHECK(mesh_save(m, at("x.ply"), &o, err) == -1);
  CHECK_CONTAINS(err, "': a field and labels cannot both be shown");
  o.field = NULL, o.labels = NULL, o.colors = 1;
  CHECK(mesh_save(m, at("x.ply"), &o, err) == -1);
  CHECK_CONTAINS(err, "': colours need a label set to show (option labels)");
  CHECK(mesh_save(m, at("x.stl"), NULL, err) == 0); /* label sets are not written to other formats */
  mesh_free(m);
}

static void namesTooLongForAHeaderAreRefused(void) {
  mesh_t *m = tetrahedron();
  enum { N = 700 };
  static char text[N][100];
  mesh_label_name_t names[N];
  for (int i = 0; i < N; i++) {
    snprintf(text[i], sizeof text[i], "%090d", i);
    names[i].value = i, names[i].name = text[i];
  }
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "regions", regions, names, N, err) == 0);
  CHECK(mesh_save(m, at("long.ply"), NULL, err) == -1);
  CHECK_CONTAINS(err, "': the names of the label sets take 66");
  CHECK_CONTAINS(err, "bytes, more than a PLY header here may (60000)");
  CHECK(mesh_set_labels(m, "regions", regions, names, N / 2, err) == 0); /* half: fine, and read back */
  CHECK(mesh_save(m, at("half.ply"), NULL, err) == 0);
  mesh_t *back = load(at("half.ply"));
  check_same_labels(m, back);
  mesh_free(back);
  mesh_free(m);
}

static void commentsOfUnnamedSetsAreEmpty(void) {
  mesh_t *m = tetrahedron();
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "side", regions, NULL, 0, NULL) == 0);
  char *c = ply_labels_comments(m, err);
  CHECK(c && strcmp(c, "") == 0);
  free(c);
  mesh_free(m);
}

int main(void) {
  if (scratch_open("bonelab-ply-labels") != 0) return 1;
  RUN(asciiRoundTripKeepsValuesAndNames);
  RUN(binaryRoundTripKeepsValuesAndNames);
  RUN(labelsAsColoursOnRequest);
  RUN(labelsBesideAField);
  RUN(otherProgramsIntegerPropertiesAreLabelSets);
  RUN(binaryLabelsInEitherByteOrder);
  RUN(commentsOfOtherSetsAndProgramsAreIgnored);
  RUN(brokenCommentsFailTheLoad);
  RUN(saveRefusesWhatCannotBeAPlyProperty);
  RUN(saveOptionErrors);
  RUN(namesTooLongForAHeaderAreRefused);
  RUN(commentsOfUnnamedSetsAreEmpty);
  scratch_close();
  return TEST_SUMMARY();
}
