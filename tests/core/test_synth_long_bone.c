/* test_synth_long_bone: the long-bone generator: closed, manifold and outward, reproducible bit for bit, on
 * its parameters (by the definitions of measure_long_bone.h) at every resolution, and its refusals. */
#include <stdlib.h>
#include <time.h>

#include "fixtures.h"
#include "measure_long_bone.h"
#include "mesh_check.h"
#include "mesh_geometry.h"
#include "rng.h"
#include "synth_long_bone.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, double length, size_t n, double variation, uint64_t seed) {
  return synth_bone(style, length, n, variation, seed);
}

static void check_valid(const mesh_t *m) {
  mesh_report_t r;
  char err[BL_ERRLEN];
  CHECK(mesh_check(m, &r, err) == 0);
  CHECK(r.closed);
  CHECK(r.oriented);
  CHECK(r.nonmanifold_edges == 0);
  CHECK(r.nonmanifold_vertices == 0);
  CHECK(r.degenerate_faces == 0);
  CHECK(r.duplicate_vertices == 0);
  CHECK(r.components == 1);
  CHECK(r.nonfinite == 0);
  CHECK(mesh_volume(m) > 0);
}

static void longBoneIsClosedManifoldOutward(void) {
  for (int style = 0; style < SYNTH_NSTYLES; style++)
    for (uint64_t seed = 1; seed <= 4; seed++) {
      mesh_t *m = bone((synth_style_t)style, style ? 200 : 80, 6000, 0.04, seed);
      CHECK(m != NULL);
      if (m) check_valid(m);
      mesh_free(m);
    }
}

static void longBoneIsReproducibleBitForBit(void) {
  mesh_t *a = bone(SYNTH_STYLE_FEMUR, 210, 20000, 0.03, 7), *b = bone(SYNTH_STYLE_FEMUR, 210, 20000, 0.03, 7);
  mesh_t *c = bone(SYNTH_STYLE_FEMUR, 210, 20000, 0.03, 8);
  CHECK(a && b && c);
  if (a && b && c) {
    CHECK(a->nvertices == b->nvertices && a->nfaces == b->nfaces);
    CHECK(memcmp(a->vertices, b->vertices, a->nvertices * 3 * sizeof(double)) == 0);
    CHECK(memcmp(a->faces, b->faces, a->nfaces * 3 * sizeof(uint32_t)) == 0);
    CHECK(memcmp(a->vertices, c->vertices, a->nvertices * 3 * sizeof(double)) != 0); /* another seed */
  }
  mesh_free(a);
  mesh_free(b);
  mesh_free(c);
}

/* Random parameter sets around each style's typical bone, measured by the definitions. */
static void longBoneHitsItsParameters(void) {
  rng_t r;
  rng_seed(&r, 42);
  for (int trial = 0; trial < 12; trial++) {
    synth_style_t style = (synth_style_t)(trial % 2);
    double P[LONG_BONE_NPARAMS];
    synth_long_bone_defaults(style, style ? 180 + 50 * rng_uniform(&r) : 70 + 20 * rng_uniform(&r), P);
    for (int k = 1; k < LONG_BONE_NPARAMS; k++) {
      int angle = k >= LONG_BONE_HEAD_ANGLE && k <= LONG_BONE_TWIST_ANGLE;
      P[k] = angle ? P[k] + 4 * rng_normal(&r) : P[k] * (1 + 0.08 * rng_normal(&r));
    }
    synth_options_t o;
    synth_options_defaults(&o);
    o.style = style;
    o.vertices = trial < 6 ? 5000 : 30000;
    o.variation = 0.03;
    o.seed = (uint64_t)trial;
    char err[BL_ERRLEN] = "";
    mesh_t *m = synth_long_bone(P, &o, err);
    CHECK(m != NULL);
    if (!m) {
      fprintf(stderr, "trial %d: %s\n", trial, err);
      continue;
    }
    long_bone_measurement_t ms;
    CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
    for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
      int angle = k >= LONG_BONE_HEAD_ANGLE && k <= LONG_BONE_TWIST_ANGLE;
      double tol = angle ? 0.03 : k == LONG_BONE_LENGTH ? 1e-9 * P[k] : 3e-4 * P[k];
      CHECK_NEAR(ms.params[k], P[k], tol);
    }
    /* the canonical frame */
    double lo[3], hi[3];
    mesh_bbox(m, lo, hi);
    CHECK_NEAR(lo[2], 0, 1e-9);
    CHECK_NEAR(hi[2], P[LONG_BONE_LENGTH], 1e-9);

    CHECK_NEAR(ms.c50[0], 0, 1e-3);
    CHECK_NEAR(ms.c50[1], 0, 1e-3);
    CHECK(measure_long_bone_frame_error(&ms) < 1e-9); /* the shaft axis along z, the head's direction along x */
    mesh_free(m);
  }
}

/* The twist is fitted to its definition like every other parameter, with or without variation, to 30
 * degrees either way (at 40 a metatarsus tail cannot have its width and height: they are extents along x
 * and y of a section turned that far). */
static void longBoneHitsItsTwist(void) {
  for (int style = 0; style < SYNTH_NSTYLES; style++)
    for (int twist = -30; twist <= 30; twist += 15) {
      double P[LONG_BONE_NPARAMS];
      synth_options_t o;
      synth_options_defaults(&o);
      o.style = (synth_style_t)style;
      o.vertices = 8000;
      o.variation = twist % 30 ? 0.05 : 0;
      o.seed = (uint64_t)(twist + 100);
      synth_long_bone_defaults(o.style, style ? 200 : 80, P);
      P[LONG_BONE_TWIST_ANGLE] = twist;
      char err[BL_ERRLEN];
      mesh_t *m = synth_long_bone(P, &o, err);
      CHECK(m != NULL);
      if (!m) {
        fprintf(stderr, "twist %d: %s\n", twist, err);
        continue;
      }
      long_bone_measurement_t ms;
      CHECK(measure_long_bone_as_is(m, &ms, err) == 0);
      CHECK_NEAR(ms.params[LONG_BONE_TWIST_ANGLE], twist, 0.03);
      CHECK_NEAR(ms.head_phi, 0, 1e-9);
      mesh_free(m);
    }
}

static void longBoneResolutionFollowsVertices(void) {
  static const size_t ns[] = {5000, 20000, 200000};
  for (size_t i = 0; i < 3; i++) {
    clock_t t0 = clock();
    struct timespec w0, w1;
    timespec_get(&w0, TIME_UTC);
    mesh_t *m = bone(SYNTH_STYLE_METATARSUS, 80, ns[i], 0.03, 1);
    timespec_get(&w1, TIME_UTC);
    CHECK(m != NULL);
    if (!m) continue;
    double wall = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    fprintf(stderr, "  %zu vertices asked, %zu made, %.3f s wall, %.3f s cpu\n", ns[i], m->nvertices, wall,
            (double)(clock() - t0) / CLOCKS_PER_SEC);
    CHECK(fabs((double)m->nvertices - (double)ns[i]) <= 0.01 * (double)ns[i]);
    CHECK(m->nfaces == 2 * m->nvertices - 4); /* a closed genus-0 triangle mesh */
    mesh_free(m);
  }
}

static void longBoneRejectsBadParameters(void) {
  double P[LONG_BONE_NPARAMS];
  synth_options_t o;
  synth_options_defaults(&o);
  char err[BL_ERRLEN];
  synth_long_bone_defaults(SYNTH_STYLE_METATARSUS, 80, P);
  P[LONG_BONE_LENGTH] = -1;
  CHECK(synth_long_bone(P, &o, err) == NULL);
  CHECK_CONTAINS(err, "parameter 'length' must be positive");
  synth_long_bone_defaults(SYNTH_STYLE_METATARSUS, 80, P);
  P[LONG_BONE_TAIL_HEIGHT] = NAN;
  CHECK(synth_long_bone(P, &o, err) == NULL);
  CHECK_CONTAINS(err, "parameter 'tail_height' must be a finite number");
  synth_long_bone_defaults(SYNTH_STYLE_METATARSUS, 80, P);
  P[LONG_BONE_HEAD_WIDTH] = 100;
  CHECK(synth_long_bone(P, &o, err) == NULL);
  CHECK_CONTAINS(err, "'head_width' (100 mm) must be at most half the length (80 mm)");
  synth_long_bone_defaults(SYNTH_STYLE_METATARSUS, 80, P);
  P[LONG_BONE_SHAFT_WIDTH] = 20;
  CHECK(synth_long_bone(P, &o, err) == NULL);
  CHECK_CONTAINS(err, "'shaft_width' (20 mm) must be less than 'head_width'");
  synth_long_bone_defaults(SYNTH_STYLE_METATARSUS, 80, P);
  P[LONG_BONE_BODY_ANGLE] = 50;
  CHECK(synth_long_bone(P, &o, err) == NULL);
  CHECK_CONTAINS(err, "'body_angle' (50 degrees) must be between -30 and 30");
  synth_long_bone_defaults(SYNTH_STYLE_METATARSUS, 80, P);
  o.vertices = 10;
  CHECK(synth_long_bone(P, &o, err) == NULL);
  CHECK_CONTAINS(err, "option 'vertices' must be between 500 and 4000000 (got 10)");
}

/* Sizes scale with the length, angles do not. */
static void defaultsScaleSizesNotAngles(void) {
  for (int style = 0; style < SYNTH_NSTYLES; style++) {
    double a[LONG_BONE_NPARAMS], b[LONG_BONE_NPARAMS];
    synth_long_bone_defaults((synth_style_t)style, 100, a);
    synth_long_bone_defaults((synth_style_t)style, 250, b);
    CHECK(a[LONG_BONE_LENGTH] == 100 && b[LONG_BONE_LENGTH] == 250);
    for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
      int angle = k >= LONG_BONE_HEAD_ANGLE && k <= LONG_BONE_TWIST_ANGLE;
      CHECK_NEAR(b[k], angle ? a[k] : 2.5 * a[k], 1e-12);
    }
  }
}

static void validateRefusesBadOptionsAndTwists(void) {
  double P[LONG_BONE_NPARAMS];
  synth_options_t o;
  char err[BL_ERRLEN];
  synth_long_bone_defaults(SYNTH_STYLE_FEMUR, 200, P);
  synth_options_defaults(&o);
  CHECK(synth_long_bone_validate(P, &o, err) == 0);
  o.style = SYNTH_NSTYLES;
  CHECK(synth_long_bone_validate(P, &o, err) == -1);
  CHECK_CONTAINS(err, "unknown bone style 2");
  synth_options_defaults(&o);
  o.variation = 0.3;
  CHECK(synth_long_bone_validate(P, &o, err) == -1);
  CHECK_CONTAINS(err, "option 'variation' must be between 0 and 0.2 (got 0.3)");
  synth_options_defaults(&o);
  P[LONG_BONE_TWIST_ANGLE] = 35; /* the twist may go to 40 degrees, the other angles to 30 */
  CHECK(synth_long_bone_validate(P, &o, err) == 0);
  P[LONG_BONE_TWIST_ANGLE] = -41;
  CHECK(synth_long_bone_validate(P, &o, err) == -1);
  CHECK_CONTAINS(err, "parameter 'twist_angle' (-41 degrees) must be between -40 and 40");
}

int main(void) {
  RUN(longBoneIsClosedManifoldOutward);
  RUN(longBoneIsReproducibleBitForBit);
  RUN(longBoneHitsItsParameters);
  RUN(longBoneHitsItsTwist);
  RUN(longBoneResolutionFollowsVertices);
  RUN(longBoneRejectsBadParameters);
  RUN(defaultsScaleSizesNotAngles);
  RUN(validateRefusesBadOptionsAndTwists);
  return TEST_SUMMARY();
}
