/* synth_measure: long-bone parameters by the definitions of synth_long_bone.h. */
#include "synth_measure.h"

#include <math.h>
#include <stdio.h>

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
  double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2];
  double dx = pts[1][0] - pts[0][0], dy = pts[1][1] - pts[0][1];
  /* for a counter-clockwise boundary the outward normal in the plane is (dy, -dx) */
  int flip = dy * nx - dx * ny < 0;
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

typedef struct moments {
  double w, sx, sy, sxx, sxy, syy;
} moments_t;

/* Exact area integrals of 1, x, y, xx, xy, yy over a triangle. */
static void add_moments(moments_t *mo, const double *a, const double *b, const double *c, double area) {
  double s[2] = {a[0] + b[0] + c[0], a[1] + b[1] + c[1]};
  mo->w += area;
  mo->sx += area * s[0] / 3;
  mo->sy += area * s[1] / 3;
  mo->sxx += area / 12 * (a[0] * a[0] + b[0] * b[0] + c[0] * c[0] + s[0] * s[0]);
  mo->syy += area / 12 * (a[1] * a[1] + b[1] * b[1] + c[1] * c[1] + s[1] * s[1]);
  mo->sxy += area / 12 * (a[0] * a[1] + b[0] * b[1] + c[0] * c[1] + s[0] * s[1]);
}

/* Direction of the principal axis nearest to x, in (-pi/4, pi/4]. */
static double principal_phi(const moments_t *mo) {
  double mx = mo->sx / mo->w, my = mo->sy / mo->w;
  double cxx = mo->sxx / mo->w - mx * mx, cyy = mo->syy / mo->w - my * my, cxy = mo->sxy / mo->w - mx * my;
  double phi = 0.5 * atan2(2 * cxy, cxx - cyy); /* the major axis, in (-pi/2, pi/2] */
  const double q = 0.7853981633974483;
  if (phi > q) phi -= 2 * q;
  else if (phi <= -q) phi += 2 * q;
  return phi;
}

static double deg(double r) { return r * 57.29577951308232; }

int synth_measure(const mesh_t *m, synth_measurement_t *out, char err[BL_ERRLEN]) {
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
  moments_t head = {0}, tail = {0};
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    const double *a = V + 3 * t[0], *b = V + 3 * t[1], *c = V + 3 * t[2];
    double lo = fmin(a[2], fmin(b[2], c[2])), hi = fmax(a[2], fmax(b[2], c[2]));
    for (int k = 0; k < NSECTIONS; k++)
      if (lo < h[k] && hi >= h[k]) add_crossing(&sec[k], a, b, c, h[k]);
    double zc = (a[2] + b[2] + c[2]) / 3;
    if (zc >= zh || zc <= zt) {
      double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
      double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      add_moments(zc >= zh ? &head : &tail, a, b, c, area);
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
  if (!(head.w > 0) || !(tail.w > 0)) {
    if (err) snprintf(err, BL_ERRLEN, "the mesh has no surface in its head or tail region");
    return -1;
  }
  double fz = 0.1 * L; /* z distance between the sections of each end's axis */
  double shaft = atan2(cx[S75] - cx[S25], 0.5 * L);
  double *P = out->params;
  P[SYNTH_LENGTH] = L;
  P[SYNTH_HEAD_WIDTH] = hhi[0] - hlo[0];
  P[SYNTH_HEAD_HEIGHT] = hhi[1] - hlo[1];
  P[SYNTH_TAIL_WIDTH] = thi[0] - tlo[0];
  P[SYNTH_TAIL_HEIGHT] = thi[1] - tlo[1];
  P[SYNTH_SHAFT_WIDTH] = sec[S50].hi[0] - sec[S50].lo[0];
  P[SYNTH_SHAFT_HEIGHT] = sec[S50].hi[1] - sec[S50].lo[1];
  P[SYNTH_HEAD_ANGLE] = deg(atan2(cx[S95] - cx[S85], fz) - shaft);
  P[SYNTH_TAIL_ANGLE] = deg(shaft - atan2(cx[S15] - cx[S05], fz));
  P[SYNTH_BODY_ANGLE] = deg(atan2(cy[S50] - cy[S25], 0.25 * L) - atan2(cy[S75] - cy[S50], 0.25 * L));
  out->head_phi = principal_phi(&head);
  out->tail_phi = principal_phi(&tail);
  P[SYNTH_TWIST_ANGLE] = deg(out->tail_phi - out->head_phi);
  out->z0 = z0;
  out->z1 = z1;
  out->c50[0] = cx[S50];
  out->c50[1] = cy[S50];
  return 0;
}
