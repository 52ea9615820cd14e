/* mesh_smooth: Taubin's lambda|mu smoothing, a low-pass filter of the surface that removes scanner noise
 * without the shrinking of plain Laplacian smoothing (G. Taubin, "A signal processing approach to fair
 * surface design", SIGGRAPH 1995). Umbrella weights: each vertex moves towards the mean of its neighbours. */
#ifndef BONELAB_MESH_SMOOTH_H
#define BONELAB_MESH_SMOOTH_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* `iterations` passes, each a step of lambda (> 0) then of mu (< -lambda) towards the neighbours' mean.
 * Taubin's usual values: lambda 0.5, mu -0.53. Changes m in place; returns 0, or -1 when out of memory. */
int mesh_smooth_taubin(mesh_t *m, int iterations, double lambda, double mu, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
