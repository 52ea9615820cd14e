/* closest: exact closest-point queries on a triangle mesh over an Embree 3 BVH. See closest.h. */
#include "closest.h"

#include <embree3/rtcore.h>
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "radix_sort.h"

#define CHUNK 2048 /* batch points per task: consecutive points share a warm start */

struct closest_index {
  const mesh_t *mesh;
  double scale;             /* largest absolute coordinate: the size of float rounding in Embree */
  RTCScene faces;           /* one user primitive per face, or NULL */
  RTCScene vertices;        /* one user primitive per vertex, or NULL */
  float *fvertices;         /* nvertices by 3 (+1 padding): the float copy Embree's triangle BVH is built on */
  double *face_normals;     /* nfaces by 3, unit (zero for a degenerate face) */
  double *edge_normals;     /* nfaces by 3 by 3: pseudo-normal of edge k of face f */
  double *vertex_normals;   /* nvertices by 3: angle-weighted pseudo-normals */
};

/* ---- Embree device: one per process, made on first use ---- */

static RTCDevice device;
static char device_error[256];
static pthread_once_t device_once = PTHREAD_ONCE_INIT;

static void on_device_error(void *user, enum RTCError code, const char *msg) {
  (void)user;
  snprintf(device_error, sizeof device_error, "embree error %d: %s", (int)code, msg ? msg : "");
}

static void make_device(void) {
  device = rtcNewDevice(NULL);
  if (device) rtcSetDeviceErrorFunction(device, on_device_error, NULL);
}

/* ---- the exact closest point on a triangle ---- */

static inline double dmin(double a, double b) { return a < b ? a : b; }
static inline double dmax(double a, double b) { return a > b ? a : b; }
static inline double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void sub3(double r[3], const double a[3], const double b[3]) {
  r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2];
}
static inline void cross3(double r[3], const double a[3], const double b[3]) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

/* The feature of a triangle nearest p, its barycentric coordinates and the squared distance, without the
 * point itself: cheap enough for every candidate of a query. */
typedef struct near {
  double d2;
  double w[3];
  int feature, local;
} near_t;

static inline double dist2(const double a[3], const double b[3]) {
  double d[3];
  sub3(d, a, b);
  return dot3(d, d);
}

static inline void near_vertex(near_t *r, const double p[3], const double *const v[3], int c) {
  r->w[0] = r->w[1] = r->w[2] = 0;
  r->w[c] = 1;
  r->feature = CLOSEST_VERTEX;
  r->local = c;
  r->d2 = dist2(p, v[c]);
}

/* Point of edge e (from corner e to corner e + 1) at parameter t. */
static inline void near_edge(near_t *r, const double p[3], const double *const v[3], int e, double t) {
  int f = (e + 1) % 3;
  r->w[0] = r->w[1] = r->w[2] = 0;
  r->w[e] = 1 - t;
  r->w[f] = t;
  r->feature = CLOSEST_EDGE;
  r->local = e;
  double q[3];
  for (int k = 0; k < 3; k++) q[k] = v[e][k] + t * (v[f][k] - v[e][k]);
  r->d2 = dist2(p, q);
}

/* A degenerate triangle is its three edges (as segments). */
static void near_segments(near_t *r, const double p[3], const double *const v[3]) {
  r->d2 = INFINITY;
  for (int e = 0; e < 3; e++) {
    const double *a = v[e], *b = v[(e + 1) % 3];
    double ab[3], ap[3];
    sub3(ab, b, a);
    sub3(ap, p, a);
    double len2 = dot3(ab, ab), t = len2 > 0 ? dot3(ap, ab) / len2 : 0;
    near_t h;
    if (t <= 0) near_vertex(&h, p, v, e);
    else if (t >= 1) near_vertex(&h, p, v, (e + 1) % 3);
    else near_edge(&h, p, v, e, t);
    if (h.d2 < r->d2) *r = h;
  }
}

/* Voronoi regions of the triangle, after Ericson, Real-Time Collision Detection, 5.1.5. */
static void near_triangle(near_t *r, const double p[3], const double *const v[3]) {
  double ab[3], ac[3], ap[3], bp[3], cp[3], n[3];
  sub3(ab, v[1], v[0]);
  sub3(ac, v[2], v[0]);
  cross3(n, ab, ac);
  double nn = dot3(n, n);
  if (!(nn > DBL_EPSILON * DBL_EPSILON * dot3(ab, ab) * dot3(ac, ac))) {
    near_segments(r, p, v);
    return;
  }
  sub3(ap, p, v[0]);
  double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) { near_vertex(r, p, v, 0); return; }
  sub3(bp, p, v[1]);
  double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) { near_vertex(r, p, v, 1); return; }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { near_edge(r, p, v, 0, d1 / (d1 - d3)); return; }
  sub3(cp, p, v[2]);
  double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) { near_vertex(r, p, v, 2); return; }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) { near_edge(r, p, v, 2, 1 - d2 / (d2 - d6)); return; }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    near_edge(r, p, v, 1, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    return;
  }
  double s = va + vb + vc;
  if (!(s > 0)) { /* nearly degenerate: rounding put p in no region */
    near_segments(r, p, v);
    return;
  }
  r->w[1] = vb / s;
  r->w[2] = vc / s;
  r->w[0] = 1 - r->w[1] - r->w[2];
  r->feature = CLOSEST_FACE;
  r->local = 0;
  /* the distance to the plane: more accurate than |p - point| */
  double h = dot3(ap, n);
  r->d2 = h * h / nn;
}

static void fill_hit(closest_hit_t *h, const near_t *r, const double *const v[3]) {
  memcpy(h->bary, r->w, sizeof h->bary);
  if (r->feature == CLOSEST_VERTEX)
    memcpy(h->point, v[r->local], sizeof h->point); /* exact, no rounding from the weighted sum */
  else
    for (int k = 0; k < 3; k++) h->point[k] = r->w[0] * v[0][k] + r->w[1] * v[1][k] + r->w[2] * v[2][k];
  h->distance = sqrt(r->d2);
  h->feature = (uint8_t)r->feature;
  h->local = (uint8_t)r->local;
}

void closest_on_triangle(const double p[3], const double a[3], const double b[3], const double c[3],
                         closest_hit_t *hit) {
  const double *v[3] = {a, b, c};
  near_t r;
  near_triangle(&r, p, v);
  fill_hit(hit, &r, v);
}

/* ---- Embree callbacks ---- */

typedef struct query {
  const closest_index_t *ix;
  const double *p;
  closest_hit_t best;
  double slack; /* added to the radius: float rounding of the query point and of Embree's tests */
} query_t;

static float radius_up(double r) {
  float f = (float)r;
  if ((double)f < r) f = nextafterf(f, INFINITY);
  return f;
}

static void round_box(struct RTCBounds *o, const double lo[3], const double hi[3]) {
  float l[3], h[3];
  for (int k = 0; k < 3; k++) {
    l[k] = (float)lo[k];
    if ((double)l[k] > lo[k]) l[k] = nextafterf(l[k], -INFINITY);
    h[k] = (float)hi[k];
    if ((double)h[k] < hi[k]) h[k] = nextafterf(h[k], INFINITY);
  }
  o->lower_x = l[0]; o->lower_y = l[1]; o->lower_z = l[2];
  o->upper_x = h[0]; o->upper_y = h[1]; o->upper_z = h[2];
}

static void vertex_bounds(const struct RTCBoundsFunctionArguments *args) {
  const mesh_t *m = ((const closest_index_t *)args->geometryUserPtr)->mesh;
  const double *x = m->vertices + 3 * (size_t)args->primID;
  round_box(args->bounds_o, x, x);
}

static bool face_query(struct RTCPointQueryFunctionArguments *args) {
  query_t *q = args->userPtr;
  const mesh_t *m = q->ix->mesh;
  const uint32_t *f = m->faces + 3 * (size_t)args->primID;
  const double *v[3] = {m->vertices + 3 * (size_t)f[0], m->vertices + 3 * (size_t)f[1],
                        m->vertices + 3 * (size_t)f[2]};
  double best2 = q->best.distance * q->best.distance;
  /* The triangle's box first: Embree hands over whole leaves, whose other triangles are often far.
   * Branch-free (maxsd, minsd): which side of the box p is on is not predictable. */
  double box2 = 0;
  for (int k = 0; k < 3; k++) {
    double lo = dmin(dmin(v[0][k], v[1][k]), v[2][k]), hi = dmax(dmax(v[0][k], v[1][k]), v[2][k]);
    double d = dmax(dmax(lo - q->p[k], q->p[k] - hi), 0);
    box2 += d * d;
  }
  if (box2 > best2) return false;
  near_t r;
  near_triangle(&r, q->p, v);
  if (r.d2 < best2 || (r.d2 == best2 && args->primID < q->best.face)) {
    fill_hit(&q->best, &r, v);
    q->best.face = args->primID;
    args->query->radius = radius_up(q->best.distance * (1 + 1e-6) + q->slack);
    return true;
  }
  return false;
}

static bool vertex_query(struct RTCPointQueryFunctionArguments *args) {
  query_t *q = args->userPtr;
  const double *x = q->ix->mesh->vertices + 3 * (size_t)args->primID;
  double d[3];
  sub3(d, q->p, x);
  double dist = sqrt(dot3(d, d));
  if (dist < q->best.distance || (dist == q->best.distance && args->primID < q->best.face)) {
    q->best.distance = dist;
    q->best.face = args->primID;
    memcpy(q->best.point, x, sizeof q->best.point);
    q->best.bary[0] = 1; q->best.bary[1] = q->best.bary[2] = 0;
    q->best.feature = CLOSEST_VERTEX;
    q->best.local = 0;
    args->query->radius = radius_up(dist * (1 + 1e-6) + q->slack);
    return true;
  }
  return false;
}

static RTCScene finish_scene(RTCScene scene, RTCGeometry g, char err[BL_ERRLEN]) {
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE || device_error[0]) {
    rtcReleaseScene(scene);
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: %s",
             device_error[0] ? device_error : "embree failed");
    return NULL;
  }
  return scene;
}

static RTCScene new_scene(RTCGeometry *g, enum RTCGeometryType type, char err[BL_ERRLEN]) {
  device_error[0] = 0;
  RTCScene scene = rtcNewScene(device);
  *g = scene ? rtcNewGeometry(device, type) : NULL;
  if (!*g) {
    if (scene) rtcReleaseScene(scene);
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: %s",
             device_error[0] ? device_error : "out of memory");
    return NULL;
  }
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  return scene;
}

/* Faces: Embree's triangle BVH over a float copy of the vertices and the mesh's own index array. Float
 * rounding moves a box by at most 2^-24 of the largest coordinate, far less than the query slack. */
static RTCScene build_faces(closest_index_t *ix, char err[BL_ERRLEN]) {
  const mesh_t *m = ix->mesh;
  ix->fvertices = malloc((3 * m->nvertices + 1) * sizeof(float));
  if (!ix->fvertices) {
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: out of memory");
    return NULL;
  }
  for (size_t i = 0; i < 3 * m->nvertices; i++) ix->fvertices[i] = (float)m->vertices[i];
  RTCGeometry g;
  RTCScene scene = new_scene(&g, RTC_GEOMETRY_TYPE_TRIANGLE, err);
  if (!scene) return NULL;
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, ix->fvertices, 0,
                             3 * sizeof(float), m->nvertices);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m->faces, 0,
                             3 * sizeof(uint32_t), m->nfaces);
  rtcSetGeometryUserData(g, ix);
  rtcSetGeometryPointQueryFunction(g, face_query);
  return finish_scene(scene, g, err);
}

/* Vertices: a user primitive per vertex, its box rounded outward. */
static RTCScene build_vertices(closest_index_t *ix, char err[BL_ERRLEN]) {
  RTCGeometry g;
  RTCScene scene = new_scene(&g, RTC_GEOMETRY_TYPE_USER, err);
  if (!scene) return NULL;
  rtcSetGeometryUserPrimitiveCount(g, (unsigned)ix->mesh->nvertices);
  rtcSetGeometryUserData(g, ix);
  rtcSetGeometryBoundsFunction(g, vertex_bounds, ix);
  rtcSetGeometryPointQueryFunction(g, vertex_query);
  return finish_scene(scene, g, err);
}

/* ---- pseudo-normals for the sign ---- */

typedef struct half_edge {
  uint64_t key;   /* smaller vertex index << 32 | larger */
  uint32_t face;
  uint32_t local;
} half_edge_t;

static int cmp_half_edge(const void *x, const void *y) {
  const half_edge_t *a = x, *b = y;
  return a->key < b->key ? -1 : a->key > b->key ? 1 : 0;
}

static int build_normals(closest_index_t *ix, char err[BL_ERRLEN]) {
  const mesh_t *m = ix->mesh;
  size_t nf = m->nfaces, nv = m->nvertices;
  ix->face_normals = calloc(3 * nf, sizeof(double));
  ix->edge_normals = calloc(9 * nf, sizeof(double));
  ix->vertex_normals = calloc(3 * (nv ? nv : 1), sizeof(double));
  half_edge_t *he = malloc(3 * nf * sizeof *he);
  if (!ix->face_normals || !ix->edge_normals || !ix->vertex_normals || !he) {
    free(he);
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: out of memory");
    return -1;
  }
  const double *V = m->vertices;
  for (size_t f = 0; f < nf; f++) {
    const uint32_t *t = m->faces + 3 * f;
    const double *v[3] = {V + 3 * (size_t)t[0], V + 3 * (size_t)t[1], V + 3 * (size_t)t[2]};
    double e1[3], e2[3], n[3];
    sub3(e1, v[1], v[0]);
    sub3(e2, v[2], v[0]);
    cross3(n, e1, e2);
    double len = sqrt(dot3(n, n));
    if (len > 0)
      for (int k = 0; k < 3; k++) ix->face_normals[3 * f + k] = n[k] / len;
    const double *fn = ix->face_normals + 3 * f;
    for (int c = 0; c < 3; c++) {
      double u[3], w[3];
      sub3(u, v[(c + 1) % 3], v[c]);
      sub3(w, v[(c + 2) % 3], v[c]);
      double lu = sqrt(dot3(u, u)), lw = sqrt(dot3(w, w));
      double cosang = lu > 0 && lw > 0 ? dot3(u, w) / (lu * lw) : 1;
      double angle = acos(cosang > 1 ? 1 : cosang < -1 ? -1 : cosang);
      for (int k = 0; k < 3; k++) ix->vertex_normals[3 * (size_t)t[c] + k] += angle * fn[k];
      uint32_t i = t[c], j = t[(c + 1) % 3];
      he[3 * f + c].key = i < j ? ((uint64_t)i << 32 | j) : ((uint64_t)j << 32 | i);
      he[3 * f + c].face = (uint32_t)f;
      he[3 * f + c].local = (uint32_t)c;
    }
  }
  /* Edge pseudo-normal: the sum of the normals of the faces sharing the edge. */
  qsort(he, 3 * nf, sizeof *he, cmp_half_edge);
  for (size_t i = 0; i < 3 * nf;) {
    size_t j = i;
    double s[3] = {0, 0, 0};
    for (; j < 3 * nf && he[j].key == he[i].key; j++)
      for (int k = 0; k < 3; k++) s[k] += ix->face_normals[3 * (size_t)he[j].face + k];
    for (size_t h = i; h < j; h++)
      memcpy(ix->edge_normals + 9 * (size_t)he[h].face + 3 * he[h].local, s, sizeof s);
    i = j;
  }
  free(he);
  return 0;
}

int closest_sign(const closest_index_t *ix, const double p[3], const closest_hit_t *hit) {
  const double *n;
  if (hit->feature == CLOSEST_FACE)
    n = ix->face_normals + 3 * (size_t)hit->face;
  else if (hit->feature == CLOSEST_EDGE)
    n = ix->edge_normals + 9 * (size_t)hit->face + 3 * hit->local;
  else
    n = ix->vertex_normals + 3 * (size_t)ix->mesh->faces[3 * (size_t)hit->face + hit->local];
  double d[3];
  sub3(d, p, hit->point);
  double s = dot3(d, n);
  return s > 0 ? 1 : s < 0 ? -1 : 0;
}

/* ---- the index ---- */

void closest_index_free(void *index) {
  closest_index_t *ix = index;
  if (!ix) return;
  if (ix->faces) rtcReleaseScene(ix->faces);
  if (ix->vertices) rtcReleaseScene(ix->vertices);
  free(ix->fvertices);
  free(ix->face_normals);
  free(ix->edge_normals);
  free(ix->vertex_normals);
  free(ix);
}

closest_index_t *closest_index_get(mesh_t *m, unsigned what, char err[BL_ERRLEN]) {
  if (what & CLOSEST_SIGNS) what |= CLOSEST_FACES;
  if ((what & CLOSEST_FACES) && m->nfaces == 0) {
    snprintf(err, BL_ERRLEN, "mesh has no faces");
    return NULL;
  }
  if (m->nvertices == 0) {
    snprintf(err, BL_ERRLEN, "mesh has no vertices");
    return NULL;
  }
  if (m->nfaces > 0xffffffffu || m->nvertices > 0xffffffffu) {
    snprintf(err, BL_ERRLEN, "mesh too large for the closest-point index");
    return NULL;
  }
  closest_index_t *ix = m->index;
  if (ix && (m->index_version != m->version || m->index_free != closest_index_free)) {
    if (m->index_free) m->index_free(ix);
    m->index = NULL;
    ix = NULL;
  }
  if (!ix) {
    double scale = 0;
    for (size_t i = 0; i < 3 * m->nvertices; i++) {
      double x = m->vertices[i];
      if (!isfinite(x)) {
        snprintf(err, BL_ERRLEN, "mesh has a non-finite coordinate (vertex %zu)", i / 3 + 1);
        return NULL;
      }
      if (fabs(x) > scale) scale = fabs(x);
    }
    if (scale > 1e30) {
      snprintf(err, BL_ERRLEN, "mesh coordinates too large for the closest-point index (%g)", scale);
      return NULL;
    }
    pthread_once(&device_once, make_device);
    if (!device) {
      snprintf(err, BL_ERRLEN, "cannot start embree (rtcNewDevice failed)");
      return NULL;
    }
    ix = calloc(1, sizeof *ix);
    if (!ix) {
      snprintf(err, BL_ERRLEN, "cannot build the closest-point index: out of memory");
      return NULL;
    }
    ix->mesh = m;
    ix->scale = scale;
    m->index = ix;
    m->index_version = m->version;
    m->index_free = closest_index_free;
  }
  if ((what & CLOSEST_FACES) && !ix->faces) {
    ix->faces = build_faces(ix, err);
    if (!ix->faces) return NULL;
  }
  if ((what & CLOSEST_VERTICES) && !ix->vertices) {
    ix->vertices = build_vertices(ix, err);
    if (!ix->vertices) return NULL;
  }
  if ((what & CLOSEST_SIGNS) && !ix->face_normals) {
    if (build_normals(ix, err) != 0) {
      free(ix->face_normals);
      free(ix->edge_normals);
      free(ix->vertex_normals);
      ix->face_normals = ix->edge_normals = ix->vertex_normals = NULL;
      return NULL;
    }
  }
  return ix;
}

/* One query; `hint`, when not NULL, is a previous answer whose face (or vertex) bounds the search. */
static void query_one(const closest_index_t *ix, const double p[3], int vertex, const closest_hit_t *hint,
                      closest_hit_t *hit) {
  const mesh_t *m = ix->mesh;
  query_t q = {.ix = ix, .p = p};
  double pscale = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
  q.slack = 1e-6 * (ix->scale + pscale) + DBL_MIN;
  q.best.distance = INFINITY;
  q.best.face = UINT32_MAX;
  if (hint) {
    uint32_t h = hint->face;
    if (vertex) {
      const double *x = m->vertices + 3 * (size_t)h;
      double d[3];
      sub3(d, p, x);
      q.best = *hint;
      q.best.distance = sqrt(dot3(d, d));
      memcpy(q.best.point, x, sizeof q.best.point);
    } else {
      const uint32_t *f = m->faces + 3 * (size_t)h;
      closest_on_triangle(p, m->vertices + 3 * (size_t)f[0], m->vertices + 3 * (size_t)f[1],
                          m->vertices + 3 * (size_t)f[2], &q.best);
      q.best.face = h;
    }
  }
  struct RTCPointQuery pq;
  pq.x = (float)p[0];
  pq.y = (float)p[1];
  pq.z = (float)p[2];
  pq.time = 0;
  pq.radius = isfinite(q.best.distance) ? radius_up(q.best.distance * (1 + 1e-6) + q.slack) : INFINITY;
  struct RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(vertex ? ix->vertices : ix->faces, &pq, &ctx, NULL, &q);
  *hit = q.best;
}

void closest_point(const closest_index_t *ix, const double p[3], closest_hit_t *hit) {
  query_one(ix, p, 0, NULL, hit);
}

void closest_vertex(const closest_index_t *ix, const double p[3], closest_hit_t *hit) {
  query_one(ix, p, 1, NULL, hit);
}

/* Spreads the low 21 bits of x to every third bit. */
static uint64_t spread3(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/* The order of the points along a Morton (Z-order) curve: nearby queries run one after another, so each
 * starts from its predecessor's answer and finds the BVH nodes it needs in the cache. NULL when out of
 * memory (then the given order is used). */
static uint32_t *morton_order(const double *points, size_t n) {
  uint64_t *key = malloc(n * sizeof *key);
  uint32_t *order = malloc(n * sizeof *order);
  if (!key || !order) {
    free(key);
    free(order);
    return NULL;
  }
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      double x = points[3 * i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  double ext = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  double sc = ext > 0 && isfinite(ext) ? 2097151.0 / ext : 0;
  for (size_t i = 0; i < n; i++) {
    uint64_t c = 0;
    for (int k = 0; k < 3; k++) {
      double u = (points[3 * i + k] - lo[k]) * sc;
      c |= spread3(u > 0 && u < 2097152.0 ? (uint64_t)u : 0) << k;
    }
    key[i] = c;
    order[i] = (uint32_t)i;
  }
  if (radix_sort_u64(key, order, n) != 0) {
    free(key);
    free(order);
    return NULL;
  }
  free(key);
  return order;
}

void closest_batch(const closest_index_t *ix, const double *points, size_t n, int vertex,
                   closest_hit_t *hits) {
  uint32_t *order = n > CHUNK && n <= UINT32_MAX ? morton_order(points, n) : NULL;
  long nchunks = (long)((n + CHUNK - 1) / CHUNK);
#pragma omp parallel for schedule(dynamic, 1)
  for (long c = 0; c < nchunks; c++) {
    size_t lo = (size_t)c * CHUNK, hi = lo + CHUNK < n ? lo + CHUNK : n;
    const closest_hit_t *prev = NULL;
    for (size_t j = lo; j < hi; j++) {
      size_t i = order ? order[j] : j;
      query_one(ix, points + 3 * i, vertex, prev, &hits[i]);
      prev = &hits[i];
    }
  }
  free(order);
}

void closest_distances(const closest_index_t *ix, const double *points, size_t n, int vertex, int sign,
                       double *distances) {
  uint32_t *order = n > CHUNK && n <= UINT32_MAX ? morton_order(points, n) : NULL;
  long nchunks = (long)((n + CHUNK - 1) / CHUNK);
#pragma omp parallel for schedule(dynamic, 1)
  for (long c = 0; c < nchunks; c++) {
    size_t lo = (size_t)c * CHUNK, hi = lo + CHUNK < n ? lo + CHUNK : n;
    closest_hit_t hit[2];
    for (size_t j = lo; j < hi; j++) {
      size_t i = order ? order[j] : j;
      const double *p = points + 3 * i;
      closest_hit_t *h = &hit[j & 1], *prev = j > lo ? &hit[(j - 1) & 1] : NULL;
      query_one(ix, p, vertex, prev, h);
      distances[i] = sign && closest_sign(ix, p, h) < 0 ? -h->distance : h->distance;
    }
  }
  free(order);
}
