/* mesh_stl: binary STL reader with a hash weld (see mesh_stl.h for why it is not OpenMesh's). */
#include "mesh_stl.h"

#include <stdlib.h>
#include <string.h>

/* Open addressing with linear probing over vertex indices; UINT32_MAX marks an empty slot. The table is
 * kept at most half full. */
typedef struct weld {
  uint32_t *slots;
  size_t mask;
  double *v; /* the welded vertices, 3 per vertex, owned until handed to the mesh */
  size_t n, cap;
} weld_t;

static uint64_t bits_of(double x) {
  uint64_t b;
  x += 0.0; /* -0 becomes +0 */
  memcpy(&b, &x, sizeof b);
  return b;
}

static uint64_t hash_point(const double p[3]) {
  uint64_t h = bits_of(p[0]) * 0x9E3779B97F4A7C15ull;
  h = (h ^ (h >> 29) ^ bits_of(p[1])) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 32) ^ bits_of(p[2])) * 0x94D049BB133111EBull;
  return h ^ (h >> 31);
}

static int same_point(const double *a, const double *b) {
  return bits_of(a[0]) == bits_of(b[0]) && bits_of(a[1]) == bits_of(b[1]) && bits_of(a[2]) == bits_of(b[2]);
}

static int weld_init(weld_t *w, size_t expected) {
  size_t slots = 16;
  while (slots < 2 * expected) slots *= 2;
  w->slots = malloc(slots * sizeof *w->slots);
  w->cap = expected < 4 ? 4 : expected;
  w->v = malloc(w->cap * 3 * sizeof *w->v);
  w->mask = slots - 1;
  w->n = 0;
  if (!w->slots || !w->v) return -1;
  memset(w->slots, 0xff, slots * sizeof *w->slots);
  return 0;
}

static void weld_free(weld_t *w) {
  free(w->slots);
  free(w->v);
}

static int weld_rehash(weld_t *w) {
  size_t slots = 2 * (w->mask + 1);
  uint32_t *s = malloc(slots * sizeof *s);
  if (!s) return -1;
  memset(s, 0xff, slots * sizeof *s);
  for (size_t i = 0; i < w->n; i++) {
    size_t h = (size_t)hash_point(w->v + 3 * i) & (slots - 1);
    while (s[h] != UINT32_MAX) h = (h + 1) & (slots - 1);
    s[h] = (uint32_t)i;
  }
  free(w->slots);
  w->slots = s;
  w->mask = slots - 1;
  return 0;
}

/* The index of p, added if new. Returns -1 when out of memory (or past 2^32 - 1 vertices). */
static int weld_add(weld_t *w, const double p[3], uint32_t *index) {
  size_t h = (size_t)hash_point(p) & w->mask;
  for (; w->slots[h] != UINT32_MAX; h = (h + 1) & w->mask) {
    if (same_point(w->v + 3 * (size_t)w->slots[h], p)) {
      *index = w->slots[h];
      return 0;
    }
  }
  if (w->n >= UINT32_MAX - 1) return -1;
  if (w->n == w->cap) {
    size_t cap = w->cap + w->cap / 2;
    double *v = realloc(w->v, cap * 3 * sizeof *v);
    if (!v) return -1;
    w->v = v;
    w->cap = cap;
  }
  memcpy(w->v + 3 * w->n, p, 3 * sizeof *p);
  w->slots[h] = (uint32_t)w->n;
  *index = (uint32_t)w->n++;
  if (2 * w->n > w->mask + 1) return weld_rehash(w);
  return 0;
}

/* The welded vertices become the mesh's array, trimmed to size. */
static void weld_hand_over(weld_t *w, mesh_t *m) {
  double *v = realloc(w->v, (w->n ? w->n : 1) * 3 * sizeof *v);
  free(m->vertices);
  m->vertices = v ? v : w->v;
  m->nvertices = w->n;
  w->v = NULL;
}

static float le_float(const unsigned char *b) {
  uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

mesh_t *stl_read_binary(FILE *f, uint32_t nfaces, char err[BL_ERRLEN]) {
  enum { BLOCK = 4096 };
  mesh_t *m = mesh_new(0, nfaces);
  unsigned char *buf = malloc((size_t)BLOCK * 50);
  weld_t w = {0};
  /* a closed triangle mesh has about half as many vertices as triangles */
  if (!m || !buf || weld_init(&w, (size_t)nfaces / 2 + 3) != 0) goto nomem;
  for (size_t done = 0; done < nfaces;) {
    size_t want = nfaces - done < BLOCK ? nfaces - done : BLOCK;
    size_t got = fread(buf, 50, want, f);
    if (got != want) {
      snprintf(err, BL_ERRLEN, ferror(f) ? "read error" : "file ended after %zu of %lu triangles", done + got,
               (unsigned long)nfaces);
      goto fail;
    }
    for (size_t t = 0; t < got; t++) {
      const unsigned char *rec = buf + 50 * t + 12; /* skip the facet normal: it is recomputed when needed */
      for (int k = 0; k < 3; k++) {
        double p[3] = {le_float(rec + 12 * k), le_float(rec + 12 * k + 4), le_float(rec + 12 * k + 8)};
        if (weld_add(&w, p, &m->faces[3 * (done + t) + k]) != 0) goto nomem;
      }
    }
    done += got;
  }
  free(buf);
  weld_hand_over(&w, m);
  weld_free(&w);
  return m;
nomem:
  snprintf(err, BL_ERRLEN, "not enough memory");
fail:
  free(buf);
  weld_free(&w);
  mesh_free(m);
  return NULL;
}

int mesh_weld(mesh_t *m) {
  weld_t w = {0};
  uint32_t *remap = malloc((m->nvertices ? m->nvertices : 1) * sizeof *remap);
  if (!remap || weld_init(&w, m->nvertices) != 0) goto fail;
  for (size_t i = 0; i < m->nvertices; i++)
    if (weld_add(&w, m->vertices + 3 * i, &remap[i]) != 0) goto fail;
  if (w.n != m->nvertices) {
    for (size_t i = 0; i < 3 * m->nfaces; i++)
      if (m->faces[i] < m->nvertices) m->faces[i] = remap[m->faces[i]];
    weld_hand_over(&w, m);
    mesh_clear_fields(m);
    mesh_clear_labels(m);
    mesh_touch(m);
  }
  free(remap);
  weld_free(&w);
  return 0;
fail:
  free(remap);
  weld_free(&w);
  return -1;
}
