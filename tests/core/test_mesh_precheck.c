/* test_mesh_precheck: what a mesh file must look like before OpenMesh may parse it: each format's well
 * formed files pass, and each kind of damage is refused with the problem it has (STL by its size, PLY by
 * its header and body, OFF and OBJ line by line); and what precheck_ply keeps on the way for the label
 * sets: the integer vertex properties (also beside list properties, read item by item) and the header's
 * comments. Elements are numbered from 1 in the messages. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

static int ply(const char *text, char problem[BL_ERRLEN]) { return precheck(text, strlen(text), NULL, problem); }

/* precheck_off and precheck_obj on a text held in memory, head the whole of it. */
static int off(const char *text, char problem[BL_ERRLEN]) {
  FILE *f = fmemopen((void *)text, strlen(text), "rb");
  int status = precheck_off(f, text, strlen(text), problem);
  fclose(f);
  return status;
}

static int obj(const char *text, char problem[BL_ERRLEN]) {
  FILE *f = fmemopen((void *)text, strlen(text), "rb");
  int status = precheck_obj(f, "precheck.obj", problem);
  fclose(f);
  return status;
}

static void little_endian_u32(unsigned char *p, uint32_t v) {
  for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}

/* ---- STL: binary when exactly 84 + 50 n bytes, ASCII when it is "solid" and text ---- */

static void stlBinaryIsKnownByItsSize(void) {
  static unsigned char buf[84 + 50 * 3];
  memset(buf, 0, sizeof buf);
  memcpy(buf, "solid but binary", 16); /* many exporters write it: the size decides */
  little_endian_u32(buf + 80, 3);
  int binary = -1;
  uint32_t ntri = 0;
  char problem[BL_ERRLEN] = "";
  CHECK(precheck_stl((const char *)buf, sizeof buf, sizeof buf, &binary, &ntri, problem) == 0);
  CHECK(binary == 1 && ntri == 3);
}

/* Whatever its size: shorter than a binary header, or longer and of no binary size. */
static void stlAsciiIsSolidAndText(void) {
  const char *text = "  solid cube\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
                     "  vertex 0 1 0\n endloop\nendfacet\nendsolid cube\n";
  int binary = -1;
  uint32_t ntri = 0;
  char problem[BL_ERRLEN] = "";
  CHECK(strlen(text) > 84);
  CHECK(precheck_stl(text, strlen(text), strlen(text), &binary, &ntri, problem) == 0);
  CHECK(binary == 0);
  binary = -1;
  CHECK(precheck_stl(text, 30, 30, &binary, &ntri, problem) == 0);
  CHECK(binary == 0);
}

static void stlTruncatedOrOverlongIsRefused(void) {
  static unsigned char buf[84 + 50 * 12 + 16];
  memset(buf, 0, sizeof buf);
  little_endian_u32(buf + 80, 12);
  int binary;
  uint32_t ntri;
  char problem[BL_ERRLEN];
  CHECK(precheck_stl((const char *)buf, 300, 300, &binary, &ntri, problem) == -1);
  CHECK_CONTAINS(problem, "truncated binary STL (684 bytes expected, 300 found)");
  CHECK(precheck_stl((const char *)buf, 30, 30, &binary, &ntri, problem) == -1);
  CHECK_CONTAINS(problem, "truncated binary STL (84 bytes expected, 30 found)");
  CHECK(precheck_stl((const char *)buf, sizeof buf, sizeof buf, &binary, &ntri, problem) == -1);
  CHECK_CONTAINS(problem, "binary STL of 12 triangles should be 684 bytes, but it is 700");
  /* "solid" with NUL bytes after it is a binary header, so its size is checked */
  memcpy(buf, "solid x", 7);
  CHECK(precheck_stl((const char *)buf, 300, 300, &binary, &ntri, problem) == -1);
  CHECK_CONTAINS(problem, "truncated binary STL (684 bytes expected, 300 found)");
}

/* ---- PLY ---- */

static const char *const ply_triangle = "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\n"
                                        "property float x\nproperty float y\nproperty float z\n"
                                        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

static void plyAsciiTrianglePasses(void) {
  char problem[BL_ERRLEN] = "";
  CHECK(ply(ply_triangle, problem) == 0);
  CHECK(problem[0] == 0);
}

static void plyHeaderDamageIsRefused(void) {
  char problem[BL_ERRLEN];
  CHECK(ply("plx\nformat ascii 1.0\nend_header\n", problem) == -1);
  CHECK_CONTAINS(problem, "not a PLY file (it does not start with 'ply')");
  CHECK(ply("ply\nformat ascii 1.0\nelement vertex 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "PLY header does not end (no end_header)");
  CHECK(ply("ply\nelement vertex 0\nend_header\n", problem) == -1);
  CHECK_CONTAINS(problem, "PLY header has no format line");
  CHECK(ply("ply\nformat ascii 1.0\nelement vertex 0\nvertices are nice\nend_header\n", problem) == -1);
  CHECK_CONTAINS(problem, "PLY header line 4 is not understood ('vertices are nice')");
  CHECK(ply("ply\nformat ascii one\nend_header\n", problem) == -1);
  CHECK_CONTAINS(problem, "PLY header line 2 is not understood ('format ascii one')");
  CHECK(ply("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", problem) == -1);
  CHECK_CONTAINS(problem, "PLY header declares -3 vertices");
  CHECK(ply("ply\nformat ascii 1.0\nelement vertex 1000000\nend_header\n", problem) == -1);
  CHECK_CONTAINS(problem, "PLY header declares 1000000 vertices, more than 55 bytes can hold");
  CHECK(ply("ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n"
            "3 0 1 2\n", problem) == -1); /* a list count must be an integer type */
  CHECK_CONTAINS(problem, "PLY header line 4 is not understood");
}

static void plyAsciiBodyDamageIsRefused(void) {
  char problem[BL_ERRLEN];
  const char *header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nend_header\n";
  char text[512];
  snprintf(text, sizeof text, "%s0 0 0\n1 0 0\n", header);
  CHECK(ply(text, problem) == -1);
  CHECK_CONTAINS(problem, "PLY file ends after 2 of 3 vertices");
  snprintf(text, sizeof text, "%s0 0 0\n1 0\n0 1 0\n", header);
  CHECK(ply(text, problem) == -1);
  CHECK_CONTAINS(problem, "PLY vertex 2 has fewer values than the header declares");
  snprintf(text, sizeof text, "%s0 0 0\n1 0 0 7\n0 1 0\n", header);
  CHECK(ply(text, problem) == -1);
  CHECK_CONTAINS(problem, "PLY vertex 2 has more values than the header declares");
  snprintf(text, sizeof text, "%s0 0 0\n1 zero 0\n0 1 0\n", header);
  CHECK(ply(text, problem) == -1);
  CHECK_CONTAINS(problem, "PLY vertex 2: y is not a number ('zero')");
}

/* issue 16: OpenMesh reads coordinates, normals and texture coordinates into floats with >> whatever their
 * type, colours into ints unless they are floats; >> fails beyond the type's range (and the stream with it),
 * and stops at the x of a hex float, so that the rest is read as the next value. Words are checked as that. */
static void plyNumbersAreCheckedAsOpenMeshReadsThem(void) {
  const char *cases[][2] = {
      {"property double x\nproperty double y\nproperty double z\nend_header\n1e300 0 0\n",
       "PLY vertex 1: x is too large for a float ('1e300'): bonelab reads x as a float whatever its type"},
      {"property float x\nproperty float y\nproperty float z\nend_header\n1 1e39 0\n",
       "PLY vertex 1: y is too large for a float ('1e39')"},
      {"property float x\nproperty float y\nproperty float z\nend_header\n0x1p3 0 0\n",
       "PLY vertex 1: x is not a number ('0x1p3')"},
      {"property float x\nproperty float y\nproperty float z\nend_header\n0 nan 0\n",
       "PLY vertex 1: y is not a finite number ('nan')"},
      {"property double x\nproperty double y\nproperty double z\nproperty double nx\nend_header\n0 0 0 1e300\n",
       "PLY vertex 1: nx is too large for a float ('1e300'): bonelab reads nx as a float whatever its type"},
      {"property float x\nproperty float y\nproperty float z\nproperty double red\nend_header\n0 0 0 0.5\n",
       "PLY vertex 1: red is not an integer ('0.5'): bonelab reads red as an int unless it is a float"},
      {"property float x\nproperty float y\nproperty float z\nproperty uchar part\nend_header\n0 0 0 300\n",
       "PLY vertex 1: part is out of the range of a uchar ('300')"},
      {"property float x\nproperty float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n3 0 0 1.5\n",
       "PLY face 1: vertex_indices is not an integer ('1.5')"},
      {"property float x\nproperty float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n300 0 0 0\n",
       "PLY face 1: the count of vertex_indices is out of the range of a uchar ('300')"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char text[1024], problem[BL_ERRLEN] = "";
    snprintf(text, sizeof text, "ply\nformat ascii 1.0\nelement vertex 1\n%s", cases[i][0]);
    CHECK(ply(text, problem) == -1);
    CHECK(strcmp(problem, cases[i][1]) == 0);
    if (strcmp(problem, cases[i][1]) != 0) fprintf(stderr, "  got      %s\n  expected %s\n", problem, cases[i][1]);
  }
  /* a double property that OpenMesh keeps as a double may hold one; a subnormal float is a float */
  char problem[BL_ERRLEN] = "";
  CHECK(ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
            "property double quality\nend_header\n1e-40 0 0 1e300\n", problem) == 0);
}

/* Binary elements that run past the end of the file: fixed-size ones by their size, lists by their counts. */
static void plyBinaryListPastTheEndIsRefused(void) {
  const char *header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n";
  size_t nh = strlen(header), n = nh + 36 + 1 + 12;
  char *data = calloc(n, 1);
  memcpy(data, header, nh);
  data[nh + 36] = 3; /* a triangle */
  char problem[BL_ERRLEN] = "";
  CHECK(precheck(data, n, NULL, problem) == 0);
  data[nh + 36] = (char)200; /* 200 indices, 800 bytes, in a file of 12 */
  CHECK(precheck(data, n, NULL, problem) == -1);
  CHECK_CONTAINS(problem, "PLY face 1 has a list of 200 values, more than the file holds");
  data[nh + 36] = 3;
  CHECK(precheck(data, n - 4, NULL, problem) == -1); /* the last index cut off */
  CHECK_CONTAINS(problem, "PLY face 1 has a list of 3 values, more than the file holds");
  CHECK(precheck(data, nh + 36, NULL, problem) == -1); /* no room for the face's count */
  CHECK_CONTAINS(problem, "PLY file ends in its faces");
  CHECK(precheck(data, nh + 30, NULL, problem) == -1); /* the last vertex cut short */
  CHECK_CONTAINS(problem, "PLY file ends before its 3 vertices");
  free(data);
}

/* ---- OFF ---- */

static void offAsciiPassesAndDamageIsRefused(void) {
  char problem[BL_ERRLEN] = "";
  CHECK(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", problem) == 0);
  CHECK(off("OFX\n3 1 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "not an OFF file (it does not start with 'OFF')");
  CHECK(off("4OFF\n3 1 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF files of a dimension other than 3 (4OFF, nOFF) are not supported");
  CHECK(off("OFF BINARY\n", problem) == -1);
  CHECK_CONTAINS(problem, "binary OFF files are not supported (save it as ASCII OFF, PLY or STL)");
  CHECK(off("OFF\n3 1\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF line 2 should hold the vertex, face and edge counts");
  CHECK(off("OFF\n3 1 0\n0 0 0\n1 0 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF file ends after 2 of 3 vertices");
  CHECK(off("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF vertex 2 (line 4) is not 3 numbers");
  CHECK(off("OFF\n3 1 0\n# a comment\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF comments are not supported (line 3)");
  CHECK(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF face 1 (line 6) is not 3 vertex numbers");
  CHECK(off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", problem) == -1);
  CHECK_CONTAINS(problem, "OFF file ends after 1 of 2 faces");
}

/* issue 16: a coordinate beyond a float was "not 3 numbers", a hex float passed and misled OpenMesh */
static void offNumbersAreFloats(void) {
  char problem[BL_ERRLEN] = "";
  CHECK(off("OFF\n3 1 0\n1e308 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", problem) == -1);
  CHECK(strcmp(problem, "OFF vertex 1 (line 3): a coordinate is too large for a float ('1e308')") == 0);
  CHECK(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 0x1p3 0\n3 0 1 2\n", problem) == -1);
  CHECK(strcmp(problem, "OFF vertex 3 (line 5): a coordinate is not a number ('0x1p3')") == 0);
  CHECK(off("NOFF\n3 1 0\n0 0 0 0 0 nan\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n", problem) == -1);
  CHECK(strcmp(problem, "OFF vertex 1 (line 3): a normal is not a finite number ('nan')") == 0);
  CHECK(off("OFF\n3 1 0\n1e-40 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", problem) == 0);
}

/* ---- OBJ ---- */

static void objPassesAndDamageIsRefused(void) {
  char problem[BL_ERRLEN] = "";
  CHECK(obj("# a triangle\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n", problem) == 0);
  CHECK(obj("v 0 0 0\nv 1 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "OBJ line 2: a vertex needs 3 numbers");
  CHECK(obj("v 1e300 0 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "OBJ line 1: vertex coordinate is too large for a float ('1e300')");
  CHECK(obj("v 0 0x1p3 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "OBJ line 1: vertex coordinate is not a number ('0x1p3')");
  CHECK(obj("v 0 0 1e-40\n", problem) == 0);
  CHECK(obj("v 0 0 0\nf 1 x 3\n", problem) == -1);
  CHECK_CONTAINS(problem, "OBJ line 2: a face corner needs a vertex number ('x')");
  static const char nul[] = "v 0 0 0\nv 1\0 0 0\n";
  FILE *f = fmemopen((void *)nul, sizeof nul - 1, "rb");
  CHECK(precheck_obj(f, "precheck.obj", problem) == -1);
  CHECK_CONTAINS(problem, "OBJ line 2 holds a NUL byte: not a text file");
  fclose(f);
}

/* OpenMesh opens the material library beside the OBJ: a folder there is refused, a missing file is not
 * (OpenMesh goes on without it). */
static void objMaterialLibraryMustBeARegularFile(void) {
  mkdir("precheck-dir", 0777);
  char problem[BL_ERRLEN] = "";
  CHECK(obj("mtllib precheck-missing.mtl\nv 0 0 0\n", problem) == 0);
  CHECK(obj("mtllib precheck-dir\nv 0 0 0\n", problem) == -1);
  CHECK_CONTAINS(problem, "OBJ line 1: material library 'precheck-dir' is not a regular file");
  rmdir("precheck-dir");
}

/* ---- PLY: what is kept for the label sets ---- */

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
  RUN(stlBinaryIsKnownByItsSize);
  RUN(stlAsciiIsSolidAndText);
  RUN(stlTruncatedOrOverlongIsRefused);
  RUN(plyAsciiTrianglePasses);
  RUN(plyHeaderDamageIsRefused);
  RUN(plyAsciiBodyDamageIsRefused);
  RUN(plyNumbersAreCheckedAsOpenMeshReadsThem);
  RUN(plyBinaryListPastTheEndIsRefused);
  RUN(offAsciiPassesAndDamageIsRefused);
  RUN(offNumbersAreFloats);
  RUN(objPassesAndDamageIsRefused);
  RUN(objMaterialLibraryMustBeARegularFile);
  RUN(plyKeepsIntegerVertexPropertiesBesideLists);
  RUN(plyKeepsNothingOnFailure);
  return TEST_SUMMARY();
}
