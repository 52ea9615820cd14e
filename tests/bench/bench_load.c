/* bench_load: loads a mesh file with mesh_load and prints wall time, peak RSS and the resident memory that
 * the loaded mesh holds, per vertex. With --openmesh it reads the file through the shim's OpenMesh path
 * instead (meshio_read), to compare with the C binary STL reader. Usage: bench_load [--openmesh] file */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "mesh_io.h"
#include "meshio.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

/* resident set size in bytes, from /proc/self/statm */
static double resident(void) {
  long pages = 0, rss = 0;
  FILE *f = fopen("/proc/self/statm", "r");
  if (f) {
    if (fscanf(f, "%ld %ld", &pages, &rss) != 2) rss = 0;
    fclose(f);
  }
  return (double)rss * (double)sysconf(_SC_PAGESIZE);
}

int main(int argc, char **argv) {
  int openmesh = argc > 2 && strcmp(argv[1], "--openmesh") == 0;
  const char *path = argv[argc - 1];
  if (argc < 2) {
    fprintf(stderr, "usage: bench_load [--openmesh] file\n");
    return 2;
  }
  double before = resident(), t0 = now();
  size_t nv, nf;
  char err[BL_ERRLEN];
  meshio_data_t d = {0};
  mesh_t *m = NULL;
  if (openmesh) {
    if (meshio_read(path, &d, err, sizeof err) != 0) {
      fprintf(stderr, "bench_load: %s\n", err);
      return 1;
    }
    nv = d.nvertices, nf = d.nfaces;
  } else {
    m = mesh_load(path, NULL, err);
    if (!m) {
      fprintf(stderr, "bench_load: %s\n", err);
      return 1;
    }
    nv = m->nvertices, nf = m->nfaces;
  }
  double t = now() - t0, after = resident();
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("%s: %zu vertices, %zu faces\n", openmesh ? "openmesh reader" : "mesh_load", nv, nf);
  printf("  wall time            %.3f s\n", t);
  printf("  CPU time             %.3f s (user + system; wall exceeds it on a busy machine)\n",
         ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6);
  printf("  peak RSS (process)   %.1f MB\n", ru.ru_maxrss / 1024.0);
  printf("  resident mesh        %.1f MB = %.1f bytes per vertex (arrays: %.1f)\n", (after - before) / 1e6,
         (after - before) / (double)nv, (24.0 * nv + 12.0 * nf) / (double)nv);
  mesh_free(m);
  meshio_data_free(&d);
  return 0;
}
