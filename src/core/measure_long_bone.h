/* measure_long_bone: the parameters of a long bone, their names and definitions, and their measurement on a
 * mesh: of a scan (measure_long_bone), and of a mesh as it lies (measure_long_bone_as_is, which the
 * generator of synth_long_bone.h uses to hit its targets and the tests use to check them).
 *
 * The canonical frame: long axis +z with the proximal end ("head") up, x medio-lateral, y antero-posterior
 * (+y anterior). Every parameter is defined by a measurement of the mesh in it (the man page gives the same
 * words):
 *
 *   z0, z1       the least and greatest z of the vertices; L = z1 - z0.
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
 * c(0.5) on the z axis and z0 = 0 (measure_long_bone_frame finds it from the shape).
 *
 * A measurement of another bone's parameters (the femur's morphological ones) is a sibling of this file:
 * its enum, names and definitions, its _as_is measurement, and an entry point that applies measure.h's
 * checks and smoothing. */
#ifndef BONELAB_MEASURE_LONG_BONE_H
#define BONELAB_MEASURE_LONG_BONE_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  LONG_BONE_LENGTH,
  LONG_BONE_HEAD_WIDTH,
  LONG_BONE_HEAD_HEIGHT,
  LONG_BONE_TAIL_WIDTH,
  LONG_BONE_TAIL_HEIGHT,
  LONG_BONE_HEAD_ANGLE,
  LONG_BONE_TAIL_ANGLE,
  LONG_BONE_BODY_ANGLE,
  LONG_BONE_TWIST_ANGLE,
  LONG_BONE_SHAFT_WIDTH,
  LONG_BONE_SHAFT_HEIGHT,
  LONG_BONE_NPARAMS
};

/* The parameter names, in the order of the enum, NULL-terminated. */
extern const char *const long_bone_param_names[LONG_BONE_NPARAMS + 1];

/* All parameters of a scan (LONG_BONE_NPARAMS values in the order of long_bone_param_names; mm and
 * degrees): m must pass measure_check_bone_frame (measure.h); it is measured on a smoothed copy
 * (measure_smoothed_copy) put into its own canonical frame (measure_long_bone_frame). 0, or -1 with the
 * reason. */
int measure_long_bone(const mesh_t *m, double params[LONG_BONE_NPARAMS], char err[BL_ERRLEN]);

/* The measurement with the quantities that find the frame. */
typedef struct long_bone_measurement {
  double params[LONG_BONE_NPARAMS]; /* degrees for angles */
  double z0, z1;
  double head_phi, tail_phi;        /* the ends' directions, radians, in (-pi/4, pi/4] */
  double c50[2];                    /* centroid of S(0.5) */
  double shaft[3];                  /* the shaft axis: c(0.75) - c(0.25), unit */
} long_bone_measurement_t;

/* The definitions applied to m as it lies, taken to be in its canonical frame: no check, no smoothing, no
 * frame. m must be closed (sections are integrated over the triangles that cross a plane). Returns 0, or
 * -1 with a message when a region or a section is empty (a mesh that is not a long bone in its canonical
 * frame). */
int measure_long_bone_as_is(const mesh_t *m, long_bone_measurement_t *out, char err[BL_ERRLEN]);

/* measure_long_bone_frame_step gives the rigid 4x4 (row-major) that turns the measured shaft axis onto +z
 * by the least rotation and then the head's direction onto x, about the centre of S(0.5);
 * measure_long_bone_frame_error how far the measured frame is from the canonical one (radians). The
 * generator and measure_long_bone_frame iterate them to a fixed point: LONG_BONE_FRAME_TOLERANCE is met in
 * a few steps from a frame within a few degrees of the canonical one. */
#define LONG_BONE_FRAME_ITERATIONS 30
#define LONG_BONE_FRAME_TOLERANCE 1e-10
void measure_long_bone_frame_step(const long_bone_measurement_t *ms, double M[16]);
double measure_long_bone_frame_error(const long_bone_measurement_t *ms);

/* The rigid 4x4 (row-major) that puts m, a closed long bone in a frame within 45 degrees of roll (and the
 * tilt that a bone frame allows) of its canonical one, into its canonical frame. 0, or -1 with the message
 * of measure_long_bone_as_is. */
int measure_long_bone_frame(const mesh_t *m, double M[16], char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
