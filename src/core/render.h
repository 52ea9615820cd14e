/* render: a small software rasterizer for deviation maps (the first paper's Figures 4 and 8): a mesh seen in
 * orthographic views, coloured by a per-vertex value through a colour map (colormap.h), Lambert-shaded, with a
 * colour bar whose ticks are labelled by a built-in 5x7 bitmap font, written as PNG (libpng). It needs no
 * display and no GPU, so a batch job on a cluster node can make its figures.
 *
 * Views. Each view is given by two orthonormal directions in model space: `right` (screen x, to the right)
 * and `up` (screen y, up); the camera looks along -(right x up). Every view uses the same scale (mm per
 * pixel), so sizes compare across views. The views are stacked top to bottom when the projected bone is
 * wider than tall, side by side otherwise, each with its label underneath. A z-buffer resolves visibility;
 * shading is Lambert with a light at the camera (two-sided: |n . l|), interpolated vertex normals, 2x2
 * supersampling. Pixels are RGB bytes, row 0 at the top.
 *
 * Errors: functions that can fail return NULL or -1 with a lower-case message in err (BL_ERRLEN bytes). */
#ifndef BONELAB_RENDER_H
#define BONELAB_RENDER_H

#include <stddef.h>

#include "colormap.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RENDER_MAX_VIEWS 4

typedef struct render_image {
  int width, height;
  unsigned char *rgb; /* width * height * 3 bytes, owned */
} render_image_t;

typedef struct render_view {
  double right[3], up[3]; /* orthonormal, model space */
  const char *label;      /* drawn under the view, or NULL */
} render_view_t;

typedef struct render_options {
  int width, height;        /* the whole image, pixels (64 to 8192) */
  int nviews;               /* 1 to RENDER_MAX_VIEWS */
  render_view_t views[RENDER_MAX_VIEWS];
  colormap_kind_t map;
  double lo, hi;            /* colour range; lo == hi == 0: colormap_default_range of the values */
  int colorbar;             /* draw the colour bar (only with values) */
  const char *title;        /* drawn at the top left, or NULL */
  const char *unit;         /* drawn above the colour bar, or NULL */
  unsigned char background[3];
  unsigned char base[3];    /* the colour of the mesh when there are no values */
  /* Regions instead of values: nvertices labels coloured by colormap_labels (each pixel the label of its
   * triangle's nearest corner, so borders stay sharp), with a legend of nlegend swatches (legend_values[i]
   * named legend_names[i]) in place of the colour bar. NULL: values as above. */
  const int32_t *labels;
  int nlegend;
  const int32_t *legend_values;
  const char *const *legend_names;
} render_options_t;

/* Defaults: 1200 by 800, front and back views of a long bone in the canonical frame of synth.h (long axis z,
 * seen from +y and from -y, the long axis horizontal), the diverging map, automatic range, colour bar, white
 * background, bone-white mesh. */
void render_defaults(render_options_t *o);

render_image_t *render_image_new(int width, int height, const unsigned char background[3]);
void render_image_free(render_image_t *img);

/* Renders m (at least one face) with the per-vertex values (m->nvertices of them, NaN allowed: drawn grey;
 * or NULL: the base colour, no colour bar), or with o->labels (values are then ignored). */
render_image_t *render_mesh(const mesh_t *m, const double *values, const render_options_t *o, char err[BL_ERRLEN]);

/* Text in the built-in font: digits, + - . , : ( ) / % = and the letters (upper case drawn as lower case);
 * other characters as a small box. Each character cell is 6 by 8 font pixels of `scale` image pixels; (x, y)
 * is the top left corner. Returns the width drawn, in pixels. Clipped at the image's edges. */
int render_text(render_image_t *img, int x, int y, int scale, const char *text, const unsigned char rgb[3]);
int render_text_width(const char *text, int scale);

/* The tick values of a colour bar over [lo, hi]: multiples of a step of 1, 2, 2.5 or 5 times a power of ten,
 * 4 to 10 of them; writes at most max ticks and the number of decimals a label needs. Returns the count. */
int render_ticks(double lo, double hi, double *ticks, int max, int *decimals);

/* Writes an 8-bit RGB PNG, atomically: a failure leaves no partial file and an existing one as it was
 * (atomic_file.h). Returns 0, or -1 and "cannot write 'path': why" in err. */
int render_write_png(const render_image_t *img, const char *path, char err[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
