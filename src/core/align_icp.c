/* align_icp: the ICP loop; see align_icp.h. */
#include "align_icp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "align_pca.h"
#include "closest.h"
#include "icp_solver.h"
#include "mesh_geometry.h"
#include "surface_sampling.h"

void align_icp_defaults(align_icp_options_t *o) {
  memset(o, 0, sizeof *o);
  o->mirror_margin = 0.1;
  o->flips = 1;
  o->trim = 0.1;
  o->max_iterations = 100;
  o->coarse_iterations = 10;
  o->samples = 3000;
  o->coarse_samples = 600;
  o->tolerance = 1e-7;
  o->threads = 1;
}

typedef struct work {
  closest_index_t *ix;
  const mesh_t *fixed;
  const double *fnormals;  /* fixed's vertex normals */
  double size;             /* sqrt of the trace of the fixed surface's covariance: mm */
  size_t n;
  const double *src;       /* n by 3 sample points of moving */
  double *x, *q, *nq, *d, *sorted; /* n by 3, n by 3, n by 3, n, n */
  closest_hit_t *hits;
} work_t;

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Correspondences of the points under T: fills w->x, q, nq, d; compacts the kept ones to the front and
 * returns how many; rms (kept) and rms_all; the median kept distance in *median. */
static size_t correspond(work_t *w, const double T[16], double trim, double *rms, double *rms_all, double *median) {
  for (size_t i = 0; i < w->n; i++) align_mat_apply(T, w->src + 3 * i, w->x + 3 * i);
  closest_batch(w->ix, w->x, w->n, 0, w->hits);
  double all = 0;
  for (size_t i = 0; i < w->n; i++) {
    w->d[i] = w->sorted[i] = w->hits[i].distance;
    all += w->d[i] * w->d[i];
  }
  *rms_all = sqrt(all / (double)w->n);
  qsort(w->sorted, w->n, sizeof *w->sorted, cmp_double);
  size_t keep = (size_t)ceil((1 - trim) * (double)w->n);
  if (keep < 1) keep = 1;
  if (keep > w->n) keep = w->n;
  double cut = w->sorted[keep - 1];
  *median = w->sorted[(keep - 1) / 2];
  size_t k = 0;
  double ss = 0;
  for (size_t i = 0; i < w->n && k < keep; i++) {
    if (w->d[i] > cut) continue;
    const closest_hit_t *h = w->hits + i;
    const uint32_t *f = w->fixed->faces + 3 * h->face;
    double nv[3] = {0, 0, 0};
    for (int c = 0; c < 3; c++)
      for (int a = 0; a < 3; a++) nv[a] += h->bary[c] * w->fnormals[3 * f[c] + a];
    double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    if (!(len > 1e-12)) {
      mesh_face_normal(w->fixed, h->face, nv);
      len = 1;
    }
    for (int a = 0; a < 3; a++) {
      w->x[3 * k + a] = w->x[3 * i + a];
      w->q[3 * k + a] = h->point[a];
      w->nq[3 * k + a] = nv[a] / len;
    }
    ss += w->d[i] * w->d[i];
    k++;
  }
  *rms = sqrt(ss / (double)k);
  return k;
}

/* ICP from T (updated in place) for at most maxit iterations; returns the iterations done, or -1. */
static int run(work_t *w, double T[16], const align_icp_options_t *o, int maxit, double *rms, double *rms_all,
               char err[BL_ERRLEN]) {
  icp_solver_options_t so;
  icp_solver_defaults(&so);
  so.scale = o->scale;
  so.max_iterations = 10;
  so.threads = o->threads;
  int it = 0;
  for (; it < maxit; it++) {
    double med;
    size_t k = correspond(w, T, o->trim, rms, rms_all, &med);
    icp_problem_t p = {.n = k, .points = w->x, .targets = w->q, .normals = w->nq, .weights = NULL};
    for (size_t i = 0; i < k; i++)
      for (int a = 0; a < 3; a++) p.centre[a] += w->x[3 * i + a] / (double)k;
    so.loss_scale = fmax(1.5 * med, 1e-6 * w->size);
    double D[16];
    icp_solver_summary_t sum;
    if (icp_solve(&p, &so, D, &sum, err, BL_ERRLEN) != 0) return -1;
    align_mat_mul(D, T, T);
    /* the step's size: its rotation angle, the motion of the points' centre, its change of scale */
    double s = sqrt(D[0] * D[0] + D[4] * D[4] + D[8] * D[8]);
    double tr = (D[0] + D[5] + D[10]) / s, ang = acos(fmax(-1, fmin(1, (tr - 1) / 2)));
    double shift = 0;
    for (int a = 0; a < 3; a++) { /* displacement of the centre of the points */
      double y = D[4 * a] * p.centre[0] + D[4 * a + 1] * p.centre[1] + D[4 * a + 2] * p.centre[2] + D[4 * a + 3];
      shift += (y - p.centre[a]) * (y - p.centre[a]);
    }
    if (ang < o->tolerance && sqrt(shift) < o->tolerance * w->size && fabs(s - 1) < o->tolerance) {
      it++;
      break;
    }
  }
  double med;
  correspond(w, T, o->trim, rms, rms_all, &med);
  return it;
}

static double *sample(const mesh_t *m, size_t n, char err[BL_ERRLEN]) {
  double *p = malloc(3 * n * sizeof *p);
  if (!p) {
    snprintf(err, BL_ERRLEN, "not enough memory for %zu sample points", n);
    return NULL;
  }
  if (surface_sample(m, n, 1, p, NULL, NULL, err) != 0) {
    free(p);
    return NULL;
  }
  return p;
}

static int work_points(work_t *w, const double *src, size_t n, char err[BL_ERRLEN]) {
  w->src = src;
  w->n = n;
  free(w->x), free(w->q), free(w->nq), free(w->d), free(w->sorted), free(w->hits);
  w->x = malloc(3 * n * sizeof(double));
  w->q = malloc(3 * n * sizeof(double));
  w->nq = malloc(3 * n * sizeof(double));
  w->d = malloc(n * sizeof(double));
  w->sorted = malloc(n * sizeof(double));
  w->hits = malloc(n * sizeof(closest_hit_t));
  if (!w->x || !w->q || !w->nq || !w->d || !w->sorted || !w->hits) {
    snprintf(err, BL_ERRLEN, "not enough memory for %zu correspondences", n);
    return -1;
  }
  return 0;
}

int align_icp(const mesh_t *moving, mesh_t *fixed, const align_icp_options_t *o, align_icp_result_t *r,
              char err[BL_ERRLEN]) {
  memset(r, 0, sizeof *r);
  if (!(o->trim >= 0 && o->trim <= 0.9)) {
    snprintf(err, BL_ERRLEN, "trim must be between 0 and 0.9 (got %g)", o->trim);
    return -1;
  }
  if (o->samples < 10 || o->coarse_samples < 10 || o->max_iterations < 1 || o->coarse_iterations < 0 ||
      !(o->tolerance > 0) || !(o->mirror_margin >= 0 && o->mirror_margin < 1)) {
    snprintf(err, BL_ERRLEN, "invalid icp options (samples and coarse samples at least 10, iterations at "
                             "least 1, tolerance positive, mirror margin in [0, 1))");
    return -1;
  }
  align_frame_t fm, ff;
  char sub[BL_ERRLEN];
  if (align_pca_frame(moving, &fm, sub) != 0) {
    snprintf(err, BL_ERRLEN, "moving mesh: %.480s", sub);
    return -1;
  }
  if (align_pca_frame(fixed, &ff, sub) != 0) {
    snprintf(err, BL_ERRLEN, "fixed mesh: %.480s", sub);
    return -1;
  }
  work_t w = {0};
  w.fixed = fixed;
  w.size = sqrt(ff.variance[0] + ff.variance[1] + ff.variance[2]);
  w.ix = closest_index_get(fixed, CLOSEST_FACES, sub);
  if (!w.ix) {
    snprintf(err, BL_ERRLEN, "fixed mesh: %.480s", sub);
    return -1;
  }
  int status = -1;
  double *fn = malloc(3 * fixed->nvertices * sizeof *fn), *coarse = NULL, *fine = NULL;
  if (!fn) {
    snprintf(err, BL_ERRLEN, "not enough memory for the normals of %zu vertices", fixed->nvertices);
    goto done;
  }
  mesh_vertex_normals(fixed, fn);
  w.fnormals = fn;
  if (!(coarse = sample(moving, o->coarse_samples, err)) || !(fine = sample(moving, o->samples, err))) goto done;

  double best[16], best_rms = INFINITY, best_proper = INFINITY, best_mirror = INFINITY, bestm[16];
  int best_start = -1, best_it = 0, bestm_start = -1, bestm_it = 0;
  if (o->init) {
    memcpy(best, o->init, sizeof best);
  } else {
    if (work_points(&w, coarse, o->coarse_samples, err) != 0) goto done;
    double Pm[16], Pf[16], Pfi[16];
    align_frame_matrix(&fm, Pm);
    align_frame_matrix(&ff, Pf);
    align_mat_inverse_similarity(Pf, Pfi);
    double s0 = o->scale ? sqrt((ff.variance[0] + ff.variance[1] + ff.variance[2]) /
                                (fm.variance[0] + fm.variance[1] + fm.variance[2]))
                         : 1;
    static const double diag[8][3] = {{1, 1, 1},  {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1},
                                      {1, -1, 1}, {-1, 1, 1},  {1, 1, -1},  {-1, -1, -1}};
    int nst = o->flips ? 4 : 1;
    for (int st = 0; st < 8; st++) {
      if ((st & 3) >= nst || (st >= 4 && !o->mirror)) continue;
      double F[16] = {0};
      for (int a = 0; a < 3; a++) F[5 * a] = s0 * diag[st][a];
      F[15] = 1;
      double T[16], rms, rms_all;
      align_mat_mul(F, Pm, T);
      align_mat_mul(Pfi, T, T);
      int it = run(&w, T, o, o->coarse_iterations, &rms, &rms_all, err);
      if (it < 0) goto done;
      r->start_rms[st] = rms;
      r->nstarts++;
      if (st < 4 && rms < best_proper) {
        best_proper = rms;
        memcpy(best, T, sizeof best);
        best_start = st;
        best_it = it;
      } else if (st >= 4 && rms < best_mirror) {
        best_mirror = rms;
        memcpy(bestm, T, sizeof bestm);
        bestm_start = st;
        bestm_it = it;
      }
    }
    if (best_mirror < (1 - o->mirror_margin) * best_proper) {
      memcpy(best, bestm, sizeof best);
      best_start = bestm_start;
      best_it = bestm_it;
    }
  }
  if (work_points(&w, fine, o->samples, err) != 0) goto done;
  double rms_all;
  int it = run(&w, best, o, o->max_iterations, &best_rms, &rms_all, err);
  if (it < 0) goto done;
  memcpy(r->transform, best, sizeof best);
  r->rms = best_rms;
  r->rms_all = rms_all;
  r->iterations = best_it + it;
  r->start = best_start;
  double det = best[0] * (best[5] * best[10] - best[6] * best[9]) - best[1] * (best[4] * best[10] - best[6] * best[8]) +
               best[2] * (best[4] * best[9] - best[5] * best[8]);
  r->mirrored = det < 0;
  r->scale = cbrt(fabs(det));
  status = 0;
done:
  free(fn), free(coarse), free(fine);
  free(w.x), free(w.q), free(w.nq), free(w.d), free(w.sorted), free(w.hits);
  return status;
}
