/* bench_tffd: the time of one t-FFD deform of a 100k-vertex template with 53 control vertices, against the
 * bound set by reading the stored binding once at this machine's measured memory bandwidth. Run by
 * scripts/bench/deform; not a test. Arguments: [template vertices [control vertices]]. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "lattice.h"
#include "synth_long_bone.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Read bandwidth: the best of several parallel sums over an array of `bytes`. This machine's L3 can be
 * hundreds of MB (getconf LEVEL3_CACHE_SIZE), so the DRAM figure needs an array well beyond it, and the
 * binding of a 100k-vertex template (about 70 MB) may well stay in L3 between deforms: both are measured. */
static double read_bandwidth(size_t bytes) {
  size_t n = bytes / sizeof(double);
  double *a = malloc(n * sizeof *a), best = 0, sink = 0;
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; i++) a[i] = (double)(i & 1023);
  for (int rep = 0; rep < 10; rep++) {
    double t0 = now(), s = 0;
#pragma omp parallel for schedule(static) reduction(+ : s)
    for (size_t i = 0; i < n; i++) s += a[i];
    double t = now() - t0;
    sink += s;
    if ((double)(n * sizeof *a) / t > best) best = (double)(n * sizeof *a) / t;
  }
  free(a);
  if (sink == 42) puts("");
  return best;
}

int main(int argc, char **argv) {
  size_t nv = argc > 1 ? (size_t)atol(argv[1]) : 100000, nc = argc > 2 ? (size_t)atol(argv[2]) : 53;
  char err[BL_ERRLEN];
  double params[LONG_BONE_NPARAMS];
  synth_options_t so;
  synth_options_defaults(&so);
  so.vertices = nv;
  so.style = SYNTH_STYLE_FEMUR;
  synth_long_bone_defaults(SYNTH_STYLE_FEMUR, 205, params);
  mesh_t *t = synth_long_bone(params, &so, err);
  if (!t) {
    fprintf(stderr, "bench_tffd: %s\n", err);
    return 1;
  }
  double t0 = now();
  lattice_t *lat = lattice_new(t, nc, 2.0, err);
  if (!lat) {
    fprintf(stderr, "bench_tffd: %s\n", err);
    return 1;
  }
  double tnew = now() - t0;
  const tffd_t *map = lat->map;
  size_t bytes = tffd_bytes(map), out_bytes = 3 * map->npoints * sizeof(double);
  double *x = malloc(3 * nc * sizeof *x), *frames = malloc(3 * lat->control->nfaces * sizeof *frames);
  double *out = malloc(out_bytes);
  for (size_t i = 0; i < 3 * nc; i++) x[i] = lat->control->vertices[i] * 1.01;
  enum { REPS = 30 };
  double times[REPS];
  tffd_deform(map, x, out, err); /* warm-up: touches the output pages */
  for (int r = 0; r < REPS; r++) {
    double s = now();
    tffd_frames(map, x, frames);
    tffd_deform_frames(map, x, frames, out);
    times[r] = now() - s;
  }
  qsort(times, REPS, sizeof *times, cmp);
  /* the same through lattice_deform: a new mesh, faces copied (what lat:deform does, less the Lua tables) */
  double tmesh = now();
  mesh_t *m = lattice_deform(lat, x, err);
  tmesh = now() - tmesh;
  mesh_free(m);
  long l3 = sysconf(_SC_LEVEL3_CACHE_SIZE);
  size_t big = (size_t)4 << 30;
  if (l3 > 0 && (size_t)l3 * 4 > big) big = (size_t)l3 * 4;
  double bw = read_bandwidth(big), bw_same = read_bandwidth(bytes);
  double bound = (double)bytes / bw, bound_rw = (double)(bytes + out_bytes) / bw, bound_same = (double)bytes / bw_same;
  printf("template %zu vertices, %zu control vertices, %zu facets; lattice.new %.2f s\n", map->npoints, nc,
         lat->control->nfaces, tnew);
  printf("binding: %zu entries (%.1f facets per vertex), %zu unreached, %.1f MB stored\n", tffd_nnz(map),
         (double)tffd_nnz(map) / (double)map->npoints, map->nunreached, (double)bytes / 1e6);
  printf("threads %d; L3 %.0f MB; read bandwidth %.2f GB/s over %.0f MB (DRAM), %.2f GB/s over %.1f MB (the "
         "binding's size)\n", omp_get_max_threads(), (double)l3 / 1e6, bw / 1e9, (double)big / 1e6, bw_same / 1e9,
         (double)bytes / 1e6);
  printf("deform: best %.3f ms, median %.3f ms (of %d); with a new mesh %.3f ms\n", 1e3 * times[0],
         1e3 * times[REPS / 2], REPS, 1e3 * tmesh);
  printf("bound (reading the binding once): %.3f ms; with writing the output too: %.3f ms\n", 1e3 * bound,
         1e3 * bound_rw);
  printf("ratio best / bound = %.2f (median %.2f)\n", times[0] / bound, times[REPS / 2] / bound);
  printf("bound at the binding-sized bandwidth: %.3f ms; ratio best / that = %.2f (median %.2f)\n", 1e3 * bound_same,
         times[0] / bound_same, times[REPS / 2] / bound_same);
  free(x);
  free(frames);
  free(out);
  lattice_free(lat);
  mesh_free(t);
  return 0;
}
