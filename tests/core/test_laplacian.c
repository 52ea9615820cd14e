/* test_laplacian: the cotangent Laplacian's symmetry and null space, linear functions on a plane, the mass. */
#include <stdlib.h>

#include "laplacian.h"
#include "mesh_geometry.h"
#include "mesh_primitives.h"
#include "test.h"
#include "test_grid.h"

/* y = L x over the triplets of the upper triangle (mirrored below the diagonal) */
static void apply(const laplacian_t *l, const double *x, double *y) {
  for (size_t i = 0; i < l->n; i++) y[i] = 0;
  for (size_t k = 0; k < l->nnz; k++) {
    uint32_t i = l->rows[k], j = l->cols[k];
    y[i] += l->values[k] * x[j];
    if (i != j) y[j] += l->values[k] * x[i];
  }
}

static void constants_are_its_null_space_and_the_mass_is_the_area(void) {
  mesh_t *m = mesh_icosphere(2, 3);
  laplacian_t l;
  char err[BL_ERRLEN];
  CHECK(laplacian_cotan(m, &l, err) == 0);
  CHECK(l.n == m->nvertices && l.nnz == m->nvertices + 3 * m->nfaces / 2);
  double *one = calloc(l.n, sizeof *one), *y = calloc(l.n, sizeof *y), mass = 0, worst = 0;
  for (size_t i = 0; i < l.n; i++) {
    one[i] = 1;
    mass += l.mass[i];
  }
  apply(&l, one, y);
  for (size_t i = 0; i < l.n; i++) worst = fmax(worst, fabs(y[i]));
  CHECK(worst < 1e-12);
  CHECK_NEAR(mass, mesh_area(m), 1e-12);
  for (size_t k = l.n; k < l.nnz; k++) CHECK(l.rows[k] < l.cols[k] && l.values[k] < 0); /* acute icosphere */
  free(one), free(y);
  laplacian_free(&l);
  mesh_free(m);
}

static void a_linear_function_is_harmonic_inside_a_plane(void) {
  mesh_t *m = test_grid(10, 1, 0.3, NULL, NULL);
  laplacian_t l;
  char err[BL_ERRLEN];
  CHECK(laplacian_cotan(m, &l, err) == 0);
  double *x = malloc(l.n * sizeof *x), *y = malloc(l.n * sizeof *y);
  for (size_t i = 0; i < l.n; i++) x[i] = 2 * m->vertices[3 * i] - 3 * m->vertices[3 * i + 1];
  apply(&l, x, y);
  for (int j = 1; j < 10; j++)
    for (int i = 1; i < 10; i++) CHECK(fabs(y[j * 11 + i]) < 1e-12);
  free(x), free(y);
  laplacian_free(&l);
  mesh_free(m);
}

int main(void) {
  RUN(constants_are_its_null_space_and_the_mass_is_the_area);
  RUN(a_linear_function_is_harmonic_inside_a_plane);
  return TEST_SUMMARY();
}
