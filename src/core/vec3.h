/* vec3: arithmetic of 3-vectors stored as double[3] (vertices, normals, points), for every core file and
 * the C++ shims: static inline, no state, C11 and C++.
 *
 * One argument order, memcpy's: the result first, then the operands in the order of the formula.
 *   vec3_sub(r, a, b)    r = a - b            vec3_cross(r, a, b)   r = a x b
 * A scalar result is returned (vec3_dot, vec3_norm, vec3_dist, ...). r may be a or b in the component-wise
 * functions (add, sub, div), not in vec3_cross nor vec3_triangle_normal.
 *
 * Each function does its arithmetic in the one order written out below (no loops, no reassociation; the
 * build uses -std=c11, so no fused multiply-add): a formula written out by hand in the same order gives the
 * same bits, and every copy in the core was replaced on that condition. */
#ifndef BONELAB_VEC3_H
#define BONELAB_VEC3_H

#include <math.h>

static inline void vec3_sub(double r[3], const double a[3], const double b[3]) {
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}

static inline void vec3_add(double r[3], const double a[3], const double b[3]) {
  r[0] = a[0] + b[0];
  r[1] = a[1] + b[1];
  r[2] = a[2] + b[2];
}

/* r = a / s, a division per component (not a product by 1 / s, which rounds otherwise) */
static inline void vec3_div(double r[3], const double a[3], double s) {
  r[0] = a[0] / s;
  r[1] = a[1] / s;
  r[2] = a[2] / s;
}

/* a0 b0 + a1 b1 + a2 b2, summed left to right */
static inline double vec3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void vec3_cross(double r[3], const double a[3], const double b[3]) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

/* |a| = sqrt(a . a) */
static inline double vec3_norm(const double a[3]) { return sqrt(vec3_dot(a, a)); }

/* |a - b|^2 and |a - b| */
static inline double vec3_dist2(const double a[3], const double b[3]) {
  double d[3];
  vec3_sub(d, a, b);
  return vec3_dot(d, d);
}
static inline double vec3_dist(const double a[3], const double b[3]) { return sqrt(vec3_dist2(a, b)); }

/* a . (b x c): six times the signed volume of the tetrahedron (0, a, b, c) */
static inline double vec3_triple(const double a[3], const double b[3], const double c[3]) {
  double bc[3];
  vec3_cross(bc, b, c);
  return vec3_dot(a, bc);
}

/* r = (b - a) x (c - a): the normal of the triangle (a, b, c), counter-clockwise, of twice its area */
static inline void vec3_triangle_normal(double r[3], const double a[3], const double b[3], const double c[3]) {
  double u[3], v[3];
  vec3_sub(u, b, a);
  vec3_sub(v, c, a);
  vec3_cross(r, u, v);
}

/* The area of the triangle (a, b, c): half the length of its normal; not finite if a corner is not. */
static inline double vec3_triangle_area(const double a[3], const double b[3], const double c[3]) {
  double n[3];
  vec3_triangle_normal(n, a, b, c);
  return 0.5 * vec3_norm(n);
}

#endif
