/* mesh_smooth: Taubin lambda|mu smoothing over the edge graph (mesh_edges.h). */
#include "mesh_smooth.h"

#include <stdio.h>
#include <string.h>

#include "arena.h"
#include "mesh_edges.h"

/* x += step * (mean of neighbours - x), from src into dst */
static void umbrella_step(const mesh_t *m, const mesh_edges_t *e, const double *src, double *dst, double *sum,
                          unsigned *deg, double step) {
  size_t nv = m->nvertices;
  memset(sum, 0, 3 * nv * sizeof *sum);
  memset(deg, 0, nv * sizeof *deg);
  for (size_t i = 0; i < e->nedges; i++) {
    uint32_t a = e->edges[i].a, b = e->edges[i].b;
    for (int k = 0; k < 3; k++) {
      sum[3 * (size_t)a + k] += src[3 * (size_t)b + k];
      sum[3 * (size_t)b + k] += src[3 * (size_t)a + k];
    }
    deg[a]++, deg[b]++;
  }
  for (size_t v = 0; v < nv; v++)
    for (int k = 0; k < 3; k++)
      dst[3 * v + k] = deg[v] ? src[3 * v + k] + step * (sum[3 * v + k] / deg[v] - src[3 * v + k]) : src[3 * v + k];
}

int mesh_smooth_taubin(mesh_t *m, int iterations, double lambda, double mu, char err[BL_ERRLEN]) {
  size_t nv = m->nvertices;
  mesh_edges_t e;
  arena_t a = ARENA_INIT;
  double *tmp = arena_alloc(&a, 3 * nv, sizeof *tmp), *sum = arena_alloc(&a, 3 * nv, sizeof *sum);
  unsigned *deg = arena_alloc(&a, nv, sizeof *deg);
  int status = -1;
  if (a.failed || mesh_edges_build(m, &e) != 0) {
    if (err) snprintf(err, BL_ERRLEN, "not enough memory to smooth a mesh of %zu vertices", nv);
    goto done;
  }
  for (int it = 0; it < iterations; it++) {
    umbrella_step(m, &e, m->vertices, tmp, sum, deg, lambda);
    umbrella_step(m, &e, tmp, m->vertices, sum, deg, mu);
  }
  mesh_edges_free(&e);
  if (iterations > 0) mesh_touch(m);
  status = 0;
done:
  arena_free(&a);
  return status;
}
