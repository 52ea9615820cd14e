/* mesh_edges: unique edges by bucketing half-edges on their smaller vertex (linear time), and union-find. */
#include "mesh_edges.h"

#include <stdlib.h>
#include <string.h>

typedef struct half {
  uint32_t hi, face;
  int forward;
} half_t;

static int cmp_half(const void *x, const void *y) {
  const half_t *a = x, *b = y;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return a->face < b->face ? -1 : a->face > b->face;
}

int mesh_edges_build(const mesh_t *m, mesh_edges_t *e) {
  e->nedges = 0;
  e->edges = NULL;
  size_t nv = m->nvertices, nh = 3 * m->nfaces;
  size_t *start = calloc(nv + 1, sizeof *start);
  half_t *halves = malloc((nh ? nh : 1) * sizeof *halves);
  if (!start || !halves) goto fail;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    for (int j = 0; j < 3; j++) {
      uint32_t a = t[j], b = t[(j + 1) % 3];
      if (a != b) start[(a < b ? a : b) + 1]++;
    }
  }
  for (size_t i = 0; i < nv; i++) start[i + 1] += start[i];
  size_t *fill = malloc((nv ? nv : 1) * sizeof *fill);
  if (!fill) goto fail;
  memcpy(fill, start, nv * sizeof *fill);
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    for (int j = 0; j < 3; j++) {
      uint32_t a = t[j], b = t[(j + 1) % 3];
      if (a == b) continue;
      uint32_t lo = a < b ? a : b;
      halves[fill[lo]++] = (half_t){a < b ? b : a, (uint32_t)f, a < b};
    }
  }
  free(fill);
  size_t nhalves = start[nv];
  e->edges = malloc((nhalves ? nhalves : 1) * sizeof *e->edges);
  if (!e->edges) goto fail;
  for (size_t lo = 0; lo < nv; lo++) {
    half_t *h = halves + start[lo];
    size_t n = start[lo + 1] - start[lo];
    if (n > 1) qsort(h, n, sizeof *h, cmp_half); /* buckets are tiny: the valence of a vertex */
    for (size_t i = 0; i < n; i++) {
      if (i == 0 || h[i].hi != h[i - 1].hi) {
        e->edges[e->nedges++] = (mesh_edge_t){(uint32_t)lo, h[i].hi, 0, 0, h[i].face, UINT32_MAX};
      }
      mesh_edge_t *edge = &e->edges[e->nedges - 1];
      if (edge->nfaces == 1) edge->f1 = h[i].face;
      edge->nfaces++;
      edge->forward += (uint32_t)h[i].forward;
    }
  }
  free(start);
  free(halves);
  return 0;
fail:
  free(start);
  free(halves);
  mesh_edges_free(e);
  return -1;
}

void mesh_edges_free(mesh_edges_t *e) {
  free(e->edges);
  e->edges = NULL;
  e->nedges = 0;
}

const mesh_edge_t *mesh_edges_find(const mesh_edges_t *e, uint32_t a, uint32_t b) {
  if (a > b) {
    uint32_t t = a;
    a = b;
    b = t;
  }
  size_t lo = 0, hi = e->nedges;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    const mesh_edge_t *x = &e->edges[mid];
    if (x->a < a || (x->a == a && x->b < b))
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < e->nedges && e->edges[lo].a == a && e->edges[lo].b == b) return &e->edges[lo];
  return NULL;
}

int union_find_init(union_find_t *u, size_t n) {
  u->n = n;
  u->parent = malloc((n ? n : 1) * sizeof *u->parent);
  if (!u->parent) return -1;
  for (size_t i = 0; i < n; i++) u->parent[i] = (uint32_t)i;
  return 0;
}

uint32_t union_find_root(union_find_t *u, uint32_t i) {
  while (u->parent[i] != i) {
    u->parent[i] = u->parent[u->parent[i]]; /* path halving */
    i = u->parent[i];
  }
  return i;
}

void union_find_join(union_find_t *u, uint32_t i, uint32_t j) {
  uint32_t a = union_find_root(u, i), b = union_find_root(u, j);
  if (a != b) u->parent[a < b ? b : a] = a < b ? a : b;
}

void union_find_free(union_find_t *u) {
  free(u->parent);
  u->parent = NULL;
}
