/* test_mesh_adjacency: neighbours, faces around vertices and faces across edges, on closed and open meshes. */
#include <stdlib.h>

#include "mesh_adjacency.h"
#include "mesh_primitives.h"
#include "test.h"

static void an_icosahedron_has_five_neighbours_and_faces_per_vertex(void) {
  mesh_t *m = mesh_icosphere(1, 0);
  mesh_adjacency_t a;
  char err[BL_ERRLEN];
  CHECK(mesh_adjacency_build(m, &a, err) == 0);
  for (size_t v = 0; v < 12; v++) {
    CHECK(a.vv_start[v + 1] - a.vv_start[v] == 5);
    CHECK(a.vf_start[v + 1] - a.vf_start[v] == 5);
    for (uint32_t i = a.vv_start[v] + 1; i < a.vv_start[v + 1]; i++) CHECK(a.vv[i - 1] < a.vv[i]);
    for (uint32_t i = a.vf_start[v]; i < a.vf_start[v + 1]; i++) {
      const uint32_t *t = m->faces + 3 * (size_t)a.vf[i];
      CHECK(t[0] == v || t[1] == v || t[2] == v);
    }
  }
  mesh_adjacency_free(&a);
  mesh_free(m);
}

static void faces_across_edges_are_mutual_on_a_closed_mesh(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  mesh_adjacency_t a;
  char err[BL_ERRLEN];
  CHECK(mesh_adjacency_build(m, &a, err) == 0);
  for (size_t f = 0; f < m->nfaces; f++)
    for (int k = 0; k < 3; k++) {
      uint32_t g = a.ff[3 * f + k], u = m->faces[3 * f + k], v = m->faces[3 * f + (k + 1) % 3];
      CHECK(g != MESH_ADJ_NONE && g != f);
      if (g == MESH_ADJ_NONE) continue;
      int back = 0;
      for (int j = 0; j < 3; j++) back += a.ff[3 * (size_t)g + j] == f && m->faces[3 * (size_t)g + j] == v &&
                                          m->faces[3 * (size_t)g + (j + 1) % 3] == u;
      CHECK(back == 1);
    }
  mesh_adjacency_free(&a);
  mesh_free(m);
}

static void a_border_edge_has_no_face_across(void) {
  double v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  uint32_t f[6] = {0, 1, 2, 0, 2, 3};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_from_arrays(v, 4, f, 2, err);
  mesh_adjacency_t a;
  CHECK(mesh_adjacency_build(m, &a, err) == 0);
  CHECK(a.ff[0] == MESH_ADJ_NONE && a.ff[1] == MESH_ADJ_NONE && a.ff[2] == 1);
  CHECK(a.ff[3] == 0 && a.ff[4] == MESH_ADJ_NONE && a.ff[5] == MESH_ADJ_NONE);
  CHECK(a.vv_start[1] - a.vv_start[0] == 3 && a.vv_start[2] - a.vv_start[1] == 2);
  mesh_adjacency_free(&a);
  mesh_free(m);
}

static void a_face_repeating_a_vertex_is_listed_once_for_it(void) {
  double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  uint32_t f[6] = {0, 1, 2, 0, 0, 1};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_from_arrays(v, 3, f, 2, err);
  mesh_adjacency_t a;
  CHECK(mesh_adjacency_build(m, &a, err) == 0);
  CHECK(a.vf_start[1] - a.vf_start[0] == 2 && a.vf[0] == 0 && a.vf[1] == 1);
  CHECK(a.vf_start[3] == 5);
  mesh_adjacency_free(&a);
  mesh_free(m);
}

int main(void) {
  RUN(an_icosahedron_has_five_neighbours_and_faces_per_vertex);
  RUN(faces_across_edges_are_mutual_on_a_closed_mesh);
  RUN(a_border_edge_has_no_face_across);
  RUN(a_face_repeating_a_vertex_is_listed_once_for_it);
  return TEST_SUMMARY();
}
