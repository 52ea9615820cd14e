/* test_mesh_edges: the unique edges of a mesh, sorted, with their faces and directions (closed, open, a
 * fin, repeated indices, empty), found in either order; and the disjoint sets of components. */
#include <stdint.h>
#include <stdlib.h>

#include "mesh_edges.h"
#include "mesh_primitives.h"
#include "test.h"

/* A tetrahedron, outward: 6 edges, each in 2 faces and traversed once each way. */
static void closedMeshEdgesHaveTwoFacesOneEachWay(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t f[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  mesh_t *m = mesh_from_arrays(v, 4, f, 4, NULL);
  mesh_edges_t e;
  CHECK(mesh_edges_build(m, &e) == 0);
  CHECK(e.nedges == 6);
  for (size_t i = 0; i < e.nedges; i++) {
    const mesh_edge_t *x = &e.edges[i];
    CHECK(x->a < x->b);
    if (i) CHECK(x[-1].a < x->a || (x[-1].a == x->a && x[-1].b < x->b)); /* sorted by (a, b) */
    CHECK(x->nfaces == 2 && x->forward == 1);
    CHECK(x->f0 < 4 && x->f1 < 4 && x->f0 != x->f1);
  }
  const mesh_edge_t *x = mesh_edges_find(&e, 3, 1);
  CHECK(x && x->a == 1 && x->b == 3);
  if (x) CHECK((x->f0 == 1 && x->f1 == 3) || (x->f0 == 3 && x->f1 == 1)); /* faces 0 1 3 and 1 2 3 */
  CHECK(mesh_edges_find(&e, 1, 3) == x);
  mesh_edges_free(&e);
  mesh_free(m);
}

/* A lone triangle: boundary edges have one face, and no second (f1 = UINT32_MAX); an edge that is not
 * there is not found. */
static void openEdgesHaveOneFace(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  const uint32_t f[] = {0, 1, 2};
  mesh_t *m = mesh_from_arrays(v, 4, f, 1, NULL);
  mesh_edges_t e;
  CHECK(mesh_edges_build(m, &e) == 0);
  CHECK(e.nedges == 3);
  for (size_t i = 0; i < e.nedges; i++) CHECK(e.edges[i].nfaces == 1 && e.edges[i].f1 == UINT32_MAX);
  CHECK(mesh_edges_find(&e, 0, 2)->forward == 0); /* traversed 2 -> 0 */
  CHECK(mesh_edges_find(&e, 0, 1)->forward == 1);
  CHECK(mesh_edges_find(&e, 0, 3) == NULL);
  CHECK(mesh_edges_find(&e, 3, 3) == NULL);
  mesh_edges_free(&e);
  mesh_free(m);
}

/* Three faces on one edge (a fin) count three; a face with a repeated index adds its other pair only. */
static void finsAndRepeatedIndicesAreCounted(void) {
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  const uint32_t f[] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 2, 2, 4};
  mesh_t *m = mesh_from_arrays(v, 5, f, 4, NULL);
  mesh_edges_t e;
  CHECK(mesh_edges_build(m, &e) == 0);
  const mesh_edge_t *fin = mesh_edges_find(&e, 0, 1);
  CHECK(fin && fin->nfaces == 3 && fin->forward == 2);
  const mesh_edge_t *rep = mesh_edges_find(&e, 2, 4); /* 2 -> 4 and 4 -> 2 of face 2 2 4 */
  CHECK(rep && rep->nfaces == 2 && rep->forward == 1 && rep->f0 == 3 && rep->f1 == 3);
  CHECK(mesh_edges_find(&e, 2, 2) == NULL);
  CHECK(e.nedges == 8); /* 01 02 12, 03 13, 04 14, 24 */
  mesh_edges_free(&e);
  mesh_free(m);
}

static void emptyMeshHasNoEdges(void) {
  mesh_t *m = mesh_new(0, 0);
  mesh_edges_t e;
  CHECK(mesh_edges_build(m, &e) == 0);
  CHECK(e.nedges == 0);
  CHECK(mesh_edges_find(&e, 0, 1) == NULL);
  mesh_edges_free(&e);
  mesh_edges_free(&e); /* freeing an empty set again is safe */
  CHECK(e.edges == NULL && e.nedges == 0);
  mesh_free(m);
}

/* A box has 18 edges: 12 sides and 6 face diagonals. */
static void boxHasEighteenEdges(void) {
  mesh_t *m = mesh_box(1, 1, 1);
  mesh_edges_t e;
  CHECK(mesh_edges_build(m, &e) == 0);
  CHECK(e.nedges == 18);
  mesh_edges_free(&e);
  mesh_free(m);
}

static void unionFindJoinsSets(void) {
  union_find_t u;
  CHECK(union_find_init(&u, 6) == 0);
  for (uint32_t i = 0; i < 6; i++) CHECK(union_find_root(&u, i) == i);
  union_find_join(&u, 4, 2);
  union_find_join(&u, 2, 0);
  union_find_join(&u, 5, 3);
  union_find_join(&u, 0, 4); /* already together */
  CHECK(union_find_root(&u, 4) == union_find_root(&u, 0));
  CHECK(union_find_root(&u, 2) == union_find_root(&u, 0));
  CHECK(union_find_root(&u, 5) == union_find_root(&u, 3));
  CHECK(union_find_root(&u, 3) != union_find_root(&u, 0));
  CHECK(union_find_root(&u, 1) == 1);
  int roots = 0;
  for (uint32_t i = 0; i < 6; i++) roots += union_find_root(&u, i) == i;
  CHECK(roots == 3);
  union_find_free(&u);
  CHECK(u.parent == NULL);
}

int main(void) {
  RUN(closedMeshEdgesHaveTwoFacesOneEachWay);
  RUN(openEdgesHaveOneFace);
  RUN(finsAndRepeatedIndicesAreCounted);
  RUN(emptyMeshHasNoEdges);
  RUN(boxHasEighteenEdges);
  RUN(unionFindJoinsSets);
  return TEST_SUMMARY();
}
