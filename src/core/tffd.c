/* tffd: the paper's t-FFD binding and deformation; see tffd.h for the definitions. */
#include "tffd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

int tffd_local(const double q[3], const double a[3], const double b[3], const double c[3], double uvw[3]) {
  double U[3], V[3], N[3], d[3];
  vec3_sub(U, b, a);
  vec3_sub(V, c, a);
  vec3_sub(d, q, a);
  vec3_cross(N, U, V);
  double n2 = vec3_dot(N, N);
  if (!(n2 > 0)) return -1;
  double uu = vec3_dot(U, U), uv = vec3_dot(U, V), vv = vec3_dot(V, V), du = vec3_dot(d, U), dv = vec3_dot(d, V);
  /* W is normal to U and V, so the in-plane part is the 2 by 2 Gram system, whose determinant is |N|^2 */
  uvw[0] = (vv * du - uv * dv) / n2;
  uvw[1] = (uu * dv - uv * du) / n2;
  /* w W = (d.N / |N|^2) N and W = N / |N|^{1/2}, so w = d.N / |N|^{3/2} */
  uvw[2] = vec3_dot(d, N) / (sqrt(n2) * sqrt(sqrt(n2)));
  return 0;
}

void tffd_free(tffd_t *t) {
  if (!t) return;
  free(t->facets);
  free(t->rest);
  free(t->offsets);
  free(t->entry_facet);
  free(t->entry_uvwk);
  free(t->ksum);
  free(t);
}

size_t tffd_nnz(const tffd_t *t) { return t->offsets[t->npoints]; }

size_t tffd_bytes(const tffd_t *t) {
  size_t nnz = tffd_nnz(t);
  return (t->npoints + 1) * sizeof *t->offsets + nnz * (sizeof *t->entry_facet + 4 * sizeof(double));
}

typedef struct facet_geom {
  double G[3], r;
} facet_geom_t;

tffd_t *tffd_bind(const double *control, size_t ncontrol, const uint32_t *facets, size_t nfacets,
                  const double *points, size_t npoints, double beta, char err[BL_ERRLEN]) {
  if (!(beta > 0) || !isfinite(beta)) {
    snprintf(err, BL_ERRLEN, "beta must be a positive number (got %g)", beta);
    return NULL;
  }
  if (nfacets == 0 || ncontrol < 3) {
    snprintf(err, BL_ERRLEN, "the control mesh has no facets");
    return NULL;
  }
  if (nfacets > UINT32_MAX) {
    snprintf(err, BL_ERRLEN, "too many control facets (%zu)", nfacets);
    return NULL;
  }
  for (size_t i = 0; i < 3 * ncontrol; i++)
    if (!isfinite(control[i])) {
      snprintf(err, BL_ERRLEN, "control vertex %zu has a non-finite coordinate", i / 3 + 1);
      return NULL;
    }
  for (size_t i = 0; i < 3 * npoints; i++)
    if (!isfinite(points[i])) {
      snprintf(err, BL_ERRLEN, "point %zu has a non-finite coordinate", i / 3 + 1);
      return NULL;
    }
  tffd_t *t = calloc(1, sizeof *t);
  facet_geom_t *geom = malloc(nfacets * sizeof *geom);
  if (!t || !geom) goto oom;
  t->ncontrol = ncontrol;
  t->nfacets = nfacets;
  t->npoints = npoints;
  t->beta = beta;
  t->facets = malloc(3 * nfacets * sizeof *t->facets);
  t->rest = malloc(3 * ncontrol * sizeof *t->rest);
  t->offsets = malloc((npoints + 1) * sizeof *t->offsets);
  t->ksum = malloc((npoints ? npoints : 1) * sizeof *t->ksum);
  if (!t->facets || !t->rest || !t->offsets || !t->ksum) goto oom;
  memcpy(t->facets, facets, 3 * nfacets * sizeof *facets);
  memcpy(t->rest, control, 3 * ncontrol * sizeof *control);
  for (size_t f = 0; f < nfacets; f++) {
    const uint32_t *F = facets + 3 * f;
    if (F[0] >= ncontrol || F[1] >= ncontrol || F[2] >= ncontrol) {
      snprintf(err, BL_ERRLEN, "control facet %zu has a vertex index out of range", f + 1);
      goto fail;
    }
    const double *a = control + 3 * F[0], *b = control + 3 * F[1], *c = control + 3 * F[2];
    double W[3];
    if (!(tffd_frame(a, b, c, W) > 0)) {
      snprintf(err, BL_ERRLEN, "control facet %zu is degenerate (zero area)", f + 1);
      goto fail;
    }
    for (int k = 0; k < 3; k++) geom[f].G[k] = (a[k] + b[k] + c[k]) / 3.0;
    geom[f].r = (vec3_dist(a, geom[f].G) + vec3_dist(b, geom[f].G) + vec3_dist(c, geom[f].G)) / 3.0;
  }
  /* pass 1: count the reaching facets of every point (1 for the fallback) */
  t->offsets[0] = 0;
  int threaded = npoints * nfacets > 1000000;
#pragma omp parallel for schedule(static) if (threaded)
  for (size_t p = 0; p < npoints; p++) {
    size_t n = 0;
    for (size_t f = 0; f < nfacets; f++)
      if (vec3_dist(points + 3 * p, geom[f].G) < beta * geom[f].r) n++;
    t->offsets[p + 1] = n ? n : 1;
  }
  for (size_t p = 0; p < npoints; p++) t->offsets[p + 1] += t->offsets[p];
  size_t nnz = t->offsets[npoints];
  t->entry_facet = malloc((nnz ? nnz : 1) * sizeof *t->entry_facet);
  t->entry_uvwk = malloc((nnz ? nnz : 1) * 4 * sizeof *t->entry_uvwk);
  if (!t->entry_facet || !t->entry_uvwk) goto oom;
  /* pass 2: the entries */
  size_t unreached = 0;
#pragma omp parallel for schedule(static) reduction(+ : unreached) if (threaded)
  for (size_t p = 0; p < npoints; p++) {
    const double *q = points + 3 * p;
    size_t e = t->offsets[p];
    double sum = 0, best = INFINITY;
    size_t bestf = 0;
    for (size_t f = 0; f < nfacets; f++) {
      double d = vec3_dist(q, geom[f].G);
      if (d < beta * geom[f].r) {
        t->entry_facet[e] = (uint32_t)f;
        t->entry_uvwk[4 * e + 3] = 1.0 - d / (beta * geom[f].r);
        sum += t->entry_uvwk[4 * e + 3];
        e++;
      }
      if (d / geom[f].r < best) {
        best = d / geom[f].r;
        bestf = f;
      }
    }
    if (e == t->offsets[p]) { /* the fallback: the facet that would reach q first */
      t->entry_facet[e] = (uint32_t)bestf;
      t->entry_uvwk[4 * e + 3] = 1.0;
      t->ksum[p] = 0;
      unreached++;
    } else {
      /* k_i > 0 for every entry, since d < beta r strictly */
      for (size_t i = t->offsets[p]; i < e; i++) t->entry_uvwk[4 * i + 3] /= sum;
      t->ksum[p] = sum;
    }
    for (size_t i = t->offsets[p]; i < t->offsets[p + 1]; i++) {
      const uint32_t *F = facets + 3 * t->entry_facet[i];
      tffd_local(q, control + 3 * F[0], control + 3 * F[1], control + 3 * F[2], t->entry_uvwk + 4 * i);
    }
  }
  t->nunreached = unreached;
  free(geom);
  return t;
oom:
  snprintf(err, BL_ERRLEN, "not enough memory");
fail:
  free(geom);
  tffd_free(t);
  return NULL;
}

void tffd_frames(const tffd_t *t, const double *control, double *frames) {
  for (size_t f = 0; f < t->nfacets; f++) {
    const uint32_t *F = t->facets + 3 * f;
    tffd_frame(control + 3 * F[0], control + 3 * F[1], control + 3 * F[2], frames + 3 * f);
  }
}

void tffd_deform_frames(const tffd_t *t, const double *control, const double *frames, double *out) {
  const size_t *off = t->offsets;
  const uint32_t *ef = t->entry_facet, *fa = t->facets;
  const double *c = t->entry_uvwk;
  /* threads only pay off beyond a few hundred thousand entries: below, waking them costs more */
#pragma omp parallel for schedule(static) if (t->offsets[t->npoints] > 200000)
  for (size_t p = 0; p < t->npoints; p++) {
    double x = 0, y = 0, z = 0;
    for (size_t e = off[p]; e < off[p + 1]; e++) {
      const uint32_t *F = fa + 3 * ef[e];
      const double *A = control + 3 * F[0], *B = control + 3 * F[1], *C = control + 3 * F[2];
      const double *W = frames + 3 * ef[e], *k = c + 4 * e;
      double ca = k[3] * (1.0 - k[0] - k[1]), cb = k[3] * k[0], cc = k[3] * k[1], cw = k[3] * k[2];
      x += ca * A[0] + cb * B[0] + cc * C[0] + cw * W[0];
      y += ca * A[1] + cb * B[1] + cc * C[1] + cw * W[1];
      z += ca * A[2] + cb * B[2] + cc * C[2] + cw * W[2];
    }
    out[3 * p] = x;
    out[3 * p + 1] = y;
    out[3 * p + 2] = z;
  }
}

int tffd_deform(const tffd_t *t, const double *control, double *out, char err[BL_ERRLEN]) {
  double *frames = malloc(3 * t->nfacets * sizeof *frames);
  if (!frames) {
    snprintf(err, BL_ERRLEN, "not enough memory");
    return -1;
  }
  tffd_frames(t, control, frames);
  tffd_deform_frames(t, control, frames, out);
  free(frames);
  return 0;
}

void tffd_adjoint(const tffd_t *t, const double *control, const double *lambda, double *grad,
                  double *scratch) {
  memset(scratch, 0, 3 * t->nfacets * sizeof *scratch);
  for (size_t p = 0; p < t->npoints; p++) {
    const double *l = lambda + 3 * p;
    for (size_t e = t->offsets[p]; e < t->offsets[p + 1]; e++) {
      const uint32_t f = t->entry_facet[e], *F = t->facets + 3 * f;
      const double *k = t->entry_uvwk + 4 * e;
      double ca = k[3] * (1.0 - k[0] - k[1]), cb = k[3] * k[0], cc = k[3] * k[1], cw = k[3] * k[2];
      for (int d = 0; d < 3; d++) {
        grad[3 * F[0] + d] += ca * l[d];
        grad[3 * F[1] + d] += cb * l[d];
        grad[3 * F[2] + d] += cc * l[d];
        scratch[3 * f + d] += cw * l[d];
      }
    }
  }
  for (size_t f = 0; f < t->nfacets; f++) {
    const double *mu = scratch + 3 * f;
    if (mu[0] == 0 && mu[1] == 0 && mu[2] == 0) continue;
    const uint32_t *F = t->facets + 3 * f;
    double W[3], J[3][9];
    tffd_frame_jacobian(control + 3 * F[0], control + 3 * F[1], control + 3 * F[2], W, J[0], J[1], J[2]);
    for (int v = 0; v < 3; v++)
      for (int s = 0; s < 3; s++)
        grad[3 * F[v] + s] += J[v][0 * 3 + s] * mu[0] + J[v][1 * 3 + s] * mu[1] + J[v][2 * 3 + s] * mu[2];
  }
}

static void add_term(uint32_t *idx, double *coef, size_t *n, uint32_t i, double c) {
  for (size_t k = 0; k < *n; k++)
    if (idx[k] == i) {
      coef[k] += c;
      return;
    }
  idx[*n] = i;
  coef[*n] = c;
  (*n)++;
}

void tffd_point_terms(const tffd_t *t, size_t p, uint32_t *lin_index, double *lin_coef, size_t *nlin,
                      uint32_t *w_facet, double *w_coef, size_t *nw) {
  size_t nl = 0, n = 0;
  for (size_t e = t->offsets[p]; e < t->offsets[p + 1]; e++) {
    const uint32_t f = t->entry_facet[e], *F = t->facets + 3 * f;
    const double *k = t->entry_uvwk + 4 * e;
    add_term(lin_index, lin_coef, &nl, F[0], k[3] * (1.0 - k[0] - k[1]));
    add_term(lin_index, lin_coef, &nl, F[1], k[3] * k[0]);
    add_term(lin_index, lin_coef, &nl, F[2], k[3] * k[1]);
    w_facet[n] = f;
    w_coef[n] = k[3] * k[2];
    n++;
  }
  *nlin = nl;
  *nw = n;
}
