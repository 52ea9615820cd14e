/* mesh: an indexed triangle mesh in plain C11, the value type of every bonelab computation.
 *
 * Vertices are double precision (mm), faces are triples of 0-based vertex indices with counter-clockwise
 * order seen from outside. A mesh owns its arrays. Every function that changes geometry or topology bumps
 * `version`, so that derived data (a closest-point index, cached areas) can tell it is stale.
 *
 * Errors: functions that can fail return 0 on success and -1 on failure, with a lower-case message in the
 * caller's `err` buffer (BL_ERRLEN bytes), naming what the caller gave. */
#ifndef BONELAB_MESH_H
#define BONELAB_MESH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BL_ERRLEN 512

typedef struct mesh_field {
  char *name;       /* owned, NUL-terminated */
  double *values;   /* nvertices values, owned */
} mesh_field_t;

typedef struct mesh {
  size_t nvertices;
  size_t nfaces;
  double *vertices;   /* nvertices by 3: x y z */
  uint32_t *faces;    /* nfaces by 3: vertex indices, counter-clockwise seen from outside */
  size_t nfields;
  mesh_field_t *fields; /* per-vertex scalar fields (deviation, labels), dropped when topology changes */
  uint64_t version;   /* bumped by every change */
  /* Derived data owned by the mesh, valid while index_version == version: the closest-point index of
   * src/core/closest.h. mesh_free calls index_free; copies do not share it. */
  void *index;
  uint64_t index_version;
  void (*index_free)(void *index);
} mesh_t;

/* Creation and ownership. mesh_new allocates uninitialised arrays of the given sizes (either may be 0);
 * returns NULL when out of memory. mesh_free accepts NULL. */
mesh_t *mesh_new(size_t nvertices, size_t nfaces);
void mesh_free(mesh_t *m);
mesh_t *mesh_copy(const mesh_t *m);
/* Builds a mesh from flat arrays (copied). Fails, with a message, on an index out of range. */
mesh_t *mesh_from_arrays(const double *vertices, size_t nvertices, const uint32_t *faces, size_t nfaces,
                         char err[BL_ERRLEN]);
/* Replaces the arrays of m by those of src, which is freed. Keeps the identity (address) of m. */
void mesh_swap_contents(mesh_t *m, mesh_t *src);
void mesh_touch(mesh_t *m); /* bump version after an in-place change of m->vertices */

/* Per-vertex fields. set copies values (nvertices of them) and replaces a field of the same name. */
int mesh_set_field(mesh_t *m, const char *name, const double *values, char err[BL_ERRLEN]);
const mesh_field_t *mesh_get_field(const mesh_t *m, const char *name);
void mesh_clear_fields(mesh_t *m);

#ifdef __cplusplus
}
#endif
#endif
