/* align_icp: rigid (optionally similarity) alignment of one mesh onto another by iterative closest points.
 *
 * Moving points are area-uniform samples of the moving surface (surface_sampling.h, a fixed seed: the same
 * meshes give the same answer). Each iteration finds their closest points on the fixed surface (closest.h,
 * exact, on Embree), drops the worst `trim` fraction of the correspondences by distance (overlap that one
 * surface lacks: holes, a cut shaft), and solves the point-to-plane step with a Huber loss of scale 1.5 times
 * the median kept distance (icp_solver.h, Ceres); normals are those of the fixed surface interpolated from
 * its vertex normals at the closest point.
 *
 * Starts: the principal-axes frames of both meshes (align_pca.h) matched under each of the 4 rotations that
 * flip two of the frame's axes (the identity, and a half turn about x, y or z), so that a sign the shape did
 * not decide well costs nothing; with `mirror`, also under the 4 reflections (a left bone on a right one).
 * Every start runs a coarse ICP on `coarse_samples` points; the start with the least trimmed RMS is refined
 * on `samples` points until the step moves less than `tolerance` (radians, and times the fixed mesh's size in
 * mm) or `max_iterations`; when several proper starts are within `ambiguity` of the best coarse RMS (a
 * nearly symmetric bone), each is refined and the one with the least sum of squared forward and backward
 * trimmed RMS wins (backward: the fixed surface's samples to the placed moving surface). A reflected start wins only when its coarse RMS is below (1 - mirror_margin) times
 * the best proper one: a nearly symmetric bone is not mirrored by chance.
 *
 * Divergence: a moving surface that does not pin the point-to-plane step (flat, thin, a few triangles: three
 * fins on one edge) lets its free directions take steps that grow without bound, and each iteration gets
 * slower as the points leave the fixed surface (issue 16: 81 s and an RMS of 3e18 mm). A run diverges when
 * the RMS distance of its kept correspondences exceeds 10 times the sum of the sizes of the two meshes (the
 * sqrt of the trace of each surface's covariance, the moving one at the current scale: no alignment, good or
 * bad, puts the points there, since every start puts the centres together), when its transform is not
 * finite, or when its scale changes tenfold. A start whose coarse run diverges is out (its start_rms is
 * infinite) and the others compete; when every start or the refinement diverges, align_icp fails with
 * "icp diverges[ from every start]: <why>". An error rather than the best transform seen: the points moved
 * off because the step is not determined, and a transform of a small RMS found on the way is one of many
 * equally good ones, not an alignment. */
#ifndef BONELAB_ALIGN_ICP_H
#define BONELAB_ALIGN_ICP_H

#include <stddef.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct align_icp_options {
  int scale;              /* also solve for a uniform scale (starting from the ratio of the sizes) */
  int mirror;             /* also try reflected starts */
  double mirror_margin;   /* 0.1 */
  double ambiguity;       /* 0.3: proper starts whose coarse RMS is within this fraction of the best are all
                           * refined, and the one with the least forward plus backward RMS is kept */
  int flips;              /* try the 4 axis flips (1); 0: only the frames as they are */
  int proximal;           /* -1 (default): both frames by align_pca's moment rule, and every flip; or an
                           * align_proximal_t: the frames by that rule, whose proximal ends are trusted, so
                           * only the starts that keep them together are tried (the frames as they are and
                           * the half turn about z, and with mirror their reflections in x and in y) */
  double trim;            /* fraction of correspondences dropped, in [0, 0.9]: 0.1 */
  int max_iterations;     /* of the refinement: 100 */
  int coarse_iterations;  /* per start: 10 */
  size_t samples;         /* 3000 */
  size_t coarse_samples;  /* 600 */
  double tolerance;       /* 1e-7 */
  const double *init;     /* 4 by 4: a start to use instead of the PCA starts, or NULL */
  int threads;            /* of the Ceres solve; closest-point queries use OpenMP */
} align_icp_options_t;

typedef struct align_icp_result {
  double transform[16];   /* maps moving onto fixed: p' = M [p; 1] */
  double rms;             /* RMS distance of the kept correspondences at the end (mm) */
  double rms_all;         /* RMS over every sample point, outliers included */
  double scale;           /* the uniform scale of transform (1 when rigid) */
  int iterations;         /* coarse and refining iterations of the kept start */
  int start;              /* 0-3: proper starts, 4-7: reflections; -1 for init */
  int mirrored;           /* det(transform) < 0 */
  int nstarts;
  double start_rms[8];    /* the coarse trimmed RMS of every start tried (INFINITY: it diverged) */
  unsigned char tried[8]; /* which starts were tried (by the options: flips, mirror, proximal, init) */
} align_icp_result_t;

void align_icp_defaults(align_icp_options_t *o);

/* Aligns moving onto fixed. fixed gets (or reuses) its closest-point index. Returns 0, or -1 with a message:
 * a mesh without area, an option out of range, a solver failure, a divergence (above). */
int align_icp(const mesh_t *moving, mesh_t *fixed, const align_icp_options_t *o, align_icp_result_t *r,
              char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
