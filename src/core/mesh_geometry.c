/* mesh_geometry: measurements of a mesh that do not change it. */
#include "mesh_geometry.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_edges.h"
#include "vec3.h"

static const double *vtx(const mesh_t *m, uint32_t i) { return m->vertices + 3 * (size_t)i; }

void mesh_bbox(const mesh_t *m, double lo[3], double hi[3]) {
  if (m->nvertices == 0) {
    memset(lo, 0, 3 * sizeof *lo);
    memset(hi, 0, 3 * sizeof *hi);
    return;
  }
  for (int k = 0; k < 3; k++) lo[k] = hi[k] = m->vertices[k];
  for (size_t i = 1; i < m->nvertices; i++) {
    for (int k = 0; k < 3; k++) {
      double x = m->vertices[3 * i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  }
}

double mesh_face_normal(const mesh_t *m, size_t f, double normal[3]) {
  const uint32_t *t = m->faces + 3 * f;
  vec3_triangle_normal(normal, vtx(m, t[0]), vtx(m, t[1]), vtx(m, t[2]));
  double len = vec3_norm(normal);
  if (len > 0 && isfinite(len)) {
    vec3_div(normal, normal, len);
  } else {
    memset(normal, 0, 3 * sizeof *normal);
    len = 0;
  }
  return len;
}

double mesh_face_area(const mesh_t *m, size_t f) {
  double n[3];
  return 0.5 * mesh_face_normal(m, f, n);
}

double mesh_area(const mesh_t *m) {
  double area = 0;
  for (size_t f = 0; f < m->nfaces; f++) area += mesh_face_area(m, f);
  return area;
}

void mesh_centroid(const mesh_t *m, double c[3]) {
  double sum[3] = {0, 0, 0}, total = 0, n[3];
  for (size_t f = 0; f < m->nfaces; f++) {
    double w = mesh_face_normal(m, f, n);
    const uint32_t *t = m->faces + 3 * f;
    for (int k = 0; k < 3; k++)
      sum[k] += w * (vtx(m, t[0])[k] + vtx(m, t[1])[k] + vtx(m, t[2])[k]) / 3;
    total += w;
  }
  if (total > 0) {
    vec3_div(c, sum, total);
    return;
  }
  memset(c, 0, 3 * sizeof *c);
  for (size_t i = 0; i < m->nvertices; i++)
    for (int k = 0; k < 3; k++) c[k] += m->vertices[3 * i + k];
  if (m->nvertices) vec3_div(c, c, (double)m->nvertices);
}

double mesh_volume(const mesh_t *m) {
  /* Signed tetrahedra against the bounding-box centre rather than the origin: the same value, with less
   * cancellation for a bone scanned far from the scanner's origin. */
  double lo[3], hi[3], o[3];
  mesh_bbox(m, lo, hi);
  for (int k = 0; k < 3; k++) o[k] = 0.5 * (lo[k] + hi[k]);
  double vol = 0;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    double a[3], b[3], c[3];
    vec3_sub(a, vtx(m, t[0]), o);
    vec3_sub(b, vtx(m, t[1]), o);
    vec3_sub(c, vtx(m, t[2]), o);
    vol += vec3_triple(a, b, c);
  }
  return vol / 6;
}

void mesh_vertex_normals(const mesh_t *m, double *normals) {
  memset(normals, 0, m->nvertices * 3 * sizeof *normals);
  for (size_t f = 0; f < m->nfaces; f++) {
    double n[3];
    double w = mesh_face_normal(m, f, n); /* twice the area: area weighting */
    const uint32_t *t = m->faces + 3 * f;
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) normals[3 * (size_t)t[j] + k] += w * n[k];
  }
  for (size_t i = 0; i < m->nvertices; i++) {
    double *n = normals + 3 * i;
    double len = vec3_norm(n);
    if (len > 0) vec3_div(n, n, len);
  }
}

void mesh_edge_lengths(const mesh_t *m, double *min, double *mean, double *max) {
  *min = *mean = *max = 0;
  mesh_edges_t e;
  if (mesh_edges_build(m, &e) != 0 || e.nedges == 0) {
    mesh_edges_free(&e);
    return;
  }
  double lo = INFINITY, hi = 0, sum = 0;
  for (size_t i = 0; i < e.nedges; i++) {
    double d = vec3_dist(vtx(m, e.edges[i].a), vtx(m, e.edges[i].b));
    if (d < lo) lo = d;
    if (d > hi) hi = d;
    sum += d;
  }
  *min = lo;
  *max = hi;
  *mean = sum / (double)e.nedges;
  mesh_edges_free(&e);
}
