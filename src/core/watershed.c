/* watershed: one labelled march with a depth-driven slowness, then the connectivity of each region. */
#include "watershed.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void watershed_options_defaults(watershed_options_t *o) {
  memset(o, 0, sizeof *o);
  o->barrier = 20;
  o->method = GEODESIC_FMM;
}

int watershed(geodesic_t *g, const uint32_t *markers, const int32_t *marker_labels, size_t nmarkers,
              const watershed_options_t *o, int32_t unreached, int32_t *labels, double *arrival,
              char err[BL_ERRLEN]) {
  const mesh_t *m = geodesic_mesh(g);
  size_t nv = m->nvertices;
  if (nmarkers == 0) {
    snprintf(err, BL_ERRLEN, "a watershed needs at least one marker");
    return -1;
  }
  if (!(o->barrier >= 0) || !isfinite(o->barrier) || (o->depth && !(o->boundary_depth > 0))) {
    snprintf(err, BL_ERRLEN, "watershed: the barrier must be finite and not negative, the boundary depth positive");
    return -1;
  }
  double *slow = o->depth && o->barrier > 0 ? malloc((nv + 1) * sizeof *slow) : NULL;
  double *t = arrival ? arrival : malloc((nv + 1) * sizeof *t);
  if ((o->depth && o->barrier > 0 && !slow) || !t) {
    free(slow);
    if (!arrival) free(t);
    snprintf(err, BL_ERRLEN, "not enough memory for a watershed on a mesh of %zu vertices", nv);
    return -1;
  }
  for (size_t v = 0; slow && v < nv; v++) {
    double x = (o->depth[v] - o->boundary_depth) / o->boundary_depth;
    slow[v] = 1 + (x > 0 && isfinite(x) ? o->barrier * x : 0);
  }
  geodesic_query_t q = {o->method, markers, nmarkers, marker_labels, slow, 0};
  int status = geodesic_march(g, &q, t, labels, err);
  if (status == 0) {
    for (size_t v = 0; v < nv; v++)
      if (isinf(t[v])) labels[v] = unreached;
    if (watershed_connect(geodesic_adjacency(g), markers, marker_labels, nmarkers, labels) < 0) {
      snprintf(err, BL_ERRLEN, "not enough memory for a watershed on a mesh of %zu vertices", nv);
      status = -1;
    }
  }
  free(slow);
  if (!arrival) free(t);
  return status;
}

/* The pieces: connected components of equal labels (comp[v] the piece of v, returns the count). */
static size_t pieces(const mesh_adjacency_t *adj, const int32_t *labels, uint32_t *comp, uint32_t *queue) {
  size_t nv = adj->nvertices, n = 0;
  for (size_t v = 0; v < nv; v++) comp[v] = UINT32_MAX;
  for (size_t s = 0; s < nv; s++) {
    if (comp[s] != UINT32_MAX) continue;
    size_t head = 0, tail = 0;
    comp[s] = (uint32_t)n;
    queue[tail++] = (uint32_t)s;
    while (head < tail) {
      uint32_t v = queue[head++];
      for (uint32_t j = adj->vv_start[v]; j < adj->vv_start[v + 1]; j++) {
        uint32_t u = adj->vv[j];
        if (comp[u] == UINT32_MAX && labels[u] == labels[v]) comp[u] = (uint32_t)n, queue[tail++] = u;
      }
    }
    n++;
  }
  return n;
}

static int cmp_int32(const void *x, const void *y) {
  int32_t a = *(const int32_t *)x, b = *(const int32_t *)y;
  return (a > b) - (a < b);
}

/* Moves the piece of v (unkept) to the label it shares the most edges with; returns its size, or 0 when it
 * borders nothing (a component of its own). in_piece marks its members during the call. */
static size_t move_piece(const mesh_adjacency_t *adj, uint32_t v, uint32_t *comp, uint32_t *queue,
                         int32_t *labels) {
  uint32_t c = comp[v], mark = UINT32_MAX - 1;
  size_t head = 0, tail = 0;
  queue[tail++] = v;
  comp[v] = mark;
  while (head < tail) {
    uint32_t x = queue[head++];
    for (uint32_t j = adj->vv_start[x]; j < adj->vv_start[x + 1]; j++)
      if (comp[adj->vv[j]] == c) comp[adj->vv[j]] = mark, queue[tail++] = adj->vv[j];
  }
  int32_t seen[16];
  size_t count[16], nseen = 0;
  for (size_t i = 0; i < tail; i++) {
    uint32_t x = queue[i];
    for (uint32_t j = adj->vv_start[x]; j < adj->vv_start[x + 1]; j++) {
      uint32_t u = adj->vv[j];
      if (comp[u] == mark) continue;
      size_t k = 0;
      while (k < nseen && seen[k] != labels[u]) k++;
      if (k == nseen && nseen < 16) seen[nseen] = labels[u], count[nseen++] = 0;
      if (k < nseen) count[k]++;
    }
  }
  size_t best = 0;
  for (size_t k = 1; k < nseen; k++)
    if (count[k] > count[best] || (count[k] == count[best] && seen[k] < seen[best])) best = k;
  if (nseen == 0) return 0;
  for (size_t i = 0; i < tail; i++) labels[queue[i]] = seen[best];
  return tail;
}

long watershed_connect(const mesh_adjacency_t *adj, const uint32_t *markers, const int32_t *marker_labels,
                       size_t nmarkers, int32_t *labels) {
  size_t nv = adj->nvertices, nlab = 0;
  long moved = 0;
  uint32_t *comp = malloc((nv + 1) * sizeof *comp), *queue = malloc((nv + 1) * sizeof *queue);
  int32_t *marked = malloc((nmarkers + 1) * sizeof *marked);
  unsigned char *keep = NULL;
  uint32_t *count = NULL, *best = malloc((nmarkers + 1) * sizeof *best);
  if (!comp || !queue || !marked || !best) goto oom;
  memcpy(marked, marker_labels, nmarkers * sizeof *marked);
  qsort(marked, nmarkers, sizeof *marked, cmp_int32);
  for (size_t i = 0; i < nmarkers; i++)
    if (nlab == 0 || marked[nlab - 1] != marked[i]) marked[nlab++] = marked[i];
  /* a piece moves to a neighbour; repeat, since a piece may first border only pieces that move too */
  for (int round = 0; round < 64; round++) {
    size_t n = pieces(adj, labels, comp, queue);
    free(keep);
    free(count);
    keep = calloc(n + 1, 1);
    count = calloc(n + 1, sizeof *count);
    if (!keep || !count) goto oom;
    /* of each label's pieces, the one holding most of its markers stays */
    for (size_t i = 0; i < nmarkers; i++)
      if (labels[markers[i]] == marker_labels[i]) count[comp[markers[i]]]++;
    for (size_t k = 0; k < nlab; k++) best[k] = UINT32_MAX;
    for (size_t i = 0; i < nmarkers; i++) {
      if (labels[markers[i]] != marker_labels[i]) continue;
      uint32_t p = comp[markers[i]];
      size_t k = (size_t)((const int32_t *)bsearch(&marker_labels[i], marked, nlab, sizeof *marked, cmp_int32) - marked);
      if (best[k] == UINT32_MAX || count[p] > count[best[k]] || (count[p] == count[best[k]] && p < best[k])) best[k] = p;
    }
    for (size_t k = 0; k < nlab; k++)
      if (best[k] != UINT32_MAX) keep[best[k]] = 1;
    /* a label without markers (the caller's `unreached`) keeps its pieces */
    for (size_t v = 0; v < nv; v++)
      if (!bsearch(&labels[v], marked, nlab, sizeof *marked, cmp_int32)) keep[comp[v]] = 1;
    long before = moved;
    for (size_t v = 0; v < nv; v++)
      if (comp[v] != UINT32_MAX - 1 && !keep[comp[v]]) moved += (long)move_piece(adj, (uint32_t)v, comp, queue, labels);
    if (moved == before) break;
  }
  free(comp), free(queue), free(keep), free(marked), free(count), free(best);
  return moved;
oom:
  free(comp), free(queue), free(keep), free(marked), free(count), free(best);
  return -1;
}
