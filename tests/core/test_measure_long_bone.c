/* test_measure_long_bone: the long-bone parameters by their definitions: exact on tubes whose every
 * parameter is known, with the signs the definitions give, in the frame that the shape decides; the scan
 * measurement on synthetic bones; and the meshes that cannot be measured. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "measure.h"
#include "measure_long_bone.h"
#include "mesh_check.h"
#include "mesh_primitives.h"
#include "mesh_smooth.h"
#include "mesh_transform.h"
#include "synth_scan.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, size_t vertices, uint64_t seed) {
  return synth_bone(style, style == SYNTH_STYLE_FEMUR ? 200 : 80, vertices, 0.03, seed);
}

/* An elliptic tube along z from 0 to L, semi-axes a (x) and b (y), with rings every L / 100, so that every
 * section of the definitions is a ring, and 64 columns, so that the extremes of x and y are vertices. Its
 * rings are moved to give each angle a known value: above 0.8 L shifted in x by head_shear (z - 0.8 L),
 * below 0.2 L by tail_shear (0.2 L - z), bowed in y by bow sin(pi z / L), and turned below 0.2 L by
 * tail_turn degrees. Closed by a pole at each end. */
typedef struct tube {
  double a, b, L, head_shear, tail_shear, bow, tail_turn;
} tube_t;

#define TUBE_RINGS 101
#define TUBE_COLUMNS 64

static mesh_t *tube_mesh(const tube_t *t) {
  const size_t K = TUBE_RINGS, M = TUBE_COLUMNS, nv = K * M + 2;
  mesh_t *m = mesh_new(nv, 2 * (K - 1) * M + 2 * M);
  double *V = m->vertices;
  for (size_t k = 0; k < K; k++) {
    double f = (double)k / (double)(K - 1), z = f * t->L;
    double dx = f > 0.8 ? t->head_shear * (z - 0.8 * t->L) : f < 0.2 ? t->tail_shear * (0.2 * t->L - z) : 0;
    double dy = t->bow * sin(M_PI * f), turn = f <= 0.2 ? t->tail_turn * M_PI / 180 : 0;
    for (size_t j = 0; j < M; j++) {
      double th = 2 * M_PI * (double)j / (double)M, x = t->a * cos(th), y = t->b * sin(th);
      double *p = V + 3 * (k * M + j);
      p[0] = cos(turn) * x - sin(turn) * y + dx;
      p[1] = sin(turn) * x + cos(turn) * y + dy;
      p[2] = z;
    }
  }
  double *pole0 = V + 3 * K * M, *pole1 = pole0 + 3;
  pole0[0] = t->tail_shear * 0.2 * t->L, pole0[1] = 0, pole0[2] = 0;
  pole1[0] = t->head_shear * 0.2 * t->L, pole1[1] = 0, pole1[2] = t->L;
  uint32_t *F = m->faces;
  for (size_t k = 0; k + 1 < K; k++)
    for (size_t j = 0; j < M; j++) {
      uint32_t v00 = (uint32_t)(k * M + j), v01 = (uint32_t)(k * M + (j + 1) % M);
      uint32_t v10 = v00 + (uint32_t)M, v11 = v01 + (uint32_t)M;
      uint32_t q[6] = {v00, v01, v11, v00, v11, v10};
      memcpy(F, q, sizeof q);
      F += 6;
    }
  for (size_t j = 0; j < M; j++) {
    uint32_t a = (uint32_t)j, b = (uint32_t)((j + 1) % M), off = (uint32_t)((K - 1) * M);
    uint32_t q[6] = {(uint32_t)(K * M), b, a, (uint32_t)(K * M + 1), off + a, off + b};
    memcpy(F, q, sizeof q);
    F += 6;
  }
  return m;
}

static double radians(double degrees) { return degrees * M_PI / 180; }

static void asIsMeasuresAStraightTubeExactly(void) {
  tube_t t = {6, 4, 100, 0, 0, 0, 0};
  mesh_t *m = tube_mesh(&t);
  mesh_report_t r;
  char err[BL_ERRLEN];
  CHECK(mesh_check(m, &r, err) == 0);
  CHECK(r.closed && r.outward);
  mesh_translate(m, 3, -2, 10);
  long_bone_measurement_t ms;
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  const double *P = ms.params;
  CHECK_NEAR(P[LONG_BONE_LENGTH], 100, 1e-12);
  CHECK_NEAR(P[LONG_BONE_HEAD_WIDTH], 12, 1e-12);
  CHECK_NEAR(P[LONG_BONE_HEAD_HEIGHT], 8, 1e-12);
  CHECK_NEAR(P[LONG_BONE_TAIL_WIDTH], 12, 1e-12);
  CHECK_NEAR(P[LONG_BONE_TAIL_HEIGHT], 8, 1e-12);
  CHECK_NEAR(P[LONG_BONE_SHAFT_WIDTH], 12, 1e-9);
  CHECK_NEAR(P[LONG_BONE_SHAFT_HEIGHT], 8, 1e-9);
  for (int k = LONG_BONE_HEAD_ANGLE; k <= LONG_BONE_TWIST_ANGLE; k++) CHECK_NEAR(P[k], 0, 1e-9);
  CHECK_NEAR(ms.z0, 10, 1e-12);
  CHECK_NEAR(ms.z1, 110, 1e-12);
  CHECK_NEAR(ms.c50[0], 3, 1e-9);
  CHECK_NEAR(ms.c50[1], -2, 1e-9);
  CHECK_NEAR(ms.shaft[2], 1, 1e-12);
  CHECK_NEAR(ms.head_phi, 0, 1e-12);
  CHECK_NEAR(ms.tail_phi, 0, 1e-12);
  mesh_free(m);
}

/* Each angle has the value and the sign its definition gives: the proximal tip leaning toward +x, the
 * distal tip displaced toward +x, mid-shaft bowed toward +y, the tail turned counter-clockwise seen from
 * +z, are all positive. */
static void asIsAnglesHaveTheirDefinedSigns(void) {
  char err[BL_ERRLEN];
  long_bone_measurement_t ms;
  tube_t head = {6, 4, 100, tan(radians(10)), 0, 0, 0};
  mesh_t *m = tube_mesh(&head);
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK_NEAR(ms.params[LONG_BONE_HEAD_ANGLE], 10, 1e-9);
  CHECK_NEAR(ms.params[LONG_BONE_TAIL_ANGLE], 0, 1e-9);
  mesh_free(m);
  tube_t tail = {6, 4, 100, 0, tan(radians(5)), 0, 0};
  m = tube_mesh(&tail);
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK_NEAR(ms.params[LONG_BONE_TAIL_ANGLE], 5, 1e-9);
  CHECK_NEAR(ms.params[LONG_BONE_HEAD_ANGLE], 0, 1e-9);
  mesh_free(m);
  /* c(0.5) - c(0.25) = (0, 3 (1 - 1/sqrt 2), 25) and c(0.75) - c(0.5) its mirror in y */
  tube_t bow = {6, 4, 100, 0, 0, 3, 0};
  m = tube_mesh(&bow);
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK_NEAR(ms.params[LONG_BONE_BODY_ANGLE], 2 * atan(3 * (1 - sqrt(0.5)) / 25) * 180 / M_PI, 1e-9);
  mesh_free(m);
  tube_t turn = {6, 4, 100, 0, 0, 0, 20};
  m = tube_mesh(&turn);
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK_NEAR(ms.params[LONG_BONE_TWIST_ANGLE], 20, 1e-9);
  CHECK_NEAR(ms.tail_phi, radians(20), 1e-12);
  CHECK_NEAR(ms.head_phi, 0, 1e-12);
  mesh_free(m);
}

/* Widths, heights and the length are extents: a stretch along an axis multiplies only its own. */
static void asIsSizesAreExtents(void) {
  mesh_t *m = bone(SYNTH_STYLE_FEMUR, 6000, 2);
  long_bone_measurement_t a, b;
  char err[BL_ERRLEN];
  CHECK(measure_long_bone_as_is(m, &a, err) == 0);
  mesh_scale(m, 1.25, 1, 1);
  CHECK(measure_long_bone_as_is(m, &b, err) == 0);
  static const int widths[3] = {LONG_BONE_HEAD_WIDTH, LONG_BONE_TAIL_WIDTH, LONG_BONE_SHAFT_WIDTH};
  static const int kept[4] = {LONG_BONE_LENGTH, LONG_BONE_HEAD_HEIGHT, LONG_BONE_TAIL_HEIGHT,
                              LONG_BONE_SHAFT_HEIGHT};
  for (int i = 0; i < 3; i++) CHECK_NEAR(b.params[widths[i]], 1.25 * a.params[widths[i]], 1e-9);
  for (int i = 0; i < 4; i++) CHECK_NEAR(b.params[kept[i]], a.params[kept[i]], 1e-9);
  mesh_scale(m, 0.8, 1, 1.5);
  CHECK(measure_long_bone_as_is(m, &b, err) == 0);
  CHECK_NEAR(b.params[LONG_BONE_LENGTH], 1.5 * a.params[LONG_BONE_LENGTH], 1e-9);
  for (int i = 0; i < 3; i++) CHECK_NEAR(b.params[widths[i]], a.params[widths[i]], 1e-9);
  mesh_free(m);
}

/* The frame is the shape's: a tube turned 20 degrees about z, tilted 3 degrees and moved is put back where
 * it was made (the shaft along z, its major axis along x, c(0.5) on the z axis, z0 = 0). */
static void frameTurnsATurnedTubeBack(void) {
  tube_t t = {6, 4, 100, 0, 0, 0, 0};
  mesh_t *made = tube_mesh(&t), *m = mesh_copy(made);
  mesh_rotate(m, (const double[3]){0, 0, 1}, 20, NULL);
  mesh_rotate(m, (const double[3]){1, 0, 0}, 3, NULL);
  mesh_translate(m, 3, -2, 10);
  double M[16];
  char err[BL_ERRLEN];
  CHECK(measure_long_bone_frame(m, M, err) == 0);
  CHECK_NEAR(det3(M), 1, 1e-12);
  mesh_transform(m, M);
  double worst = 0;
  for (size_t i = 0; i < 3 * m->nvertices; i++) worst = fmax(worst, fabs(m->vertices[i] - made->vertices[i]));
  CHECK(worst < 1e-6);
  long_bone_measurement_t ms;
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK(measure_long_bone_frame_error(&ms) <= LONG_BONE_FRAME_TOLERANCE);
  mesh_free(made);
  mesh_free(m);
}

/* One step of the frame turns the measured shaft onto z and the head's direction onto x. */
static void frameStepUndoesTheMeasuredTurn(void) {
  tube_t t = {6, 4, 100, 0, 0, 0, 0};
  mesh_t *m = tube_mesh(&t);
  mesh_rotate(m, (const double[3]){0, 0, 1}, 30, NULL);
  long_bone_measurement_t ms;
  char err[BL_ERRLEN];
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK_NEAR(ms.head_phi, radians(30), 1e-12);
  CHECK_NEAR(measure_long_bone_frame_error(&ms), radians(30), 1e-12);
  double M[16];
  measure_long_bone_frame_step(&ms, M);
  CHECK_NEAR(M[0], cos(radians(30)), 1e-12); /* a turn by -30 degrees about z */
  CHECK_NEAR(M[1], sin(radians(30)), 1e-12);
  CHECK_NEAR(M[10], 1, 1e-12);
  mesh_transform(m, M);
  CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
  CHECK(measure_long_bone_frame_error(&ms) < 1e-12);
  mesh_free(m);
}

static void namesFollowTheEnum(void) {
  int n = 0;
  while (long_bone_param_names[n]) n++;
  CHECK(n == LONG_BONE_NPARAMS);
  CHECK(strcmp(long_bone_param_names[LONG_BONE_LENGTH], "length") == 0);
  CHECK(strcmp(long_bone_param_names[LONG_BONE_TAIL_HEIGHT], "tail_height") == 0);
  CHECK(strcmp(long_bone_param_names[LONG_BONE_TWIST_ANGLE], "twist_angle") == 0);
  CHECK(strcmp(long_bone_param_names[LONG_BONE_SHAFT_HEIGHT], "shaft_height") == 0);
}

static void measureRejectsEmptyAndFlatMeshes(void) {
  char err[BL_ERRLEN];
  long_bone_measurement_t ms;
  mesh_t *e = mesh_new(0, 0);
  CHECK(measure_long_bone_as_is(e, &ms, err) == -1);
  CHECK_CONTAINS(err, "empty mesh");
  mesh_free(e);
  double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  uint32_t f[] = {0, 1, 2};
  mesh_t *flat = mesh_from_arrays(v, 3, f, 1, err);
  CHECK(measure_long_bone_as_is(flat, &ms, err) == -1);
  CHECK_CONTAINS(err, "flat mesh");
  mesh_free(flat);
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

static void asIsAndFrameRejectWhatIsNoLongBone(void) {
  char err[BL_ERRLEN];
  double M[16];
  mesh_t *e = mesh_new(0, 0);
  CHECK(measure_long_bone_frame(e, M, err) == -1);
  CHECK_CONTAINS(err, "cannot measure an empty mesh");
  mesh_free(e);
  /* a box has no surface but its caps near its ends, and caps have no direction in xy */
  mesh_t *box = mesh_box(1, 1, 10);
  long_bone_measurement_t ms;
  CHECK(measure_long_bone_as_is(box, &ms, err) == -1);
  CHECK_CONTAINS(err, "the mesh has no surface in its head or tail region");
  mesh_free(box);
}

int main(void) {
  RUN(asIsMeasuresAStraightTubeExactly);
  RUN(asIsAnglesHaveTheirDefinedSigns);
  RUN(asIsSizesAreExtents);
  RUN(frameTurnsATurnedTubeBack);
  RUN(frameStepUndoesTheMeasuredTurn);
  RUN(namesFollowTheEnum);
  RUN(measureRejectsEmptyAndFlatMeshes);
  RUN(asIsAndFrameRejectWhatIsNoLongBone);
  RUN(measureMatchesTheDefinitions);
  RUN(measureIsTheSameAfterASmallTurnAndTilt);
  RUN(measureRejectsBadMeshes);
  return TEST_SUMMARY();
}
