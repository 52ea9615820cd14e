/* fit_primitive: least-squares geometric primitives fitted to weighted 3-D points (n by 3, row by row), for
 * any stage that needs one: the second paper fits a sphere to a femur's head region (measure_femur.h).
 * Weights are n values, those not positive leaving their points out, or NULL for all 1. Each fit minimises
 * the sum of weighted squared distances from the points to the primitive's surface (the geometric fit, not
 * an algebraic stand-in), and fails with a message on too few or degenerate points. */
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

/* The weighted root mean square of |p_i - centre| - radius over the points of positive weight (0 when there
 * are none): how far the points are from the sphere, for a caller that accepts or rejects a fit. */
double fit_sphere_rms(const double *points, const double *weights, size_t n, const double centre[3], double radius);

#ifdef __cplusplus
}
#endif
#endif
