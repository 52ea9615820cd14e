/* sha256: SHA-256 of bytes and meshes (see sha256.h). Written from FIPS 180-4, sections 4.2.2 and 6.2. */
#include "sha256.h"

#include <string.h>

static const uint32_t K[64] = {
  0x428a2f98u, 0x71374491u, 0xb5c0fbcfu, 0xe9b5dba5u, 0x3956c25bu, 0x59f111f1u, 0x923f82a4u, 0xab1c5ed5u,
  0xd807aa98u, 0x12835b01u, 0x243185beu, 0x550c7dc3u, 0x72be5d74u, 0x80deb1feu, 0x9bdc06a7u, 0xc19bf174u,
  0xe49b69c1u, 0xefbe4786u, 0x0fc19dc6u, 0x240ca1ccu, 0x2de92c6fu, 0x4a7484aau, 0x5cb0a9dcu, 0x76f988dau,
  0x983e5152u, 0xa831c66du, 0xb00327c8u, 0xbf597fc7u, 0xc6e00bf3u, 0xd5a79147u, 0x06ca6351u, 0x14292967u,
  0x27b70a85u, 0x2e1b2138u, 0x4d2c6dfcu, 0x53380d13u, 0x650a7354u, 0x766a0abbu, 0x81c2c92eu, 0x92722c85u,
  0xa2bfe8a1u, 0xa81a664bu, 0xc24b8b70u, 0xc76c51a3u, 0xd192e819u, 0xd6990624u, 0xf40e3585u, 0x106aa070u,
  0x19a4c116u, 0x1e376c08u, 0x2748774cu, 0x34b0bcb5u, 0x391c0cb3u, 0x4ed8aa4au, 0x5b9cca4fu, 0x682e6ff3u,
  0x748f82eeu, 0x78a5636fu, 0x84c87814u, 0x8cc70208u, 0x90befffau, 0xa4506cebu, 0xbef9a3f7u, 0xc67178f2u,
};

static uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

static void compress(uint32_t s[8], const unsigned char *p) {
  uint32_t w[64];
  for (int t = 0; t < 16; t++)
    w[t] = (uint32_t)p[4 * t] << 24 | (uint32_t)p[4 * t + 1] << 16 | (uint32_t)p[4 * t + 2] << 8 | p[4 * t + 3];
  for (int t = 16; t < 64; t++) {
    uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
    uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  uint32_t a = s[0], b = s[1], c = s[2], d = s[3], e = s[4], f = s[5], g = s[6], h = s[7];
  for (int t = 0; t < 64; t++) {
    uint32_t t1 = h + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + K[t] + w[t];
    uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  s[0] += a;
  s[1] += b;
  s[2] += c;
  s[3] += d;
  s[4] += e;
  s[5] += f;
  s[6] += g;
  s[7] += h;
}

void sha256_init(sha256_t *h) {
  static const uint32_t H0[8] = {0x6a09e667u, 0xbb67ae85u, 0x3c6ef372u, 0xa54ff53au,
                                 0x510e527fu, 0x9b05688cu, 0x1f83d9abu, 0x5be0cd19u};
  memcpy(h->state, H0, sizeof H0);
  h->length = 0;
  h->fill = 0;
}

void sha256_update(sha256_t *h, const void *data, size_t n) {
  const unsigned char *p = data;
  h->length += n;
  if (h->fill) {
    size_t take = 64 - h->fill < n ? 64 - h->fill : n;
    memcpy(h->block + h->fill, p, take);
    h->fill += take;
    p += take;
    n -= take;
    if (h->fill < 64) return;
    compress(h->state, h->block);
    h->fill = 0;
  }
  for (; n >= 64; p += 64, n -= 64) compress(h->state, p);
  if (n) memcpy(h->block, p, n);
  h->fill = n;
}

void sha256_u64(sha256_t *h, uint64_t x) {
  unsigned char b[8];
  for (int i = 0; i < 8; i++) b[i] = (unsigned char)(x >> (8 * i));
  sha256_update(h, b, 8);
}

void sha256_double(sha256_t *h, double x) {
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  sha256_u64(h, bits);
}

void sha256_mesh(sha256_t *h, const mesh_t *m) {
  sha256_update(h, "mesh", 4);
  sha256_u64(h, m->nvertices);
  sha256_u64(h, m->nfaces);
  unsigned char buf[8 * 48];
  size_t fill = 0;
  for (size_t i = 0; i < 3 * m->nvertices; i++) {
    uint64_t bits;
    memcpy(&bits, &m->vertices[i], sizeof bits);
    for (int k = 0; k < 8; k++) buf[fill++] = (unsigned char)(bits >> (8 * k));
    if (fill == sizeof buf) {
      sha256_update(h, buf, fill);
      fill = 0;
    }
  }
  for (size_t i = 0; i < 3 * m->nfaces; i++) {
    uint32_t f = m->faces[i];
    for (int k = 0; k < 4; k++) buf[fill++] = (unsigned char)(f >> (8 * k));
    if (fill == sizeof buf) {
      sha256_update(h, buf, fill);
      fill = 0;
    }
  }
  sha256_update(h, buf, fill);
}

void sha256_final(sha256_t *h, unsigned char digest[32]) {
  uint64_t bits = h->length * 8;
  static const unsigned char pad[64] = {0x80};
  size_t z = h->fill < 56 ? 56 - h->fill : 120 - h->fill;
  sha256_update(h, pad, z);
  unsigned char len[8];
  for (int i = 0; i < 8; i++) len[i] = (unsigned char)(bits >> (56 - 8 * i));
  sha256_update(h, len, 8);
  for (int i = 0; i < 8; i++)
    for (int k = 0; k < 4; k++) digest[4 * i + k] = (unsigned char)(h->state[i] >> (24 - 8 * k));
}

void sha256_hex(sha256_t *h, char hex[65]) {
  static const char digits[] = "0123456789abcdef";
  unsigned char d[32];
  sha256_final(h, d);
  for (int i = 0; i < 32; i++) {
    hex[2 * i] = digits[d[i] >> 4];
    hex[2 * i + 1] = digits[d[i] & 15];
  }
  hex[64] = '\0';
}
