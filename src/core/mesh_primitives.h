/* mesh_primitives: closed, outward-oriented meshes of simple solids, for tests and examples. */
#ifndef BONELAB_MESH_PRIMITIVES_H
#define BONELAB_MESH_PRIMITIVES_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sphere of `radius` about the origin: an icosahedron subdivided `level` times (10*4^level + 2 vertices). */
mesh_t *mesh_icosphere(double radius, int level);
/* Axis-aligned box with the given edge lengths, centred at the origin, 8 vertices and 12 faces. */
mesh_t *mesh_box(double sx, double sy, double sz);
/* Closed cylinder along z from 0 to height, `segments` around, with a centre vertex on each cap. */
mesh_t *mesh_cylinder(double radius, double height, int segments);

#ifdef __cplusplus
}
#endif
#endif
