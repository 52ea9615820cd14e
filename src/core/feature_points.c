/* feature_points: local depth over balls of vertices, salient and boundary points (see feature_points.h). */
#include "feature_points.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_geometry.h"

void feature_options_defaults(feature_options_t *o) {
  memset(o, 0, sizeof *o);
  o->smooth = 2;
  o->method = GEODESIC_FMM;
}

static double diagonal(const mesh_t *m) {
  double lo[3], hi[3];
  mesh_bbox(m, lo, hi);
  return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double feature_default_radius(const mesh_t *m) {
  double lo, mean, hi;
  mesh_edge_lengths(m, &lo, &mean, &hi);
  return fmax(0.01 * diagonal(m), 2 * mean);
}

size_t feature_ball(const mesh_t *m, const mesh_adjacency_t *adj, uint32_t v, double radius, uint32_t *stamp,
                    uint32_t *tick, uint32_t *ball) {
  if (++*tick == 0) { /* wrapped: every stamp could look current */
    memset(stamp, 0, m->nvertices * sizeof *stamp);
    *tick = 1;
  }
  const double *p = m->vertices + 3 * (size_t)v;
  double r2 = radius * radius;
  size_t n = 0;
  ball[n++] = v;
  stamp[v] = *tick;
  for (size_t i = 0; i < n; i++) {
    uint32_t u = ball[i];
    for (uint32_t j = adj->vv_start[u]; j < adj->vv_start[u + 1]; j++) {
      uint32_t w = adj->vv[j];
      if (stamp[w] == *tick) continue;
      stamp[w] = *tick;
      const double *q = m->vertices + 3 * (size_t)w;
      double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= r2) ball[n++] = w;
    }
  }
  return n;
}

/* The depth of v over its ball: the signed height of largest magnitude along the ball's mean normal. */
static double ball_depth(const mesh_t *m, const double *normals, uint32_t v, const uint32_t *ball, size_t n) {
  double nrm[3] = {0, 0, 0};
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) nrm[k] += normals[3 * (size_t)ball[i] + k];
  double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  if (!(len > 0)) return 0;
  const double *p = m->vertices + 3 * (size_t)v;
  double lo = 0, hi = 0;
  for (size_t i = 1; i < n; i++) {
    const double *q = m->vertices + 3 * (size_t)ball[i];
    double h = ((q[0] - p[0]) * nrm[0] + (q[1] - p[1]) * nrm[1] + (q[2] - p[2]) * nrm[2]) / len;
    if (h < lo) lo = h;
    if (h > hi) hi = h;
  }
  return hi > -lo ? hi : lo;
}

static void smooth_values(const mesh_adjacency_t *adj, size_t nv, double *x, double *tmp, int passes) {
  for (int p = 0; p < passes; p++) {
    for (size_t v = 0; v < nv; v++) {
      double s = x[v];
      for (uint32_t j = adj->vv_start[v]; j < adj->vv_start[v + 1]; j++) s += x[adj->vv[j]];
      tmp[v] = s / (double)(1 + adj->vv_start[v + 1] - adj->vv_start[v]);
    }
    memcpy(x, tmp, nv * sizeof *x);
  }
}

int feature_local_depth(const mesh_t *m, const mesh_adjacency_t *adj, double radius, int smooth, double *depth,
                        char err[BL_ERRLEN]) {
  if (!(radius > 0) || !isfinite(radius)) {
    snprintf(err, BL_ERRLEN, "local depth radius must be finite and positive (got %g)", radius);
    return -1;
  }
  size_t nv = m->nvertices;
  double *normals = malloc((3 * nv + 1) * sizeof *normals), *tmp = NULL;
  int failed = 0;
  if (!normals) goto oom;
  mesh_vertex_normals(m, normals);
  int closed = 1; /* the volume of an open surface says nothing of its orientation */
  for (size_t i = 0; i < 3 * m->nfaces && closed; i++) closed = adj->ff[i] != MESH_ADJ_NONE;
  if (closed && mesh_volume(m) < 0) /* an inward-oriented scan: its vertex normals point in */
    for (size_t i = 0; i < 3 * nv; i++) normals[i] = -normals[i];
#pragma omp parallel if (nv > 20000) reduction(| : failed)
  {
    uint32_t *stamp = calloc(nv + 1, sizeof *stamp), *ball = malloc((nv + 1) * sizeof *ball), tick = 0;
    if (!stamp || !ball) failed = 1;
#pragma omp for schedule(dynamic, 256)
    for (size_t v = 0; v < nv; v++) {
      if (!stamp || !ball) continue;
      size_t n = feature_ball(m, adj, (uint32_t)v, radius, stamp, &tick, ball);
      depth[v] = ball_depth(m, normals, (uint32_t)v, ball, n);
    }
    free(stamp);
    free(ball);
  }
  tmp = failed ? NULL : malloc((nv + 1) * sizeof *tmp);
  if (!tmp) goto oom;
  smooth_values(adj, nv, depth, tmp, smooth);
  free(tmp);
  free(normals);
  return 0;
oom:
  free(normals);
  snprintf(err, BL_ERRLEN, "not enough memory for the local depth of a mesh of %zu vertices", nv);
  return -1;
}

void features_free(features_t *f) {
  free(f->salient), free(f->boundary), free(f->depth), free(f->distance);
  memset(f, 0, sizeof *f);
}

static uint32_t centre_vertex(const mesh_t *m) {
  double c[3] = {0, 0, 0}, best = INFINITY;
  uint32_t at = 0;
  for (size_t v = 0; v < m->nvertices; v++)
    for (int k = 0; k < 3; k++) c[k] += m->vertices[3 * v + k];
  for (int k = 0; k < 3; k++) c[k] /= (double)m->nvertices;
  for (size_t v = 0; v < m->nvertices; v++) {
    const double *p = m->vertices + 3 * v;
    double d = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]);
    if (d < best) best = d, at = (uint32_t)v;
  }
  return at;
}

/* u beats v as a maximum: farther, or as far and of lower index (a plateau keeps one maximum) */
static int beats(const double *d, uint32_t u, uint32_t v) { return d[u] > d[v] || (d[u] == d[v] && u < v); }

static const double *sort_key;
static int by_distance_desc(const void *x, const void *y) {
  uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
  return sort_key[a] > sort_key[b] ? -1 : sort_key[a] < sort_key[b] ? 1 : (a > b) - (a < b);
}

static int salient_points(const mesh_t *m, const mesh_adjacency_t *adj, features_t *f, double salient_depth) {
  size_t nv = m->nvertices, n = 0;
  const double *d = f->distance;
  uint32_t *stamp = calloc(nv + 1, sizeof *stamp), *ball = malloc((nv + 1) * sizeof *ball), tick = 0;
  f->salient = malloc((nv + 1) * sizeof *f->salient);
  if (!stamp || !ball || !f->salient) {
    free(stamp), free(ball);
    return -1;
  }
  for (size_t v = 0; v < nv; v++) {
    if (!isfinite(d[v]) || !(f->depth[v] < -salient_depth)) continue;
    int top = 1;
    for (uint32_t j = adj->vv_start[v]; j < adj->vv_start[v + 1] && top; j++) top = !beats(d, adj->vv[j], (uint32_t)v);
    if (!top) continue;
    size_t k = feature_ball(m, adj, (uint32_t)v, f->salient_radius, stamp, &tick, ball);
    for (size_t i = 1; i < k && top; i++) top = !beats(d, ball[i], (uint32_t)v);
    if (top) f->salient[n++] = (uint32_t)v;
  }
  f->nsalient = n;
  sort_key = d; /* single-threaded: the features of one mesh */
  qsort(f->salient, n, sizeof *f->salient, by_distance_desc);
  free(stamp), free(ball);
  return 0;
}

int feature_points(geodesic_t *g, const feature_options_t *o, features_t *out, char err[BL_ERRLEN]) {
  memset(out, 0, sizeof *out);
  const mesh_adjacency_t *adj = geodesic_adjacency(g);
  const mesh_t *m = geodesic_mesh(g);
  size_t nv = m->nvertices;
  if (o->smooth < 0 || o->salient_radius < 0 || o->salient_depth < 0 || !isfinite(o->salient_radius) ||
      !isfinite(o->salient_depth) || !isfinite(o->boundary_depth) || o->radius < 0) {
    snprintf(err, BL_ERRLEN, "feature options: radii, depths and smoothing passes must be finite, not negative");
    return -1;
  }
  out->radius = o->radius > 0 ? o->radius : feature_default_radius(m);
  out->salient_radius = o->salient_radius > 0 ? o->salient_radius : 0.05 * diagonal(m);
  out->boundary_depth = o->boundary_depth != 0 ? o->boundary_depth : 0.1 * out->radius;
  out->depth = malloc((nv + 1) * sizeof *out->depth);
  out->distance = malloc((nv + 1) * sizeof *out->distance);
  out->boundary = malloc((nv + 1) * sizeof *out->boundary);
  if (!out->depth || !out->distance || !out->boundary) goto oom;
  if (feature_local_depth(m, adj, out->radius, o->smooth, out->depth, err) != 0) goto fail;
  out->centre = centre_vertex(m);
  geodesic_query_t q = {o->method, &out->centre, 1, NULL, NULL, 0};
  if (geodesic_march(g, &q, out->distance, NULL, err) != 0) goto fail;
  if (salient_points(m, adj, out, o->salient_depth) != 0) goto oom;
  for (size_t v = 0; v < nv; v++)
    if (out->depth[v] > out->boundary_depth) out->boundary[out->nboundary++] = (uint32_t)v;
  return 0;
oom:
  snprintf(err, BL_ERRLEN, "not enough memory for the feature points of a mesh of %zu vertices", nv);
fail:
  features_free(out);
  return -1;
}
