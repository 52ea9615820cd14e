/* tffd_frame: the frame vector W of a t-FFD control facet and its derivatives (tffd.h has the definitions).
 * Static inline, for C and C++: the lattice fit's Ceres shim (src/shim/fit_solver.cpp) differentiates the
 * t-FFD map with the very code that tffd.c deforms with, and the shim links nothing of the core. */
#ifndef BONELAB_TFFD_FRAME_H
#define BONELAB_TFFD_FRAME_H

#include <math.h>
#include <string.h>

#include "vec3.h"

/* W = N / sqrt(|N|), N = (b - a) x (c - a). Returns |N| (twice the facet's area). */
static inline double tffd_frame(const double a[3], const double b[3], const double c[3], double W[3]) {
  double N[3];
  vec3_triangle_normal(N, a, b, c);
  double len = vec3_norm(N);
  double s = len > 0 ? 1.0 / sqrt(len) : 0.0;
  W[0] = N[0] * s;
  W[1] = N[1] * s;
  W[2] = N[2] * s;
  return len;
}

/* out = sign J [x]_cross, where [x]_cross y = x cross y: column s of [x]_cross is x cross e_s. */
static inline void tffd_frame_mul_cross(const double J[9], const double x[3], double sign, double out[9]) {
  const double X[9] = {0, -x[2], x[1], x[2], 0, -x[0], -x[1], x[0], 0};
  for (int r = 0; r < 3; r++)
    for (int s = 0; s < 3; s++)
      out[r * 3 + s] = sign * (J[r * 3 + 0] * X[0 * 3 + s] + J[r * 3 + 1] * X[1 * 3 + s] +
                               J[r * 3 + 2] * X[2 * 3 + s]);
}

/* W and its 3 by 3 derivatives (row-major, dW[r*3+s] = d W_r / d x_s) with respect to a, b and c.
 * Returns |N|; for a degenerate facet (|N| == 0) W and the derivatives are zero. */
static inline double tffd_frame_jacobian(const double a[3], const double b[3], const double c[3], double W[3],
                                         double dWda[9], double dWdb[9], double dWdc[9]) {
  double U[3], V[3], N[3], CB[3];
  vec3_sub(U, b, a);
  vec3_sub(V, c, a);
  vec3_sub(CB, c, b);
  vec3_cross(N, U, V);
  double len = vec3_norm(N);
  if (!(len > 0)) {
    memset(W, 0, 3 * sizeof *W);
    memset(dWda, 0, 9 * sizeof *dWda);
    memset(dWdb, 0, 9 * sizeof *dWdb);
    memset(dWdc, 0, 9 * sizeof *dWdc);
    return 0;
  }
  double s = 1.0 / sqrt(len), n[3];
  vec3_div(n, N, len);
  for (int k = 0; k < 3; k++) W[k] = N[k] * s;
  double J[9]; /* dW/dN = (I - n n^T / 2) / sqrt|N| */
  for (int r = 0; r < 3; r++)
    for (int q = 0; q < 3; q++) J[r * 3 + q] = ((r == q ? 1.0 : 0.0) - 0.5 * n[r] * n[q]) * s;
  tffd_frame_mul_cross(J, V, -1.0, dWdb); /* dN/db = -[V]x, dN/dc = [U]x, dN/da = [c - b]x */
  tffd_frame_mul_cross(J, U, 1.0, dWdc);
  tffd_frame_mul_cross(J, CB, 1.0, dWda);
  return len;
}

#endif
