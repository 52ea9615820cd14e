/* test_render: the rasterizer (what is drawn where, visibility, colours), the font, the ticks, PNG output. */
#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>

#include "mesh_primitives.h"
#include "render.h"
#include "test.h"

static const unsigned char white[3] = {255, 255, 255};

static const unsigned char *pixel(const render_image_t *img, int x, int y) {
  return img->rgb + 3 * ((size_t)y * (size_t)img->width + (size_t)x);
}

static int is_white(const unsigned char *p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; }

/* A box long in z, in the canonical frame of a long bone. */
static mesh_t *long_box(void) {
  return mesh_box(10, 10, 60);
}

static void renderDrawsTheMeshInTheMiddleAndLeavesTheCornersBlank(void) {
  mesh_t *m = long_box();
  CHECK(m != NULL);
  if (!m) return;
  render_options_t o;
  render_defaults(&o);
  o.width = 400;
  o.height = 300;
  char err[BL_ERRLEN];
  render_image_t *img = render_mesh(m, NULL, &o, err);
  CHECK(img != NULL);
  if (img) {
    CHECK(img->width == 400 && img->height == 300);
    CHECK(is_white(pixel(img, 0, 0)));
    CHECK(is_white(pixel(img, 399, 299)));
    /* the box is wider than tall on screen: the views are stacked; the first one's centre is in the upper half */
    int cx = 12 + (400 - 24) / 2;
    int painted = 0;
    for (int y = 0; y < 150; y++) painted += !is_white(pixel(img, cx, y));
    CHECK(painted > 10);
    int lower = 0;
    for (int y = 150; y < 300; y++) lower += !is_white(pixel(img, cx, y));
    CHECK(lower > 10);
    render_image_free(img);
  }
  mesh_free(m);
}

static void renderColoursByValueAndDrawsTheColourBar(void) {
  mesh_t *m = long_box();
  if (!m) return;
  double *v = malloc(m->nvertices * sizeof *v);
  for (size_t i = 0; i < m->nvertices; i++) v[i] = m->vertices[3 * i + 2] > 0 ? 1.0 : -1.0; /* +z red, -z blue */
  render_options_t o;
  render_defaults(&o);
  o.width = 600;
  o.height = 300;
  o.nviews = 1; /* front: +z to the right */
  char err[BL_ERRLEN];
  render_image_t *img = render_mesh(m, v, &o, err);
  CHECK(img != NULL);
  if (img) {
    /* find the leftmost and rightmost painted pixels of the middle row of the view */
    int y = 12 + (300 - 12 - 12 - 28) / 2 + 6, left = -1, right = -1;
    int bar_w = 140;
    for (int x = 0; x < 600 - bar_w; x++)
      if (!is_white(pixel(img, x, y))) {
        if (left < 0) left = x;
        right = x;
      }
    CHECK(left >= 0 && right > left);
    if (left >= 0) {
      const unsigned char *l = pixel(img, left + 3, y), *r = pixel(img, right - 3, y);
      CHECK(l[2] > l[0]); /* blue at -z */
      CHECK(r[0] > r[2]); /* red at +z */
    }
    /* the colour bar: red at the top, blue at the bottom */
    int bx = 600 - bar_w + 16 + 12;
    const unsigned char *top = pixel(img, bx, 12 + 40 + 2), *bottom = pixel(img, bx, 300 - 40 - 3);
    CHECK(top[0] > top[2]);
    CHECK(bottom[2] > bottom[0]);
    render_image_free(img);
  }
  free(v);
  mesh_free(m);
}

static void renderZBufferShowsTheNearerSurface(void) {
  /* two parallel squares facing +y; the nearer one (larger y) has value 1 */
  double verts[] = {-5, 0, -5, 5, 0, -5, 5, 0, 5, -5, 0, 5, -5, 5, -5, 5, 5, -5, 5, 5, 5, -5, 5, 5};
  uint32_t faces[] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_from_arrays(verts, 8, faces, 4, err);
  double v[8] = {-1, -1, -1, -1, 1, 1, 1, 1};
  render_options_t o;
  render_defaults(&o);
  o.width = o.height = 200;
  o.nviews = 1;
  o.colorbar = 0;
  o.lo = -1;
  o.hi = 1;
  render_image_t *img = render_mesh(m, v, &o, err);
  CHECK(img != NULL);
  if (img) {
    const unsigned char *c = pixel(img, 100, 100 + 6);
    CHECK(c[0] > c[2]); /* red: the near square */
    render_image_free(img);
  }
  o.views[0].right[2] = -1; /* seen from -y: the other square is nearer */
  img = render_mesh(m, v, &o, err);
  CHECK(img != NULL);
  if (img) {
    const unsigned char *c = pixel(img, 100, 100 + 6);
    CHECK(c[2] > c[0]);
    render_image_free(img);
  }
  mesh_free(m);
}

static void renderRejectsBadInput(void) {
  char err[BL_ERRLEN];
  mesh_t *empty = mesh_new(0, 0);
  render_options_t o;
  render_defaults(&o);
  CHECK(render_mesh(empty, NULL, &o, err) == NULL);
  CHECK_CONTAINS(err, "no faces");
  mesh_free(empty);
  mesh_t *m = long_box();
  o.width = 10;
  CHECK(render_mesh(m, NULL, &o, err) == NULL);
  CHECK_CONTAINS(err, "out of range");
  render_defaults(&o);
  o.views[1].up[2] = 1; /* not perpendicular to right = -z */
  CHECK(render_mesh(m, NULL, &o, err) == NULL);
  CHECK_CONTAINS(err, "view 2: right and up must be perpendicular");
  render_defaults(&o);
  o.nviews = 0;
  CHECK(render_mesh(m, NULL, &o, err) == NULL);
  CHECK_CONTAINS(err, "0 views");
  mesh_free(m);
}

static void textDrawsGlyphsInTheirCells(void) {
  render_image_t *img = render_image_new(60, 20, white);
  static const unsigned char black[3] = {0, 0, 0};
  CHECK(render_text_width("1.5", 2) == 36);
  CHECK(render_text(img, 0, 0, 2, "1.5", black) == 36);
  int ink = 0;
  for (int y = 0; y < 16; y++)
    for (int x = 0; x < 12; x++) ink += !is_white(pixel(img, x, y));
  CHECK(ink == 4 * 10); /* '1' has 10 pixels, each 2x2 */
  CHECK(is_white(pixel(img, 59, 19)));
  render_text(img, 55, 15, 3, "8", black); /* clipped, not a crash */
  render_image_free(img);
}

static void ticksAreRoundAndCoverTheRange(void) {
  double t[16];
  int d;
  int n = render_ticks(-1.37, 1.37, t, 16, &d);
  CHECK(n == 5);
  CHECK_NEAR(t[0], -1.0, 1e-12);
  CHECK_NEAR(t[2], 0.0, 0);
  CHECK(d == 1);
  n = render_ticks(0, 0.3, t, 16, &d);
  CHECK(n >= 4 && n <= 8);
  CHECK(d == 2);
  n = render_ticks(-8.67, 8.67, t, 16, &d);
  CHECK(n == 7 && d == 1); /* -7.5 .. 7.5 by 2.5 */
  CHECK_NEAR(t[0], -7.5, 1e-12);
  n = render_ticks(2, 2, t, 16, &d);
  CHECK(n == 1 && t[0] == 2);
}

static void pngIsWrittenWithItsSignatureAndSize(void) {
  render_image_t *img = render_image_new(70, 30, white);
  char err[BL_ERRLEN];
  const char *path = "test_render.png";
  CHECK(render_write_png(img, path, err) == 0);
  FILE *f = fopen(path, "rb");
  unsigned char head[24] = {0};
  CHECK(f && fread(head, 1, 24, f) == 24);
  if (f) fclose(f);
  CHECK(memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0);
  CHECK(memcmp(head + 12, "IHDR", 4) == 0);
  CHECK(head[16] == 0 && head[17] == 0 && head[18] == 0 && head[19] == 70);
  CHECK(head[23] == 30);
  remove(path);
  CHECK(render_write_png(img, "/nonexistent/dir/x.png", err) != 0);
  CHECK_CONTAINS(err, "cannot write '/nonexistent/dir/x.png': no such file or directory");
  render_image_free(img);
}

static int hidden_files_in_cwd(void) {
  DIR *d = opendir(".");
  int n = 0;
  for (struct dirent *e; d && (e = readdir(d));) n += e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
  if (d) closedir(d);
  return n;
}

/* A write that fails half-way (here a file size limit, as a full disk would) keeps the old image and leaves
 * no temporary file: PNGs are written atomically. */
static void pngWriteFailureKeepsTheOldFile(void) {
  render_image_t *img = render_image_new(400, 300, white);
  unsigned x = 12345;
  for (size_t i = 0; i < 400 * 300 * 3; i++) img->rgb[i] = (unsigned char)((x = x * 1103515245u + 12345u) >> 24);
  const char *path = "test_render_keep.png";
  FILE *f = fopen(path, "wb");
  CHECK(f && fputs("old", f) >= 0 && fclose(f) == 0);
  int before = hidden_files_in_cwd();
  struct rlimit old, small;
  getrlimit(RLIMIT_FSIZE, &old);
  small = old;
  small.rlim_cur = 16384; /* the noise does not compress: the image is about 360 kB */
  void (*was)(int) = signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &small);
  char err[BL_ERRLEN];
  int r = render_write_png(img, path, err);
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, was);
  CHECK(r != 0);
  CHECK_CONTAINS(err, "cannot write 'test_render_keep.png': file too large");
  char back[8] = {0};
  f = fopen(path, "rb");
  CHECK(f && fread(back, 1, sizeof back, f) == 3);
  if (f) fclose(f);
  CHECK(strcmp(back, "old") == 0);
  CHECK(hidden_files_in_cwd() == before);
  remove(path);
  render_image_free(img);
}

int main(void) {
  RUN(renderDrawsTheMeshInTheMiddleAndLeavesTheCornersBlank);
  RUN(renderColoursByValueAndDrawsTheColourBar);
  RUN(renderZBufferShowsTheNearerSurface);
  RUN(renderRejectsBadInput);
  RUN(textDrawsGlyphsInTheirCells);
  RUN(ticksAreRoundAndCoverTheRange);
  RUN(pngIsWrittenWithItsSignatureAndSize);
  RUN(pngWriteFailureKeepsTheOldFile);
  return TEST_SUMMARY();
}
