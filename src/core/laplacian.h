/* laplacian: the cotangent Laplacian of a triangle mesh and its lumped mass matrix, the discrete operators of
 * the heat method (geodesic.h) and of Laplacian editing (the second paper's registration).
 *
 * L is symmetric positive semi-definite (the negated Laplace-Beltrami operator, integrated over the vertex
 * areas): for an edge ij, L_ij = -(cot a + cot b) / 2 with a and b the angles opposite the edge in its two
 * faces (one face on a border), and L_ii = -sum_j L_ij, so L 1 = 0. M is diagonal: M_ii a third of the area
 * of the faces around i. Faces without area add nothing. */
#ifndef BONELAB_LAPLACIAN_H
#define BONELAB_LAPLACIAN_H

#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The upper triangle of L (i <= j) as triplets: nnz entries of rows, cols and values, the diagonal first
 * (entry i is L_ii), then one entry per unique edge (i < j). mass receives nvertices values. The arrays are
 * allocated here (free with laplacian_free); 0, or -1 with a message when out of memory. */
typedef struct laplacian {
  size_t n, nnz;
  uint32_t *rows, *cols;
  double *values;
  double *mass;
} laplacian_t;

int laplacian_cotan(const mesh_t *m, laplacian_t *out, char err[BL_ERRLEN]);
void laplacian_free(laplacian_t *l); /* accepts an empty or zeroed l */

#ifdef __cplusplus
}
#endif
#endif
