/* test_mesh_stl: the binary STL reader (its corners welded into shared vertices, block after block, and a
 * file cut short refused), and the weld that merges bit-identical vertices (-0 with +0, nothing nearer). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_primitives.h"
#include "mesh_stl.h"
#include "test.h"

/* The 50-byte records of m's triangles (zero normals and attributes), as a binary STL's body. */
static unsigned char *stl_records(const mesh_t *m, size_t *n) {
  *n = 50 * m->nfaces;
  unsigned char *buf = calloc(*n, 1);
  for (size_t f = 0; f < m->nfaces; f++)
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++) {
        float x = (float)m->vertices[3 * (size_t)m->faces[3 * f + k] + d];
        uint32_t u;
        memcpy(&u, &x, sizeof u);
        unsigned char *p = buf + 50 * f + 12 + 12 * k + 4 * d;
        for (int i = 0; i < 4; i++) p[i] = (unsigned char)(u >> (8 * i));
      }
  return buf;
}

static mesh_t *read_records(unsigned char *buf, size_t n, uint32_t nfaces, char err[BL_ERRLEN]) {
  FILE *f = fmemopen(buf, n, "rb");
  mesh_t *m = stl_read_binary(f, nfaces, err);
  fclose(f);
  return m;
}

/* A sphere of 5120 triangles (more than one block of 4096) comes back with its 2562 shared vertices, at
 * their float positions, in the same triangles. */
static void binaryCornersAreWeldedAcrossBlocks(void) {
  mesh_t *s = mesh_icosphere(3, 4);
  size_t n;
  unsigned char *buf = stl_records(s, &n);
  char err[BL_ERRLEN];
  mesh_t *m = read_records(buf, n, (uint32_t)s->nfaces, err);
  CHECK(m != NULL);
  if (m) {
    CHECK(m->nfaces == 5120 && s->nfaces == 5120);
    CHECK(m->nvertices == s->nvertices);
    double worst = 0;
    for (size_t i = 0; i < 3 * m->nfaces; i++)
      for (int d = 0; d < 3; d++) {
        double a = m->vertices[3 * (size_t)m->faces[i] + d], b = (float)s->vertices[3 * (size_t)s->faces[i] + d];
        worst = fmax(worst, fabs(a - b));
      }
    CHECK(worst == 0);
  }
  mesh_free(m);
  free(buf);
  mesh_free(s);
}

/* Corners that share no position stay apart, however many (the weld's table grows). */
static void binarySoupKeepsEveryCorner(void) {
  mesh_t *s = mesh_new(3 * 3000, 3000);
  for (size_t i = 0; i < 3 * 3000; i++) {
    s->vertices[3 * i] = (double)i, s->vertices[3 * i + 1] = 0.5 * (double)(i % 3), s->vertices[3 * i + 2] = 1;
    s->faces[i] = (uint32_t)i;
  }
  size_t n;
  unsigned char *buf = stl_records(s, &n);
  char err[BL_ERRLEN];
  mesh_t *m = read_records(buf, n, 3000, err);
  CHECK(m && m->nvertices == 9000 && m->nfaces == 3000);
  if (m) CHECK(m->faces[8999] == 8999 && m->vertices[3 * 8999] == 8999);
  mesh_free(m);
  free(buf);
  mesh_free(s);
}

static void binaryCutShortIsRefused(void) {
  mesh_t *s = mesh_box(1, 2, 3);
  size_t n;
  unsigned char *buf = stl_records(s, &n);
  char err[BL_ERRLEN] = "";
  CHECK(read_records(buf, n - 10, 12, err) == NULL);
  CHECK_CONTAINS(err, "file ended after 11 of 12 triangles");
  CHECK(read_records(buf, n, 13, err) == NULL);
  CHECK_CONTAINS(err, "file ended after 12 of 13 triangles");
  mesh_t *none = read_records(buf, n, 0, err);
  CHECK(none && none->nvertices == 0 && none->nfaces == 0);
  mesh_free(none);
  free(buf);
  mesh_free(s);
}

/* Two triangles of a square as an STL gives them (6 corners) become 4 vertices, first occurrences first;
 * -0 is +0; a vertex 1e-12 away is another vertex; fields go when the count changes. */
static void weldMergesBitIdenticalVerticesOnly(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -0.0, 0, 0, 1, 1, 0, 0, 1 + 1e-12, 0};
  const uint32_t f[] = {0, 1, 2, 3, 4, 5};
  mesh_t *m = mesh_from_arrays(v, 6, f, 2, NULL);
  double field[6] = {1, 2, 3, 4, 5, 6};
  CHECK(mesh_set_field(m, "deviation", field, NULL) == 0);
  uint64_t version = m->version;
  CHECK(mesh_weld(m) == 0);
  CHECK(m->nvertices == 4);
  const uint32_t want[6] = {0, 1, 2, 0, 2, 3};
  CHECK(memcmp(m->faces, want, sizeof want) == 0);
  CHECK(m->vertices[9] == 0 && m->vertices[10] == 1 + 1e-12);
  CHECK(m->nfields == 0);
  CHECK(m->version > version);
  /* nothing to merge: nothing changes, fields stay */
  double kept[4] = {1, 2, 3, 4};
  CHECK(mesh_set_field(m, "deviation", kept, NULL) == 0);
  version = m->version;
  CHECK(mesh_weld(m) == 0);
  CHECK(m->nvertices == 4 && m->nfields == 1 && m->version == version);
  mesh_free(m);
}

int main(void) {
  RUN(binaryCornersAreWeldedAcrossBlocks);
  RUN(binarySoupKeepsEveryCorner);
  RUN(binaryCutShortIsRefused);
  RUN(weldMergesBitIdenticalVerticesOnly);
  return TEST_SUMMARY();
}
