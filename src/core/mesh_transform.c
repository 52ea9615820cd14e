/* mesh_transform: rigid and affine changes of a mesh, in place. */
#include "mesh_transform.h"

#include <math.h>

#include "vec3.h"

static void flip_faces(mesh_t *m) {
  for (size_t f = 0; f < m->nfaces; f++) {
    uint32_t *t = m->faces + 3 * f;
    uint32_t tmp = t[1];
    t[1] = t[2];
    t[2] = tmp;
  }
}

void mesh_transform(mesh_t *m, const double M[16]) {
  for (size_t i = 0; i < m->nvertices; i++) {
    double *p = m->vertices + 3 * i;
    double x = p[0], y = p[1], z = p[2];
    for (int r = 0; r < 3; r++) p[r] = M[4 * r] * x + M[4 * r + 1] * y + M[4 * r + 2] * z + M[4 * r + 3];
  }
  if (vec3_triple(M, M + 4, M + 8) < 0) flip_faces(m); /* the determinant of the linear part */
  mesh_touch(m);
}

void mesh_translate(mesh_t *m, double dx, double dy, double dz) {
  const double M[16] = {1, 0, 0, dx, 0, 1, 0, dy, 0, 0, 1, dz, 0, 0, 0, 1};
  mesh_transform(m, M);
}

void mesh_scale(mesh_t *m, double sx, double sy, double sz) {
  const double M[16] = {sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, sz, 0, 0, 0, 0, 1};
  mesh_transform(m, M);
}

void mesh_rotation_matrix(const double axis[3], double degrees, const double centre[3], double M[16]) {
  double len = vec3_norm(axis);
  double x = axis[0] / len, y = axis[1] / len, z = axis[2] / len;
  double a = degrees * (M_PI / 180.0), c = cos(a), s = sin(a), t = 1 - c;
  double R[9] = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
                 t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
                 t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  double o[3] = {0, 0, 0};
  if (centre)
    for (int k = 0; k < 3; k++) o[k] = centre[k];
  for (int r = 0; r < 3; r++) {
    for (int k = 0; k < 3; k++) M[4 * r + k] = R[3 * r + k];
    /* p' = R (p - o) + o */
    M[4 * r + 3] = o[r] - vec3_dot(R + 3 * r, o);
  }
  M[12] = M[13] = M[14] = 0;
  M[15] = 1;
}

void mesh_rotate(mesh_t *m, const double axis[3], double degrees, const double centre[3]) {
  double M[16];
  mesh_rotation_matrix(axis, degrees, centre, M);
  mesh_transform(m, M);
}

void mesh_mirror(mesh_t *m, int axis) {
  double s[3] = {1, 1, 1};
  s[axis] = -1;
  mesh_scale(m, s[0], s[1], s[2]);
}
