/* hausdorff: the deviation between two surfaces, one-sided and symmetric, with per-region results.
 *
 * For every sample point of a (its vertices, or area-uniform points of its surface) the forward side finds
 * the exact closest point of the surface of b (point to triangle, over the index of closest.h; or the
 * nearest vertex in HD_MODE_VERTEX, the first paper's definition); the backward side does the same from b
 * to a. Statistics follow stats.h: a side's statistics are over its samples; the symmetric statistics are
 * over the union of both sides' samples with their weights, so that
 *   max  = max(forward max, backward max)                    (the Hausdorff distance)
 *   mean = (sum_a w d + sum_b w d) / (sum_a w + sum_b w),     rms alike,
 *   percentile q = the inverse weighted empirical distribution function of the union.
 * Unit weights, or with `weighted` the vertex areas (surface_vertex_areas): then the mean is an area
 * integral over both surfaces.
 *
 * Signed distances (`signed_distance`): positive outside b, negative inside, as closest_sign decides; the
 * statistics above are then of the absolute values, and the signed extremes and signed mean are kept apart.
 *
 * Regions (labels_a, labels_b: one integer label per vertex of each mesh): for each label L, region L's
 * forward side measures the samples of a labelled L against the part of b labelled L (the faces with at
 * least one vertex labelled L; in vertex mode the vertices labelled L), and the backward side alike, as the
 * second paper's H_i "between the points of the i-th region of the two models". A surface sample takes the
 * label of the nearest corner of its face (largest barycentric coordinate). Instead of the two arrays,
 * `label_set` names a label set that both meshes have (mesh.h): its values are the labels, and its names
 * of values name the regions (r->region_names). */
#ifndef BONELAB_HAUSDORFF_H
#define BONELAB_HAUSDORFF_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"
#include "stats.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hd_sampling { HD_SAMPLE_VERTICES = 0, HD_SAMPLE_SURFACE = 1 } hd_sampling_t;
typedef enum hd_mode { HD_MODE_SURFACE = 0, HD_MODE_VERTEX = 1 } hd_mode_t;
typedef enum hd_which { HD_SYMMETRIC = 0, HD_FORWARD = 1, HD_BACKWARD = 2 } hd_which_t;

typedef struct hd_options {
  int symmetric;           /* both directions (default 1) */
  hd_sampling_t sampling;  /* default HD_SAMPLE_VERTICES */
  size_t samples;          /* surface sampling: points per mesh; 0: from density, or the vertex count */
  double density;          /* surface sampling: points per unit area (used when samples == 0 and > 0) */
  uint64_t seed;           /* surface sampling: a is sampled from seed, b from seed + 1 (default 1) */
  int weighted;            /* vertex sampling: weight samples by vertex area (default 0) */
  int signed_distance;     /* default 0 */
  hd_mode_t mode;          /* default HD_MODE_SURFACE */
  const int64_t *labels_a; /* nvertices of a, or NULL; given with labels_b */
  const int64_t *labels_b;
  const char *label_set;   /* or the name of a label set of a and of b (not with labels_a, labels_b) */
} hd_options_t;

typedef struct hd_side {
  size_t n;                    /* samples */
  double *values;              /* n distances, signed with signed_distance; vertex sampling: vertex order */
  double *weights;             /* n weights, or NULL when all are 1 */
  stats_summary_t summary;     /* of |values| */
  stats_summary_t signed_summary; /* of values (min < 0 inside); equal to summary when unsigned */
  double argmax_from[3];       /* the sample point with the largest distance */
  double argmax_to[3];         /* its closest point on the other surface */
  uint32_t argmax_face;        /* the face of the other mesh it lies on (vertex mode: the vertex) */
  stats_sorted_t *sorted;      /* made by the first percentile */
} hd_side_t;

typedef struct hd_result {
  int symmetric, signed_distance;
  hd_side_t forward, backward; /* backward.n == 0 when not symmetric */
  stats_summary_t summary, signed_summary; /* of the union of both sides */
  stats_sorted_t *sorted;      /* of the union, made by the first percentile */
  size_t nregions;
  int64_t *region_labels;      /* ascending */
  char **region_names;         /* nregions names from the label set (NULL where it names none), or NULL */
  struct hd_result **regions;  /* nregions results without regions of their own */
  double seconds;              /* wall time of hd_compute, index builds included */
} hd_result_t;

void hd_options_init(hd_options_t *o);

/* Computes the deviation of a from b. The meshes are not changed, except that they receive their
 * closest-point index (closest.h), reused by later calls. NULL on failure with a message that names the
 * mesh ("a" or "b"): no vertices, no faces, a non-finite coordinate, no area to sample or weight by, a
 * region present in one mesh but not the other, no label set of that name, a label named differently in
 * the two label sets or two labels named alike, out of memory. */
hd_result_t *hd_compute(mesh_t *a, mesh_t *b, const hd_options_t *o, char err[BL_ERRLEN]);
void hd_result_free(hd_result_t *r);

/* The statistics of one side, or of both (HD_SYMMETRIC); NULL for HD_BACKWARD of a one-sided result. */
const stats_summary_t *hd_summary(const hd_result_t *r, hd_which_t which, int signed_values);
/* Percentile q (0..100) of |values|, as stats.h defines it; sorts on first use (hence not const).
 * Returns 0, or -1 when out of memory. */
int hd_percentile(hd_result_t *r, hd_which_t which, double q, double *out, char err[BL_ERRLEN]);
/* Histogram of |values| (weighted by the sample weights) over [lo, hi] in nbins bins. */
void hd_histogram(const hd_result_t *r, hd_which_t which, double lo, double hi, size_t nbins,
                  double *counts);
/* The second paper's weighted total: sum over i of weights[i] times the symmetric max of region labels[i].
 * Fails when a label is not a region of r. */
int hd_weighted_total(const hd_result_t *r, const int64_t *labels, const double *weights, size_t n,
                      double *total, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
