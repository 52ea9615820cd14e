/* radix_sort: linear-time sorting of 64-bit keys (LSD, four passes of 16 bits), carrying 32-bit indices
 * along: the percentiles of many distances (stats.c) and the Morton order of query points (closest.c). */
#ifndef BONELAB_RADIX_SORT_H
#define BONELAB_RADIX_SORT_H

#include <stddef.h>
#include <stdint.h>

/* Sorts key[0..n) ascending, in place, carrying idx[0..n) (may be NULL) along. Returns 0, or -1 when out
 * of memory (the arrays are then unchanged). */
int radix_sort_u64(uint64_t *key, uint32_t *idx, size_t n);

#endif
