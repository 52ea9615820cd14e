/* mesh_check: a validity report of a mesh, and the repairs that are safe to make automatically. */
#ifndef BONELAB_MESH_CHECK_H
#define BONELAB_MESH_CHECK_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mesh_report {
  size_t vertices, faces;
  int closed;                  /* every edge has exactly two faces */
  size_t boundary_edges;
  size_t boundary_loops;
  size_t nonmanifold_edges;    /* edges with more than two faces */
  size_t nonmanifold_vertices; /* vertices whose faces form more than one fan */
  size_t degenerate_faces;     /* repeated index or zero area */
  size_t duplicate_faces;      /* same three vertices as an earlier face */
  size_t duplicate_vertices;   /* same coordinates as an earlier vertex */
  size_t unreferenced_vertices;
  size_t components;           /* connected by shared vertices */
  size_t nonfinite;            /* vertices with a NaN or infinite coordinate */
  int oriented;                /* every interior manifold edge is used once in each direction */
  int outward;                 /* closed, oriented, and enclosing a positive volume (normals point out) */
} mesh_report_t;

/* Returns 0, or -1 when out of memory. */
int mesh_check(const mesh_t *m, mesh_report_t *r, char err[BL_ERRLEN]);

typedef struct mesh_repair_options {
  int weld;        /* merge vertices with identical coordinates (within weld_tolerance) */
  double weld_tolerance;
  int remove_degenerate;
  int remove_duplicate_faces;
  int remove_unreferenced;
  int orient;      /* make face orientation consistent per component, outward where closed */
} mesh_repair_options_t;

typedef struct mesh_repair_log {
  size_t welded_vertices, removed_degenerate, removed_duplicate_faces, removed_unreferenced, flipped_faces;
} mesh_repair_log_t;

void mesh_repair_defaults(mesh_repair_options_t *o);
/* Changes m in place. Returns 0, or -1 when out of memory (m is then unchanged). */
int mesh_repair(mesh_t *m, const mesh_repair_options_t *o, mesh_repair_log_t *log, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
