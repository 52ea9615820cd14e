/* regression: maps from k parameters to d outputs (the control-vertex coordinates of a lattice) learnt from
 * n samples: the first paper's "Deriving the Mapping between the Parameters and Control Mesh Vertices",
 * V_r = A P with an intercept, and the polynomial and ridge variants it suggests.
 *
 * Model. The inputs are standardised, z_j = (p_j - center_j) / scale_j (by default the samples' mean and
 * standard deviation), and expanded into m terms t(z): the monomials of total degree 1..degree (every
 * product when `interactions`, else the powers z_j^e of each parameter alone; degree 1 gives t = z). Each
 * output is y = b_0 + sum_l B_l (t_l(z) - tbar_l) with tbar the terms' mean over the samples. B minimises
 *   |Yc - Tc B|^2 + lambda |B|^2        (Tc, Yc: the centred terms and outputs; the intercept is not penalised)
 * solved through the singular value decomposition Tc = U S V' (LAPACKE dgesvd):
 *   B = V diag(s / (s^2 + lambda)) U' Yc,   b_0 = mean(Y).
 * Singular values below rcond times the largest are dropped, so a singular design (fewer samples than terms,
 * a constant or duplicated parameter) gets the minimum-norm least-squares solution, as dgelsd would give.
 *
 * Leave-one-out in closed form. The fit is a linear smoother Yhat = H Y with
 *   H = 1/n 1 1' + U diag(s^2 / (s^2 + lambda)) U',
 * the hat matrix of [1 T] (T'T + diag(0, lambda I))^-1 [1 T]', so the prediction for sample i from the
 * other n - 1 samples is y_i + r_i / (1 - h_ii), r_i the residual (Sherman-Morrison): no refits. For
 * least squares (lambda = 0) this equals refitting without sample i with its own standardisation (the span
 * of the terms does not change under the per-parameter affine maps of standardising). For ridge it equals
 * the refit with the standardisation of all n samples held fixed (pass center and scale to refit by hand).
 * Where 1 - h_ii < 1e-8 (sample i alone determines part of the fit, e.g. n <= m + 1), the formula divides
 * by zero: that sample's leave-one-out prediction comes from an explicit refit without it, and a warning
 * says so.
 *
 * Choosing lambda (lambda = REGRESSION_LAMBDA_LOO): the value of the grid n * 10^(-6 + 9 i / 40),
 * i = 0..40, with the least leave-one-out mean squared error over every output. The leave-one-out errors
 * reported for that lambda are then optimistic (the choice saw every sample).
 *
 * Errors: functions that can fail return NULL or -1 with a lower-case message in err (BL_ERRLEN bytes).
 * Warnings (the fit is done but may not mean what it seems) are kept with the regression. */
#ifndef BONELAB_REGRESSION_H
#define BONELAB_REGRESSION_H

#include <stddef.h>

#include "mesh.h" /* BL_ERRLEN */

#ifdef __cplusplus
extern "C" {
#endif

#define REGRESSION_LAMBDA_LOO (-1.0)
#define REGRESSION_MAX_WARNINGS 8
#define REGRESSION_MAX_DEGREE 8

typedef enum regression_kind { REGRESSION_LINEAR = 0, REGRESSION_POLY = 1, REGRESSION_RIDGE = 2 } regression_kind_t;

typedef struct regression_options {
  regression_kind_t kind;
  int degree;            /* linear: 1; poly: >= 1 (default 2); ridge: >= 1 (default 1) */
  int interactions;      /* poly and ridge of degree > 1: 1 every product of parameters (default), 0 powers only */
  double lambda;         /* ridge: >= 0, or REGRESSION_LAMBDA_LOO; linear and poly: 0 */
  double rcond;          /* relative singular value cut (default 1e-10) */
  const double *center;  /* k values or NULL: the samples' means */
  const double *scale;   /* k values (> 0) or NULL: the samples' standard deviations (n - 1) */
} regression_options_t;

typedef struct regression {
  regression_kind_t kind;
  int degree, interactions;
  size_t k, d, m;        /* parameters, outputs, terms (the intercept not counted) */
  double *center, *scale;/* k each */
  int *exponents;        /* m by k: term l is prod_j z_j^exponents[l k + j] */
  double *term_mean;     /* m: tbar */
  double *intercept;     /* d: b_0 */
  double *coef;          /* m by d: B, row l for term l */
  double lambda;         /* the penalty used (the chosen one for REGRESSION_LAMBDA_LOO) */
  size_t rank;           /* of the centred terms, after the rcond cut */
  /* Training results; n == 0 and NULL arrays for a regression made by regression_restore. */
  size_t n;
  double *y;             /* n by d: the training outputs */
  double *fitted;        /* n by d */
  double *loo;           /* n by d: the prediction of sample i by the fit without it */
  double *hat;           /* n: h_ii */
  size_t loo_refits;     /* samples whose leave-one-out needed an explicit refit */
  double fit_mse, loo_mse; /* mean over n d of the squared residuals and leave-one-out errors */
  int nwarnings;
  char warnings[REGRESSION_MAX_WARNINGS][BL_ERRLEN];
} regression_t;

void regression_defaults(regression_options_t *o, regression_kind_t kind);

/* The number of terms of k parameters at a degree (with or without interactions), or 0 when the degree is
 * out of 1..REGRESSION_MAX_DEGREE or the count would exceed 100000. */
size_t regression_nterms(size_t k, int degree, int interactions);

/* Fits the map. P: n by k (row-major, sample i's parameters in row i), Y: n by d. Needs n >= 2, k >= 1,
 * d >= 1, finite values. Fails on bad sizes, non-finite values, bad options, no memory. */
regression_t *regression_fit(const double *P, size_t n, size_t k, const double *Y, size_t d,
                             const regression_options_t *o, char err[BL_ERRLEN]);

/* y (d values) for the parameters p (k values, finite). */
void regression_predict(const regression_t *r, const double *p, double *y);

/* The fitted map as a polynomial in the standardised inputs z, with uncentred terms:
 * y = c_0 + sum_l c_l t_l(z); c is (m + 1) by d, row 0 the constant. */
void regression_polynomial(const regression_t *r, double *c);

/* Degree 1 only: the map in the original units, y = a_0 + sum_j a_j p_j; a is (k + 1) by d, row 0 the
 * intercept (the paper's A, transposed). -1 for degree > 1. */
int regression_linear_coefficients(const regression_t *r, double *a);

/* Rebuilds a fitted map from what regression_polynomial and the options give (for saved models): no
 * training results (n = 0). c is (m + 1) by d with m = regression_nterms(k, degree, interactions). */
regression_t *regression_restore(regression_kind_t kind, int degree, int interactions, size_t k, size_t d,
                                 const double *center, const double *scale, double lambda, const double *c,
                                 char err[BL_ERRLEN]);

void regression_free(regression_t *r);

#ifdef __cplusplus
}
#endif
#endif
