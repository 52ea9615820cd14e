/* icp_solver: extern "C" wrapper of the Ceres 2.1 solve of one ICP step: the rigid motion (optionally with a
 * uniform scale) that best brings moving points onto the tangent planes of their correspondences.
 *
 * The shim knows nothing of meshes: the caller (src/core/align_icp.c) finds the correspondences. For point
 * p_i, its target q_i on the fixed surface and the unit normal n_i there, the residual is the point-to-plane
 * distance
 *   r_i = sqrt(w_i) n_i . (T(p_i) - q_i),   T(p) = s R (p - c) + c + t,
 * with R an angle-axis rotation, t a translation, s = exp(log_s) (held at 1 unless `scale`), and c a fixed
 * centre (the centroid of the points: it decouples rotation from translation and keeps the normal equations
 * well conditioned). The objective is sum_i rho(r_i^2) with a Huber or Cauchy loss of scale loss_scale (mm).
 * The caller composes the step with its current transform, so w stays small and angle-axis has no
 * singularity in reach. Derivatives by Ceres' automatic differentiation (one 1-residual block per point,
 * so that the loss applies per point); Levenberg-Marquardt on dense normal equations (7 unknowns at most).
 *
 * Every entry point returns 0 or -1 with a message; no exception crosses it. */
#ifndef BONELAB_SHIM_ICP_SOLVER_H
#define BONELAB_SHIM_ICP_SOLVER_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct icp_problem {
  size_t n;
  const double *points;   /* n by 3: moving points (already under the current transform) */
  const double *targets;  /* n by 3: their closest points on the fixed surface */
  const double *normals;  /* n by 3: unit normals of the fixed surface at the targets */
  const double *weights;  /* n values >= 0 (the surface area each point stands for), or NULL for 1 */
  double centre[3];       /* c above */
} icp_problem_t;

enum { ICP_LOSS_NONE = 0, ICP_LOSS_HUBER = 1, ICP_LOSS_CAUCHY = 2 };

typedef struct icp_solver_options {
  int scale;              /* also solve for a uniform scale */
  int loss;               /* ICP_LOSS_* */
  double loss_scale;      /* mm: residuals beyond it count less */
  int max_iterations;     /* Levenberg-Marquardt steps */
  int threads;
} icp_solver_options_t;

typedef struct icp_solver_summary {
  int iterations;
  double initial_cost, final_cost; /* Ceres' cost: half the objective */
  int usable;
  char message[256];
} icp_solver_summary_t;

void icp_solver_defaults(icp_solver_options_t *o); /* rigid, Huber of 1 mm, 20 steps, 1 thread */

/* Solves for T; delta receives it as a 4 by 4 row-major matrix, p' = delta [p; 1]. */
int icp_solve(const icp_problem_t *p, const icp_solver_options_t *o, double delta[16], icp_solver_summary_t *s,
              char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
