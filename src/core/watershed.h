/* watershed: marker-controlled region growing on a surface, the second paper's "marker-controlled fast
 * marching watershed" (its references 19 and 20): fronts start from every marker at once, each carrying its
 * marker's label, and every vertex takes the label of the front that reaches it first. The fronts march by
 * fast marching (geodesic.h) with a slowness that grows with the local depth (feature_points.h) above the
 * boundary depth, so they slow down at concave lines (the paper's boundary points) and meet there instead of
 * half-way between the markers: slowness 1 + barrier * max(0, depth / boundary_depth - 1)... written out:
 *   s(v) = 1                                                   where depth(v) <= boundary_depth,
 *   s(v) = 1 + barrier * (depth(v) - boundary_depth) / boundary_depth   above it.
 * With barrier 0 (or no depth) the regions are the geodesic Voronoi cells of the markers.
 *
 * Afterwards each region is made connected: a piece of a region that holds none of its markers (fronts can
 * cut one off where three meet) goes to the neighbouring region with which it shares the most edges. */
#ifndef BONELAB_WATERSHED_H
#define BONELAB_WATERSHED_H

#include <stdint.h>

#include "geodesic.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct watershed_options {
  const double *depth;      /* nvertices local depths (mm), or NULL: no barriers */
  double boundary_depth;    /* (mm, > 0 when depth is given) */
  double barrier;           /* >= 0: how much slower a front crosses concave vertices (default 20) */
  geodesic_method_t method; /* default fast marching */
} watershed_options_t;

void watershed_options_defaults(watershed_options_t *o);

/* Grows the regions of nmarkers marker vertices with labels marker_labels (any int32 values, markers of one
 * label forming one region; a vertex given twice keeps the smaller label) over g's mesh. labels receives
 * nvertices labels; a vertex that no front reaches (on a component without markers) gets `unreached`.
 * arrival, when not NULL, receives the arrival times. Returns 0, or -1 with a message: no markers, a marker
 * out of range, bad options, out of memory. */
int watershed(geodesic_t *g, const uint32_t *markers, const int32_t *marker_labels, size_t nmarkers,
              const watershed_options_t *o, int32_t unreached, int32_t *labels, double *arrival,
              char err[BL_ERRLEN]);

/* Makes every region of labels connected as above; the pieces without a marker of their own label move.
 * Returns the number of vertices moved, or -1 when out of memory. */
long watershed_connect(const mesh_adjacency_t *adj, const uint32_t *markers, const int32_t *marker_labels,
                       size_t nmarkers, int32_t *labels);

#ifdef __cplusplus
}
#endif
#endif
