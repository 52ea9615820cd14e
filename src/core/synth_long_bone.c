/* synth_long_bone: see synth_long_bone.h for the construction, measure_long_bone.h for the parameters. */
#include "synth_long_bone.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "measure_long_bone.h"
#include "mesh_transform.h"
#include "smooth_noise.h"
#include "smoothstep.h"
const char *const synth_style_names[SYNTH_NSTYLES + 1] = {"metatarsus", "femur", NULL};

#define PI 3.14159265358979323846
#define RAD (PI / 180)

/* ---- the style of a bone: section lobes, flare and caps ---- */

enum { AT_TAIL, AT_HEAD, AT_SHAFT, AT_FEMORAL_HEAD };

/* A lobe multiplies the section radius by 1 + amp * w(u) * exp(kappa (cos(theta - angle) - 1)). */
typedef struct lobe {
  double angle, kappa, amp;
  int at;
} lobe_t;

#define MAXLOBES 6

typedef struct style_def {
  double p;                     /* superellipse exponent of the sections */
  double flare_tail, flare_head; /* u where the end flare starts, measured from the shaft */
  double q_tail, q_head;        /* cap profile exponents: 2 is round, larger is flatter */
  double depth_tail, depth_head; /* cap depth over half the end's height */
  int nlobes;
  lobe_t lobes[MAXLOBES];
} style_def_t;

static const style_def_t styles[SYNTH_NSTYLES] = {
  /* chicken tarsometatarsus */
  {2.4, 0.30, 0.70, 2.0, 4.0, 0.9, 0.45, 4,
   {{-PI / 2, 6, -0.12, AT_TAIL},   /* plantar concavity behind the trochleae */
    {PI / 2, 12, -0.05, AT_TAIL},
    {-PI / 2, 14, 0.35, AT_HEAD},   /* hypotarsus */
    {PI / 2, 20, -0.04, AT_SHAFT}}}, /* dorsal sulcus */
  /* pig femur */
  {2.1, 0.32, 0.66, 2.0, 2.0, 0.8, 0.9, 6,
   {{-PI / 2 - 0.7, 7, 0.22, AT_TAIL}, /* condyles */
    {-PI / 2 + 0.7, 7, 0.22, AT_TAIL},
    {-PI / 2, 30, -0.22, AT_TAIL},      /* intercondylar notch */
    {PI / 2, 25, -0.07, AT_TAIL},       /* trochlear groove */
    {PI, 3.5, 1.0, AT_FEMORAL_HEAD},    /* head on its neck */
    {0, 5, 0.32, AT_HEAD}}},            /* greater trochanter */
};

static double gauss2(double dx, double dy, double s) { return exp(-(dx * dx + dy * dy) / (s * s)); }

/* Relative depth of a cap at the normalised position (x / a, y / b) of its end section. */
static double cap_factor(synth_style_t style, int head, double x, double y) {
  if (style == SYNTH_STYLE_METATARSUS) {
    if (!head) /* three trochleae: two grooves across y */
      return 1 - 0.38 * (gauss2(x - 0.36, 0, 0.13) + gauss2(x + 0.36, 0, 0.13));
    return 1 - 0.3 * (gauss2(x - 0.42, y - 0.1, 0.28) + gauss2(x + 0.42, y - 0.1, 0.28)); /* cotylae */
  }
  if (!head) return 1 - 0.45 * gauss2(x, 0, 0.22); /* the groove between the condyles */
  return 0.3 + 1.1 * gauss2(x + 1.0, y, 0.85) + 0.35 * gauss2(x - 0.8, y + 0.1, 0.45); /* head, trochanter */
}

/* The integral of smoothstep over [0, x]: a ramp that starts with zero slope and ends with slope 1. */
static double ramp(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 0.5 + (x - 1);
  return x * x * x - 0.5 * x * x * x * x;
}

/* ---- the shape numbers that the fit adjusts ---- */

typedef struct shape {
  double a_h, b_h, a_t, b_t, a_s, b_s; /* semi-axes of the end and mid-shaft sections, mm */
  double tilt_h, tilt_t;               /* shear slopes of the ends */
  double bend;                         /* sagitta of the shaft bend in y, mm */
  double twist;                        /* radians */
} shape_t;

/* ---- the grid: rings of M vertices from the tail pole to the head pole ---- */

enum { RING_TAIL_CAP, RING_TUBE, RING_HEAD_CAP };

typedef struct grid {
  synth_style_t style;
  double L, za, zb, depth_t, depth_h, head_radius_u;
  size_t M, K;       /* K rings of M vertices, plus two poles */
  int *kind;         /* K */
  double *u, *psi;   /* K: tube height over L (base height for caps); cap angle, 0 at the rim */
  double *cs, *sn, *cp, *sp; /* M: cos, sin, |cos|^p, |sin|^p of the column angles */
  double *lobe;      /* nlobes by M: the angular factor of each lobe */
  double *eps;       /* K * M + 2: smooth variation at each vertex, poles last */
} grid_t;

static void grid_free(grid_t *g) {
  free(g->kind);
  free(g->u);
  free(g->psi);
  free(g->cs);
  free(g->sn);
  free(g->cp);
  free(g->sp);
  free(g->lobe);
  free(g->eps);
}

/* Point of the reference capsule that the variation field is evaluated on: independent of the shape
 * numbers and of the resolution, so the same seed varies every bone of a population alike in kind. */
static void noise_point(const grid_t *g, size_t ring, double c, double s, double out[3]) {
  const double r = 0.35, zs = 3.0;
  if (g->kind[ring] == RING_TUBE) {
    out[0] = r * c;
    out[1] = r * s;
    out[2] = zs * g->u[ring];
    return;
  }
  double rho = cos(g->psi[ring]), h = sin(g->psi[ring]);
  out[0] = r * rho * c;
  out[1] = r * rho * s;
  out[2] = g->kind[ring] == RING_TAIL_CAP ? zs * g->u[ring] - r * h : zs * g->u[ring] + r * h;
}

static int grid_init(grid_t *g, const double *P, const synth_options_t *o, size_t nvertices) {
  memset(g, 0, sizeof *g);
  const style_def_t *st = &styles[o->style];
  g->style = o->style;
  g->L = P[LONG_BONE_LENGTH];
  g->depth_t = st->depth_tail * P[LONG_BONE_TAIL_HEIGHT] / 2;
  g->depth_h = st->depth_head * P[LONG_BONE_HEAD_HEIGHT] / 2;
  g->za = g->depth_t;
  g->zb = g->L - g->depth_h;
  g->head_radius_u = 0.3 * P[LONG_BONE_HEAD_HEIGHT] / g->L;
  /* ring spacing close to the column spacing: M columns over the mean perimeter, K rings over the meridian */
  double rt = (P[LONG_BONE_TAIL_WIDTH] + P[LONG_BONE_TAIL_HEIGHT]) / 4;
  double rh = (P[LONG_BONE_HEAD_WIDTH] + P[LONG_BONE_HEAD_HEIGHT]) / 4;
  double st_ = PI / 2 * sqrt((rt * rt + g->depth_t * g->depth_t) / 2);
  double sh_ = PI / 2 * sqrt((rh * rh + g->depth_h * g->depth_h) / 2);
  double stube = g->zb - g->za, S = st_ + sh_ + stube;
  double perim = PI / 2 * (P[LONG_BONE_HEAD_WIDTH] + P[LONG_BONE_HEAD_HEIGHT] + P[LONG_BONE_TAIL_WIDTH] +
                           P[LONG_BONE_TAIL_HEIGHT] +
                           2 * (P[LONG_BONE_SHAFT_WIDTH] + P[LONG_BONE_SHAFT_HEIGHT])) / 4;
  double m0 = sqrt((double)nvertices * perim / S);
  size_t best_m = 0, best_k = 0, best_d = SIZE_MAX;
  for (long m = (long)m0 - 3; m <= (long)m0 + 3; m++) {
    if (m < 8) continue;
    size_t k = (size_t)llround((double)(nvertices - 2) / (double)m);
    size_t n = k * (size_t)m + 2, d = n > nvertices ? n - nvertices : nvertices - n;
    if (d < best_d) best_d = d, best_m = (size_t)m, best_k = k;
  }
  g->M = best_m;
  g->K = best_k;
  size_t kt = (size_t)llround((double)g->K * st_ / S), kh = (size_t)llround((double)g->K * sh_ / S);
  if (kt < 2) kt = 2;
  if (kh < 2) kh = 2;
  if (g->K < kt + kh + 4) return -1;
  size_t ktube = g->K - kt - kh;
  size_t M = g->M, K = g->K;
  g->kind = malloc(K * sizeof *g->kind);
  g->u = malloc(K * sizeof *g->u);
  g->psi = malloc(K * sizeof *g->psi);
  g->cs = malloc(M * sizeof(double));
  g->sn = malloc(M * sizeof(double));
  g->cp = malloc(M * sizeof(double));
  g->sp = malloc(M * sizeof(double));
  g->lobe = malloc((size_t)(st->nlobes ? st->nlobes : 1) * M * sizeof(double));
  g->eps = malloc((K * M + 2) * sizeof(double));
  if (!g->kind || !g->u || !g->psi || !g->cs || !g->sn || !g->cp || !g->sp || !g->lobe || !g->eps) return -1;
  for (size_t i = 0; i < K; i++) {
    if (i < kt) {
      g->kind[i] = RING_TAIL_CAP;
      g->u[i] = g->za / g->L;
      g->psi[i] = PI / 2 * (double)(kt - i) / (double)(kt + 1);
    } else if (i < kt + ktube) {
      g->kind[i] = RING_TUBE;
      g->u[i] = (g->za + (g->zb - g->za) * (double)(i - kt) / (double)(ktube - 1)) / g->L;
      g->psi[i] = 0;
    } else {
      g->kind[i] = RING_HEAD_CAP;
      g->u[i] = g->zb / g->L;
      g->psi[i] = PI / 2 * (double)(i - kt - ktube + 1) / (double)(kh + 1);
    }
  }
  for (size_t j = 0; j < M; j++) {
    double t = 2 * PI * (double)j / (double)M;
    g->cs[j] = cos(t);
    g->sn[j] = sin(t);
    g->cp[j] = pow(fabs(g->cs[j]), st->p);
    g->sp[j] = pow(fabs(g->sn[j]), st->p);
    for (int l = 0; l < st->nlobes; l++)
      g->lobe[(size_t)l * M + j] = exp(st->lobes[l].kappa * (cos(t - st->lobes[l].angle) - 1));
  }
  if (o->variation > 0) {
    smooth_noise_t nz;
    smooth_noise_init(&nz, o->seed, 24, 0.5, 1.5);
    for (size_t i = 0; i < K; i++)
      for (size_t j = 0; j < M; j++) {
        double q[3];
        noise_point(g, i, g->cs[j], g->sn[j], q);
        g->eps[i * M + j] = o->variation * smooth_noise_eval(&nz, q);
      }
    double qt[3] = {0, 0, 3.0 * g->za / g->L - 0.35}, qh[3] = {0, 0, 3.0 * g->zb / g->L + 0.35};
    g->eps[K * M] = o->variation * smooth_noise_eval(&nz, qt);
    g->eps[K * M + 1] = o->variation * smooth_noise_eval(&nz, qh);
  } else {
    for (size_t i = 0; i < K * M + 2; i++) g->eps[i] = 0;
  }
  return 0;
}

/* Faces of the grid: vertex 0 is the tail pole, 1 + i M + j is ring i column j, the last is the head pole.
 * Counter-clockwise seen from outside: rings go up in z and columns counter-clockwise seen from +z. */
static void grid_faces(const grid_t *g, uint32_t *F) {
  size_t M = g->M, K = g->K, f = 0;
  uint32_t top = (uint32_t)(K * M + 1);
  for (size_t j = 0; j < M; j++) {
    size_t j1 = (j + 1) % M;
    F[3 * f] = 0, F[3 * f + 1] = (uint32_t)(1 + j1), F[3 * f + 2] = (uint32_t)(1 + j), f++;
  }
  for (size_t i = 0; i + 1 < K; i++)
    for (size_t j = 0; j < M; j++) {
      size_t j1 = (j + 1) % M;
      uint32_t a = (uint32_t)(1 + i * M + j), b = (uint32_t)(1 + i * M + j1);
      uint32_t c = (uint32_t)(1 + (i + 1) * M + j1), d = (uint32_t)(1 + (i + 1) * M + j);
      F[3 * f] = a, F[3 * f + 1] = b, F[3 * f + 2] = c, f++;
      F[3 * f] = a, F[3 * f + 1] = c, F[3 * f + 2] = d, f++;
    }
  for (size_t j = 0; j < M; j++) {
    size_t j1 = (j + 1) % M;
    F[3 * f] = (uint32_t)(1 + (K - 1) * M + j), F[3 * f + 1] = (uint32_t)(1 + (K - 1) * M + j1);
    F[3 * f + 2] = top, f++;
  }
}

typedef struct section_def {
  double a, b, ia, ib; /* semi-axes and a^-p, b^-p */
  double amp[MAXLOBES];
} section_def_t;

/* The straight bone's section at height u = z / L. */
static void section_at(const grid_t *g, const shape_t *s, double u, section_def_t *sec) {
  const style_def_t *st = &styles[g->style];
  double ua = g->za / g->L, ub = g->zb / g->L;
  double xt = (st->flare_tail - u) / (st->flare_tail - ua), xh = (u - st->flare_head) / (ub - st->flare_head);
  double wt = smoothstep(xt <= 0 ? 0 : xt * xt), wh = smoothstep(xh <= 0 ? 0 : xh * xh);
  sec->a = s->a_s + (s->a_t - s->a_s) * wt + (s->a_h - s->a_s) * wh;
  sec->b = s->b_s + (s->b_t - s->b_s) * wt + (s->b_h - s->b_s) * wh;
  sec->ia = pow(sec->a, -st->p);
  sec->ib = pow(sec->b, -st->p);
  double ws = 1 - wt - wh;
  if (ws < 0) ws = 0;
  for (int l = 0; l < st->nlobes; l++) {
    const lobe_t *lb = &st->lobes[l];
    double w = 0;
    if (lb->at == AT_TAIL) w = wt;
    else if (lb->at == AT_HEAD) w = wh;
    else if (lb->at == AT_SHAFT) w = ws;
    else { /* a neck that rises toward the head, and the head's round underside */
      double R = g->head_radius_u;
      double neck = 0.55 * smoothstep((u - (ub - 2.5 * R)) / (1.5 * R));
      double v = (ub - u) / R, ball = v >= 1 ? 0 : v <= 0 ? 1 : sqrt(1 - v * v);
      w = sqrt(sqrt(neck * neck * neck * neck + ball * ball * ball * ball));
    }
    sec->amp[l] = lb->amp * w;
  }
}

/* Fills m->vertices from the shape numbers (the straight bone, then the twist and shears). */
static void grid_vertices(const grid_t *g, const shape_t *s, mesh_t *m) {
  const style_def_t *st = &styles[g->style];
  size_t M = g->M, K = g->K;
  double *V = m->vertices;
  double L = g->L, ip = -1 / st->p;
  section_def_t base_t, base_h;
  section_at(g, s, g->za / L, &base_t);
  section_at(g, s, g->zb / L, &base_h);
#pragma omp parallel for schedule(static)
  for (long li = -1; li <= (long)K; li++) {
    section_def_t own;
    const section_def_t *sec;
    size_t i = (size_t)li;
    int kind = li < 0 ? RING_TAIL_CAP : li == (long)K ? RING_HEAD_CAP : g->kind[i];
    if (kind == RING_TUBE) {
      section_at(g, s, g->u[i], &own);
      sec = &own;
    } else {
      sec = kind == RING_TAIL_CAP ? &base_t : &base_h;
    }
    int pole = li < 0 || li == (long)K;
    double psi = pole ? PI / 2 : g->psi[i];
    double q = kind == RING_HEAD_CAP ? st->q_head : st->q_tail;
    double rho = kind == RING_TUBE ? 1 : pole ? 0 : pow(cos(psi), 2 / q);
    double hgt = kind == RING_TUBE ? 0 : pole ? 1 : pow(sin(psi), 2 / q);
    size_t ncol = pole ? 1 : M;
    for (size_t j = 0; j < ncol; j++) {
      size_t vi = pole ? (li < 0 ? 0 : K * M + 1) : 1 + i * M + j;
      double eps = pole ? g->eps[li < 0 ? K * M : K * M + 1] : g->eps[i * M + j];
      double x = 0, y = 0, z;
      if (!pole) {
        double re = ip == -0.5 ? 1 / sqrt(g->cp[j] * sec->ia + g->sp[j] * sec->ib)
                               : pow(g->cp[j] * sec->ia + g->sp[j] * sec->ib, ip);
        double mod = 1;
        for (int l = 0; l < st->nlobes; l++) mod += sec->amp[l] * g->lobe[(size_t)l * M + j];
        double r = re * mod * (1 + eps) * rho;
        x = r * g->cs[j];
        y = r * g->sn[j];
      }
      if (kind == RING_TUBE) {
        z = g->u[i] * L;
      } else {
        int head = kind == RING_HEAD_CAP;
        double k = cap_factor(g->style, head, x / sec->a, y / sec->b);
        double d = (head ? g->depth_h : g->depth_t) * hgt * k * (1 + eps);
        z = head ? g->zb + d : g->za - d;
      }
      double u = z / L;
      double tw = s->twist * (1 - smoothstep((u - 0.15) / 0.7));
      double ct = cos(tw), sw = sin(tw);
      double xr = ct * x - sw * y, yr = sw * x + ct * y;
      double uc = u < 0 ? 0 : u > 1 ? 1 : u;
      xr += L * (s->tilt_h * 0.08 * ramp((u - 0.78) / 0.08) + s->tilt_t * 0.08 * ramp((0.22 - u) / 0.08));
      yr += s->bend * sin(PI * uc);
      V[3 * vi] = xr;
      V[3 * vi + 1] = yr;
      V[3 * vi + 2] = z;
    }
  }
}

/* The canonical frame (measure_long_bone.h): the shaft axis along +z, the head's direction along x, c(0.5)
 * on the z axis, and z from 0 to L exactly. The built bone is close to it; a few rigid steps and a stretch
 * along z that makes the extent L (the bone is made, not measured, so it may be stretched) reach it. */
static int normalise(mesh_t *m, double L, long_bone_measurement_t *ms, char err[BL_ERRLEN]) {
  double *V = m->vertices;
  for (int it = 0;; it++) {
    double z0 = V[2], z1 = V[2];
    for (size_t i = 1; i < m->nvertices; i++) {
      z0 = fmin(z0, V[3 * i + 2]);
      z1 = fmax(z1, V[3 * i + 2]);
    }
    double zs = L / (z1 - z0);
    for (size_t i = 0; i < m->nvertices; i++) V[3 * i + 2] = (V[3 * i + 2] - z0) * zs;
    if (measure_long_bone_as_is(m, ms, err) != 0) return -1;
    if (measure_long_bone_frame_error(ms) <= LONG_BONE_FRAME_TOLERANCE || it == LONG_BONE_FRAME_ITERATIONS) break;
    double M[16];
    measure_long_bone_frame_step(ms, M);
    mesh_transform(m, M);
  }
  /* regions and sections depend on z only, so the translation below keeps them */
  for (size_t i = 0; i < m->nvertices; i++) {
    V[3 * i] -= ms->c50[0];
    V[3 * i + 1] -= ms->c50[1];
  }
  return measure_long_bone_as_is(m, ms, err);
}

/* ---- the fit: Newton steps on the shape numbers, with a finite-difference Jacobian ---- */

#define NX 10
/* the parameter that each unknown mostly moves, in the order of the unknowns */
static const int fitted[NX] = {LONG_BONE_HEAD_WIDTH,  LONG_BONE_HEAD_HEIGHT, LONG_BONE_TAIL_WIDTH,
                               LONG_BONE_TAIL_HEIGHT, LONG_BONE_SHAFT_WIDTH, LONG_BONE_SHAFT_HEIGHT,
                               LONG_BONE_HEAD_ANGLE,  LONG_BONE_TAIL_ANGLE,  LONG_BONE_BODY_ANGLE,
                               LONG_BONE_TWIST_ANGLE};

/* Unknowns: logarithms of the semi-axes, the shear angles, the bend over L and the twist. */
static void shape_to_x(const shape_t *s, double L, double x[NX]) {
  x[0] = log(s->a_h), x[1] = log(s->b_h), x[2] = log(s->a_t), x[3] = log(s->b_t);
  x[4] = log(s->a_s), x[5] = log(s->b_s);
  x[6] = atan(s->tilt_h), x[7] = atan(s->tilt_t), x[8] = s->bend / L, x[9] = s->twist;
}

static void x_to_shape(const double x[NX], double L, shape_t *s) {
  s->a_h = exp(x[0]), s->b_h = exp(x[1]), s->a_t = exp(x[2]), s->b_t = exp(x[3]);
  s->a_s = exp(x[4]), s->b_s = exp(x[5]);
  s->tilt_h = tan(x[6]), s->tilt_t = tan(x[7]), s->bend = x[8] * L, s->twist = x[9];
}

/* Residuals, scaled so that 1 is the accepted error: 1e-4 relative for sizes, 0.01 degree for angles. */
static void residual(const double *P, const double *Q, double r[NX]) {
  for (int i = 0; i < NX; i++) {
    int k = fitted[i];
    r[i] = i < 6 ? log(Q[k] / P[k]) / 1e-4 : (Q[k] - P[k]) / 1e-2;
  }
}

static double norm_inf(const double r[NX]) {
  double n = 0;
  for (int i = 0; i < NX; i++)
    if (!(fabs(r[i]) <= n)) n = fabs(r[i]);
  return n;
}

/* Builds the bone of x on grid g into m, in the canonical frame, and its residuals. */
static int evaluate(const grid_t *g, const double *P, const double x[NX], mesh_t *m, long_bone_measurement_t *ms,
                    double r[NX], char err[BL_ERRLEN]) {
  shape_t s;
  x_to_shape(x, g->L, &s);
  for (int i = 0; i < 6; i++)
    if (!(fabs(x[i]) < 50)) return -1;
  grid_vertices(g, &s, m);
  if (normalise(m, g->L, ms, err) != 0) return -1;
  for (int k = 0; k < LONG_BONE_NPARAMS; k++)
    if (!isfinite(ms->params[k]) ||
        (!(ms->params[k] > 0) && (k < LONG_BONE_HEAD_ANGLE || k > LONG_BONE_TWIST_ANGLE)))
      return -1;
  residual(P, ms->params, r);
  return norm_inf(r) < 1e12 ? 0 : -1;
}

/* Solves A d = b (n by n, row-major) by Gaussian elimination with partial pivoting; -1 when singular. */
static int solve(double A[NX][NX], double b[NX], double d[NX]) {
  int n = NX;
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (!(fabs(A[piv][c]) > 1e-300)) return -1;
    if (piv != c) {
      for (int k = 0; k < n; k++) {
        double t = A[c][k];
        A[c][k] = A[piv][k];
        A[piv][k] = t;
      }
      double t = b[c];
      b[c] = b[piv];
      b[piv] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = A[r][c] / A[c][c];
      for (int k = c; k < n; k++) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; r--) {
    double s = b[r];
    for (int k = r + 1; k < n; k++) s -= A[r][k] * d[k];
    d[r] = s / A[r][r];
  }
  return 0;
}

typedef struct fit_state {
  double x[NX];
  double J[NX][NX];
  int have_jacobian;
  int fresh; /* J was made at x */
} fit_state_t;

static int jacobian(const grid_t *g, const double *P, fit_state_t *fs, const double r0[NX], mesh_t *m,
                    char err[BL_ERRLEN]) {
  long_bone_measurement_t ms;
  for (int j = 0; j < NX; j++) {
    double xj[NX], rj[NX], h = j < 6 ? 1e-3 : 1e-2; /* above the jitter of triangles changing sides */
    memcpy(xj, fs->x, sizeof xj);
    xj[j] += h;
    if (evaluate(g, P, xj, m, &ms, rj, err) != 0) return -1;
    for (int i = 0; i < NX; i++) fs->J[i][j] = (rj[i] - r0[i]) / h;
  }
  fs->have_jacobian = fs->fresh = 1;
  return 0;
}

/* Newton steps with a backtracking line search until every residual is within tol (see residual()). The
 * Jacobian is kept between steps, and from the coarse to the fine grid, while it makes progress. */
static mesh_t *fit(const grid_t *g, const double *P, fit_state_t *fs, int maxit, double tol, double *worst,
                   int *which, char err[BL_ERRLEN]) {
  mesh_t *m = mesh_new(g->K * g->M + 2, 2 * g->M * g->K);
  if (!m) {
    snprintf(err, BL_ERRLEN, "not enough memory for a bone of %zu vertices", g->K * g->M + 2);
    return NULL;
  }
  grid_faces(g, m->faces);
  long_bone_measurement_t ms;
  double r[NX];
  err[0] = 0;
  *worst = INFINITY;
  *which = 0;
  int current = evaluate(g, P, fs->x, m, &ms, r, err) == 0; /* m holds the bone of fs->x */
  for (int it = 0; current; it++) {
    *worst = norm_inf(r);
    for (int i = 0; i < NX; i++)
      if (fabs(r[i]) == *worst) *which = fitted[i];
    if (*worst <= tol || it >= maxit) {
      if (current) return m;
      break;
    }
    if (!fs->have_jacobian && jacobian(g, P, fs, r, m, err) != 0) break;
    double A[NX][NX], b[NX], d[NX];
    memcpy(A, fs->J, sizeof A);
    for (int i = 0; i < NX; i++) b[i] = -r[i];
    if (solve(A, b, d) != 0) break;
    int accepted = 0;
    for (double t = 1; t > 0.01 && !accepted; t *= 0.5) {
      double xt[NX], rt[NX];
      for (int i = 0; i < NX; i++) xt[i] = fs->x[i] + t * d[i];
      if (evaluate(g, P, xt, m, &ms, rt, err) == 0 && norm_inf(rt) < *worst) {
        memcpy(fs->x, xt, sizeof xt);
        memcpy(r, rt, sizeof rt);
        accepted = 1;
      }
    }
    if (accepted) {
      if (norm_inf(r) > 0.5 * *worst && !fs->fresh) fs->have_jacobian = 0; /* slow: a new Jacobian */
      fs->fresh = 0;
      continue;
    }
    if (fs->fresh) break; /* no progress even along a fresh Newton direction */
    if (jacobian(g, P, fs, r, m, err) != 0) break;
    current = evaluate(g, P, fs->x, m, &ms, r, err) == 0;
  }
  if (!err[0] || *worst < INFINITY)
    snprintf(err, BL_ERRLEN, "cannot make a bone with these parameters (%s cannot be reached together with "
             "the others)", long_bone_param_names[*which]);
  mesh_free(m);
  return NULL;
}

void synth_options_defaults(synth_options_t *o) {
  o->vertices = 20000;
  o->style = SYNTH_STYLE_METATARSUS;
  o->variation = 0;
  o->seed = 1;
}

void synth_long_bone_defaults(synth_style_t style, double length, double P[LONG_BONE_NPARAMS]) {
  /* a typical 80 mm chicken tarsometatarsus and a 200 mm pig femur, as fractions of the length */
  static const double frac[SYNTH_NSTYLES][LONG_BONE_NPARAMS] = {
    {1, 0.175, 0.15, 0.19, 0.115, 0, 0, 3, 5, 0.095, 0.08},
    {1, 0.30, 0.17, 0.25, 0.29, -10, 0, 6, 8, 0.11, 0.12},
  };
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
    int angle = k >= LONG_BONE_HEAD_ANGLE && k <= LONG_BONE_TWIST_ANGLE;
    P[k] = angle ? frac[style][k] : frac[style][k] * length;
  }
}

int synth_long_bone_validate(const double P[LONG_BONE_NPARAMS], const synth_options_t *o, char err[BL_ERRLEN]) {
  for (int k = 0; k < LONG_BONE_NPARAMS; k++)
    if (!isfinite(P[k])) {
      snprintf(err, BL_ERRLEN, "parameter '%s' must be a finite number (got %g)", long_bone_param_names[k], P[k]);
      return -1;
    }
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
    int angle = k >= LONG_BONE_HEAD_ANGLE && k <= LONG_BONE_TWIST_ANGLE;
    if (!angle && !(P[k] > 0)) {
      snprintf(err, BL_ERRLEN, "parameter '%s' must be positive (got %g mm)", long_bone_param_names[k], P[k]);
      return -1;
    }
    if (!angle && k != LONG_BONE_LENGTH && !(P[k] <= P[LONG_BONE_LENGTH] / 2)) {
      snprintf(err, BL_ERRLEN, "parameter '%s' (%g mm) must be at most half the length (%g mm)",
               long_bone_param_names[k], P[k], P[LONG_BONE_LENGTH]);
      return -1;
    }
    double lim = k == LONG_BONE_TWIST_ANGLE ? 40 : 30;
    if (angle && !(fabs(P[k]) <= lim)) {
      snprintf(err, BL_ERRLEN, "parameter '%s' (%g degrees) must be between -%g and %g", long_bone_param_names[k],
               P[k], lim, lim);
      return -1;
    }
  }
  static const int shaft[2] = {LONG_BONE_SHAFT_WIDTH, LONG_BONE_SHAFT_HEIGHT};
  static const int ends[2][2] = {{LONG_BONE_HEAD_WIDTH, LONG_BONE_TAIL_WIDTH},
                                 {LONG_BONE_HEAD_HEIGHT, LONG_BONE_TAIL_HEIGHT}};
  for (int d = 0; d < 2; d++)
    for (int e = 0; e < 2; e++)
      if (!(P[shaft[d]] < P[ends[d][e]])) {
        snprintf(err, BL_ERRLEN, "parameter '%s' (%g mm) must be less than '%s' (%g mm): the ends of a long bone "
                 "are wider than its shaft", long_bone_param_names[shaft[d]], P[shaft[d]],
                 long_bone_param_names[ends[d][e]], P[ends[d][e]]);
        return -1;
      }
  if (o->vertices < 500 || o->vertices > 4000000) {
    snprintf(err, BL_ERRLEN, "option 'vertices' must be between 500 and 4000000 (got %zu)", o->vertices);
    return -1;
  }
  if ((int)o->style < 0 || o->style >= SYNTH_NSTYLES) {
    snprintf(err, BL_ERRLEN, "unknown bone style %d", (int)o->style);
    return -1;
  }
  if (!(o->variation >= 0 && o->variation <= 0.2)) {
    snprintf(err, BL_ERRLEN, "option 'variation' must be between 0 and 0.2 (got %g)", o->variation);
    return -1;
  }
  return 0;
}

mesh_t *synth_long_bone(const double P[LONG_BONE_NPARAMS], const synth_options_t *o, char err[BL_ERRLEN]) {
  char scratch[BL_ERRLEN];
  if (!err) err = scratch;
  if (synth_long_bone_validate(P, o, err) != 0) return NULL;
  shape_t s = {P[LONG_BONE_HEAD_WIDTH] / 2, P[LONG_BONE_HEAD_HEIGHT] / 2, P[LONG_BONE_TAIL_WIDTH] / 2,
               P[LONG_BONE_TAIL_HEIGHT] / 2, P[LONG_BONE_SHAFT_WIDTH] / 2, P[LONG_BONE_SHAFT_HEIGHT] / 2,
               tan(P[LONG_BONE_HEAD_ANGLE] * RAD), tan(P[LONG_BONE_TAIL_ANGLE] * RAD),
               tan(P[LONG_BONE_BODY_ANGLE] * RAD / 2) * P[LONG_BONE_LENGTH] / 1.17,
               P[LONG_BONE_TWIST_ANGLE] * RAD};
  fit_state_t fs = {{0}, {{0}}, 0, 0};
  shape_to_x(&s, P[LONG_BONE_LENGTH], fs.x);
  double worst;
  int which;
  /* most of the fit on a coarse grid of the same continuous shape, the last steps at full resolution */
  const size_t coarse_n = 4000;
  int coarse = o->vertices > 2 * coarse_n;
  if (coarse) {
    grid_t gc;
    if (grid_init(&gc, P, o, coarse_n) != 0) {
      grid_free(&gc);
      snprintf(err, BL_ERRLEN, "not enough memory");
      return NULL;
    }
    mesh_t *mc = fit(&gc, P, &fs, 40, 0.3, &worst, &which, err);
    grid_free(&gc);
    if (!mc) return NULL;
    mesh_free(mc);
  }
  grid_t g;
  if (grid_init(&g, P, o, o->vertices) != 0) {
    grid_free(&g);
    snprintf(err, BL_ERRLEN, "not enough memory");
    return NULL;
  }
  mesh_t *m = fit(&g, P, &fs, coarse ? 8 : 40, 0.3, &worst, &which, err);
  grid_free(&g);
  if (m && worst > 3) {
    snprintf(err, BL_ERRLEN, "cannot make a bone with these parameters (%s cannot be reached together with "
             "the others)", long_bone_param_names[which]);
    mesh_free(m);
    return NULL;
  }
  return m;
}
