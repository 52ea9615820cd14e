/* synth_measure: the parameters of a long bone measured on a mesh in its canonical frame, by exactly the
 * definitions of synth_long_bone.h. The generator uses it to hit its parameters, and the tests use it to
 * check them; it is the reference that other measurement code can be compared with. */
#ifndef BONELAB_SYNTH_MEASURE_H
#define BONELAB_SYNTH_MEASURE_H

#include "mesh.h"
#include "synth_long_bone.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Extra quantities of the measurement, for the generator's own frame. */
typedef struct synth_measurement {
  double params[SYNTH_NPARAMS]; /* degrees for angles */
  double z0, z1;
  double head_phi, tail_phi;    /* the ends' directions, radians, in (-pi/4, pi/4] */
  double c50[2];                /* centroid of S(0.5) */
  double shaft[3];              /* the shaft axis: c(0.75) - c(0.25), unit */
} synth_measurement_t;

/* m must be closed (sections are integrated over the triangles that cross a plane). Returns 0, or -1 with a
 * message when a region or a section is empty (a mesh that is not a long bone in its canonical frame). */
int synth_measure(const mesh_t *m, synth_measurement_t *out, char err[BL_ERRLEN]);

/* The canonical frame is a property of the shape (synth_long_bone.h): the shaft axis along +z, the head's
 * direction along x, c(0.5) on the z axis and z0 = 0. synth_frame_step gives the rigid 4x4 (row-major) that
 * turns the measured shaft axis onto +z by the least rotation and then the head's direction onto x, about
 * the centre of S(0.5); synth_frame_error how far the measured frame is from it (radians). The generator
 * and synth_frame iterate them to a fixed point: SYNTH_FRAME_TOLERANCE is met in a few steps from a frame
 * within a few degrees of the canonical one. */
#define SYNTH_FRAME_ITERATIONS 30
#define SYNTH_FRAME_TOLERANCE 1e-10
void synth_frame_step(const synth_measurement_t *ms, double M[16]);
double synth_frame_error(const synth_measurement_t *ms);

/* The rigid 4x4 (row-major) that puts m, a closed long bone in a frame within 45 degrees of roll (and the
 * tilt that a bone frame allows) of its canonical one, into its canonical frame. 0, or -1 with the message
 * of synth_measure. */
int synth_frame(const mesh_t *m, double M[16], char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
