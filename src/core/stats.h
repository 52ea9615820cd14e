/* stats: weighted summary statistics of samples of values (deviations): max, mean, RMS, percentiles,
 * histograms. A sample is one or more segments of (value, weight) pairs; a NULL weight array means every
 * weight is 1. Statistics are taken of the absolute values when `absolute` is set (signed deviations).
 *
 * Definitions (the man page repeats them):
 *   mean = sum(w v) / sum(w), rms = sqrt(sum(w v^2) / sum(w)), max = the largest value (weights ignored);
 *   percentile q (0..100) = the smallest value v_k, in ascending order, whose cumulative weight
 *   w_1 + ... + w_k reaches q/100 of the total weight: the inverse of the weighted empirical distribution
 *   function (for unit weights, the "nearest rank" percentile; q = 0 gives the minimum, q = 100 the max).
 *   Samples of weight 0 count for no statistic but max. */
#ifndef BONELAB_STATS_H
#define BONELAB_STATS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct stats_segment {
  const double *values;   /* n values */
  const double *weights;  /* n weights >= 0, or NULL for all 1 */
  size_t n;
} stats_segment_t;

typedef struct stats_summary {
  size_t n;             /* number of values */
  size_t argmax;        /* index of the (first) largest value over the concatenated segments */
  double max, min;      /* of the (absolute) values; -inf and inf when n == 0 */
  double sum_w, sum_wv, sum_wv2;
  double mean, rms;     /* NaN when sum_w == 0 */
} stats_summary_t;

/* Summary of the concatenation of nseg segments. */
void stats_summarize(const stats_segment_t *seg, size_t nseg, int absolute, stats_summary_t *s);
/* Merges the sums of two summaries (the summary of the union; argmax counts a's values first). */
void stats_merge(const stats_summary_t *a, const stats_summary_t *b, stats_summary_t *out);

/* A sorted copy of a sample, for percentiles. */
typedef struct stats_sorted stats_sorted_t;
/* NULL when out of memory. */
stats_sorted_t *stats_sort(const stats_segment_t *seg, size_t nseg, int absolute);
void stats_sorted_free(stats_sorted_t *s);
/* q in [0, 100]; NaN for a sample of no weight. */
double stats_percentile(const stats_sorted_t *s, double q);

/* Weighted histogram of nbins equal bins over [lo, hi] (a value equal to hi falls in the last bin;
 * values outside are not counted). counts receives nbins sums of weights. lo < hi, nbins >= 1. */
void stats_histogram(const stats_segment_t *seg, size_t nseg, int absolute, double lo, double hi,
                     size_t nbins, double *counts);

#ifdef __cplusplus
}
#endif
#endif
