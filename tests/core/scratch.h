/* scratch.h: a scratch folder for the C tests that write mesh files: scratch_open makes it (under
 * $TMPDIR), at(name) is a path in it, write_file and write_text make fixtures, slurp reads a file back,
 * check_load_fails checks mesh_load's exact message, and scratch_close removes the folder unless a check
 * failed (to look at what was written). Include after test.h. */
#ifndef BONELAB_TEST_SCRATCH_H
#define BONELAB_TEST_SCRATCH_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_io.h"

static char dir[256];

/* 0, or -1 (with the reason printed) when the folder cannot be made; mkdtemp needs _DEFAULT_SOURCE. */
static inline int scratch_open(const char *prefix) {
  snprintf(dir, sizeof dir, "%s/%s-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", prefix);
  if (mkdtemp(dir)) return 0;
  perror("mkdtemp");
  return -1;
}

static inline void scratch_close(void) {
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (!test_failures && system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

/* Paths in the scratch folder; eight can be in use at once. */
static inline const char *at(const char *name) {
  static char paths[8][512];
  static int next;
  char *p = paths[next++ % 8];
  snprintf(p, 512, "%s/%s", dir, name);
  return p;
}

static inline const char *write_file(const char *name, const void *data, size_t n) {
  const char *path = at(name);
  FILE *f = fopen(path, "wb");
  fwrite(data, 1, n, f);
  fclose(f);
  return path;
}

static inline const char *write_text(const char *name, const char *text) { return write_file(name, text, strlen(text)); }

/* The whole file, NUL-terminated, and its size in *n; NULL when it does not open. The caller frees it. */
static inline char *slurp(const char *path, size_t *n) {
  *n = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)size + 1);
  *n = fread(s, 1, (size_t)size, f);
  s[*n] = '\0';
  fclose(f);
  return s;
}

/* mesh_load of path fails with "cannot load mesh 'path': problem", exactly. */
static inline void check_load_fails(const char *path, const char *problem) {
  char err[BL_ERRLEN] = "", expected[BL_ERRLEN + 64];
  mesh_t *m = mesh_load(path, NULL, err);
  CHECK(m == NULL);
  mesh_free(m);
  snprintf(expected, sizeof expected, "cannot load mesh '%s': %s", path, problem);
  CHECK(strcmp(err, expected) == 0);
  if (strcmp(err, expected) != 0) fprintf(stderr, "  got      %s\n  expected %s\n", err, expected);
}

#endif
