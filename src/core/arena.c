/* arena: scratch memory freed at once; see arena.h. */
#include "arena.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* A piece: its header, then its bytes, which start at the alignment of max_align_t as malloc's do. */
struct arena_block {
  struct arena_block *prev;
  max_align_t data[];
};

void *arena_alloc(arena_t *a, size_t count, size_t size) {
  if (size && count > (SIZE_MAX - sizeof(struct arena_block)) / size) {
    a->failed = 1;
    return NULL;
  }
  struct arena_block *b = malloc(sizeof *b + count * size);
  if (!b) {
    a->failed = 1;
    return NULL;
  }
  b->prev = a->last;
  a->last = b;
  return b->data;
}

void *arena_calloc(arena_t *a, size_t count, size_t size) {
  void *p = arena_alloc(a, count, size);
  if (p) memset(p, 0, count * size);
  return p;
}

void arena_free(arena_t *a) {
  for (struct arena_block *b = a->last, *prev; b; b = prev) {
    prev = b->prev;
    free(b);
  }
  a->last = NULL;
  a->failed = 0;
}
