/* test_mesh_vtp: the VTK XML PolyData writer on its own, on streams (mesh_io's tests save .vtp files
 * through mesh_save). */
#include <stdint.h>
#include <stdlib.h>

#include "mesh.h"
#include "mesh_vtp.h"
#include "test.h"

static mesh_t *triangle(void) {
  const double v[9] = {0, 0, 0, 1, 0, 0, 0, 2, 0};
  const uint32_t f[3] = {0, 1, 2};
  char err[BL_ERRLEN];
  return mesh_from_arrays(v, 3, f, 1, err);
}

/* Writes m to a temporary stream and returns its text (NUL-terminated, to free). */
static char *written(const mesh_t *m, int binary, const char *active, int *status, size_t *size) {
  FILE *f = tmpfile();
  if (!f) return NULL;
  *status = mesh_vtp_write(m, f, binary, active);
  long n = ftell(f);
  rewind(f);
  char *text = calloc((size_t)(n > 0 ? n : 0) + 1, 1);
  if (text && n > 0 && fread(text, 1, (size_t)n, f) != (size_t)n) text[0] = 0;
  fclose(f);
  *size = n > 0 ? (size_t)n : 0;
  return text;
}

static void asciiHasPointsPolysAndOffsets(void) {
  mesh_t *m = triangle();
  int status;
  size_t n;
  char *text = written(m, 0, NULL, &status, &n);
  CHECK(status == 0);
  CHECK_CONTAINS(text, "<VTKFile type=\"PolyData\"");
  CHECK_CONTAINS(text, "NumberOfPoints=\"3\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"1\"");
  CHECK_CONTAINS(text, "format=\"ascii\">\n0 0 0\n1 0 0\n0 2 0\n");
  CHECK_CONTAINS(text, "Name=\"connectivity\" format=\"ascii\">\n0 1 2");
  CHECK_CONTAINS(text, "Name=\"offsets\" format=\"ascii\">\n3");
  CHECK(text && !strstr(text, "Scalars=")); /* nothing to colour by */
  free(text);
  mesh_free(m);
}

static void activeFieldIsTheScalars(void) {
  mesh_t *m = triangle();
  char err[BL_ERRLEN];
  CHECK(mesh_set_field(m, "deviation", (const double[]){0.5, 1.5, 2.5}, err) == 0);
  CHECK(mesh_set_labels(m, "regions", (const int32_t[]){1, 2, 2}, NULL, 0, err) == 0);
  int status;
  size_t n;
  char *text = written(m, 0, "deviation", &status, &n);
  CHECK(status == 0);
  CHECK_CONTAINS(text, "<PointData Scalars=\"deviation\">");
  CHECK_CONTAINS(text, "<DataArray type=\"Float64\" Name=\"deviation\" format=\"ascii\">\n0.5 1.5 2.5\n");
  CHECK_CONTAINS(text, "<DataArray type=\"Int32\" Name=\"regions\" format=\"ascii\">\n1 2 2\n");
  free(text);
  text = written(m, 0, "regions", &status, &n);
  CHECK_CONTAINS(text, "<PointData Scalars=\"regions\">");
  free(text);
  mesh_free(m);
}

static void binaryAppendsRawBlocksWithByteCounts(void) {
  mesh_t *m = triangle();
  int status;
  size_t n;
  char *text = written(m, 1, NULL, &status, &n);
  CHECK(status == 0);
  CHECK_CONTAINS(text, "format=\"appended\" offset=\"0\"");
  CHECK_CONTAINS(text, "<AppendedData encoding=\"raw\">");
  const char *data = text ? strstr(text, "<AppendedData encoding=\"raw\">\n   _") : NULL;
  CHECK(data != NULL);
  if (data) { /* the points first: 9 doubles */
    uint64_t count;
    double y2;
    memcpy(&count, data + 34, 8);
    memcpy(&y2, data + 42 + 7 * 8, 8);
    CHECK(count == 72);
    CHECK(y2 == 2);
  }
  free(text);
  mesh_free(m);
}

static void failedWriteReturnsMinusOne(void) {
  FILE *f = fopen("/dev/full", "w");
  if (!f) {
    fprintf(stderr, "  skipped: no /dev/full here\n");
    return;
  }
  setvbuf(f, NULL, _IONBF, 0); /* every write reaches the device, and fails there */
  mesh_t *m = triangle();
  CHECK(mesh_vtp_write(m, f, 0, NULL) == -1);
  fclose(f);
  mesh_free(m);
}

int main(void) {
  RUN(asciiHasPointsPolysAndOffsets);
  RUN(activeFieldIsTheScalars);
  RUN(binaryAppendsRawBlocksWithByteCounts);
  RUN(failedWriteReturnsMinusOne);
  return TEST_SUMMARY();
}
