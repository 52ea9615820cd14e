/* mesh_blm: bonelab's own binary mesh file (.blm), the meshes of a results folder (the experiment's
 * meshes/<key>.blm), exact to the last bit of every coordinate.
 *
 * The file, byte by byte (every number little-endian, as the hosts bonelab runs on store them):
 *   offset 0         8 bytes     the magic "BLMESH1\n" (42 4c 4d 45 53 48 31 0a)
 *   offset 8         uint64      nv, the number of vertices
 *   offset 16        uint64      nf, the number of triangles
 *   offset 24        nv * 24     the vertices: x, y, z of each as IEEE-754 binary64
 *   offset 24+24nv   nf * 12     the triangles: three 0-based vertex indices of each as uint32,
 *                                counter-clockwise seen from outside
 *   end              24 + 24 nv + 12 nf bytes, nothing after it
 * Fields and label sets are not stored: it keeps what the mesh's content key (mesh_hash.h) covers.
 *
 * mesh_io reads and writes it by the extension .blm (mesh_load, mesh_save); this module only turns bytes
 * into a mesh and back, and checks the file's structure. What every loaded mesh is checked for (an index
 * out of range, a NaN coordinate, no faces) mesh_load checks. */
#ifndef BONELAB_MESH_BLM_H
#define BONELAB_MESH_BLM_H

#include <stdint.h>
#include <stdio.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes m to an open stream; returns 0, or -1 when a write failed (the stream's error). */
int mesh_blm_write(const mesh_t *m, FILE *out);

/* Reads a whole .blm file of size bytes from f, positioned at its start. Returns the mesh, or NULL with a
 * problem (without the file's name): "not a bonelab cache mesh (it does not start with 'BLMESH1')",
 * "truncated bonelab cache mesh (684 bytes expected, 300 found)", "bonelab cache mesh declares
 * 18446744073709551615 vertices, more than 100 bytes can hold" (a count beyond 2^58), "bonelab cache mesh of 4 vertices and 4 faces should be 168
 * bytes, but it is 200", "read error", "not enough memory". */
mesh_t *mesh_blm_read(FILE *f, uint64_t size, char problem[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
