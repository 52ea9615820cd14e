/* geodesic: distances along a triangulated surface from a set of source vertices, and the fronts of
 * several labelled sources marching at once (the region growing of watershed.h).
 *
 * Methods.
 *   GEODESIC_DIJKSTRA  shortest paths along the edges (the second paper's "Dijkstra's algorithm based on edge
 *                      length"). A path of edges zig-zags where the surface path runs across the triangles,
 *                      so it overestimates by a factor that depends on the triangulation's directions and does
 *                      not vanish under refinement (about 4-8% on a sphere: tests/core/test_geodesic.c).
 *   GEODESIC_FMM       fast marching on the triangles (R. Kimmel and J. A. Sethian, "Computing geodesic paths
 *                      on manifolds", PNAS 95, 1998): each triangle updates its third corner from its two
 *                      frozen corners by the planar wave through them (the virtual source on the far side of
 *                      their edge). An obtuse corner would update from outside its causal wedge, so it is
 *                      split, as Kimmel and Sethian do, by unfolding the triangles beyond its opposite edge
 *                      into the plane until a vertex lies in the wedge where both halves are acute; that vertex
 *                      then updates the corner through two virtual triangles. First order: the error falls
 *                      with the edge length (under 1% of the half circumference at 10k vertices on a sphere).
 *   GEODESIC_HEAT      the heat method of Crane, Weischedel and Wardetzky (geodesic_heat.h): two sparse
 *                      Cholesky factorisations (CHOLMOD) made at the first heat query and kept, then two
 *                      solves a query. Smooth, less accurate than fast marching near the sources; without
 *                      slowness or labels.
 * Dijkstra and fast marching are O(n log n) with a binary heap; the adjacency and the splits are made once per mesh by
 * geodesic_new, and a march writes only its output arrays, so one geodesic_t serves many queries (not from
 * two threads at once: a march uses the scratch arrays of g).
 *
 * Slowness. A query may give each vertex a slowness s > 0 (time per unit length, 1 by default): the march
 * then computes arrival times of the eikonal |grad T| = s, a path crossing slow vertices costing more. The
 * watershed makes concave vertices slow so that fronts meet there. Fast marching uses the slowness of the
 * corner being updated, Dijkstra the mean of an edge's two ends.
 *
 * Labels. With source labels, every vertex also receives the label of the source whose front reached it
 * first (in a triangle update, the label of the frozen corner nearer in time). */
#ifndef BONELAB_GEODESIC_H
#define BONELAB_GEODESIC_H

#include <stdint.h>

#include "mesh.h"
#include "mesh_adjacency.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum geodesic_method { GEODESIC_DIJKSTRA, GEODESIC_FMM, GEODESIC_HEAT } geodesic_method_t;

typedef struct geodesic geodesic_t;

/* The marching structure of m: its adjacency and the splits of its obtuse corners. m is not owned, and
 * must outlive g unchanged. NULL, with a message, when out of memory or m has no faces. */
geodesic_t *geodesic_new(const mesh_t *m, char err[BL_ERRLEN]);
void geodesic_free(geodesic_t *g); /* accepts NULL */
const mesh_adjacency_t *geodesic_adjacency(const geodesic_t *g);
const mesh_t *geodesic_mesh(const geodesic_t *g);
/* How many obtuse corners have a split, and how many found no vertex in their wedge (a border, or more
 * unfoldings than GEODESIC_MAX_UNFOLD): those update from their own triangle. */
void geodesic_splits(const geodesic_t *g, size_t *split, size_t *unsplit);
#define GEODESIC_MAX_UNFOLD 24

typedef struct geodesic_query {
  geodesic_method_t method;
  const uint32_t *sources;      /* nsources 0-based vertex indices (repeats allowed); their distance is 0 */
  size_t nsources;
  const int32_t *source_labels; /* nsources labels, or NULL (then no labels are written) */
  const double *slowness;       /* nvertices finite values > 0, or NULL for 1 everywhere */
  double limit;                 /* vertices farther than this are left INFINITY (0 or INFINITY: no limit) */
} geodesic_query_t;

/* Marches the query over g's mesh. dist receives nvertices distances (INFINITY where unreached: another
 * component, or beyond the limit); labels, when the query has source labels and labels is not NULL,
 * nvertices labels (meaningless where unreached). Returns 0, or -1 with a message for no sources, a source out
 * of range, a slowness that is not finite and positive, slowness or labels with the heat method, or a heat
 * method's system that cannot be factored. */
int geodesic_march(geodesic_t *g, const geodesic_query_t *q, double *dist, int32_t *labels, char err[BL_ERRLEN]);

/* Distances from nsources sources over m, by method, without keeping the structure: geodesic_new,
 * geodesic_march, geodesic_free. */
int geodesic_distance(const mesh_t *m, geodesic_method_t method, const uint32_t *sources, size_t nsources,
                      double *dist, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
