/* arena: scratch memory that a function takes in many pieces and gives back at once, after meshoptimizer's
 * meshopt_Allocator. Every array of the function comes from one arena, one test says whether any of them
 * failed, and the function's one way out frees them all:
 *
 *   arena_t a = ARENA_INIT;
 *   double *x = arena_alloc(&a, n, sizeof *x), *y = arena_alloc(&a, 3 * n, sizeof *y);
 *   if (a.failed) goto done;   // one test for every allocation above
 *   ...
 * done:
 *   arena_free(&a);            // every piece; the arena is empty and usable again
 *
 * Each piece is its own malloc block (so AddressSanitizer sees its bounds), aligned for any type as malloc's
 * are; a piece of 0 bytes is a valid pointer that must not be read. Not for hot paths: one malloc a piece. */
#ifndef BONELAB_ARENA_H
#define BONELAB_ARENA_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct arena {
  struct arena_block *last; /* the pieces, newest first */
  int failed;               /* an allocation failed since the arena was made or freed */
} arena_t;

#define ARENA_INIT {NULL, 0}

/* count * size bytes, uninitialised; NULL, with a->failed set, when count * size overflows or memory is
 * short. */
void *arena_alloc(arena_t *a, size_t count, size_t size);
/* The same, zeroed. */
void *arena_calloc(arena_t *a, size_t count, size_t size);
/* Frees every piece and clears failed. */
void arena_free(arena_t *a);

#ifdef __cplusplus
}
#endif
#endif
