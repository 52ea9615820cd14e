/* synth_scan: the defects that make a synthetic mesh look like a scan: surface noise and holes.
 * Both draw from rng.h, so the same seed gives the same defects on every platform. */
#ifndef BONELAB_SYNTH_SCAN_H
#define BONELAB_SYNTH_SCAN_H

#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Moves every vertex along its unit normal by a normal deviate of standard deviation sigma (mm), in place.
 * Returns 0, or -1 when out of memory. */
int synth_add_noise(mesh_t *m, double sigma, uint64_t seed, char err[BL_ERRLEN]);

/* A copy of m without the faces whose centroid lies within `radius` of one of `count` centres, drawn where a
 * scanner turning the bone about z cannot see: by area, weighted towards faces facing along z (the ends)
 * and towards hollows (see synth_scan.c); vertices left without faces are dropped, label sets follow the
 * vertices kept, fields are not kept.
 * NULL with a message when out of memory or when the holes would remove every face. */
mesh_t *synth_punch_holes(const mesh_t *m, int count, double radius, uint64_t seed, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
