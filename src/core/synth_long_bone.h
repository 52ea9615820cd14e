/* synth_long_bone: a closed, manifold, outward-oriented triangle mesh of a long bone from named parameters.
 *
 * The bone lies in its canonical frame: long axis +z with the proximal end ("head") up, x medio-lateral,
 * y antero-posterior (+y anterior). Every parameter is defined by a measurement of the mesh
 * (synth_measure.h implements them; the man page gives the same words):
 *
 *   z0, z1       the least and greatest z of the vertices; L = z1 - z0. The generator puts z0 = 0.
 *   H, T         head region: vertices with z >= z0 + 0.85 L; tail region: vertices with z <= z0 + 0.15 L.
 *   S(f)         the section of the surface by the plane z = z0 + f L; c(f) the centroid of the area it
 *                encloses (x, y, and z = z0 + f L).
 *   length       L.
 *   head_width   the x-extent (max x - min x) of the vertices of H; head_height their y-extent.
 *   tail_width, tail_height  the same for T.
 *   shaft_width, shaft_height  the x- and y-extent of S(0.5).
 *   head_angle   atan2(e.x, e.z) - atan2(s.x, s.z), e = c(0.95) - c(0.85), s = c(0.75) - c(0.25): the
 *                tilt of the head, in the xz-plane, against the shaft axis; positive when the proximal tip
 *                leans toward +x.
 *   tail_angle   atan2(s.x, s.z) - atan2(e.x, e.z), e = c(0.15) - c(0.05): positive when the distal tip is
 *                displaced toward +x.
 *   body_angle   atan2(d1.y, d1.z) - atan2(d2.y, d2.z), d1 = c(0.5) - c(0.25), d2 = c(0.75) - c(0.5): the
 *                bend of the shaft in the yz-plane; positive when mid-shaft bows toward +y (anterior).
 *   dir(E)       the direction of an end E (the head from z1 down, the tail from z0 up), in (-45, 45]
 *                degrees from +x: its surface within 0.15 L of the end is cut into 15 bands, 0.01 L each, by
 *                distance from the end (a face counts in the two bands around its centroid's distance,
 *                with tent weights). Band k has N_k, the area-weighted sum of n n^T over the xy parts of
 *                its faces' unit normals, and D_k = (N_xx - N_yy, 2 N_xy) / (N_xx + N_yy), negated when
 *                D_k.x < 0 (the axis nearest x); dir(E) is half the angle of the sum of |D_k|^4 D_k. The
 *                end's most directional bands decide: grooves (trochleae, the intercondylar groove), the
 *                condyles, flat faces, the femoral neck, whose normals point mostly along one line;
 *                round bands hardly count.
 *   twist_angle  dir(T) - dir(H): positive when the tail is turned counter-clockwise seen from +z.
 *   Angles are in degrees.
 *
 * The canonical frame is itself a measurement: the shaft axis c(0.75) - c(0.25) along +z, dir(H) = 0,
 * c(0.5) on the z axis and z0 = 0 (synth_frame in synth_measure.h finds it from the shape).
 *
 * The generator makes the mesh hit these definitions to a relative 1e-4 (sizes) and 0.01 degree (angles),
 * at every resolution: it builds a bone from ten internal shape numbers (the twist among them), puts it in
 * its canonical frame, measures it, and corrects them by Newton steps.
 *
 * Construction: a straight bone whose every horizontal section is star-shaped about the z axis, closed by two
 * caps that are graphs over their end sections (a grid of M-vertex rings and two poles, so that closedness,
 * manifoldness and orientation hold by construction); then a twist about z and shears in x and y that
 * depend on z only, and a rigid motion and a stretch along z into the canonical frame. All are one-to-one
 * maps of space, so the bone cannot intersect itself. */
#ifndef BONELAB_SYNTH_LONG_BONE_H
#define BONELAB_SYNTH_LONG_BONE_H

#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  SYNTH_LENGTH,
  SYNTH_HEAD_WIDTH,
  SYNTH_HEAD_HEIGHT,
  SYNTH_TAIL_WIDTH,
  SYNTH_TAIL_HEIGHT,
  SYNTH_HEAD_ANGLE,
  SYNTH_TAIL_ANGLE,
  SYNTH_BODY_ANGLE,
  SYNTH_TWIST_ANGLE,
  SYNTH_SHAFT_WIDTH,
  SYNTH_SHAFT_HEIGHT,
  SYNTH_NPARAMS
};

/* The parameter names, in the order of the enum, NULL-terminated. */
extern const char *const synth_param_names[SYNTH_NPARAMS + 1];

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
void synth_long_bone_defaults(synth_style_t style, double length, double params[SYNTH_NPARAMS]);

/* Checks parameters and options; 0, or -1 with a message naming the offending parameter. */
int synth_long_bone_validate(const double params[SYNTH_NPARAMS], const synth_options_t *o, char err[BL_ERRLEN]);

/* The bone; NULL with a message when the parameters are invalid or cannot all be reached together. */
mesh_t *synth_long_bone(const double params[SYNTH_NPARAMS], const synth_options_t *o, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
