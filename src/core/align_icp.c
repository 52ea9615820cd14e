/* align_icp: the ICP loop; see align_icp.h. */
#include "align_icp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "align_pca.h"
#include "arena.h"
#include "closest.h"
#include "icp_solver.h"
#include "mesh_geometry.h"
#include "surface_sampling.h"
#include "vec3.h"

void align_icp_defaults(align_icp_options_t *o) {
  memset(o, 0, sizeof *o);
  o->mirror_margin = 0.1;
  o->ambiguity = 0.3;
  o->flips = 1;
  o->proximal = -1;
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
  double moving_size;      /* the same of the moving surface, in its own units */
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
    double len = vec3_norm(nv);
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

/* The uniform scale of a similarity transform: the cube root of its determinant's magnitude. */
static double transform_scale(const double T[16]) { return cbrt(fabs(vec3_triple(T, T + 4, T + 8))); }

/* How far the kept correspondences may be, in RMS, before ICP is said to diverge, in sizes of the two
 * meshes; and by what factor the scale may change (align_icp.h says why). */
enum { DIVERGED_SIZES = 10, DIVERGED_SCALE = 10 };

/* The correspondences at T (correspond's results), unless ICP has diverged there: T is not finite, its
 * scale is DIVERGED_SCALE times larger or smaller than s0, or the kept correspondences' RMS distance is
 * beyond DIVERGED_SIZES times the sizes of the meshes. Returns the kept count, or 0 with why in err. *least
 * is the least RMS distance so far, updated. */
static size_t assess(work_t *w, const double T[16], double trim, double s0, double *least, double *rms,
                     double *rms_all, double *median, char err[BL_ERRLEN]) {
  for (int i = 0; i < 12; i++) {
    if (!isfinite(T[i])) {
      snprintf(err, BL_ERRLEN, "its transform is not finite");
      return 0;
    }
  }
  double s = transform_scale(T);
  if (!(s >= s0 / DIVERGED_SCALE && s <= DIVERGED_SCALE * s0)) {
    snprintf(err, BL_ERRLEN, "its scale went from %.3g to %.3g", s0, s);
    return 0;
  }
  size_t k = correspond(w, T, trim, rms, rms_all, median);
  if (!(*rms <= DIVERGED_SIZES * (w->size + s * w->moving_size))) {
    if (*least == INFINITY)
      snprintf(err, BL_ERRLEN, "the RMS distance of its kept correspondences is %.3g mm at the start, more than "
               "%d times the size of the meshes", *rms, DIVERGED_SIZES);
    else
      snprintf(err, BL_ERRLEN, "the RMS distance of its kept correspondences grew from %.3g to %.3g mm, more "
               "than %d times the size of the meshes (a moving mesh that is flat, thin or a few triangles does "
               "not pin its position)", *least, *rms, DIVERGED_SIZES);
    return 0;
  }
  *least = fmin(*least, *rms);
  return k;
}

/* run's result when ICP diverges */
enum { ICP_DIVERGED = -2 };

/* ICP from T (updated in place) for at most maxit iterations; returns the iterations done, -1 on a failure,
 * or ICP_DIVERGED (why in err). */
static int run(work_t *w, double T[16], const align_icp_options_t *o, int maxit, double *rms, double *rms_all,
               char err[BL_ERRLEN]) {
  icp_solver_options_t so;
  icp_solver_defaults(&so);
  so.scale = o->scale;
  so.max_iterations = 10;
  so.threads = o->threads;
  double s0 = transform_scale(T), least = INFINITY, med;
  int it = 0;
  for (; it < maxit; it++) {
    size_t k = assess(w, T, o->trim, s0, &least, rms, rms_all, &med, err);
    if (!k) return ICP_DIVERGED;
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
  return assess(w, T, o->trim, s0, &least, rms, rms_all, &med, err) ? it : ICP_DIVERGED;
}

/* The message of a divergence: where ("from every start", or "" for the refinement) and why. */
static int diverges(char err[BL_ERRLEN], const char *where, const char *why) {
  char reason[BL_ERRLEN];
  snprintf(reason, sizeof reason, "%s", why);
  snprintf(err, BL_ERRLEN, "icp diverges%s%s: %.400s", *where ? " " : "", where, reason);
  return -1;
}

/* n area-uniform points of m (seed 1), from the arena. */
static double *sample(arena_t *a, const mesh_t *m, size_t n, char err[BL_ERRLEN]) {
  double *p = arena_alloc(a, 3 * n, sizeof *p);
  if (!p) {
    snprintf(err, BL_ERRLEN, "not enough memory for %zu sample points", n);
    return NULL;
  }
  if (surface_sample(m, n, 1, p, NULL, NULL, err) != 0) return NULL;
  return p;
}

/* Points src (n of them) for the next runs, with fresh correspondence arrays from the arena. */
static int work_points(work_t *w, arena_t *a, const double *src, size_t n, char err[BL_ERRLEN]) {
  w->src = src;
  w->n = n;
  w->x = arena_alloc(a, 3 * n, sizeof(double));
  w->q = arena_alloc(a, 3 * n, sizeof(double));
  w->nq = arena_alloc(a, 3 * n, sizeof(double));
  w->d = arena_alloc(a, n, sizeof(double));
  w->sorted = arena_alloc(a, n, sizeof(double));
  w->hits = arena_alloc(a, n, sizeof(closest_hit_t));
  if (a->failed) {
    snprintf(err, BL_ERRLEN, "not enough memory for %zu correspondences", n);
    return -1;
  }
  return 0;
}

/* The trimmed RMS distance from the fixed surface's samples to the moving surface placed by T, in fixed's
 * units: what the forward distances cannot see (a ridge of the fixed bone that the placed moving bone
 * lacks). Together with the forward RMS it decides between starts that fit about equally well one way. */
static double backward_rms(const double T[16], const double *fixed_pts, size_t n, const closest_index_t *moving_ix,
                           double trim, double *buf, double *dist) {
  double Ti[16];
  align_mat_inverse_similarity(T, Ti);
  for (size_t i = 0; i < n; i++) align_mat_apply(Ti, fixed_pts + 3 * i, buf + 3 * i);
  closest_distances(moving_ix, buf, n, 0, 0, dist);
  qsort(dist, n, sizeof *dist, cmp_double);
  size_t keep = (size_t)ceil((1 - trim) * (double)n);
  if (keep < 1) keep = 1;
  double ss = 0;
  for (size_t i = 0; i < keep; i++) ss += dist[i] * dist[i];
  return transform_scale(T) * sqrt(ss / (double)keep);
}

static int check_options(const align_icp_options_t *o, char err[BL_ERRLEN]) {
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
  return 0;
}

/* The principal-axes frames of both meshes by the options' rule. */
static int pca_frames(const mesh_t *moving, const mesh_t *fixed, const align_icp_options_t *o, align_frame_t *fm,
                      align_frame_t *ff, char err[BL_ERRLEN]) {
  char sub[BL_ERRLEN];
  align_proximal_t rule = o->proximal < 0 ? ALIGN_PROXIMAL_MOMENT : (align_proximal_t)o->proximal;
  if (align_pca_frame_rule(moving, rule, fm, sub) != 0) {
    snprintf(err, BL_ERRLEN, "moving mesh: %.480s", sub);
    return -1;
  }
  if (align_pca_frame_rule(fixed, rule, ff, sub) != 0) {
    snprintf(err, BL_ERRLEN, "fixed mesh: %.480s", sub);
    return -1;
  }
  return 0;
}

/* The start that the refinement begins from, and what it became. */
typedef struct choice {
  double T[16];         /* the chosen start, then the refined transform */
  double proper_rms;    /* the least coarse RMS of the proper starts (INFINITY with init) */
  int start, start_it;  /* the chosen start (-1: init) and its coarse iterations */
  double starts[4][16]; /* the proper starts after their coarse runs */
  int starts_it[4];
  double rms, rms_all;  /* after the refinement */
  int it;               /* refinement iterations */
  char why[BL_ERRLEN];  /* why the last run that diverged did (a start that diverges is not chosen) */
} choice_t;

/* Coarse ICP from every PCA start the options allow (on w's coarse points); the proper start with the least
 * trimmed RMS, or the best reflected one when it is below (1 - mirror_margin) times that. */
static int coarse_starts(work_t *w, const align_icp_options_t *o, const align_frame_t *fm, const align_frame_t *ff,
                         align_icp_result_t *r, choice_t *c, char err[BL_ERRLEN]) {
  double bestm[16], best_mirror = INFINITY;
  int bestm_start = -1, bestm_it = 0;
  double Pm[16], Pf[16], Pfi[16];
  align_frame_matrix(fm, Pm);
  align_frame_matrix(ff, Pf);
  align_mat_inverse_similarity(Pf, Pfi);
  double s0 = o->scale ? sqrt((ff->variance[0] + ff->variance[1] + ff->variance[2]) /
                              (fm->variance[0] + fm->variance[1] + fm->variance[2]))
                       : 1;
  static const double diag[8][3] = {{1, 1, 1},  {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1},
                                    {1, -1, 1}, {-1, 1, 1},  {1, 1, -1},  {-1, -1, -1}};
  int nst = o->flips ? 4 : 1;
  for (int st = 0; st < 8; st++) {
    if ((st & 3) >= nst || (st >= 4 && !o->mirror)) continue;
    if (o->proximal >= 0 && diag[st][2] < 0) continue; /* would turn the proximal end down */
    double F[16] = {0};
    for (int a = 0; a < 3; a++) F[5 * a] = s0 * diag[st][a];
    F[15] = 1;
    double T[16], rms, rms_all;
    align_mat_mul(F, Pm, T);
    align_mat_mul(Pfi, T, T);
    int it = run(w, T, o, o->coarse_iterations, &rms, &rms_all, err);
    if (it == ICP_DIVERGED) { /* this start is out (its RMS infinite); the others may do */
      snprintf(c->why, sizeof c->why, "%s", err);
      rms = INFINITY;
      it = 0;
    } else if (it < 0) {
      return -1;
    }
    r->start_rms[st] = rms;
    r->tried[st] = 1;
    r->nstarts++;
    if (st < 4) {
      memcpy(c->starts[st], T, sizeof c->starts[st]);
      c->starts_it[st] = it;
    }
    if (st < 4 && rms < c->proper_rms) {
      c->proper_rms = rms;
      memcpy(c->T, T, sizeof c->T);
      c->start = st;
      c->start_it = it;
    } else if (st >= 4 && rms < best_mirror) {
      best_mirror = rms;
      memcpy(bestm, T, sizeof bestm);
      bestm_start = st;
      bestm_it = it;
    }
  }
  if (best_mirror < (1 - o->mirror_margin) * c->proper_rms) {
    memcpy(c->T, bestm, sizeof c->T);
    c->start = bestm_start;
    c->start_it = bestm_it;
  }
  return 0;
}

/* Is proper start st within the ambiguity of the best coarse RMS? */
static int candidate(const align_icp_result_t *r, const align_icp_options_t *o, const choice_t *c, int st) {
  return r->start_rms[st] > 0 && r->start_rms[st] <= (1 + o->ambiguity) * c->proper_rms;
}

/* Several proper starts fit about as well one way (a nearly symmetric bone, a scan with holes): refines each,
 * and keeps the one whose forward and backward distances together are least. */
static int refine_candidates(work_t *w, arena_t *a, const mesh_t *moving, const mesh_t *fixed,
                             const align_icp_options_t *o, const align_icp_result_t *r, choice_t *c,
                             char err[BL_ERRLEN]) {
  char sub[BL_ERRLEN];
  int status = -1;
  mesh_t *moving_copy = mesh_copy(moving);
  double *fixed_pts = sample(a, fixed, o->samples, err);
  double *buf = arena_alloc(a, 3 * o->samples, sizeof *buf), *dist = arena_alloc(a, o->samples, sizeof *dist);
  closest_index_t *mix = moving_copy ? closest_index_get(moving_copy, CLOSEST_FACES, sub) : NULL;
  if (!fixed_pts || !buf || !dist || !mix) {
    snprintf(err, BL_ERRLEN, "not enough memory to compare the starts");
    goto done;
  }
  double best_score = INFINITY;
  for (int st = 0; st < 4; st++) {
    if (!candidate(r, o, c, st)) continue;
    double T[16], rms, all;
    memcpy(T, c->starts[st], sizeof T);
    int k = run(w, T, o, o->max_iterations, &rms, &all, err);
    if (k == ICP_DIVERGED) {
      snprintf(c->why, sizeof c->why, "%s", err);
      continue;
    }
    if (k < 0) goto done;
    double back = backward_rms(T, fixed_pts, o->samples, mix, o->trim, buf, dist);
    double score = rms * rms + back * back;
    if (score < best_score) {
      best_score = score;
      memcpy(c->T, T, sizeof c->T);
      c->rms = rms;
      c->rms_all = all;
      c->start = st;
      c->start_it = c->starts_it[st];
      c->it = k;
    }
  }
  status = best_score < INFINITY ? 0 : diverges(err, "from every start", c->why);
done:
  mesh_free(moving_copy);
  return status;
}

/* The refinement on w's fine points: of every candidate start when several are, else of the chosen one. */
static int refine(work_t *w, arena_t *a, const mesh_t *moving, const mesh_t *fixed, const align_icp_options_t *o,
                  const align_icp_result_t *r, choice_t *c, char err[BL_ERRLEN]) {
  int ncand = 0;
  if (!o->init && c->start < 4)
    for (int st = 0; st < 4; st++) ncand += candidate(r, o, c, st);
  if (ncand > 1) return refine_candidates(w, a, moving, fixed, o, r, c, err);
  c->it = run(w, c->T, o, o->max_iterations, &c->rms, &c->rms_all, err);
  if (c->it == ICP_DIVERGED) return diverges(err, "", err);
  return c->it < 0 ? -1 : 0;
}

int align_icp(const mesh_t *moving, mesh_t *fixed, const align_icp_options_t *o, align_icp_result_t *r,
              char err[BL_ERRLEN]) {
  memset(r, 0, sizeof *r);
  align_frame_t fm, ff;
  if (check_options(o, err) != 0 || pca_frames(moving, fixed, o, &fm, &ff, err) != 0) return -1;
  work_t w = {0};
  w.fixed = fixed;
  w.size = sqrt(ff.variance[0] + ff.variance[1] + ff.variance[2]);
  w.moving_size = sqrt(fm.variance[0] + fm.variance[1] + fm.variance[2]);
  char sub[BL_ERRLEN];
  w.ix = closest_index_get(fixed, CLOSEST_FACES, sub);
  if (!w.ix) {
    snprintf(err, BL_ERRLEN, "fixed mesh: %.480s", sub);
    return -1;
  }
  arena_t a = ARENA_INIT;
  int status = -1;
  double *fn = arena_alloc(&a, 3 * fixed->nvertices, sizeof *fn), *coarse, *fine;
  if (!fn) {
    snprintf(err, BL_ERRLEN, "not enough memory for the normals of %zu vertices", fixed->nvertices);
    goto done;
  }
  mesh_vertex_normals(fixed, fn);
  w.fnormals = fn;
  if (!(coarse = sample(&a, moving, o->coarse_samples, err)) || !(fine = sample(&a, moving, o->samples, err)))
    goto done;
  choice_t c = {.proper_rms = INFINITY, .start = -1, .rms = INFINITY};
  if (o->init) {
    memcpy(c.T, o->init, sizeof c.T);
  } else if (work_points(&w, &a, coarse, o->coarse_samples, err) != 0 ||
             coarse_starts(&w, o, &fm, &ff, r, &c, err) != 0) {
    goto done;
  } else if (c.start < 0) {
    diverges(err, "from every start", c.why);
    goto done;
  }
  if (work_points(&w, &a, fine, o->samples, err) != 0 || refine(&w, &a, moving, fixed, o, r, &c, err) != 0)
    goto done;
  memcpy(r->transform, c.T, sizeof c.T);
  r->rms = c.rms;
  r->rms_all = c.rms_all;
  r->iterations = c.start_it + c.it;
  r->start = c.start;
  r->mirrored = vec3_triple(c.T, c.T + 4, c.T + 8) < 0;
  r->scale = transform_scale(c.T);
  status = 0;
done:
  arena_free(&a);
  return status;
}
