/* surface_sampling: sample points of a mesh's surface for deviation measures. Area-uniform random points,
 * reproducible from a seed (the Monte Carlo sampling of Cignoni et al.'s Metro), and the vertex areas that
 * weight vertex samples. */
#ifndef BONELAB_SURFACE_SAMPLING_H
#define BONELAB_SURFACE_SAMPLING_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* n points uniformly distributed over the area of m: points is n by 3; faces (n, or NULL) receives the face
 * of each point and bary (n by 3, or NULL) its barycentric coordinates. The same seed gives the same points
 * on every machine (a splitmix64 generator, faces drawn by inverse cumulative area); the points come in
 * ascending face order. Fails on a mesh without area or out of memory. */
int surface_sample(const mesh_t *m, size_t n, uint64_t seed, double *points, uint32_t *faces,
                   double *bary, char err[BL_ERRLEN]);

/* The area of the surface around each vertex: a third of the area of every face it belongs to (the
 * barycentric dual area; face areas as mesh_face_area gives them), so the areas sum to mesh_area.
 * areas receives nvertices values. */
void surface_vertex_areas(const mesh_t *m, double *areas);

#ifdef __cplusplus
}
#endif
#endif
