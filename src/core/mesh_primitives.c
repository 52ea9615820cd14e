/* mesh_primitives: closed, outward-oriented meshes of simple solids, for tests and examples. */
#include "mesh_primitives.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

/* ---- icosphere: subdivision with a midpoint table keyed by edge, so shared edges get one vertex ---- */

typedef struct midpoints {
  uint64_t *keys;
  uint32_t *values;
  size_t capacity;
} midpoints_t;

static uint32_t midpoint(mesh_t *m, midpoints_t *t, size_t *nv, uint32_t a, uint32_t b, double r) {
  uint64_t key = a < b ? ((uint64_t)a << 32 | b) : ((uint64_t)b << 32 | a);
  size_t h = (size_t)((key * 0x9E3779B97F4A7C15ull) >> 20) & (t->capacity - 1);
  while (t->keys[h] != UINT64_MAX) {
    if (t->keys[h] == key) return t->values[h];
    h = (h + 1) & (t->capacity - 1);
  }
  double *p = m->vertices + 3 * *nv;
  const double *pa = m->vertices + 3 * (size_t)a, *pb = m->vertices + 3 * (size_t)b;
  for (int k = 0; k < 3; k++) p[k] = 0.5 * (pa[k] + pb[k]);
  double len = vec3_norm(p);
  for (int k = 0; k < 3; k++) p[k] *= r / len;
  t->keys[h] = key;
  t->values[h] = (uint32_t)*nv;
  return (uint32_t)(*nv)++;
}

mesh_t *mesh_icosphere(double radius, int level) {
  if (level < 0 || level > 10) return NULL;
  size_t nf_final = 20 * ((size_t)1 << (2 * level));
  size_t nv_final = nf_final / 2 + 2;
  mesh_t *m = mesh_new(nv_final, nf_final);
  if (!m) return NULL;
  const double p = (1 + sqrt(5.0)) / 2;
  const double base[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                              {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const uint32_t faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                 {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  double s = radius / sqrt(1 + p * p);
  for (int i = 0; i < 12; i++)
    for (int k = 0; k < 3; k++) m->vertices[3 * i + k] = base[i][k] * s;
  memcpy(m->faces, faces, sizeof faces);
  size_t nv = 12, nf = 20;
  uint32_t *next = malloc(nf_final * 3 * sizeof *next);
  midpoints_t t = {0};
  t.capacity = 1;
  while (t.capacity < 2 * nv_final) t.capacity <<= 1;
  t.keys = malloc(t.capacity * sizeof *t.keys);
  t.values = malloc(t.capacity * sizeof *t.values);
  if (!next || !t.keys || !t.values) {
    free(next), free(t.keys), free(t.values), mesh_free(m);
    return NULL;
  }
  for (int l = 0; l < level; l++) {
    memset(t.keys, 0xff, t.capacity * sizeof *t.keys);
    for (size_t f = 0; f < nf; f++) {
      uint32_t a = m->faces[3 * f], b = m->faces[3 * f + 1], c = m->faces[3 * f + 2];
      uint32_t ab = midpoint(m, &t, &nv, a, b, radius), bc = midpoint(m, &t, &nv, b, c, radius),
               ca = midpoint(m, &t, &nv, c, a, radius);
      uint32_t quad[4][3] = {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}};
      memcpy(next + 12 * f, quad, sizeof quad);
    }
    nf *= 4;
    memcpy(m->faces, next, nf * 3 * sizeof *next);
  }
  free(next), free(t.keys), free(t.values);
  return m;
}

mesh_t *mesh_box(double sx, double sy, double sz) {
  mesh_t *m = mesh_new(8, 12);
  if (!m) return NULL;
  for (int i = 0; i < 8; i++) {
    m->vertices[3 * i] = (i & 1 ? 0.5 : -0.5) * sx;
    m->vertices[3 * i + 1] = (i & 2 ? 0.5 : -0.5) * sy;
    m->vertices[3 * i + 2] = (i & 4 ? 0.5 : -0.5) * sz;
  }
  /* two triangles per side, counter-clockwise seen from outside */
  const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  memcpy(m->faces, f, sizeof f);
  return m;
}

mesh_t *mesh_cylinder(double radius, double height, int segments) {
  if (segments < 3) return NULL;
  size_t n = (size_t)segments;
  mesh_t *m = mesh_new(2 * n + 2, 4 * n);
  if (!m) return NULL;
  for (size_t i = 0; i < n; i++) {
    double a = 2 * M_PI * (double)i / (double)n;
    for (int ring = 0; ring < 2; ring++) {
      double *p = m->vertices + 3 * (ring * n + i);
      p[0] = radius * cos(a);
      p[1] = radius * sin(a);
      p[2] = ring ? height : 0;
    }
  }
  uint32_t bottom = (uint32_t)(2 * n), top = bottom + 1;
  double *pb = m->vertices + 3 * (size_t)bottom, *pt = m->vertices + 3 * (size_t)top;
  pb[0] = pb[1] = pb[2] = 0;
  pt[0] = pt[1] = 0;
  pt[2] = height;
  uint32_t *f = m->faces;
  for (size_t i = 0; i < n; i++) {
    uint32_t a = (uint32_t)i, b = (uint32_t)((i + 1) % n), c = a + (uint32_t)n, d = b + (uint32_t)n;
    uint32_t tris[4][3] = {{a, b, d}, {a, d, c}, {bottom, b, a}, {top, c, d}};
    memcpy(f + 12 * i, tris, sizeof tris);
  }
  return m;
}
