/* mesh: an indexed triangle mesh in plain C11, the value type of every bonelab computation.
 *
 * Vertices are double precision (mm), faces are triples of 0-based vertex indices with counter-clockwise
 * order seen from outside. A mesh owns its arrays. Every function that changes geometry or topology bumps
 * `version`, so that derived data (a closest-point index, cached areas) can tell it is stale.
 *
 * Per vertex a mesh may carry named double fields (a deviation map) and named integer label sets (regions,
 * with names of their values). mesh_copy keeps both; a change of topology (a weld, a repair) drops both,
 * since the vertices they describe may be renumbered.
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

/* A name given to one label value of a label set ({[1] = "head", [2] = "neck"} in Lua). */
typedef struct mesh_label_name {
  int32_t value;
  char *name;       /* owned, NUL-terminated, not empty */
} mesh_label_name_t;

/* A named integer label per vertex (a segmentation into regions, a transferred labelling), with optional
 * names of its values. */
typedef struct mesh_labels {
  char *name;       /* owned, NUL-terminated: one word (no whitespace nor control characters) */
  int32_t *values;  /* nvertices values, owned */
  size_t nnames;
  mesh_label_name_t *names; /* nnames, owned, ascending by value; values and names each distinct */
} mesh_labels_t;

typedef struct mesh {
  size_t nvertices;
  size_t nfaces;
  double *vertices;   /* nvertices by 3: x y z */
  uint32_t *faces;    /* nfaces by 3: vertex indices, counter-clockwise seen from outside */
  size_t nfields;
  mesh_field_t *fields; /* per-vertex scalar fields (deviation), dropped when topology changes */
  size_t nlabels;
  mesh_labels_t *labels; /* per-vertex integer label sets, kept and dropped as the fields are */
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
/* Replaces the arrays of m (fields and label sets too) by those of src, which is freed. Keeps the identity
 * (address) of m. */
void mesh_swap_contents(mesh_t *m, mesh_t *src);
void mesh_touch(mesh_t *m); /* bump version after an in-place change of m->vertices */

/* Per-vertex fields. set copies values (nvertices of them) and replaces a field of the same name. */
int mesh_set_field(mesh_t *m, const char *name, const double *values, char err[BL_ERRLEN]);
const mesh_field_t *mesh_get_field(const mesh_t *m, const char *name);
void mesh_clear_fields(mesh_t *m);

/* Per-vertex label sets. set copies values (nvertices of them) and names (nnames, any order; NULL when
 * nnames is 0) and replaces a set of the same name. Fails, leaving m as it was, on a name that is empty or
 * not one word, a value named twice, a name given to two values, an empty value name, or out of memory. */
int mesh_set_labels(mesh_t *m, const char *name, const int32_t *values, const mesh_label_name_t *names,
                    size_t nnames, char err[BL_ERRLEN]);
const mesh_labels_t *mesh_get_labels(const mesh_t *m, const char *name);
/* Whether name can name a label set: one word, not empty, without whitespace nor control characters. */
int mesh_label_set_name_ok(const char *name);
/* The name of value in l, or NULL. */
const char *mesh_label_name(const mesh_labels_t *l, int32_t value);
/* The value called name in l: 0 and *value, or -1 when no value has that name. */
int mesh_label_value(const mesh_labels_t *l, const char *name, int32_t *value);
void mesh_clear_labels(mesh_t *m);

#ifdef __cplusplus
}
#endif
#endif
