/* laplacian: cotangent weights summed per unique edge (mesh_edges.h). */
#include "laplacian.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_edges.h"
#include "vec3.h"

void laplacian_free(laplacian_t *l) {
  free(l->rows), free(l->cols), free(l->values), free(l->mass);
  memset(l, 0, sizeof *l);
}

/* cot of the angle at p between p->a and p->b */
static double cot_at(const double *p, const double *a, const double *b) {
  double u[3], v[3], c[3];
  vec3_sub(u, a, p);
  vec3_sub(v, b, p);
  vec3_cross(c, u, v);
  double s = vec3_norm(c);
  return s > 0 ? vec3_dot(u, v) / s : 0;
}

int laplacian_cotan(const mesh_t *m, laplacian_t *out, char err[BL_ERRLEN]) {
  memset(out, 0, sizeof *out);
  size_t nv = m->nvertices;
  mesh_edges_t e;
  if (mesh_edges_build(m, &e) != 0) goto oom;
  out->n = nv;
  out->nnz = nv + e.nedges;
  out->rows = malloc((out->nnz + 1) * sizeof *out->rows);
  out->cols = malloc((out->nnz + 1) * sizeof *out->cols);
  out->values = calloc(out->nnz + 1, sizeof *out->values);
  out->mass = calloc(nv + 1, sizeof *out->mass);
  if (!out->rows || !out->cols || !out->values || !out->mass) {
    mesh_edges_free(&e);
    goto oom;
  }
  for (size_t i = 0; i < nv; i++) out->rows[i] = out->cols[i] = (uint32_t)i;
  for (size_t k = 0; k < e.nedges; k++) out->rows[nv + k] = e.edges[k].a, out->cols[nv + k] = e.edges[k].b;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const double *p[3] = {m->vertices + 3 * (size_t)t[0], m->vertices + 3 * (size_t)t[1], m->vertices + 3 * (size_t)t[2]};
    double third = vec3_triangle_area(p[0], p[1], p[2]) / 3;
    for (int k = 0; k < 3; k++) {
      out->mass[t[k]] += third;
      /* the edge opposite corner k, weighted by the cotangent at k */
      uint32_t a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      double w = 0.5 * cot_at(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
      const mesh_edge_t *x = mesh_edges_find(&e, a, b);
      if (!x) continue;
      out->values[nv + (size_t)(x - e.edges)] -= w;
      out->values[a] += w;
      out->values[b] += w;
    }
  }
  mesh_edges_free(&e);
  return 0;
oom:
  laplacian_free(out);
  snprintf(err, BL_ERRLEN, "not enough memory for the Laplacian of a mesh of %zu vertices", nv);
  return -1;
}
