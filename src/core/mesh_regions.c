/* mesh_regions: majority labels of faces, areas, submeshes, borders (see mesh_regions.h). */
#include "mesh_regions.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_geometry.h"

int32_t mesh_regions_face_label(const mesh_t *m, const int32_t *labels, size_t f) {
  const uint32_t *t = m->faces + 3 * f;
  int32_t a = labels[t[0]], b = labels[t[1]], c = labels[t[2]];
  if (a == b || a == c) return a;
  if (b == c) return b;
  return a < b ? (a < c ? a : c) : (b < c ? b : c);
}

double mesh_regions_area(const mesh_t *m, const int32_t *labels, int32_t label) {
  double area = 0, n[3];
  for (size_t f = 0; f < m->nfaces; f++)
    if (mesh_regions_face_label(m, labels, f) == label) area += 0.5 * mesh_face_normal(m, f, n);
  return area;
}

mesh_t *mesh_regions_submesh(const mesh_t *m, const int32_t *labels, int32_t label, uint32_t *vertex_map,
                             size_t *nmap, char err[BL_ERRLEN]) {
  size_t nv = m->nvertices, nf = 0, n = 0;
  uint32_t *index = malloc((nv + 1) * sizeof *index);
  if (!index) goto oom;
  for (size_t v = 0; v < nv; v++) index[v] = UINT32_MAX;
  for (size_t f = 0; f < m->nfaces; f++)
    if (mesh_regions_face_label(m, labels, f) == label) {
      nf++;
      for (int k = 0; k < 3; k++) index[m->faces[3 * f + k]] = 0;
    }
  if (nf == 0) {
    free(index);
    snprintf(err, BL_ERRLEN, "region %d has no faces", (int)label);
    return NULL;
  }
  for (size_t v = 0; v < nv; v++)
    if (index[v] == 0) index[v] = (uint32_t)n++;
  mesh_t *s = mesh_new(n, nf);
  if (!s) {
    free(index);
    goto oom;
  }
  for (size_t v = 0; v < nv; v++)
    if (index[v] != UINT32_MAX) {
      memcpy(s->vertices + 3 * (size_t)index[v], m->vertices + 3 * v, 3 * sizeof *s->vertices);
      if (vertex_map) vertex_map[index[v]] = (uint32_t)v;
    }
  size_t g = 0;
  for (size_t f = 0; f < m->nfaces; f++) {
    if (mesh_regions_face_label(m, labels, f) != label) continue;
    for (int k = 0; k < 3; k++) s->faces[3 * g + k] = index[m->faces[3 * f + k]];
    g++;
  }
  if (nmap) *nmap = n;
  free(index);
  return s;
oom:
  snprintf(err, BL_ERRLEN, "not enough memory for a submesh of a mesh of %zu vertices", nv);
  return NULL;
}

size_t mesh_regions_border(const mesh_t *m, const int32_t *labels, int32_t a, int32_t b, uint32_t *out) {
  size_t nv = m->nvertices, n = 0;
  unsigned char *hit = calloc(nv + 1, 1);
  if (!hit) return (size_t)-1;
  for (size_t f = 0; f < m->nfaces; f++)
    for (int k = 0; k < 3; k++) {
      uint32_t u = m->faces[3 * f + k], v = m->faces[3 * f + (k + 1) % 3];
      if (labels[u] == a && labels[v] == b) hit[u] = 1;
      if (labels[v] == a && labels[u] == b) hit[v] = 1;
    }
  for (size_t v = 0; v < nv; v++)
    if (hit[v]) out[n++] = (uint32_t)v;
  free(hit);
  return n;
}
