/* fit_primitive: least-squares primitives fitted to weighted points (the second paper fits them to the
 * regions of a segmented femur: a sphere to the head). */
#ifndef BONELAB_FIT_PRIMITIVE_H
#define BONELAB_FIT_PRIMITIVE_H

#include <stddef.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The sphere (centre, radius) that minimises sum w_i (|p_i - centre| - radius)^2: the geometric fit, by
 * Gauss-Newton from the algebraic fit (which minimises sum w_i (|p_i - c|^2 - r^2)^2 and is exact for points
 * on a sphere). points is n by 3, weights n non-negative values or NULL (all 1). Returns 0, or -1 with a
 * message when there are fewer than 4 points of positive weight or they lie on a plane or a line. */
int fit_sphere(const double *points, const double *weights, size_t n, double centre[3], double *radius,
               char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
