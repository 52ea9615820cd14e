/* test_closest: the exact closest point on a triangle, and the Embree index against brute force. */
#include <stdlib.h>

#include "closest.h"
#include "mesh_primitives.h"
#include "mesh_transform.h"
#include "test.h"

static uint64_t rng_state = 12345;
static double urand(void) { /* in [0, 1) */
  rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(rng_state >> 11) * 0x1.0p-53;
}

/* An independent reference: the plane projection when it falls inside, else the nearest of the three
 * segments. */
static double seg_dist(const double p[3], const double a[3], const double b[3]) {
  double ab[3], ap[3], l2 = 0, t = 0;
  for (int k = 0; k < 3; k++) ab[k] = b[k] - a[k], ap[k] = p[k] - a[k], l2 += ab[k] * ab[k], t += ap[k] * ab[k];
  t = l2 > 0 ? t / l2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  double d = 0;
  for (int k = 0; k < 3; k++) d += (p[k] - a[k] - t * ab[k]) * (p[k] - a[k] - t * ab[k]);
  return sqrt(d);
}

static double ref_dist(const double p[3], const double *a, const double *b, const double *c) {
  double u[3], v[3], n[3];
  for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
  n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
  double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  if (nn > 1e-24) {
    double h = ((p[0] - a[0]) * n[0] + (p[1] - a[1]) * n[1] + (p[2] - a[2]) * n[2]) / nn;
    double q[3] = {p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]};
    const double *t[3] = {a, b, c};
    int inside = 1;
    for (int e = 0; e < 3 && inside; e++) {
      const double *x = t[e], *y = t[(e + 1) % 3];
      double w[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]}, z[3] = {q[0] - x[0], q[1] - x[1], q[2] - x[2]};
      double cr[3] = {w[1] * z[2] - w[2] * z[1], w[2] * z[0] - w[0] * z[2], w[0] * z[1] - w[1] * z[0]};
      inside = cr[0] * n[0] + cr[1] * n[1] + cr[2] * n[2] >= 0;
    }
    if (inside) return fabs(h) * sqrt(nn);
  }
  double d = seg_dist(p, a, b), e = seg_dist(p, b, c), f = seg_dist(p, c, a);
  return fmin(d, fmin(e, f));
}

static double brute(const mesh_t *m, const double p[3]) {
  double best = INFINITY;
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    double d = ref_dist(p, m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2]);
    if (d < best) best = d;
  }
  return best;
}

/* The distance from p to the nearest vertex of m, by a loop over every vertex. */
static double brute_vertex(const mesh_t *m, const double p[3]) {
  double best = INFINITY;
  for (size_t v = 0; v < m->nvertices; v++) {
    double d = 0;
    for (int k = 0; k < 3; k++) d += pow(p[k] - m->vertices[3 * v + k], 2);
    best = fmin(best, sqrt(d));
  }
  return best;
}

/* A soup of n random triangles in the unit cube, some of them slivers and some degenerate. */
static mesh_t *random_soup(size_t n) {
  mesh_t *m = mesh_new(3 * n, n);
  for (size_t i = 0; i < 3 * n; i++) {
    double c[3] = {urand(), urand(), urand()};
    for (int k = 0; k < 3; k++) m->vertices[3 * i + k] = i % 3 == 0 ? c[k] : m->vertices[3 * (i - i % 3) + k] + 0.1 * (c[k] - 0.5);
    m->faces[i] = (uint32_t)i;
  }
  /* a collinear triangle and a point-like one */
  double *v = m->vertices;
  for (int k = 0; k < 3; k++) v[6 + k] = 0.5 * (v[k] + v[3 + k]);
  for (int k = 0; k < 3; k++) v[12 + k] = v[15 + k] = v[9 + k];
  return m;
}

static void closest_above_interior(void) {
  double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {0, 2, 0}, p[3] = {0.5, 0.5, 3};
  closest_hit_t h;
  closest_on_triangle(p, a, b, c, &h);
  CHECK_NEAR(h.distance, 3, 1e-15);
  CHECK(h.feature == CLOSEST_FACE);
  CHECK_NEAR(h.point[0], 0.5, 1e-15);
  CHECK_NEAR(h.point[1], 0.5, 1e-15);
  CHECK_NEAR(h.bary[1], 0.25, 1e-15);
  CHECK_NEAR(h.bary[2], 0.25, 1e-15);
  p[2] = -3; /* below: the same distance, unsigned */
  closest_on_triangle(p, a, b, c, &h);
  CHECK_NEAR(h.distance, 3, 1e-15);
}

static void closest_beyond_edge(void) {
  double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {0, 2, 0}, p[3] = {1, -1, 1};
  closest_hit_t h;
  closest_on_triangle(p, a, b, c, &h);
  CHECK_NEAR(h.distance, sqrt(2), 1e-15);
  CHECK(h.feature == CLOSEST_EDGE && h.local == 0);
  CHECK_NEAR(h.point[0], 1, 1e-15);
  double q[3] = {1.5, 1.5, 0}; /* beyond the hypotenuse b-c */
  closest_on_triangle(q, a, b, c, &h);
  CHECK(h.feature == CLOSEST_EDGE && h.local == 1);
  CHECK_NEAR(h.distance, sqrt(0.5), 1e-15);
  double r[3] = {-1, 1, 0}; /* beyond edge c-a */
  closest_on_triangle(r, a, b, c, &h);
  CHECK(h.feature == CLOSEST_EDGE && h.local == 2);
  CHECK_NEAR(h.distance, 1, 1e-15);
}

static void closest_beyond_corner(void) {
  double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {0, 2, 0}, p[3] = {3, -1, 2};
  closest_hit_t h;
  closest_on_triangle(p, a, b, c, &h);
  CHECK(h.feature == CLOSEST_VERTEX && h.local == 1);
  CHECK_NEAR(h.distance, sqrt(6), 1e-15);
  CHECK(h.point[0] == 2 && h.point[1] == 0 && h.point[2] == 0);
  double q[3] = {-1, -1, -1};
  closest_on_triangle(q, a, b, c, &h);
  CHECK(h.feature == CLOSEST_VERTEX && h.local == 0);
  CHECK_NEAR(h.distance, sqrt(3), 1e-15);
}

static void closest_degenerate_triangles(void) {
  double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, m[3] = {1, 0, 0}, p[3] = {1, 1, 0}, far[3] = {5, 0, 0};
  closest_hit_t h;
  closest_on_triangle(p, a, b, m, &h); /* collinear */
  CHECK_NEAR(h.distance, 1, 1e-15);
  closest_on_triangle(far, a, m, b, &h);
  CHECK_NEAR(h.distance, 3, 1e-15);
  closest_on_triangle(p, a, a, a, &h); /* a point */
  CHECK_NEAR(h.distance, sqrt(2), 1e-15);
  CHECK(isfinite(h.bary[0]) && isfinite(h.bary[1]) && isfinite(h.bary[2]));
}

static void index_matches_brute_force_on_random_soup(void) {
  mesh_t *m = random_soup(3000);
  char err[BL_ERRLEN];
  closest_index_t *ix = closest_index_get(m, CLOSEST_FACES, err);
  CHECK(ix != NULL);
  if (!ix) return;
  enum { N = 4000 };
  double *pts = malloc(3 * N * sizeof *pts);
  for (int i = 0; i < 3 * N; i++) pts[i] = i < 3 * N / 2 ? urand() : 6 * urand() - 3; /* inside and far */
  closest_hit_t *hits = malloc(N * sizeof *hits);
  closest_batch(ix, pts, N, 0, hits);
  int bad = 0;
  for (int i = 0; i < N; i++) {
    double ref = brute(m, pts + 3 * i);
    closest_hit_t one;
    closest_point(ix, pts + 3 * i, &one);
    if (fabs(hits[i].distance - ref) > 1e-9 * fmax(ref, 1e-12) || one.distance != hits[i].distance) bad++;
    /* the reported point is on the reported face, at the reported distance */
    const uint32_t *t = m->faces + 3 * (size_t)hits[i].face;
    double d = ref_dist(hits[i].point, m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2]);
    double e = sqrt(pow(hits[i].point[0] - pts[3 * i], 2) + pow(hits[i].point[1] - pts[3 * i + 1], 2) +
                    pow(hits[i].point[2] - pts[3 * i + 2], 2));
    if (d > 1e-12 || fabs(e - hits[i].distance) > 1e-12) bad++;
  }
  CHECK(bad == 0);
  free(pts);
  free(hits);
  mesh_free(m);
}

/* Crowded input: many copies of the same few triangles (one box, one Morton code for each copy), and a
 * mesh of one face (the BVH is a single leaf). The answers match a brute-force loop in face order,
 * ties included: the smallest face id among equally near faces. */
static void index_matches_brute_force_on_crowded_copies(void) {
  enum { COPIES = 300, BASE = 5, N = 500 };
  double v[3 * 3 * BASE];
  for (int i = 0; i < 9 * BASE; i++) v[i] = urand();
  uint32_t f[3 * BASE * COPIES];
  for (int c = 0; c < COPIES; c++)
    for (int i = 0; i < 3 * BASE; i++) f[3 * BASE * c + i] = (uint32_t)((i * 7 + c) % (3 * BASE));
  char err[BL_ERRLEN];
  for (int one = 0; one < 2; one++) {
    size_t nfaces = one ? 1 : (size_t)BASE * COPIES;
    mesh_t *m = mesh_from_arrays(v, 3 * BASE, f, nfaces, err);
    CHECK(m != NULL);
    if (!m) return;
    closest_index_t *ix = closest_index_get(m, CLOSEST_FACES, err);
    CHECK(ix != NULL);
    if (!ix) {
      mesh_free(m);
      return;
    }
    double pts[3 * N];
    for (int i = 0; i < 3 * N; i++) pts[i] = 3 * urand() - 1;
    closest_hit_t hits[N];
    closest_batch(ix, pts, N, 0, hits);
    int bad = 0;
    for (int i = 0; i < N; i++) {
      closest_hit_t best = {.distance = INFINITY}, h;
      uint32_t best_face = 0;
      for (size_t t = 0; t < nfaces; t++) {
        const uint32_t *tri = m->faces + 3 * t;
        closest_on_triangle(pts + 3 * i, m->vertices + 3 * tri[0], m->vertices + 3 * tri[1],
                            m->vertices + 3 * tri[2], &h);
        if (h.distance < best.distance) {
          best = h;
          best_face = (uint32_t)t;
        }
      }
      if (hits[i].distance != best.distance || hits[i].face != best_face) bad++;
    }
    CHECK(bad == 0);
    mesh_free(m);
  }
  /* nearest vertices among 300 copies of 15 positions: the smallest id of the nearest position */
  double *cv = malloc(9 * BASE * COPIES * sizeof *cv);
  for (int c = 0; c < COPIES; c++) memcpy(cv + 9 * BASE * c, v, sizeof v);
  mesh_t *m = mesh_from_arrays(cv, 3 * BASE * COPIES, f, 1, err);
  free(cv);
  closest_index_t *ix = m ? closest_index_get(m, CLOSEST_VERTICES, err) : NULL;
  CHECK(ix != NULL);
  if (ix) {
    int bad = 0;
    for (int i = 0; i < N; i++) {
      double p[3] = {3 * urand() - 1, 3 * urand() - 1, 3 * urand() - 1}, best = INFINITY;
      uint32_t best_id = 0;
      for (uint32_t j = 0; j < 3 * BASE; j++) {
        double d = sqrt(pow(p[0] - v[3 * j], 2) + pow(p[1] - v[3 * j + 1], 2) + pow(p[2] - v[3 * j + 2], 2));
        if (d < best) {
          best = d;
          best_id = j;
        }
      }
      closest_hit_t h;
      closest_vertex(ix, p, &h);
      if (h.face != best_id || fabs(h.distance - best) > 1e-15 * best) bad++;
    }
    CHECK(bad == 0);
  }
  mesh_free(m);
}

/* A mesh large enough that the index takes its memory from mapped blocks (nodes and build primitives of
 * 2 MB or more, with huge pages asked for) rather than from malloc: a bumpy sphere of 81920 faces. Batch,
 * single and brute-force answers agree, and the nearest vertices too. */
static void index_matches_brute_force_on_a_large_mesh(void) {
  mesh_t *m = mesh_icosphere(1, 6);
  CHECK(m != NULL && m->nfaces == 81920);
  if (!m) return;
  for (size_t i = 0; i < m->nvertices; i++) {
    double s = 1 + 0.02 * (urand() - 0.5);
    for (int k = 0; k < 3; k++) m->vertices[3 * i + k] *= s;
  }
  mesh_touch(m);
  char err[BL_ERRLEN];
  closest_index_t *ix = closest_index_get(m, CLOSEST_FACES | CLOSEST_VERTICES, err);
  CHECK(ix != NULL);
  if (!ix) return;
  enum { N = 3000, CHECKED = 150 };
  double *pts = malloc(3 * N * sizeof *pts);
  for (int i = 0; i < 3 * N; i++) pts[i] = 2.4 * urand() - 1.2;
  closest_hit_t *hits = malloc(N * sizeof *hits), *near = malloc(N * sizeof *near);
  closest_batch(ix, pts, N, 0, hits);
  closest_batch(ix, pts, N, 1, near);
  int bad = 0;
  for (int i = 0; i < N; i++) {
    closest_hit_t one;
    closest_point(ix, pts + 3 * i, &one);
    if (one.distance != hits[i].distance || one.face != hits[i].face) bad++;
    if (i < CHECKED) {
      double ref = brute(m, pts + 3 * i), best = brute_vertex(m, pts + 3 * i);
      if (fabs(hits[i].distance - ref) > 1e-9 * fmax(ref, 1e-12)) bad++;
      if (fabs(near[i].distance - best) > 1e-12 * fmax(best, 1)) bad++;
    }
  }
  CHECK(bad == 0);
  free(pts);
  free(hits);
  free(near);
  mesh_free(m);
}

static void nearest_vertex_matches_brute_force(void) {
  mesh_t *m = random_soup(1000);
  char err[BL_ERRLEN];
  closest_index_t *ix = closest_index_get(m, CLOSEST_VERTICES, err);
  CHECK(ix != NULL);
  if (!ix) return;
  enum { N = 2000 };
  double pts[3 * N];
  for (int i = 0; i < 3 * N; i++) pts[i] = 3 * urand() - 1;
  closest_hit_t hits[N];
  closest_batch(ix, pts, N, 1, hits);
  int bad = 0;
  for (int i = 0; i < N; i++) {
    double best = brute_vertex(m, pts + 3 * i);
    if (fabs(hits[i].distance - best) > 1e-12 * fmax(best, 1)) bad++;
  }
  CHECK(bad == 0);
  mesh_free(m);
}

static void index_is_reused_until_the_mesh_changes(void) {
  mesh_t *m = mesh_icosphere(1, 2);
  char err[BL_ERRLEN];
  closest_index_t *a = closest_index_get(m, CLOSEST_FACES, err);
  closest_index_t *b = closest_index_get(m, CLOSEST_FACES | CLOSEST_VERTICES, err);
  CHECK(a != NULL && a == b && m->index == a && m->index_version == m->version);
  mesh_translate(m, 0, 0, 5); /* bumps the version */
  closest_index_t *c = closest_index_get(m, CLOSEST_FACES, err);
  CHECK(c != NULL && m->index_version == m->version);
  double p[3] = {0, 0, 7};
  closest_hit_t h;
  closest_point(c, p, &h);
  CHECK(h.distance < 1.01 && h.distance > 0.99); /* the moved sphere, not the old one */
  mesh_free(m);
}

static void sign_is_exact_on_closed_meshes(void) {
  mesh_t *s = mesh_icosphere(1, 3), *b = mesh_box(2, 2, 2);
  char err[BL_ERRLEN];
  closest_index_t *is = closest_index_get(s, CLOSEST_SIGNS, err), *ib = closest_index_get(b, CLOSEST_SIGNS, err);
  CHECK(is != NULL && ib != NULL);
  if (!is || !ib) return;
  int bad = 0;
  for (int i = 0; i < 2000; i++) {
    double d[3] = {urand() - 0.5, urand() - 0.5, urand() - 0.5}, n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double r = i % 2 ? 1.1 : 0.9, p[3] = {r * d[0] / n, r * d[1] / n, r * d[2] / n};
    closest_hit_t h;
    closest_point(is, p, &h);
    if (closest_sign(is, p, &h) != (i % 2 ? 1 : -1)) bad++;
  }
  /* The box: just outside and just inside its corners and edges, where face normals alone disagree. */
  for (int i = 0; i < 2000; i++) {
    double p[3], out = i % 2 ? 1.02 : 0.98;
    for (int k = 0; k < 3; k++) p[k] = (urand() < 0.5 ? -1 : 1) * (k == i % 3 && i % 4 < 2 ? urand() : out);
    closest_hit_t h;
    closest_point(ib, p, &h);
    int inside = fabs(p[0]) < 1 && fabs(p[1]) < 1 && fabs(p[2]) < 1;
    if (closest_sign(ib, p, &h) != (inside ? -1 : 1)) bad++;
  }
  CHECK(bad == 0);
  mesh_free(s);
  mesh_free(b);
}

static void index_rejects_empty_and_nonfinite_meshes(void) {
  char err[BL_ERRLEN];
  mesh_t *e = mesh_new(0, 0);
  CHECK(closest_index_get(e, CLOSEST_FACES, err) == NULL);
  CHECK_CONTAINS(err, "mesh has no faces");
  CHECK(closest_index_get(e, CLOSEST_VERTICES, err) == NULL);
  CHECK_CONTAINS(err, "mesh has no vertices");
  mesh_free(e);
  mesh_t *m = mesh_box(1, 1, 1);
  m->vertices[7] = NAN;
  CHECK(closest_index_get(m, CLOSEST_FACES, err) == NULL);
  CHECK_CONTAINS(err, "non-finite coordinate (vertex 3)");
  mesh_free(m);
}

int main(void) {
  RUN(closest_above_interior);
  RUN(closest_beyond_edge);
  RUN(closest_beyond_corner);
  RUN(closest_degenerate_triangles);
  RUN(index_matches_brute_force_on_random_soup);
  RUN(index_matches_brute_force_on_crowded_copies);
  RUN(index_matches_brute_force_on_a_large_mesh);
  RUN(nearest_vertex_matches_brute_force);
  RUN(index_is_reused_until_the_mesh_changes);
  RUN(sign_is_exact_on_closed_meshes);
  RUN(index_rejects_empty_and_nonfinite_meshes);
  return TEST_SUMMARY();
}
