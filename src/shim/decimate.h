/* decimate: extern "C" wrapper of OpenMesh 9's quadric edge-collapse decimater, to an exact vertex count.
 *
 * Flat arrays in, flat arrays out; no OpenMesh type and no C++ exception crosses this header. The collapses
 * are ordered by the quadric error (ModQuadricT, Garland and Heckbert) and constrained so that no facet
 * normal turns by more than a bound (ModNormalFlippingT: no flipped or folded facets) and no facet gets
 * thinner than an aspect ratio (ModAspectRatioT). OpenMesh's own link-condition test keeps every collapse
 * topology-preserving, so a closed manifold genus-0 input stays one, with 2N - 4 facets at N vertices.
 * When the constraints leave no legal collapse before N is reached, they are relaxed in stages (normal
 * bound 45, 60, 90, 120, 150, 179 degrees; aspect ratio 5, 10, 20, 50, then none), keeping the quadrics
 * accumulated so far. */
#ifndef BONELAB_SHIM_DECIMATE_H
#define BONELAB_SHIM_DECIMATE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct decimate_result {
  size_t nvertices, nfaces;
  double *vertices;      /* nvertices by 3, malloc'ed: the caller frees */
  uint32_t *faces;       /* nfaces by 3, counter-clockwise as the input, malloc'ed */
  double normal_bound;   /* the normal-deviation bound (degrees) of the last stage that was needed */
  int stages;            /* constraint stages used (1 when the strictest ones sufficed) */
} decimate_result_t;

/* Decimates the mesh (vertices nvertices by 3, faces nfaces by 3, 0-based, a closed or open 2-manifold) to
 * target vertices. Returns 0 when exactly `target` vertices remain; -1 with a message in err otherwise
 * (a face that OpenMesh cannot add, i.e. a non-manifold input; no legal collapse left before the target; out
 * of memory). On failure *out is empty. */
int decimate_mesh(const double *vertices, size_t nvertices, const uint32_t *faces, size_t nfaces,
                  size_t target, decimate_result_t *out, char *err, size_t errlen);
void decimate_result_free(decimate_result_t *r);

#ifdef __cplusplus
}
#endif
#endif
