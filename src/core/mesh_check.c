/* mesh_check: a validity report of a mesh, and the repairs that are safe to make automatically. */
#include "mesh_check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"
#include "mesh_edges.h"
#include "mesh_geometry.h"
#include "vec3.h"

static void nomem(char err[BL_ERRLEN]) {
  if (err) snprintf(err, BL_ERRLEN, "not enough memory to check the mesh");
}

/* ---- vertex order by coordinates: duplicates are neighbours ---- */

static const double *sort_coords;
static int cmp_vertex(const void *x, const void *y) {
  const double *a = sort_coords + 3 * (size_t)*(const uint32_t *)x;
  const double *b = sort_coords + 3 * (size_t)*(const uint32_t *)y;
  for (int k = 0; k < 3; k++)
    if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
  uint32_t i = *(const uint32_t *)x, j = *(const uint32_t *)y;
  return i < j ? -1 : i > j;
}

/* map[i] = the first vertex with the coordinates of i (itself if none earlier). Quantised to `tol` when
 * tol > 0, so that near-coincident points weld (those straddling a grid cell boundary do not). */
static int weld_map(const mesh_t *m, double tol, uint32_t *map) {
  size_t n = m->nvertices;
  arena_t a = ARENA_INIT;
  uint32_t *order = arena_alloc(&a, n, sizeof *order);
  double *q = tol > 0 ? arena_alloc(&a, 3 * n, sizeof *q) : NULL;
  if (a.failed) {
    arena_free(&a);
    return -1;
  }
  const double *coords = m->vertices;
  if (tol > 0) {
    for (size_t i = 0; i < 3 * n; i++) q[i] = floor(m->vertices[i] / tol + 0.5);
    coords = q;
  }
  for (size_t i = 0; i < n; i++) order[i] = (uint32_t)i;
  sort_coords = coords; /* qsort has no context argument in C11 */
  qsort(order, n, sizeof *order, cmp_vertex);
  for (size_t i = 0; i < n; i++) {
    size_t first = i;
    while (i + 1 < n && memcmp(coords + 3 * (size_t)order[i + 1], coords + 3 * (size_t)order[first],
                               3 * sizeof *coords) == 0)
      i++;
    for (size_t j = first; j <= i; j++) map[order[j]] = order[first];
  }
  arena_free(&a);
  return 0;
}

static int face_degenerate(const mesh_t *m, size_t f) {
  const uint32_t *t = m->faces + 3 * f;
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return 1;
  double n[3];
  return mesh_face_normal(m, f, n) == 0;
}

/* ---- duplicate faces: same vertex set ---- */

typedef struct face_key {
  uint32_t v[3];
  uint32_t face;
} face_key_t;

static int cmp_face_key(const void *x, const void *y) {
  const face_key_t *a = x, *b = y;
  for (int k = 0; k < 3; k++)
    if (a->v[k] != b->v[k]) return a->v[k] < b->v[k] ? -1 : 1;
  return a->face < b->face ? -1 : a->face > b->face;
}

static void sort3(uint32_t v[3]) {
  uint32_t t;
  if (v[0] > v[1]) t = v[0], v[0] = v[1], v[1] = t;
  if (v[1] > v[2]) t = v[1], v[1] = v[2], v[2] = t;
  if (v[0] > v[1]) t = v[0], v[0] = v[1], v[1] = t;
}

/* dup[f] = 1 when face f has the vertex set of an earlier face. */
static int duplicate_faces(const mesh_t *m, unsigned char *dup) {
  size_t n = m->nfaces;
  face_key_t *keys = malloc((n ? n : 1) * sizeof *keys);
  if (!keys) return -1;
  for (size_t f = 0; f < n; f++) {
    memcpy(keys[f].v, m->faces + 3 * f, sizeof keys[f].v);
    sort3(keys[f].v);
    keys[f].face = (uint32_t)f;
  }
  qsort(keys, n, sizeof *keys, cmp_face_key);
  memset(dup, 0, n);
  for (size_t i = 1; i < n; i++)
    if (memcmp(keys[i].v, keys[i - 1].v, sizeof keys[i].v) == 0) dup[keys[i].face] = 1;
  free(keys);
  return 0;
}

/* ---- non-manifold vertices: the faces around a vertex form more than one fan ---- */

typedef struct vertex_faces {
  size_t *start; /* nvertices + 1 */
  uint32_t *face;
} vertex_faces_t;

static int vertex_faces_build(const mesh_t *m, vertex_faces_t *vf) {
  vf->start = calloc(m->nvertices + 1, sizeof *vf->start);
  vf->face = malloc((m->nfaces ? 3 * m->nfaces : 1) * sizeof *vf->face);
  size_t *fill = malloc((m->nvertices ? m->nvertices : 1) * sizeof *fill);
  if (!vf->start || !vf->face || !fill) {
    free(fill);
    return -1;
  }
  for (size_t i = 0; i < 3 * m->nfaces; i++) vf->start[m->faces[i] + 1]++;
  for (size_t v = 0; v < m->nvertices; v++) vf->start[v + 1] += vf->start[v];
  memcpy(fill, vf->start, m->nvertices * sizeof *fill);
  for (size_t i = 0; i < 3 * m->nfaces; i++) vf->face[fill[m->faces[i]]++] = (uint32_t)(i / 3);
  free(fill);
  return 0;
}

static void vertex_faces_free(vertex_faces_t *vf) {
  free(vf->start);
  free(vf->face);
}

/* Counts the fans at v: faces around v joined when they share an edge through v. */
static size_t fans_at(const mesh_t *m, const vertex_faces_t *vf, uint32_t v, uint32_t *scratch) {
  size_t first = vf->start[v], n = vf->start[v + 1] - first;
  if (n == 0) return 0;
  /* scratch: local union-find over the n faces, small (the valence) */
  for (size_t i = 0; i < n; i++) scratch[i] = (uint32_t)i;
  for (size_t i = 0; i < n; i++) {
    const uint32_t *a = m->faces + 3 * (size_t)vf->face[first + i];
    for (size_t j = i + 1; j < n; j++) {
      const uint32_t *b = m->faces + 3 * (size_t)vf->face[first + j];
      int shared = 0; /* vertices other than v that both faces have */
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++) shared += a[p] == b[q] && a[p] != v;
      if (!shared) continue;
      uint32_t ri = (uint32_t)i, rj = (uint32_t)j;
      while (scratch[ri] != ri) ri = scratch[ri];
      while (scratch[rj] != rj) rj = scratch[rj];
      if (ri != rj) scratch[ri > rj ? ri : rj] = ri < rj ? ri : rj;
    }
  }
  size_t fans = 0;
  for (size_t i = 0; i < n; i++) fans += scratch[i] == i;
  return fans;
}

/* ---- the report ---- */

static size_t count_components(const mesh_t *m, union_find_t *u, const unsigned char *used) {
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    union_find_join(u, t[0], t[1]);
    union_find_join(u, t[1], t[2]);
  }
  size_t n = 0;
  for (size_t v = 0; v < m->nvertices; v++) n += used[v] && union_find_root(u, (uint32_t)v) == v;
  return n;
}

static void edge_report(const mesh_t *m, const mesh_edges_t *e, mesh_report_t *r, union_find_t *loops) {
  r->oriented = 1;
  for (size_t i = 0; i < e->nedges; i++) {
    const mesh_edge_t *x = &e->edges[i];
    if (x->nfaces == 1) {
      r->boundary_edges++;
      union_find_join(loops, x->a, x->b);
    } else if (x->nfaces > 2) {
      r->nonmanifold_edges++;
    } else if (x->forward != 1) {
      r->oriented = 0;
    }
  }
  /* a boundary loop is a connected set of boundary edges */
  unsigned char *seen = calloc(m->nvertices ? m->nvertices : 1, 1);
  for (size_t i = 0; seen && i < e->nedges; i++) {
    if (e->edges[i].nfaces != 1) continue;
    uint32_t root = union_find_root(loops, e->edges[i].a);
    if (!seen[root]) {
      seen[root] = 1;
      r->boundary_loops++;
    }
  }
  free(seen);
}

int mesh_check(const mesh_t *m, mesh_report_t *r, char err[BL_ERRLEN]) {
  memset(r, 0, sizeof *r);
  r->vertices = m->nvertices;
  r->faces = m->nfaces;
  size_t nv = m->nvertices, nf = m->nfaces;
  arena_t a = ARENA_INIT;
  uint32_t *map = arena_alloc(&a, nv, sizeof *map);
  unsigned char *dup = arena_alloc(&a, nf, 1), *used = arena_calloc(&a, nv, 1);
  union_find_t comp = {0}, loops = {0};
  mesh_edges_t e = {0};
  vertex_faces_t vf = {0};
  int status = -1;
  if (a.failed || union_find_init(&comp, nv) || union_find_init(&loops, nv) ||
      weld_map(m, 0, map) || duplicate_faces(m, dup) || mesh_edges_build(m, &e) || vertex_faces_build(m, &vf))
    goto done;
  for (size_t v = 0; v < nv; v++) {
    r->duplicate_vertices += map[v] != v;
    const double *p = m->vertices + 3 * v;
    r->nonfinite += !(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]));
  }
  for (size_t f = 0; f < nf; f++) {
    r->degenerate_faces += face_degenerate(m, f);
    r->duplicate_faces += dup[f];
    for (int j = 0; j < 3; j++) used[m->faces[3 * f + j]] = 1;
  }
  for (size_t v = 0; v < nv; v++) r->unreferenced_vertices += !used[v];
  r->components = count_components(m, &comp, used);
  edge_report(m, &e, r, &loops);
  size_t maxval = 0;
  for (size_t v = 0; v < nv; v++)
    if (vf.start[v + 1] - vf.start[v] > maxval) maxval = vf.start[v + 1] - vf.start[v];
  uint32_t *scratch = arena_alloc(&a, maxval, sizeof *scratch);
  if (!scratch) goto done;
  for (size_t v = 0; v < nv; v++) r->nonmanifold_vertices += fans_at(m, &vf, (uint32_t)v, scratch) > 1;
  r->closed = nf > 0 && r->boundary_edges == 0 && r->nonmanifold_edges == 0;
  r->outward = r->closed && r->oriented && mesh_volume(m) > 0;
  status = 0;
done:
  if (status) nomem(err);
  arena_free(&a);
  union_find_free(&comp);
  union_find_free(&loops);
  mesh_edges_free(&e);
  vertex_faces_free(&vf);
  return status;
}

/* ---- repairs ---- */

void mesh_repair_defaults(mesh_repair_options_t *o) {
  o->weld = 1;
  o->weld_tolerance = 0;
  o->remove_degenerate = 1;
  o->remove_duplicate_faces = 1;
  o->remove_unreferenced = 1;
  o->orient = 1;
}

/* Keeps the faces with keep[f] and the vertices they use (when drop_unused), renumbering. */
static mesh_t *rebuild(const mesh_t *m, const uint32_t *vmap, const unsigned char *keep, int drop_unused,
                       size_t *removed_unused) {
  size_t nv = m->nvertices, nf = 0;
  arena_t a = ARENA_INIT;
  uint32_t *newidx = arena_alloc(&a, nv, sizeof *newidx);
  unsigned char *used = arena_calloc(&a, nv, 1);
  mesh_t *out = NULL;
  if (a.failed) goto done;
  for (size_t f = 0; f < m->nfaces; f++) {
    if (!keep[f]) continue;
    nf++;
    for (int j = 0; j < 3; j++) used[vmap[m->faces[3 * f + j]]] = 1;
  }
  size_t kept = 0;
  for (size_t v = 0; v < nv; v++) {
    int stays = drop_unused ? used[v] : vmap[v] == v;
    newidx[v] = stays ? (uint32_t)kept++ : UINT32_MAX;
  }
  *removed_unused = 0;
  if (drop_unused)
    for (size_t v = 0; v < nv; v++) *removed_unused += vmap[v] == v && !used[v];
  out = mesh_new(kept, nf);
  if (!out) goto done;
  for (size_t v = 0; v < nv; v++)
    if (newidx[v] != UINT32_MAX) memcpy(out->vertices + 3 * (size_t)newidx[v], m->vertices + 3 * v, 3 * sizeof(double));
  size_t g = 0;
  for (size_t f = 0; f < m->nfaces; f++) {
    if (!keep[f]) continue;
    for (int j = 0; j < 3; j++) out->faces[3 * g + j] = newidx[vmap[m->faces[3 * f + j]]];
    g++;
  }
done:
  arena_free(&a);
  return out;
}

/* Flips faces so that every manifold edge is used once each way within a component (breadth-first from
 * each component's first face), then flips whole closed components with negative volume outward. */
static int orient(mesh_t *m, size_t *flipped) {
  mesh_edges_t e;
  if (mesh_edges_build(m, &e)) return -1;
  size_t nf = m->nfaces;
  arena_t ar = ARENA_INIT;
  int status = -1;
  uint32_t *queue = arena_alloc(&ar, nf, sizeof *queue), *comp = arena_alloc(&ar, nf, sizeof *comp);
  unsigned char *flip = arena_calloc(&ar, nf, 1);
  if (ar.failed) goto done;
  for (size_t f = 0; f < nf; f++) comp[f] = UINT32_MAX;
  uint32_t ncomp = 0;
  for (size_t seed = 0; seed < nf; seed++) {
    if (comp[seed] != UINT32_MAX) continue;
    size_t head = 0, tail = 0;
    queue[tail++] = (uint32_t)seed;
    comp[seed] = ncomp;
    while (head < tail) {
      uint32_t f = queue[head++];
      uint32_t t[3];
      memcpy(t, m->faces + 3 * (size_t)f, sizeof t);
      if (flip[f]) { uint32_t s = t[1]; t[1] = t[2]; t[2] = s; }
      for (int j = 0; j < 3; j++) {
        const mesh_edge_t *x = mesh_edges_find(&e, t[j], t[(j + 1) % 3]);
        if (!x || x->nfaces != 2) continue;
        uint32_t g = x->f0 == f ? x->f1 : x->f0;
        if (comp[g] != UINT32_MAX) continue;
        /* g must traverse the edge t[j+1] -> t[j]: find its direction in g's stored order */
        const uint32_t *u = m->faces + 3 * (size_t)g;
        int same = 0;
        for (int k = 0; k < 3; k++) same |= u[k] == t[j] && u[(k + 1) % 3] == t[(j + 1) % 3];
        flip[g] = (unsigned char)same;
        comp[g] = ncomp;
        queue[tail++] = g;
      }
    }
    ncomp++;
  }
  double *vol = arena_calloc(&ar, ncomp, sizeof *vol);
  unsigned char *open = arena_calloc(&ar, ncomp, 1);
  if (ar.failed) goto done;
  for (size_t i = 0; i < e.nedges; i++)
    if (e.edges[i].nfaces != 2) open[comp[e.edges[i].f0]] = 1;
  for (size_t f = 0; f < nf; f++) {
    uint32_t *t = m->faces + 3 * f;
    if (flip[f]) { uint32_t s = t[1]; t[1] = t[2]; t[2] = s; }
    const double *a = m->vertices + 3 * (size_t)t[0], *b = m->vertices + 3 * (size_t)t[1],
                 *c = m->vertices + 3 * (size_t)t[2];
    vol[comp[f]] += vec3_triple(a, b, c);
  }
  *flipped = 0;
  for (size_t f = 0; f < nf; f++) {
    int outward_flip = !open[comp[f]] && vol[comp[f]] < 0;
    if (outward_flip) {
      uint32_t *t = m->faces + 3 * f;
      uint32_t s = t[1]; t[1] = t[2]; t[2] = s;
    }
    *flipped += (size_t)(flip[f] ^ outward_flip);
  }
  status = 0;
done:
  arena_free(&ar);
  mesh_edges_free(&e);
  return status;
}

int mesh_repair(mesh_t *m, const mesh_repair_options_t *o, mesh_repair_log_t *log, char err[BL_ERRLEN]) {
  memset(log, 0, sizeof *log);
  size_t nv = m->nvertices, nf = m->nfaces;
  arena_t a = ARENA_INIT;
  uint32_t *vmap = arena_alloc(&a, nv, sizeof *vmap);
  unsigned char *keep = arena_alloc(&a, nf, 1), *dup = arena_alloc(&a, nf, 1);
  mesh_t welded = *m;
  welded.faces = arena_alloc(&a, 3 * nf, sizeof *welded.faces);
  mesh_t *out = NULL;
  int status = -1;
  if (a.failed) goto done;
  if (o->weld) {
    if (weld_map(m, o->weld_tolerance, vmap)) goto done;
  } else {
    for (size_t v = 0; v < nv; v++) vmap[v] = (uint32_t)v;
  }
  for (size_t v = 0; v < nv; v++) log->welded_vertices += vmap[v] != v;
  /* judge degeneracy and duplication on the welded faces */
  for (size_t i = 0; i < 3 * nf; i++) welded.faces[i] = vmap[m->faces[i]];
  int dup_ok = duplicate_faces(&welded, dup) == 0;
  for (size_t f = 0; f < nf; f++) {
    keep[f] = 1;
    if (o->remove_degenerate && face_degenerate(&welded, f)) {
      keep[f] = 0;
      log->removed_degenerate++;
    } else if (o->remove_duplicate_faces && dup_ok && dup[f]) {
      keep[f] = 0;
      log->removed_duplicate_faces++;
    }
  }
  if (!dup_ok) goto done;
  out = rebuild(m, vmap, keep, o->remove_unreferenced, &log->removed_unreferenced);
  if (!out) goto done;
  if (o->orient && orient(out, &log->flipped_faces)) goto done;
  mesh_swap_contents(m, out);
  out = NULL;
  status = 0;
done:
  if (status) {
    nomem(err);
    mesh_free(out);
  }
  arena_free(&a);
  return status;
}
