/* closest: exact closest-point queries on a triangle mesh over an Embree 3 BVH. See closest.h. */
#include "closest.h"

#include <embree3/rtcore.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "mesh_geometry.h"
#include "radix_sort.h"
#include "vec3.h"

#define CHUNK 2048 /* batch points per task: consecutive points share a warm start */

/* A BVH built by Embree's builder (rtcBuildBVH) from our node and leaf callbacks; see node4_t. Its
 * nodes are cut from one block of our own (see map_block), in the order the builder makes them, so that a
 * subtree's nodes lie together; Embree's thread-local allocator serves only if the block runs out. */
typedef struct bvh {
  RTCBVH bvh;               /* NULL until built */
  uintptr_t root;
  char *nodes;              /* the block of nodes (map_block), or NULL */
  size_t nodes_cap;         /* its size in bytes */
  size_t nodes_mapped;      /* for unmap_block */
  atomic_size_t nodes_used; /* bytes handed out so far, in runs of NODE_RUN nodes per builder thread */
  unsigned build;           /* which build this is (build_count), for the threads' runs */
} bvh_t;

#define NODE_RUN 64         /* nodes a builder thread takes from the block at a time */

static atomic_uint build_count;

struct closest_index {
  const mesh_t *mesh;
  double scale;             /* largest absolute coordinate: the size of float rounding in the boxes */
  bvh_t faces;              /* over the faces */
  bvh_t vertices;           /* over the vertices */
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

/* ---- memory ---- */

#define HUGE_PAGE ((size_t)2 << 20)

/* A block of at least `size` bytes (64-byte aligned) for a BVH or its build. Large blocks are mapped
 * directly, rounded up to whole 2 MB pages, with transparent huge pages asked for (madvise): a tree of a
 * million faces touches tens of megabytes, and on a virtual machine every fresh 4 kB page costs a fault
 * (about 10 us each on the machine of scripts/bench). Reserved pages that are never written cost nothing.
 * Small blocks come from malloc, whose memory is mostly in use already. NULL when out of memory;
 * *mapped receives the size to unmap (0: malloc's). */
static void *map_block(size_t size, size_t *mapped) {
  if (size < HUGE_PAGE) {
    *mapped = 0;
    return aligned_alloc(64, (size + 63) / 64 * 64);
  }
  size_t n = (size + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
  void *p = mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return NULL;
#ifdef MADV_HUGEPAGE
  madvise(p, n, MADV_HUGEPAGE); /* a hint: without huge pages the block works the same */
#endif
  *mapped = n;
  return p;
}

static void unmap_block(void *p, size_t mapped) {
  if (!p) return;
  if (mapped) munmap(p, mapped);
  else free(p);
}

/* ---- the exact closest point on a triangle ---- */

static inline double dmin(double a, double b) { return a < b ? a : b; }
static inline double dmax(double a, double b) { return a > b ? a : b; }

/* The feature of a triangle nearest p, its barycentric coordinates and the squared distance, without the
 * point itself: cheap enough for every candidate of a query. */
typedef struct near {
  double d2;
  double w[3];
  int feature, local;
} near_t;

static inline void near_vertex(near_t *r, const double p[3], const double *const v[3], int c) {
  r->w[0] = r->w[1] = r->w[2] = 0;
  r->w[c] = 1;
  r->feature = CLOSEST_VERTEX;
  r->local = c;
  r->d2 = vec3_dist2(p, v[c]);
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
  r->d2 = vec3_dist2(p, q);
}

/* A degenerate triangle is its three edges (as segments). */
static void near_segments(near_t *r, const double p[3], const double *const v[3]) {
  r->d2 = INFINITY;
  for (int e = 0; e < 3; e++) {
    const double *a = v[e], *b = v[(e + 1) % 3];
    double ab[3], ap[3];
    vec3_sub(ab, b, a);
    vec3_sub(ap, p, a);
    double len2 = vec3_dot(ab, ab), t = len2 > 0 ? vec3_dot(ap, ab) / len2 : 0;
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
  vec3_sub(ab, v[1], v[0]);
  vec3_sub(ac, v[2], v[0]);
  vec3_cross(n, ab, ac);
  double nn = vec3_dot(n, n);
  if (!(nn > DBL_EPSILON * DBL_EPSILON * vec3_dot(ab, ab) * vec3_dot(ac, ac))) {
    near_segments(r, p, v);
    return;
  }
  vec3_sub(ap, p, v[0]);
  double d1 = vec3_dot(ab, ap), d2 = vec3_dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) { near_vertex(r, p, v, 0); return; }
  vec3_sub(bp, p, v[1]);
  double d3 = vec3_dot(ab, bp), d4 = vec3_dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) { near_vertex(r, p, v, 1); return; }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { near_edge(r, p, v, 0, d1 / (d1 - d3)); return; }
  vec3_sub(cp, p, v[2]);
  double d5 = vec3_dot(ab, cp), d6 = vec3_dot(ac, cp);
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
  double h = vec3_dot(ap, n);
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

/* ---- the BVH: built by Embree's BVH builder, traversed here ---- */

/* A node of the 4-wide BVH: the boxes of its children in float, one axis at a time (so that one SSE
 * instruction tests all four), rounded outward from the double coordinates; and the children: a node
 * pointer, or a primitive (face or vertex) id shifted left once with the low bit set, or 0 for an empty
 * slot (whose box is empty: lower +inf, upper -inf, so it is never near). Leaves hold one primitive, so the
 * box of a face is tested four at a time in its parent, and only faces whose box is within reach get the
 * exact test. */
typedef struct node4 {
  float lo[3][4];
  float hi[3][4];
  uintptr_t child[4];
} node4_t;

#define PRIM(ref) ((uint32_t)((ref) >> 1))
#define IS_PRIM(ref) ((ref) & 1u)
#define STACK 256 /* 3 per level for the deepest tree Embree builds (maxDepth 32), with room to spare */

static void *create_node(RTCThreadLocalAllocator alloc, unsigned nchildren, void *user) {
  (void)nchildren;
  /* Each builder thread takes runs of NODE_RUN nodes from the block, so that threads do not contend for
   * one counter; a run belongs to one build of one tree. */
  static _Thread_local struct { unsigned build; node4_t *next, *end; } run;
  bvh_t *t = user;
  node4_t *n = NULL;
  if (t->nodes) {
    if (run.build != t->build || run.next == run.end) {
      size_t at = atomic_fetch_add_explicit(&t->nodes_used, NODE_RUN * sizeof *n, memory_order_relaxed);
      run.build = t->build;
      run.next = run.end = NULL;
      if (at + NODE_RUN * sizeof *n <= t->nodes_cap) {
        run.next = (node4_t *)(t->nodes + at);
        run.end = run.next + NODE_RUN;
      }
    }
    if (run.next != run.end) n = run.next++;
  }
  if (!n) n = rtcThreadLocalAlloc(alloc, sizeof *n, 64);
  if (!n) return NULL;
  for (int k = 0; k < 3; k++)
    for (int c = 0; c < 4; c++) {
      n->lo[k][c] = INFINITY;
      n->hi[k][c] = -INFINITY;
    }
  memset(n->child, 0, sizeof n->child);
  return n;
}

static void set_children(void *node, void **children, unsigned nchildren, void *user) {
  (void)user;
  node4_t *n = node;
  for (unsigned c = 0; c < nchildren && c < 4; c++) n->child[c] = (uintptr_t)children[c];
}

static void set_bounds(void *node, const struct RTCBounds **bounds, unsigned nchildren, void *user) {
  (void)user;
  node4_t *n = node;
  for (unsigned c = 0; c < nchildren && c < 4; c++) {
    n->lo[0][c] = bounds[c]->lower_x; n->lo[1][c] = bounds[c]->lower_y; n->lo[2][c] = bounds[c]->lower_z;
    n->hi[0][c] = bounds[c]->upper_x; n->hi[1][c] = bounds[c]->upper_y; n->hi[2][c] = bounds[c]->upper_z;
  }
}

/* A leaf of more than one primitive (the builder is asked for one per leaf, so this is a safeguard): a
 * small tree of nodes over them. */
static void *leaf_tree(RTCThreadLocalAllocator alloc, const struct RTCBuildPrimitive *p, size_t n,
                       bvh_t *t) {
  if (n == 1) return (void *)((uintptr_t)p[0].primID << 1 | 1u);
  node4_t *node = create_node(alloc, 4, t);
  if (!node) return NULL;
  size_t per = (n + 3) / 4;
  for (unsigned c = 0; c < 4 && c * per < n; c++) {
    const struct RTCBuildPrimitive *q = p + c * per;
    size_t m = n - c * per < per ? n - c * per : per;
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < m; i++) {
      const float l[3] = {q[i].lower_x, q[i].lower_y, q[i].lower_z}, h[3] = {q[i].upper_x, q[i].upper_y, q[i].upper_z};
      for (int k = 0; k < 3; k++) {
        if (l[k] < lo[k]) lo[k] = l[k];
        if (h[k] > hi[k]) hi[k] = h[k];
      }
    }
    for (int k = 0; k < 3; k++) {
      node->lo[k][c] = lo[k];
      node->hi[k][c] = hi[k];
    }
    void *sub = leaf_tree(alloc, q, m, t);
    if (!sub) return NULL;
    node->child[c] = (uintptr_t)sub;
  }
  return node;
}

static void *create_leaf(RTCThreadLocalAllocator alloc, const struct RTCBuildPrimitive *prims, size_t n,
                         void *user) {
  return n ? leaf_tree(alloc, prims, n, user) : NULL;
}

static void round_box(struct RTCBuildPrimitive *o, const double lo[3], const double hi[3]) {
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

/* Builds the BVH over n primitives, the box of primitive i from box(user, i, lo, hi). */
static int build_bvh(bvh_t *out, size_t n, void (*box)(const mesh_t *, size_t, double[3], double[3]),
                     const mesh_t *m, char err[BL_ERRLEN]) {
  size_t prims_mapped = 0;
  struct RTCBuildPrimitive *prims = map_block((n ? n : 1) * sizeof *prims, &prims_mapped); /* aligned */
  if (!prims) {
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: out of memory");
    return -1;
  }
  for (size_t i = 0; i < n; i++) {
    double lo[3], hi[3];
    box(m, i, lo, hi);
    round_box(prims + i, lo, hi);
    prims[i].geomID = 0;
    prims[i].primID = (unsigned)i;
  }
  /* A 4-wide tree of one primitive per leaf has fewer inner nodes than primitives. */
  out->nodes_cap = (n + 1 + 16 * NODE_RUN) * sizeof(node4_t); /* room for 16 threads' partial runs */
  do out->build = atomic_fetch_add(&build_count, 1) + 1; /* never 0, the runs' initial value */
  while (out->build == 0);
  out->nodes = map_block(out->nodes_cap, &out->nodes_mapped);
  atomic_store(&out->nodes_used, 0);
  device_error[0] = 0;
  out->bvh = rtcNewBVH(device);
  if (!out->bvh) {
    unmap_block(prims, prims_mapped);
    unmap_block(out->nodes, out->nodes_mapped);
    out->nodes = NULL;
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: %s",
             device_error[0] ? device_error : "out of memory");
    return -1;
  }
  struct RTCBuildArguments a = rtcDefaultBuildArguments();
  a.buildQuality = RTC_BUILD_QUALITY_LOW;
  a.maxBranchingFactor = 4;
  a.minLeafSize = 1;
  a.maxLeafSize = 1;
  a.traversalCost = 1.0f;
  a.intersectionCost = 1.0f;
  a.bvh = out->bvh;
  a.primitives = prims;
  a.primitiveCount = n;
  a.primitiveArrayCapacity = n;
  a.createNode = create_node;
  a.setNodeChildren = set_children;
  a.setNodeBounds = set_bounds;
  a.createLeaf = create_leaf;
  a.userPtr = out;
  out->root = (uintptr_t)rtcBuildBVH(&a);
  unmap_block(prims, prims_mapped);
  if (!out->root || rtcGetDeviceError(device) != RTC_ERROR_NONE || device_error[0]) {
    rtcReleaseBVH(out->bvh);
    out->bvh = NULL;
    unmap_block(out->nodes, out->nodes_mapped);
    out->nodes = NULL;
    out->root = 0;
    snprintf(err, BL_ERRLEN, "cannot build the closest-point index: %s",
             device_error[0] ? device_error : "embree failed");
    return -1;
  }
  return 0;
}

static void face_box(const mesh_t *m, size_t f, double lo[3], double hi[3]) {
  const uint32_t *t = m->faces + 3 * f;
  const double *a = m->vertices + 3 * (size_t)t[0], *b = m->vertices + 3 * (size_t)t[1],
               *c = m->vertices + 3 * (size_t)t[2];
  for (int k = 0; k < 3; k++) {
    lo[k] = dmin(dmin(a[k], b[k]), c[k]);
    hi[k] = dmax(dmax(a[k], b[k]), c[k]);
  }
}

static void vertex_box(const mesh_t *m, size_t v, double lo[3], double hi[3]) {
  memcpy(lo, m->vertices + 3 * v, 3 * sizeof(double));
  memcpy(hi, m->vertices + 3 * v, 3 * sizeof(double));
}

/* ---- queries ---- */

typedef struct query {
  const mesh_t *m;
  const double *p;
  closest_hit_t best;
  double best_d2; /* the squared distance of best, as computed (best.distance is its square root) */
  double slack; /* added to the reach: float rounding of the query point and of the box tests */
} query_t;

/* The squared reach of the boxes still worth opening, in float, rounded up. */
static float reach2(const query_t *q) {
  if (!isfinite(q->best.distance)) return INFINITY;
  double r = q->best.distance * (1 + 1e-6) + q->slack;
  float f = (float)(r * r);
  if ((double)f < r * r) f = nextafterf(f, INFINITY);
  return f;
}

/* Primitive tests: each keeps the better of its answer and q->best (ties go to the smaller id, as a
 * brute-force loop in id order would). */
static void test_face(query_t *q, uint32_t id) {
  const mesh_t *m = q->m;
  const uint32_t *f = m->faces + 3 * (size_t)id;
  const double *v[3] = {m->vertices + 3 * (size_t)f[0], m->vertices + 3 * (size_t)f[1],
                        m->vertices + 3 * (size_t)f[2]};
  near_t r;
  near_triangle(&r, q->p, v);
  /* Decided on the squared distances unless they are within rounding of each other; then on the
   * distances themselves, the reported values, so that equal distances go to the smaller id. */
  double best2 = q->best_d2;
  int better = r.d2 < best2 * (1 - 1e-15) ||
               (!(r.d2 > best2 * (1 + 1e-15)) &&
                (sqrt(r.d2) < q->best.distance || (sqrt(r.d2) == q->best.distance && id < q->best.face)));
  if (better) {
    fill_hit(&q->best, &r, v);
    q->best.face = id;
    q->best_d2 = r.d2;
  }
}

static void test_vertex(query_t *q, uint32_t id) {
  const double *x = q->m->vertices + 3 * (size_t)id;
  double dist = vec3_dist(q->p, x);
  if (dist < q->best.distance || (dist == q->best.distance && id < q->best.face)) {
    q->best.distance = dist;
    q->best.face = id;
    memcpy(q->best.point, x, sizeof q->best.point);
    q->best.bary[0] = 1;
    q->best.bary[1] = q->best.bary[2] = 0;
    q->best.feature = CLOSEST_VERTEX;
    q->best.local = 0;
  }
}

/* Squared distances from the point (px, py, pz) to the four boxes of a node. */
static inline void box_distances(const node4_t *n, const float p[3], float d2[4]) {
#if defined(__SSE2__)
  __m128 s = _mm_setzero_ps();
  for (int k = 0; k < 3; k++) {
    __m128 x = _mm_set1_ps(p[k]);
    __m128 d = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(n->lo[k]), x), _mm_sub_ps(x, _mm_load_ps(n->hi[k]))),
                          _mm_setzero_ps());
    s = _mm_add_ps(s, _mm_mul_ps(d, d));
  }
  _mm_storeu_ps(d2, s);
#else
  for (int c = 0; c < 4; c++) {
    float s = 0;
    for (int k = 0; k < 3; k++) {
      float d = fmaxf(fmaxf(n->lo[k][c] - p[k], p[k] - n->hi[k][c]), 0);
      s += d * d;
    }
    d2[c] = s;
  }
#endif
}

/* Nearest first, depth first: at a node, the children within reach are found four boxes at a time; the
 * traversal goes on into the nearest at once and pushes the others, farthest first; a popped entry is
 * dropped when the reach has shrunk below its box distance since it was pushed. The reach is the best
 * distance so far plus the slack, so no primitive that could be closer is skipped, and the answer does not
 * depend on the order (ties go to the smallest id). */
static void traverse(const bvh_t *t, query_t *q, int vertex) {
  if (!t->root) return;
  const float p[3] = {(float)q->p[0], (float)q->p[1], (float)q->p[2]};
  float r2 = reach2(q);
  struct { uintptr_t ref; float d2; } stack[STACK];
  int sp = 0;
  uintptr_t ref = t->root;
  for (;;) {
    if (IS_PRIM(ref)) {
      if (vertex) test_vertex(q, PRIM(ref));
      else test_face(q, PRIM(ref));
      r2 = reach2(q);
    } else {
      const node4_t *n = (const node4_t *)ref;
      float d2[4];
      box_distances(n, p, d2);
      uintptr_t cr[4];
      float cd[4];
      int k = 0;
      for (int c = 0; c < 4; c++)
        if (n->child[c] && d2[c] <= r2) {
          cr[k] = n->child[c];
          cd[k++] = d2[c];
        }
      if (k > 0) {
        int best = 0;
        for (int j = 1; j < k; j++)
          if (cd[j] < cd[best]) best = j;
        uintptr_t next = cr[best];
        cr[best] = cr[k - 1];
        cd[best] = cd[k - 1];
        k--;
        /* the others, farthest first (at most 3) */
        for (int i = 1; i < k; i++)
          for (int j = i; j > 0 && cd[j - 1] < cd[j]; j--) {
            float td = cd[j]; cd[j] = cd[j - 1]; cd[j - 1] = td;
            uintptr_t tr = cr[j]; cr[j] = cr[j - 1]; cr[j - 1] = tr;
          }
        for (int j = 0; j < k && sp < STACK; j++) { /* never full: see STACK */
          stack[sp].ref = cr[j];
          stack[sp++].d2 = cd[j];
        }
        ref = next;
        continue;
      }
    }
    do {
      if (sp == 0) return;
      sp--;
    } while (stack[sp].d2 > r2);
    ref = stack[sp].ref;
  }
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
    /* coordinates are at most 1e30 (closest_index_get): only a degenerate face gets a zero normal */
    mesh_face_normal(m, f, ix->face_normals + 3 * f);
    const double *fn = ix->face_normals + 3 * f;
    for (int c = 0; c < 3; c++) {
      double u[3], w[3];
      vec3_sub(u, v[(c + 1) % 3], v[c]);
      vec3_sub(w, v[(c + 2) % 3], v[c]);
      double lu = vec3_norm(u), lw = vec3_norm(w);
      double cosang = lu > 0 && lw > 0 ? vec3_dot(u, w) / (lu * lw) : 1;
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
  vec3_sub(d, p, hit->point);
  double s = vec3_dot(d, n);
  return s > 0 ? 1 : s < 0 ? -1 : 0;
}

/* ---- the index ---- */

void closest_index_free(void *index) {
  closest_index_t *ix = index;
  if (!ix) return;
  if (ix->faces.bvh) rtcReleaseBVH(ix->faces.bvh);
  if (ix->vertices.bvh) rtcReleaseBVH(ix->vertices.bvh);
  unmap_block(ix->faces.nodes, ix->faces.nodes_mapped);
  unmap_block(ix->vertices.nodes, ix->vertices.nodes_mapped);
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
  if ((what & CLOSEST_FACES) && !ix->faces.root && build_bvh(&ix->faces, m->nfaces, face_box, m, err) != 0)
    return NULL;
  if ((what & CLOSEST_VERTICES) && !ix->vertices.root &&
      build_bvh(&ix->vertices, m->nvertices, vertex_box, m, err) != 0)
    return NULL;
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
  query_t q = {.m = ix->mesh, .p = p};
  double pscale = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
  q.slack = 1e-6 * (ix->scale + pscale) + DBL_MIN;
  q.best.distance = INFINITY;
  q.best_d2 = INFINITY;
  q.best.face = UINT32_MAX;
  if (hint) {
    if (vertex) test_vertex(&q, hint->face);
    else test_face(&q, hint->face);
  }
  traverse(vertex ? &ix->vertices : &ix->faces, &q, vertex);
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
