/* align_pca: principal-axes frame of a bone surface; see align_pca.h for the sign rules. */
#include "align_pca.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vec3.h"

void align_eigen3(const double A[9], double values[3], double vectors[3][3]) {
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) a[i][j] = 0.5 * (A[3 * i + j] + A[3 * j + i]);
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    double scale = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
    if (!(off > 1e-300) || off <= 1e-17 * scale) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0) continue;
        double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; k++) { /* A <- A J */
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) { /* A <- J^T A */
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) { /* V <- V J; columns are eigenvectors */
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int order[3] = {0, 1, 2};
  for (int i = 0; i < 2; i++)
    for (int j = i + 1; j < 3; j++)
      if (a[order[j]][order[j]] < a[order[i]][order[i]]) {
        int t = order[i];
        order[i] = order[j];
        order[j] = t;
      }
  for (int k = 0; k < 3; k++) {
    values[k] = a[order[k]][order[k]];
    for (int d = 0; d < 3; d++) vectors[k][d] = v[d][order[k]];
  }
  /* right-handed: vectors[2] = vectors[0] x vectors[1] */
  if (vec3_triple(vectors[2], vectors[0], vectors[1]) < 0)
    for (int d = 0; d < 3; d++) vectors[2][d] = -vectors[2][d];
}

/* int over the triangle of f^3 for the linear f with corner values u, divided by the area: h3(u) / 10 */
static double cube_mean(const double u[3]) {
  double s = 0;
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++)
      for (int k = j; k < 3; k++) s += u[i] * u[j] * u[k];
  return s / 10;
}

/* third moment along e, per unit area, of the faces (all, or those whose centroid has p.ez >= zmin) */
static double third_moment(const mesh_t *m, const double c[3], const double e[3], const double ez[3], double zmin,
                           int region) {
  double s = 0, w = 0;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    const double *p[3] = {m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2]};
    double u[3], h = 0;
    for (int i = 0; i < 3; i++) {
      double d[3];
      vec3_sub(d, p[i], c);
      u[i] = vec3_dot(d, e);
      h += vec3_dot(d, ez) / 3;
    }
    if (region && h < zmin) continue;
    double a = vec3_triangle_area(p[0], p[1], p[2]);
    s += a * cube_mean(u);
    w += a;
  }
  return w > 0 ? s / w : 0;
}

/* The extent of the vertices along e, measured from c. */
static void extent_along(const mesh_t *m, const double c[3], const double e[3], double *lo, double *hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (size_t i = 0; i < m->nvertices; i++) {
    const double *p = m->vertices + 3 * i;
    double d[3];
    vec3_sub(d, p, c);
    double h = vec3_dot(d, e);
    if (h < *lo) *lo = h;
    if (h > *hi) *hi = h;
  }
}

/* Areas of the faces whose centroid lies within `band` of the extent from each end along e: lo and hi. */
static void end_areas(const mesh_t *m, const double c[3], const double e[3], double band, double *lo, double *hi) {
  double zlo, zhi;
  extent_along(m, c, e, &zlo, &zhi);
  double w = band * (zhi - zlo);
  *lo = *hi = 0;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    const double *p[3] = {m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2]};
    double h = 0;
    for (int i = 0; i < 3; i++) {
      double d[3];
      vec3_sub(d, p[i], c);
      h += vec3_dot(d, e) / 3;
    }
    if (h > zhi - w) *hi += vec3_triangle_area(p[0], p[1], p[2]);
    if (h < zlo + w) *lo += vec3_triangle_area(p[0], p[1], p[2]);
  }
}

int align_pca_frame(const mesh_t *m, align_frame_t *fr, char err[BL_ERRLEN]) {
  return align_pca_frame_rule(m, ALIGN_PROXIMAL_MOMENT, fr, err);
}

int align_pca_frame_rule(const mesh_t *m, align_proximal_t rule, align_frame_t *fr, char err[BL_ERRLEN]) {
  memset(fr, 0, sizeof *fr);
  double A = 0, c[3] = {0, 0, 0};
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    const double *a = m->vertices + 3 * t[0], *b = m->vertices + 3 * t[1], *d = m->vertices + 3 * t[2];
    double ar = vec3_triangle_area(a, b, d);
    A += ar;
    for (int k = 0; k < 3; k++) c[k] += ar * (a[k] + b[k] + d[k]) / 3;
  }
  if (!isfinite(A)) {
    snprintf(err, BL_ERRLEN, "the mesh has non-finite coordinates");
    return -1;
  }
  if (!(A > 0)) {
    snprintf(err, BL_ERRLEN, "the mesh has no area (%zu faces): it has no principal axes", m->nfaces);
    return -1;
  }
  vec3_div(c, c, A);
  /* covariance about c: int (p - c)(p - c)^T dA = sum A/12 (sum d_i d_i^T + s s^T), d_i = v_i - c */
  double C[9] = {0};
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    double d[3][3], s[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++) {
        d[i][k] = m->vertices[3 * t[i] + k] - c[k];
        s[k] += d[i][k];
      }
    double ar = vec3_triangle_area(m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2]) / 12;
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++)
        C[3 * r + q] += ar * (d[0][r] * d[0][q] + d[1][r] * d[1][q] + d[2][r] * d[2][q] + s[r] * s[q]);
  }
  for (int k = 0; k < 9; k++) C[k] /= A;
  double val[3], vec[3][3];
  align_eigen3(C, val, vec);
  if (!(val[2] - val[1] > 1e-9 * val[2]) || !(val[1] - val[0] > 1e-9 * val[2])) {
    snprintf(err, BL_ERRLEN, "the mesh's principal axes are not defined (two of its variances are equal: "
                             "%.6g, %.6g, %.6g mm^2)", val[0], val[1], val[2]);
    return -1;
  }
  double ez[3], ex[3], ey[3];
  memcpy(ez, vec[2], sizeof ez);
  memcpy(ex, vec[1], sizeof ex);
  /* z: the end with more surface far out goes to +z (negative third moment means the long tail is at -z,
   * the bulk at +z; see the header for why that is the proximal end) */
  double kz = third_moment(m, c, ez, ez, 0, 0);
  fr->third[2] = fabs(kz);
  if (rule == ALIGN_PROXIMAL_PLATEAU) {
    /* the end with more surface in its last 2 % of the extent: an articular plateau */
    double lo, hi;
    end_areas(m, c, ez, 0.02, &lo, &hi);
    fr->plateau = hi >= lo ? (lo > 0 ? hi / lo : INFINITY) : (hi > 0 ? lo / hi : INFINITY);
    kz = hi - lo;
    if (!(fr->plateau >= 1.1)) kz = 0; /* within 10 %: not decided by the shape */
  } else if (fabs(kz) < 1e-3 * pow(val[2], 1.5)) {
    kz = 0;
  }
  if (kz == 0) {
    fr->ambiguous |= 4;
    kz = ez[2] < 0 ? -1 : 1;
  }
  if (kz < 0)
    for (int k = 0; k < 3; k++) ez[k] = -ez[k];
  /* the proximal region: faces whose centroid lies in the top quarter of the z extent */
  double zlo, zhi;
  extent_along(m, c, ez, &zlo, &zhi);
  double kx = third_moment(m, c, ex, ez, zhi - 0.25 * (zhi - zlo), 1);
  if (fabs(kx) < 1e-3 * pow(val[1], 1.5)) {
    fr->ambiguous |= 1;
    kx = ex[0] < 0 ? 1 : -1;
  }
  if (kx > 0)
    for (int k = 0; k < 3; k++) ex[k] = -ex[k];
  vec3_cross(ey, ez, ex);
  memcpy(fr->centroid, c, sizeof c);
  memcpy(fr->axes[0], ex, sizeof ex);
  memcpy(fr->axes[1], ey, sizeof ey);
  memcpy(fr->axes[2], ez, sizeof ez);
  fr->variance[0] = val[1];
  fr->variance[1] = val[0];
  fr->variance[2] = val[2];
  fr->third[0] = -fabs(kx);
  fr->area = A;
  return 0;
}

void align_frame_matrix(const align_frame_t *f, double M[16]) {
  for (int r = 0; r < 3; r++) {
    for (int k = 0; k < 3; k++) M[4 * r + k] = f->axes[r][k];
    M[4 * r + 3] = -vec3_dot(f->axes[r], f->centroid);
  }
  M[12] = M[13] = M[14] = 0;
  M[15] = 1;
}

int align_pca(const mesh_t *m, double M[16], char err[BL_ERRLEN]) {
  align_frame_t f;
  if (align_pca_frame(m, &f, err) != 0) return -1;
  align_frame_matrix(&f, M);
  return 0;
}

void align_mat_mul(const double A[16], const double B[16], double C[16]) {
  double T[16];
  for (int r = 0; r < 4; r++)
    for (int q = 0; q < 4; q++) {
      double s = 0;
      for (int k = 0; k < 4; k++) s += A[4 * r + k] * B[4 * k + q];
      T[4 * r + q] = s;
    }
  memcpy(C, T, sizeof T);
}

void align_mat_inverse_similarity(const double M[16], double inv[16]) {
  /* M = [s R, t]: inverse [R^T / s, -R^T t / s]; s^2 is the squared norm of a row of s R */
  double s2 = M[0] * M[0] + M[1] * M[1] + M[2] * M[2], T[16];
  for (int r = 0; r < 3; r++) {
    for (int q = 0; q < 3; q++) T[4 * r + q] = M[4 * q + r] / s2;
    T[4 * r + 3] = -(T[4 * r] * M[3] + T[4 * r + 1] * M[7] + T[4 * r + 2] * M[11]);
  }
  T[12] = T[13] = T[14] = 0;
  T[15] = 1;
  memcpy(inv, T, sizeof T);
}

void align_mat_apply(const double M[16], const double p[3], double out[3]) {
  double o[3];
  for (int r = 0; r < 3; r++) o[r] = M[4 * r] * p[0] + M[4 * r + 1] * p[1] + M[4 * r + 2] * p[2] + M[4 * r + 3];
  memcpy(out, o, sizeof o);
}
