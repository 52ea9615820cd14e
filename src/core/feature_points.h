/* feature_points: the second paper's three kinds of feature points ("Feature points extraction and mesh
 * segmentation") and the local depth they are filtered by.
 *
 * Local depth (the paper's, after its reference 18: "the largest height difference between a given vertex
 * and its neighbour vertices"). The height of a neighbour u of v is n . (u - v) along v's outward normal n;
 * (the vertex normal, reversed on a closed mesh of negative volume: an inward-oriented scan);
 * the local depth of v is the height of largest magnitude, with its sign: negative where every neighbour
 * lies below the tangent plane (convex: a tip, a ridge), positive where they lie above it (concave: a
 * groove, the crease between two parts). Scanner noise makes the heights over the 1-ring meaningless on a
 * dense mesh, so the neighbours are the vertices within `radius` of v (reached through vertices within it,
 * so that the far wall of a thin part is not), n is the mean of their area-weighted vertex normals, and the
 * values are then averaged `smooth` times over each 1-ring. Depth is a length (mm): a sphere of radius R
 * has depth -radius^2 / (2 R) everywhere.
 *
 * Feature points.
 *   centre    the vertex nearest the mean of the vertices.
 *   salient   local maxima of the geodesic distance from the centre: vertices whose distance is the largest
 *             within salient_radius of them, filtered by negative local depth (below -salient_depth); by
 *             decreasing distance. (The paper's sum of distances to all points, replaced as the paper does by
 *             the distance to the centre.)
 *   boundary  vertices of local depth above boundary_depth (concave), ascending: where regions meet.
 * The geodesic distance is fast marching by default (geodesic.h); the paper's Dijkstra on request. */
#ifndef BONELAB_FEATURE_POINTS_H
#define BONELAB_FEATURE_POINTS_H

#include "geodesic.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct feature_options {
  double radius;           /* of the local depth's neighbourhood (mm); 0: feature_default_radius */
  int smooth;              /* 1-ring averaging passes of the depth (0 or more) */
  double salient_radius;   /* (mm); 0: 5% of the bounding box's diagonal */
  double salient_depth;    /* salient points have depth < -salient_depth (mm, >= 0) */
  double boundary_depth;   /* boundary points have depth > boundary_depth (mm); 0: radius / 10 */
  geodesic_method_t method; /* of the distance from the centre */
} feature_options_t;

void feature_options_defaults(feature_options_t *o); /* 0 (automatic) radii, 2 passes, depth 0, fast marching */

/* 1% of the bounding box's diagonal, and at least twice the mean edge length (so that a coarse mesh still
 * has neighbours beyond its 1-ring). */
double feature_default_radius(const mesh_t *m);

/* depth: nvertices values (mm), as defined above; adj is m's (mesh_adjacency.h). Runs on every core.
 * Returns 0, or -1 with a message for a radius that is not finite and positive, or out of memory. */
int feature_local_depth(const mesh_t *m, const mesh_adjacency_t *adj, double radius, int smooth, double *depth,
                        char err[BL_ERRLEN]);

typedef struct features {
  uint32_t centre;
  size_t nsalient, nboundary;
  uint32_t *salient;   /* nsalient vertex indices, owned */
  uint32_t *boundary;  /* nboundary, owned */
  double *depth;       /* nvertices, owned */
  double *distance;    /* nvertices geodesic distances from the centre (INFINITY off its component), owned */
  double radius, salient_radius, boundary_depth; /* as used (the automatic ones resolved) */
} features_t;

/* The feature points of g's mesh (geodesic.h). 0, or -1 with a message (bad options, out of memory); out is
 * then empty. Free with features_free, which accepts an empty or zeroed out. */
int feature_points(geodesic_t *g, const feature_options_t *o, features_t *out, char err[BL_ERRLEN]);
void features_free(features_t *f);

/* The vertices within radius of v (through vertices within it), v first: writes their count and indices to
 * ball (room for nvertices). stamp (nvertices values, kept between calls) and *tick mark the visited ones:
 * start with stamp zeroed and *tick 0. The walk behind local depth, salient points and the markers of
 * femur_segment.h. */
size_t feature_ball(const mesh_t *m, const mesh_adjacency_t *adj, uint32_t v, double radius, uint32_t *stamp,
                    uint32_t *tick, uint32_t *ball);

#ifdef __cplusplus
}
#endif
#endif
