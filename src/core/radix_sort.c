/* radix_sort: LSD radix sort of 64-bit keys with indices; see radix_sort.h. */
#include "radix_sort.h"

#include <stdlib.h>
#include <string.h>

int radix_sort_u64(uint64_t *key, uint32_t *idx, size_t n) {
  uint64_t *tk = malloc((n ? n : 1) * sizeof *tk);
  uint32_t *ti = idx ? malloc((n ? n : 1) * sizeof *ti) : NULL;
  size_t *count = malloc(65536 * sizeof *count);
  if (!tk || (idx && !ti) || !count) {
    free(tk);
    free(ti);
    free(count);
    return -1;
  }
  for (int shift = 0; shift < 64; shift += 16) {
    memset(count, 0, 65536 * sizeof *count);
    for (size_t i = 0; i < n; i++) count[(key[i] >> shift) & 0xffff]++;
    size_t sum = 0;
    for (size_t b = 0; b < 65536; b++) {
      size_t c = count[b];
      count[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; i++) {
      size_t d = count[(key[i] >> shift) & 0xffff]++;
      tk[d] = key[i];
      if (idx) ti[d] = idx[i];
    }
    uint64_t *sk = key; key = tk; tk = sk;
    uint32_t *si = idx; idx = ti; ti = si;
  }
  /* an even number of passes: the result is back in the caller's arrays */
  free(tk);
  free(ti);
  free(count);
  return 0;
}
