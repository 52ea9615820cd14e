/* mesh_stl: binary and ASCII STL readers with a hash weld (see mesh_stl.h for why not OpenMesh's). */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* getline */
#endif
#include "mesh_stl.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "decimal.h"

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

/* ---- ASCII STL ---- */

enum { STLA_WORDS = 6, STLA_SHOWN = 40 };

/* The reader's place in the file: the current line, its first words NUL-terminated in place, and the line
 * as it was read (cut to STLA_SHOWN characters) for messages. */
typedef struct stla {
  FILE *f;
  char *line;
  size_t cap, number;
  char *word[STLA_WORDS];
  size_t nwords; /* all the words of the line, also those past STLA_WORDS */
  char shown[STLA_SHOWN + 1];
} stla_t;

/* The next line with a word: 1, or 0 at the end of the file, -1 for a line with a NUL byte. */
static int stla_next(stla_t *s) {
  for (;;) {
    ssize_t n = getline(&s->line, &s->cap, s->f);
    if (n < 0) return 0;
    s->number++;
    if (memchr(s->line, '\0', (size_t)n)) return -1;
    char *p = s->line;
    while (*p && isspace((unsigned char)*p)) p++;
    size_t len = 0;
    while (len < STLA_SHOWN && p[len] && (unsigned char)p[len] >= 32) len++;
    while (len > 0 && isspace((unsigned char)p[len - 1])) len--;
    memcpy(s->shown, p, len);
    s->shown[len] = '\0';
    s->nwords = 0;
    while (*p) {
      char *w = p;
      while (*p && !isspace((unsigned char)*p)) p++;
      if (*p) *p++ = '\0';
      if (s->nwords < STLA_WORDS) s->word[s->nwords] = w;
      s->nwords++;
      while (*p && isspace((unsigned char)*p)) p++;
    }
    if (s->nwords) return 1;
  }
}

/* word i of the line is the keyword k, in any case */
static int stla_is(const stla_t *s, size_t i, const char *k) {
  if (i >= s->nwords || i >= STLA_WORDS) return 0;
  const char *w = s->word[i];
  for (; *w && *k; w++, k++)
    if (tolower((unsigned char)*w) != *k) return 0;
  return *w == *k;
}

/* A facet normal is recomputed when needed, never read: any three numbers do, even "nan", which some
 * exporters write for a facet of no area. */
static int stla_normal_ok(const stla_t *s) {
  if (s->nwords != 5 || !stla_is(s, 1, "normal")) return 0;
  for (size_t k = 2; k < 5; k++) {
    float v;
    if (decimal_float(s->word[k], &v) == DECIMAL_NOT_A_NUMBER) return 0;
  }
  return 1;
}

/* The three coordinates of a "vertex x y z" line, finite floats (what binary STL holds). */
static int stla_vertex(const stla_t *s, double p[3], char err[BL_ERRLEN]) {
  if (s->nwords != 4) {
    snprintf(err, BL_ERRLEN, "line %zu: a vertex needs 3 numbers, not %zu ('%s')", s->number, s->nwords - 1,
             s->shown);
    return -1;
  }
  for (int k = 0; k < 3; k++) {
    float v;
    decimal_status_t d = decimal_float(s->word[k + 1], &v);
    if (d != DECIMAL_OK) {
      snprintf(err, BL_ERRLEN, "line %zu: vertex coordinate is %s ('%.*s')", s->number,
               decimal_problem(d, "float"), STLA_SHOWN, s->word[k + 1]);
      return -1;
    }
    p[k] = v;
  }
  return 0;
}

static int stla_expected(const stla_t *s, const char *what, char err[BL_ERRLEN]) {
  snprintf(err, BL_ERRLEN, "line %zu: expected %s, found '%s'", s->number, what, s->shown);
  return -1;
}

/* The faces read so far, 3 indices each. */
typedef struct stla_faces {
  uint32_t *v;
  size_t n, cap;
} stla_faces_t;

static int stla_add_face(stla_faces_t *t, const uint32_t corner[3]) {
  if (t->n == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 1024;
    uint32_t *v = realloc(t->v, cap * 3 * sizeof *v);
    if (!v) return -1;
    t->v = v;
    t->cap = cap;
  }
  memcpy(t->v + 3 * t->n++, corner, 3 * sizeof *corner);
  return 0;
}

/* One line of the grammar, in the state the previous lines left. The states are where the reader
 * stands: outside a solid, in a solid between facets, after "facet normal", after "outer loop" with
 * *corners vertices read, after the third vertex, after "endloop". Returns 0, 1 for "out of memory",
 * or -1 with the problem in err. */
enum { STLA_OUTSIDE, STLA_SOLID, STLA_FACET, STLA_LOOP, STLA_ENDLOOP, STLA_ENDFACET };

static int stla_line(const stla_t *s, int *state, int *corners, uint32_t corner[3], weld_t *w, stla_faces_t *t,
                     char err[BL_ERRLEN]) {
  double p[3];
  switch (*state) {
  case STLA_OUTSIDE:
    if (!stla_is(s, 0, "solid")) return stla_expected(s, "'solid'", err);
    *state = STLA_SOLID;
    return 0;
  case STLA_SOLID:
    if (stla_is(s, 0, "endsolid")) {
      *state = STLA_OUTSIDE;
      return 0;
    }
    if (!stla_is(s, 0, "facet")) return stla_expected(s, "'facet normal' or 'endsolid'", err);
    if (!stla_normal_ok(s)) {
      snprintf(err, BL_ERRLEN, "line %zu: a facet normal needs 3 numbers ('%s')", s->number, s->shown);
      return -1;
    }
    *state = STLA_FACET;
    return 0;
  case STLA_FACET:
    if (!stla_is(s, 0, "outer") || !stla_is(s, 1, "loop") || s->nwords != 2)
      return stla_expected(s, "'outer loop'", err);
    *state = STLA_LOOP;
    *corners = 0;
    return 0;
  case STLA_LOOP:
    if (stla_is(s, 0, "endloop")) {
      snprintf(err, BL_ERRLEN, "line %zu: a facet of %d vertices (STL facets are triangles)", s->number, *corners);
      return -1;
    }
    if (!stla_is(s, 0, "vertex")) return stla_expected(s, "'vertex'", err);
    if (stla_vertex(s, p, err) != 0) return -1;
    if (weld_add(w, p, &corner[*corners]) != 0) return 1;
    if (++*corners == 3) *state = STLA_ENDLOOP;
    return 0;
  case STLA_ENDLOOP:
    if (stla_is(s, 0, "vertex")) {
      snprintf(err, BL_ERRLEN, "line %zu: a facet of more than 3 vertices (STL facets are triangles)", s->number);
      return -1;
    }
    if (!stla_is(s, 0, "endloop") || s->nwords != 1) return stla_expected(s, "'endloop'", err);
    *state = STLA_ENDFACET;
    return 0;
  default:
    if (!stla_is(s, 0, "endfacet") || s->nwords != 1) return stla_expected(s, "'endfacet'", err);
    if (stla_add_face(t, corner) != 0) return 1;
    *state = STLA_SOLID;
    return 0;
  }
}

mesh_t *stl_read_ascii(FILE *f, size_t size, char err[BL_ERRLEN]) {
  stla_t s = {.f = f};
  stla_faces_t t = {0};
  weld_t w = {0};
  mesh_t *m = NULL;
  int state = STLA_OUTSIDE, corners = 0;
  uint32_t corner[3];
  /* a facet takes about 250 bytes of text; a closed mesh has half as many vertices as facets */
  if (weld_init(&w, size / 500 + 3) != 0) goto nomem;
  for (int r; (r = stla_next(&s)) != 0;) {
    if (r < 0) {
      snprintf(err, BL_ERRLEN, "line %zu holds a NUL byte: not a text file", s.number);
      goto fail;
    }
    r = stla_line(&s, &state, &corners, corner, &w, &t, err);
    if (r == 1) goto nomem;
    if (r != 0) goto fail;
  }
  if (ferror(f)) {
    snprintf(err, BL_ERRLEN, "read error");
    goto fail;
  }
  if (state == STLA_SOLID) {
    snprintf(err, BL_ERRLEN, "the file ends before 'endsolid'");
    goto fail;
  }
  if (state != STLA_OUTSIDE) {
    snprintf(err, BL_ERRLEN, "the file ends inside a facet (line %zu)", s.number);
    goto fail;
  }
  if (!(m = mesh_new(0, 0))) goto nomem;
  if (t.n) { /* the faces become the mesh's array, trimmed to size */
    uint32_t *v = realloc(t.v, t.n * 3 * sizeof *v);
    free(m->faces);
    m->faces = v ? v : t.v;
    m->nfaces = t.n;
    t.v = NULL;
  }
  weld_hand_over(&w, m);
  free(s.line);
  free(t.v);
  weld_free(&w);
  return m;
nomem:
  snprintf(err, BL_ERRLEN, "not enough memory");
fail:
  free(s.line);
  free(t.v);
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
