/* closest: exact closest-point queries on a triangle mesh, over a BVH built by Embree 3.
 *
 * Embree's BVH builder (rtcBuildBVH, its Morton-code builder: the fastest to build, as a Hausdorff distance
 * uses an index once) makes a 4-wide BVH of our own nodes, one face (or vertex, for nearest-vertex queries)
 * per leaf, with float boxes rounded outward from the double vertices, so that the culling never drops a
 * primitive that double arithmetic would find closer. The traversal is ours: nearest child first, four
 * boxes per SSE test, pruned by the best distance so far (started from a neighbouring query's answer in
 * batches). The distance itself is computed in double precision by an exact point-to-triangle routine
 * (Voronoi regions of the triangle: 3 vertex, 3 edge and 1 face region), so a query gives the same answer
 * as a brute-force loop over every face, to rounding.
 *
 * The nodes live in one block of memory per tree, mapped with transparent huge pages when it is large
 * (2 MB or more), and the builder's threads take runs of nodes from it; on a virtual machine, where each
 * fresh 4 kB page costs a fault, this made a first build of 320k faces three times as fast (105 ms to
 * 31-48 ms on the machine of scripts/bench) and a later one twice (57-63 ms to 21-27 ms).
 *
 * The index is attached to the mesh (mesh->index) and reused while the mesh is unchanged
 * (index_version == version); closest_index_get rebuilds it after any change. Batch queries use OpenMP over
 * the available cores; a built index is read-only, so single queries from several threads are safe too. */
#ifndef BONELAB_CLOSEST_H
#define BONELAB_CLOSEST_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct closest_index closest_index_t;

/* Which feature of the face the closest point lies on. */
typedef enum closest_feature {
  CLOSEST_FACE = 0,     /* the interior of the face */
  CLOSEST_EDGE = 1,     /* edge `local` of the face: from corner local to corner (local + 1) % 3 */
  CLOSEST_VERTEX = 2,   /* corner `local` of the face */
} closest_feature_t;

typedef struct closest_hit {
  double distance;      /* Euclidean distance from the query point to point; signed by closest_sign */
  double point[3];      /* the closest point of the surface */
  double bary[3];       /* its barycentric coordinates in face `face` (weights of corners 0, 1, 2) */
  uint32_t face;        /* 0-based face index; for nearest-vertex queries, the vertex index */
  uint8_t feature;      /* closest_feature_t */
  uint8_t local;        /* corner or edge number within the face, see closest_feature_t */
} closest_hit_t;

/* What an index can answer. CLOSEST_FACES: the closest point on the surface (needs faces);
 * CLOSEST_VERTICES: the nearest vertex (needs vertices); CLOSEST_SIGNS: the signs of closest_sign (the
 * angle-weighted pseudo-normals of faces, edges and vertices; implies CLOSEST_FACES). */
enum { CLOSEST_FACES = 1, CLOSEST_VERTICES = 2, CLOSEST_SIGNS = 4 };

/* Returns the index of m for the given capabilities (an OR of the flags above), building what is missing
 * or stale. The index is owned by m (freed with it, or when it changes). Returns NULL on failure, with a
 * message in err: a mesh without faces (or vertices) for the capability asked, non-finite coordinates, out
 * of memory, an Embree error. Not thread-safe: call it before starting threads that query. */
closest_index_t *closest_index_get(mesh_t *m, unsigned what, char err[BL_ERRLEN]);

/* The closest point of the surface to p. The index must have CLOSEST_FACES. */
void closest_point(const closest_index_t *ix, const double p[3], closest_hit_t *hit);
/* The nearest vertex to p (hit->face is its index, hit->point its position, feature CLOSEST_VERTEX).
 * The index must have CLOSEST_VERTICES. */
void closest_vertex(const closest_index_t *ix, const double p[3], closest_hit_t *hit);

/* Batch queries: points is n by 3, hits receives n results. `vertex` selects nearest-vertex queries.
 * Runs in parallel (OpenMP), in Morton order of the points, so that each query starts from the radius of
 * its neighbour's answer. */
void closest_batch(const closest_index_t *ix, const double *points, size_t n, int vertex,
                   closest_hit_t *hits);

/* The distances alone: distances receives n values, negative inside with `sign` (closest_sign; the index
 * must have CLOSEST_SIGNS). Same order and parallelism as closest_batch, without the memory of the hits. */
void closest_distances(const closest_index_t *ix, const double *points, size_t n, int vertex, int sign,
                       double *distances);

/* Sign of p relative to the surface at its closest point hit (from closest_point): +1 outside, -1 inside,
 * 0 on the surface. Inside is decided by the dot product of p - hit->point with the angle-weighted
 * pseudo-normal of the closest feature (face normal, sum of the two face normals at an edge, angle-weighted
 * sum at a vertex; Baerentzen and Aanaes 2005), exact for a closed, consistently oriented, manifold mesh.
 * The index must have CLOSEST_SIGNS. */
int closest_sign(const closest_index_t *ix, const double p[3], const closest_hit_t *hit);

/* The exact closest point to p on the triangle (a, b, c), degenerate triangles included. Fills
 * point, bary, feature, local and distance (not face). */
void closest_on_triangle(const double p[3], const double a[3], const double b[3], const double c[3],
                         closest_hit_t *hit);

void closest_index_free(void *index);

#ifdef __cplusplus
}
#endif
#endif
