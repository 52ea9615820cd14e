/* fuzz_load: libFuzzer target around mesh_load, the path every file a user gives takes.
 *
 * Each input is written to a scratch file and loaded as STL, PLY, OBJ and OFF in turn (or only as the format
 * named by BONELAB_FUZZ_FORMAT, which lets one run focus on one parser). A load must fail with a
 * "cannot load mesh" message, or give a mesh that holds up: faces, every index in range, every coordinate
 * finite, and the same arrays when the file is loaded again (a reader that leaves a value uninitialised
 * gives garbage that changes from load to load: issue 16 found that in OpenMesh's ASCII STL reader, which
 * a check of crashes alone could not see). Anything else (a crash, a hang, an allocation of gigabytes, a
 * sanitizer report, a failed check) is a finding.
 * Build: scripts/setup makes build-fuzz (cmake -DBONELAB_FUZZ=ON -DCMAKE_C_COMPILER=clang
 *        -DCMAKE_CXX_COMPILER=clang++); scripts/test runs a short round over the seeds (ctest -R fuzz/).
 * Run:   mkdir corpus; nice -n 10 build-fuzz/tests/fuzz/fuzz_load -rss_limit_mb=2048 -timeout=10 \
 *          corpus/ tests/fuzz/seeds/ tests/data/fuzz/ */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mesh_io.h"

static const char *const formats[] = {"stl", "ply", "obj", "off"};

static void finding(const char *format, const char *what) {
  fprintf(stderr, "fuzz_load: loaded as %s, %s\n", format, what);
  abort();
}

/* What a loaded mesh must be, whatever the file held. */
static void check_mesh(const mesh_t *m, const char *format) {
  if (m->nfaces == 0) finding(format, "a mesh without faces");
  for (size_t i = 0; i < 3 * m->nfaces; i++)
    if (m->faces[i] >= m->nvertices) finding(format, "a face refers to a vertex that does not exist");
  for (size_t i = 0; i < 3 * m->nvertices; i++)
    if (!isfinite(m->vertices[i])) finding(format, "a coordinate is not finite");
}

static int same_mesh(const mesh_t *a, const mesh_t *b) {
  return a->nvertices == b->nvertices && a->nfaces == b->nfaces && a->nlabels == b->nlabels &&
         memcmp(a->vertices, b->vertices, 3 * a->nvertices * sizeof *a->vertices) == 0 &&
         memcmp(a->faces, b->faces, 3 * a->nfaces * sizeof *a->faces) == 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char base[256];
  static const char *only;
  if (!base[0]) {
    const char *tmp = getenv("TMPDIR");
    snprintf(base, sizeof base, "%s/bonelab-fuzz-%ld", tmp ? tmp : "/tmp", (long)getpid());
    only = getenv("BONELAB_FUZZ_FORMAT");
  }
  for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++) {
    if (only && strcmp(only, formats[i]) != 0) continue;
    char path[300];
    snprintf(path, sizeof path, "%s.%s", base, formats[i]);
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    fclose(f);
    char err[BL_ERRLEN];
    mesh_t *m = mesh_load(path, NULL, err);
    if (!m && strncmp(err, "cannot load mesh '", 18) != 0) finding(formats[i], "a failure without our message");
    if (m) {
      check_mesh(m, formats[i]);
      mesh_t *again = mesh_load(path, NULL, err);
      if (!again) finding(formats[i], "a second load of the same file fails");
      if (!same_mesh(m, again)) finding(formats[i], "a second load of the same file gives another mesh");
      mesh_free(again);
    }
    mesh_free(m);
    unlink(path);
  }
  return 0;
}
