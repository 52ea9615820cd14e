/* render: z-buffered orthographic views of a mesh coloured by a per-vertex value, PNG out (see render.h). */
#include "render.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "arena.h"
#include "atomic_file.h"
#include "mesh_geometry.h"
#include "vec3.h"

#define SUPERSAMPLE 2

void render_defaults(render_options_t *o) {
  memset(o, 0, sizeof *o);
  o->width = 1200;
  o->height = 800;
  o->nviews = 2;
  /* front: seen from +y (anterior), head (+z) to the right; back: seen from -y, head to the left */
  render_view_t front = {{0, 0, 1}, {1, 0, 0}, "front"};
  render_view_t back = {{0, 0, -1}, {1, 0, 0}, "back"};
  o->views[0] = front;
  o->views[1] = back;
  o->map = COLORMAP_DIVERGING;
  o->colorbar = 1;
  memset(o->background, 255, 3);
  o->base[0] = 227;
  o->base[1] = 218;
  o->base[2] = 201;
}

render_image_t *render_image_new(int width, int height, const unsigned char background[3]) {
  if (width <= 0 || height <= 0) return NULL;
  render_image_t *img = malloc(sizeof *img);
  if (!img) return NULL;
  img->width = width;
  img->height = height;
  img->rgb = malloc((size_t)width * (size_t)height * 3);
  if (!img->rgb) {
    free(img);
    return NULL;
  }
  for (size_t i = 0; i < (size_t)width * (size_t)height; i++) memcpy(img->rgb + 3 * i, background, 3);
  return img;
}

void render_image_free(render_image_t *img) {
  if (!img) return;
  free(img->rgb);
  free(img);
}

/* ---- the font: 5x7 glyphs, one byte per row, bit 4 the leftmost pixel; x-height from row 2 ---- */

typedef struct glyph {
  char c;
  unsigned char rows[7];
} glyph_t;

static const glyph_t font[] = {
  {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
  {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}, {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
  {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
  {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
  {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}, {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
  {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}},
  {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}},
  {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}}, {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
  {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}}, {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
  {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}}, {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}},
  {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f}}, {' ', {0, 0, 0, 0, 0, 0, 0}},
  {'a', {0x00, 0x00, 0x0e, 0x01, 0x0f, 0x11, 0x0f}}, {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1e}},
  {'c', {0x00, 0x00, 0x0e, 0x10, 0x10, 0x11, 0x0e}}, {'d', {0x01, 0x01, 0x0d, 0x13, 0x11, 0x11, 0x0f}},
  {'e', {0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e}}, {'f', {0x06, 0x09, 0x08, 0x1c, 0x08, 0x08, 0x08}},
  {'g', {0x00, 0x0f, 0x11, 0x11, 0x0f, 0x01, 0x0e}}, {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
  {'i', {0x04, 0x00, 0x0c, 0x04, 0x04, 0x04, 0x0e}}, {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0c}},
  {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}}, {'l', {0x0c, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}},
  {'m', {0x00, 0x00, 0x1a, 0x15, 0x15, 0x11, 0x11}}, {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
  {'o', {0x00, 0x00, 0x0e, 0x11, 0x11, 0x11, 0x0e}}, {'p', {0x00, 0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10}},
  {'q', {0x00, 0x0f, 0x11, 0x11, 0x0f, 0x01, 0x01}}, {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
  {'s', {0x00, 0x00, 0x0e, 0x10, 0x0e, 0x01, 0x1e}}, {'t', {0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06}},
  {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0d}}, {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0a, 0x04}},
  {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0a}}, {'x', {0x00, 0x00, 0x11, 0x0a, 0x04, 0x0a, 0x11}},
  {'y', {0x00, 0x11, 0x11, 0x11, 0x0f, 0x01, 0x0e}}, {'z', {0x00, 0x00, 0x1f, 0x02, 0x04, 0x08, 0x1f}},
};

static const unsigned char unknown_glyph[7] = {0x00, 0x1f, 0x11, 0x11, 0x11, 0x1f, 0x00};

static const unsigned char *glyph_rows(char c) {
  if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
  for (size_t i = 0; i < sizeof font / sizeof font[0]; i++)
    if (font[i].c == c) return font[i].rows;
  return unknown_glyph;
}

int render_text_width(const char *text, int scale) { return (int)strlen(text) * 6 * scale; }

static void put_pixel(render_image_t *img, int x, int y, const unsigned char rgb[3]) {
  if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
  memcpy(img->rgb + 3 * ((size_t)y * (size_t)img->width + (size_t)x), rgb, 3);
}

static void fill_rect(render_image_t *img, int x0, int y0, int w, int h, const unsigned char rgb[3]) {
  for (int y = y0; y < y0 + h; y++)
    for (int x = x0; x < x0 + w; x++) put_pixel(img, x, y, rgb);
}

int render_text(render_image_t *img, int x, int y, int scale, const char *text, const unsigned char rgb[3]) {
  if (scale < 1) scale = 1;
  int x0 = x;
  for (const char *p = text; *p; p++, x += 6 * scale) {
    const unsigned char *rows = glyph_rows(*p);
    /* g j p q y hang one row below the baseline, into the cell's eighth row */
    int drop = strchr("gjpqy", *p) && *p ? 1 : 0;
    for (int r = 0; r < 7; r++)
      for (int c = 0; c < 5; c++)
        if (rows[r] & (0x10 >> c)) fill_rect(img, x + c * scale, y + (r + drop) * scale, scale, scale, rgb);
  }
  return x - x0;
}

/* ---- ticks ---- */

int render_ticks(double lo, double hi, double *ticks, int max, int *decimals) {
  *decimals = 0;
  if (max <= 0 || !isfinite(lo) || !isfinite(hi)) return 0;
  if (!(hi > lo)) {
    ticks[0] = lo;
    *decimals = 2;
    return 1;
  }
  double raw = (hi - lo) / 6;
  double mag = pow(10, floor(log10(raw)));
  static const double steps[] = {1, 2, 2.5, 5, 10, 20};
  double step = mag;
  int which = 0;
  for (int i = 0; i < 6; i++) {
    step = steps[i] * mag;
    which = i;
    double n = floor(hi / step + 1e-9) - ceil(lo / step - 1e-9) + 1;
    if (n <= 8) break;
  }
  int d = (int)-floor(log10(step) + 1e-9);
  if (which == 2) d += 1; /* 2.5 x 10^k needs one more digit */
  *decimals = d > 0 ? d : 0;
  int n = 0;
  for (double k = ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step && n < max; k++) {
    double t = k * step;
    ticks[n++] = fabs(t) < 1e-12 * step ? 0.0 : t;
  }
  return n;
}

/* ---- rasterizing one view into a supersampled slot ---- */

typedef struct slot {
  int w, h;        /* supersampled pixels */
  float *depth;    /* larger is nearer; -FLT_MAX empty */
  double *value;   /* interpolated value (NaN: none) */
  float *shade;    /* Lambert factor */
} slot_t;

static void dot_project(const double p[3], const render_view_t *v, const double c[3], double out[3]) {
  out[0] = vec3_dot(p, v->right);
  out[1] = vec3_dot(p, v->up);
  out[2] = vec3_dot(p, c);
}

/* Screen position of a projected point: centre (uc, vc) of the bone maps to the slot's centre. */
typedef struct frame {
  double uc, vc, scale; /* supersampled pixels per mm */
  int w, h;
} frame_t;

static void rasterize(slot_t *s, const mesh_t *m, const double *proj, const double *normals, const double c[3],
                      const double *values, const int32_t *labels, const frame_t *fr) {
  for (size_t f = 0; f < m->nfaces; f++) {
    const uint32_t *t = m->faces + 3 * f;
    double X[3], Y[3], Z[3];
    for (int k = 0; k < 3; k++) {
      const double *p = proj + 3 * t[k];
      X[k] = (p[0] - fr->uc) * fr->scale + fr->w / 2.0;
      Y[k] = fr->h / 2.0 - (p[1] - fr->vc) * fr->scale;
      Z[k] = p[2];
    }
    double area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (fabs(area) < 1e-12) continue;
    int x0 = (int)floor(fmin(X[0], fmin(X[1], X[2]))), x1 = (int)ceil(fmax(X[0], fmax(X[1], X[2])));
    int y0 = (int)floor(fmin(Y[0], fmin(Y[1], Y[2]))), y1 = (int)ceil(fmax(Y[0], fmax(Y[1], Y[2])));
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > s->w - 1) x1 = s->w - 1;
    if (y1 > s->h - 1) y1 = s->h - 1;
    double shade_k[3];
    for (int k = 0; k < 3; k++) {
      shade_k[k] = vec3_dot(normals + 3 * t[k], c);
    }
    for (int y = y0; y <= y1; y++) {
      double py = y + 0.5;
      for (int x = x0; x <= x1; x++) {
        double px = x + 0.5;
        double w0 = ((X[1] - px) * (Y[2] - py) - (X[2] - px) * (Y[1] - py)) / area;
        double w1 = ((X[2] - px) * (Y[0] - py) - (X[0] - px) * (Y[2] - py)) / area;
        double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        float z = (float)(w0 * Z[0] + w1 * Z[1] + w2 * Z[2]);
        size_t i = (size_t)y * (size_t)s->w + (size_t)x;
        if (z <= s->depth[i]) continue;
        s->depth[i] = z;
        if (labels) s->value[i] = labels[t[w0 >= w1 && w0 >= w2 ? 0 : w1 >= w2 ? 1 : 2]];
        else s->value[i] = values ? w0 * values[t[0]] + w1 * values[t[1]] + w2 * values[t[2]] : NAN;
        double l = fabs(w0 * shade_k[0] + w1 * shade_k[1] + w2 * shade_k[2]);
        s->shade[i] = (float)(0.3 + 0.7 * (l > 1 ? 1 : l));
      }
    }
  }
}

/* Resolves the slot to colours and box-filters it down into the image at (ox, oy). */
static int resolve(const slot_t *s, const double *values, const render_options_t *o, double lo, double hi,
                   render_image_t *img, int ox, int oy) {
  size_t n = (size_t)s->w * (size_t)s->h;
  unsigned char *rgb = malloc(n * 3);
  if (!rgb) return -1;
  if (o->labels)
    for (size_t i = 0; i < n; i++) {
      int32_t l = s->depth[i] == -FLT_MAX ? 0 : (int32_t)s->value[i];
      colormap_labels(&l, 1, rgb + 3 * i);
    }
  else if (values)
    colormap_apply(o->map, s->value, n, lo, hi, rgb);
  if (o->labels) values = s->value; /* coloured above */
  for (size_t i = 0; i < n; i++) {
    if (s->depth[i] == -FLT_MAX) {
      memcpy(rgb + 3 * i, o->background, 3);
      continue;
    }
    const unsigned char *base = values ? rgb + 3 * i : o->base;
    for (int k = 0; k < 3; k++) rgb[3 * i + k] = (unsigned char)(base[k] * s->shade[i] + 0.5f);
  }
  for (int y = 0; y < s->h / SUPERSAMPLE; y++)
    for (int x = 0; x < s->w / SUPERSAMPLE; x++) {
      unsigned sum[3] = {0, 0, 0};
      for (int dy = 0; dy < SUPERSAMPLE; dy++)
        for (int dx = 0; dx < SUPERSAMPLE; dx++) {
          const unsigned char *p =
            rgb + 3 * ((size_t)(y * SUPERSAMPLE + dy) * (size_t)s->w + (size_t)(x * SUPERSAMPLE + dx));
          for (int k = 0; k < 3; k++) sum[k] += p[k];
        }
      unsigned char out[3];
      for (int k = 0; k < 3; k++) out[k] = (unsigned char)((sum[k] + SUPERSAMPLE * SUPERSAMPLE / 2) / (SUPERSAMPLE * SUPERSAMPLE));
      put_pixel(img, ox + x, oy + y, out);
    }
  free(rgb);
  return 0;
}

static int check_view(render_view_t *v, int i, char err[BL_ERRLEN]) {
  double lr = vec3_norm(v->right), lu = vec3_norm(v->up);
  if (!(lr > 0) || !(lu > 0) || !isfinite(lr) || !isfinite(lu)) {
    snprintf(err, BL_ERRLEN, "view %d: right and up must be non-zero vectors", i + 1);
    return -1;
  }
  vec3_div(v->right, v->right, lr);
  vec3_div(v->up, v->up, lu);
  double d = vec3_dot(v->right, v->up);
  if (fabs(d) > 1e-6) {
    snprintf(err, BL_ERRLEN, "view %d: right and up must be perpendicular (their cosine is %.3g)", i + 1, d);
    return -1;
  }
  return 0;
}

static void draw_colorbar(render_image_t *img, const render_options_t *o, double lo, double hi, int x0, int top,
                          int bottom) {
  static const unsigned char black[3] = {0, 0, 0};
  const int bw = 24;
  int h = bottom - top;
  if (h < 8) return;
  for (int y = top; y < bottom; y++) {
    double v = hi - (hi - lo) * (y - top + 0.5) / h;
    unsigned char c[3];
    colormap_apply(o->map, &v, 1, lo, hi, c);
    fill_rect(img, x0, y, bw, 1, c);
  }
  fill_rect(img, x0 - 1, top - 1, bw + 2, 1, black);
  fill_rect(img, x0 - 1, bottom, bw + 2, 1, black);
  fill_rect(img, x0 - 1, top - 1, 1, h + 2, black);
  fill_rect(img, x0 + bw, top - 1, 1, h + 2, black);
  double ticks[16];
  int decimals;
  int nt = render_ticks(lo, hi, ticks, 16, &decimals);
  for (int i = 0; i < nt; i++) {
    int y = hi > lo ? top + (int)lround((hi - ticks[i]) / (hi - lo) * h) : top + h / 2;
    fill_rect(img, x0 + bw, y, 6, 1, black);
    char label[32];
    snprintf(label, sizeof label, "%.*f", decimals, ticks[i]);
    render_text(img, x0 + bw + 10, y - 7, 2, label, black);
  }
  if (o->unit) render_text(img, x0 - 4, top - 30, 2, o->unit, black);
}

/* The legend of regions: a swatch and a name a row, from the top of the right margin. */
static void draw_legend(render_image_t *img, const render_options_t *o, int x0, int top) {
  static const unsigned char black[3] = {0, 0, 0};
  for (int i = 0; i < o->nlegend; i++) {
    unsigned char c[3];
    colormap_labels(&o->legend_values[i], 1, c);
    int y = top + 30 * i;
    fill_rect(img, x0 - 1, y - 1, 22, 22, black);
    fill_rect(img, x0, y, 20, 20, c);
    render_text(img, x0 + 30, y + 3, 2, o->legend_names[i], black);
  }
}

render_image_t *render_mesh(const mesh_t *m, const double *values, const render_options_t *opts, char err[BL_ERRLEN]) {
  render_options_t o = *opts;
  if (o.labels) values = NULL;
  if (m->nfaces == 0 || m->nvertices == 0) {
    snprintf(err, BL_ERRLEN, "the mesh has no faces");
    return NULL;
  }
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192) {
    snprintf(err, BL_ERRLEN, "image size %dx%d out of range (64 to 8192 pixels a side)", o.width, o.height);
    return NULL;
  }
  if (o.nviews < 1 || o.nviews > RENDER_MAX_VIEWS) {
    snprintf(err, BL_ERRLEN, "%d views (1 to %d)", o.nviews, RENDER_MAX_VIEWS);
    return NULL;
  }
  for (int i = 0; i < o.nviews; i++)
    if (check_view(&o.views[i], i, err) != 0) return NULL;
  double lo = o.lo, hi = o.hi;
  if (values && lo == 0 && hi == 0) colormap_default_range(o.map, values, m->nvertices, &lo, &hi);
  if (!(lo <= hi) || !isfinite(lo) || !isfinite(hi)) {
    snprintf(err, BL_ERRLEN, "colour range [%g, %g] is not a range", lo, hi);
    return NULL;
  }

  render_image_t *img = render_image_new(o.width, o.height, o.background);
  arena_t a = ARENA_INIT;
  double *proj = arena_alloc(&a, m->nvertices * 3, sizeof *proj);
  double *normals = arena_alloc(&a, m->nvertices * 3, sizeof *normals);
  slot_t s = {0, 0, NULL, NULL, NULL};
  if (!img || a.failed) goto nomem;
  mesh_vertex_normals(m, normals);

  int bar = values && o.colorbar, legend_w = 0;
  for (int i = 0; o.labels && i < o.nlegend; i++) {
    int w = 60 + render_text_width(o.legend_names[i], 2);
    if (w > legend_w) legend_w = w;
  }
  int bar_w = bar ? (o.width / 8 > 140 ? o.width / 8 : 140) : legend_w;
  int title_h = o.title ? 40 : 12, label_h = 28, margin = 12;
  int aw = o.width - bar_w - 2 * margin, ah = o.height - title_h - margin;
  double eu = 0, ev = 0;
  for (int i = 0; i < o.nviews; i++) {
    double lo_u = DBL_MAX, hi_u = -DBL_MAX, lo_v = DBL_MAX, hi_v = -DBL_MAX, c[3], q[3];
    vec3_cross(c, o.views[i].right, o.views[i].up);
    for (size_t j = 0; j < m->nvertices; j++) {
      dot_project(m->vertices + 3 * j, &o.views[i], c, q);
      lo_u = fmin(lo_u, q[0]);
      hi_u = fmax(hi_u, q[0]);
      lo_v = fmin(lo_v, q[1]);
      hi_v = fmax(hi_v, q[1]);
    }
    eu = fmax(eu, hi_u - lo_u);
    ev = fmax(ev, hi_v - lo_v);
  }
  int stacked = eu >= ev;
  int sw = stacked ? aw : aw / o.nviews, sh = stacked ? ah / o.nviews - label_h : ah - label_h;
  if (sw < 8 || sh < 8) {
    snprintf(err, BL_ERRLEN, "image %dx%d too small for %d views", o.width, o.height, o.nviews);
    goto fail;
  }
  double scale = fmin(sw / fmax(eu, 1e-12), sh / fmax(ev, 1e-12)) * 0.95;
  s.w = sw * SUPERSAMPLE;
  s.h = sh * SUPERSAMPLE;
  size_t npx = (size_t)s.w * (size_t)s.h;
  s.depth = arena_alloc(&a, npx, sizeof *s.depth);
  s.value = arena_alloc(&a, npx, sizeof *s.value);
  s.shade = arena_alloc(&a, npx, sizeof *s.shade);
  if (a.failed) goto nomem;
  static const unsigned char black[3] = {0, 0, 0};
  for (int i = 0; i < o.nviews; i++) {
    double c[3], lo_u = DBL_MAX, hi_u = -DBL_MAX, lo_v = DBL_MAX, hi_v = -DBL_MAX;
    vec3_cross(c, o.views[i].right, o.views[i].up);
    for (size_t j = 0; j < m->nvertices; j++) {
      double *q = proj + 3 * j;
      dot_project(m->vertices + 3 * j, &o.views[i], c, q);
      lo_u = fmin(lo_u, q[0]);
      hi_u = fmax(hi_u, q[0]);
      lo_v = fmin(lo_v, q[1]);
      hi_v = fmax(hi_v, q[1]);
    }
    for (size_t p = 0; p < npx; p++) s.depth[p] = -FLT_MAX;
    frame_t fr = {(lo_u + hi_u) / 2, (lo_v + hi_v) / 2, scale * SUPERSAMPLE, s.w, s.h};
    rasterize(&s, m, proj, normals, c, values, o.labels, &fr);
    int ox = margin + (stacked ? 0 : i * sw), oy = title_h + (stacked ? i * (sh + label_h) : 0);
    if (resolve(&s, values, &o, lo, hi, img, ox, oy) != 0) goto nomem;
    if (o.views[i].label) { /* just under the bone, not under its slot */
      int tw = render_text_width(o.views[i].label, 2);
      int ly = oy + (int)(sh / 2.0 + (hi_v - lo_v) * scale / 2) + 8;
      render_text(img, ox + (sw - tw) / 2, ly, 2, o.views[i].label, black);
    }
  }
  if (o.title) render_text(img, margin, 12, 2, o.title, black);
  if (bar) draw_colorbar(img, &o, lo, hi, o.width - bar_w + 16, title_h + 40, o.height - 40);
  if (o.labels) draw_legend(img, &o, o.width - bar_w + 16, title_h + 40);
  arena_free(&a);
  return img;
nomem:
  snprintf(err, BL_ERRLEN, "not enough memory");
fail:
  arena_free(&a);
  render_image_free(img);
  return NULL;
}

/* ---- PNG ---- */

/* libpng reports a failed write through its error function: keep the reason (errno of the failed fwrite)
 * for the message, and print nothing on stderr */
static void png_failed(png_structp png, png_const_charp msg) {
  (void)msg;
  png_longjmp(png, 1);
}

static int write_png_rows(const render_image_t *img, FILE *f, png_bytep *rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, png_failed, NULL);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    errno = ENOMEM;
    return -1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (errno == 0) errno = EIO;
    return -1;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img->height; y++) rows[y] = img->rgb + (size_t)y * (size_t)img->width * 3;
  png_write_image(png, rows);
  png_write_end(png, NULL);
  png_destroy_write_struct(&png, &info);
  return 0;
}

/* Atomically (atomic_file.h): a failed write leaves an existing image as it was. */
int render_write_png(const render_image_t *img, const char *path, char err[BL_ERRLEN]) {
  char problem[256], *tmp;
  int fd = atomic_file_create(path, 0, &tmp, problem, sizeof problem);
  FILE *f = fd >= 0 ? fdopen(fd, "wb") : NULL;
  png_bytep *rows = f ? malloc((size_t)img->height * sizeof *rows) : NULL;
  int status = -1;
  if (fd < 0) {
    /* problem says why */
  } else if (!f || !rows) {
    atomic_file_strerror(f ? ENOMEM : errno, problem, sizeof problem);
  } else {
    errno = 0;
    status = write_png_rows(img, f, rows);
    if (status == 0 && fflush(f) != 0) status = -1;
    if (status != 0) atomic_file_strerror(errno ? errno : EIO, problem, sizeof problem);
  }
  free(rows);
  if (f && fclose(f) != 0 && status == 0) {
    atomic_file_strerror(errno, problem, sizeof problem);
    status = -1;
  } else if (!f && fd >= 0) {
    close(fd);
  }
  if (status == 0) status = atomic_file_commit(tmp, path, problem, sizeof problem);
  else if (tmp) unlink(tmp);
  free(tmp);
  if (status != 0) snprintf(err, BL_ERRLEN, "cannot write '%s': %s", path, problem);
  return status;
}
