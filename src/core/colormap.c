/* colormap: CIELAB interpolation between a few anchor colours (see colormap.h). */
#include "colormap.h"

#include <math.h>
#include <string.h>

typedef struct lab {
  double l, a, b;
} lab_t;

static double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static double linear_to_srgb(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1 / 2.4) - 0.055;
}

/* D65 white point */
static const double XN = 0.95047, YN = 1.0, ZN = 1.08883;

static double lab_f(double t) { return t > 216.0 / 24389 ? cbrt(t) : (24389.0 / 27 * t + 16) / 116; }
static double lab_finv(double t) { return t * t * t > 216.0 / 24389 ? t * t * t : (116 * t - 16) * 27 / 24389; }

static lab_t rgb_to_lab(const unsigned char c[3]) {
  double r = srgb_to_linear(c[0] / 255.0), g = srgb_to_linear(c[1] / 255.0), b = srgb_to_linear(c[2] / 255.0);
  double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  double fx = lab_f(x / XN), fy = lab_f(y / YN), fz = lab_f(z / ZN);
  lab_t out = {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
  return out;
}

static unsigned char to_byte(double c) {
  c = linear_to_srgb(c < 0 ? 0 : c > 1 ? 1 : c) * 255 + 0.5;
  return (unsigned char)(c < 0 ? 0 : c > 255 ? 255 : c);
}

static void lab_to_rgb(lab_t p, unsigned char out[3]) {
  double fy = (p.l + 16) / 116, fx = fy + p.a / 500, fz = fy - p.b / 200;
  double x = XN * lab_finv(fx), y = YN * lab_finv(fy), z = ZN * lab_finv(fz);
  out[0] = to_byte(3.2404542 * x - 1.5371385 * y - 0.4985314 * z);
  out[1] = to_byte(-0.9692660 * x + 1.8760108 * y + 0.0415560 * z);
  out[2] = to_byte(0.0556434 * x - 0.2040259 * y + 1.0572252 * z);
}

static const unsigned char diverging[3][3] = {{59, 76, 192}, {221, 221, 221}, {180, 4, 38}};
static const unsigned char sequential[3][3] = {{255, 255, 204}, {253, 141, 60}, {128, 0, 38}};

int colormap_parse(const char *name, colormap_kind_t *kind) {
  if (!name || strcmp(name, "diverging") == 0) *kind = COLORMAP_DIVERGING;
  else if (strcmp(name, "sequential") == 0) *kind = COLORMAP_SEQUENTIAL;
  else return -1;
  return 0;
}

void colormap_default_range(colormap_kind_t kind, const double *values, size_t n, double *lo, double *hi) {
  double mn = INFINITY, mx = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(values[i])) continue;
    if (values[i] < mn) mn = values[i];
    if (values[i] > mx) mx = values[i];
  }
  if (mn > mx) {
    *lo = 0, *hi = 1;
  } else if (kind == COLORMAP_DIVERGING) {
    double a = fmax(fabs(mn), fabs(mx));
    *lo = -a, *hi = a;
  } else {
    *lo = mn, *hi = mx;
  }
}

void colormap_apply(colormap_kind_t kind, const double *values, size_t n, double lo, double hi,
                    unsigned char *rgb) {
  const unsigned char(*anchor)[3] = kind == COLORMAP_DIVERGING ? diverging : sequential;
  lab_t lab[3];
  for (int k = 0; k < 3; k++) lab[k] = rgb_to_lab(anchor[k]);
  for (size_t i = 0; i < n; i++) {
    unsigned char *out = rgb + 3 * i;
    double v = values[i];
    if (isnan(v)) {
      out[0] = out[1] = out[2] = 128;
      continue;
    }
    double t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    int seg = t < 0.5 ? 0 : 1;
    double s = seg == 0 ? 2 * t : 2 * t - 1;
    lab_t p = {lab[seg].l + s * (lab[seg + 1].l - lab[seg].l), lab[seg].a + s * (lab[seg + 1].a - lab[seg].a),
               lab[seg].b + s * (lab[seg + 1].b - lab[seg].b)};
    lab_to_rgb(p, out);
  }
}

void colormap_labels(const int32_t *labels, size_t n, unsigned char *rgb) {
  static const unsigned char unlabelled[3] = {200, 200, 200};
  static const unsigned char okabe_ito[7][3] = {{230, 159, 0}, {86, 180, 233}, {0, 158, 115}, {240, 228, 66},
                                                {0, 114, 178}, {213, 94, 0},   {204, 121, 167}};
  for (size_t i = 0; i < n; i++) {
    int64_t k = ((int64_t)labels[i] - 1) % 7; /* in int64_t: INT32_MIN - 1 would overflow */
    const unsigned char *c = labels[i] == 0 ? unlabelled : okabe_ito[k < 0 ? k + 7 : k];
    memcpy(rgb + 3 * i, c, 3);
  }
}
