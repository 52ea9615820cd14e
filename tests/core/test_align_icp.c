/* test_align_icp: ICP pose recovery on synthetic long bones with random poses, mirror detection, scale, a
 * given start, and the refused inputs. */
#include <math.h>
#include <stdlib.h>

#include "align_icp.h"
#include "align_pca.h"
#include "fixtures.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "rng.h"
#include "synth_scan.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, size_t vertices, uint64_t seed) {
  return synth_bone(style, style == SYNTH_STYLE_FEMUR ? 200 : 80, vertices, 0.03, seed);
}

/* rotation angle (degrees) of A^-1 B and the largest displacement (mm) between A p and B p over m */
static void pose_error(const double A[16], const double B[16], const mesh_t *m, double *deg, double *mm) {
  double Ai[16], E[16];
  align_mat_inverse_similarity(A, Ai);
  align_mat_mul(Ai, B, E);
  *deg = acos(fmin(1, (E[0] + E[5] + E[10] - 1) / 2)) * 180 / M_PI;
  *mm = 0;
  for (size_t i = 0; i < m->nvertices; i++) {
    double p[3], q[3];
    align_mat_apply(A, m->vertices + 3 * i, p);
    align_mat_apply(B, m->vertices + 3 * i, q);
    double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    if (d > *mm) *mm = d;
  }
}

/* A bone and a re-sampled, noisy, randomly posed copy: the pose comes back within 0.5 degree and 0.2 mm. */
static void icpRecoversRandomPoses(void) {
  rng_t r;
  rng_seed(&r, 5);
  double worst_deg = 0, worst_mm = 0;
  for (int style = 0; style < 2; style++)
    for (int s = 1; s <= 4; s++) {
      mesh_t *clean = bone((synth_style_t)style, 10000, (uint64_t)s);
      mesh_t *scan = bone((synth_style_t)style, 7000 + 1500 * (size_t)s, (uint64_t)s);
      char err[BL_ERRLEN];
      CHECK(synth_add_noise(scan, 0.05, (uint64_t)s, err) == 0);
      double P[16];
      random_pose(&r, P);
      mesh_transform(scan, P);
      align_icp_options_t o;
      align_icp_defaults(&o);
      align_icp_result_t res;
      CHECK(align_icp(clean, scan, &o, &res, err) == 0);
      double deg, mm;
      pose_error(P, res.transform, clean, &deg, &mm);
      CHECK(deg < 0.5);
      CHECK(mm < 0.2);
      CHECK(!res.mirrored);
      CHECK(res.rms < 0.1);
      if (deg > worst_deg) worst_deg = deg;
      if (mm > worst_mm) worst_mm = mm;
      mesh_free(clean);
      mesh_free(scan);
    }
  fprintf(stderr, "icp pose error: worst %.4f degree, %.4f mm\n", worst_deg, worst_mm);
}

/* A femur mirrored in x and posed: found as mirrored with `mirror`, and not without. */
static void icpDetectsAMirroredBone(void) {
  mesh_t *right = bone(SYNTH_STYLE_FEMUR, 8000, 2);
  mesh_t *left = bone(SYNTH_STYLE_FEMUR, 6000, 3);
  mesh_mirror(left, 0);
  rng_t r;
  rng_seed(&r, 3);
  double P[16];
  random_pose(&r, P);
  mesh_transform(left, P);
  align_icp_options_t o;
  align_icp_defaults(&o);
  o.mirror = 1;
  align_icp_result_t res, plain;
  char err[BL_ERRLEN];
  CHECK(align_icp(left, right, &o, &res, err) == 0);
  CHECK(res.mirrored);
  CHECK(det3(res.transform) < 0);
  o.mirror = 0;
  CHECK(align_icp(left, right, &o, &plain, err) == 0);
  CHECK(!plain.mirrored);
  /* the same bone on the same side is not mirrored by chance; and the mirror is undone exactly: mirrored
   * back, the left bone fits the right one as well as the same bone unmirrored does, and clearly better
   * than without the mirror (measured: 0.3461, 0.3459 and 0.6651 mm) */
  mesh_t *again = bone(SYNTH_STYLE_FEMUR, 6000, 3);
  o.mirror = 1;
  align_icp_result_t same;
  CHECK(align_icp(again, right, &o, &same, err) == 0);
  CHECK(!same.mirrored);
  CHECK(fabs(res.rms - same.rms) < 0.01 * same.rms);
  CHECK(plain.rms > 1.5 * res.rms);
  mesh_free(right);
  mesh_free(left);
  mesh_free(again);
}

static void icpWithScale(void) {
  mesh_t *a = bone(SYNTH_STYLE_METATARSUS, 6000, 1), *b = bone(SYNTH_STYLE_METATARSUS, 8000, 1);
  mesh_scale(b, 1.2, 1.2, 1.2);
  mesh_rotate(b, (const double[3]){0, 1, 0}, 30, NULL);
  align_icp_options_t o;
  align_icp_defaults(&o);
  o.scale = 1;
  align_icp_result_t res;
  char err[BL_ERRLEN];
  CHECK(align_icp(a, b, &o, &res, err) == 0);
  CHECK_NEAR(res.scale, 1.2, 1e-3);
  CHECK(res.rms < 0.05);
  mesh_free(a);
  mesh_free(b);
}

static void icpRejectsBadInput(void) {
  mesh_t *a = bone(SYNTH_STYLE_METATARSUS, 3000, 1), *e = mesh_new(0, 0);
  align_icp_options_t o;
  align_icp_defaults(&o);
  align_icp_result_t res;
  char err[BL_ERRLEN];
  CHECK(align_icp(e, a, &o, &res, err) == -1);
  CHECK_CONTAINS(err, "moving mesh: the mesh has no area");
  CHECK(align_icp(a, e, &o, &res, err) == -1);
  CHECK_CONTAINS(err, "fixed mesh");
  o.trim = 0.95;
  CHECK(align_icp(a, a, &o, &res, err) == -1);
  CHECK_CONTAINS(err, "trim must be between 0 and 0.9");
  mesh_free(a);
  mesh_free(e);
}

/* With a start given (init), no PCA start is tried: the refinement alone takes it to the pose. */
static void icpFromAGivenStartTriesNoOther(void) {
  mesh_t *a = bone(SYNTH_STYLE_FEMUR, 6000, 1), *b = mesh_copy(a);
  mesh_rotate(b, (const double[3]){0, 0, 1}, 3, NULL);
  mesh_translate(b, 1, 2, 3);
  double P[16], init[16] = {1, 0, 0, 1.5, 0, 1, 0, 1.5, 0, 0, 1, 2.5, 0, 0, 0, 1};
  mesh_rotation_matrix((const double[3]){0, 0, 1}, 3, NULL, P);
  P[3] = 1, P[7] = 2, P[11] = 3;
  align_icp_options_t o;
  align_icp_defaults(&o);
  o.init = init;
  align_icp_result_t res;
  char err[BL_ERRLEN];
  CHECK(align_icp(a, b, &o, &res, err) == 0);
  CHECK(res.start == -1 && res.nstarts == 0);
  double deg, mm;
  pose_error(P, res.transform, a, &deg, &mm);
  CHECK(deg < 0.05);
  CHECK(mm < 0.05);
  CHECK(res.rms < 0.01);
  mesh_free(a);
  mesh_free(b);
}

/* issue 16: three fins on one edge do not pin the point-to-plane step, whose free directions took steps that
 * grew without bound (on a femur: 81 s, an RMS of 3e18 mm, a translation of 1e15 mm, and no error). The
 * iteration now ends as soon as the points are ten sizes of the meshes away, with the reason. */
static void icpThatDivergesEndsWithAnError(void) {
  const double v[] = {0, 0, 0, 0, 0, 1, 1, 0, 0, -1, 0, 0, 0, 1, 0};
  const uint32_t f[] = {0, 1, 2, 0, 1, 3, 0, 1, 4};
  mesh_t *fins = mesh_from_arrays(v, 5, f, 3, NULL), *box = mesh_box(200, 50, 40);
  align_icp_options_t o;
  align_icp_defaults(&o);
  align_icp_result_t r;
  char err[BL_ERRLEN] = "";
  CHECK(align_icp(fins, box, &o, &r, err) == -1);
  CHECK_CONTAINS(err, "icp diverges from every start: the RMS distance of its kept correspondences grew from ");
  CHECK_CONTAINS(err, " mm, more than 10 times the size of the meshes (a moving mesh that is flat, thin or a few "
                      "triangles does not pin its position)");
  /* a start that puts the points far away, or is not a transform */
  double far[16] = {1, 0, 0, 1e5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  o.init = far;
  CHECK(align_icp(fins, box, &o, &r, err) == -1);
  CHECK_CONTAINS(err, "icp diverges: the RMS distance of its kept correspondences is 9.99e+04 mm at the start, more than 10 "
                      "times the size of the meshes");
  far[3] = NAN;
  CHECK(align_icp(fins, box, &o, &r, err) == -1);
  CHECK_CONTAINS(err, "icp diverges: its transform is not finite");
  mesh_free(fins);
  mesh_free(box);
}

static void icpRejectsBadOptions(void) {
  mesh_t *a = bone(SYNTH_STYLE_METATARSUS, 3000, 1);
  align_icp_options_t o;
  align_icp_result_t res;
  char err[BL_ERRLEN];
  align_icp_defaults(&o);
  o.samples = 5;
  CHECK(align_icp(a, a, &o, &res, err) == -1);
  CHECK_CONTAINS(err, "invalid icp options (samples and coarse samples at least 10");
  align_icp_defaults(&o);
  o.tolerance = 0;
  CHECK(align_icp(a, a, &o, &res, err) == -1);
  CHECK_CONTAINS(err, "tolerance positive");
  align_icp_defaults(&o);
  o.mirror_margin = 1;
  CHECK(align_icp(a, a, &o, &res, err) == -1);
  CHECK_CONTAINS(err, "mirror margin in [0, 1)");
  mesh_free(a);
}

int main(void) {
  RUN(icpRecoversRandomPoses);
  RUN(icpDetectsAMirroredBone);
  RUN(icpWithScale);
  RUN(icpRejectsBadInput);
  RUN(icpFromAGivenStartTriesNoOther);
  RUN(icpThatDivergesEndsWithAnError);
  RUN(icpRejectsBadOptions);
  return TEST_SUMMARY();
}
