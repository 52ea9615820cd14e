/* mesh: allocation, copies, per-vertex fields and label sets of mesh_t. */
#include "mesh.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

mesh_t *mesh_new(size_t nvertices, size_t nfaces) {
  mesh_t *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  /* malloc(0) may return NULL: allocate at least one element so that NULL always means failure */
  m->vertices = malloc((nvertices ? nvertices : 1) * 3 * sizeof(double));
  m->faces = malloc((nfaces ? nfaces : 1) * 3 * sizeof(uint32_t));
  if (!m->vertices || !m->faces) {
    mesh_free(m);
    return NULL;
  }
  m->nvertices = nvertices;
  m->nfaces = nfaces;
  m->version = 1;
  return m;
}

void mesh_clear_fields(mesh_t *m) {
  for (size_t i = 0; i < m->nfields; i++) {
    free(m->fields[i].name);
    free(m->fields[i].values);
  }
  free(m->fields);
  m->fields = NULL;
  m->nfields = 0;
}

static void drop_index(mesh_t *m) {
  if (m->index && m->index_free) m->index_free(m->index);
  m->index = NULL;
  m->index_free = NULL;
  m->index_version = 0;
}

void mesh_free(mesh_t *m) {
  if (!m) return;
  drop_index(m);
  mesh_clear_fields(m);
  mesh_clear_labels(m);
  free(m->vertices);
  free(m->faces);
  free(m);
}

mesh_t *mesh_copy(const mesh_t *m) {
  mesh_t *c = mesh_new(m->nvertices, m->nfaces);
  if (!c) return NULL;
  memcpy(c->vertices, m->vertices, m->nvertices * 3 * sizeof(double));
  memcpy(c->faces, m->faces, m->nfaces * 3 * sizeof(uint32_t));
  for (size_t i = 0; i < m->nfields; i++) {
    if (mesh_set_field(c, m->fields[i].name, m->fields[i].values, NULL) != 0) {
      mesh_free(c);
      return NULL;
    }
  }
  for (size_t i = 0; i < m->nlabels; i++) {
    const mesh_labels_t *l = &m->labels[i];
    if (mesh_set_labels(c, l->name, l->values, l->names, l->nnames, NULL) != 0) {
      mesh_free(c);
      return NULL;
    }
  }
  return c;
}

mesh_t *mesh_from_arrays(const double *vertices, size_t nvertices, const uint32_t *faces, size_t nfaces,
                         char err[BL_ERRLEN]) {
  for (size_t i = 0; i < 3 * nfaces; i++) {
    if (faces[i] >= nvertices) {
      if (err)
        snprintf(err, BL_ERRLEN, "face %zu refers to vertex %lu, but there are %zu vertices", i / 3 + 1,
                 (unsigned long)faces[i] + 1, nvertices);
      return NULL;
    }
  }
  mesh_t *m = mesh_new(nvertices, nfaces);
  if (!m) {
    if (err) snprintf(err, BL_ERRLEN, "not enough memory");
    return NULL;
  }
  memcpy(m->vertices, vertices, nvertices * 3 * sizeof(double));
  memcpy(m->faces, faces, nfaces * 3 * sizeof(uint32_t));
  return m;
}

void mesh_swap_contents(mesh_t *m, mesh_t *src) {
  uint64_t version = m->version;
  drop_index(m);
  mesh_clear_fields(m);
  mesh_clear_labels(m);
  free(m->vertices);
  free(m->faces);
  *m = *src;
  m->version = version + 1;
  free(src);
}

void mesh_touch(mesh_t *m) { m->version++; }

const mesh_field_t *mesh_get_field(const mesh_t *m, const char *name) {
  for (size_t i = 0; i < m->nfields; i++)
    if (strcmp(m->fields[i].name, name) == 0) return &m->fields[i];
  return NULL;
}

int mesh_set_field(mesh_t *m, const char *name, const double *values, char err[BL_ERRLEN]) {
  size_t n = m->nvertices ? m->nvertices : 1;
  double *copy = malloc(n * sizeof *copy);
  if (!copy) goto nomem;
  memcpy(copy, values, m->nvertices * sizeof *copy);
  for (size_t i = 0; i < m->nfields; i++) {
    if (strcmp(m->fields[i].name, name) == 0) {
      free(m->fields[i].values);
      m->fields[i].values = copy;
      return 0;
    }
  }
  mesh_field_t *grown = realloc(m->fields, (m->nfields + 1) * sizeof *grown);
  char *dup = malloc(strlen(name) + 1);
  if (!grown || !dup) {
    if (grown) m->fields = grown;
    free(dup);
    free(copy);
    goto nomem;
  }
  strcpy(dup, name);
  m->fields = grown;
  m->fields[m->nfields].name = dup;
  m->fields[m->nfields].values = copy;
  m->nfields++;
  return 0;
nomem:
  if (err) snprintf(err, BL_ERRLEN, "not enough memory for field '%s'", name);
  return -1;
}

/* ---- label sets ---- */

static void free_labels(mesh_labels_t *l) {
  for (size_t i = 0; i < l->nnames; i++) free(l->names[i].name);
  free(l->names);
  free(l->values);
  free(l->name);
}

void mesh_clear_labels(mesh_t *m) {
  for (size_t i = 0; i < m->nlabels; i++) free_labels(&m->labels[i]);
  free(m->labels);
  m->labels = NULL;
  m->nlabels = 0;
}

const mesh_labels_t *mesh_get_labels(const mesh_t *m, const char *name) {
  for (size_t i = 0; i < m->nlabels; i++)
    if (strcmp(m->labels[i].name, name) == 0) return &m->labels[i];
  return NULL;
}

static int cmp_label_name(const void *a, const void *b) {
  int32_t x = ((const mesh_label_name_t *)a)->value, y = ((const mesh_label_name_t *)b)->value;
  return (x > y) - (x < y);
}

const char *mesh_label_name(const mesh_labels_t *l, int32_t value) {
  mesh_label_name_t key = {value, NULL};
  const mesh_label_name_t *hit =
      l->nnames ? bsearch(&key, l->names, l->nnames, sizeof key, cmp_label_name) : NULL;
  return hit ? hit->name : NULL;
}

int mesh_label_value(const mesh_labels_t *l, const char *name, int32_t *value) {
  for (size_t i = 0; i < l->nnames; i++) {
    if (strcmp(l->names[i].name, name) == 0) {
      *value = l->names[i].value;
      return 0;
    }
  }
  return -1;
}

static char *dup_string(const char *s) {
  char *d = malloc(strlen(s) + 1);
  if (d) strcpy(d, s);
  return d;
}

/* A set's name becomes a PLY property name and a word of a PLY comment: one word, printable. */
int mesh_label_set_name_ok(const char *s) {
  if (!*s) return 0;
  for (; *s; s++)
    if (isspace((unsigned char)*s) || iscntrl((unsigned char)*s)) return 0;
  return 1;
}

/* The checks of mesh_set_labels on names sorted by value. */
static int check_names(const char *set, const mesh_label_name_t *sorted, size_t n, char err[BL_ERRLEN]) {
  for (size_t i = 0; i < n; i++) {
    if (!*sorted[i].name) {
      if (err) snprintf(err, BL_ERRLEN, "label set '%s': the name of label %ld is empty", set,
                        (long)sorted[i].value);
      return -1;
    }
    if (i > 0 && sorted[i].value == sorted[i - 1].value) {
      if (err) snprintf(err, BL_ERRLEN, "label set '%s': label %ld has two names ('%s' and '%s')", set,
                        (long)sorted[i].value, sorted[i - 1].name, sorted[i].name);
      return -1;
    }
    for (size_t j = 0; j < i; j++) {
      if (strcmp(sorted[i].name, sorted[j].name) == 0) {
        if (err) snprintf(err, BL_ERRLEN, "label set '%s': the name '%s' is given to labels %ld and %ld", set,
                          sorted[i].name, (long)sorted[j].value, (long)sorted[i].value);
        return -1;
      }
    }
  }
  return 0;
}

/* A new set: owned copies of name, values and names (sorted), or -1 (err set) leaving *l empty. */
static int make_labels(const mesh_t *m, const char *name, const int32_t *values, const mesh_label_name_t *names,
                       size_t nnames, mesh_labels_t *l, char err[BL_ERRLEN]) {
  memset(l, 0, sizeof *l);
  l->name = dup_string(name);
  l->values = malloc((m->nvertices ? m->nvertices : 1) * sizeof *l->values);
  l->names = malloc((nnames ? nnames : 1) * sizeof *l->names);
  if (!l->name || !l->values || !l->names) goto nomem;
  if (m->nvertices) memcpy(l->values, values, m->nvertices * sizeof *l->values);
  for (size_t i = 0; i < nnames; i++) {
    l->names[i].value = names[i].value;
    if (!(l->names[i].name = dup_string(names[i].name))) goto nomem;
    l->nnames++;
  }
  qsort(l->names, l->nnames, sizeof *l->names, cmp_label_name);
  if (check_names(name, l->names, l->nnames, err) != 0) {
    free_labels(l);
    return -1;
  }
  return 0;
nomem:
  free_labels(l);
  if (err) snprintf(err, BL_ERRLEN, "not enough memory for label set '%s'", name);
  return -1;
}

int mesh_set_labels(mesh_t *m, const char *name, const int32_t *values, const mesh_label_name_t *names,
                    size_t nnames, char err[BL_ERRLEN]) {
  if (!mesh_label_set_name_ok(name)) {
    if (err) snprintf(err, BL_ERRLEN, "label set name '%s' is not one word (no spaces nor control characters)",
                      name);
    return -1;
  }
  mesh_labels_t l;
  if (make_labels(m, name, values, names, nnames, &l, err) != 0) return -1;
  for (size_t i = 0; i < m->nlabels; i++) {
    if (strcmp(m->labels[i].name, name) == 0) {
      free_labels(&m->labels[i]);
      m->labels[i] = l;
      return 0;
    }
  }
  mesh_labels_t *grown = realloc(m->labels, (m->nlabels + 1) * sizeof *grown);
  if (!grown) {
    free_labels(&l);
    if (err) snprintf(err, BL_ERRLEN, "not enough memory for label set '%s'", name);
    return -1;
  }
  m->labels = grown;
  m->labels[m->nlabels++] = l;
  return 0;
}
