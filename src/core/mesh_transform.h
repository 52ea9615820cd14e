/* mesh_transform: rigid and affine changes of a mesh, in place. */
#ifndef BONELAB_MESH_TRANSFORM_H
#define BONELAB_MESH_TRANSFORM_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* M: 4 by 4, row-major; p' = M [p; 1]. A transform with negative determinant (a reflection) also reverses
 * the order of every face, so that normals stay outward. */
void mesh_transform(mesh_t *m, const double M[16]);
void mesh_translate(mesh_t *m, double dx, double dy, double dz);
void mesh_scale(mesh_t *m, double sx, double sy, double sz);
/* Rotation by `degrees` (right hand) about the unit axis through centre (NULL for the origin). */
void mesh_rotate(mesh_t *m, const double axis[3], double degrees, const double centre[3]);
/* Reflection of coordinate `axis` (0, 1, 2 for x, y, z) about the plane through the origin. */
void mesh_mirror(mesh_t *m, int axis);
/* 4 by 4 row-major rotation matrix, as used by mesh_rotate. */
void mesh_rotation_matrix(const double axis[3], double degrees, const double centre[3], double M[16]);

#ifdef __cplusplus
}
#endif
#endif
