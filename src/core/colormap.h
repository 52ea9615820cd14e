/* colormap: per-vertex values to RGB colours, for deviation maps saved to PLY (MeshLab shows them).
 *
 * Two maps, both interpolated linearly in CIELAB so that equal steps of value look like equal steps of colour:
 *   COLORMAP_DIVERGING  blue (59, 76, 192) - light grey (221, 221, 221) - red (180, 4, 38), the end colours of
 *                       Moreland's "cool to warm" map: for signed deviations, grey at the middle of the range.
 *   COLORMAP_SEQUENTIAL light yellow (255, 255, 204) to dark red (128, 0, 38): for unsigned distances.
 * Values outside the range are clamped to its ends; NaN becomes mid grey (128, 128, 128).
 * Labels (integers naming regions, not quantities) get colours that tell neighbours apart instead: label 0,
 * often "unlabelled", light grey (200, 200, 200); label L otherwise the colour (L - 1) mod 7 of Okabe and
 * Ito's palette for colour-blind readers without its black: orange, sky blue, bluish green, yellow, blue,
 * vermillion, reddish purple. */
#ifndef BONELAB_COLORMAP_H
#define BONELAB_COLORMAP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum colormap_kind { COLORMAP_DIVERGING, COLORMAP_SEQUENTIAL } colormap_kind_t;

/* "diverging" or "sequential" (NULL means diverging); returns -1 for an unknown name. */
int colormap_parse(const char *name, colormap_kind_t *kind);

/* The default range of n values: diverging maps get [-a, a] with a the largest |value| (so that 0 is grey),
 * sequential maps [min, max]. NaNs are ignored; with no finite value the range is [0, 1]. */
void colormap_default_range(colormap_kind_t kind, const double *values, size_t n, double *lo, double *hi);

/* rgb: n by 3 bytes, written. Values are mapped with lo -> first colour, hi -> last colour; lo == hi maps
 * everything to the middle colour. */
void colormap_apply(colormap_kind_t kind, const double *values, size_t n, double lo, double hi,
                    unsigned char *rgb);

/* rgb: n by 3 bytes, written: the colours of n labels (above). */
void colormap_labels(const int32_t *labels, size_t n, unsigned char *rgb);

#ifdef __cplusplus
}
#endif
#endif
