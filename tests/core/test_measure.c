/* test_measure: what every bone measurement shares: the checks of a bone frame (faces, closed, the long
 * axis near z) with their reasons, and the smoothed copy that is measured. */
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "measure.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "mesh_smooth.h"
#include "mesh_transform.h"
#include "synth_scan.h"
#include "test.h"

static void checkAcceptsABoneInItsFrame(void) {
  mesh_t *m = synth_bone(SYNTH_STYLE_METATARSUS, 80, 4000, 0.03, 1);
  char err[BL_ERRLEN] = "";
  CHECK(measure_check_bone_frame(m, err) == 0);
  mesh_free(m);
}

static void checkRefusesTooFewFaces(void) {
  mesh_t *m = mesh_box(1, 1, 10);
  char err[BL_ERRLEN];
  CHECK(measure_check_bone_frame(m, err) == -1);
  CHECK_CONTAINS(err, "the mesh is too small to measure (12 faces, at least 100 needed)");
  mesh_free(m);
}

/* A sphere without one face: open, whatever its frame. */
static void checkRefusesAnOpenMesh(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  m->nfaces--;
  char err[BL_ERRLEN];
  CHECK(measure_check_bone_frame(m, err) == -1);
  CHECK_CONTAINS(err, "the mesh is open (3 boundary edges in 1 loops): sections cannot be measured; "
                      "close its holes first");
  mesh_free(m);
}

/* An elliptic cylinder 10 long, 2 by 1.2 across (a round one has no x and y axes), tilted about x:
 * measured up to MEASURE_MAX_TILT degrees, refused beyond with the tilt and the fix. */
static void checkRefusesALongAxisFarFromZ(void) {
  char err[BL_ERRLEN];
  static const int tilts[4] = {0, 19, 21, 60};
  for (int i = 0; i < 4; i++) {
    int deg = tilts[i];
    mesh_t *m = mesh_cylinder(1, 10, 32);
    mesh_scale(m, 1, 0.6, 1);
    mesh_rotate(m, (const double[3]){1, 0, 0}, deg, NULL);
    int status = measure_check_bone_frame(m, err);
    CHECK(status == (deg > MEASURE_MAX_TILT ? -1 : 0));
    if (deg == 60) {
      CHECK_CONTAINS(err, "the mesh is not in a bone frame: its long axis is 60 degrees from z");
      CHECK_CONTAINS(err, "m:transform(align.pca(m))");
    }
    mesh_free(m);
  }
}

/* A closed shape without a long axis: the reason is the principal axes'. */
static void checkRefusesAShapeWithoutAxes(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  char err[BL_ERRLEN];
  CHECK(measure_check_bone_frame(m, err) == -1);
  CHECK_CONTAINS(err, "principal axes are not defined");
  mesh_free(m);
}

/* The copy is Taubin's filter with the documented passes and weights, m is left as it was, and the noise
 * that widens extents is mostly gone. */
static void smoothedCopyIsTaubinOnACopy(void) {
  mesh_t *clean = synth_bone(SYNTH_STYLE_METATARSUS, 80, 8000, 0, 1), *m = mesh_copy(clean);
  char err[BL_ERRLEN];
  CHECK(synth_add_noise(m, 0.05, 2, err) == 0);
  mesh_t *before = mesh_copy(m);
  mesh_t *s = measure_smoothed_copy(m, err);
  CHECK(s != NULL && s != m);
  if (!s) return;
  CHECK(memcmp(m->vertices, before->vertices, 3 * m->nvertices * sizeof(double)) == 0);
  mesh_t *t = mesh_copy(m);
  CHECK(mesh_smooth_taubin(t, MEASURE_SMOOTHING, 0.5, -0.53, err) == 0);
  CHECK(s->nvertices == m->nvertices && s->nfaces == m->nfaces);
  CHECK(memcmp(s->faces, m->faces, 3 * m->nfaces * sizeof(uint32_t)) == 0);
  CHECK(memcmp(s->vertices, t->vertices, 3 * m->nvertices * sizeof(double)) == 0);
  double lo[3], hi[3], clo[3], chi[3], slo[3], shi[3];
  mesh_bbox(m, lo, hi);
  mesh_bbox(clean, clo, chi);
  mesh_bbox(s, slo, shi);
  double noisy = (hi[1] - lo[1]) - (chi[1] - clo[1]), smoothed = fabs((shi[1] - slo[1]) - (chi[1] - clo[1]));
  CHECK(noisy > 0.05);
  CHECK(smoothed < noisy / 2);
  mesh_free(t);
  mesh_free(s);
  mesh_free(before);
  mesh_free(m);
  mesh_free(clean);
}

int main(void) {
  RUN(checkAcceptsABoneInItsFrame);
  RUN(checkRefusesTooFewFaces);
  RUN(checkRefusesAnOpenMesh);
  RUN(checkRefusesALongAxisFarFromZ);
  RUN(checkRefusesAShapeWithoutAxes);
  RUN(smoothedCopyIsTaubinOnACopy);
  return TEST_SUMMARY();
}
