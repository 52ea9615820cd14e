/* stats: weighted summary statistics of samples of values. See stats.h. */
#include "stats.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "radix_sort.h"

struct stats_sorted {
  size_t n;
  double *values;   /* ascending, samples of weight 0 dropped */
  double *cumw;     /* cumulative weights, cumw[n - 1] = total */
};

static inline double get(const stats_segment_t *s, size_t i, int absolute) {
  return absolute ? fabs(s->values[i]) : s->values[i];
}

void stats_summarize(const stats_segment_t *seg, size_t nseg, int absolute, stats_summary_t *s) {
  *s = (stats_summary_t){.max = -INFINITY, .min = INFINITY};
  size_t base = 0;
  for (size_t k = 0; k < nseg; k++) {
    for (size_t i = 0; i < seg[k].n; i++) {
      double v = get(&seg[k], i, absolute), w = seg[k].weights ? seg[k].weights[i] : 1;
      if (v > s->max) { s->max = v; s->argmax = base + i; }
      if (v < s->min) s->min = v;
      s->sum_w += w;
      s->sum_wv += w * v;
      s->sum_wv2 += w * v * v;
    }
    base += seg[k].n;
  }
  s->n = base;
  s->mean = s->sum_w > 0 ? s->sum_wv / s->sum_w : NAN;
  s->rms = s->sum_w > 0 ? sqrt(s->sum_wv2 / s->sum_w) : NAN;
}

void stats_merge(const stats_summary_t *a, const stats_summary_t *b, stats_summary_t *out) {
  stats_summary_t s = *a;
  if (b->max > a->max) { s.max = b->max; s.argmax = a->n + b->argmax; }
  if (b->min < a->min) s.min = b->min;
  s.n = a->n + b->n;
  s.sum_w = a->sum_w + b->sum_w;
  s.sum_wv = a->sum_wv + b->sum_wv;
  s.sum_wv2 = a->sum_wv2 + b->sum_wv2;
  s.mean = s.sum_w > 0 ? s.sum_wv / s.sum_w : NAN;
  s.rms = s.sum_w > 0 ? sqrt(s.sum_wv2 / s.sum_w) : NAN;
  *out = s;
}

/* Doubles as unsigned keys in the same order (the sign bit flipped for positives, every bit for
 * negatives), so that a radix sort orders them: 4 passes of 16 bits, linear in n. */
static inline uint64_t key_of(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u >> 63 ? ~u : u | 0x8000000000000000ull;
}

static inline double double_of(uint64_t u) {
  u = u >> 63 ? u & 0x7fffffffffffffffull : ~u;
  double x;
  memcpy(&x, &u, sizeof x);
  return x;
}


stats_sorted_t *stats_sort(const stats_segment_t *seg, size_t nseg, int absolute) {
  size_t n = 0;
  int weighted = 0;
  for (size_t k = 0; k < nseg; k++) {
    n += seg[k].n;
    if (seg[k].weights) weighted = 1;
  }
  stats_sorted_t *s = calloc(1, sizeof *s);
  uint64_t *key = malloc((n ? n : 1) * sizeof *key);
  uint32_t *idx = weighted && n <= UINT32_MAX ? malloc((n ? n : 1) * sizeof *idx) : NULL;
  double *w = weighted ? malloc((n ? n : 1) * sizeof *w) : NULL;
  if (s) {
    s->values = malloc((n ? n : 1) * sizeof(double));
    s->cumw = malloc((n ? n : 1) * sizeof(double));
  }
  if (!s || !key || (weighted && (!idx || !w)) || !s->values || !s->cumw) {
    free(key);
    free(idx);
    free(w);
    stats_sorted_free(s);
    return NULL;
  }
  size_t m = 0; /* samples of weight 0 count for no percentile */
  for (size_t k = 0; k < nseg; k++)
    for (size_t i = 0; i < seg[k].n; i++) {
      double wi = seg[k].weights ? seg[k].weights[i] : 1;
      if (!(wi > 0)) continue;
      if (weighted) {
        w[m] = wi;
        idx[m] = (uint32_t)m;
      }
      key[m++] = key_of(get(&seg[k], i, absolute));
    }
  if (radix_sort_u64(key, idx, m) != 0) {
    free(key);
    free(idx);
    free(w);
    stats_sorted_free(s);
    return NULL;
  }
  double c = 0;
  for (size_t i = 0; i < m; i++) {
    s->values[i] = double_of(key[i]);
    s->cumw[i] = weighted ? (c += w[idx[i]]) : (double)(i + 1);
  }
  s->n = m;
  free(key);
  free(idx);
  free(w);
  return s;
}

void stats_sorted_free(stats_sorted_t *s) {
  if (!s) return;
  free(s->values);
  free(s->cumw);
  free(s);
}

double stats_percentile(const stats_sorted_t *s, double q) {
  if (s->n == 0 || !(s->cumw[s->n - 1] > 0)) return NAN;
  if (q <= 0) return s->values[0];
  if (q >= 100) return s->values[s->n - 1];
  double target = q * s->cumw[s->n - 1] / 100;
  size_t lo = 0, hi = s->n - 1; /* the first k with cumw[k] >= target */
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (s->cumw[mid] >= target) hi = mid;
    else lo = mid + 1;
  }
  return s->values[lo];
}

void stats_histogram(const stats_segment_t *seg, size_t nseg, int absolute, double lo, double hi,
                     size_t nbins, double *counts) {
  for (size_t b = 0; b < nbins; b++) counts[b] = 0;
  double width = (hi - lo) / (double)nbins;
  for (size_t k = 0; k < nseg; k++)
    for (size_t i = 0; i < seg[k].n; i++) {
      double v = get(&seg[k], i, absolute);
      if (!(v >= lo && v <= hi)) continue;
      size_t b = (size_t)((v - lo) / width);
      if (b >= nbins) b = nbins - 1;
      counts[b] += seg[k].weights ? seg[k].weights[i] : 1;
    }
}
