/* synth_long_bone: a closed, manifold, outward-oriented triangle mesh of a long bone from named parameters.
 *
 * The parameters, their names and their definitions are those of measure_long_bone.h: the bone lies in
 * their canonical frame (z0 = 0), and the generator makes the mesh hit them to a relative 1e-4 (sizes) and
 * 0.01 degree (angles), at every resolution: it builds a bone from ten internal shape numbers (the twist
 * among them), puts it in its canonical frame, measures it (measure_long_bone_as_is), and corrects them by
 * Newton steps.
 *
 * Construction: a straight bone whose every horizontal section is star-shaped about the z axis, closed by two
 * caps that are graphs over their end sections (a grid of M-vertex rings and two poles, so that closedness,
 * manifoldness and orientation hold by construction); then a twist about z and shears in x and y that
 * depend on z only, and a rigid motion and a stretch along z into the canonical frame. All are one-to-one
 * maps of space, so the bone cannot intersect itself. */
#ifndef BONELAB_SYNTH_LONG_BONE_H
#define BONELAB_SYNTH_LONG_BONE_H

#include <stdint.h>

#include "measure_long_bone.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum synth_style {
  SYNTH_STYLE_METATARSUS, /* chicken tarsometatarsus: flat proximal surface with two cotylae and a
                             hypotarsus ridge, three distal trochleae */
  SYNTH_STYLE_FEMUR,      /* pig femur: a head on a neck (toward -x) and a greater trochanter (+x) proximally,
                             two posterior condyles with a notch and a trochlear groove distally */
  SYNTH_NSTYLES
} synth_style_t;

extern const char *const synth_style_names[SYNTH_NSTYLES + 1];

typedef struct synth_options {
  size_t vertices;      /* wanted vertex count; the mesh has it within 1% */
  synth_style_t style;
  double variation;     /* standard deviation of the smooth shape variation, relative to the local radius */
  uint64_t seed;        /* of the shape variation */
} synth_options_t;

void synth_options_defaults(synth_options_t *o); /* 20000 vertices, metatarsus, no variation, seed 1 */

/* The typical bone of a style scaled to `length` (mm): fills every parameter. */
void synth_long_bone_defaults(synth_style_t style, double length, double params[LONG_BONE_NPARAMS]);

/* Checks parameters and options; 0, or -1 with a message naming the offending parameter. */
int synth_long_bone_validate(const double params[LONG_BONE_NPARAMS], const synth_options_t *o,
                             char err[BL_ERRLEN]);

/* The bone; NULL with a message when the parameters are invalid or cannot all be reached together. */
mesh_t *synth_long_bone(const double params[LONG_BONE_NPARAMS], const synth_options_t *o, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
