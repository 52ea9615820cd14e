/* test_align: principal-axes frames, ICP pose recovery, mirror detection and measurement checks on synthetic
 * long bones with random poses. */
#include <math.h>
#include <stdlib.h>

#include "align_icp.h"
#include "align_pca.h"
#include "measure.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "rng.h"
#include "synth_long_bone.h"
#include "measure_long_bone.h"
#include "synth_scan.h"
#include "mesh_smooth.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, size_t vertices, uint64_t seed) {
  double P[LONG_BONE_NPARAMS];
  synth_options_t o;
  synth_options_defaults(&o);
  o.style = style;
  o.vertices = vertices;
  o.variation = 0.03;
  o.seed = seed;
  synth_long_bone_defaults(style, style == SYNTH_STYLE_FEMUR ? 200 : 80, P);
  char err[BL_ERRLEN];
  mesh_t *m = synth_long_bone(P, &o, err);
  if (!m) fprintf(stderr, "synth_long_bone: %s\n", err);
  return m;
}

static void random_pose(rng_t *r, double M[16]) {
  double ax[3] = {rng_normal(r), rng_normal(r), rng_normal(r)};
  double n = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
  for (int k = 0; k < 3; k++) ax[k] /= n;
  mesh_rotation_matrix(ax, 360 * rng_uniform(r) - 180, NULL, M);
  for (int k = 0; k < 3; k++) M[4 * k + 3] = 100 * rng_normal(r);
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

static double det3(const double M[16]) {
  return M[0] * (M[5] * M[10] - M[6] * M[9]) - M[1] * (M[4] * M[10] - M[6] * M[8]) +
         M[2] * (M[4] * M[9] - M[5] * M[8]);
}

static void pcaFrameIsRightHandedAndCentred(void) {
  mesh_t *m = bone(SYNTH_STYLE_FEMUR, 8000, 1);
  double M[16];
  char err[BL_ERRLEN];
  CHECK(align_pca(m, M, err) == 0);
  CHECK_NEAR(det3(M), 1, 1e-12);
  mesh_transform(m, M);
  align_frame_t f;
  CHECK(align_pca_frame(m, &f, err) == 0);
  for (int k = 0; k < 3; k++) CHECK_NEAR(f.centroid[k], 0, 1e-9);
  for (int a = 0; a < 3; a++) CHECK_NEAR(fabs(f.axes[a][a]), 1, 1e-9);
  CHECK(f.variance[2] > f.variance[0] && f.variance[0] > f.variance[1]);
  mesh_free(m);
}

/* The femur's proximal end goes to +z whatever its pose: the sign is the shape's, not the input's. */
static void pcaPutsTheFemurHeadUp(void) {
  rng_t r;
  rng_seed(&r, 11);
  for (int s = 1; s <= 4; s++) {
    mesh_t *m = bone(SYNTH_STYLE_FEMUR, 8000, (uint64_t)s);
    double P[16], M[16], T[16];
    random_pose(&r, P);
    char err[BL_ERRLEN];
    mesh_t *posed = mesh_copy(m);
    mesh_transform(posed, P);
    CHECK(align_pca(posed, M, err) == 0);
    align_mat_mul(M, P, T); /* canonical -> frame */
    CHECK(T[10] > 0.99);     /* canonical +z is the frame's +z */
    mesh_free(posed);
    mesh_free(m);
  }
}

/* The plateau rule puts the metatarsus's proximal end up, on every one of 20 bones (the moment rule does
 * not: about half); and the femur's moment rule is not the plateau's (that would put its head down). */
static void pcaPlateauPutsTheMetatarsusHeadUp(void) {
  rng_t r;
  rng_seed(&r, 12);
  int moment_right = 0;
  for (int s = 1; s <= 20; s++) {
    mesh_t *m = bone(SYNTH_STYLE_METATARSUS, 5000, (uint64_t)s);
    double P[16], M[16], T[16];
    random_pose(&r, P);
    char err[BL_ERRLEN];
    mesh_transform(m, P);
    align_frame_t f;
    CHECK(align_pca_frame_rule(m, ALIGN_PROXIMAL_PLATEAU, &f, err) == 0);
    align_frame_matrix(&f, M);
    align_mat_mul(M, P, T);
    CHECK(T[10] > 0.99);
    CHECK(f.plateau > 1.5 && !(f.ambiguous & 4));
    CHECK(align_pca(m, M, err) == 0);
    align_mat_mul(M, P, T);
    moment_right += T[10] > 0.99;
    mesh_free(m);
  }
  fprintf(stderr, "metatarsus: the moment rule puts the head up on %d of 20\n", moment_right);
  mesh_t *femur = bone(SYNTH_STYLE_FEMUR, 5000, 1);
  align_frame_t f;
  char err[BL_ERRLEN];
  CHECK(align_pca_frame_rule(femur, ALIGN_PROXIMAL_PLATEAU, &f, err) == 0);
  CHECK(f.axes[2][2] < -0.99); /* the femur's rounded head is not a plateau */
  mesh_free(femur);
}

static void pcaRejectsShapesWithoutAxes(void) {
  char err[BL_ERRLEN];
  double M[16];
  mesh_t *e = mesh_new(0, 0);
  CHECK(align_pca(e, M, err) == -1);
  CHECK_CONTAINS(err, "no area");
  mesh_t *s = mesh_icosphere(10, 3);
  CHECK(align_pca(s, M, err) == -1);
  CHECK_CONTAINS(err, "principal axes are not defined");
  mesh_free(e);
  mesh_free(s);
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

static void measureMatchesTheDefinitions(void) {
  mesh_t *m = bone(SYNTH_STYLE_FEMUR, 8000, 1);
  double P[LONG_BONE_NPARAMS];
  long_bone_measurement_t ms;
  char err[BL_ERRLEN];
  CHECK(measure_long_bone(m, P, err) == 0);
  /* exactly the definitions on the Taubin-smoothed copy in its own canonical frame ... */
  mesh_t *s = mesh_copy(m);
  CHECK(mesh_smooth_taubin(s, MEASURE_SMOOTHING, 0.5, -0.53, err) == 0);
  double F[16];
  CHECK(measure_long_bone_frame(s, F, err) == 0);
  mesh_transform(s, F);
  CHECK(measure_long_bone_as_is(s, &ms, err) == 0);
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) CHECK(P[k] == ms.params[k]);
  /* ... which on a clean bone is within 0.5% (sizes) and 0.3 degree (angles) of the unsmoothed values */
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
    int angle = k == LONG_BONE_HEAD_ANGLE || k == LONG_BONE_TAIL_ANGLE || k == LONG_BONE_BODY_ANGLE || k == LONG_BONE_TWIST_ANGLE;
    CHECK_NEAR(P[k], ms.params[k], angle ? 0.3 : 0.005 * fabs(ms.params[k]));
  }
  mesh_free(s);
  mesh_free(m);
}

/* The frame is the bone's own: a turn about the long axis and a tilt of it, as an alignment onto another
 * bone leaves, change no parameter (they changed widths by 2.6% and head and tail angles by 2 degrees). */
static void measureIsTheSameAfterASmallTurnAndTilt(void) {
  for (int style = 0; style < SYNTH_NSTYLES; style++) {
    mesh_t *m = bone((synth_style_t)style, 8000, 3);
    double P[LONG_BONE_NPARAMS], Q[LONG_BONE_NPARAMS];
    char err[BL_ERRLEN];
    CHECK(measure_long_bone(m, P, err) == 0);
    mesh_rotate(m, (const double[3]){0, 0, 1}, 2.5, NULL);
    mesh_rotate(m, (const double[3]){0, 1, 0}, -2, NULL);
    mesh_rotate(m, (const double[3]){1, 0, 0}, 1.5, NULL);
    mesh_translate(m, 3, -4, 5);
    CHECK(measure_long_bone(m, Q, err) == 0);
    for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
      int angle = k >= LONG_BONE_HEAD_ANGLE && k <= LONG_BONE_TWIST_ANGLE;
      CHECK_NEAR(Q[k], P[k], angle ? 1e-3 : 1e-5 * P[k]);
    }
    mesh_free(m);
  }
}

static void measureRejectsBadMeshes(void) {
  char err[BL_ERRLEN];
  double P[LONG_BONE_NPARAMS];
  mesh_t *tiny = mesh_box(1, 1, 1);
  CHECK(measure_long_bone(tiny, P, err) == -1);
  CHECK_CONTAINS(err, "too small to measure (12 faces");
  mesh_t *m = bone(SYNTH_STYLE_METATARSUS, 4000, 1);
  mesh_rotate(m, (const double[3]){1, 0, 0}, 60, NULL);
  CHECK(measure_long_bone(m, P, err) == -1);
  CHECK_CONTAINS(err, "not in a bone frame: its long axis is 60 degrees from z");
  CHECK_CONTAINS(err, "align.pca");
  mesh_t *open = synth_punch_holes(m, 2, 3, 1, err);
  CHECK(open != NULL);
  if (open) {
    CHECK(measure_long_bone(open, P, err) == -1);
    CHECK_CONTAINS(err, "the mesh is open");
  }
  mesh_free(tiny);
  mesh_free(m);
  mesh_free(open);
}

int main(void) {
  RUN(pcaFrameIsRightHandedAndCentred);
  RUN(pcaPutsTheFemurHeadUp);
  RUN(pcaPlateauPutsTheMetatarsusHeadUp);
  RUN(pcaRejectsShapesWithoutAxes);
  RUN(icpRecoversRandomPoses);
  RUN(icpDetectsAMirroredBone);
  RUN(icpWithScale);
  RUN(icpRejectsBadInput);
  RUN(measureMatchesTheDefinitions);
  RUN(measureIsTheSameAfterASmallTurnAndTilt);
  RUN(measureRejectsBadMeshes);
  return TEST_SUMMARY();
}
