/* mesh_hash: the content key of a mesh, the name under which caches and results folders keep what was
 * computed from it (model.lua's cache keys, the experiment's meshes/<key>.blm and its cells).
 *
 * The key is the SHA-256 (sha256.h) of the mesh's content as sha256_mesh reads it: the tag "mesh", the
 * counts, the vertex coordinates and the faces, not the fields, the label sets nor the version; written as
 * 64 lower-case hexadecimal digits. Its value must never change: results folders hold files under it. */
#ifndef BONELAB_MESH_HASH_H
#define BONELAB_MESH_HASH_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* hex gets 64 hexadecimal digits and a NUL. */
void mesh_hash(const mesh_t *m, char hex[65]);

#ifdef __cplusplus
}
#endif
#endif
