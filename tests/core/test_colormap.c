/* test_colormap: values to colours: the end colours, the names, the default ranges (symmetric about 0 for
 * diverging maps, NaN ignored), clamping beyond the range, lo == hi, NaN grey, lightness that changes
 * steadily along each map (CIELAB interpolation: no jumps, and the sequential map darkens throughout),
 * and the colours of labels, which tell neighbouring labels apart. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "colormap.h"
#include "test.h"

static void namesAreParsed(void) {
  colormap_kind_t k = COLORMAP_SEQUENTIAL;
  CHECK(colormap_parse(NULL, &k) == 0 && k == COLORMAP_DIVERGING);
  CHECK(colormap_parse("sequential", &k) == 0 && k == COLORMAP_SEQUENTIAL);
  CHECK(colormap_parse("diverging", &k) == 0 && k == COLORMAP_DIVERGING);
  k = COLORMAP_SEQUENTIAL;
  CHECK(colormap_parse("viridis", &k) == -1 && k == COLORMAP_SEQUENTIAL);
  CHECK(colormap_parse("Diverging", &k) == -1);
}

static void defaultRangesIgnoreNaN(void) {
  const double v[4] = {-2, NAN, 5, 1};
  double lo, hi;
  colormap_default_range(COLORMAP_DIVERGING, v, 4, &lo, &hi);
  CHECK(lo == -5 && hi == 5);
  colormap_default_range(COLORMAP_SEQUENTIAL, v, 4, &lo, &hi);
  CHECK(lo == -2 && hi == 5);
  const double none[2] = {NAN, NAN};
  colormap_default_range(COLORMAP_DIVERGING, none, 2, &lo, &hi);
  CHECK(lo == 0 && hi == 1);
  colormap_default_range(COLORMAP_SEQUENTIAL, none, 0, &lo, &hi);
  CHECK(lo == 0 && hi == 1);
}

/* Beyond the range: the end colours; lo == hi: the middle colour for every value. */
static void valuesAreClampedAndAFlatRangeIsTheMiddle(void) {
  const double v[3] = {-50, 50, 0.5};
  unsigned char rgb[9];
  colormap_apply(COLORMAP_DIVERGING, v, 3, -1, 1, rgb);
  CHECK(rgb[0] == 59 && rgb[1] == 76 && rgb[2] == 192);
  CHECK(rgb[3] == 180 && rgb[4] == 4 && rgb[5] == 38);
  colormap_apply(COLORMAP_SEQUENTIAL, v, 3, 2, 2, rgb);
  for (int i = 0; i < 3; i++) CHECK(rgb[3 * i] == 253 && rgb[3 * i + 1] == 141 && rgb[3 * i + 2] == 60);
  colormap_apply(COLORMAP_DIVERGING, v, 3, 7, 7, rgb);
  for (int i = 0; i < 9; i++) CHECK(rgb[i] == 221);
}

/* Relative luminance of an sRGB byte triple (WCAG's formula), 0 to 1. */
static double luminance(const unsigned char c[3]) {
  double l[3];
  for (int k = 0; k < 3; k++) {
    double x = c[k] / 255.0;
    l[k] = x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
  }
  return 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
}

/* 201 steps along each map: neighbouring colours differ by a few units at most (no jump), and the sequential map
 * gets darker at every step (light yellow to dark red); the diverging one is lightest in the middle. */
static void colourChangesSteadilyAlongTheMaps(void) {
  double v[201];
  for (int i = 0; i <= 200; i++) v[i] = i / 100.0 - 1;
  unsigned char rgb[3 * 201];
  for (int kind = 0; kind < 2; kind++) {
    colormap_apply((colormap_kind_t)kind, v, 201, -1, 1, rgb);
    int worst = 0, darker = 1, lightest = 0;
    for (int i = 1; i <= 200; i++) {
      for (int k = 0; k < 3; k++) {
        int d = abs(rgb[3 * i + k] - rgb[3 * (i - 1) + k]);
        if (d > worst) worst = d;
      }
      darker = darker && luminance(rgb + 3 * i) < luminance(rgb + 3 * (i - 1));
      if (luminance(rgb + 3 * i) > luminance(rgb + 3 * lightest)) lightest = i;
    }
    CHECK(worst <= 10); /* measured: 8 (diverging, near its red end) and 3 */
    if (kind == COLORMAP_SEQUENTIAL) CHECK(darker);
    else CHECK(lightest == 100);
  }
}

static void colormapEnds(void) {
  double v[4] = {-1, 0, 1, NAN};
  unsigned char rgb[12];
  colormap_apply(COLORMAP_DIVERGING, v, 4, -1, 1, rgb);
  CHECK(rgb[0] == 59 && rgb[1] == 76 && rgb[2] == 192);
  CHECK(rgb[3] == 221 && rgb[4] == 221 && rgb[5] == 221);
  CHECK(rgb[6] == 180 && rgb[7] == 4 && rgb[8] == 38);
  CHECK(rgb[9] == 128 && rgb[10] == 128 && rgb[11] == 128);
  double lo, hi;
  colormap_default_range(COLORMAP_DIVERGING, v, 4, &lo, &hi);
  CHECK(lo == -1 && hi == 1);
  double w[3] = {2, 5, 3};
  colormap_default_range(COLORMAP_SEQUENTIAL, w, 3, &lo, &hi);
  CHECK(lo == 2 && hi == 5);
  colormap_apply(COLORMAP_SEQUENTIAL, w, 3, lo, hi, rgb);
  CHECK(rgb[0] == 255 && rgb[1] == 255 && rgb[2] == 204);
  CHECK(rgb[3] == 128 && rgb[4] == 0 && rgb[5] == 38);
}

static void colormapLabelsTellNeighboursApart(void) {
  const int32_t labels[6] = {0, 1, 7, 8, 0 - 1, INT32_MIN};
  unsigned char rgb[18];
  colormap_labels(labels, 6, rgb);
  CHECK(rgb[0] == 200 && rgb[1] == 200 && rgb[2] == 200); /* 0: unlabelled grey */
  CHECK(rgb[3] == 230 && rgb[4] == 159 && rgb[5] == 0);   /* 1: orange */
  CHECK(rgb[6] == 204 && rgb[7] == 121 && rgb[8] == 167); /* 7: reddish purple */
  CHECK(memcmp(rgb + 9, rgb + 3, 3) == 0);                /* 8: orange again */
  CHECK(rgb[12] == 213 && rgb[13] == 94 && rgb[14] == 0); /* -1: (-2 mod 7) = 5, vermillion */
  /* INT32_MIN - 1 = -2147483649 (no overflow), mod 7 = 4: blue */
  CHECK(rgb[15] == 0 && rgb[16] == 114 && rgb[17] == 178);
}

int main(void) {
  RUN(namesAreParsed);
  RUN(defaultRangesIgnoreNaN);
  RUN(valuesAreClampedAndAFlatRangeIsTheMiddle);
  RUN(colourChangesSteadilyAlongTheMaps);
  RUN(colormapEnds);
  RUN(colormapLabelsTellNeighboursApart);
  return TEST_SUMMARY();
}
