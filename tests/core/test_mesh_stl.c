/* test_mesh_stl: the binary STL reader (its corners welded into shared vertices, block after block, and a
 * file cut short refused), the ASCII STL reader (what it builds from valid text, and how it names what it
 * refuses: the line and the words), and the weld that merges bit-identical vertices (-0 with +0, nothing
 * nearer). */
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

static char problem[BL_ERRLEN];

static mesh_t *read_text(const char *text) {
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  problem[0] = '\0';
  mesh_t *m = f ? stl_read_ascii(f, strlen(text), problem) : NULL;
  if (f) fclose(f);
  return m;
}

static void check_refused(const char *text, const char *expected) {
  mesh_t *m = read_text(text);
  CHECK(m == NULL);
  CHECK(strcmp(problem, expected) == 0);
  if (strcmp(problem, expected) != 0) fprintf(stderr, "  got      %s\n  expected %s\n", problem, expected);
  mesh_free(m);
}

#define FACET(a, b, c) "facet normal 0 0 1\n outer loop\n  vertex " a "\n  vertex " b "\n  vertex " c \
                       "\n endloop\nendfacet\n"

static void asciiVerticesComeInTheOrderOfFirstOccurrence(void) {
  mesh_t *m = read_text("solid t\n" FACET("0 0 0", "1 0 0", "0 1 0") FACET("1 0 0", "1 1 0", "0 1 0")
                        "endsolid t\n");
  CHECK(m && m->nvertices == 4 && m->nfaces == 2);
  if (!m) return;
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  const uint32_t f[] = {0, 1, 2, 1, 3, 2};
  CHECK(memcmp(m->vertices, v, sizeof v) == 0);
  CHECK(memcmp(m->faces, f, sizeof f) == 0);
  mesh_free(m);
}

static void asciiCoordinatesAreFloats(void) {
  mesh_t *m = read_text("solid t\n" FACET("0.1 -2.5e-3 1E2", "1 0 0", "0 1 0") "endsolid t\n");
  CHECK(m != NULL);
  if (!m) return;
  CHECK(m->vertices[0] == (double)0.1f && m->vertices[1] == (double)-2.5e-3f && m->vertices[2] == 100);
  mesh_free(m);
}

static void asciiMinusZeroIsWeldedWithZero(void) {
  mesh_t *m = read_text("solid t\n" FACET("0 0 0", "1 0 0", "0 1 0") FACET("-0 0 0", "0 1 0", "0 0 1")
                        "endsolid t\n");
  CHECK(m && m->nvertices == 4);
  mesh_free(m);
}

static void asciiAcceptsCaseIndentationCrlfAndSeveralSolids(void) {
  mesh_t *m = read_text("SOLID one\r\n\r\n\tFACET NORMAL 0 0 1\r\n OUTER LOOP\r\nVERTEX 0 0 0\r\nVertex 1 0 0\r\n"
                        "vertex 0 1 0\r\nENDLOOP\r\nEndFacet\r\nENDSOLID one\r\n"
                        "solid two\n" FACET("0 0 1", "1 0 1", "0 1 1") "endsolid\n\n");
  CHECK(m && m->nvertices == 6 && m->nfaces == 2);
  mesh_free(m);
}

static void asciiNormalMayBeAnyNumbers(void) {
  mesh_t *m = read_text("solid t\nfacet normal nan -nan inf\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
                        "  vertex 0 1 0\n endloop\nendfacet\nendsolid\n");
  CHECK(m && m->nfaces == 1);
  mesh_free(m);
  check_refused("solid t\nfacet normal 0 0\n outer loop\n", "line 2: a facet normal needs 3 numbers ('facet normal 0 0')");
  check_refused("solid t\nfacet normal 0 0 x\n", "line 2: a facet normal needs 3 numbers ('facet normal 0 0 x')");
}

/* like binary STL: a facet whose corners coincide is kept, for mesh_check to report */
static void asciiDegenerateFacetIsKept(void) {
  mesh_t *m = read_text("solid t\n" FACET("0 0 0", "0 0 0", "0 1 0") "endsolid\n");
  CHECK(m && m->nvertices == 2 && m->nfaces == 1);
  mesh_free(m);
}

static void asciiEmptySolidHasNoFaces(void) {
  mesh_t *m = read_text("solid empty\nendsolid empty\n");
  CHECK(m && m->nvertices == 0 && m->nfaces == 0);
  mesh_free(m);
}

/* issue 16: these loaded with uninitialised coordinates through OpenMesh's reader */
static void asciiCoordinateMustBeAFiniteNumber(void) {
  check_refused("solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                "endloop\nendfacet\nendsolid x\n",
                "line 4: vertex coordinate is not a finite number ('nan')");
  check_refused("solid x\n" FACET("0 0 0", "1 -inf 0", "0 1 0"), "line 5: vertex coordinate is not a finite number ('-inf')");
  check_refused("solid x\n" FACET("0 0 0", "1 0 0", "0 1 1e999"), "line 6: vertex coordinate is too large for a float ('1e999')");
  check_refused("solid x\n" FACET("1e39 0 0", "1 0 0", "0 1 0"), "line 4: vertex coordinate is too large for a float ('1e39')");
  check_refused("solid x\n" FACET("0 0 abc", "1 0 0", "0 1 0"), "line 4: vertex coordinate is not a number ('abc')");
  check_refused("solid x\n" FACET("0x1p3 0 0", "1 0 0", "0 1 0"), "line 4: vertex coordinate is not a number ('0x1p3')");
}

static void asciiVertexNeedsThreeNumbers(void) {
  check_refused("solid x\n" FACET("1 0", "1 0 0", "0 1 0"), "line 4: a vertex needs 3 numbers, not 2 ('vertex 1 0')");
  check_refused("solid x\n" FACET("1 0 0 1", "1 0 0", "0 1 0"),
                "line 4: a vertex needs 3 numbers, not 4 ('vertex 1 0 0 1')");
}

static void asciiFacetsAreTriangles(void) {
  check_refused("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
                "line 6: a facet of 2 vertices (STL facets are triangles)");
  check_refused("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                "vertex 1 1 0\nendloop\n",
                "line 7: a facet of more than 3 vertices (STL facets are triangles)");
}

static void asciiKeywordsInTheirPlace(void) {
  check_refused("solid x\nfacet normal 0 0 1\nvertex 0 0 0\n", "line 3: expected 'outer loop', found 'vertex 0 0 0'");
  check_refused("solid x\nfacet normal 0 0 1\nouter\n", "line 3: expected 'outer loop', found 'outer'");
  check_refused("solid x\nfacet normal 0 0 1\nouter loop\nendfacet\n", "line 4: expected 'vertex', found 'endfacet'");
  check_refused("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendfacet\n",
                "line 7: expected 'endloop', found 'endfacet'");
  check_refused("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                "endsolid\n",
                "line 8: expected 'endfacet', found 'endsolid'");
  check_refused("solid x\nvertex 0 0 0\n", "line 2: expected 'facet normal' or 'endsolid', found 'vertex 0 0 0'");
  check_refused("solid x\nendsolid x\njunk after the end of a solid\n",
                "line 3: expected 'solid', found 'junk after the end of a solid'");
  check_refused("solidx\nendsolid\n", "line 1: expected 'solid', found 'solidx'");
}

static void asciiLongLinesAreCutInMessages(void) {
  check_refused("solid x\nfacet normal 0 0 1\nouter loop and a great deal more that nobody needs to read\n",
                "line 3: expected 'outer loop', found 'outer loop and a great deal more that no'");
}

static void asciiFileCutShort(void) {
  check_refused("solid x\n" FACET("0 0 0", "1 0 0", "0 1 0"), "the file ends before 'endsolid'");
  check_refused("solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0",
                "line 5: a vertex needs 3 numbers, not 2 ('vertex 1 0')");
  check_refused("solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n",
                "the file ends inside a facet (line 4)");
}

static void asciiNulByteIsNotText(void) {
  static const char text[] = "solid x\nfacet normal 0 0 1\nouter\0loop\n";
  FILE *f = fmemopen((void *)text, sizeof text - 1, "r");
  mesh_t *m = stl_read_ascii(f, sizeof text - 1, problem);
  fclose(f);
  CHECK(m == NULL);
  CHECK(strcmp(problem, "line 3 holds a NUL byte: not a text file") == 0);
}

int main(void) {
  RUN(binaryCornersAreWeldedAcrossBlocks);
  RUN(binarySoupKeepsEveryCorner);
  RUN(binaryCutShortIsRefused);
  RUN(weldMergesBitIdenticalVerticesOnly);
  RUN(asciiVerticesComeInTheOrderOfFirstOccurrence);
  RUN(asciiCoordinatesAreFloats);
  RUN(asciiMinusZeroIsWeldedWithZero);
  RUN(asciiAcceptsCaseIndentationCrlfAndSeveralSolids);
  RUN(asciiNormalMayBeAnyNumbers);
  RUN(asciiDegenerateFacetIsKept);
  RUN(asciiEmptySolidHasNoFaces);
  RUN(asciiCoordinateMustBeAFiniteNumber);
  RUN(asciiVertexNeedsThreeNumbers);
  RUN(asciiFacetsAreTriangles);
  RUN(asciiKeywordsInTheirPlace);
  RUN(asciiLongLinesAreCutInMessages);
  RUN(asciiFileCutShort);
  RUN(asciiNulByteIsNotText);
  return TEST_SUMMARY();
}
