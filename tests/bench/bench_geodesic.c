/* bench_geodesic: scripts/bench/geodesic's driver. Resamples a mesh to N vertices (midpoint subdivision,
 * then quadric decimation to exactly N), writes it as binary PLY for the peers, and prints the times of
 * building the marching structure and of one march (CPU seconds: one thread) by fast marching and by Dijkstra from one source (the
 * median of 5), then writes both distance fields, one value a line; then the heat method's first query
 * (its factorisations) and a second one, and its distances to heat.txt.
 *   usage: bench_geodesic mesh N out.ply fmm.txt dijkstra.txt heat.txt    (N 0: no resampling) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "decimate.h"
#include "geodesic.h"
#include "mesh_io.h"
#include "mesh_subdivide.h"

/* CPU time of the process: on a shared machine wall time counts the other processes' turns too */
static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static mesh_t *resample(mesh_t *m, size_t n, char *err) {
  while (m->nvertices < n) {
    mesh_t *s = mesh_subdivide(m, err);
    mesh_free(m);
    if (!s) return NULL;
    m = s;
  }
  if (m->nvertices == n) return m;
  decimate_result_t r;
  if (decimate_mesh(m->vertices, m->nvertices, m->faces, m->nfaces, n, &r, err, BL_ERRLEN) != 0) return NULL;
  mesh_free(m);
  m = mesh_from_arrays(r.vertices, r.nvertices, r.faces, r.nfaces, err);
  decimate_result_free(&r);
  return m;
}

static double median_march(geodesic_t *g, geodesic_method_t method, uint32_t src, double *d) {
  double t[5];
  char err[BL_ERRLEN];
  geodesic_query_t q = {method, &src, 1, NULL, NULL, 0};
  for (int i = 0; i < 5; i++) {
    double t0 = now();
    geodesic_march(g, &q, d, NULL, err);
    t[i] = now() - t0;
  }
  qsort(t, 5, sizeof *t, cmp);
  return t[2];
}

static void write_values(const char *path, const double *d, size_t n) {
  FILE *f = fopen(path, "w");
  for (size_t i = 0; f && i < n; i++) fprintf(f, "%.9g\n", d[i]);
  if (f) fclose(f);
}

int main(int argc, char **argv) {
  if (argc != 7) {
    fprintf(stderr, "usage: bench_geodesic mesh N out.ply fmm.txt dijkstra.txt heat.txt\n");
    return 2;
  }
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(argv[1], NULL, err);
  size_t n = (size_t)strtoul(argv[2], NULL, 10);
  if (m && n) m = resample(m, n, err);
  if (!m || mesh_save(m, argv[3], NULL, err) != 0) {
    fprintf(stderr, "bench_geodesic: %s\n", err);
    return 1;
  }
  double t0 = now();
  geodesic_t *g = geodesic_new(m, err);
  double build = now() - t0;
  double *d = malloc(m->nvertices * sizeof *d);
  double fmm = median_march(g, GEODESIC_FMM, 0, d);
  write_values(argv[4], d, m->nvertices);
  double dij = median_march(g, GEODESIC_DIJKSTRA, 0, d);
  write_values(argv[5], d, m->nvertices);
  size_t split, unsplit;
  geodesic_splits(g, &split, &unsplit);
  uint32_t src = 0;
  geodesic_query_t q = {GEODESIC_HEAT, &src, 1, NULL, NULL, 0};
  double t0h = now();
  int heat_ok = geodesic_march(g, &q, d, NULL, err) == 0;
  double heat_first = now() - t0h;
  double heat = heat_ok ? median_march(g, GEODESIC_HEAT, 0, d) : NAN;
  if (heat_ok) write_values(argv[6], d, m->nvertices);
  printf("%zu %.4f %.4f %.4f %zu %zu %.4f %.4f\n", m->nvertices, build, fmm, dij, split, unsplit, heat_first, heat);
  free(d);
  geodesic_free(g);
  mesh_free(m);
  return 0;
}
