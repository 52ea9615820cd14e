/* test_sha256: the FIPS 180-4 test vectors, streaming in pieces, and mesh keys. */
#include <stdlib.h>

#include "mesh.h"
#include "sha256.h"
#include "test.h"

static void hex_of(const void *data, size_t n, char out[65]) {
  sha256_t h;
  sha256_init(&h);
  sha256_update(&h, data, n);
  sha256_hex(&h, out);
}

static void sha256MatchesTheStandardVectors(void) {
  char hex[65];
  hex_of("", 0, hex);
  CHECK(strcmp(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855") == 0);
  hex_of("abc", 3, hex);
  CHECK(strcmp(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") == 0);
  const char *two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  hex_of(two, strlen(two), hex);
  CHECK(strcmp(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1") == 0);
}

static void sha256OfAMillionAsInPieces(void) {
  sha256_t h;
  sha256_init(&h);
  char a[997];
  memset(a, 'a', sizeof a);
  size_t left = 1000000;
  while (left > 0) { /* pieces that straddle the 64-byte blocks */
    size_t n = left < sizeof a ? left : sizeof a;
    sha256_update(&h, a, n);
    left -= n;
  }
  char hex[65];
  sha256_hex(&h, hex);
  CHECK(strcmp(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0") == 0);
}

static void sha256PaddingAtTheBlockBoundaries(void) {
  /* 55, 56 and 64 bytes: the lengths where the padding needs one block, two blocks, a whole block */
  char buf[64], one[65], pieces[65];
  memset(buf, 'x', sizeof buf);
  size_t lens[] = {55, 56, 63, 64};
  for (int i = 0; i < 4; i++) {
    hex_of(buf, lens[i], one);
    sha256_t h;
    sha256_init(&h);
    for (size_t k = 0; k < lens[i]; k++) sha256_update(&h, buf + k, 1);
    sha256_hex(&h, pieces);
    CHECK(strcmp(one, pieces) == 0);
  }
}

static mesh_t *triangle(double z) {
  double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, z};
  uint32_t f[3] = {0, 1, 2};
  char err[BL_ERRLEN];
  return mesh_from_arrays(v, 3, f, 1, err);
}

static void meshKeyIsContentOnly(void) {
  mesh_t *a = triangle(0), *b = triangle(0), *c = triangle(-0.0), *d = triangle(1e-300);
  char ka[65], kb[65], kc[65], kd[65];
  sha256_t h;
  sha256_init(&h);
  sha256_mesh(&h, a);
  sha256_hex(&h, ka);
  double one = 1;
  char err[BL_ERRLEN];
  CHECK(mesh_set_field(b, "deviation", (double[]){one, one, one}, err) == 0); /* fields are not content */
  mesh_touch(b);
  sha256_init(&h);
  sha256_mesh(&h, b);
  sha256_hex(&h, kb);
  sha256_init(&h);
  sha256_mesh(&h, c);
  sha256_hex(&h, kc);
  sha256_init(&h);
  sha256_mesh(&h, d);
  sha256_hex(&h, kd);
  CHECK(strcmp(ka, kb) == 0);
  CHECK(strcmp(ka, kc) != 0); /* -0.0 has other bits */
  CHECK(strcmp(ka, kd) != 0);
  mesh_free(a);
  mesh_free(b);
  mesh_free(c);
  mesh_free(d);
}

int main(void) {
  RUN(sha256MatchesTheStandardVectors);
  RUN(sha256OfAMillionAsInPieces);
  RUN(sha256PaddingAtTheBlockBoundaries);
  RUN(meshKeyIsContentOnly);
  return TEST_SUMMARY();
}
