/* mesh_adjacency: counting passes over the corners, then fills (see mesh_adjacency.h). */
#include "mesh_adjacency.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_edges.h"

void mesh_adjacency_free(mesh_adjacency_t *a) {
  free(a->vv_start), free(a->vv), free(a->vf_start), free(a->vf), free(a->ff);
  memset(a, 0, sizeof *a);
}

static void vertex_faces(const mesh_t *m, mesh_adjacency_t *a) {
  size_t nv = m->nvertices;
  memset(a->vf_start, 0, (nv + 1) * sizeof *a->vf_start);
  for (size_t c = 0; c < 3 * m->nfaces; c++) a->vf_start[m->faces[c] + 1]++;
  for (size_t v = 0; v < nv; v++) a->vf_start[v + 1] += a->vf_start[v];
  uint32_t *fill = a->vv_start; /* borrowed as scratch: filled for real afterwards */
  memcpy(fill, a->vf_start, nv * sizeof *fill);
  for (size_t f = 0; f < m->nfaces; f++)
    for (int k = 0; k < 3; k++) {
      uint32_t v = m->faces[3 * f + k];
      /* a face that repeats a vertex is listed once for it */
      if (k == 0 || (v != m->faces[3 * f] && (k == 1 || v != m->faces[3 * f + 1]))) a->vf[fill[v]++] = (uint32_t)f;
    }
  /* close the gaps that repeated vertices left, keeping the order */
  uint32_t out = 0;
  for (size_t v = 0; v < nv; v++) {
    uint32_t lo = a->vf_start[v], hi = fill[v];
    a->vf_start[v] = out;
    for (uint32_t i = lo; i < hi; i++) a->vf[out++] = a->vf[i];
  }
  a->vf_start[nv] = out;
}

static void vertex_neighbours(const mesh_edges_t *e, size_t nv, mesh_adjacency_t *a) {
  memset(a->vv_start, 0, (nv + 1) * sizeof *a->vv_start);
  for (size_t i = 0; i < e->nedges; i++) a->vv_start[e->edges[i].a + 1]++, a->vv_start[e->edges[i].b + 1]++;
  for (size_t v = 0; v < nv; v++) a->vv_start[v + 1] += a->vv_start[v];
  uint32_t *fill = a->ff; /* scratch of at least nv entries until faces are filled */
  memcpy(fill, a->vv_start, nv * sizeof *fill);
  /* edges are sorted by (a, b): b's lower neighbours arrive in ascending order before its higher ones */
  for (size_t i = 0; i < e->nedges; i++) a->vv[fill[e->edges[i].b]++] = e->edges[i].a;
  for (size_t i = 0; i < e->nedges; i++) a->vv[fill[e->edges[i].a]++] = e->edges[i].b;
}

/* The corner k of face f whose edge (k, k + 1) joins u and v (either way), or -1. */
static int edge_corner(const uint32_t *t, uint32_t u, uint32_t v) {
  for (int k = 0; k < 3; k++) {
    uint32_t p = t[k], q = t[(k + 1) % 3];
    if ((p == u && q == v) || (p == v && q == u)) return k;
  }
  return -1;
}

static void face_faces(const mesh_t *m, const mesh_edges_t *e, uint32_t *ff) {
  for (size_t c = 0; c < 3 * m->nfaces; c++) ff[c] = MESH_ADJ_NONE;
  for (size_t i = 0; i < e->nedges; i++) {
    const mesh_edge_t *x = &e->edges[i];
    if (x->nfaces != 2) continue;
    int k0 = edge_corner(m->faces + 3 * (size_t)x->f0, x->a, x->b);
    int k1 = edge_corner(m->faces + 3 * (size_t)x->f1, x->a, x->b);
    if (k0 < 0 || k1 < 0) continue;
    ff[3 * (size_t)x->f0 + k0] = x->f1;
    ff[3 * (size_t)x->f1 + k1] = x->f0;
  }
}

int mesh_adjacency_build(const mesh_t *m, mesh_adjacency_t *a, char err[BL_ERRLEN]) {
  memset(a, 0, sizeof *a);
  size_t nv = m->nvertices, nc = 3 * m->nfaces;
  if (nc > (size_t)INT32_MAX || nv > (size_t)INT32_MAX) {
    snprintf(err, BL_ERRLEN, "a mesh of %zu vertices and %zu faces is too large for an adjacency", nv, m->nfaces);
    return -1;
  }
  mesh_edges_t e;
  if (mesh_edges_build(m, &e) != 0) goto oom;
  a->nvertices = nv;
  a->nfaces = m->nfaces;
  a->vv_start = malloc((nv + 1) * sizeof *a->vv_start);
  a->vf_start = malloc((nv + 1) * sizeof *a->vf_start);
  a->vv = malloc((2 * e.nedges + 1) * sizeof *a->vv);
  a->vf = malloc((nc + 1) * sizeof *a->vf);
  a->ff = malloc(((nc > nv ? nc : nv) + 1) * sizeof *a->ff);
  if (!a->vv_start || !a->vf_start || !a->vv || !a->vf || !a->ff) {
    mesh_edges_free(&e);
    goto oom;
  }
  vertex_faces(m, a);
  vertex_neighbours(&e, nv, a);
  face_faces(m, &e, a->ff);
  mesh_edges_free(&e);
  return 0;
oom:
  mesh_adjacency_free(a);
  snprintf(err, BL_ERRLEN, "not enough memory for the adjacency of a mesh of %zu vertices", nv);
  return -1;
}
