/* test_align_pca: principal-axes frames: right-handed and centred, signs decided by the shape (the femur's
 * head up by moments, the metatarsus's by its plateau), exact surface moments, and the 4x4 helpers. */
#include <math.h>
#include <stdlib.h>

#include "align_pca.h"
#include "fixtures.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "rng.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, size_t vertices, uint64_t seed) {
  return synth_bone(style, style == SYNTH_STYLE_FEMUR ? 200 : 80, vertices, 0.03, seed);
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

/* A 2 by 1 by 3 box: the moments are exact integrals over the surface, so the variances are the box's own
 * (a face of sides u, v at distance d from the centre adds u v d^2 along its normal, and u v u^2 / 12 along
 * its side u); it is symmetric, so no third moment decides a sign, and the axes stay the mesh's own. */
static void pcaBoxHasItsSurfaceMomentsAndKeepsItsAxes(void) {
  mesh_t *m = mesh_box(2, 1, 3);
  mesh_translate(m, 5, 6, 7);
  align_frame_t f;
  char err[BL_ERRLEN];
  CHECK(align_pca_frame(m, &f, err) == 0);
  CHECK_NEAR(f.area, 22, 1e-12);
  CHECK_NEAR(f.centroid[0], 5, 1e-12);
  CHECK_NEAR(f.centroid[1], 6, 1e-12);
  CHECK_NEAR(f.centroid[2], 7, 1e-12);
  /* along z (3): 2 (2 * 1) 1.5^2 + 2 (1 * 3 + 2 * 3) 3^2 / 12 = 22.5, over the area 22 */
  CHECK_NEAR(f.variance[2], 22.5 / 22, 1e-12);
  CHECK_NEAR(f.variance[0], (2 * 3 * 1.0 + (2 + 6) * 4 / 12.0 * 2) / 22, 1e-12);
  CHECK_NEAR(f.variance[1], (2 * 6 * 0.25 + (2 + 3) / 12.0 * 2) / 22, 1e-12);
  CHECK((f.ambiguous & 1) && (f.ambiguous & 4));
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < 3; k++) CHECK_NEAR(f.axes[a][k], a == k, 1e-12);
  double M[16], o[3];
  align_frame_matrix(&f, M);
  align_mat_apply(M, f.centroid, o);
  for (int k = 0; k < 3; k++) CHECK_NEAR(o[k], 0, 1e-12);
  mesh_free(m);
}

/* R diag(1, 2, 3) R^T comes apart into ascending values and unit, right-handed eigenvectors. */
static void eigen3FindsTheValuesAndARightHandedBasis(void) {
  double R[16];
  mesh_rotation_matrix((const double[3]){0.48, 0.6, 0.64}, 37, NULL, R);
  const double d[3] = {3, 1, 2};
  double A[9] = {0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) A[3 * i + j] += R[4 * i + k] * d[k] * R[4 * j + k];
  double values[3], vectors[3][3];
  align_eigen3(A, values, vectors);
  CHECK_NEAR(values[0], 1, 1e-12);
  CHECK_NEAR(values[1], 2, 1e-12);
  CHECK_NEAR(values[2], 3, 1e-12);
  for (int k = 0; k < 3; k++) {
    const double *v = vectors[k];
    CHECK_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1, 1e-12);
    for (int i = 0; i < 3; i++) /* A v = value v */
      CHECK_NEAR(A[3 * i] * v[0] + A[3 * i + 1] * v[1] + A[3 * i + 2] * v[2], values[k] * v[i], 1e-12);
  }
  const double *x = vectors[0], *y = vectors[1], *z = vectors[2];
  CHECK_NEAR(x[1] * y[2] - x[2] * y[1], z[0], 1e-12); /* x cross y = z */
  CHECK_NEAR(x[2] * y[0] - x[0] * y[2], z[1], 1e-12);
  CHECK_NEAR(x[0] * y[1] - x[1] * y[0], z[2], 1e-12);
}

/* The inverse of a similarity undoes it; the product applies the right factor first. */
static void matrixHelpersComposeAndInvert(void) {
  double R[16], S[16], inv[16], I[16];
  mesh_rotation_matrix((const double[3]){0, 0, 1}, 90, NULL, R);
  for (int k = 0; k < 16; k++) S[k] = k % 5 == 0 && k < 15 ? 2 : 0; /* scale 2 */
  S[15] = 1;
  S[3] = 1, S[7] = 2, S[11] = 3;
  double M[16], p[3];
  align_mat_mul(S, R, M); /* rotate, then scale and translate */
  align_mat_apply(M, (const double[3]){1, 0, 0}, p);
  CHECK_NEAR(p[0], 1, 1e-12); /* (1, 0, 0) -> (0, 1, 0) -> (0, 2, 0) + (1, 2, 3) */
  CHECK_NEAR(p[1], 4, 1e-12);
  CHECK_NEAR(p[2], 3, 1e-12);
  align_mat_inverse_similarity(M, inv);
  align_mat_mul(inv, M, I);
  for (int k = 0; k < 16; k++) CHECK_NEAR(I[k], k % 5 == 0, 1e-12);
}

int main(void) {
  RUN(pcaFrameIsRightHandedAndCentred);
  RUN(pcaPutsTheFemurHeadUp);
  RUN(pcaPlateauPutsTheMetatarsusHeadUp);
  RUN(pcaRejectsShapesWithoutAxes);
  RUN(pcaBoxHasItsSurfaceMomentsAndKeepsItsAxes);
  RUN(eigen3FindsTheValuesAndARightHandedBasis);
  RUN(matrixHelpersComposeAndInvert);
  return TEST_SUMMARY();
}
