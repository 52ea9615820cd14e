/* mesh_adjacency: who touches whom in a triangle mesh, as compressed lists (CSR) built in linear time: the
 * neighbours of each vertex, the faces around each vertex, and the face across each edge of a face. The
 * walks of geodesic distances, local depth and region growing read it; a mesh's topology does not change
 * under them, so one adjacency serves every query on it. */
#ifndef BONELAB_MESH_ADJACENCY_H
#define BONELAB_MESH_ADJACENCY_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MESH_ADJ_NONE UINT32_MAX

typedef struct mesh_adjacency {
  size_t nvertices, nfaces;
  uint32_t *vv_start; /* nvertices + 1: the neighbours of v are vv[vv_start[v] .. vv_start[v + 1]), ascending */
  uint32_t *vv;
  uint32_t *vf_start; /* nvertices + 1: the faces of v are vf[vf_start[v] .. vf_start[v + 1]), ascending */
  uint32_t *vf;
  uint32_t *ff;       /* nfaces by 3: the face across the edge from corner k to corner k + 1 (mod 3) of face
                       * f, or MESH_ADJ_NONE on a border or where more than two faces share the edge */
} mesh_adjacency_t;

/* Fills a for m; 0, or -1 with a message when out of memory or when m has more than 2^31 corners (a is
 * then empty). mesh_adjacency_free accepts an empty or zeroed a. */
int mesh_adjacency_build(const mesh_t *m, mesh_adjacency_t *a, char err[BL_ERRLEN]);
void mesh_adjacency_free(mesh_adjacency_t *a);

#ifdef __cplusplus
}
#endif
#endif
