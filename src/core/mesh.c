/* mesh: allocation, copies and per-vertex fields of mesh_t. */
#include "mesh.h"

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
