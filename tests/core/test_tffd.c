/* test_tffd: the paper's t-FFD map: frames and their derivatives, identity, similarities, the fallback,
 * the adjoint and the per-point terms. */
#include "tffd.h"

#include <stdlib.h>

#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "test.h"

/* A template (icosphere level 3, radius 1) and a control mesh around it (icosahedron, radius 1.3). */
typedef struct fixture {
  mesh_t *tmpl, *ctrl;
  tffd_t *t;
} fixture_t;

static fixture_t make(double beta) {
  char err[BL_ERRLEN];
  fixture_t f;
  f.tmpl = mesh_icosphere(1.0, 3);
  f.ctrl = mesh_icosphere(1.3, 0);
  /* an irregular control mesh: the map must not rely on symmetry */
  for (size_t i = 0; i < f.ctrl->nvertices; i++) f.ctrl->vertices[3 * i] *= 1.0 + 0.05 * (double)(i % 3);
  f.t = tffd_bind(f.ctrl->vertices, f.ctrl->nvertices, f.ctrl->faces, f.ctrl->nfaces, f.tmpl->vertices,
                  f.tmpl->nvertices, beta, err);
  if (!f.t) fprintf(stderr, "tffd_bind: %s\n", err);
  return f;
}

static void drop(fixture_t *f) {
  tffd_free(f->t);
  mesh_free(f->tmpl);
  mesh_free(f->ctrl);
}

static double max_error(const double *a, const double *b, size_t n) {
  double m = 0;
  for (size_t i = 0; i < 3 * n; i++) m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

static void frameJacobianMatchesFiniteDifferences(void) {
  double P[3][3] = {{0.1, -0.2, 0.3}, {1.2, 0.1, -0.1}, {0.3, 0.9, 0.4}}, W[3], J[3][9];
  tffd_frame_jacobian(P[0], P[1], P[2], W, J[0], J[1], J[2]);
  double W0[3];
  tffd_frame(P[0], P[1], P[2], W0);
  CHECK_NEAR(max_error(W, W0, 1), 0, 1e-15);
  const double h = 1e-6;
  for (int v = 0; v < 3; v++)
    for (int s = 0; s < 3; s++) {
      double Q[3][3], Wp[3], Wm[3];
      memcpy(Q, P, sizeof Q);
      Q[v][s] += h;
      tffd_frame(Q[0], Q[1], Q[2], Wp);
      Q[v][s] -= 2 * h;
      tffd_frame(Q[0], Q[1], Q[2], Wm);
      for (int r = 0; r < 3; r++) CHECK_NEAR(J[v][3 * r + s], (Wp[r] - Wm[r]) / (2 * h), 1e-7);
    }
}

static void localCoordinatesReproduceThePoint(void) {
  double a[3] = {0, 0, 0}, b[3] = {2, 0, 0.1}, c[3] = {0.3, 1.5, 0}, q[3] = {0.7, -0.4, 2.2}, uvw[3], W[3];
  CHECK(tffd_local(q, a, b, c, uvw) == 0);
  tffd_frame(a, b, c, W);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(a[k] + uvw[0] * (b[k] - a[k]) + uvw[1] * (c[k] - a[k]) + uvw[2] * W[k], q[k], 1e-12);
  double d[3] = {1, 0, 0};
  CHECK(tffd_local(q, a, d, d, uvw) == -1);
}

static void identityReturnsTheTemplate(void) {
  fixture_t f = make(2.0);
  CHECK(f.t != NULL);
  if (!f.t) return;
  double *out = malloc(3 * f.tmpl->nvertices * sizeof *out);
  char err[BL_ERRLEN];
  CHECK(tffd_deform(f.t, f.ctrl->vertices, out, err) == 0);
  CHECK_NEAR(max_error(out, f.tmpl->vertices, f.tmpl->nvertices), 0, 1e-9);
  CHECK(tffd_nnz(f.t) >= f.tmpl->nvertices);
  CHECK(tffd_bytes(f.t) > tffd_nnz(f.t) * 36);
  free(out);
  drop(&f);
}

static void similaritiesAreReproducedExactly(void) {
  fixture_t f = make(2.0);
  if (!f.t) return;
  size_t n = f.tmpl->nvertices;
  double M[16], axis[3] = {0.3, -0.5, 0.8}, centre[3] = {0.2, 0.1, -0.3}, len = sqrt(0.98);
  for (int k = 0; k < 3; k++) axis[k] /= len;
  mesh_rotation_matrix(axis, 37.0, centre, M);
  /* rotation, then uniform scale 1.7 and a translation */
  for (int r = 0; r < 3; r++) {
    for (int c = 0; c < 4; c++) M[4 * r + c] *= 1.7;
    M[4 * r + 3] += (double)(r + 1) * 0.9;
  }
  mesh_t *c2 = mesh_copy(f.ctrl), *t2 = mesh_copy(f.tmpl);
  mesh_transform(c2, M);
  mesh_transform(t2, M);
  double *out = malloc(3 * n * sizeof *out);
  char err[BL_ERRLEN];
  tffd_deform(f.t, c2->vertices, out, err);
  CHECK_NEAR(max_error(out, t2->vertices, n), 0, 1e-9);
  /* a pure translation */
  mesh_free(c2);
  mesh_free(t2);
  c2 = mesh_copy(f.ctrl);
  t2 = mesh_copy(f.tmpl);
  mesh_translate(c2, 5, -3, 2);
  mesh_translate(t2, 5, -3, 2);
  tffd_deform(f.t, c2->vertices, out, err);
  CHECK_NEAR(max_error(out, t2->vertices, n), 0, 1e-9);
  /* a non-uniform scale is not a similarity: W does not follow it, the map is not exact */
  mesh_free(c2);
  mesh_free(t2);
  c2 = mesh_copy(f.ctrl);
  t2 = mesh_copy(f.tmpl);
  mesh_scale(c2, 1, 1, 2);
  mesh_scale(t2, 1, 1, 2);
  tffd_deform(f.t, c2->vertices, out, err);
  double e = max_error(out, t2->vertices, n);
  CHECK(e > 1e-3);
  CHECK(e < 0.5);
  mesh_free(c2);
  mesh_free(t2);
  free(out);
  drop(&f);
}

static void pointsOnTheFacetPlanesFollowAffineMaps(void) {
  /* a single facet: points in its plane (w = 0) follow any affine map of it */
  double ctrl[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, pts[6] = {0.2, 0.3, 0, 0.5, 0.1, 0};
  uint32_t f[3] = {0, 1, 2};
  char err[BL_ERRLEN];
  tffd_t *t = tffd_bind(ctrl, 3, f, 1, pts, 2, 2.0, err);
  CHECK(t != NULL);
  if (!t) return;
  double moved[9] = {1, 1, 1, 3, 1.5, 1, 0.5, 2, 2}, out[6];
  tffd_deform(t, moved, out, err);
  for (int p = 0; p < 2; p++)
    for (int k = 0; k < 3; k++) {
      double u = pts[3 * p], v = pts[3 * p + 1];
      CHECK_NEAR(out[3 * p + k], moved[k] + u * (moved[3 + k] - moved[k]) + v * (moved[6 + k] - moved[k]), 1e-12);
    }
  tffd_free(t);
}

static void unreachedPointsUseTheirNearestFacet(void) {
  fixture_t f = make(0.05); /* too small for most points: the fallback binds them */
  CHECK(f.t != NULL);
  if (!f.t) return;
  CHECK(f.t->nunreached > f.tmpl->nvertices / 2);
  CHECK(tffd_nnz(f.t) == f.tmpl->nvertices);
  double *out = malloc(3 * f.tmpl->nvertices * sizeof *out);
  char err[BL_ERRLEN];
  tffd_deform(f.t, f.ctrl->vertices, out, err);
  CHECK_NEAR(max_error(out, f.tmpl->vertices, f.tmpl->nvertices), 0, 1e-9);
  for (size_t p = 0; p < f.tmpl->nvertices; p++)
    if (f.t->ksum[p] == 0) CHECK(f.t->entry_uvwk[4 * f.t->offsets[p] + 3] == 1.0);
  free(out);
  drop(&f);
}

static void weightsFollowThePaper(void) {
  fixture_t f = make(2.0);
  if (!f.t) return;
  /* every stored k is positive, normalised weights sum to 1 */
  for (size_t p = 0; p < f.tmpl->nvertices; p++) {
    double s = 0;
    for (size_t e = f.t->offsets[p]; e < f.t->offsets[p + 1]; e++) {
      CHECK(f.t->entry_uvwk[4 * e + 3] > 0);
      s += f.t->entry_uvwk[4 * e + 3];
    }
    CHECK_NEAR(s, 1, 1e-12);
  }
  /* k of point 0 for its first facet, recomputed from the definition */
  size_t e = f.t->offsets[0];
  const uint32_t *F = f.ctrl->faces + 3 * f.t->entry_facet[e];
  double G[3] = {0}, r = 0, d = 0;
  for (int v = 0; v < 3; v++)
    for (int k = 0; k < 3; k++) G[k] += f.ctrl->vertices[3 * F[v] + k] / 3;
  for (int v = 0; v < 3; v++) {
    double s = 0;
    for (int k = 0; k < 3; k++) s += pow(f.ctrl->vertices[3 * F[v] + k] - G[k], 2);
    r += sqrt(s) / 3;
  }
  for (int k = 0; k < 3; k++) d += pow(f.tmpl->vertices[k] - G[k], 2);
  double k0 = 1 - sqrt(d) / (2.0 * r);
  CHECK_NEAR(f.t->entry_uvwk[4 * e + 3] * f.t->ksum[0], k0, 1e-12);
  drop(&f);
}

static void adjointIsTheGradient(void) {
  fixture_t f = make(2.0);
  if (!f.t) return;
  size_t n = f.tmpl->nvertices, nc = f.ctrl->nvertices;
  double *x = malloc(3 * nc * sizeof *x), *out = malloc(3 * n * sizeof *out), *lam = malloc(3 * n * sizeof *lam);
  double *grad = calloc(3 * nc, sizeof *grad), *scratch = malloc(3 * f.ctrl->nfaces * sizeof *scratch);
  char err[BL_ERRLEN];
  for (size_t i = 0; i < 3 * nc; i++) x[i] = f.ctrl->vertices[i] + 0.05 * sin((double)i);
  for (size_t i = 0; i < 3 * n; i++) lam[i] = cos(0.37 * (double)i);
  /* E = sum lam . q'(x): dE/dx by the adjoint, against central differences */
  tffd_adjoint(f.t, x, lam, grad, scratch);
  const double h = 1e-6;
  for (size_t j = 0; j < 3 * nc; j += 5) {
    double save = x[j], ep = 0, em = 0;
    x[j] = save + h;
    tffd_deform(f.t, x, out, err);
    for (size_t i = 0; i < 3 * n; i++) ep += lam[i] * out[i];
    x[j] = save - h;
    tffd_deform(f.t, x, out, err);
    for (size_t i = 0; i < 3 * n; i++) em += lam[i] * out[i];
    x[j] = save;
    CHECK_NEAR(grad[j], (ep - em) / (2 * h), 1e-5 * (1 + fabs(grad[j])));
  }
  free(x);
  free(out);
  free(lam);
  free(grad);
  free(scratch);
  drop(&f);
}

static void pointTermsReproduceTheMap(void) {
  fixture_t f = make(2.0);
  if (!f.t) return;
  size_t n = f.tmpl->nvertices, nc = f.ctrl->nvertices;
  double *x = malloc(3 * nc * sizeof *x), *out = malloc(3 * n * sizeof *out);
  double *frames = malloc(3 * f.ctrl->nfaces * sizeof *frames);
  for (size_t i = 0; i < 3 * nc; i++) x[i] = f.ctrl->vertices[i] * 1.1 + 0.1 * sin((double)i);
  tffd_frames(f.t, x, frames);
  tffd_deform_frames(f.t, x, frames, out);
  size_t cap = 3 * f.ctrl->nfaces;
  uint32_t *li = malloc(cap * sizeof *li), *wf = malloc(cap * sizeof *wf);
  double *lc = malloc(cap * sizeof *lc), *wc = malloc(cap * sizeof *wc), worst = 0;
  for (size_t p = 0; p < n; p += 7) {
    size_t nl, nw;
    tffd_point_terms(f.t, p, li, lc, &nl, wf, wc, &nw);
    for (int k = 0; k < 3; k++) {
      double y = 0;
      for (size_t i = 0; i < nl; i++) y += lc[i] * x[3 * li[i] + k];
      for (size_t i = 0; i < nw; i++) y += wc[i] * frames[3 * wf[i] + k];
      worst = fmax(worst, fabs(y - out[3 * p + k]));
    }
  }
  CHECK_NEAR(worst, 0, 1e-12);
  free(li);
  free(wf);
  free(lc);
  free(wc);
  free(x);
  free(out);
  free(frames);
  drop(&f);
}

static void bindRejectsBadInput(void) {
  double ctrl[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0}, pts[3] = {0, 0, 0};
  uint32_t f[3] = {0, 1, 2}, g[3] = {0, 1, 5};
  char err[BL_ERRLEN];
  CHECK(tffd_bind(ctrl, 3, f, 1, pts, 1, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "control facet 1 is degenerate");
  CHECK(tffd_bind(ctrl, 3, g, 1, pts, 1, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "out of range");
  CHECK(tffd_bind(ctrl, 3, f, 1, pts, 1, 0.0, err) == NULL);
  CHECK_CONTAINS(err, "beta must be a positive number");
  double bad[3] = {NAN, 0, 0};
  ctrl[7] = 1;
  CHECK(tffd_bind(ctrl, 3, f, 1, bad, 1, 2.0, err) == NULL);
  CHECK_CONTAINS(err, "point 1 has a non-finite coordinate");
}

int main(void) {
  RUN(frameJacobianMatchesFiniteDifferences);
  RUN(localCoordinatesReproduceThePoint);
  RUN(identityReturnsTheTemplate);
  RUN(similaritiesAreReproducedExactly);
  RUN(pointsOnTheFacetPlanesFollowAffineMaps);
  RUN(unreachedPointsUseTheirNearestFacet);
  RUN(weightsFollowThePaper);
  RUN(adjointIsTheGradient);
  RUN(pointTermsReproduceTheMap);
  RUN(bindRejectsBadInput);
  return TEST_SUMMARY();
}
