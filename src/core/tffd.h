/* tffd: triangular free-form deformation (t-FFD) of a point set by a triangular control mesh, exactly as in
 * Section 3 of the first paper ("Parameterization", "Deformation").
 *
 * For each control facet T_i = (a, b, c) the frame is (a; U, V, W) with U = b - a, V = c - a and
 * W = (U x V) / sqrt(|U x V|). A point q has the local coordinates (u, v, w) with q = a + u U + v V + w W,
 * and the weight k_i = 1 - |q - G_i| / (beta r_i) when |q - G_i| < beta r_i, else 0, where G_i is the
 * centroid of T_i and r_i = (|a - G_i| + |b - G_i| + |c - G_i|) / 3. A deformed control mesh moves q to
 *   q' = sum_i k_i (a' + u_i U' + v_i V' + w_i W') / sum_i k_i.
 * Because |W| = sqrt|U x V| scales like a length, the map reproduces every similarity (rotation, translation,
 * uniform scale) of the control mesh exactly; a general affine map is reproduced only for points on the
 * facet planes (w = 0).
 *
 * Storage is sparse: for each point, the facets with k_i > 0 (a CSR: offsets, facet indices, and per entry
 * u, v, w and the normalised weight k_i / sum k). Fallback: a point that no facet reaches (every
 * |q - G_i| >= beta r_i) is bound to the single facet with the smallest |q - G_i| / r_i, the first facet
 * that would reach it as beta grows, with weight 1; so the map stays continuous across the border of the
 * reached region, and there is never a division by zero. Such points are counted in `nunreached`.
 *
 * The deformed point is linear in the control vertices except for W: d W / d N = (I - n n^T / 2) / sqrt|N|
 * with N = U x V and n = N / |N|, and d N = [U]x dV - [V]x dU (so dN/db = -[V]x, dN/dc = [U]x,
 * dN/da = [V - U]x = [c - b]x). tffd_frame_jacobian gives these, tffd_adjoint uses them.
 *
 * Arrays: control is ncontrol by 3, facets nfacets by 3 (0-based, counter-clockwise from outside), points
 * npoints by 3. Every function that can fail returns 0 or -1 with a message in err (BL_ERRLEN bytes). */
#ifndef BONELAB_TFFD_H
#define BONELAB_TFFD_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"
#include "tffd_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tffd {
  size_t ncontrol, nfacets, npoints;
  uint32_t *facets;       /* nfacets by 3, copied */
  double *rest;           /* ncontrol by 3: the control vertices the points were bound to */
  double beta;
  size_t *offsets;        /* npoints + 1: entries of point p are offsets[p] .. offsets[p + 1] - 1 */
  uint32_t *entry_facet;  /* nnz facet indices */
  double *entry_uvwk;     /* nnz by 4: u, v, w and k / sum k */
  double *ksum;           /* npoints: sum of the paper's k_i; 0 for a point bound by the fallback */
  size_t nunreached;      /* points bound by the fallback */
} tffd_t;

/* tffd_frame (W of a facet) and tffd_frame_jacobian (with its derivatives) are in tffd_frame.h. */
/* (u, v, w) of q in the frame of (a, b, c). Returns -1 for a degenerate facet. */
int tffd_local(const double q[3], const double a[3], const double b[3], const double c[3], double uvw[3]);

/* Binds points to the control mesh. Fails on beta <= 0, an index out of range, a degenerate facet (zero
 * area), non-finite input, or out of memory. */
tffd_t *tffd_bind(const double *control, size_t ncontrol, const uint32_t *facets, size_t nfacets,
                  const double *points, size_t npoints, double beta, char err[BL_ERRLEN]);
void tffd_free(tffd_t *t);
size_t tffd_nnz(const tffd_t *t);
/* Bytes of the stored binding that one deform reads (offsets, facet indices, coefficients). */
size_t tffd_bytes(const tffd_t *t);

/* W of every facet for the given control vertices: frames is nfacets by 3. */
void tffd_frames(const tffd_t *t, const double *control, double *frames);
/* out (npoints by 3) = the deformed points, with frames from tffd_frames of the same control (OpenMP). */
void tffd_deform_frames(const tffd_t *t, const double *control, const double *frames, double *out);
/* The same, allocating the frames (nfacets by 3). Returns -1 only when out of memory. */
int tffd_deform(const tffd_t *t, const double *control, double *out, char err[BL_ERRLEN]);

/* The gradient through the map: given lambda (npoints by 3, dE/dq' of some energy E), accumulates
 * grad (ncontrol by 3) += dE/dcontrol = sum_p (dq'_p/dcontrol)^T lambda_p. scratch: nfacets by 3 doubles.
 * Serial (the cost is one pass over the entries). */
void tffd_adjoint(const tffd_t *t, const double *control, const double *lambda, double *grad,
                  double *scratch);

/* The t-FFD map of one point as a linear part and a frame part:
 * q' = sum_j lin[j] control[j] + sum_f wcoef[f] W_f(control). Writes the nonzero coefficients: up to
 * 3 * (entries of p) pairs (lin_index, lin_coef) and (entries of p) pairs (w_facet, w_coef), merged by
 * index; returns the counts through nlin and nw. Used to hand the map to a solver. */
void tffd_point_terms(const tffd_t *t, size_t p, uint32_t *lin_index, double *lin_coef, size_t *nlin,
                      uint32_t *w_facet, double *w_coef, size_t *nw);

#ifdef __cplusplus
}
#endif
#endif
