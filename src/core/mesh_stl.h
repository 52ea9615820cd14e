/* mesh_stl: binary STL read in C, and the weld that merges STL's repeated corners.
 *
 * Why not OpenMesh's STL reader for binary files: it welds through a std::map of float points, which costs
 * a tree node per vertex and a cache miss per level of the tree: on a 1,000,000-vertex file it takes 2.2 s
 * of CPU (4.4 to 13.6 s wall on a busy 2-core machine) against 0.55 s (1.1 s) here, and 111 MB peak against
 * 85 MB (scripts/bench/load measures both). This reader streams the file in blocks and welds
 * with an open-addressing hash of vertex indices, so the mesh is built at its final size (24 bytes a vertex,
 * 12 a triangle) with only the hash (4 to 8 bytes a vertex) on top. ASCII STL still goes through OpenMesh and
 * is welded afterwards by mesh_weld.
 *
 * Welding merges corners with bit-identical coordinates (after -0 = +0); it never moves a vertex. */
#ifndef BONELAB_MESH_STL_H
#define BONELAB_MESH_STL_H

#include <stdio.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads the nfaces triangles of a binary STL file positioned just after its 84-byte header. The caller has
 * checked that the file is 84 + 50 nfaces bytes long. Returns a mesh, or NULL with a problem (no file name)
 * in err: "not enough memory", "read error", "file ended after N of M triangles". */
mesh_t *stl_read_binary(FILE *f, uint32_t nfaces, char err[BL_ERRLEN]);

/* Merges bit-identical vertices of m in place: faces are renumbered, the vertex array shrinks, first
 * occurrences keep their order. Fields and label sets are dropped if the count changes. Returns 0, or -1 (out of memory,
 * m unchanged). */
int mesh_weld(mesh_t *m);

#ifdef __cplusplus
}
#endif
#endif
