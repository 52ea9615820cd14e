/* test_mesh_blm: the .blm file, byte by byte, written and read back exactly, and every kind of bad file
 * with its message, through mesh_save and mesh_load as a user reaches it. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* mkdtemp */
#endif
#include <stdint.h>
#include <stdlib.h>

#include "mesh.h"
#include "mesh_blm.h"
#include "mesh_io.h"
#include "test.h"
#include "scratch.h"

/* Two triangles with coordinates that need every bit of a double. */
static mesh_t *two_triangles(void) {
  const double v[] = {0.1, 0.2, 0.3, 1.0 / 3, -0.0, 1e-300, 2, 3, 4, -5.5, 6.25, 7};
  const uint32_t f[] = {0, 1, 2, 0, 2, 3};
  return mesh_from_arrays(v, 4, f, 2, NULL);
}

/* The bytes of a .blm file: header, then n doubles and k uint32 given as their values. */
static size_t blm_bytes(unsigned char *buf, const char *magic, uint64_t nv, uint64_t nf, const double *v,
                        size_t n, const uint32_t *f, size_t k) {
  size_t at = 0;
  memcpy(buf, magic, 8);
  at += 8;
  for (int b = 0; b < 8; b++) buf[at++] = (unsigned char)(nv >> (8 * b));
  for (int b = 0; b < 8; b++) buf[at++] = (unsigned char)(nf >> (8 * b));
  for (size_t i = 0; i < n; i++) {
    uint64_t u;
    memcpy(&u, &v[i], 8);
    for (int b = 0; b < 8; b++) buf[at++] = (unsigned char)(u >> (8 * b));
  }
  for (size_t i = 0; i < k; i++)
    for (int b = 0; b < 4; b++) buf[at++] = (unsigned char)(f[i] >> (8 * b));
  return at;
}

static const double tri_v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
static const uint32_t tri_f[3] = {0, 1, 2};

static void fileIsTheDocumentedBytes(void) {
  mesh_t *m = two_triangles();
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("m.blm"), NULL, err) == 0);
  size_t n;
  unsigned char *file = (unsigned char *)slurp(at("m.blm"), &n);
  unsigned char expected[256];
  size_t want = blm_bytes(expected, "BLMESH1\n", 4, 2, m->vertices, 12, m->faces, 6);
  CHECK(want == 24 + 24 * 4 + 12 * 2 && n == want);
  CHECK(file && n == want && memcmp(file, expected, n) == 0);
  free(file);
  mesh_free(m);
}

static void roundTripIsExact(void) {
  mesh_t *m = two_triangles();
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "regions", (const int32_t[]){1, 1, 2, 2}, NULL, 0, err) == 0);
  CHECK(mesh_save(m, at("exact.BLM"), NULL, err) == 0); /* the extension in any case */
  mesh_t *back = mesh_load(at("exact.BLM"), NULL, err);
  CHECK(back && back->nvertices == 4 && back->nfaces == 2);
  if (back) {
    CHECK(memcmp(back->vertices, m->vertices, 12 * sizeof(double)) == 0); /* -0.0 and 1e-300 too */
    CHECK(memcmp(back->faces, m->faces, 6 * sizeof(uint32_t)) == 0);
    CHECK(back->nlabels == 0); /* not stored */
  }
  mesh_free(back);
  mesh_load_options_t cm = {.scale = 10};
  back = mesh_load(at("exact.BLM"), &cm, err);
  CHECK(back && back->vertices[9] == -55);
  mesh_free(back);
  mesh_free(m);
}

static void anyNameWhenAsked(void) {
  mesh_t *m = two_triangles();
  char err[BL_ERRLEN];
  mesh_save_options_t o = {.binary = 1, .blm = 1};
  CHECK(mesh_save(m, at("cache.bin"), &o, err) == 0);
  check_load_fails(at("cache.bin"), "unknown extension '.bin' (known: stl, ply, obj, off)");
  mesh_load_options_t l = {.scale = 1, .blm = 1};
  mesh_t *back = mesh_load(at("cache.bin"), &l, err);
  CHECK(back && memcmp(back->vertices, m->vertices, 12 * sizeof(double)) == 0);
  mesh_free(back);
  back = mesh_load(write_text("f.txt", "hello"), &l, err);
  CHECK(back == NULL);
  CHECK_CONTAINS(err, "f.txt': not a bonelab cache mesh (it does not start with 'BLMESH1')");
  mesh_free(m);
}

static void wrongMagicAndGarbage(void) {
  unsigned char buf[256];
  size_t n = blm_bytes(buf, "BLMESH2\n", 3, 1, tri_v, 9, tri_f, 3);
  check_load_fails(write_file("magic.blm", buf, n), "not a bonelab cache mesh (it does not start with 'BLMESH1')");
  check_load_fails(write_text("garbage.blm", "solid x\nfacet normal 0 0 1\n"),
                   "not a bonelab cache mesh (it does not start with 'BLMESH1')");
  check_load_fails(write_text("short.blm", "BLM"), "not a bonelab cache mesh (it does not start with 'BLMESH1')");
  check_load_fails(write_text("empty.blm", ""), "empty file");
}

static void truncatedFiles(void) {
  unsigned char buf[256];
  size_t n = blm_bytes(buf, "BLMESH1\n", 3, 1, tri_v, 9, tri_f, 3);
  CHECK(n == 108);
  check_load_fails(write_file("header.blm", buf, 20), "truncated bonelab cache mesh (24 bytes expected, 20 found)");
  check_load_fails(write_file("cut.blm", buf, n - 1), "truncated bonelab cache mesh (108 bytes expected, 107 found)");
  unsigned char longer[300];
  memcpy(longer, buf, n);
  longer[n] = 0;
  check_load_fails(write_file("long.blm", longer, n + 1),
                   "bonelab cache mesh of 3 vertices and 1 faces should be 108 bytes, but it is 109");
}

static void hugeDeclaredCounts(void) {
  unsigned char buf[256];
  size_t n = blm_bytes(buf, "BLMESH1\n", UINT64_MAX, 1, tri_v, 9, tri_f, 3);
  check_load_fails(write_file("huge-v.blm", buf, n),
                   "bonelab cache mesh declares 18446744073709551615 vertices, more than 108 bytes can hold");
  n = blm_bytes(buf, "BLMESH1\n", 3, (uint64_t)1 << 62, tri_v, 9, tri_f, 3);
  check_load_fails(write_file("huge-f.blm", buf, n),
                   "bonelab cache mesh declares 4611686018427387904 faces, more than 108 bytes can hold");
  /* each count alone fits, together they do not: 24 + 24 * 3 + 12 * 3 > 108 */
  n = blm_bytes(buf, "BLMESH1\n", 3, 3, tri_v, 9, tri_f, 3);
  check_load_fails(write_file("both.blm", buf, n), "truncated bonelab cache mesh (132 bytes expected, 108 found)");
}

static void contentIsCheckedAsEveryFormat(void) {
  unsigned char buf[256];
  double nan_v[9] = {0, 0, 0, 1, NAN, 0, 0, 1, 0};
  size_t n = blm_bytes(buf, "BLMESH1\n", 3, 1, nan_v, 9, tri_f, 3);
  check_load_fails(write_file("nan.blm", buf, n), "vertex 2 has a non-finite coordinate (nan)");
  const uint32_t out[3] = {0, 1, 3};
  n = blm_bytes(buf, "BLMESH1\n", 3, 1, tri_v, 9, out, 3);
  check_load_fails(write_file("range.blm", buf, n), "face 1 refers to vertex 4, but there are 3 vertices");
  n = blm_bytes(buf, "BLMESH1\n", 3, 0, tri_v, 9, NULL, 0);
  check_load_fails(write_file("nofaces.blm", buf, n), "no faces");
}

static void readerAloneReportsWithoutAName(void) {
  unsigned char buf[256];
  size_t n = blm_bytes(buf, "BLMESH1\n", 3, 1, tri_v, 9, tri_f, 3);
  FILE *f = fopen(write_file("alone.blm", buf, n), "rb");
  char problem[BL_ERRLEN];
  mesh_t *m = mesh_blm_read(f, n, problem);
  CHECK(m && m->nvertices == 3 && m->faces[2] == 2 && m->vertices[3] == 1);
  mesh_free(m);
  rewind(f);
  CHECK(mesh_blm_read(f, n + 8, problem) == NULL); /* a size the file does not have */
  CHECK_CONTAINS(problem, "should be 108 bytes, but it is 116");
  fclose(f);
}

int main(void) {
  if (scratch_open("bonelab-blm") != 0) return 1;
  RUN(fileIsTheDocumentedBytes);
  RUN(roundTripIsExact);
  RUN(anyNameWhenAsked);
  RUN(wrongMagicAndGarbage);
  RUN(truncatedFiles);
  RUN(hugeDeclaredCounts);
  RUN(contentIsCheckedAsEveryFormat);
  RUN(readerAloneReportsWithoutAName);
  scratch_close();
  return TEST_SUMMARY();
}
