/* test_lattice: control meshes by decimation (counts, validity, enclosure), template checks, deform, and
 * fits that must recover a known deformation. */
#include "lattice.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "closest.h"
#include "mesh_check.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "synth_long_bone.h"
#include "test.h"

static mesh_t *bone(size_t vertices, double length) {
  double params[LONG_BONE_NPARAMS];
  synth_options_t o;
  synth_options_defaults(&o);
  o.vertices = vertices;
  synth_long_bone_defaults(SYNTH_STYLE_FEMUR, length, params);
  char err[BL_ERRLEN];
  mesh_t *m = synth_long_bone(params, &o, err);
  if (!m) fprintf(stderr, "synth_long_bone: %s\n", err);
  return m;
}

static void controlMeshesHaveTwoNMinusFourFacets(void) {
  mesh_t *t = bone(3000, 100);
  if (!t) return;
  const size_t ns[] = {4, 5, 6, 9, 17, 53};
  for (size_t i = 0; i < sizeof ns / sizeof *ns; i++) {
    char err[BL_ERRLEN];
    lattice_t *lat = lattice_new(t, ns[i], 2.0, err);
    CHECK(lat != NULL);
    if (!lat) {
      fprintf(stderr, "N = %zu: %s\n", ns[i], err);
      continue;
    }
    CHECK(lat->control->nvertices == ns[i]);
    CHECK(lat->control->nfaces == 2 * ns[i] - 4);
    mesh_report_t r;
    mesh_check(lat->control, &r, err);
    CHECK(r.closed && r.oriented && r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0);
    CHECK(r.degenerate_faces == 0);
    if (ns[i] >= 6) {
      CHECK(lat->build.folded == 0);
      CHECK(lat->build.intersecting == 0);
      CHECK(lat->build.outside_after == 0);
      if (lat->build.folded || lat->build.intersecting || lat->build.outside_after)
        fprintf(stderr, "N = %zu: folded %zu, intersecting %ld, outside %zu (max %g)\n", ns[i], lat->build.folded,
                lat->build.intersecting, lat->build.outside_after, lat->build.max_outside_after);
    }
    lattice_free(lat);
  }
  mesh_free(t);
}

static void deformAtRestReturnsTheTemplate(void) {
  mesh_t *t = bone(3000, 100);
  if (!t) return;
  char err[BL_ERRLEN];
  lattice_t *lat = lattice_new(t, 17, 2.0, err);
  CHECK(lat != NULL);
  if (lat) {
    mesh_t *d = lattice_deform(lat, lat->control->vertices, err);
    double worst = 0;
    for (size_t i = 0; i < 3 * t->nvertices; i++) worst = fmax(worst, fabs(d->vertices[i] - t->vertices[i]));
    CHECK_NEAR(worst, 0, 1e-9);
    mesh_free(d);
    /* control points so far out that the deformation overflows: an error, not a mesh of NaN */
    double *far = malloc(3 * lat->control->nvertices * sizeof *far);
    for (size_t i = 0; i < 3 * lat->control->nvertices; i++) far[i] = 1e200 * lat->control->vertices[i];
    CHECK(lattice_deform(lat, far, err) == NULL);
    CHECK_CONTAINS(err, "the deformed template is not finite");
    free(far);
    /* a changed template is refused */
    mesh_translate(t, 1, 0, 0);
    CHECK(lattice_deform(lat, lat->control->vertices, err) == NULL);
    CHECK_CONTAINS(err, "the template changed since the lattice was made");
    lattice_free(lat);
  }
  mesh_free(t);
}

static void badTemplatesAndCountsAreRefused(void) {
  char err[BL_ERRLEN];
  mesh_t *s = mesh_icosphere(10, 2);
  CHECK(lattice_new(s, 3, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "at least 4 vertices (got 3)");
  CHECK(lattice_new(s, s->nvertices + 1, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "more vertices (163) than the template (162)");
  mesh_t *open = mesh_copy(s);
  open->nfaces -= 1;
  CHECK(lattice_new(open, 10, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "the template is open (3 boundary edges in 1 loops)");
  CHECK_CONTAINS(err, "m:repair()");
  /* a non-manifold edge: one face repeated with the other orientation */
  mesh_t *nm = mesh_new(s->nvertices, s->nfaces + 1);
  memcpy(nm->vertices, s->vertices, 3 * s->nvertices * sizeof(double));
  memcpy(nm->faces, s->faces, 3 * s->nfaces * sizeof(uint32_t));
  uint32_t *F = nm->faces + 3 * s->nfaces;
  F[0] = s->faces[0];
  F[1] = s->faces[2];
  F[2] = s->faces[1];
  CHECK(lattice_new(nm, 10, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "not manifold");
  CHECK(lattice_new(s, 10, 0.0, err) == NULL);
  CHECK_CONTAINS(err, "beta must be a positive number");
  mesh_free(nm);
  mesh_free(open);
  mesh_free(s);
}

static void userControlMeshesAreBound(void) {
  char err[BL_ERRLEN];
  mesh_t *s = mesh_icosphere(1, 3), *c = mesh_icosphere(1.4, 0);
  lattice_t *lat = lattice_from_control(s, c, 2.0, err);
  CHECK(lat != NULL);
  if (lat) {
    CHECK(lat->control->nvertices == 12 && lat->build.outside_before == 0 && !lat->build.decimated);
    lattice_free(lat);
  }
  mesh_free(s);
  mesh_free(c);
}

/* A lattice of n control vertices on a 100 mm bone of 3000 vertices; NULL (and *t freed) on failure. */
static lattice_t *bone_lattice(size_t n, mesh_t **t) {
  *t = bone(3000, 100);
  if (!*t) return NULL;
  char err[BL_ERRLEN];
  lattice_t *lat = lattice_new(*t, n, 2.0, err);
  CHECK(lat != NULL);
  if (!lat) {
    fprintf(stderr, "lattice_new: %s\n", err);
    mesh_free(*t);
  }
  return lat;
}

/* A known deformation: move the control vertices smoothly, deform, and fit the result from rest. */
static void fitRecoversAKnownDeformation(void) {
  mesh_t *t;
  lattice_t *lat = bone_lattice(17, &t);
  if (!lat) return;
  char err[BL_ERRLEN];
  size_t nc = lat->control->nvertices;
  double *truth = malloc(3 * nc * sizeof *truth), *x = malloc(3 * nc * sizeof *x);
  for (size_t j = 0; j < nc; j++) {
    const double *v = lat->control->vertices + 3 * j;
    truth[3 * j] = v[0] * (1.0 + 0.08 * v[2] / 100.0) + 1.0;
    truth[3 * j + 1] = v[1] * 1.05 + 0.5 * sin((double)j);
    truth[3 * j + 2] = v[2] * 1.03;
  }
  mesh_t *target = lattice_deform(lat, truth, err);
  double prev_p95 = 0, prev_time = 0;
  for (int method = 0; method < 2; method++) {
    lattice_fit_options_t o;
    lattice_fit_defaults(&o, method == 0 ? LATTICE_LSQ : LATTICE_DESCENT);
    if (method == 1) { /* a shorter descent keeps the test quick; it is still far from converged */
      o.rounds = 4;
      o.iterations = 25;
    }
    memcpy(x, lat->control->vertices, 3 * nc * sizeof *x);
    lattice_fit_report_t r;
    int rc = lattice_fit(lat, target, &o, x, &r, err);
    CHECK(rc == 0);
    if (rc != 0) {
      fprintf(stderr, "fit: %s\n", err);
      continue;
    }
    fprintf(stderr, "%s: start mean %.4g, mean %.4g p95 %.4g max %.4g, %d rounds, %d iterations, %.3f s (closest %.3f, solve %.3f)\n",
            method == 0 ? "lsq" : "descent", r.start_mean, r.mean, r.p95, r.max, r.rounds, r.iterations, r.seconds,
            r.correspond_seconds, r.solve_seconds);
    CHECK(r.mean < 0.1 * r.start_mean);
    if (method == 0) {
      CHECK(r.p95 < 0.05); /* mm, on a 100 mm bone */
      prev_p95 = r.p95;
      prev_time = r.seconds;
    } else {
      CHECK(prev_p95 < r.p95);
      (void)prev_time;
    }
  }
  mesh_free(target);
  free(truth);
  free(x);
  lattice_free(lat);
  mesh_free(t);
}

/* The folded least-squares problem (fit_solver.h) is the per-correspondence one in fewer rows: both reach the
 * same control points, with the robust weights at work (a loss scale below the start distances) and without. */
static void foldedTermsReachTheDirectMinimum(void) {
  mesh_t *t;
  lattice_t *lat = bone_lattice(9, &t);
  if (!lat) return;
  char err[BL_ERRLEN];
  size_t nc = lat->control->nvertices;
  double *truth = malloc(3 * nc * sizeof *truth), *x[2] = {malloc(3 * nc * sizeof(double)),
                                                           malloc(3 * nc * sizeof(double))};
  for (size_t j = 0; j < nc; j++) {
    const double *v = lat->control->vertices + 3 * j;
    truth[3 * j] = v[0] * 1.06 + 0.8;
    truth[3 * j + 1] = v[1] * (1.0 - 0.05 * v[2] / 100.0);
    truth[3 * j + 2] = v[2] * 1.02 - 0.4 * cos((double)j);
  }
  mesh_t *target = lattice_deform(lat, truth, err);
  CHECK(target != NULL);
  for (int loss = LATTICE_LOSS_NONE; target && loss <= LATTICE_LOSS_CAUCHY; loss++) {
    lattice_fit_report_t r[2];
    for (int direct = 0; direct < 2; direct++) {
      lattice_fit_options_t o;
      lattice_fit_defaults(&o, LATTICE_LSQ);
      o.loss = (lattice_loss_t)loss;
      o.loss_scale = 0.3; /* mm: below most start distances, so that the weights differ from 1 */
      o.rounds = 3;
      o.direct = direct;
      memcpy(x[direct], lat->control->vertices, 3 * nc * sizeof(double));
      int rc = lattice_fit(lat, target, &o, x[direct], &r[direct], err);
      CHECK(rc == 0);
      if (rc != 0) fprintf(stderr, "fit: %s\n", err);
    }
    double d = 0;
    for (size_t i = 0; i < 3 * nc; i++) d = fmax(d, fabs(x[0][i] - x[1][i]));
    fprintf(stderr, "loss %d: folded and direct fits %.3g mm apart; p95 %.6g and %.6g, %.3f and %.3f s\n", loss, d,
            r[0].p95, r[1].p95, r[0].seconds, r[1].seconds);
    CHECK(d < 1e-5); /* mm, on a 100 mm bone */
    CHECK(fabs(r[0].p95 - r[1].p95) < 1e-6);
    CHECK(r[0].rounds == r[1].rounds);
    CHECK(r[0].p95 < 0.5 * r[0].start_mean);
  }
  mesh_free(target);
  free(truth);
  free(x[0]);
  free(x[1]);
  lattice_free(lat);
  mesh_free(t);
}

/* A fit from rest as the models make it (regularize 1e-3): by both paths, or (fixed) the fixed scale's alone. */
static int fit_from_rest(lattice_t *lat, mesh_t *target, double backward_weight, int fixed, double *x,
                         lattice_fit_report_t *r) {
  lattice_fit_options_t o;
  lattice_fit_defaults(&o, LATTICE_LSQ);
  o.regularize = 1e-3;
  o.backward_weight = backward_weight;
  if (fixed) o.scale_quantile = 0;
  memcpy(x, lat->control->vertices, 3 * lat->control->nvertices * sizeof *x);
  char err[BL_ERRLEN];
  int rc = lattice_fit(lat, target, &o, x, r, err);
  CHECK(rc == 0);
  if (rc != 0) fprintf(stderr, "fit: %s\n", err);
  return rc;
}

/* A target 20% shorter than the template: its ends are 10 mm from the template's, far beyond the default loss
 * scale (0.005 of the diagonal, about 0.6 mm). With the scale fixed, the robust weights treat the ends as
 * outliers and the rounds crawl (issue 15: bone 13 of the chicken experiment); the graduated path
 * (scale_quantile) closes them, and the fit keeps it. */
static void shortTargetsAreFitByTheGraduatedScale(void) {
  mesh_t *t;
  lattice_t *lat = bone_lattice(9, &t);
  if (!lat) return;
  mesh_t *target = bone(3000, 80);
  double *x = malloc(3 * lat->control->nvertices * sizeof *x);
  lattice_fit_report_t r[2];
  int failed = !target;
  for (int fixed = 0; !failed && fixed < 2; fixed++) {
    failed = fit_from_rest(lat, target, 1, fixed, x, &r[fixed]) != 0;
    if (!failed)
      fprintf(stderr, "%s scale: start p95 %.4g max %.4g, end p95 %.4g max %.4g, %d rounds, last scale %.3g\n",
              fixed ? "fixed" : "graduated", r[fixed].start_p95, r[fixed].start_max, r[fixed].p95, r[fixed].max,
              r[fixed].rounds, r[fixed].scale);
  }
  if (!failed) {
    CHECK(r[0].p95 < 0.05 * r[0].start_p95);
    CHECK(r[0].max < 0.1 * r[0].start_max);
    CHECK(!r[0].worse && r[0].graduated);
    CHECK(r[1].p95 > 4 * r[0].p95); /* the fixed scale is the defect: it must show */
  }
  free(x);
  mesh_free(target);
  lattice_free(lat);
  mesh_free(t);
}

/* The mean template-to-target distance of the template deformed by x. */
static double forward_mean(const lattice_t *lat, const double *x, mesh_t *target) {
  char err[BL_ERRLEN];
  mesh_t *d = lattice_deform(lat, x, err);
  closest_index_t *ix = closest_index_get(target, CLOSEST_FACES, err);
  closest_hit_t *h = malloc(d->nvertices * sizeof *h);
  closest_batch(ix, d->vertices, d->nvertices, 0, h);
  double s = 0;
  for (size_t i = 0; i < d->nvertices; i++) s += h[i].distance;
  s /= (double)d->nvertices;
  free(h);
  mesh_free(d);
  return s;
}

/* The fit returns the best round's control points, measured by the forward mean: never a round that made the
 * fit worse, never worse than the start. A heavy backward weight on a short target made the old stop rule end
 * on a round that got worse, and return it (issue 15). */
static void theBestRoundIsReturned(void) {
  mesh_t *t;
  lattice_t *lat = bone_lattice(9, &t);
  if (!lat) return;
  mesh_t *target = bone(3000, 80);
  double *x = malloc(3 * lat->control->nvertices * sizeof *x);
  const double weights[] = {1, 3, 10};
  for (size_t k = 0; target && k < sizeof weights / sizeof *weights; k++) {
    for (int fixed = 0; fixed < 2; fixed++) {
      lattice_fit_report_t r;
      if (fit_from_rest(lat, target, weights[k], fixed, x, &r) != 0) continue;
      double fm = forward_mean(lat, x, target);
      fprintf(stderr, "backward weight %g, %s scale: forward mean %.4g -> %.4g (measured %.4g), best round %d of %d\n",
              weights[k], fixed ? "fixed" : "graduated", r.forward_start, r.forward_mean, fm, r.best_round, r.rounds);
      CHECK(fabs(fm - r.forward_mean) < 1e-9 * (1 + fm));
      CHECK(r.forward_mean <= r.forward_start);
      CHECK(fm <= r.forward_start); /* the old stop rule returned the worse round 1 with weight 10, fixed scale */
      CHECK(r.best_round >= 0 && r.best_round <= r.rounds);
    }
  }
  free(x);
  mesh_free(target);
  lattice_free(lat);
  mesh_free(t);
}

static void farTargetsAreRefused(void) {
  mesh_t *t = bone(2000, 100);
  if (!t) return;
  char err[BL_ERRLEN];
  lattice_t *lat = lattice_new(t, 9, 2.0, err);
  mesh_t *far = mesh_copy(t);
  mesh_translate(far, 300, 0, 0);
  lattice_fit_options_t o;
  lattice_fit_defaults(&o, LATTICE_LSQ);
  double *x = malloc(3 * lat->control->nvertices * sizeof *x);
  memcpy(x, lat->control->vertices, 3 * lat->control->nvertices * sizeof *x);
  lattice_fit_report_t r;
  CHECK(lattice_fit(lat, far, &o, x, &r, err) == -1);
  CHECK_CONTAINS(err, "not aligned");
  free(x);
  mesh_free(far);
  lattice_free(lat);
  mesh_free(t);
}

int main(void) {
  RUN(controlMeshesHaveTwoNMinusFourFacets);
  RUN(deformAtRestReturnsTheTemplate);
  RUN(badTemplatesAndCountsAreRefused);
  RUN(userControlMeshesAreBound);
  RUN(fitRecoversAKnownDeformation);
  RUN(foldedTermsReachTheDirectMinimum);
  RUN(shortTargetsAreFitByTheGraduatedScale);
  RUN(theBestRoundIsReturned);
  RUN(farTargetsAreRefused);
  return TEST_SUMMARY();
}
