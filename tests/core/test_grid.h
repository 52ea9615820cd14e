/* test_grid.h: the planar test surfaces of the geodesic, feature point and watershed tests: an n by n grid
 * of square cells of size h centred at the origin, each cut along a diagonal, its rows shifted by
 * shear * h per row (obtuse triangles for shear > 0.5), lifted to z = lift(x, y, data) (NULL: flat). */
#ifndef BONELAB_TEST_GRID_H
#define BONELAB_TEST_GRID_H

#include "mesh.h"

static mesh_t *test_grid(int n, double h, double shear, double (*lift)(double x, double y, void *data), void *data) {
  mesh_t *m = mesh_new((size_t)(n + 1) * (n + 1), 2 * (size_t)n * n);
  for (int j = 0; j <= n; j++)
    for (int i = 0; i <= n; i++) {
      double *p = m->vertices + 3 * (size_t)(j * (n + 1) + i);
      p[0] = h * (i - n / 2.0 + shear * j), p[1] = h * (j - n / 2.0);
      p[2] = lift ? lift(p[0], p[1], data) : 0;
    }
  size_t f = 0;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)n + 2, d = a + (uint32_t)n + 1;
      uint32_t *t = m->faces + 3 * f;
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
      f += 2;
    }
  return m;
}

#endif
