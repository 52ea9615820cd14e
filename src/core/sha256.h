/* sha256: SHA-256 (FIPS 180-4) of byte strings and meshes, the content keys of the experiment's results folder.
 *
 * A key names what a result was computed from, so that a results folder can be shared between runs, worker
 * processes and machines (a Slurm array over a shared folder): two inputs with the same key are taken to be
 * the same input. A cryptographic hash, because a results folder outlives any one run and collisions should
 * not be a consideration at all; its cost (about 400 MB/s) is nothing next to a lattice fit.
 *
 * Streaming use: sha256_init, any number of sha256_update, then sha256_final (32 bytes) or sha256_hex (65
 * bytes: 64 lower-case hex digits and a NUL). A mesh is hashed by content only: the tag "mesh", its counts as
 * little-endian 64-bit integers, its vertex coordinates as IEEE-754 doubles in little-endian byte order, its
 * face indices as little-endian 32-bit integers (not its fields nor its version), so a key is the same on
 * every platform and whatever the mesh was made by. */
#ifndef BONELAB_SHA256_H
#define BONELAB_SHA256_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sha256 {
  uint32_t state[8];
  uint64_t length;         /* bytes so far */
  unsigned char block[64]; /* pending input */
  size_t fill;             /* bytes in block */
} sha256_t;

void sha256_init(sha256_t *h);
void sha256_update(sha256_t *h, const void *data, size_t n);
void sha256_u64(sha256_t *h, uint64_t x);  /* its 8 little-endian bytes */
void sha256_double(sha256_t *h, double x); /* its bits, as sha256_u64: -0.0 and 0.0 differ */
void sha256_mesh(sha256_t *h, const mesh_t *m);
/* Finishes: digest gets 32 bytes. h must be initialised again before reuse. */
void sha256_final(sha256_t *h, unsigned char digest[32]);
void sha256_hex(sha256_t *h, char hex[65]);

#ifdef __cplusplus
}
#endif
#endif
