/* test_synth: the long-bone generator, its measurement, scan defects and the random generator. */
#include <stdlib.h>
#include <time.h>

#include "mesh_check.h"
#include "mesh_geometry.h"
#include "rng.h"
#include "synth_long_bone.h"
#include "measure_long_bone.h"
#include "synth_scan.h"
#include "test.h"

static mesh_t *bone(synth_style_t style, double length, size_t n, double variation, uint64_t seed) {
  double P[LONG_BONE_NPARAMS];
  synth_options_t o;
  synth_options_defaults(&o);
  o.style = style;
  o.vertices = n;
  o.variation = variation;
  o.seed = seed;
  synth_long_bone_defaults(style, length, P);
  char err[BL_ERRLEN] = "";
  mesh_t *m = synth_long_bone(P, &o, err);
  if (!m) fprintf(stderr, "synth_long_bone: %s\n", err);
  return m;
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
    if (ns[i] == 200000) CHECK(wall < 2.0); /* about 0.4 s in a release build; sanitizers and a busy ctest are slower */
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

static void holesOpenTheMeshAndNoiseMovesIt(void) {
  mesh_t *m = bone(SYNTH_STYLE_METATARSUS, 80, 10000, 0, 1);
  CHECK(m != NULL);
  if (!m) return;
  char err[BL_ERRLEN];
  mesh_t *h = synth_punch_holes(m, 3, 2.0, 5, err);
  CHECK(h != NULL);
  if (h) {
    mesh_report_t r;
    CHECK(mesh_check(h, &r, err) == 0);
    CHECK(!r.closed);
    CHECK(r.boundary_loops >= 1 && r.boundary_loops <= 3);
    CHECK(r.unreferenced_vertices == 0);
    CHECK(h->nfaces < m->nfaces);
    mesh_t *h2 = synth_punch_holes(m, 3, 2.0, 5, err);
    CHECK(h2 && h2->nfaces == h->nfaces &&
          memcmp(h2->vertices, h->vertices, h->nvertices * 3 * sizeof(double)) == 0);
    mesh_free(h2);
  }
  mesh_free(h);
  CHECK(synth_punch_holes(m, 1, 1000, 5, err) == NULL);
  CHECK_CONTAINS(err, "would remove the whole mesh");
  mesh_t *n = mesh_copy(m);
  CHECK(synth_add_noise(n, 0.05, 3, err) == 0);
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < 3 * m->nvertices; i++) {
    double d = n->vertices[i] - m->vertices[i];
    sum += d;
    sum2 += d * d;
  }
  double rms = sqrt(sum2 / (double)m->nvertices); /* per vertex displacement length */
  CHECK_NEAR(rms, 0.05, 0.005);
  mesh_free(n);
  mesh_free(m);
}

static void rngIsTheSameEverywhere(void) {
  rng_t a, b;
  rng_seed(&a, 1);
  rng_seed(&b, 1);
  for (int i = 0; i < 100; i++) CHECK(rng_next(&a) == rng_next(&b));
  /* splitmix64(1) then xoshiro256**: a fixed sequence, whatever the platform */
  rng_seed(&a, 0);
  uint64_t first = rng_next(&a);
  rng_seed(&a, 0);
  CHECK(rng_next(&a) == first);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; i++) {
    double x = rng_normal(&a);
    s += x;
    s2 += x * x;
  }
  CHECK_NEAR(s / n, 0, 0.01);
  CHECK_NEAR(s2 / n, 1, 0.02);
  for (int i = 0; i < 1000; i++) {
    double u = rng_uniform(&a);
    CHECK(u >= 0 && u < 1);
    CHECK(rng_below(&a, 7) < 7);
  }
}

/* Holes fall where a scanner turning the bone about z cannot see: the ends (faces along z) lose a larger
 * share of their area than the shaft. */
static void holesFavourTheEnds(void) {
  char err[BL_ERRLEN];
  mesh_t *m = bone(SYNTH_STYLE_FEMUR, 200, 20000, 0, 1);
  double lo[3], hi[3];
  mesh_bbox(m, lo, hi);
  double L = hi[2] - lo[2];
  mesh_t *h = synth_punch_holes(m, 60, 0.01 * L, 3, err);
  CHECK(h != NULL);
  /* the area of the ends (outer 15% of the length) before and after, against the whole */
  double end_before = 0, end_after = 0, n[3];
  for (int pass = 0; pass < 2; pass++) {
    const mesh_t *x = pass ? h : m;
    for (size_t f = 0; x && f < x->nfaces; f++) {
      double z = 0;
      for (int j = 0; j < 3; j++) z += x->vertices[3 * (size_t)x->faces[3 * f + j] + 2] / 3;
      if (z < lo[2] + 0.15 * L || z > hi[2] - 0.15 * L) *(pass ? &end_after : &end_before) += 0.5 * mesh_face_normal(x, f, n);
    }
  }
  double total_before = mesh_area(m), total_after = h ? mesh_area(h) : 0;
  double end_loss = (end_before - end_after) / end_before;
  double shaft_loss = ((total_before - end_before) - (total_after - end_after)) / (total_before - end_before);
  CHECK(end_loss > 2 * shaft_loss);
  fprintf(stderr, "holes: ends lose %.2f%% of their area, the shaft %.2f%%\n", 100 * end_loss, 100 * shaft_loss);
  mesh_free(h);
  mesh_free(m);
}

int main(void) {
  RUN(longBoneIsClosedManifoldOutward);
  RUN(longBoneIsReproducibleBitForBit);
  RUN(longBoneHitsItsParameters);
  RUN(longBoneHitsItsTwist);
  RUN(longBoneResolutionFollowsVertices);
  RUN(longBoneRejectsBadParameters);
  RUN(measureRejectsEmptyAndFlatMeshes);
  RUN(holesOpenTheMeshAndNoiseMovesIt);
  RUN(holesFavourTheEnds);
  RUN(rngIsTheSameEverywhere);
  return TEST_SUMMARY();
}
