/* measure: what every measurement of a bone's parameters shares (measure_long_bone.h, and the femur's to
 * come): the checks that make the numbers mean what their names say, and the smoothing that keeps scanner
 * noise out of them.
 *
 * A bone frame: the long axis along z (the proximal end up), x medio-lateral, y antero-posterior, as
 * align_pca.h or an alignment onto a bone in such a frame leaves it. A measurement starts from it and finds
 * the bone's own canonical frame by a few rigid steps (measure_long_bone_frame), so a turn about z or a tilt
 * of z of a few degrees changes no parameter; x must be within 45 degrees of the canonical x, which the
 * principal-axes frame of align_pca.h does not promise (it can be 90 degrees off). To be sure, align onto a
 * bone in the canonical frame (a synthetic bone of the same style). */
#ifndef BONELAB_MEASURE_H
#define BONELAB_MEASURE_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MEASURE_MIN_FACES 100
#define MEASURE_MAX_TILT 20.0 /* degrees between the principal long axis and z */

/* Checks that m can be measured: at least MEASURE_MIN_FACES faces, closed, with its principal long axis
 * within MEASURE_MAX_TILT degrees of z. 0, or -1 with the reason (and, for a frame, what to do). */
int measure_check_bone_frame(const mesh_t *m, char err[BL_ERRLEN]);

/* Passes of Taubin smoothing (mesh_smooth.h: lambda 0.5, mu -0.53) applied to a copy before measuring:
 * scanner noise would otherwise widen every extent. */
#define MEASURE_SMOOTHING 5

/* The copy of m that a measurement works on: smoothed by MEASURE_SMOOTHING passes. NULL with a message when
 * out of memory; the caller frees it (mesh_free). */
mesh_t *measure_smoothed_copy(const mesh_t *m, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
