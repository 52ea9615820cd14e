/* hausdorff: the deviation between two surfaces. See hausdorff.h. */
#include "hausdorff.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"
#include "clock.h"
#include "closest.h"
#include "mesh_geometry.h"
#include "surface_sampling.h"

#define MAX_SAMPLES 1000000000u

/* The sample points of one mesh, with their weights and labels. */
typedef struct samples {
  size_t n;
  const double *points;   /* n by 3: the mesh's vertices, or `own_points` */
  double *own_points;
  double *weights;        /* n, or NULL */
  const int64_t *labels;  /* n, or NULL: the mesh's labels, or `own_labels` */
  int64_t *own_labels;
} samples_t;

void hd_options_init(hd_options_t *o) {
  *o = (hd_options_t){.symmetric = 1, .sampling = HD_SAMPLE_VERTICES, .seed = 1, .mode = HD_MODE_SURFACE};
}

static int nomem(char err[BL_ERRLEN]) {
  snprintf(err, BL_ERRLEN, "not enough memory");
  return -1;
}

static int check_mesh(const mesh_t *m, const char *name, int need_faces, char err[BL_ERRLEN]) {
  if (m->nvertices == 0) {
    snprintf(err, BL_ERRLEN, "mesh %s has no vertices", name);
    return -1;
  }
  if (need_faces && m->nfaces == 0) {
    snprintf(err, BL_ERRLEN, "mesh %s has no faces", name);
    return -1;
  }
  for (size_t i = 0; i < 3 * m->nvertices; i++)
    if (!isfinite(m->vertices[i])) {
      snprintf(err, BL_ERRLEN, "mesh %s has a non-finite coordinate (vertex %zu)", name, i / 3 + 1);
      return -1;
    }
  return 0;
}

static void samples_free(samples_t *s) {
  free(s->own_points);
  free(s->weights);
  free(s->own_labels);
  memset(s, 0, sizeof *s);
}

static int make_samples(const mesh_t *m, const char *name, const hd_options_t *o, uint64_t seed,
                        const int64_t *labels, samples_t *s, char err[BL_ERRLEN]) {
  memset(s, 0, sizeof *s);
  if (o->sampling == HD_SAMPLE_VERTICES) {
    s->n = m->nvertices;
    s->points = m->vertices;
    s->labels = labels;
    if (o->weighted) {
      if (!(s->weights = malloc(s->n * sizeof(double)))) return nomem(err);
      surface_vertex_areas(m, s->weights);
      double total = 0;
      for (size_t i = 0; i < s->n; i++) total += s->weights[i];
      if (!(total > 0)) {
        snprintf(err, BL_ERRLEN, "mesh %s has no area to weight its vertices by", name);
        return -1;
      }
    }
    return 0;
  }
  double n = (double)m->nvertices;
  if (o->samples > 0) n = (double)o->samples;
  else if (o->density > 0) n = ceil(o->density * mesh_area(m));
  if (n > MAX_SAMPLES) {
    snprintf(err, BL_ERRLEN, "too many samples for mesh %s (%.0f, at most %u)", name, n, MAX_SAMPLES);
    return -1;
  }
  s->n = n < 1 ? 1 : (size_t)n;
  arena_t a = ARENA_INIT; /* the faces and barycentric coordinates of the samples, for their labels */
  uint32_t *faces = arena_alloc(&a, s->n, sizeof *faces);
  double *bary = arena_alloc(&a, 3 * s->n, sizeof *bary);
  s->own_points = malloc(3 * s->n * sizeof(double));
  if (labels) s->own_labels = malloc(s->n * sizeof(int64_t));
  int rc = 0;
  char e2[BL_ERRLEN];
  if (a.failed || !s->own_points || (labels && !s->own_labels)) {
    rc = nomem(err);
  } else if (surface_sample(m, s->n, seed, s->own_points, faces, bary, e2) != 0) {
    snprintf(err, BL_ERRLEN, "mesh %s: %.480s", name, e2);
    rc = -1;
  } else {
    s->points = s->own_points;
    for (size_t i = 0; labels && i < s->n; i++) {
      const double *w = bary + 3 * i;
      int k = w[0] >= w[1] && w[0] >= w[2] ? 0 : w[1] >= w[2] ? 1 : 2;
      s->own_labels[i] = labels[m->faces[3 * (size_t)faces[i] + k]];
    }
    if (labels) s->labels = s->own_labels;
  }
  arena_free(&a);
  return rc;
}

static unsigned index_needs(const hd_options_t *o) {
  if (o->mode == HD_MODE_VERTEX) return CLOSEST_VERTICES;
  return CLOSEST_FACES | (o->signed_distance ? CLOSEST_SIGNS : 0);
}

/* The distances of n points to `to`, into values; then the side's summaries and argmax. */
static int measure(const double *points, const double *weights, size_t n, mesh_t *to, const char *to_name,
                   const hd_options_t *o, hd_side_t *side, char err[BL_ERRLEN]) {
  memset(side, 0, sizeof *side);
  side->n = n;
  if (!(side->values = malloc((n ? n : 1) * sizeof(double)))) return nomem(err);
  if (weights) {
    if (!(side->weights = malloc((n ? n : 1) * sizeof(double)))) return nomem(err);
    memcpy(side->weights, weights, n * sizeof(double));
  }
  char e2[BL_ERRLEN];
  closest_index_t *ix = closest_index_get(to, index_needs(o), e2);
  if (!ix) {
    snprintf(err, BL_ERRLEN, "mesh %s: %.480s", to_name, e2);
    return -1;
  }
  int vertex = o->mode == HD_MODE_VERTEX;
  closest_distances(ix, points, n, vertex, o->signed_distance, side->values);
  stats_segment_t seg = {side->values, side->weights, n};
  stats_summarize(&seg, 1, 1, &side->summary);
  stats_summarize(&seg, 1, 0, &side->signed_summary);
  if (n > 0) {
    const double *p = points + 3 * side->summary.argmax;
    closest_hit_t h;
    if (vertex) closest_vertex(ix, p, &h);
    else closest_point(ix, p, &h);
    memcpy(side->argmax_from, p, sizeof side->argmax_from);
    memcpy(side->argmax_to, h.point, sizeof side->argmax_to);
    side->argmax_face = h.face;
  }
  return 0;
}

static void side_free(hd_side_t *s) {
  free(s->values);
  free(s->weights);
  stats_sorted_free(s->sorted);
  memset(s, 0, sizeof *s);
}

void hd_result_free(hd_result_t *r) {
  if (!r) return;
  side_free(&r->forward);
  side_free(&r->backward);
  stats_sorted_free(r->sorted);
  for (size_t i = 0; i < r->nregions; i++) hd_result_free(r->regions ? r->regions[i] : NULL);
  free(r->regions);
  for (size_t i = 0; r->region_names && i < r->nregions; i++) free(r->region_names[i]);
  free(r->region_names);
  free(r->region_labels);
  free(r);
}

static void finish_union(hd_result_t *r) {
  if (r->symmetric) {
    stats_merge(&r->forward.summary, &r->backward.summary, &r->summary);
    stats_merge(&r->forward.signed_summary, &r->backward.signed_summary, &r->signed_summary);
  } else {
    r->summary = r->forward.summary;
    r->signed_summary = r->forward.signed_summary;
  }
}

/* ---- regions ---- */

static int cmp_i64(const void *x, const void *y) {
  int64_t a = *(const int64_t *)x, b = *(const int64_t *)y;
  return a < b ? -1 : a > b ? 1 : 0;
}

/* The distinct labels of both meshes, ascending. */
static int64_t *distinct_labels(const int64_t *la, size_t na, const int64_t *lb, size_t nb, size_t *count) {
  int64_t *all = malloc((na + nb) * sizeof *all);
  if (!all) return NULL;
  memcpy(all, la, na * sizeof *all);
  memcpy(all + na, lb, nb * sizeof *all);
  qsort(all, na + nb, sizeof *all, cmp_i64);
  size_t k = 0;
  for (size_t i = 0; i < na + nb; i++)
    if (k == 0 || all[i] != all[k - 1]) all[k++] = all[i];
  *count = k;
  return all;
}

/* The part of m labelled L: faces with a corner labelled L (or, for vertex mode, the vertices labelled
 * L). NULL when out of memory; a mesh with no faces (or vertices) when the label is absent. */
static mesh_t *region_mesh(const mesh_t *m, const int64_t *labels, int64_t L, int vertex_mode) {
  size_t nv = 0, nf = 0;
  uint32_t *map = malloc(m->nvertices * sizeof *map);
  if (!map) return NULL;
  for (size_t i = 0; i < m->nvertices; i++) map[i] = UINT32_MAX;
  if (vertex_mode) {
    for (size_t i = 0; i < m->nvertices; i++)
      if (labels[i] == L) map[i] = (uint32_t)nv++;
  } else {
    for (size_t f = 0; f < m->nfaces; f++) {
      const uint32_t *t = m->faces + 3 * f;
      if (labels[t[0]] != L && labels[t[1]] != L && labels[t[2]] != L) continue;
      nf++;
      for (int k = 0; k < 3; k++)
        if (map[t[k]] == UINT32_MAX) map[t[k]] = (uint32_t)nv++;
    }
  }
  mesh_t *r = mesh_new(nv, nf);
  if (!r) {
    free(map);
    return NULL;
  }
  for (size_t i = 0; i < m->nvertices; i++)
    if (map[i] != UINT32_MAX) memcpy(r->vertices + 3 * (size_t)map[i], m->vertices + 3 * i, 3 * sizeof(double));
  if (!vertex_mode) {
    size_t j = 0;
    for (size_t f = 0; f < m->nfaces; f++) {
      const uint32_t *t = m->faces + 3 * f;
      if (labels[t[0]] != L && labels[t[1]] != L && labels[t[2]] != L) continue;
      for (int k = 0; k < 3; k++) r->faces[3 * j + k] = map[t[k]];
      j++;
    }
  }
  free(map);
  return r;
}

/* Region L's side: the samples of `from` labelled L against the part of `to` labelled L. */
static int region_side(const samples_t *from, const char *from_name, const mesh_t *to, const char *to_name,
                       const int64_t *to_labels, int64_t L, const hd_options_t *o, hd_side_t *side,
                       char err[BL_ERRLEN]) {
  size_t n = 0;
  for (size_t i = 0; i < from->n; i++) n += from->labels[i] == L;
  double *pts = malloc((n ? n : 1) * 3 * sizeof(double));
  double *w = from->weights ? malloc((n ? n : 1) * sizeof(double)) : NULL;
  mesh_t *part = pts && (w || !from->weights) ? region_mesh(to, to_labels, L, o->mode == HD_MODE_VERTEX) : NULL;
  if (!part) {
    free(pts);
    free(w);
    return nomem(err);
  }
  size_t j = 0;
  for (size_t i = 0; i < from->n; i++)
    if (from->labels[i] == L) {
      memcpy(pts + 3 * j, from->points + 3 * i, 3 * sizeof(double));
      if (w) w[j] = from->weights[i];
      j++;
    }
  int rc = 0;
  if (n == 0) {
    memset(side, 0, sizeof *side);
    stats_summarize(NULL, 0, 1, &side->summary);
    side->signed_summary = side->summary;
  } else if ((o->mode == HD_MODE_VERTEX ? part->nvertices : part->nfaces) == 0) {
    snprintf(err, BL_ERRLEN, "region %lld has samples in mesh %s but no %s in mesh %s", (long long)L,
             from_name, o->mode == HD_MODE_VERTEX ? "vertices" : "faces", to_name);
    rc = -1;
  } else {
    rc = measure(pts, w, n, part, to_name, o, side, err);
  }
  mesh_free(part);
  free(pts);
  free(w);
  return rc;
}

static int compute_regions(hd_result_t *r, const samples_t *sa, const samples_t *sb, const mesh_t *a,
                           const mesh_t *b, const hd_options_t *o, char err[BL_ERRLEN]) {
  r->region_labels = distinct_labels(o->labels_a, a->nvertices, o->labels_b, b->nvertices, &r->nregions);
  if (!r->region_labels) return nomem(err);
  r->regions = calloc(r->nregions ? r->nregions : 1, sizeof *r->regions);
  if (!r->regions) {
    r->nregions = 0;
    return nomem(err);
  }
  for (size_t k = 0; k < r->nregions; k++) {
    int64_t L = r->region_labels[k];
    hd_result_t *g = r->regions[k] = calloc(1, sizeof *g);
    if (!g) return nomem(err);
    g->symmetric = o->symmetric;
    g->signed_distance = o->signed_distance;
    if (region_side(sa, "a", b, "b", o->labels_b, L, o, &g->forward, err) != 0) return -1;
    if (o->symmetric && region_side(sb, "b", a, "a", o->labels_a, L, o, &g->backward, err) != 0) return -1;
    finish_union(g);
  }
  return 0;
}

/* ---- the computation ---- */

static hd_result_t *compute(mesh_t *a, mesh_t *b, const hd_options_t *o, char err[BL_ERRLEN]) {
  double t0 = clock_seconds();
  int surface_target = o->mode == HD_MODE_SURFACE;
  int sample_faces = o->sampling == HD_SAMPLE_SURFACE || o->weighted;
  if (o->signed_distance && o->mode == HD_MODE_VERTEX) {
    snprintf(err, BL_ERRLEN, "signed distances need mode 'surface' (a vertex has no inside)");
    return NULL;
  }
  if (!o->labels_a != !o->labels_b) {
    snprintf(err, BL_ERRLEN, "regions need labels for both meshes");
    return NULL;
  }
  if (check_mesh(a, "a", sample_faces || (o->symmetric && surface_target), err) != 0 ||
      check_mesh(b, "b", surface_target || (o->symmetric && sample_faces), err) != 0)
    return NULL;
  hd_result_t *r = calloc(1, sizeof *r);
  samples_t sa = {0}, sb = {0};
  if (!r) {
    nomem(err);
    return NULL;
  }
  r->symmetric = o->symmetric;
  r->signed_distance = o->signed_distance;
  if (o->symmetric && a != b) {
    /* Both indices side by side: one Embree build does not keep two cores busy, two builds nearly do.
     * A failure is reported by measure(), which asks again. */
    char ea[BL_ERRLEN], eb[BL_ERRLEN];
#pragma omp parallel sections num_threads(2)
    {
#pragma omp section
      closest_index_get(b, index_needs(o), eb);
#pragma omp section
      closest_index_get(a, index_needs(o), ea);
    }
  }
  if (make_samples(a, "a", o, o->seed, o->labels_a, &sa, err) != 0) goto fail;
  if (measure(sa.points, sa.weights, sa.n, b, "b", o, &r->forward, err) != 0) goto fail;
  if (o->symmetric) {
    if (make_samples(b, "b", o, o->seed + 1, o->labels_b, &sb, err) != 0) goto fail;
    if (measure(sb.points, sb.weights, sb.n, a, "a", o, &r->backward, err) != 0) goto fail;
  }
  finish_union(r);
  if (o->labels_a && compute_regions(r, &sa, &sb, a, b, o, err) != 0) goto fail;
  samples_free(&sa);
  samples_free(&sb);
  r->seconds = clock_seconds() - t0;
  return r;
fail:
  samples_free(&sa);
  samples_free(&sb);
  hd_result_free(r);
  return NULL;
}

/* ---- regions from label sets ---- */

/* The values of label set `set` of m, as the int64_t labels of the options; NULL with a message. */
static int64_t *set_labels(const mesh_t *m, const char *name, const char *set, const mesh_labels_t **l,
                           char err[BL_ERRLEN]) {
  if (!(*l = mesh_get_labels(m, set))) {
    snprintf(err, BL_ERRLEN, "mesh %s has no label set '%s'", name, set);
    return NULL;
  }
  int64_t *out = malloc((m->nvertices ? m->nvertices : 1) * sizeof *out);
  if (!out) {
    nomem(err);
    return NULL;
  }
  for (size_t i = 0; i < m->nvertices; i++) out[i] = (*l)->values[i];
  return out;
}

/* r's region names from the names of the two label sets, which must agree: where both name a label, and
 * in naming each label differently. */
static int name_regions(hd_result_t *r, const mesh_labels_t *la, const mesh_labels_t *lb, char err[BL_ERRLEN]) {
  if (!(r->region_names = calloc(r->nregions ? r->nregions : 1, sizeof *r->region_names))) return nomem(err);
  for (size_t k = 0; k < r->nregions; k++) {
    int32_t L = (int32_t)r->region_labels[k]; /* the labels came from int32_t values */
    const char *na = mesh_label_name(la, L), *nb = mesh_label_name(lb, L), *name = na ? na : nb;
    if (na && nb && strcmp(na, nb) != 0) {
      snprintf(err, BL_ERRLEN, "label %ld is '%s' in mesh a but '%s' in mesh b", (long)L, na, nb);
      return -1;
    }
    for (size_t j = 0; name && j < k; j++) { /* one set names it, the other set another label */
      if (r->region_names[j] && strcmp(r->region_names[j], name) == 0) {
        snprintf(err, BL_ERRLEN, "labels %ld and %ld are both named '%s' (one in mesh a, one in mesh b)",
                 (long)r->region_labels[j], (long)L, name);
        return -1;
      }
    }
    if (name && !(r->region_names[k] = malloc(strlen(name) + 1))) return nomem(err);
    if (name) strcpy(r->region_names[k], name);
  }
  return 0;
}

hd_result_t *hd_compute(mesh_t *a, mesh_t *b, const hd_options_t *o, char err[BL_ERRLEN]) {
  if (!o->label_set) return compute(a, b, o, err);
  if (o->labels_a || o->labels_b) {
    snprintf(err, BL_ERRLEN, "regions come from label arrays or from a label set, not both");
    return NULL;
  }
  const mesh_labels_t *la = NULL, *lb = NULL;
  hd_options_t with = *o;
  int64_t *labels_a = set_labels(a, "a", o->label_set, &la, err);
  int64_t *labels_b = labels_a ? set_labels(b, "b", o->label_set, &lb, err) : NULL;
  hd_result_t *r = NULL;
  if (labels_b) {
    with.labels_a = labels_a, with.labels_b = labels_b, with.label_set = NULL;
    r = compute(a, b, &with, err);
  }
  if (r && name_regions(r, la, lb, err) != 0) {
    hd_result_free(r);
    r = NULL;
  }
  free(labels_a);
  free(labels_b);
  return r;
}

/* ---- queries of a result ---- */

const stats_summary_t *hd_summary(const hd_result_t *r, hd_which_t which, int signed_values) {
  if (which == HD_FORWARD) return signed_values ? &r->forward.signed_summary : &r->forward.summary;
  if (which == HD_BACKWARD) {
    if (!r->symmetric) return NULL;
    return signed_values ? &r->backward.signed_summary : &r->backward.summary;
  }
  return signed_values ? &r->signed_summary : &r->summary;
}

static size_t segments(const hd_result_t *r, hd_which_t which, stats_segment_t seg[2]) {
  size_t k = 0;
  if (which != HD_BACKWARD) seg[k++] = (stats_segment_t){r->forward.values, r->forward.weights, r->forward.n};
  if (which != HD_FORWARD && r->symmetric)
    seg[k++] = (stats_segment_t){r->backward.values, r->backward.weights, r->backward.n};
  return k;
}

int hd_percentile(hd_result_t *r, hd_which_t which, double q, double *out, char err[BL_ERRLEN]) {
  stats_sorted_t **sorted = which == HD_FORWARD ? &r->forward.sorted
                            : which == HD_BACKWARD ? &r->backward.sorted : &r->sorted;
  if (!*sorted) {
    stats_segment_t seg[2];
    size_t k = segments(r, which, seg);
    if (!(*sorted = stats_sort(seg, k, 1))) return nomem(err);
  }
  *out = stats_percentile(*sorted, q);
  return 0;
}

void hd_histogram(const hd_result_t *r, hd_which_t which, double lo, double hi, size_t nbins,
                  double *counts) {
  stats_segment_t seg[2];
  size_t k = segments(r, which, seg);
  stats_histogram(seg, k, 1, lo, hi, nbins, counts);
}

int hd_weighted_total(const hd_result_t *r, const int64_t *labels, const double *weights, size_t n,
                      double *total, char err[BL_ERRLEN]) {
  double t = 0;
  for (size_t i = 0; i < n; i++) {
    const int64_t *at = r->region_labels ? bsearch(&labels[i], r->region_labels, r->nregions,
                                                   sizeof *labels, cmp_i64)
                                         : NULL;
    if (!at) {
      snprintf(err, BL_ERRLEN, "weight for label %lld, which is not a region", (long long)labels[i]);
      return -1;
    }
    const hd_result_t *g = r->regions[at - r->region_labels];
    double h = g->summary.n ? g->summary.max : 0;
    t += weights[i] * h;
  }
  *total = t;
  return 0;
}
