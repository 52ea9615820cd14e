/* test_stats: weighted summaries by their definitions (mean, RMS, max and argmax over concatenated
 * segments, absolute values), the merge of two summaries, weighted percentiles (the inverse of the
 * weighted distribution function; zero weights count for the max only), histograms, and empty samples. */
#include <math.h>
#include <stdlib.h>

#include "stats.h"
#include "test.h"

static void summaryFollowsTheWeightedDefinitions(void) {
  const double v[3] = {-3, 1, 2}, w[3] = {1, 2, 1};
  stats_segment_t seg = {v, w, 3};
  stats_summary_t s;
  stats_summarize(&seg, 1, 1, &s); /* of |v| */
  CHECK(s.n == 3 && s.max == 3 && s.argmax == 0 && s.min == 1);
  CHECK_NEAR(s.sum_w, 4, 0);
  CHECK_NEAR(s.mean, (3 + 2 + 2) / 4.0, 1e-15);
  CHECK_NEAR(s.rms, sqrt((9 + 2 + 4) / 4.0), 1e-15);
  stats_summarize(&seg, 1, 0, &s); /* signed */
  CHECK(s.max == 2 && s.argmax == 2 && s.min == -3);
  CHECK_NEAR(s.mean, (-3 + 2 + 2) / 4.0, 1e-15);
}

/* Segments are one sample: argmax counts through them; a merge of two summaries is the union's. */
static void segmentsAndMergesAreTheUnion(void) {
  const double a[2] = {1, 4}, b[3] = {2, 7, 7};
  stats_segment_t segs[2] = {{a, NULL, 2}, {b, NULL, 3}};
  stats_summary_t all, sa, sb, merged;
  stats_summarize(segs, 2, 0, &all);
  CHECK(all.n == 5 && all.max == 7 && all.argmax == 3); /* the first 7, in the second segment */
  CHECK_NEAR(all.mean, 21 / 5.0, 1e-15);
  stats_summarize(&segs[0], 1, 0, &sa);
  stats_summarize(&segs[1], 1, 0, &sb);
  stats_merge(&sa, &sb, &merged);
  CHECK(merged.n == all.n && merged.max == all.max && merged.argmax == all.argmax && merged.min == all.min);
  CHECK_NEAR(merged.mean, all.mean, 1e-15);
  CHECK_NEAR(merged.rms, all.rms, 1e-15);
  stats_merge(&sb, &sa, &merged);
  CHECK(merged.argmax == 1); /* b's values first now */
}

/* Percentiles invert the weighted distribution: 1 (weight 1), 2 (weight 3), 3 (weight 0), 4 (weight 1)
 * over a total of 5: up to 20% is 1, up to 80% is 2, beyond it 4; the weightless 3 is never a
 * percentile, but it is still the second largest value. */
static void percentilesInvertTheWeightedDistribution(void) {
  const double v[4] = {4, 3, 2, 1}, w[4] = {1, 0, 3, 1};
  stats_segment_t seg = {v, w, 4};
  stats_sorted_t *s = stats_sort(&seg, 1, 0);
  CHECK(s != NULL);
  CHECK(stats_percentile(s, 0) == 1);
  CHECK(stats_percentile(s, 20) == 1);
  CHECK(stats_percentile(s, 20.5) == 2);
  CHECK(stats_percentile(s, 80) == 2);
  CHECK(stats_percentile(s, 80.5) == 4);
  CHECK(stats_percentile(s, 100) == 4);
  stats_sorted_free(s);
  const double neg[3] = {-5, 1, -2};
  stats_segment_t ns = {neg, NULL, 3};
  s = stats_sort(&ns, 1, 1); /* of |v|: 1, 2, 5 */
  CHECK(stats_percentile(s, 50) == 2 && stats_percentile(s, 100) == 5);
  stats_sorted_free(s);
  s = stats_sort(&ns, 1, 0); /* signed: -5, -2, 1 */
  CHECK(stats_percentile(s, 0) == -5 && stats_percentile(s, 100) == 1);
  stats_sorted_free(s);
}

/* No value, or no weight: no mean, RMS or percentile, an empty range. */
static void emptyAndWeightlessSamplesHaveNoStatistics(void) {
  stats_segment_t none = {NULL, NULL, 0};
  stats_summary_t s;
  stats_summarize(&none, 1, 0, &s);
  CHECK(s.n == 0 && isinf(s.max) && s.max < 0 && isinf(s.min) && s.min > 0);
  CHECK(isnan(s.mean) && isnan(s.rms));
  stats_sorted_t *sorted = stats_sort(&none, 1, 0);
  CHECK(sorted != NULL && isnan(stats_percentile(sorted, 50)));
  stats_sorted_free(sorted);
  const double v[2] = {3, 8}, w[2] = {0, 0};
  stats_segment_t weightless = {v, w, 2};
  stats_summarize(&weightless, 1, 0, &s);
  CHECK(s.max == 8 && isnan(s.mean)); /* zero weights count for the max */
  sorted = stats_sort(&weightless, 1, 0);
  CHECK(isnan(stats_percentile(sorted, 50)));
  stats_sorted_free(sorted);
}

/* Bins of equal width over [lo, hi]: hi falls in the last bin, values outside in none, weights are summed. */
static void histogramBinsWeightsOverItsRange(void) {
  const double v[7] = {0, 0.5, 1, 1.99, 2, -0.1, 2.1}, w[7] = {1, 2, 3, 4, 5, 6, 7};
  stats_segment_t seg = {v, w, 7};
  double counts[2] = {-1, -1};
  stats_histogram(&seg, 1, 0, 0, 2, 2, counts);
  CHECK(counts[0] == 3 && counts[1] == 12); /* [0, 1): 0 and 0.5; [1, 2]: 1, 1.99 and 2 */
  stats_histogram(&seg, 1, 1, 0, 2, 2, counts); /* |-0.1| joins the first bin */
  CHECK(counts[0] == 9 && counts[1] == 12);
  double one[1];
  stats_histogram(&seg, 1, 0, 0, 2, 1, one);
  CHECK(one[0] == 15);
}

static void statistics_follow_their_definitions(void) {
  double v[100], w[100];
  for (int i = 0; i < 100; i++) v[i] = 100 - i, w[i] = 1;
  stats_segment_t seg = {v, NULL, 100};
  stats_sorted_t *s = stats_sort(&seg, 1, 0);
  CHECK(stats_percentile(s, 95) == 95 && stats_percentile(s, 0) == 1 && stats_percentile(s, 100) == 100);
  CHECK(stats_percentile(s, 50) == 50 && stats_percentile(s, 50.5) == 51);
  stats_sorted_free(s);
  w[0] = 100; /* the value 100 now carries just over half the weight */
  stats_segment_t ws = {v, w, 100};
  s = stats_sort(&ws, 1, 0);
  CHECK(stats_percentile(s, 50) == 100 && stats_percentile(s, 49.7) == 99); /* 99 of 199 below 100 */
  stats_sorted_free(s);
  stats_summary_t sum;
  stats_summarize(&seg, 1, 0, &sum);
  CHECK_NEAR(sum.mean, 50.5, 1e-12);
  CHECK_NEAR(sum.rms, sqrt(338350.0 / 100), 1e-12);
  CHECK(sum.max == 100 && sum.argmax == 0);
  double counts[4];
  stats_histogram(&seg, 1, 0, 0, 100, 4, counts);
  CHECK(counts[0] == 24 && counts[1] == 25 && counts[2] == 25 && counts[3] == 26); /* [0,25) ... [75,100] */
}

int main(void) {
  RUN(summaryFollowsTheWeightedDefinitions);
  RUN(segmentsAndMergesAreTheUnion);
  RUN(percentilesInvertTheWeightedDistribution);
  RUN(emptyAndWeightlessSamplesHaveNoStatistics);
  RUN(histogramBinsWeightsOverItsRange);
  RUN(statistics_follow_their_definitions);
  return TEST_SUMMARY();
}
