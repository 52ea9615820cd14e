/* mesh_edges: the unique undirected edges of a mesh with their face incidences, built in linear time by
 * bucketing half-edges by their smaller vertex. The shared basis of edge statistics, checks and repairs. */
#ifndef BONELAB_MESH_EDGES_H
#define BONELAB_MESH_EDGES_H

#include "mesh.h"

typedef struct mesh_edge {
  uint32_t a, b;      /* a < b */
  uint32_t nfaces;    /* faces using the edge */
  uint32_t forward;   /* of those, how many traverse it as a -> b */
  uint32_t f0, f1;    /* the first two faces using it (f1 = UINT32_MAX when only one) */
} mesh_edge_t;

typedef struct mesh_edges {
  size_t nedges;
  mesh_edge_t *edges; /* sorted by (a, b) */
} mesh_edges_t;

/* Returns 0, or -1 when out of memory (e is then empty). Faces with a repeated index add no edge for the
 * repeated pair. mesh_edges_free accepts an empty e. */
int mesh_edges_build(const mesh_t *m, mesh_edges_t *e);
void mesh_edges_free(mesh_edges_t *e);
/* The edge (a, b) in either order, or NULL. */
const mesh_edge_t *mesh_edges_find(const mesh_edges_t *e, uint32_t a, uint32_t b);

/* Disjoint sets over n elements, for components. */
typedef struct union_find {
  uint32_t *parent;
  size_t n;
} union_find_t;
int union_find_init(union_find_t *u, size_t n);
uint32_t union_find_root(union_find_t *u, uint32_t i);
void union_find_join(union_find_t *u, uint32_t i, uint32_t j);
void union_find_free(union_find_t *u);

#endif
