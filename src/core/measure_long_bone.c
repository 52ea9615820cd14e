/* measure_long_bone: long-bone parameters by their definitions; see measure_long_bone.h. */
#include "measure_long_bone.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "align_pca.h"
#include "measure.h"
#include "mesh_transform.h"
#include "vec3.h"

const char *const long_bone_param_names[LONG_BONE_NPARAMS + 1] = {
  "length", "head_width", "head_height", "tail_width", "tail_height", "head_angle",
  "tail_angle", "body_angle", "twist_angle", "shaft_width", "shaft_height", NULL,
};

#define NSECTIONS 7
static const double section_at[NSECTIONS] = {0.05, 0.15, 0.25, 0.5, 0.75, 0.85, 0.95};
enum { S05, S15, S25, S50, S75, S85, S95 };

typedef struct section {
  double area2;       /* twice the signed area */
  double cx6, cy6;    /* 6 A times the centroid */
  double lo[2], hi[2];
  size_t segments;
} section_t;

/* Adds the segment where face (a, b, c) crosses the plane z = h, oriented counter-clockwise seen from +z
 * for an outward-oriented closed surface, to the Green's-theorem sums of the section. */
static void add_crossing(section_t *s, const double *a, const double *b, const double *c, double h) {
  const double *v[3] = {a, b, c};
  double pts[2][2];
  int n = 0;
  for (int i = 0; i < 3 && n < 2; i++) {
    const double *p = v[i], *q = v[(i + 1) % 3];
    int up = p[2] >= h, uq = q[2] >= h;
    if (up == uq) continue;
    double t = (h - p[2]) / (q[2] - p[2]);
    pts[n][0] = p[0] + t * (q[0] - p[0]);
    pts[n][1] = p[1] + t * (q[1] - p[1]);
    n++;
  }
  if (n != 2) return;
  double nf[3];
  vec3_triangle_normal(nf, a, b, c);
  double dx = pts[1][0] - pts[0][0], dy = pts[1][1] - pts[0][1];
  /* for a counter-clockwise boundary the outward normal in the plane is (dy, -dx) */
  int flip = dy * nf[0] - dx * nf[1] < 0;
  const double *p = pts[flip], *q = pts[!flip];
  double cr = p[0] * q[1] - q[0] * p[1];
  s->area2 += cr;
  s->cx6 += (p[0] + q[0]) * cr;
  s->cy6 += (p[1] + q[1]) * cr;
  for (int k = 0; k < 2; k++) {
    const double *r = pts[k];
    for (int d = 0; d < 2; d++) {
      if (r[d] < s->lo[d]) s->lo[d] = r[d];
      if (r[d] > s->hi[d]) s->hi[d] = r[d];
    }
  }
  s->segments++;
}

/* ---- the direction of an end: bands of its surface, their normals, weighted by anisotropy ---- */

#define END_BANDS 15      /* bands of END_BAND L each, from the end's extreme z inward: the outer 15% */
#define END_BAND 0.01

typedef struct bands {
  double nxx[END_BANDS + 1], nxy[END_BANDS + 1], nyy[END_BANDS + 1]; /* area-weighted n n^T, xy part */
} bands_t;

/* Adds a face of area `area` and unit normal n at band coordinate d (distance from the end over END_BAND L)
 * to the two bands around it, with tent weights, so that a face moving along z moves its weight smoothly
 * (the fit takes finite differences of the directions); a face beyond the last band counts for nothing. */
static void add_band(bands_t *b, double d, const double n[3], double area) {
  if (!(d >= 0) || d >= END_BANDS) return;
  double k0 = floor(d), t = d - k0;
  int k = (int)k0;
  double w[2] = {area * (1 - t), area * t};
  for (int i = 0; i < 2; i++) {
    b->nxx[k + i] += w[i] * n[0] * n[0];
    b->nxy[k + i] += w[i] * n[0] * n[1];
    b->nyy[k + i] += w[i] * n[1] * n[1];
  }
}

static double band_weight(const bands_t *b) {
  double w = 0;
  for (int k = 0; k < END_BANDS; k++) w += b->nxx[k] + b->nyy[k];
  return w;
}

/* The direction of an end, in (-pi/4, pi/4]: each band's tensor gives its anisotropy D = (nxx - nyy, 2 nxy)
 * / (nxx + nyy) (twice its axis angle, with length the anisotropy), turned to the axis nearest x (D.x >= 0);
 * the bands are summed with weight |D|^4, so that the end's most directional bands (a groove, condyles,
 * a flat face) decide and round ones hardly count; half the angle of the sum is the direction. */
static double end_phi(const bands_t *b) {
  double S[2] = {0, 0};
  for (int k = 0; k < END_BANDS; k++) {
    double tr = b->nxx[k] + b->nyy[k];
    if (!(tr > 0)) continue;
    double D[2] = {(b->nxx[k] - b->nyy[k]) / tr, 2 * b->nxy[k] / tr};
    if (D[0] < 0) D[0] = -D[0], D[1] = -D[1];
    double a2 = D[0] * D[0] + D[1] * D[1], w = a2 * a2;
    S[0] += w * D[0];
    S[1] += w * D[1];
  }
  return 0.5 * atan2(S[1], S[0]);
}

static double deg(double r) { return r * 57.29577951308232; }

int measure_long_bone_as_is(const mesh_t *m, long_bone_measurement_t *out, char err[BL_ERRLEN]) {
  if (m->nvertices == 0 || m->nfaces == 0) {
    if (err) snprintf(err, BL_ERRLEN, "cannot measure an empty mesh");
    return -1;
  }
  const double *V = m->vertices;
  double z0 = V[2], z1 = V[2];
  for (size_t i = 1; i < m->nvertices; i++) {
    double z = V[3 * i + 2];
    if (z < z0) z0 = z;
    if (z > z1) z1 = z;
  }
  double L = z1 - z0;
  if (!(L > 0)) {
    if (err) snprintf(err, BL_ERRLEN, "cannot measure a flat mesh (no extent along z)");
    return -1;
  }
  double zh = z0 + 0.85 * L, zt = z0 + 0.15 * L;
  double hlo[2] = {INFINITY, INFINITY}, hhi[2] = {-INFINITY, -INFINITY};
  double tlo[2] = {INFINITY, INFINITY}, thi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < m->nvertices; i++) {
    const double *p = V + 3 * i;
    if (p[2] >= zh)
      for (int d = 0; d < 2; d++) {
        if (p[d] < hlo[d]) hlo[d] = p[d];
        if (p[d] > hhi[d]) hhi[d] = p[d];
      }
    if (p[2] <= zt)
      for (int d = 0; d < 2; d++) {
        if (p[d] < tlo[d]) tlo[d] = p[d];
        if (p[d] > thi[d]) thi[d] = p[d];
      }
  }
  section_t sec[NSECTIONS] = {{0}};
  double h[NSECTIONS];
  for (int k = 0; k < NSECTIONS; k++) {
    h[k] = z0 + section_at[k] * L;
    sec[k].lo[0] = sec[k].lo[1] = INFINITY;
    sec[k].hi[0] = sec[k].hi[1] = -INFINITY;
  }
  bands_t head, tail;
  memset(&head, 0, sizeof head);
  memset(&tail, 0, sizeof tail);
  double band = END_BAND * L;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    const double *a = V + 3 * t[0], *b = V + 3 * t[1], *c = V + 3 * t[2];
    double lo = fmin(a[2], fmin(b[2], c[2])), hi = fmax(a[2], fmax(b[2], c[2]));
    for (int k = 0; k < NSECTIONS; k++)
      if (lo < h[k] && hi >= h[k]) add_crossing(&sec[k], a, b, c, h[k]);
    double zc = (a[2] + b[2] + c[2]) / 3;
    if (zc >= z1 - END_BANDS * band || zc <= z0 + END_BANDS * band) {
      double n[3], u[3];
      vec3_triangle_normal(n, a, b, c);
      double nn = vec3_norm(n);
      if (nn > 0) {
        vec3_div(u, n, nn);
        add_band(&head, (z1 - zc) / band, u, 0.5 * nn);
        add_band(&tail, (zc - z0) / band, u, 0.5 * nn);
      }
    }
  }
  double cx[NSECTIONS], cy[NSECTIONS];
  for (int k = 0; k < NSECTIONS; k++) {
    if (sec[k].segments == 0 || !(fabs(sec[k].area2) > 0)) {
      if (err) snprintf(err, BL_ERRLEN, "the mesh has no section at %g%% of its length", 100 * section_at[k]);
      return -1;
    }
    cx[k] = sec[k].cx6 / (3 * sec[k].area2);
    cy[k] = sec[k].cy6 / (3 * sec[k].area2);
  }
  if (!(band_weight(&head) > 0) || !(band_weight(&tail) > 0)) {
    if (err) snprintf(err, BL_ERRLEN, "the mesh has no surface in its head or tail region");
    return -1;
  }
  double fz = 0.1 * L; /* z distance between the sections of each end's axis */
  double shaft = atan2(cx[S75] - cx[S25], 0.5 * L);
  double *P = out->params;
  P[LONG_BONE_LENGTH] = L;
  P[LONG_BONE_HEAD_WIDTH] = hhi[0] - hlo[0];
  P[LONG_BONE_HEAD_HEIGHT] = hhi[1] - hlo[1];
  P[LONG_BONE_TAIL_WIDTH] = thi[0] - tlo[0];
  P[LONG_BONE_TAIL_HEIGHT] = thi[1] - tlo[1];
  P[LONG_BONE_SHAFT_WIDTH] = sec[S50].hi[0] - sec[S50].lo[0];
  P[LONG_BONE_SHAFT_HEIGHT] = sec[S50].hi[1] - sec[S50].lo[1];
  P[LONG_BONE_HEAD_ANGLE] = deg(atan2(cx[S95] - cx[S85], fz) - shaft);
  P[LONG_BONE_TAIL_ANGLE] = deg(shaft - atan2(cx[S15] - cx[S05], fz));
  P[LONG_BONE_BODY_ANGLE] = deg(atan2(cy[S50] - cy[S25], 0.25 * L) - atan2(cy[S75] - cy[S50], 0.25 * L));
  out->head_phi = end_phi(&head);
  out->tail_phi = end_phi(&tail);
  P[LONG_BONE_TWIST_ANGLE] = deg(out->tail_phi - out->head_phi);
  out->z0 = z0;
  out->z1 = z1;
  out->c50[0] = cx[S50];
  out->c50[1] = cy[S50];
  double sx = cx[S75] - cx[S25], sy = cy[S75] - cy[S25], sz = 0.5 * L, sn = sqrt(sx * sx + sy * sy + sz * sz);
  out->shaft[0] = sx / sn, out->shaft[1] = sy / sn, out->shaft[2] = sz / sn;
  return 0;
}

void measure_long_bone_frame_step(const long_bone_measurement_t *ms, double M[16]) {
  /* the least rotation taking the shaft axis s onto +z (Rodrigues), then a turn about z by -head_phi */
  const double *s = ms->shaft;
  double k[3] = {s[1], -s[0], 0}, sn = sqrt(k[0] * k[0] + k[1] * k[1]), c = s[2];
  double A[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (sn > 0) {
    k[0] /= sn, k[1] /= sn;
    double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0}, K2[9];
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++) K2[3 * r + q] = K[3 * r] * K[q] + K[3 * r + 1] * K[3 + q] + K[3 * r + 2] * K[6 + q];
    for (int i = 0; i < 9; i++) A[i] += sn * K[i] + (1 - c) * K2[i];
  }
  double cr = cos(ms->head_phi), sr = -sin(ms->head_phi), R[9];
  for (int q = 0; q < 3; q++) {
    R[q] = cr * A[q] - sr * A[3 + q];
    R[3 + q] = sr * A[q] + cr * A[3 + q];
    R[6 + q] = A[6 + q];
  }
  /* about the centre of the mid-shaft section, which it keeps */
  double o[3] = {ms->c50[0], ms->c50[1], 0.5 * (ms->z0 + ms->z1)};
  for (int r = 0; r < 3; r++) {
    for (int q = 0; q < 3; q++) M[4 * r + q] = R[3 * r + q];
    M[4 * r + 3] = o[r] - (R[3 * r] * o[0] + R[3 * r + 1] * o[1] + R[3 * r + 2] * o[2]);
  }
  M[12] = M[13] = M[14] = 0;
  M[15] = 1;
}

double measure_long_bone_frame_error(const long_bone_measurement_t *ms) {
  return fmax(acos(fmin(1, ms->shaft[2])), fabs(ms->head_phi));
}

int measure_long_bone_frame(const mesh_t *m, double M[16], char err[BL_ERRLEN]) {
  mesh_t *w = mesh_copy(m);
  if (!w) {
    if (err) snprintf(err, BL_ERRLEN, "not enough memory to find the mesh's frame");
    return -1;
  }
  double T[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  long_bone_measurement_t ms;
  int status = -1;
  for (int it = 0; it < LONG_BONE_FRAME_ITERATIONS; it++) {
    if (measure_long_bone_as_is(w, &ms, err) != 0) goto done;
    if (measure_long_bone_frame_error(&ms) <= LONG_BONE_FRAME_TOLERANCE) break;
    double S[16];
    measure_long_bone_frame_step(&ms, S);
    mesh_transform(w, S);
    align_mat_mul(S, T, T);
  }
  /* then c(0.5) onto the z axis and z0 to 0 */
  double D[16] = {1, 0, 0, -ms.c50[0], 0, 1, 0, -ms.c50[1], 0, 0, 1, -ms.z0, 0, 0, 0, 1};
  align_mat_mul(D, T, M);
  status = 0;
done:
  mesh_free(w);
  return status;
}

int measure_long_bone(const mesh_t *m, double params[LONG_BONE_NPARAMS], char err[BL_ERRLEN]) {
  if (measure_check_bone_frame(m, err) != 0) return -1;
  mesh_t *smooth = measure_smoothed_copy(m, err);
  if (!smooth) return -1;
  /* and in the bone's own canonical frame, found from its shape: an alignment onto another bone leaves a
   * turn of a degree or two, and the ends' sections are cut by planes normal to z */
  double M[16];
  long_bone_measurement_t ms;
  int status = measure_long_bone_frame(smooth, M, err);
  if (status == 0) {
    mesh_transform(smooth, M);
    status = measure_long_bone_as_is(smooth, &ms, err);
  }
  mesh_free(smooth);
  if (status != 0) return -1;
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) params[k] = ms.params[k];
  return 0;
}
