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
  double head_phi, tail_phi;    /* radians, in (-pi/4, pi/4] */
  double c50[2];                /* centroid of S(0.5) */
} synth_measurement_t;

/* m must be closed (sections are integrated over the triangles that cross a plane). Returns 0, or -1 with a
 * message when a region or a section is empty (a mesh that is not a long bone in its canonical frame). */
int synth_measure(const mesh_t *m, synth_measurement_t *out, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
