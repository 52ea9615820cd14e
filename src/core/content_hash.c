/* content_hash: two 64-bit lanes of multiply-xorshift over 8-byte words, finished by splitmix64. */
#include "content_hash.h"

#include <stdio.h>
#include <string.h>

static uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

static uint64_t splitmix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static void word(content_hash_t *h, uint64_t w) {
  h->a = rotl((h->a ^ w) * 0x9e3779b97f4a7c15ULL, 29);
  h->b = rotl(h->b + w * 0xc2b2ae3d27d4eb4fULL, 31) * 0x165667b19e3779f9ULL;
}

void content_hash_init(content_hash_t *h) {
  memset(h, 0, sizeof *h);
  h->a = 0x243f6a8885a308d3ULL;
  h->b = 0x13198a2e03707344ULL;
}

void content_hash_bytes(content_hash_t *h, const void *data, size_t n) {
  const unsigned char *p = data;
  h->length += n;
  while (n > 0) {
    size_t take = 8 - h->ntail < n ? 8 - h->ntail : n;
    memcpy(h->tail + h->ntail, p, take);
    h->ntail += take;
    p += take;
    n -= take;
    if (h->ntail == 8) {
      uint64_t w = 0;
      for (int i = 7; i >= 0; i--) w = (w << 8) | h->tail[i]; /* little-endian on every machine */
      word(h, w);
      h->ntail = 0;
    }
  }
}

void content_hash_hex(const content_hash_t *h, char out[33]) {
  content_hash_t c = *h;
  uint64_t w = 0;
  for (size_t i = c.ntail; i-- > 0;) w = (w << 8) | c.tail[i];
  word(&c, w ^ ((uint64_t)c.ntail << 56));
  word(&c, c.length);
  uint64_t a = splitmix(c.a ^ rotl(c.b, 17)), b = splitmix(c.b ^ a);
  snprintf(out, 33, "%016llx%016llx", (unsigned long long)a, (unsigned long long)b);
}

void content_hash_mesh(const mesh_t *m, char out[33]) {
  content_hash_t h;
  content_hash_init(&h);
  uint64_t counts[2] = {m->nvertices, m->nfaces};
  content_hash_bytes(&h, counts, sizeof counts);
  content_hash_bytes(&h, m->vertices, 3 * m->nvertices * sizeof *m->vertices);
  content_hash_bytes(&h, m->faces, 3 * m->nfaces * sizeof *m->faces);
  content_hash_hex(&h, out);
}
