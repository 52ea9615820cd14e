/* measure: the checks and the smoothing of every measurement; see measure.h. */
#include "measure.h"

#include <math.h>
#include <stdio.h>

#include "align_pca.h"
#include "mesh_check.h"
#include "mesh_smooth.h"

int measure_check_bone_frame(const mesh_t *m, char err[BL_ERRLEN]) {
  if (m->nfaces < MEASURE_MIN_FACES) {
    snprintf(err, BL_ERRLEN, "the mesh is too small to measure (%zu faces, at least %d needed)", m->nfaces,
             MEASURE_MIN_FACES);
    return -1;
  }
  mesh_report_t r;
  if (mesh_check(m, &r, err) != 0) return -1;
  if (!r.closed) {
    snprintf(err, BL_ERRLEN, "the mesh is open (%zu boundary edges in %zu loops): sections cannot be measured; "
                             "close its holes first", r.boundary_edges, r.boundary_loops);
    return -1;
  }
  align_frame_t f;
  if (align_pca_frame(m, &f, err) != 0) return -1;
  double tilt = acos(fmin(1, fabs(f.axes[2][2]))) * 180 / M_PI;
  if (tilt > MEASURE_MAX_TILT) {
    snprintf(err, BL_ERRLEN, "the mesh is not in a bone frame: its long axis is %.0f degrees from z "
                             "(align it first: m:transform(align.pca(m)), or align.dataset)", tilt);
    return -1;
  }
  return 0;
}

mesh_t *measure_smoothed_copy(const mesh_t *m, char err[BL_ERRLEN]) {
  /* Widths and heights are extents, and an extent over thousands of noisy vertices is biased outward by
   * about three noise deviations on each side. A few passes of Taubin smoothing, which keeps the shape's
   * size, remove most of that bias first. */
  mesh_t *smooth = mesh_copy(m);
  if (!smooth || mesh_smooth_taubin(smooth, MEASURE_SMOOTHING, 0.5, -0.53, err) != 0) {
    if (err && !smooth) snprintf(err, BL_ERRLEN, "not enough memory to measure the mesh");
    mesh_free(smooth);
    return NULL;
  }
  return smooth;
}
