/* fit_primitive: see fit_primitive.h. */
#include "fit_primitive.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>

#include "vec3.h"

/* Solves the 4 by 4 symmetric positive definite system A x = b in place (x in b); -1 when singular. */
static int solve4(double A[16], double b[4]) {
  double scale = A[0] + A[5] + A[10] + A[15];
  if (!(scale > 0) || !isfinite(scale)) return -1;
  lapack_int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 4, 1, A, 4, b, 1);
  if (info != 0) return -1;
  /* a nearly singular system (points on a plane) factors but gives a meaningless, huge answer */
  for (int k = 0; k < 4; k++)
    if (!isfinite(b[k])) return -1;
  return 0;
}

int fit_sphere(const double *P, const double *W, size_t n, double centre[3], double *radius, char err[BL_ERRLEN]) {
  double sw = 0, m[3] = {0, 0, 0};
  size_t used = 0;
  for (size_t i = 0; i < n; i++) {
    double w = W ? W[i] : 1;
    if (!(w > 0)) continue;
    used++;
    sw += w;
    for (int k = 0; k < 3; k++) m[k] += w * P[3 * i + k];
  }
  if (used < 4) {
    snprintf(err, BL_ERRLEN, "cannot fit a sphere to %zu points (4 needed)", used);
    return -1;
  }
  for (int k = 0; k < 3; k++) m[k] /= sw;
  /* algebraic fit about the centroid: |q|^2 = 2 c . q + k, q = p - m, unknowns (c, k) */
  double A[16] = {0}, b[4] = {0}, spread = 0;
  for (size_t i = 0; i < n; i++) {
    double w = W ? W[i] : 1;
    if (!(w > 0)) continue;
    double q[3];
    vec3_sub(q, P + 3 * i, m);
    double r[4] = {2 * q[0], 2 * q[1], 2 * q[2], 1}, q2 = vec3_dot(q, q);
    spread += w * q2;
    for (int a = 0; a < 4; a++) {
      b[a] += w * r[a] * q2;
      for (int c = 0; c < 4; c++) A[4 * a + c] += w * r[a] * r[c];
    }
  }
  spread = sqrt(spread / sw);
  double c[3], r;
  if (!(spread > 0) || solve4(A, b) != 0 || !(b[3] + vec3_dot(b, b) > 0)) {
    snprintf(err, BL_ERRLEN, "cannot fit a sphere: the points lie on a plane or a line");
    return -1;
  }
  for (int k = 0; k < 3; k++) c[k] = b[k];
  r = sqrt(b[3] + vec3_dot(c, c));
  if (!(r < 1e6 * spread)) {
    snprintf(err, BL_ERRLEN, "cannot fit a sphere: the points lie on a plane or a line");
    return -1;
  }
  /* geometric fit: Gauss-Newton on e_i = |q_i - c| - r */
  for (int it = 0; it < 100; it++) {
    double J[16] = {0}, g[4] = {0};
    for (size_t i = 0; i < n; i++) {
      double w = W ? W[i] : 1;
      if (!(w > 0)) continue;
      double d[3];
      vec3_sub(d, P + 3 * i, m);
      vec3_sub(d, d, c);
      double len = vec3_norm(d);
      if (!(len > 0)) continue;
      double row[4] = {-d[0] / len, -d[1] / len, -d[2] / len, -1}, e = len - r;
      for (int a = 0; a < 4; a++) {
        g[a] -= w * row[a] * e;
        for (int k = 0; k < 4; k++) J[4 * a + k] += w * row[a] * row[k];
      }
    }
    if (solve4(J, g) != 0) break;
    for (int k = 0; k < 3; k++) c[k] += g[k];
    r += g[3];
    if (fabs(g[0]) + fabs(g[1]) + fabs(g[2]) + fabs(g[3]) <= 1e-13 * r) break;
  }
  if (!(r > 0) || !isfinite(r) || !isfinite(c[0] + c[1] + c[2])) {
    snprintf(err, BL_ERRLEN, "cannot fit a sphere: the fit did not converge");
    return -1;
  }
  for (int k = 0; k < 3; k++) centre[k] = m[k] + c[k];
  *radius = r;
  return 0;
}

double fit_sphere_rms(const double *P, const double *W, size_t n, const double centre[3], double radius) {
  double sw = 0, se = 0;
  for (size_t i = 0; i < n; i++) {
    double w = W ? W[i] : 1;
    if (!(w > 0)) continue;
    double d[3];
    vec3_sub(d, P + 3 * i, centre);
    double e = vec3_norm(d) - radius;
    sw += w, se += w * e * e;
  }
  return sw > 0 ? sqrt(se / sw) : 0;
}
