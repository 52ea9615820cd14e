/* align_pca: the principal-axes frame of a bone mesh, with every axis sign decided by the shape.
 *
 * Moments are those of the surface (exact integrals over the triangles, so that they do not depend on how
 * densely or evenly a scan is sampled): centroid c, covariance C = (1/A) int (p - c)(p - c)^T dA, and the
 * third moments k_d = (1/A) int ((p - c) . e_d)^3 dA along an axis e_d.
 *
 * The frame: z is the eigenvector of C of the largest eigenvalue (the long axis), x that of the middle one,
 * y that of the smallest. The signs:
 *   z   k_z < 0: the end with more surface far from the centroid points to +z (the moment rule). For the
 *       femurs (synthetic and real) that is the proximal end: the distal condyles carry less surface beyond
 *       the centroid than the proximal head, neck and trochanter, which reach farther.
 *   x   the third moment, along x, of the proximal region (the surface whose z in the frame is above
 *       0.25 of the extent from the top) is negative: the side with the bulk at greatest reach points to
 *       -x. For a femur this is the head on its neck (medial), so +x is lateral, as in synth_long_bone.h.
 *   y   z cross x (right-handed). So y is anterior for a bone of the generator's side (a right bone) and
 *       posterior for its mirror image; align_icp's mirror option tells the two apart.
 * With the rule ALIGN_PROXIMAL_PLATEAU (align_pca_frame_rule), z instead points to the end with more surface
 * within 2 % of the extent from its extreme: an articular plateau (the tibia's, the metatarsus's cotylae),
 * where the other end is rounded (condyles, trochleae, malleoli). Neither rule suits every bone: measured
 * on bonelab's bones, the moment rule puts the proximal end up on every synthetic pig femur and on all 21
 * real human femurs, but on as few as 1 in 20 synthetic chicken metatarsi (whose third moment is
 * within 0.03 of zero) and on neither real tibia; the plateau rule is right on the metatarsi (plateau ratio
 * about 2), the tibiae (4.7) and fibulae (1.35) and wrong on femurs (0.2 to 0.9), whose rounded head is
 * proximal. A plateau ratio under 1.1 does not decide.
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
  double third[3];      /* |third moments| along x (proximal region, negated) and z; third[1] = 0 */
  double plateau;       /* with the plateau rule: the larger end's area over the other's (>= 1), else 0 */
  int ambiguous;        /* bit 0: the sign of x was not decided by the shape; bit 2: the sign of z */
  double area;
} align_frame_t;

/* Which end of the long axis is proximal (goes to +z). */
typedef enum align_proximal {
  ALIGN_PROXIMAL_MOMENT = 0,  /* the third moment along z (femurs) */
  ALIGN_PROXIMAL_PLATEAU = 1, /* the end with the articular plateau (metatarsi, tibiae) */
} align_proximal_t;

/* The frame of m, by the moment rule; align_pca_frame_rule by the given rule. */
int align_pca_frame(const mesh_t *m, align_frame_t *f, char err[BL_ERRLEN]);
int align_pca_frame_rule(const mesh_t *m, align_proximal_t rule, align_frame_t *f, char err[BL_ERRLEN]);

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
