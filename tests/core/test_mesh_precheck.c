/* test_mesh_precheck: what precheck_ply keeps on the way for the label sets: the integer vertex properties
 * (also beside list properties, read item by item) and the header's comments. The checks themselves are
 * tested through mesh_load in test_mesh_io. */
#include <stdint.h>
#include <stdlib.h>

#include "mesh_precheck.h"
#include "test.h"

/* Runs precheck_ply on the bytes of a file held in memory. */
static int precheck(const void *bytes, size_t n, ply_extras_t *x, char *problem) {
  FILE *f = tmpfile();
  if (!f) return -2;
  fwrite(bytes, 1, n, f);
  rewind(f);
  char head[4096];
  size_t nhead = fread(head, 1, sizeof head - 1, f);
  head[nhead] = '\0';
  int status = precheck_ply(f, head, nhead, n, x, problem);
  fclose(f);
  return status;
}

static void plyKeepsIntegerVertexPropertiesBesideLists(void) {
  /* big endian, a list property on the vertices: each vertex read property by property */
  const char header[] = "ply\nformat binary_big_endian 1.0\ncomment  bonelab labels part 5 five \r\n"
                        "element vertex 2\nproperty float x\nproperty list uchar ushort tags\n"
                        "property short part\nproperty uint big\nproperty double w\nend_header\n";
  unsigned char buf[256];
  size_t n = sizeof header - 1;
  memcpy(buf, header, n);
  const unsigned char v0[] = {0, 0, 0, 0, /* x */ 2, 0, 1, 0, 2, /* tags */ 0xff, 0xfe, /* -2 */
                              0x80, 0, 0, 0, /* 2^31 */ 0, 0, 0, 0, 0, 0, 0, 0};
  const unsigned char v1[] = {0, 0, 0, 0, 0, /* no tags */ 0x7f, 0xff, /* 32767 */ 0, 0, 0, 9,
                              0, 0, 0, 0, 0, 0, 0, 0};
  memcpy(buf + n, v0, sizeof v0);
  n += sizeof v0;
  memcpy(buf + n, v1, sizeof v1);
  n += sizeof v1;
  ply_extras_t x;
  char problem[BL_ERRLEN] = "";
  CHECK(precheck(buf, n, &x, problem) == 0);
  CHECK(x.nvertices == 2 && x.nints == 2);
  if (x.nints == 2) {
    CHECK(strcmp(x.ints[0].name, "part") == 0 && x.ints[0].fits);
    CHECK(x.ints[0].values[0] == -2 && x.ints[0].values[1] == 32767);
    CHECK(strcmp(x.ints[1].name, "big") == 0 && !x.ints[1].fits); /* 2^31 does not fit an int32_t */
  }
  CHECK(x.ncomments == 1 && x.ncomments == 1 && strcmp(x.comments[0], "bonelab labels part 5 five") == 0);
  ply_extras_free(&x);
  CHECK(x.nints == 0 && x.ints == NULL && x.ncomments == 0);
}

static void plyKeepsNothingOnFailure(void) {
  const char *text = "ply\nformat ascii 1.0\ncomment hello\nelement vertex 2\nproperty float x\n"
                     "property int part\nend_header\n0 1\n0\n";
  ply_extras_t x;
  char problem[BL_ERRLEN] = "";
  CHECK(precheck(text, strlen(text), &x, problem) == -1);
  CHECK_CONTAINS(problem, "PLY vertex 2 has fewer values than the header declares");
  CHECK(x.nints == 0 && x.ints == NULL && x.ncomments == 0 && x.comments == NULL);
  CHECK(precheck(text, strlen(text) - 2, NULL, problem) == -1); /* no extras asked for: checks alone */
}

int main(void) {
  RUN(plyKeepsIntegerVertexPropertiesBesideLists);
  RUN(plyKeepsNothingOnFailure);
  return TEST_SUMMARY();
}
