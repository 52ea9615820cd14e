/* test_mesh_io: mesh_load and mesh_save, every format both ways, and every kind of bad input with the exact
 * message. Fixtures are written by the tests into a scratch directory; tests/data/fuzz/ holds the inputs the
 * fuzzer found, each of which must load or fail cleanly. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* mkdtemp, setrlimit */
#endif
#include <dirent.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mesh.h"
#include "mesh_io.h"
#include "test.h"
#include "scratch.h"

/* An octahedron around (1, 2, 3), with coordinates that need all of a double's digits. */
static mesh_t *octahedron(void) {
  static const double r = 1.2345678901234567;
  const double v[] = {1 + r, 2, 3, 1 - r, 2, 3, 1, 2 + r, 3, 1, 2 - r, 3, 1, 2, 3 + r, 1, 2, 3 - r};
  const uint32_t f[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  return mesh_from_arrays(v, 6, f, 8, NULL);
}

/* Same geometry, corner by corner, whatever the vertex numbering. */
static void check_same_shape(const mesh_t *a, const mesh_t *b, double tol) {
  CHECK(a && b);
  if (!a || !b) return;
  CHECK(a->nvertices == b->nvertices);
  CHECK(a->nfaces == b->nfaces);
  if (a->nfaces != b->nfaces) return;
  double worst = 0;
  for (size_t i = 0; i < 3 * a->nfaces; i++)
    for (int c = 0; c < 3; c++) {
      double d = fabs(a->vertices[3 * a->faces[i] + c] - b->vertices[3 * b->faces[i] + c]);
      if (d > worst) worst = d;
    }
  CHECK_NEAR(worst, 0, tol);
}

/* 84-byte header + records; corners given as 9 floats per triangle */
static size_t binary_stl(unsigned char *buf, const char *header, const float *corners, uint32_t ntri) {
  memset(buf, 0, 84);
  memcpy(buf, header, strlen(header));
  memcpy(buf + 80, &ntri, 4);
  for (uint32_t t = 0; t < ntri; t++) {
    unsigned char *rec = buf + 84 + 50 * t;
    memset(rec, 0, 50);
    memcpy(rec + 12, corners + 9 * t, 36);
  }
  return 84 + 50 * (size_t)ntri;
}

/* ---- round trips ---- */

static void round_trip(const char *name, int binary, double tol) {
  mesh_t *m = octahedron();
  char err[BL_ERRLEN] = "";
  mesh_save_options_t o = {.binary = binary};
  int status = mesh_save(m, at(name), &o, err);
  CHECK(status == 0);
  if (status != 0) fprintf(stderr, "  %s\n", err);
  mesh_t *back = mesh_load(at(name), NULL, err);
  if (!back) fprintf(stderr, "  %s\n", err);
  check_same_shape(m, back, tol);
  mesh_free(m);
  mesh_free(back);
}

/* OpenMesh's readers hand over float coordinates, whatever the file holds: ASCII formats come back to float
 * precision (about 1e-7 relative), like binary STL. */
static void roundTripBinaryStl(void) { round_trip("rt-binary.stl", 1, 1e-6); }
static void roundTripAsciiStl(void) { round_trip("rt-ascii.stl", 0, 1e-6); }
static void roundTripBinaryPly(void) { round_trip("rt-binary.ply", 1, 1e-6); }
static void roundTripAsciiPly(void) { round_trip("rt-ascii.ply", 0, 1e-6); }
static void roundTripObj(void) { round_trip("rt.obj", 0, 1e-6); }
static void roundTripOff(void) { round_trip("rt.off", 0, 1e-6); }
static void roundTripUpperCaseExtension(void) { round_trip("rt-upper.STL", 1, 1e-6); }

static void saveWithNullOptionsIsBinary(void) {
  mesh_t *m = octahedron();
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("null-opts.stl"), NULL, err) == 0);
  struct stat st;
  CHECK(stat(at("null-opts.stl"), &st) == 0 && st.st_size == 84 + 50 * 8);
  mesh_free(m);
}

static void savedFileGetsUsualPermissions(void) {
  mesh_t *m = octahedron();
  char err[BL_ERRLEN];
  mode_t mask = umask(022);
  CHECK(mesh_save(m, at("perm.off"), NULL, err) == 0);
  umask(mask);
  struct stat st;
  CHECK(stat(at("perm.off"), &st) == 0 && (st.st_mode & 0777) == 0644);
  mesh_free(m);
}

/* ---- STL specifics ---- */

static const float two_triangles[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, /* */ 1, 0, 0, 1, 1, 0, 0, 1, 0};

static void binaryStlWithSolidHeaderIsBinary(void) {
  unsigned char buf[84 + 100];
  size_t n = binary_stl(buf, "solid exported by a CAD program", two_triangles, 2);
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(write_file("solid-header.stl", buf, n), NULL, err);
  CHECK(m != NULL);
  if (!m) fprintf(stderr, "  %s\n", err);
  if (m) {
    CHECK(m->nfaces == 2);
    CHECK(m->nvertices == 4);
  }
  mesh_free(m);
}

static void binaryStlCornersAreWelded(void) {
  /* the second triangle's (0, 1, 0) is written as (-0, 1, 0): still the same point */
  float corners[18];
  memcpy(corners, two_triangles, sizeof corners);
  corners[15] = -0.0f;
  unsigned char buf[84 + 100];
  size_t n = binary_stl(buf, "weld", corners, 2);
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(write_file("weld.stl", buf, n), NULL, err);
  CHECK(m && m->nvertices == 4 && m->nfaces == 2);
  if (m) {
    CHECK(m->faces[0] == 0 && m->faces[1] == 1 && m->faces[2] == 2);
    CHECK(m->faces[3] == 1 && m->faces[4] == 3 && m->faces[5] == 2);
  }
  mesh_free(m);
}

static void asciiStlCornersAreWelded(void) {
  const char *text =
      "solid t\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\nendfacet\n"
      "endsolid t\n";
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(write_text("weld-ascii.stl", text), NULL, err);
  CHECK(m && m->nvertices == 4 && m->nfaces == 2);
  mesh_free(m);
}

/* issue 16: through OpenMesh's reader these loaded, with coordinates that changed from run to run */
static void asciiStlGarbageCoordinatesAreRefused(void) {
  check_load_fails(write_text("n.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\n"
                                       "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n"),
                   "line 4: vertex coordinate is not a finite number ('nan')");
  check_load_fails(write_text("two.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 0\nvertex 1 0 0\n"
                                         "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n"),
                   "line 4: a vertex needs 3 numbers, not 2 ('vertex 1 0')");
}

static void unitsScaleCoordinates(void) {
  unsigned char buf[84 + 100];
  size_t n = binary_stl(buf, "metres", two_triangles, 2);
  mesh_load_options_t o = {.scale = 1000};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(write_file("metres.stl", buf, n), &o, err);
  CHECK(m != NULL);
  if (m) CHECK_NEAR(m->vertices[3 * 3 + 0], 1000, 0);
  mesh_free(m);
}

static void objPolygonsAreFans(void) {
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(write_text("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"), NULL, err);
  CHECK(m && m->nfaces == 2 && m->nvertices == 4);
  if (m) CHECK(m->faces[3] == 0 && m->faces[4] == 2 && m->faces[5] == 3);
  mesh_free(m);
}

static void nonManifoldFacesAreKept(void) {
  /* three triangles on one edge: OpenMesh's own mesh would refuse the third */
  const char *off = "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(write_text("nonmanifold.off", off), NULL, err);
  CHECK(m && m->nfaces == 3);
  mesh_free(m);
}

/* ---- bad input: the outside world ---- */

static void missingFile(void) { check_load_fails(at("nothing-here.stl"), "no such file"); }
static void directory(void) {
  mkdir(at("folder.stl"), 0755);
  check_load_fails(at("folder.stl"), "is a directory");
}
static void fifo(void) {
  mkfifo(at("pipe.off"), 0644);
  check_load_fails(at("pipe.off"), "not a regular file");
}
static void unknownExtension(void) {
  check_load_fails(write_text("mesh.xyz", "x"), "unknown extension '.xyz' (known: stl, ply, obj, off)");
}
static void noExtension(void) {
  check_load_fails(write_text("mesh", "x"), "no file extension (known: stl, ply, obj, off)");
}
static void emptyFile(void) {
  check_load_fails(write_text("empty.stl", ""), "empty file");
  check_load_fails(write_text("empty.ply", ""), "empty file");
}

static void truncatedBinaryStl(void) {
  unsigned char buf[84 + 50 * 12];
  float corners[9 * 12];
  for (int i = 0; i < 9 * 12; i++) corners[i] = (float)i;
  binary_stl(buf, "binary", corners, 12);
  check_load_fails(write_file("truncated.stl", buf, 300), "truncated binary STL (684 bytes expected, 300 found)");
  /* a "solid" header does not make a truncated binary file ASCII: its records hold NUL bytes */
  memcpy(buf, "solid binary", 12);
  check_load_fails(write_file("truncated-solid.stl", buf, 300),
                   "truncated binary STL (684 bytes expected, 300 found)");
  check_load_fails(write_file("short.stl", buf + 20, 30), "truncated binary STL (84 bytes expected, 30 found)");
  unsigned char longer[84 + 50 * 12 + 16] = {0};
  memcpy(longer, buf, sizeof buf);
  check_load_fails(write_file("long.stl", longer, sizeof longer),
                   "binary STL of 12 triangles should be 684 bytes, but it is 700");
}

static void garbage(void) {
  unsigned char junk[997];
  uint32_t s = 12345;
  for (size_t i = 0; i < sizeof junk; i++) junk[i] = (unsigned char)((s = s * 1103515245u + 12345u) >> 24);
  junk[80] = 1, junk[81] = junk[82] = junk[83] = 0; /* one triangle declared */
  check_load_fails(write_file("junk.stl", junk, sizeof junk),
                   "binary STL of 1 triangles should be 134 bytes, but it is 997");
  check_load_fails(write_file("junk.ply", junk, sizeof junk), "not a PLY file (it does not start with 'ply')");
  check_load_fails(write_file("junk.off", junk, sizeof junk), "not an OFF file (it does not start with 'OFF')");
  check_load_fails(write_text("junk.obj", "this is not\na mesh at all\n"), "no faces");
  check_load_fails(write_text("lines.off", "OFF\nthree two one\n"), "OFF header declares three vertices");
}

static void outOfRangeIndices(void) {
  check_load_fails(write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 10\n"),
                   "face 2 refers to vertex 10, but there are 4 vertices");
  check_load_fails(write_text("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                   "face 1 refers to vertex 4, but there are 3 vertices");
}

static void nonFiniteCoordinates(void) {
  float corners[18];
  memcpy(corners, two_triangles, sizeof corners);
  corners[13] = NAN; /* second triangle, second corner (1, 1, 0) -> (1, nan, 0): the fourth vertex */
  unsigned char buf[84 + 100];
  size_t n = binary_stl(buf, "nan", corners, 2);
  check_load_fails(write_file("nan.stl", buf, n), "vertex 4 has a non-finite coordinate (nan)");
  corners[13] = -INFINITY;
  n = binary_stl(buf, "inf", corners, 2);
  check_load_fails(write_file("inf.stl", buf, n), "vertex 4 has a non-finite coordinate (-inf)");
  /* finite in the file, infinite in millimetres */
  corners[13] = 3e38f;
  n = binary_stl(buf, "big", corners, 2);
  mesh_load_options_t o = {.scale = 1e300};
  char err[BL_ERRLEN];
  CHECK(mesh_load(write_file("big.stl", buf, n), &o, err) == NULL);
  CHECK_CONTAINS(err, "vertex 4 has a non-finite coordinate (inf)");
}

static void noFaces(void) {
  check_load_fails(write_text("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no faces");
  unsigned char buf[84];
  binary_stl(buf, "empty", NULL, 0);
  check_load_fails(write_file("nofaces.stl", buf, 84), "no faces");
}

/* ---- bad input: lying headers ---- */

static void hugeCounts(void) {
  check_load_fails(write_text("huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n"),
                   "OFF header declares 2000000000 vertices, more than 34 bytes can hold");
  check_load_fails(write_text("huge-faces.off", "OFF\n3 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   "OFF header declares 2000000000 faces, more than 45 bytes can hold");
  const char *ply = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n";
  char expect[128];
  snprintf(expect, sizeof expect, "PLY header declares 4000000000 vertices, more than %zu bytes can hold",
           strlen(ply));
  check_load_fails(write_text("huge.ply", ply), expect);
}

static void negativeCounts(void) {
  check_load_fails(write_text("negative.off", "OFF\n-3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   "OFF header declares -3 vertices");
  check_load_fails(write_text("negative.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                              "property float y\nproperty float z\nelement face -1\n"
                                              "property list uchar int vertex_indices\nend_header\n"
                                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   "PLY header declares -1 faces");
}

#define PLY_HEAD(type) "ply\nformat ascii 1.0\nelement vertex 3\nproperty " type " x\nproperty " type " y\n" \
                       "property " type " z\n"
#define PLY_FACE "element face 1\nproperty list uchar int vertex_indices\nend_header\n"

/* issue 16: a PLY double 1e300 said "no faces" and an OFF 1e308 "is not 3 numbers" (OpenMesh reads every
 * coordinate into a float with >>, which fails beyond a float's range; test_mesh_precheck has the other
 * cases); a value too small for a float loads, as 0 or a subnormal, as >> reads it. */
static void textNumbersSayWhatIsWrong(void) {
  check_load_fails(write_text("big-double.ply", PLY_HEAD("double") PLY_FACE "1e300 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   "PLY vertex 1: x is too large for a float ('1e300'): bonelab reads x as a float whatever its type");
  check_load_fails(write_text("big.off", "OFF\n3 1 0\n1e308 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   "OFF vertex 1 (line 3): a coordinate is too large for a float ('1e308')");
  const char *tiny[] = {write_text("tiny.ply", PLY_HEAD("double") PLY_FACE "1e-40 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                        write_text("tiny.off", "OFF\n3 1 0\n1e-40 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                        write_text("tiny.obj", "v 1e-40 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")};
  for (int i = 0; i < 3; i++) {
    char err[BL_ERRLEN];
    mesh_t *m = mesh_load(tiny[i], NULL, err);
    CHECK(m && m->vertices[0] == (double)1e-40f);
    mesh_free(m);
  }
}

static void truncatedAsciiFiles(void) {
  /* each of these must fail with a message, not hang, not crash */
  const char *cases[][2] = {
      {"cut.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1"},
      {"cut-faces.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1"},
      {"cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0"},
      {"cut-header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"},
      {"cut.stl", "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char err[BL_ERRLEN] = "";
    const char *path = write_text(cases[i][0], cases[i][1]);
    mesh_t *m = mesh_load(path, NULL, err);
    char prefix[600];
    snprintf(prefix, sizeof prefix, "cannot load mesh '%s': ", path);
    if (m) fprintf(stderr, "  %s loaded: %zu vertices, %zu faces\n", cases[i][0], m->nvertices, m->nfaces);
    CHECK(m == NULL);
    CHECK(strncmp(err, prefix, strlen(prefix)) == 0);
    mesh_free(m);
  }
  check_load_fails(write_text("cut-header2.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"),
                   "PLY header does not end (no end_header)");
}

/* ---- saving ---- */

static int count_temporaries(void) {
  int n = 0;
  DIR *d = opendir(dir);
  for (struct dirent *e; (e = readdir(d));)
    if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}


static void failedSaveLeavesExistingFileAlone(void) {
  const char *path = write_text("keep.off", "precious");
  mesh_t *m = mesh_new(20000, 0); /* big enough that its text cannot fit under the limit below */
  for (size_t i = 0; i < 3 * m->nvertices; i++) m->vertices[i] = 1.0 / 3 + (double)i;
  char err[BL_ERRLEN];
  /* writes past 4 kB fail (EFBIG), as on a full disk */
  struct rlimit old, small = {4096, 4096};
  getrlimit(RLIMIT_FSIZE, &old);
  small.rlim_max = old.rlim_max;
  signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &small);
  int off = mesh_save(m, path, NULL, err);
  char err2[BL_ERRLEN];
  int vtp = mesh_save(m, at("keep.vtp"), NULL, err2);
  setrlimit(RLIMIT_FSIZE, &old);
  CHECK(off == -1);
  CHECK_CONTAINS(err, "cannot save mesh '");
  CHECK(vtp == -1);
  CHECK_CONTAINS(err2, "cannot save mesh '");
  CHECK_CONTAINS(err2, "file too large");
  size_t n;
  char *text = slurp(path, &n);
  CHECK(text && strcmp(text, "precious") == 0);
  free(text);
  CHECK(access(at("keep.vtp"), F_OK) != 0);
  CHECK(count_temporaries() == 0);
  mesh_free(m);
}

static void saveErrors(void) {
  mesh_t *m = octahedron();
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("m.xyz"), NULL, err) == -1);
  CHECK_CONTAINS(err, "': unknown extension '.xyz' (known: stl, ply, obj, off, vtp)");
  CHECK(mesh_save(m, "/nonexistent-dir/m.stl", NULL, err) == -1);
  CHECK(strcmp(err, "cannot save mesh '/nonexistent-dir/m.stl': no such file or directory") == 0);
  mesh_save_options_t o = {.binary = 1, .field = "deviation"};
  CHECK(mesh_save(m, at("m.ply"), &o, err) == -1);
  CHECK_CONTAINS(err, "': no field 'deviation' on this mesh");
  double d[6] = {0};
  mesh_set_field(m, "deviation", d, NULL);
  CHECK(mesh_save(m, at("m.stl"), &o, err) == -1);
  CHECK_CONTAINS(err, "': a field can only be saved to PLY or VTP, not stl");
  o.colormap = "rainbow";
  CHECK(mesh_save(m, at("m.ply"), &o, err) == -1);
  CHECK_CONTAINS(err, "': unknown colour map 'rainbow' (known: diverging, sequential)");
  CHECK(count_temporaries() == 0);
  mesh_free(m);
}

static void plyFieldIsPropertyAndColour(void) {
  mesh_t *m = octahedron();
  double d[6] = {-2, -1, 0, 0.5, 1, 2};
  mesh_set_field(m, "deviation", d, NULL);
  mesh_save_options_t o = {.binary = 0, .field = "deviation"};
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("field.ply"), &o, err) == 0);
  size_t n;
  char *text = slurp(at("field.ply"), &n);
  CHECK_CONTAINS(text, "property float deviation");
  CHECK_CONTAINS(text, "property uchar red");
  /* the range is symmetric about 0 by default: -2 is the blue end, 2 the red end, 0 the grey middle */
  CHECK_CONTAINS(text, " 3 59 76 192 -2\n");
  CHECK_CONTAINS(text, " 180 4 38 2\n");
  CHECK_CONTAINS(text, " 3 221 221 221 0\n");
  free(text);
  mesh_t *back = mesh_load(at("field.ply"), NULL, err);
  check_same_shape(m, back, 1e-6);
  mesh_free(back);
  o.binary = 1;
  o.range_min = -1, o.range_max = 1;
  CHECK(mesh_save(m, at("field-binary.ply"), &o, err) == 0);
  text = slurp(at("field-binary.ply"), &n);
  CHECK_CONTAINS(text, "property float deviation");
  free(text);
  back = mesh_load(at("field-binary.ply"), NULL, err);
  check_same_shape(m, back, 1e-6);
  mesh_free(back);
  mesh_free(m);
}

static void vtpHasNamedPointData(void) {
  mesh_t *m = octahedron();
  double d[6] = {-2, -1, 0, 0.5, 1, 2}, labels[6] = {1, 1, 2, 2, 3, 3};
  mesh_set_field(m, "deviation", d, NULL);
  mesh_set_field(m, "label & region", labels, NULL);
  mesh_save_options_t o = {.binary = 0, .field = "deviation"};
  char err[BL_ERRLEN];
  CHECK(mesh_save(m, at("m.vtp"), &o, err) == 0);
  size_t n;
  char *text = slurp(at("m.vtp"), &n);
  CHECK_CONTAINS(text, "<VTKFile type=\"PolyData\"");
  CHECK_CONTAINS(text, "NumberOfPoints=\"6\"");
  CHECK_CONTAINS(text, "NumberOfPolys=\"8\"");
  CHECK_CONTAINS(text, "<PointData Scalars=\"deviation\">");
  CHECK_CONTAINS(text, "Name=\"deviation\" format=\"ascii\">\n-2 -1 0 0.5 1 2\n");
  CHECK_CONTAINS(text, "Name=\"label &amp; region\"");
  CHECK_CONTAINS(text, "2.2345678901234569 2 3\n");
  CHECK_CONTAINS(text, "Name=\"offsets\" format=\"ascii\">\n3 6 9 12 15 18 21 24");
  free(text);
  o.binary = 1;
  CHECK(mesh_save(m, at("m-binary.vtp"), &o, err) == 0);
  text = slurp(at("m-binary.vtp"), &n);
  CHECK_CONTAINS(text, "format=\"appended\" offset=\"0\"");
  CHECK_CONTAINS(text, "format=\"appended\" offset=\"56\""); /* 8-byte count + 6 doubles */
  CHECK_CONTAINS(text, "<AppendedData encoding=\"raw\">");
  /* the first block: its byte count, then the deviation values */
  char *data = strstr(text, "<AppendedData encoding=\"raw\">\n   _");
  CHECK(data != NULL);
  if (data) {
    uint64_t count;
    double first;
    memcpy(&count, data + 34, 8);
    memcpy(&first, data + 42, 8);
    CHECK(count == 48);
    CHECK(first == -2);
  }
  free(text);
  mesh_free(m);
}

static void vtpHasLabelSetsAsInt32(void) {
  mesh_t *m = octahedron();
  double d[6] = {-2, -1, 0, 0.5, 1, 2};
  int32_t regions[6] = {1, 1, 2, 2, -3, 40000};
  mesh_set_field(m, "deviation", d, NULL);
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(m, "regions", regions, NULL, 0, err) == 0);
  CHECK(mesh_set_labels(m, "side", (const int32_t[]){0, 1, 0, 1, 0, 1}, NULL, 0, err) == 0);
  mesh_save_options_t o = {.binary = 0};
  CHECK(mesh_save(m, at("labels.vtp"), &o, err) == 0);
  size_t n;
  char *text = slurp(at("labels.vtp"), &n);
  /* without a field or labels shown, the first label set is the active scalars */
  CHECK_CONTAINS(text, "<PointData Scalars=\"regions\">\n        <DataArray type=\"Float64\" Name=\"deviation\"");
  CHECK_CONTAINS(text, "<DataArray type=\"Int32\" Name=\"regions\" format=\"ascii\">\n1 1 2 2 -3 40000\n");
  CHECK_CONTAINS(text, "<DataArray type=\"Int32\" Name=\"side\" format=\"ascii\">\n0 1 0 1 0 1\n");
  free(text);
  o.labels = "side";
  o.binary = 1;
  CHECK(mesh_save(m, at("labels-binary.vtp"), &o, err) == 0);
  text = slurp(at("labels-binary.vtp"), &n);
  CHECK_CONTAINS(text, "<PointData Scalars=\"side\">");
  /* blocks: the field (8 + 48 bytes), the label sets (8 + 24 each), then the points */
  CHECK_CONTAINS(text, "Name=\"regions\" format=\"appended\" offset=\"56\"");
  CHECK_CONTAINS(text, "Name=\"side\" format=\"appended\" offset=\"88\"");
  CHECK_CONTAINS(text, "Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"120\"");
  char *data = strstr(text, "<AppendedData encoding=\"raw\">\n   _");
  CHECK(data != NULL);
  if (data) {
    uint64_t count;
    int32_t last;
    memcpy(&count, data + 34 + 56, 8);
    memcpy(&last, data + 34 + 56 + 8 + 20, 4);
    CHECK(count == 24 && last == 40000);
  }
  free(text);
  mesh_free(m);
}

/* ---- what the fuzzer found ---- */

static void fuzzRegressions(void) {
  const char *data = getenv("BONELAB_TEST_DATA");
  char path[1024];
  snprintf(path, sizeof path, "%s/fuzz", data ? data : "tests/data");
  DIR *d = opendir(path);
  CHECK(d != NULL);
  if (!d) return;
  int n = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (e->d_name[0] == '.' || !mesh_format_of(e->d_name)) continue;
    char file[1400], err[BL_ERRLEN] = "";
    snprintf(file, sizeof file, "%s/%s", path, e->d_name);
    mesh_t *m = mesh_load(file, NULL, err);
    if (!m) CHECK(strncmp(err, "cannot load mesh '", 18) == 0);
    mesh_free(m);
    n++;
  }
  closedir(d);
  fprintf(stderr, "  %d fuzz regression inputs\n", n);
}

int main(void) {
  if (scratch_open("bonelab-mesh-io") != 0) return 1;
  RUN(roundTripBinaryStl);
  RUN(roundTripAsciiStl);
  RUN(roundTripBinaryPly);
  RUN(roundTripAsciiPly);
  RUN(roundTripObj);
  RUN(roundTripOff);
  RUN(roundTripUpperCaseExtension);
  RUN(saveWithNullOptionsIsBinary);
  RUN(savedFileGetsUsualPermissions);
  RUN(binaryStlWithSolidHeaderIsBinary);
  RUN(binaryStlCornersAreWelded);
  RUN(asciiStlCornersAreWelded);
  RUN(asciiStlGarbageCoordinatesAreRefused);
  RUN(unitsScaleCoordinates);
  RUN(objPolygonsAreFans);
  RUN(nonManifoldFacesAreKept);
  RUN(missingFile);
  RUN(directory);
  RUN(fifo);
  RUN(unknownExtension);
  RUN(noExtension);
  RUN(emptyFile);
  RUN(truncatedBinaryStl);
  RUN(garbage);
  RUN(outOfRangeIndices);
  RUN(nonFiniteCoordinates);
  RUN(noFaces);
  RUN(hugeCounts);
  RUN(negativeCounts);
  RUN(textNumbersSayWhatIsWrong);
  RUN(truncatedAsciiFiles);
  RUN(saveErrors);
  RUN(plyFieldIsPropertyAndColour);
  RUN(vtpHasNamedPointData);
  RUN(vtpHasLabelSetsAsInt32);
  RUN(failedSaveLeavesExistingFileAlone);
  RUN(fuzzRegressions);
  scratch_close();
  return TEST_SUMMARY();
}
