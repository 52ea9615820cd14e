/* test_regression: least squares, polynomial and ridge maps, closed-form leave-one-out against explicit
 * refits, singular and underdetermined designs, bad input, restore. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "regression.h"
#include "test.h"

static uint64_t rng_state = 12345;
static double urand(void) { /* uniform in [-1, 1) */
  rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rng_state >> 11) / 9007199254740992.0 * 2 - 1;
}

/* n by k parameters around realistic bone sizes: p_j = 80 / (j + 1) + 5 u */
static void make_params(double *P, size_t n, size_t k) {
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < k; j++) P[i * k + j] = 80.0 / (double)(j + 1) + 5 * urand();
}

static int has_warning(const regression_t *r, const char *text) {
  for (int w = 0; w < r->nwarnings; w++)
    if (strstr(r->warnings[w], text)) return 1;
  return 0;
}

static regression_t *fit_kind(const double *P, size_t n, size_t k, const double *Y, size_t d, regression_kind_t kind,
                              int degree, double lambda) {
  regression_options_t o;
  regression_defaults(&o, kind);
  o.degree = degree;
  o.lambda = lambda;
  char err[BL_ERRLEN];
  regression_t *r = regression_fit(P, n, k, Y, d, &o, err);
  if (!r) fprintf(stderr, "fit failed: %s\n", err);
  return r;
}

static void linearRecoversAnExactMap(void) {
  enum { n = 12, k = 3, d = 4 };
  double P[n * k], Y[n * d], A[(k + 1) * d];
  make_params(P, n, k);
  for (size_t i = 0; i < (k + 1) * d; i++) A[i] = 3 * urand();
  for (size_t i = 0; i < n; i++)
    for (size_t c = 0; c < d; c++) {
      Y[i * d + c] = A[c];
      for (size_t j = 0; j < k; j++) Y[i * d + c] += A[(j + 1) * d + c] * P[i * k + j];
    }
  regression_t *r = fit_kind(P, n, k, Y, d, REGRESSION_LINEAR, 1, 0);
  CHECK(r != NULL);
  if (!r) return;
  double a[(k + 1) * d];
  CHECK(regression_linear_coefficients(r, a) == 0);
  for (size_t i = 0; i < (k + 1) * d; i++) CHECK_NEAR(a[i], A[i], 1e-9 * (1 + fabs(A[i])));
  double p[k] = {70, 45, 30}, y[d];
  regression_predict(r, p, y);
  for (size_t c = 0; c < d; c++) {
    double e = A[c] + A[d + c] * 70 + A[2 * d + c] * 45 + A[3 * d + c] * 30;
    CHECK_NEAR(y[c], e, 1e-9 * (1 + fabs(e)));
  }
  CHECK(r->rank == k);
  CHECK(r->nwarnings == 0);
  CHECK(r->fit_mse < 1e-20);
  CHECK(r->loo_mse < 1e-18);
  regression_free(r);
}

/* y = 1 + 2 p1 - p2 + 0.5 p1 p2 - 0.25 p2^2 (all degree-2 terms present) */
static double quadratic(const double *p) { return 1 + 2 * p[0] - p[1] + 0.05 * p[0] * p[1] - 0.025 * p[1] * p[1]; }

static void polyRecoversAQuadratic(void) {
  enum { n = 15, k = 2 };
  double P[n * k], Y[n];
  make_params(P, n, k);
  for (size_t i = 0; i < n; i++) Y[i] = quadratic(P + i * k);
  CHECK(regression_nterms(2, 2, 1) == 5);
  CHECK(regression_nterms(3, 2, 1) == 9);
  CHECK(regression_nterms(3, 2, 0) == 6);
  regression_t *r = fit_kind(P, n, k, Y, 1, REGRESSION_POLY, 2, 0);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(r->m == 5);
  double p[2] = {85, 36}, y;
  regression_predict(r, p, &y);
  CHECK_NEAR(y, quadratic(p), 1e-8);
  CHECK(r->loo_mse < 1e-16);
  regression_free(r);
  /* the linear fit of the same data cannot be exact */
  r = fit_kind(P, n, k, Y, 1, REGRESSION_LINEAR, 1, 0);
  CHECK(r && r->fit_mse > 1e-6);
  regression_free(r);
}

static void polyWithoutInteractionsFitsPowers(void) {
  enum { n = 14, k = 2 };
  double P[n * k], Y[n];
  make_params(P, n, k);
  for (size_t i = 0; i < n; i++) Y[i] = 0.01 * pow(P[i * k], 3) - 0.2 * P[i * k + 1] * P[i * k + 1] + 4;
  regression_options_t o;
  regression_defaults(&o, REGRESSION_POLY);
  o.degree = 3;
  o.interactions = 0;
  char err[BL_ERRLEN];
  regression_t *r = regression_fit(P, n, k, Y, 1, &o, err);
  CHECK(r && r->m == 6);
  if (!r) return;
  double p[2] = {77, 41}, y;
  regression_predict(r, p, &y);
  CHECK_NEAR(y, 0.01 * pow(77, 3) - 0.2 * 41 * 41 + 4, 1e-7);
  regression_free(r);
}

/* Noisy data: outputs linear in the parameters plus noise, so leave-one-out errors are not zero. */
static void make_noisy(double *P, double *Y, size_t n, size_t k, size_t d) {
  make_params(P, n, k);
  for (size_t i = 0; i < n; i++)
    for (size_t c = 0; c < d; c++) {
      Y[i * d + c] = 10 * (double)c + 0.3 * urand();
      for (size_t j = 0; j < k; j++) Y[i * d + c] += (0.5 + 0.1 * (double)(c + j)) * P[i * k + j];
      Y[i * d + c] += 0.002 * P[i * k] * P[i * k]; /* a little curvature for the poly case */
    }
}

/* Compares r's closed-form leave-one-out with refits on the n - 1 others, made with options o (o's center and
 * scale NULL: each refit standardises itself). */
static void check_loo_against_refits(const regression_t *r, const double *P, const double *Y, size_t n, size_t k,
                                     size_t d, const regression_options_t *o, double tol) {
  double *P1 = malloc((n - 1) * k * sizeof *P1), *Y1 = malloc((n - 1) * d * sizeof *Y1), *y = malloc(d * sizeof *y);
  for (size_t i = 0; i < n; i++) {
    for (size_t a = 0, b = 0; a < n; a++) {
      if (a == i) continue;
      memcpy(P1 + b * k, P + a * k, k * sizeof *P1);
      memcpy(Y1 + b * d, Y + a * d, d * sizeof *Y1);
      b++;
    }
    char err[BL_ERRLEN];
    regression_t *s = regression_fit(P1, n - 1, k, Y1, d, o, err);
    CHECK(s != NULL);
    if (!s) continue;
    regression_predict(s, P + i * k, y);
    for (size_t c = 0; c < d; c++) CHECK_NEAR(r->loo[i * d + c], y[c], tol * (1 + fabs(y[c])));
    regression_free(s);
  }
  free(P1);
  free(Y1);
  free(y);
}

static void looOfLeastSquaresEqualsRefits(void) {
  enum { n = 13, k = 3, d = 6 };
  double P[n * k], Y[n * d];
  make_noisy(P, Y, n, k, d);
  regression_options_t o;
  regression_defaults(&o, REGRESSION_LINEAR);
  char err[BL_ERRLEN];
  regression_t *r = regression_fit(P, n, k, Y, d, &o, err);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(r->loo_refits == 0);
  CHECK(r->loo_mse > r->fit_mse);
  check_loo_against_refits(r, P, Y, n, k, d, &o, 1e-9);
  regression_free(r);
}

static void looOfPolyEqualsRefits(void) {
  enum { n = 14, k = 2, d = 3 };
  double P[n * k], Y[n * d];
  make_noisy(P, Y, n, k, d);
  regression_options_t o;
  regression_defaults(&o, REGRESSION_POLY);
  char err[BL_ERRLEN];
  regression_t *r = regression_fit(P, n, k, Y, d, &o, err);
  CHECK(r != NULL);
  if (!r) return;
  check_loo_against_refits(r, P, Y, n, k, d, &o, 1e-8);
  regression_free(r);
}

static void looOfRidgeEqualsRefitsWithFixedStandardisation(void) {
  enum { n = 12, k = 4, d = 5 };
  double P[n * k], Y[n * d];
  make_noisy(P, Y, n, k, d);
  regression_options_t o;
  regression_defaults(&o, REGRESSION_RIDGE);
  o.lambda = 2.5;
  char err[BL_ERRLEN];
  regression_t *r = regression_fit(P, n, k, Y, d, &o, err);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(r->lambda == 2.5);
  o.center = r->center;
  o.scale = r->scale;
  check_loo_against_refits(r, P, Y, n, k, d, &o, 1e-9);
  regression_free(r);
}

static void ridgeShrinksAndLambdaZeroIsLeastSquares(void) {
  enum { n = 10, k = 3, d = 2 };
  double P[n * k], Y[n * d];
  make_noisy(P, Y, n, k, d);
  regression_t *ls = fit_kind(P, n, k, Y, d, REGRESSION_LINEAR, 1, 0);
  regression_t *r0 = fit_kind(P, n, k, Y, d, REGRESSION_RIDGE, 1, 0);
  regression_t *r1 = fit_kind(P, n, k, Y, d, REGRESSION_RIDGE, 1, 50);
  CHECK(ls && r0 && r1);
  if (ls && r0 && r1) {
    double nls = 0, n1 = 0;
    for (size_t i = 0; i < k * d; i++) {
      CHECK_NEAR(r0->coef[i], ls->coef[i], 1e-10 * (1 + fabs(ls->coef[i])));
      nls += ls->coef[i] * ls->coef[i];
      n1 += r1->coef[i] * r1->coef[i];
    }
    CHECK(n1 < nls);
    CHECK(r1->fit_mse > ls->fit_mse);
  }
  regression_free(ls);
  regression_free(r0);
  regression_free(r1);
}

static void ridgeChoosesLambdaByLeaveOneOut(void) {
  enum { n = 12, k = 5, d = 4 };
  double P[n * k], Y[n * d];
  make_noisy(P, Y, n, k, d);
  regression_t *r = fit_kind(P, n, k, Y, d, REGRESSION_RIDGE, 1, REGRESSION_LAMBDA_LOO);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(r->lambda > 0);
  /* no grid value does better than the chosen one */
  for (int t = 0; t < 41; t++) {
    double lam = (double)n * pow(10.0, -6.0 + 9.0 * t / 40);
    regression_t *s = fit_kind(P, n, k, Y, d, REGRESSION_RIDGE, 1, lam);
    CHECK(s && s->loo_mse >= r->loo_mse * (1 - 1e-12));
    regression_free(s);
  }
  regression_free(r);
}

static void singularDesignGetsTheMinimumNormSolution(void) {
  enum { n = 10, k = 3, d = 2 };
  double P[n * k], Y[n * d];
  make_params(P, n, k);
  for (size_t i = 0; i < n; i++) {
    P[i * k + 2] = 2 * P[i * k + 0] + 1; /* a combination of another parameter */
    Y[i * d] = 3 * P[i * k] + P[i * k + 1];
    Y[i * d + 1] = -P[i * k + 1];
  }
  regression_t *r = fit_kind(P, n, k, Y, d, REGRESSION_LINEAR, 1, 0);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(r->rank == 2);
  CHECK(has_warning(r, "singular"));
  CHECK(has_warning(r, "minimum-norm"));
  /* consistent inputs still predict exactly; the standardised coefficients of p1 and p3 are equal (min norm) */
  double p[3] = {82, 41, 165}, y[2];
  regression_predict(r, p, y);
  CHECK_NEAR(y[0], 3 * 82 + 41, 1e-8);
  CHECK_NEAR(y[1], -41, 1e-8);
  CHECK_NEAR(r->coef[0 * d], r->coef[2 * d], 1e-8);
  regression_free(r);
}

static void constantParameterIsReported(void) {
  enum { n = 8, k = 2 };
  double P[n * k], Y[n];
  make_params(P, n, k);
  for (size_t i = 0; i < n; i++) {
    P[i * k + 1] = 42;
    Y[i] = 2 * P[i * k] + 1;
  }
  regression_t *r = fit_kind(P, n, k, Y, 1, REGRESSION_LINEAR, 1, 0);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(has_warning(r, "parameter 2 has the same value (42) in every sample"));
  CHECK(r->coef[1] == 0);
  double p[2] = {90, 7}, y;
  regression_predict(r, p, &y);
  CHECK_NEAR(y, 181, 1e-9);
  regression_free(r);
}

static void tooFewSamplesWarnAndRefit(void) {
  enum { k = 3, d = 2 };
  double P[5 * k], Y[5 * d];
  make_noisy(P, Y, 5, k, d);
  /* n = k + 1: interpolation, every h_ii = 1 */
  regression_t *r = fit_kind(P, 4, k, Y, d, REGRESSION_LINEAR, 1, 0);
  CHECK(r != NULL);
  if (r) {
    CHECK(has_warning(r, "passes through every sample"));
    CHECK(has_warning(r, "explicit refits"));
    CHECK(r->loo_refits == 4);
    CHECK(r->fit_mse < 1e-18);
    for (size_t i = 0; i < 4 * d; i++) CHECK(isfinite(r->loo[i]));
  }
  regression_free(r);
  /* n < k + 1: underdetermined */
  r = fit_kind(P, 3, k, Y, d, REGRESSION_LINEAR, 1, 0);
  CHECK(r != NULL);
  if (r) CHECK(has_warning(r, "underdetermined"));
  regression_free(r);
  /* ridge settles it without refits */
  r = fit_kind(P, 4, k, Y, d, REGRESSION_RIDGE, 1, 1.0);
  CHECK(r && r->loo_refits == 0);
  regression_free(r);
}

static void badInputIsRefused(void) {
  double P[6] = {1, 2, 3, 4, 5, 7}, Y[3] = {1, 2, 3};
  regression_options_t o;
  char err[BL_ERRLEN];
  regression_defaults(&o, REGRESSION_LINEAR);
  CHECK(regression_fit(P, 1, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "at least 2 samples");
  P[3] = NAN;
  CHECK(regression_fit(P, 3, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "parameter 2 of sample 2 is not a finite number");
  P[3] = 4;
  Y[2] = INFINITY;
  CHECK(regression_fit(P, 3, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "output 1 of sample 3");
  Y[2] = 3;
  o.degree = 2;
  CHECK(regression_fit(P, 3, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "linear regression has degree 1");
  regression_defaults(&o, REGRESSION_RIDGE);
  o.lambda = -3;
  CHECK(regression_fit(P, 3, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "lambda must be");
  regression_defaults(&o, REGRESSION_POLY);
  o.degree = 99;
  CHECK(regression_fit(P, 3, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "degree must be 1 to");
  regression_defaults(&o, REGRESSION_LINEAR);
  double scale[2] = {1, 0};
  o.scale = scale;
  CHECK(regression_fit(P, 3, 2, Y, 1, &o, err) == NULL);
  CHECK_CONTAINS(err, "scale of parameter 2");
}

static void restoreGivesTheSamePredictions(void) {
  enum { n = 15, k = 3, d = 4 };
  double P[n * k], Y[n * d];
  make_noisy(P, Y, n, k, d);
  regression_t *r = fit_kind(P, n, k, Y, d, REGRESSION_POLY, 2, 0);
  CHECK(r != NULL);
  if (!r) return;
  double *c = malloc((r->m + 1) * d * sizeof *c);
  regression_polynomial(r, c);
  char err[BL_ERRLEN];
  regression_t *s = regression_restore(REGRESSION_POLY, 2, 1, k, d, r->center, r->scale, 0, c, err);
  CHECK(s != NULL);
  if (s) {
    CHECK(s->n == 0);
    double p[k] = {75, 42, 25}, y1[d], y2[d];
    regression_predict(r, p, y1);
    regression_predict(s, p, y2);
    for (size_t i = 0; i < d; i++) CHECK_NEAR(y1[i], y2[i], 1e-9 * (1 + fabs(y1[i])));
  }
  c[0] = NAN;
  CHECK(regression_restore(REGRESSION_POLY, 2, 1, k, d, r->center, r->scale, 0, c, err) == NULL);
  CHECK_CONTAINS(err, "not a finite number");
  free(c);
  regression_free(s);
  regression_free(r);
}

int main(void) {
  RUN(linearRecoversAnExactMap);
  RUN(polyRecoversAQuadratic);
  RUN(polyWithoutInteractionsFitsPowers);
  RUN(looOfLeastSquaresEqualsRefits);
  RUN(looOfPolyEqualsRefits);
  RUN(looOfRidgeEqualsRefitsWithFixedStandardisation);
  RUN(ridgeShrinksAndLambdaZeroIsLeastSquares);
  RUN(ridgeChoosesLambdaByLeaveOneOut);
  RUN(singularDesignGetsTheMinimumNormSolution);
  RUN(constantParameterIsReported);
  RUN(tooFewSamplesWarnAndRefit);
  RUN(badInputIsRefused);
  RUN(restoreGivesTheSamePredictions);
  return TEST_SUMMARY();
}
