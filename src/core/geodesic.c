/* geodesic: Dijkstra and fast marching with Kimmel-Sethian splits of obtuse corners (see geodesic.h). */
#include "geodesic.h"

#include "geodesic_heat.h"
#include "vec3.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An obtuse corner C of a face, split by the vertex D found by unfolding: the lengths are those of the
 * unfolded plane (|CD| and |AD|, |BD| are not 3D distances when D lies beyond the first neighbour). */
typedef struct split {
  uint32_t face, corner, d;
  double cd, ad, bd;
} split_t;

struct geodesic {
  const mesh_t *m;
  mesh_adjacency_t adj;
  double *elen;        /* 3 nfaces: the length of the edge from corner k to corner k + 1 of each face */
  uint32_t *split_of;  /* 3 nfaces: the split of each corner, or MESH_ADJ_NONE */
  split_t *splits;
  size_t nsplits, unsplit;
  uint32_t *by_d_start, *by_d; /* the splits whose D is each vertex (CSR) */
  geodesic_heat_t *heat; /* made by the first heat query */
  /* scratch of a march */
  uint32_t *heap, *pos;
  unsigned char *state; /* 0 far, 1 in the heap, 2 frozen */
};

#define FROZEN 2

/* ---- plane geometry ---- */

/* The third vertex R of a triangle on edge p q of the plane, |PR| = rp and |QR| = rq, on the side of the
 * line p q away from the origin (where the corner being split sits). */
static void unfold(const double p[2], const double q[2], double rp, double rq, double r[2]) {
  double e[2] = {q[0] - p[0], q[1] - p[1]}, l = hypot(e[0], e[1]);
  double x = (rp * rp - rq * rq + l * l) / (2 * l), y2 = rp * rp - x * x, y = y2 > 0 ? sqrt(y2) : 0;
  double u[2] = {e[0] / l, e[1] / l}, n[2] = {-u[1], u[0]};
  if (n[0] * p[0] + n[1] * p[1] < 0) n[0] = -n[0], n[1] = -n[1];
  r[0] = p[0] + x * u[0] + y * n[0];
  r[1] = p[1] + x * u[1] + y * n[1];
}

/* The vertex of face f that is neither u nor v. */
static uint32_t third(const uint32_t *t, uint32_t u, uint32_t v) {
  for (int k = 0; k < 3; k++)
    if (t[k] != u && t[k] != v) return t[k];
  return t[0];
}

/* The corner k of t whose edge (k, k + 1) joins u and v, or -1. */
static int edge_of(const uint32_t *t, uint32_t u, uint32_t v) {
  for (int k = 0; k < 3; k++)
    if ((t[k] == u && t[(k + 1) % 3] == v) || (t[k] == v && t[(k + 1) % 3] == u)) return k;
  return -1;
}

/* Unfolds from the obtuse corner k of face f: 1 and *s filled when a vertex in the acute wedge is found. */
static int find_split(const geodesic_t *g, uint32_t f, int k, split_t *s) {
  const mesh_t *m = g->m;
  const uint32_t *t = m->faces + 3 * (size_t)f;
  uint32_t c = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
  const double *C = m->vertices + 3 * (size_t)c;
  double la = vec3_dist(C, m->vertices + 3 * (size_t)a), lb = vec3_dist(C, m->vertices + 3 * (size_t)b);
  double lab = vec3_dist(m->vertices + 3 * (size_t)a, m->vertices + 3 * (size_t)b);
  double cosg = (la * la + lb * lb - lab * lab) / (2 * la * lb);
  double gamma = acos(cosg < -1 ? -1 : cosg);
  double A[2] = {la, 0}, B[2] = {lb * cos(gamma), lb * sin(gamma)};
  /* directions within 90 degrees of both CA and CB, with a margin so that neither half is right-angled */
  double lo = gamma - M_PI / 2 + 1e-6, hi = M_PI / 2 - 1e-6;
  uint32_t p = a, q = b, face = f;
  double P[2] = {A[0], A[1]}, Q[2] = {B[0], B[1]};
  for (int step = 0; step < GEODESIC_MAX_UNFOLD; step++) {
    const uint32_t *tf = m->faces + 3 * (size_t)face;
    int e = edge_of(tf, p, q);
    if (e < 0) return 0;
    uint32_t next = g->adj.ff[3 * (size_t)face + e];
    if (next == MESH_ADJ_NONE) return 0;
    const uint32_t *tn = m->faces + 3 * (size_t)next;
    uint32_t r = third(tn, p, q);
    if (r == c || r == p || r == q || r == a || r == b) return 0;
    const double *R3 = m->vertices + 3 * (size_t)r;
    double R[2];
    unfold(P, Q, vec3_dist(m->vertices + 3 * (size_t)p, R3), vec3_dist(m->vertices + 3 * (size_t)q, R3), R);
    double phi = atan2(R[1], R[0]);
    if (phi > lo && phi < hi) {
      *s = (split_t){f, (uint32_t)k, r, hypot(R[0], R[1]), hypot(R[0] - A[0], R[1] - A[1]),
                     hypot(R[0] - B[0], R[1] - B[1])};
      return 1;
    }
    /* the wedge crosses the edge of the new face on the far side of r's direction */
    if (phi <= lo) p = r, P[0] = R[0], P[1] = R[1];
    else q = r, Q[0] = R[0], Q[1] = R[1];
    face = next;
  }
  return 0;
}

static int make_splits(geodesic_t *g) {
  const mesh_t *m = g->m;
  size_t nf = m->nfaces, nv = m->nvertices, cap = 16;
  g->split_of = malloc(3 * nf * sizeof *g->split_of);
  g->splits = malloc(cap * sizeof *g->splits);
  if (!g->split_of || !g->splits) return -1;
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      g->split_of[3 * f + k] = MESH_ADJ_NONE;
      const uint32_t *t = m->faces + 3 * f;
      const double *C = m->vertices + 3 * (size_t)t[k], *A = m->vertices + 3 * (size_t)t[(k + 1) % 3],
                   *B = m->vertices + 3 * (size_t)t[(k + 2) % 3];
      double dot = (A[0] - C[0]) * (B[0] - C[0]) + (A[1] - C[1]) * (B[1] - C[1]) + (A[2] - C[2]) * (B[2] - C[2]);
      if (dot >= 0 || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      split_t s;
      if (!find_split(g, (uint32_t)f, k, &s)) {
        g->unsplit++;
        continue;
      }
      if (g->nsplits == cap) {
        split_t *more = realloc(g->splits, 2 * cap * sizeof *more);
        if (!more) return -1;
        g->splits = more, cap *= 2;
      }
      g->split_of[3 * f + k] = (uint32_t)g->nsplits;
      g->splits[g->nsplits++] = s;
    }
  g->by_d_start = calloc(nv + 1, sizeof *g->by_d_start);
  g->by_d = malloc((g->nsplits + 1) * sizeof *g->by_d);
  if (!g->by_d_start || !g->by_d) return -1;
  for (size_t i = 0; i < g->nsplits; i++) g->by_d_start[g->splits[i].d + 1]++;
  for (size_t v = 0; v < nv; v++) g->by_d_start[v + 1] += g->by_d_start[v];
  uint32_t *fill = g->heap; /* scratch */
  memcpy(fill, g->by_d_start, nv * sizeof *fill);
  for (size_t i = 0; i < g->nsplits; i++) g->by_d[fill[g->splits[i].d]++] = (uint32_t)i;
  return 0;
}

geodesic_t *geodesic_new(const mesh_t *m, char err[BL_ERRLEN]) {
  if (m->nfaces == 0) {
    snprintf(err, BL_ERRLEN, "geodesic distances need a mesh with faces");
    return NULL;
  }
  geodesic_t *g = calloc(1, sizeof *g);
  if (!g) goto oom;
  g->m = m;
  if (mesh_adjacency_build(m, &g->adj, err) != 0) {
    free(g);
    return NULL;
  }
  size_t nv = m->nvertices ? m->nvertices : 1;
  g->elen = malloc(3 * m->nfaces * sizeof *g->elen);
  g->heap = malloc(nv * sizeof *g->heap);
  g->pos = malloc(nv * sizeof *g->pos);
  g->state = malloc(nv);
  if (!g->elen || !g->heap || !g->pos || !g->state) goto oom;
  for (size_t f = 0; f < m->nfaces; f++)
    for (int k = 0; k < 3; k++)
      g->elen[3 * f + k] = vec3_dist(m->vertices + 3 * (size_t)m->faces[3 * f + k],
                                 m->vertices + 3 * (size_t)m->faces[3 * f + (k + 1) % 3]);
  if (make_splits(g) != 0) goto oom;
  return g;
oom:
  geodesic_free(g);
  snprintf(err, BL_ERRLEN, "not enough memory for geodesic distances on a mesh of %zu vertices", m->nvertices);
  return NULL;
}

void geodesic_free(geodesic_t *g) {
  if (!g) return;
  mesh_adjacency_free(&g->adj);
  geodesic_heat_free(g->heat);
  free(g->elen), free(g->split_of), free(g->splits), free(g->by_d_start), free(g->by_d);
  free(g->heap), free(g->pos), free(g->state);
  free(g);
}

const mesh_adjacency_t *geodesic_adjacency(const geodesic_t *g) { return &g->adj; }
const mesh_t *geodesic_mesh(const geodesic_t *g) { return g->m; }

void geodesic_splits(const geodesic_t *g, size_t *split, size_t *unsplit) {
  *split = g->nsplits;
  *unsplit = g->unsplit;
}

/* ---- an indexed binary min-heap of vertices keyed by dist ---- */

typedef struct heap {
  uint32_t *v, *pos; /* pos[vertex]: its place in v */
  size_t n;
  const double *key;
} heap_t;

static void heap_swap(heap_t *h, size_t i, size_t j) {
  uint32_t a = h->v[i], b = h->v[j];
  h->v[i] = b, h->v[j] = a;
  h->pos[b] = (uint32_t)i, h->pos[a] = (uint32_t)j;
}

static void heap_up(heap_t *h, size_t i) {
  while (i > 0) {
    size_t p = (i - 1) / 2;
    if (h->key[h->v[p]] <= h->key[h->v[i]]) break;
    heap_swap(h, i, p);
    i = p;
  }
}

static void heap_down(heap_t *h, size_t i) {
  for (;;) {
    size_t l = 2 * i + 1, r = l + 1, s = i;
    if (l < h->n && h->key[h->v[l]] < h->key[h->v[s]]) s = l;
    if (r < h->n && h->key[h->v[r]] < h->key[h->v[s]]) s = r;
    if (s == i) return;
    heap_swap(h, i, s);
    i = s;
  }
}

static void heap_push(heap_t *h, uint32_t v) {
  h->v[h->n] = v;
  h->pos[v] = (uint32_t)h->n;
  heap_up(h, h->n++);
}

static uint32_t heap_pop(heap_t *h) {
  uint32_t top = h->v[0];
  h->n--;
  if (h->n) {
    h->v[0] = h->v[h->n];
    h->pos[h->v[0]] = 0;
    heap_down(h, 0);
  }
  return top;
}

/* ---- a march ---- */

typedef struct march {
  geodesic_t *g;
  const double *V;
  const double *slow;
  double *dist;
  int32_t *labels;
  heap_t h;
} march_t;

static double slowness(const march_t *w, uint32_t v) { return w->slow ? w->slow[v] : 1; }

/* A candidate time for C, with the label it would carry. */
typedef struct cand {
  double t;
  int32_t label;
} cand_t;

static void consider(cand_t *best, double t, int32_t label) {
  if (t < best->t) best->t = t, best->label = label;
}

/* The planar wave through X and Y (times tx, ty, edge length lxy) at the corner C (|XC| = lx, |YC| = ly),
 * slowness s: the virtual source S lies on the far side of XY from C at distances tx / s, ty / s from X
 * and Y; when the ray from S to C crosses the segment XY, C's time is s |SC|, else it is reached along an
 * edge. */
static double wave(double tx, double ty, double lxy, double lx, double ly, double s) {
  double rx = tx / s, ry = ty / s;
  double cx = (lx * lx - ly * ly + lxy * lxy) / (2 * lxy), cy2 = lx * lx - cx * cx;
  double edge = fmin(tx + s * lx, ty + s * ly);
  if (cy2 <= 0) return edge;
  double sx = (rx * rx - ry * ry + lxy * lxy) / (2 * lxy), sy2 = rx * rx - sx * sx;
  if (sy2 < 0) return edge;
  double cy = sqrt(cy2), sy = -sqrt(sy2);
  double cross = sx + (cx - sx) * (0 - sy) / (cy - sy); /* where S -> C meets the line XY */
  if (cross < 0 || cross > lxy) return edge;
  double t = s * hypot(cx - sx, cy - sy);
  return t < edge ? t : edge;
}

static int32_t nearer(const march_t *w, uint32_t x, uint32_t y) {
  return w->dist[x] <= w->dist[y] ? w->labels[x] : w->labels[y];
}

/* The best time of corner k of face f from its frozen neighbours in that face (or its split). */
static void update_corner(const march_t *w, uint32_t f, int k, cand_t *best) {
  const geodesic_t *g = w->g;
  const uint32_t *t = g->m->faces + 3 * (size_t)f;
  uint32_t c = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
  const double *len = g->elen + 3 * (size_t)f;
  int fa = g->state[a] == FROZEN, fb = g->state[b] == FROZEN;
  double s = slowness(w, c), la = len[k], lb = len[(k + 2) % 3];
  if (fa) consider(best, w->dist[a] + s * la, w->labels ? w->labels[a] : 0);
  if (fb) consider(best, w->dist[b] + s * lb, w->labels ? w->labels[b] : 0);
  uint32_t si = g->split_of[3 * (size_t)f + k];
  if (si == MESH_ADJ_NONE) {
    if (fa && fb)
      consider(best, wave(w->dist[a], w->dist[b], len[(k + 1) % 3], la, lb, s), w->labels ? nearer(w, a, b) : 0);
    return;
  }
  const split_t *sp = &g->splits[si];
  uint32_t d = sp->d;
  if (g->state[d] != FROZEN) return;
  consider(best, w->dist[d] + s * sp->cd, w->labels ? w->labels[d] : 0);
  if (fa) consider(best, wave(w->dist[a], w->dist[d], sp->ad, la, sp->cd, s), w->labels ? nearer(w, a, d) : 0);
  if (fb) consider(best, wave(w->dist[d], w->dist[b], sp->bd, sp->cd, lb, s), w->labels ? nearer(w, d, b) : 0);
}

static void offer(march_t *w, uint32_t c, const cand_t *best) {
  geodesic_t *g = w->g;
  if (!(best->t < w->dist[c])) return;
  w->dist[c] = best->t;
  if (w->labels) w->labels[c] = best->label;
  if (g->state[c] == 1) {
    heap_up(&w->h, w->h.pos[c]);
  } else {
    g->state[c] = 1;
    heap_push(&w->h, c);
  }
}

static void fmm_freeze(march_t *w, uint32_t v) {
  const geodesic_t *g = w->g;
  const mesh_adjacency_t *adj = &g->adj;
  for (uint32_t i = adj->vf_start[v]; i < adj->vf_start[v + 1]; i++) {
    uint32_t f = adj->vf[i];
    const uint32_t *t = g->m->faces + 3 * (size_t)f;
    for (int k = 0; k < 3; k++) {
      if (t[k] == v || g->state[t[k]] == FROZEN) continue;
      cand_t best = {INFINITY, 0};
      update_corner(w, f, k, &best);
      offer(w, t[k], &best);
    }
  }
  for (uint32_t i = g->by_d_start[v]; i < g->by_d_start[v + 1]; i++) {
    const split_t *sp = &g->splits[g->by_d[i]];
    uint32_t c = g->m->faces[3 * (size_t)sp->face + sp->corner];
    if (g->state[c] == FROZEN) continue;
    cand_t best = {INFINITY, 0};
    update_corner(w, sp->face, (int)sp->corner, &best);
    offer(w, c, &best);
  }
}

static void dijkstra_freeze(march_t *w, uint32_t v) {
  const geodesic_t *g = w->g;
  const mesh_adjacency_t *adj = &g->adj;
  double sv = slowness(w, v);
  for (uint32_t i = adj->vv_start[v]; i < adj->vv_start[v + 1]; i++) {
    uint32_t u = adj->vv[i];
    if (g->state[u] == FROZEN) continue;
    cand_t c = {w->dist[v] + 0.5 * (sv + slowness(w, u)) * vec3_dist(w->V + 3 * (size_t)v, w->V + 3 * (size_t)u),
                w->labels ? w->labels[v] : 0};
    offer(w, u, &c);
  }
}

static int check_query(const geodesic_t *g, const geodesic_query_t *q, char err[BL_ERRLEN]) {
  size_t nv = g->m->nvertices;
  if (q->nsources == 0) {
    snprintf(err, BL_ERRLEN, "geodesic distances need at least one source vertex");
    return -1;
  }
  for (size_t i = 0; i < q->nsources; i++)
    if (q->sources[i] >= nv) {
      snprintf(err, BL_ERRLEN, "source vertex %lu out of range 1..%zu", (unsigned long)q->sources[i] + 1, nv);
      return -1;
    }
  if (q->slowness)
    for (size_t v = 0; v < nv; v++)
      if (!(q->slowness[v] > 0) || !isfinite(q->slowness[v])) {
        snprintf(err, BL_ERRLEN, "slowness of vertex %zu must be finite and positive (got %g)", v + 1,
                 q->slowness[v]);
        return -1;
      }
  return 0;
}

/* The heat method's distances, INFINITY on the components without a source and beyond the limit. */
static int heat_march(geodesic_t *g, const geodesic_query_t *q, double *dist, char err[BL_ERRLEN]) {
  if (q->slowness || q->source_labels) {
    snprintf(err, BL_ERRLEN, "the heat method takes no slowness nor labels (use fast marching)");
    return -1;
  }
  if (!g->heat && !(g->heat = geodesic_heat_new(g->m, err))) return -1;
  if (geodesic_heat_distance(g->heat, q->sources, q->nsources, dist, err) != 0) return -1;
  size_t nv = g->m->nvertices, n = 0;
  memset(g->state, 0, nv);
  for (size_t i = 0; i < q->nsources; i++)
    if (!g->state[q->sources[i]]) g->state[q->sources[i]] = 1, g->heap[n++] = q->sources[i];
  for (size_t i = 0; i < n; i++)
    for (uint32_t j = g->adj.vv_start[g->heap[i]]; j < g->adj.vv_start[g->heap[i] + 1]; j++)
      if (!g->state[g->adj.vv[j]]) g->state[g->adj.vv[j]] = 1, g->heap[n++] = g->adj.vv[j];
  double limit = q->limit > 0 ? q->limit : INFINITY;
  for (size_t v = 0; v < nv; v++)
    if (!g->state[v] || dist[v] > limit) dist[v] = INFINITY;
  return 0;
}

int geodesic_march(geodesic_t *g, const geodesic_query_t *q, double *dist, int32_t *labels, char err[BL_ERRLEN]) {
  if (check_query(g, q, err) != 0) return -1;
  if (q->method == GEODESIC_HEAT) return heat_march(g, q, dist, err);
  size_t nv = g->m->nvertices;
  march_t w = {g, g->m->vertices, q->slowness, dist, q->source_labels ? labels : NULL, {g->heap, g->pos, 0, dist}};
  double limit = q->limit > 0 ? q->limit : INFINITY;
  memset(g->state, 0, nv);
  for (size_t v = 0; v < nv; v++) dist[v] = INFINITY;
  for (size_t i = 0; i < q->nsources; i++) {
    uint32_t s = q->sources[i];
    if (w.labels && (g->state[s] == 0 || q->source_labels[i] < w.labels[s])) w.labels[s] = q->source_labels[i];
    dist[s] = 0;
    if (g->state[s] == 0) g->state[s] = 1, heap_push(&w.h, s);
  }
  while (w.h.n) {
    uint32_t v = heap_pop(&w.h);
    if (dist[v] > limit) {
      dist[v] = INFINITY;
      g->state[v] = 0;
      break;
    }
    g->state[v] = FROZEN;
    if (q->method == GEODESIC_FMM) fmm_freeze(&w, v);
    else dijkstra_freeze(&w, v);
  }
  for (size_t i = 0; i < w.h.n; i++) dist[w.h.v[i]] = INFINITY; /* beyond the limit */
  return 0;
}

int geodesic_distance(const mesh_t *m, geodesic_method_t method, const uint32_t *sources, size_t nsources,
                      double *dist, char err[BL_ERRLEN]) {
  geodesic_t *g = geodesic_new(m, err);
  if (!g) return -1;
  geodesic_query_t q = {method, sources, nsources, NULL, NULL, 0};
  int status = geodesic_march(g, &q, dist, NULL, err);
  geodesic_free(g);
  return status;
}
