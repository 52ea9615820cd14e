/* fit_solver: extern "C" wrapper of a Ceres 2.1 nonlinear least-squares solve over control-vertex positions,
 * for fitting a t-FFD lattice (src/core/tffd.h) to a target surface with fixed correspondences.
 *
 * The shim knows nothing of meshes or closest points: the caller (src/core/lattice.c) finds the
 * correspondences and hands over, for every term t, the deformed point it constrains as the t-FFD map
 *   y_t(x) = sum_l lin_coef[l] x[lin_index[l]] + sum_e w_coef[e] W_{w_facet[e]}(x),
 *   W_f = N_f / sqrt(|N_f|),  N_f = (x_b - x_a) x (x_c - x_a)  for facet f = (a, b, c),
 * a unit normal n_t and a point c_t; the residual is the point-to-plane distance r_t = n_t . (y_t - c_t),
 * robustified (Huber or Cauchy of scale loss_scale, in mm) and multiplied by weight[t]:
 *   minimise  sum_t weight_t rho(r_t^2) + regularize * sum_j |x_j - rest_j|^2.
 * The robust loss is applied as iteratively reweighted least squares, one weighting per call: each term gets
 * the weight weight_t rho'(r_t^2) at the start x, and the call minimises the weighted sum of squares. rho is
 * concave in r^2, so that sum majorises the robust one: whatever lowers it lowers the robust energy too, and
 * the caller, which calls once per round of correspondences, reweights every round.
 * Jacobians are analytic: dr/dx_j = lin_j n + sum_f w_f (dW_f/dx_j)^T n, with
 * dW/dN = (I - n_f n_f^T / 2) / sqrt|N| and dN/dx_b = -[V]x, dN/dx_c = [U]x, dN/dx_a = [c - b]x. The frames
 * and their derivatives are computed once per evaluation point for all facets (a Ceres EvaluationCallback)
 * and shared by the terms.
 * Folding. Every r_t is linear in z = (the control vertices and the frames W_f the terms use, m numbers:
 * 465 for 53 control vertices), r_t = g_t . z - d_t, so with the weights fixed the thousands of terms fold
 * exactly into m + 1 residuals: sum_t omega_t r_t^2 = |R z - y|^2 + c0 with R^T R = sum_t omega_t g_t g_t^T
 * (Cholesky), R^T y = sum_t omega_t d_t g_t, c0 = sum_t omega_t d_t^2 - |y|^2. Ceres then works on a Jacobian
 * of m + 1 rows, not one per term; the nonlinearity stays where it is, in W(x). The fold is used when m is at
 * most 1500 and smaller than the number of terms (`direct` turns it off: one residual block per term, the
 * same minimum, several times slower). Levenberg-Marquardt with dense normal equations (Cholesky) up to 500
 * control vertices, sparse ones beyond, the threads asked.
 *
 * Every entry point returns 0 or -1 with a message; no exception crosses it. */
#ifndef BONELAB_SHIM_FIT_SOLVER_H
#define BONELAB_SHIM_FIT_SOLVER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fit_problem {
  size_t ncontrol;
  double *x;                 /* ncontrol by 3: the start in, the solution out */
  const double *rest;        /* ncontrol by 3: the reference of the regulariser */
  size_t nfacets;
  const uint32_t *facets;    /* nfacets by 3 */
  size_t nterms;
  const size_t *lin_offsets; /* nterms + 1 */
  const uint32_t *lin_index; /* lin_offsets[nterms] control-vertex indices */
  const double *lin_coef;
  const size_t *w_offsets;   /* nterms + 1 */
  const uint32_t *w_facet;   /* w_offsets[nterms] facet indices */
  const double *w_coef;
  const double *normal;      /* nterms by 3, unit */
  const double *target;      /* nterms by 3 */
  const double *weight;      /* nterms, >= 0; few distinct values (one per kind of term) */
} fit_problem_t;

enum { FIT_LOSS_NONE = 0, FIT_LOSS_HUBER = 1, FIT_LOSS_CAUCHY = 2 };

typedef struct fit_solver_options {
  int loss;                  /* FIT_LOSS_* */
  double loss_scale;         /* mm: residuals beyond it count less */
  double regularize;         /* weight of the squared displacement from rest, per control vertex */
  int max_iterations;
  double function_tolerance, gradient_tolerance, parameter_tolerance;
  int threads;
  int direct;                /* 1: one residual per term, never folded (for tests and comparisons) */
} fit_solver_options_t;

typedef struct fit_solver_summary {
  int iterations;            /* Levenberg-Marquardt steps (successful and not) */
  double initial_cost, final_cost; /* Ceres' cost: half the objective above */
  int usable;                /* Ceres says the solution is usable */
  int compressed;            /* the terms were folded into one block (see below) */
  char message[256];         /* Ceres' reason for stopping */
} fit_solver_summary_t;

void fit_solver_defaults(fit_solver_options_t *o);
int fit_solve(const fit_problem_t *p, const fit_solver_options_t *o, fit_solver_summary_t *s, char *err,
              size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
