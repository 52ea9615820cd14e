/* synth_scan: surface noise and holes; see synth_scan.h. */
#include "synth_scan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "arena.h"
#include "mesh_geometry.h"
#include "rng.h"
#include "vec3.h"

int synth_add_noise(mesh_t *m, double sigma, uint64_t seed, char err[BL_ERRLEN]) {
  if (m->nvertices == 0 || sigma == 0) return 0;
  double *n = malloc(m->nvertices * 3 * sizeof *n);
  if (!n) {
    if (err) snprintf(err, BL_ERRLEN, "not enough memory");
    return -1;
  }
  mesh_vertex_normals(m, n);
  rng_t r;
  rng_seed(&r, seed ^ 0x7363616eu); /* "scan" */
  for (size_t i = 0; i < m->nvertices; i++) {
    double d = sigma * rng_normal(&r);
    for (int c = 0; c < 3; c++) m->vertices[3 * i + c] += d * n[3 * i + c];
  }
  free(n);
  mesh_clear_fields(m); /* a field of the old surface would describe the wrong points */
  mesh_touch(m);
  return 0;
}

static size_t pick_face(const double *cum, size_t n, double x) {
  size_t lo = 0, hi = n - 1;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (cum[mid] > x) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

static void face_centroid(const mesh_t *m, size_t f, double c[3]) {
  const uint32_t *t = m->faces + 3 * f;
  for (int k = 0; k < 3; k++)
    c[k] = (m->vertices[3 * t[0] + k] + m->vertices[3 * t[1] + k] + m->vertices[3 * t[2] + k]) / 3;
}

/* Per vertex, how far it lies inside the mean of its neighbours, along its normal, relative to the mean
 * distance to them, clamped to [0, 1]: 0 on convex or flat surface, towards 1 at the bottom of a hollow.
 * The result and the scratch come from arena ar; NULL when it has no memory. */
static double *concavity(const mesh_t *m, arena_t *ar) {
  size_t nv = m->nvertices;
  double *sum = arena_calloc(ar, 3 * nv, sizeof *sum), *len = arena_calloc(ar, nv, sizeof *len);
  double *n = arena_alloc(ar, 3 * nv, sizeof *n);
  unsigned *deg = arena_calloc(ar, nv, sizeof *deg);
  if (ar->failed) return NULL;
  mesh_vertex_normals(m, n);
  for (size_t f = 0; f < m->nfaces; f++) /* each interior edge is seen twice, once from each face: fine */
    for (int j = 0; j < 3; j++) {
      uint32_t a = m->faces[3 * f + j], b = m->faces[3 * f + (j + 1) % 3];
      const double *pa = m->vertices + 3 * (size_t)a, *pb = m->vertices + 3 * (size_t)b;
      double d = vec3_dist(pa, pb);
      for (int k = 0; k < 3; k++) sum[3 * (size_t)a + k] += pb[k], sum[3 * (size_t)b + k] += pa[k];
      len[a] += d, len[b] += d;
      deg[a]++, deg[b]++;
    }
  for (size_t v = 0; v < nv; v++) {
    double c = 0;
    if (deg[v] && len[v] > 0) {
      const double *p = m->vertices + 3 * v;
      double dot = 0;
      for (int k = 0; k < 3; k++) dot += (sum[3 * v + k] / deg[v] - p[k]) * n[3 * v + k];
      c = dot / (len[v] / deg[v]);
    }
    len[v] = c < 0 ? 0 : c > 1 ? 1 : c; /* the mean neighbour lies outside v: a hollow */
  }
  return len;
}

mesh_t *synth_punch_holes(const mesh_t *m, int count, double radius, uint64_t seed, char err[BL_ERRLEN]) {
  char scratch[BL_ERRLEN];
  if (!err) err = scratch;
  size_t nf = m->nfaces, nv = m->nvertices;
  arena_t a = ARENA_INIT;
  double *cum = arena_alloc(&a, nf, sizeof *cum);
  double *centres = arena_alloc(&a, (size_t)(count > 0 ? count : 0) * 3, sizeof *centres);
  unsigned char *keep = arena_alloc(&a, nf, 1);
  uint32_t *remap = arena_alloc(&a, nv, sizeof *remap);
  double *concave = concavity(m, &a);
  mesh_t *out = NULL;
  if (a.failed) {
    snprintf(err, BL_ERRLEN, "not enough memory");
    goto done;
  }
  /* Where a scanner cannot see: a laser scanner turning the bone about its long axis sees sideways, so
   * faces that face along the axis (the articular ends) and faces in hollows (the groove between condyles,
   * the undersides of a neck) are the ones it misses. A face's chance is its area times the square of its
   * normal's z component, plus a term for concavity (its corners lie above the plane of their neighbours),
   * plus a floor, so that a hole can still fall anywhere. */
  double total = 0;
  for (size_t f = 0; f < nf; f++) {
    double nrm[3];
    double area = 0.5 * mesh_face_normal(m, f, nrm);
    const uint32_t *t = m->faces + 3 * f;
    double c = (concave[t[0]] + concave[t[1]] + concave[t[2]]) / 3;
    total += area * (0.1 + nrm[2] * nrm[2] + c);
    cum[f] = total;
  }
  rng_t r;
  rng_seed(&r, seed ^ 0x686f6c65u); /* "hole" */
  for (int h = 0; h < count && nf > 0; h++)
    face_centroid(m, pick_face(cum, nf, rng_uniform(&r) * total), centres + 3 * h);
  size_t kept = 0;
  double r2 = radius * radius;
  for (size_t f = 0; f < nf; f++) {
    double c[3];
    face_centroid(m, f, c);
    keep[f] = 1;
    for (int h = 0; h < count; h++) {
      if (vec3_dist2(c, centres + 3 * h) <= r2) {
        keep[f] = 0;
        break;
      }
    }
    kept += keep[f];
  }
  if (kept == 0) {
    snprintf(err, BL_ERRLEN, "holes of radius %g mm would remove the whole mesh", radius);
    goto done;
  }
  for (size_t i = 0; i < nv; i++) remap[i] = UINT32_MAX;
  size_t used = 0;
  for (size_t f = 0; f < nf; f++)
    if (keep[f])
      for (int k = 0; k < 3; k++) {
        uint32_t v = m->faces[3 * f + k];
        if (remap[v] == UINT32_MAX) remap[v] = 0; /* marked; numbered below in vertex order */
      }
  for (size_t i = 0; i < nv; i++)
    if (remap[i] != UINT32_MAX) remap[i] = (uint32_t)used++;
  out = mesh_new(used, kept);
  if (!out) {
    snprintf(err, BL_ERRLEN, "not enough memory");
    goto done;
  }
  for (size_t i = 0; i < nv; i++)
    if (remap[i] != UINT32_MAX)
      for (int k = 0; k < 3; k++) out->vertices[3 * remap[i] + k] = m->vertices[3 * i + k];
  size_t g = 0;
  for (size_t f = 0; f < nf; f++)
    if (keep[f]) {
      for (int k = 0; k < 3; k++) out->faces[3 * g + k] = remap[m->faces[3 * f + k]];
      g++;
    }
  /* label sets follow the vertices kept (a region stays the region it was); fields describe a surface */
  int32_t *values = arena_alloc(&a, used, sizeof *values);
  for (size_t s = 0; s < m->nlabels; s++) {
    const mesh_labels_t *l = m->labels + s;
    for (size_t i = 0; values && i < nv; i++)
      if (remap[i] != UINT32_MAX) values[remap[i]] = l->values[i];
    if (!values || mesh_set_labels(out, l->name, values, l->names, l->nnames, err) != 0) {
      if (!values) snprintf(err, BL_ERRLEN, "not enough memory");
      mesh_free(out);
      out = NULL;
      goto done;
    }
  }
done:
  arena_free(&a);
  return out;
}
