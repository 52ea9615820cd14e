/* measure: the long-bone parameters of a mesh in a bone frame, by the definitions of synth_long_bone.h
 * (measured by synth_measure.h, the one implementation of them), with the checks that make the numbers mean
 * what their names say.
 *
 * A bone frame: the long axis along z (the proximal end up), x medio-lateral, y antero-posterior, as
 * align_pca.h or an alignment onto a bone in such a frame leaves it. The frame is taken as given, as the
 * definitions are: widths are x-extents, so a turn about z changes them, and a tilt of z changes lengths and
 * angles. To measure the generator's parameters, align onto a bone in the canonical frame (a synthetic bone
 * of the same style); the principal-axes frame of align_pca.h is a bone frame but not the canonical one. */
#ifndef BONELAB_MEASURE_H
#define BONELAB_MEASURE_H

#include "mesh.h"
#include "synth_long_bone.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MEASURE_MIN_FACES 100
#define MEASURE_MAX_TILT 20.0 /* degrees between the principal long axis and z */

/* Checks that m can be measured: at least MEASURE_MIN_FACES faces, closed, with its principal long axis
 * within MEASURE_MAX_TILT degrees of z. 0, or -1 with the reason (and, for a frame, what to do). */
int measure_check_bone_frame(const mesh_t *m, char err[BL_ERRLEN]);

/* Passes of Taubin smoothing (mesh_smooth.h) applied to a copy before measuring: scanner noise would
 * otherwise widen every extent. */
#define MEASURE_SMOOTHING 5

/* All parameters (SYNTH_NPARAMS values in the order of synth_param_names; mm and degrees), measured on a
 * smoothed copy of m (MEASURE_SMOOTHING). */
int measure_long_bone(const mesh_t *m, double params[SYNTH_NPARAMS], char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
