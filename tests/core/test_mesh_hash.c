/* test_mesh_hash: the content key of a mesh keeps its value (results folders hold files under it) and
 * depends on the content alone. */
#include "mesh.h"
#include "mesh_hash.h"
#include "sha256.h"
#include "test.h"

static mesh_t *triangle(double z) {
  double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, z};
  uint32_t f[3] = {0, 1, 2};
  return mesh_from_arrays(v, 3, f, 1, NULL);
}

static void keyKeepsItsValue(void) {
  /* the value model_core.hash and experiment_core.hash_mesh gave before mesh_hash existed */
  mesh_t *m = triangle(0.5);
  char hex[65];
  mesh_hash(m, hex);
  CHECK(strcmp(hex, "d5f241c05d009f22e5be42c3751b1498b085448f7631a0ec6852e7f93aaa2da6") == 0);
  sha256_t h; /* and it is sha256_mesh's */
  sha256_init(&h);
  sha256_mesh(&h, m);
  char direct[65];
  sha256_hex(&h, direct);
  CHECK(strcmp(hex, direct) == 0);
  mesh_free(m);
}

static void keyIsContentOnly(void) {
  mesh_t *a = triangle(0.5), *b = triangle(0.5), *c = triangle(0.25);
  char err[BL_ERRLEN];
  CHECK(mesh_set_labels(b, "regions", (const int32_t[]){1, 2, 3}, NULL, 0, err) == 0);
  CHECK(mesh_set_field(b, "deviation", (const double[]){1, 2, 3}, err) == 0);
  mesh_touch(b);
  char ka[65], kb[65], kc[65];
  mesh_hash(a, ka);
  mesh_hash(b, kb);
  mesh_hash(c, kc);
  CHECK(strcmp(ka, kb) == 0); /* label sets, fields and the version are not content */
  CHECK(strcmp(ka, kc) != 0);
  mesh_free(a);
  mesh_free(b);
  mesh_free(c);
}

int main(void) {
  RUN(keyKeepsItsValue);
  RUN(keyIsContentOnly);
  return TEST_SUMMARY();
}
