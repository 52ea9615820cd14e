/* align_pca: the principal-axes frame of a bone mesh, with every axis sign decided by the shape.
 *
 * Moments are those of the surface (exact integrals over the triangles, so that they do not depend on how
 * densely or evenly a scan is sampled): centroid c, covariance C = (1/A) int (p - c)(p - c)^T dA, and the
 * third moments k_d = (1/A) int ((p - c) . e_d)^3 dA along an axis e_d.
 *
 * The frame: z is the eigenvector of C of the largest eigenvalue (the long axis), x that of the middle one,
 * y that of the smallest. The signs:
 *   z   k_z < 0: the end with more surface far from the centroid points to +z. For the long bones of
 *       bonelab (the synthetic metatarsus and femur, and real human femurs) that is the proximal end: the
 *       distal condyles or trochleae carry less surface beyond the centroid than the proximal head, neck
 *       and trochanter (or the hypotarsus and cotylae), which reach farther.
 *   x   the third moment, along x, of the proximal region (the surface whose z in the frame is above
 *       0.25 of the extent from the top) is negative: the side with the bulk at greatest reach points to
 *       -x. For a femur this is the head on its neck (medial), so +x is lateral, as in synth_long_bone.h.
 *   y   z cross x (right-handed). So y is anterior for a bone of the generator's side (a right bone) and
 *       posterior for its mirror image; align_icp's mirror option tells the two apart.
 * When a third moment is too small to decide (below 1e-3 of the matching second moment to the power 1.5,
 * a nearly symmetric shape), the sign is the one that keeps the axis closest to the mesh's own +z (or +x);
 * `ambiguous` says which signs were so decided. ICP tries the flips anyway.
 *
 * Errors: 0 or -1 with a message (a mesh without area, non-finite coordinates, a degenerate shape whose two
 * largest or two smallest variances are equal within 1e-9, so that the axes are not defined). */
#ifndef BONELAB_ALIGN_PCA_H
#define BONELAB_ALIGN_PCA_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct align_frame {
  double centroid[3];   /* area-weighted centroid of the surface */
  double axes[3][3];    /* rows: the unit x, y, z axes of the frame in mesh coordinates */
  double variance[3];   /* the eigenvalues of C along x, y, z (mm^2): variance[2] >= variance[0] >= variance[1] */
  double third[3];      /* the third moments that decided the signs of x (proximal region) and z; third[1] = 0 */
  int ambiguous;        /* bit 0: the sign of x was not decided by the shape; bit 2: the sign of z */
  double area;
} align_frame_t;

/* The frame of m. */
int align_pca_frame(const mesh_t *m, align_frame_t *f, char err[BL_ERRLEN]);

/* M (4 by 4, row-major) maps m into its frame: the centroid to the origin, the axes onto x, y, z. */
void align_frame_matrix(const align_frame_t *f, double M[16]);

/* align_pca_frame and align_frame_matrix together. */
int align_pca(const mesh_t *m, double M[16], char err[BL_ERRLEN]);

/* Eigen-decomposition of a symmetric 3 by 3 matrix A (row-major) by Jacobi rotations: values ascending,
 * vectors[k] the unit eigenvector of values[k], forming a right-handed basis. */
void align_eigen3(const double A[9], double values[3], double vectors[3][3]);

/* 4 by 4 row-major helpers: C = A B; the inverse of a rigid or similarity transform (rotation times a
 * uniform scale, plus a translation); and p' = M p. */
void align_mat_mul(const double A[16], const double B[16], double C[16]);
void align_mat_inverse_similarity(const double M[16], double inv[16]);
void align_mat_apply(const double M[16], const double p[3], double out[3]);

#ifdef __cplusplus
}
#endif
#endif
