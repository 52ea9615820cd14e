/* fuzz_load: libFuzzer target around mesh_load, the path every file a user gives takes.
 *
 * Each input is written to a scratch file and loaded as STL, PLY, OBJ and OFF in turn (or only as the format
 * named by BONELAB_FUZZ_FORMAT, which lets one run focus on one parser). A load must succeed or fail with a
 * "cannot load mesh" message; anything else (a crash, a hang, an allocation of gigabytes) is a finding.
 * Build: cmake -DBONELAB_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (see CMakeLists.txt).
 * Run:   fuzz_load -rss_limit_mb=2048 -timeout=10 corpus/ tests/fuzz/seeds/ */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mesh_io.h"

static const char *const formats[] = {"stl", "ply", "obj", "off"};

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
    if (!m && strncmp(err, "cannot load mesh '", 18) != 0) abort(); /* a failure without our message */
    mesh_free(m);
    unlink(path);
  }
  return 0;
}
