/* mesh_hash: SHA-256 of a mesh's content (see mesh_hash.h). */
#include "mesh_hash.h"

#include "sha256.h"

void mesh_hash(const mesh_t *m, char hex[65]) {
  sha256_t h;
  sha256_init(&h);
  sha256_mesh(&h, m);
  sha256_hex(&h, hex);
}
