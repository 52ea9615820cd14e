/* test_vec3: the vector helpers, their argument order (result first) and their fixed order of operations. */
#include <stdlib.h>

#include "test.h"
#include "vec3.h"

static int same_bits(const double *a, const double *b, size_t n) { return memcmp(a, b, n * sizeof *a) == 0; }

static void subAddAndDivAreComponentWiseWithTheResultFirst(void) {
  const double a[3] = {5, 7, 9}, b[3] = {1, 2, 3};
  double r[3];
  vec3_sub(r, a, b);
  CHECK(r[0] == 4 && r[1] == 5 && r[2] == 6);
  vec3_add(r, a, b);
  CHECK(r[0] == 6 && r[1] == 9 && r[2] == 12);
  vec3_div(r, a, 2);
  CHECK(r[0] == 2.5 && r[1] == 3.5 && r[2] == 4.5);
}

static void componentWiseResultsMayOverwriteAnOperand(void) {
  double a[3] = {5, 7, 9};
  const double b[3] = {1, 2, 3};
  vec3_sub(a, a, b);
  CHECK(a[0] == 4 && a[1] == 5 && a[2] == 6);
  vec3_add(a, b, a);
  CHECK(a[0] == 5 && a[1] == 7 && a[2] == 9);
  vec3_div(a, a, 5);
  CHECK(a[0] == 1 && a[1] == 7.0 / 5 && a[2] == 9.0 / 5);
}

static void divDividesRatherThanMultipliesByTheInverse(void) {
  /* 1 / 49 rounds, so x * (1 / 49) differs from x / 49 for x = 49 */
  const double a[3] = {49, 49, 49};
  double r[3];
  vec3_div(r, a, 49);
  CHECK(r[0] == 1 && r[1] == 1 && r[2] == 1);
  CHECK(49 * (1.0 / 49) != 1); /* the check above could fail */
}

static void dotSumsLeftToRight(void) {
  /* (1e17 + 1) - 1e17 is 0 in doubles (1 is below half the spacing at 1e17), (-1e17 + 1e17) + 1 is 1 */
  const double a[3] = {1e17, 1, -1e17}, b[3] = {1, 1, 1}, c[3] = {-1e17, 1e17, 1};
  CHECK(vec3_dot(a, b) == 0);
  CHECK(vec3_dot(c, b) == 1);
  const double x[3] = {1, 2, 3}, y[3] = {4, -5, 6};
  CHECK(vec3_dot(x, y) == 12);
}

static void crossIsRightHanded(void) {
  const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
  double r[3];
  vec3_cross(r, ex, ey);
  CHECK(r[0] == 0 && r[1] == 0 && r[2] == 1);
  vec3_cross(r, ey, ex);
  CHECK(r[0] == 0 && r[1] == 0 && r[2] == -1);
}

static void crossMatchesItsWrittenFormulaBitForBit(void) {
  const double a[3] = {0.1, -2.7, 3.3e-3}, b[3] = {1.0 / 3, 5.9, -7.25};
  double r[3];
  vec3_cross(r, a, b);
  const double want[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  CHECK(same_bits(r, want, 3));
}

static void normAndDistances(void) {
  const double a[3] = {3, 4, 12}, o[3] = {0, 0, 0}, b[3] = {4, 6, 18};
  CHECK(vec3_norm(a) == 13);
  CHECK(vec3_dist2(a, o) == 169);
  CHECK(vec3_dist(b, a) == vec3_norm((double[3]){1, 2, 6}));
  CHECK(vec3_dist(a, b) == vec3_dist(b, a));
  CHECK(vec3_dist(a, a) == 0);
}

static void tripleIsTheDeterminantOfTheRows(void) {
  const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  CHECK(vec3_triple(ex, ey, ez) == 1);
  CHECK(vec3_triple(ey, ex, ez) == -1);
  /* the linear part of a row-major 4 by 4 matrix: rows 4 apart */
  const double M[16] = {2, 0, 0, 7, 0, 3, 0, 8, 0, 0, -4, 9, 0, 0, 0, 1};
  CHECK(vec3_triple(M, M + 4, M + 8) == -24);
}

static void triangleNormalHasTwiceTheArea(void) {
  const double a[3] = {1, 1, 1}, b[3] = {3, 1, 1}, c[3] = {1, 4, 1};
  double n[3];
  vec3_triangle_normal(n, a, b, c);
  CHECK(n[0] == 0 && n[1] == 0 && n[2] == 6);
  CHECK(vec3_triangle_area(a, b, c) == 3);
  vec3_triangle_normal(n, a, c, b); /* clockwise: the other side */
  CHECK(n[0] == 0 && n[1] == 0 && n[2] == -6);
  CHECK(vec3_triangle_area(a, c, b) == 3);
}

static void degenerateTriangleHasNoArea(void) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 2, 3}, c[3] = {2, 4, 6};
  CHECK(vec3_triangle_area(a, b, c) == 0);
  CHECK(vec3_triangle_area(a, a, a) == 0);
}

static void triangleAreaIsNotFiniteForANonFiniteCorner(void) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, NAN, 0}, d[3] = {0, 1e200, 0}, e[3] = {1e200, 0, 0};
  CHECK(isnan(vec3_triangle_area(a, b, c)));
  CHECK(isinf(vec3_triangle_area(a, e, d))); /* finite corners, an overflowing product */
}

int main(void) {
  RUN(subAddAndDivAreComponentWiseWithTheResultFirst);
  RUN(componentWiseResultsMayOverwriteAnOperand);
  RUN(divDividesRatherThanMultipliesByTheInverse);
  RUN(dotSumsLeftToRight);
  RUN(crossIsRightHanded);
  RUN(crossMatchesItsWrittenFormulaBitForBit);
  RUN(normAndDistances);
  RUN(tripleIsTheDeterminantOfTheRows);
  RUN(triangleNormalHasTwiceTheArea);
  RUN(degenerateTriangleHasNoArea);
  RUN(triangleAreaIsNotFiniteForANonFiniteCorner);
  return TEST_SUMMARY();
}
