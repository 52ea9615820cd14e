/* content_hash: a 128-bit hash of bytes and of meshes, for caches keyed by content (model.lua's cache of
 * lattice fits, the experiment's results). Not cryptographic: it tells apart inputs that differ by accident
 * (another sample, a changed vertex), not inputs made to collide. A mesh's hash covers its vertex and face
 * counts, every vertex coordinate bit for bit and every face; not its fields or derived data. */
#ifndef BONELAB_CONTENT_HASH_H
#define BONELAB_CONTENT_HASH_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct content_hash {
  uint64_t a, b;     /* the two lanes */
  uint64_t length;   /* bytes hashed */
  unsigned char tail[8];
  size_t ntail;
} content_hash_t;

void content_hash_init(content_hash_t *h);
void content_hash_bytes(content_hash_t *h, const void *data, size_t n);
/* 32 lower-case hexadecimal digits and a NUL; h is left unchanged. */
void content_hash_hex(const content_hash_t *h, char out[33]);

void content_hash_mesh(const mesh_t *m, char out[33]);

#ifdef __cplusplus
}
#endif
#endif
