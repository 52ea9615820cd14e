/* mesh_geometry: measurements of a mesh that do not change it. All lengths in the mesh's units (mm). */
#ifndef BONELAB_MESH_GEOMETRY_H
#define BONELAB_MESH_GEOMETRY_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* lo and hi receive 3 values each; an empty mesh gives zeros. */
void mesh_bbox(const mesh_t *m, double lo[3], double hi[3]);
/* Area-weighted centroid of the surface; for a mesh without area, the mean of its vertices. */
void mesh_centroid(const mesh_t *m, double c[3]);
/* The sum of the faces' areas (mesh_face_area). */
double mesh_area(const mesh_t *m);
/* Signed enclosed volume (divergence theorem); positive for a closed, outward-oriented mesh. */
double mesh_volume(const mesh_t *m);
/* normals: nvertices by 3 unit vertex normals (area-weighted face normals); a vertex in no face gets 0. */
void mesh_vertex_normals(const mesh_t *m, double *normals);
/* normal: unit normal of face f, or zeros for a degenerate face. Returns twice the face's area. */
double mesh_face_normal(const mesh_t *m, size_t f, double normal[3]);
/* The area of face f: half of what mesh_face_normal returns, so 0 for a degenerate face and for one whose
 * area is not finite (a non-finite corner, or coordinates beyond about 1e154). */
double mesh_face_area(const mesh_t *m, size_t f);
/* Min, mean and max length over the unique edges; zeros for a mesh without faces. */
void mesh_edge_lengths(const mesh_t *m, double *min, double *mean, double *max);

#ifdef __cplusplus
}
#endif
#endif
