/* regression: least squares, polynomial and ridge maps by one SVD, with closed-form leave-one-out. */
#include "regression.h"

#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"

#define LOO_SINGULAR 1e-8 /* 1 - h_ii below this: the closed form divides by (nearly) zero */
#define NGRID 41

static void warn(regression_t *r, const char *fmt, ...) {
  if (r->nwarnings >= REGRESSION_MAX_WARNINGS) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->warnings[r->nwarnings++], BL_ERRLEN, fmt, ap);
  va_end(ap);
}

void regression_defaults(regression_options_t *o, regression_kind_t kind) {
  memset(o, 0, sizeof *o);
  o->kind = kind;
  o->degree = kind == REGRESSION_POLY ? 2 : 1;
  o->interactions = 1;
  o->lambda = kind == REGRESSION_RIDGE ? REGRESSION_LAMBDA_LOO : 0.0;
  o->rcond = 1e-10;
}

/* Monomials of total degree exactly t in k variables: C(t + k - 1, k - 1), or SIZE_MAX past `cap`. */
static size_t count_degree(size_t k, int t, size_t cap) {
  double c = 1;
  for (int i = 1; i <= t; i++) c = c * (double)(k - 1 + (size_t)i) / i;
  return c > (double)cap ? (size_t)-1 : (size_t)llround(c);
}

size_t regression_nterms(size_t k, int degree, int interactions) {
  if (k == 0 || degree < 1 || degree > REGRESSION_MAX_DEGREE) return 0;
  if (!interactions || degree == 1) return k <= 100000 / (size_t)degree ? k * (size_t)degree : 0;
  size_t m = 0;
  for (int t = 1; t <= degree; t++) {
    size_t c = count_degree(k, t, 100000);
    if (c == (size_t)-1 || m + c > 100000) return 0;
    m += c;
  }
  return m;
}

/* Appends every exponent vector of total degree t over variables j..k-1 (the earlier ones fixed in e). */
static void gen_degree(size_t k, size_t j, int t, int *e, int *out, size_t *l) {
  if (j == k - 1) {
    e[j] = t;
    memcpy(out + *l * k, e, k * sizeof *e);
    (*l)++;
    return;
  }
  for (int a = t; a >= 0; a--) {
    e[j] = a;
    gen_degree(k, j + 1, t - a, e, out, l);
  }
}

/* Terms in graded order: degree 1 first (z_1 .. z_k), then degree 2, ... */
static void make_exponents(size_t k, int degree, int interactions, int *out) {
  size_t l = 0;
  if (!interactions || degree == 1) {
    for (int t = 1; t <= degree; t++)
      for (size_t j = 0; j < k; j++) {
        memset(out + l * k, 0, k * sizeof *out);
        out[l * k + j] = t;
        l++;
      }
    return;
  }
  int e[64];
  int *ev = k <= 64 ? e : malloc(k * sizeof *ev);
  if (!ev) return; /* k > 64 with no memory: the caller's zeroed exponents give constant terms */
  for (int t = 1; t <= degree; t++) gen_degree(k, 0, t, ev, out, &l);
  if (ev != e) free(ev);
}

static double term_value(const int *e, const double *z, size_t k) {
  double v = 1;
  for (size_t j = 0; j < k; j++)
    for (int a = 0; a < e[j]; a++) v *= z[j];
  return v;
}

static regression_t *alloc_regression(size_t k, size_t d, size_t m, size_t n) {
  regression_t *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->k = k;
  r->d = d;
  r->m = m;
  r->n = n;
  r->center = malloc(k * sizeof *r->center);
  r->scale = malloc(k * sizeof *r->scale);
  r->exponents = calloc(m * k, sizeof *r->exponents);
  r->term_mean = calloc(m, sizeof *r->term_mean);
  r->intercept = calloc(d, sizeof *r->intercept);
  r->coef = calloc(m * d, sizeof *r->coef);
  int ok = r->center && r->scale && r->exponents && r->term_mean && r->intercept && r->coef;
  if (n) {
    r->y = calloc(n * d, sizeof *r->y);
    r->fitted = calloc(n * d, sizeof *r->fitted);
    r->loo = calloc(n * d, sizeof *r->loo);
    r->hat = calloc(n, sizeof *r->hat);
    ok = ok && r->y && r->fitted && r->loo && r->hat;
  }
  if (!ok) {
    regression_free(r);
    return NULL;
  }
  return r;
}

void regression_free(regression_t *r) {
  if (!r) return;
  free(r->center);
  free(r->scale);
  free(r->exponents);
  free(r->term_mean);
  free(r->intercept);
  free(r->coef);
  free(r->y);
  free(r->fitted);
  free(r->loo);
  free(r->hat);
  free(r);
}

static int check_options(const regression_options_t *o, size_t k, char err[BL_ERRLEN]) {
  if (o->kind != REGRESSION_LINEAR && o->kind != REGRESSION_POLY && o->kind != REGRESSION_RIDGE) {
    snprintf(err, BL_ERRLEN, "unknown regression kind %d", (int)o->kind);
    return -1;
  }
  if (o->kind == REGRESSION_LINEAR && o->degree != 1) {
    snprintf(err, BL_ERRLEN, "a linear regression has degree 1 (got %d): use kind poly", o->degree);
    return -1;
  }
  if (o->degree < 1 || o->degree > REGRESSION_MAX_DEGREE) {
    snprintf(err, BL_ERRLEN, "degree must be 1 to %d (got %d)", REGRESSION_MAX_DEGREE, o->degree);
    return -1;
  }
  if (o->kind == REGRESSION_RIDGE ? !(o->lambda >= 0 || o->lambda == REGRESSION_LAMBDA_LOO) || !isfinite(o->lambda)
                                  : o->lambda != 0) {
    snprintf(err, BL_ERRLEN, o->kind == REGRESSION_RIDGE ? "lambda must be a finite number >= 0 (got %g)"
                                                         : "lambda is for kind ridge (got %g)", o->lambda);
    return -1;
  }
  if (!(o->rcond >= 0 && o->rcond < 1)) {
    snprintf(err, BL_ERRLEN, "rcond must be in [0, 1) (got %g)", o->rcond);
    return -1;
  }
  if (regression_nterms(k, o->degree, o->interactions) == 0) {
    snprintf(err, BL_ERRLEN, "too many terms: %zu parameters at degree %d", k, o->degree);
    return -1;
  }
  for (size_t j = 0; j < k; j++) {
    if (o->center && !isfinite(o->center[j])) {
      snprintf(err, BL_ERRLEN, "center of parameter %zu is not finite", j + 1);
      return -1;
    }
    if (o->scale && !(o->scale[j] > 0 && isfinite(o->scale[j]))) {
      snprintf(err, BL_ERRLEN, "scale of parameter %zu must be a finite number > 0 (got %g)", j + 1, o->scale[j]);
      return -1;
    }
  }
  return 0;
}

/* The fit proper. Y and P row-major; want_loo 0 skips leave-one-out (for the explicit refits). */
static regression_t *fit(const double *P, size_t n, size_t k, const double *Y, size_t d,
                         const regression_options_t *o, int want_loo, char err[BL_ERRLEN]);

/* Leave-one-out of sample i by refitting on the others with r's standardisation and lambda. */
static int refit_without(const regression_t *r, const double *P, const double *Y, size_t i, double *y,
                         char err[BL_ERRLEN]) {
  size_t n = r->n, k = r->k, d = r->d;
  arena_t ar = ARENA_INIT;
  double *P1 = arena_alloc(&ar, (n - 1) * k, sizeof *P1), *Y1 = arena_alloc(&ar, (n - 1) * d, sizeof *Y1);
  if (ar.failed) {
    arena_free(&ar);
    snprintf(err, BL_ERRLEN, "not enough memory");
    return -1;
  }
  for (size_t a = 0, b = 0; a < n; a++) {
    if (a == i) continue;
    memcpy(P1 + b * k, P + a * k, k * sizeof *P1);
    memcpy(Y1 + b * d, Y + a * d, d * sizeof *Y1);
    b++;
  }
  regression_options_t o;
  regression_defaults(&o, r->kind);
  o.degree = r->degree;
  o.interactions = r->interactions;
  o.lambda = r->lambda;
  o.center = r->center;
  o.scale = r->scale;
  regression_t *s = fit(P1, n - 1, k, Y1, d, &o, 0, err);
  arena_free(&ar);
  if (!s) return -1;
  regression_predict(s, P + i * k, y);
  regression_free(s);
  return 0;
}

/* The scratch of one fit: the centred design and its SVD, and the linear smoother's values. Column-major. */
typedef struct fit_work {
  size_t n, k, d, m, q, rank;  /* samples, parameters, outputs, terms, min(n, m), rank of the design */
  double *T;                   /* n by m: the centred terms (dgesvd overwrites them) */
  double *Yc;                  /* n by d: the centred outputs */
  double *s, *U, *VT, *superb; /* the thin SVD T = U diag(s) VT: q, n by q, q by m; dgesvd's q - 1 */
  double *UtY;                 /* q by d: U' Yc on the first rank rows, 0 below */
  double *g;                   /* q shrink factors s^2 / (s^2 + lambda) */
  double *fitc, *h;            /* n by d centred fitted values; n hat values h_ii */
  double *z;                   /* k: one standardised parameter vector */
} fit_work_t;

static void work_alloc(fit_work_t *w, arena_t *a, size_t n, size_t k, size_t d, size_t m) {
  size_t q = n < m ? n : m;
  *w = (fit_work_t){.n = n, .k = k, .d = d, .m = m, .q = q};
  w->T = arena_alloc(a, n * m, sizeof *w->T);
  w->Yc = arena_alloc(a, n * d, sizeof *w->Yc);
  w->s = arena_alloc(a, q, sizeof *w->s);
  w->U = arena_alloc(a, n * q, sizeof *w->U);
  w->VT = arena_alloc(a, q * m, sizeof *w->VT);
  w->superb = arena_alloc(a, q > 1 ? q : 2, sizeof *w->superb);
  w->UtY = arena_alloc(a, q * d, sizeof *w->UtY);
  w->g = arena_alloc(a, q, sizeof *w->g);
  w->fitc = arena_alloc(a, n * d, sizeof *w->fitc);
  w->h = arena_alloc(a, n, sizeof *w->h);
  w->z = arena_alloc(a, k, sizeof *w->z);
}

/* Leave-one-out mean squared error (over n d) of the smoother with w->g; fills w->h and w->fitc. */
static double loo_mse(fit_work_t *w) {
  size_t n = w->n, d = w->d, q = w->q;
  const double *U = w->U, *UtY = w->UtY, *g = w->g, *Yc = w->Yc;
  double *fitc = w->fitc, *h = w->h;
  for (size_t i = 0; i < n; i++) {
    double hi = 1.0 / (double)n;
    for (size_t j = 0; j < q; j++) hi += U[i + j * n] * U[i + j * n] * g[j];
    h[i] = hi;
  }
  double sse = 0;
  int singular = 0;
  for (size_t c = 0; c < d; c++)
    for (size_t i = 0; i < n; i++) {
      double f = 0;
      for (size_t j = 0; j < q; j++) f += U[i + j * n] * g[j] * UtY[j + c * q];
      fitc[i + c * n] = f;
      double den = 1 - h[i];
      if (den < LOO_SINGULAR) {
        singular = 1;
        continue;
      }
      double e = (Yc[i + c * n] - f) / den;
      sse += e * e;
    }
  return singular ? INFINITY : sse / (double)(n * d);
}

/* r->center and r->scale: the given ones, or the samples' mean and standard deviation (1 for a constant). */
static void standardise(regression_t *r, const double *P, const regression_options_t *o, int want_loo) {
  size_t n = r->n, k = r->k;
  for (size_t j = 0; j < k; j++) {
    double mean = 0, ss = 0;
    for (size_t i = 0; i < n; i++) mean += P[i * k + j];
    mean /= (double)n;
    for (size_t i = 0; i < n; i++) ss += (P[i * k + j] - mean) * (P[i * k + j] - mean);
    double sd = sqrt(ss / (double)(n - 1));
    r->center[j] = o->center ? o->center[j] : mean;
    if (o->scale) {
      r->scale[j] = o->scale[j];
    } else if (sd > 1e-12 * fmax(1.0, fabs(mean))) {
      r->scale[j] = sd;
    } else {
      r->scale[j] = 1;
      if (want_loo)
        warn(r, "parameter %zu has the same value (%g) in every sample: it cannot be fitted, its terms get "
                "zero coefficients", j + 1, mean);
    }
  }
}

/* The centred terms w->T (and their means r->term_mean), the centred outputs w->Yc (and r->intercept). */
static void centre(regression_t *r, fit_work_t *w, const double *P, const double *Y) {
  size_t n = w->n, k = w->k, d = w->d, m = w->m;
  double *T = w->T, *z = w->z;
  for (size_t i = 0; i < n; i++) {
    for (size_t j = 0; j < k; j++) z[j] = (P[i * k + j] - r->center[j]) / r->scale[j];
    for (size_t l = 0; l < m; l++) T[i + l * n] = term_value(r->exponents + l * k, z, k);
  }
  for (size_t l = 0; l < m; l++) {
    double mean = 0;
    for (size_t i = 0; i < n; i++) mean += T[i + l * n];
    mean /= (double)n;
    r->term_mean[l] = mean;
    for (size_t i = 0; i < n; i++) T[i + l * n] -= mean;
  }
  for (size_t c = 0; c < d; c++) {
    double mean = 0;
    for (size_t i = 0; i < n; i++) mean += Y[i * d + c];
    mean /= (double)n;
    r->intercept[c] = mean;
    for (size_t i = 0; i < n; i++) w->Yc[i + c * n] = Y[i * d + c] - mean;
  }
}

/* The SVD of the centred terms, its rank (singular values above rcond times the largest) and U' Yc. */
static int decompose(fit_work_t *w, double rcond, char err[BL_ERRLEN]) {
  size_t n = w->n, d = w->d, m = w->m, q = w->q;
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'S', 'S', (lapack_int)n, (lapack_int)m, w->T, (lapack_int)n,
                                   w->s, w->U, (lapack_int)n, w->VT, (lapack_int)q, w->superb);
  if (info != 0) {
    snprintf(err, BL_ERRLEN, "the singular value decomposition failed (dgesvd info %d)", (int)info);
    return -1;
  }
  size_t rank = 0;
  for (size_t j = 0; j < q; j++)
    if (w->s[j] > 0 && w->s[j] > rcond * w->s[0]) rank++;
  w->rank = rank;
  for (size_t c = 0; c < d; c++)
    for (size_t j = 0; j < q; j++) {
      double v = 0;
      if (j < rank)
        for (size_t i = 0; i < n; i++) v += w->U[i + j * n] * w->Yc[i + c * n];
      w->UtY[j + c * q] = v;
    }
  return 0;
}

/* The ridge penalty: the given one (0 unless ridge), or the least leave-one-out error on a grid of NGRID
 * values from n 1e-6 to n 1e3, with a warning when the best is at an end of the grid or there is none. */
static double choose_lambda(regression_t *r, fit_work_t *w, const regression_options_t *o) {
  double lambda = o->kind == REGRESSION_RIDGE ? o->lambda : 0;
  if (lambda != REGRESSION_LAMBDA_LOO) return lambda;
  size_t n = w->n;
  double best = INFINITY;
  int besti = -1;
  for (int t = 0; t < NGRID; t++) {
    double lam = (double)n * pow(10.0, -6.0 + 9.0 * t / (NGRID - 1));
    for (size_t j = 0; j < w->q; j++) w->g[j] = j < w->rank ? w->s[j] * w->s[j] / (w->s[j] * w->s[j] + lam) : 0;
    double e = loo_mse(w);
    if (e < best) {
      best = e;
      besti = t;
      lambda = lam;
    }
  }
  if (besti < 0) {
    lambda = (double)n;
    warn(r, "lambda by leave-one-out: no value of the grid gives finite leave-one-out errors; lambda = n = %zu "
            "used", n);
  } else if (besti == 0 || besti == NGRID - 1) {
    warn(r, "lambda by leave-one-out: the best value, %g, is at the %s end of the grid (n 1e-6 to n 1e3)",
         lambda, besti == 0 ? "lower" : "upper");
  }
  return lambda;
}

/* The shrink factors w->g for r->lambda, and the coefficients B = V diag(s / (s^2 + lambda)) U' Yc. */
static void coefficients(regression_t *r, fit_work_t *w) {
  size_t d = w->d, m = w->m, q = w->q, rank = w->rank;
  double lambda = r->lambda;
  const double *s = w->s;
  for (size_t j = 0; j < q; j++) {
    double s2 = s[j] * s[j];
    w->g[j] = j < rank ? s2 / (s2 + lambda) : 0;
  }
  for (size_t l = 0; l < m; l++)
    for (size_t c = 0; c < d; c++) {
      double v = 0;
      for (size_t j = 0; j < rank; j++) v += w->VT[j + l * q] * (s[j] / (s[j] * s[j] + lambda)) * w->UtY[j + c * q];
      r->coef[l * d + c] = v;
    }
}

/* What the user should know about the design: underdetermined, interpolating, singular. */
static void warn_design(regression_t *r, size_t rank) {
  size_t n = r->n, m = r->m;
  double lambda = r->lambda;
  if (n < m + 1)
    warn(r, "%zu samples for %zu coefficients (%zu terms and the intercept): the system is underdetermined; "
            "%s (use fewer parameters, a lower degree or more samples)", n, m + 1, m,
         lambda > 0 ? "the ridge penalty picks the solution" : "minimum-norm least-squares solution");
  else if (n == m + 1)
    warn(r, "%zu samples for %zu coefficients: the fit passes through every sample, so the fit error says "
            "nothing; leave-one-out refits are underdetermined (%s)", n, m + 1,
         lambda > 0 ? "ridge" : "minimum-norm");
  if (rank < (m < n - 1 ? m : n - 1))
    warn(r, "the design is singular: the %zu centred terms have rank %zu (a parameter is constant or a "
            "combination of others); %s", m, rank,
         lambda > 0 ? "the ridge penalty makes the solution unique"
                    : "minimum-norm least-squares solution (or use kind = \"ridge\")");
}

/* The fitted values, hat values and leave-one-out predictions (closed form, or explicit refits where
 * h_ii = 1), and the two mean squared errors. */
static int fitted_and_loo(regression_t *r, fit_work_t *w, const double *P, const double *Y, int want_loo,
                          char err[BL_ERRLEN]) {
  size_t n = w->n, d = w->d;
  const double *h = w->h;
  (void)loo_mse(w);
  double fsse = 0, lsse = 0;
  memcpy(r->hat, h, n * sizeof *h);
  for (size_t i = 0; i < n; i++)
    for (size_t c = 0; c < d; c++) {
      double f = r->intercept[c] + w->fitc[i + c * n], y = Y[i * d + c];
      r->fitted[i * d + c] = f;
      fsse += (y - f) * (y - f);
      r->loo[i * d + c] = 1 - h[i] >= LOO_SINGULAR ? y - (y - f) / (1 - h[i]) : NAN;
    }
  if (want_loo) {
    for (size_t i = 0; i < n; i++) {
      if (1 - h[i] >= LOO_SINGULAR) continue;
      if (refit_without(r, P, Y, i, r->loo + i * d, err) != 0) return -1;
      r->loo_refits++;
    }
    if (r->loo_refits)
      warn(r, "leave-one-out: %zu of %zu samples have h_ii = 1 (each alone determines part of the fit); their "
              "predictions come from explicit refits without them", r->loo_refits, n);
    for (size_t i = 0; i < n * d; i++) lsse += (r->loo[i] - Y[i]) * (r->loo[i] - Y[i]);
  }
  r->fit_mse = fsse / (double)(n * d);
  r->loo_mse = want_loo ? lsse / (double)(n * d) : NAN;
  return 0;
}

static regression_t *fit(const double *P, size_t n, size_t k, const double *Y, size_t d,
                         const regression_options_t *o, int want_loo, char err[BL_ERRLEN]) {
  size_t m = regression_nterms(k, o->degree, o->interactions);
  regression_t *r = alloc_regression(k, d, m, n), *out = NULL;
  arena_t a = ARENA_INIT;
  fit_work_t w;
  work_alloc(&w, &a, n, k, d, m);
  if (!r || a.failed) {
    snprintf(err, BL_ERRLEN, "not enough memory");
    goto done;
  }
  r->kind = o->kind;
  r->degree = o->degree;
  r->interactions = o->interactions;
  make_exponents(k, o->degree, o->interactions, r->exponents);
  memcpy(r->y, Y, n * d * sizeof *Y);
  standardise(r, P, o, want_loo);
  centre(r, &w, P, Y);
  if (decompose(&w, o->rcond, err) != 0) goto done;
  r->rank = w.rank;
  r->lambda = choose_lambda(r, &w, o);
  coefficients(r, &w);
  if (want_loo) warn_design(r, w.rank);
  if (fitted_and_loo(r, &w, P, Y, want_loo, err) != 0) goto done;
  out = r;
  r = NULL;
done:
  regression_free(r);
  arena_free(&a);
  return out;
}

regression_t *regression_fit(const double *P, size_t n, size_t k, const double *Y, size_t d,
                             const regression_options_t *o, char err[BL_ERRLEN]) {
  if (n < 2 || k < 1 || d < 1) {
    snprintf(err, BL_ERRLEN, "a regression needs at least 2 samples, 1 parameter and 1 output (got %zu, %zu, %zu)",
             n, k, d);
    return NULL;
  }
  if (check_options(o, k, err) != 0) return NULL;
  for (size_t i = 0; i < n * k; i++)
    if (!isfinite(P[i])) {
      snprintf(err, BL_ERRLEN, "parameter %zu of sample %zu is not a finite number (%g)", i % k + 1, i / k + 1, P[i]);
      return NULL;
    }
  for (size_t i = 0; i < n * d; i++)
    if (!isfinite(Y[i])) {
      snprintf(err, BL_ERRLEN, "output %zu of sample %zu is not a finite number (%g)", i % d + 1, i / d + 1, Y[i]);
      return NULL;
    }
  return fit(P, n, k, Y, d, o, 1, err);
}

void regression_predict(const regression_t *r, const double *p, double *y) {
  size_t k = r->k, d = r->d;
  double zs[16];
  double *z = k <= 16 ? zs : malloc(k * sizeof *z);
  if (!z) { /* no memory for a long parameter vector: the mean prediction, never garbage */
    memcpy(y, r->intercept, d * sizeof *y);
    return;
  }
  for (size_t j = 0; j < k; j++) z[j] = (p[j] - r->center[j]) / r->scale[j];
  memcpy(y, r->intercept, d * sizeof *y);
  for (size_t l = 0; l < r->m; l++) {
    double t = term_value(r->exponents + l * k, z, k) - r->term_mean[l];
    for (size_t c = 0; c < d; c++) y[c] += r->coef[l * d + c] * t;
  }
  if (z != zs) free(z);
}

void regression_polynomial(const regression_t *r, double *c) {
  size_t d = r->d;
  memcpy(c, r->intercept, d * sizeof *c);
  for (size_t l = 0; l < r->m; l++)
    for (size_t a = 0; a < d; a++) {
      c[a] -= r->coef[l * d + a] * r->term_mean[l];
      c[(l + 1) * d + a] = r->coef[l * d + a];
    }
}

int regression_linear_coefficients(const regression_t *r, double *a) {
  if (r->degree != 1) return -1;
  size_t d = r->d, k = r->k;
  regression_polynomial(r, a); /* rows 1..k are the coefficients of z_j = (p_j - c_j) / s_j */
  for (size_t j = 0; j < k; j++)
    for (size_t c = 0; c < d; c++) {
      double b = a[(j + 1) * d + c] / r->scale[j];
      a[(j + 1) * d + c] = b;
      a[c] -= b * r->center[j];
    }
  return 0;
}

regression_t *regression_restore(regression_kind_t kind, int degree, int interactions, size_t k, size_t d,
                                 const double *center, const double *scale, double lambda, const double *c,
                                 char err[BL_ERRLEN]) {
  regression_options_t o;
  regression_defaults(&o, kind);
  o.degree = degree;
  o.interactions = interactions;
  o.lambda = kind == REGRESSION_RIDGE ? lambda : 0;
  o.center = center;
  o.scale = scale;
  if (k < 1 || d < 1) {
    snprintf(err, BL_ERRLEN, "a regression needs at least 1 parameter and 1 output (got %zu, %zu)", k, d);
    return NULL;
  }
  if (!center || !scale) {
    snprintf(err, BL_ERRLEN, "a restored regression needs its center and scale");
    return NULL;
  }
  if (check_options(&o, k, err) != 0) return NULL;
  size_t m = regression_nterms(k, degree, interactions);
  for (size_t i = 0; i < (m + 1) * d; i++)
    if (!isfinite(c[i])) {
      snprintf(err, BL_ERRLEN, "coefficient %zu is not a finite number", i + 1);
      return NULL;
    }
  regression_t *r = alloc_regression(k, d, m, 0);
  if (!r) {
    snprintf(err, BL_ERRLEN, "not enough memory");
    return NULL;
  }
  r->kind = kind;
  r->degree = degree;
  r->interactions = interactions;
  r->lambda = o.lambda;
  r->rank = m;
  r->fit_mse = r->loo_mse = NAN;
  make_exponents(k, degree, interactions, r->exponents);
  memcpy(r->center, center, k * sizeof *center);
  memcpy(r->scale, scale, k * sizeof *scale);
  memcpy(r->intercept, c, d * sizeof *c);
  memcpy(r->coef, c + d, m * d * sizeof *c);
  return r;
}
