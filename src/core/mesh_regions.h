/* mesh_regions: measurements and parts of a mesh whose vertices carry region labels (a label set,
 * mesh.h): the area of a region, the faces that belong to it, its border with another, and the submesh of
 * its faces. The segmentation object's methods (seg:area, seg:submesh, seg:boundary) are these.
 *
 * A face belongs to the region of the majority of its corners; a face whose three corners lie in three
 * regions belongs to the lowest label. So the faces are partitioned: the submeshes of all regions together
 * are the mesh, and the areas add up to its area. */
#ifndef BONELAB_MESH_REGIONS_H
#define BONELAB_MESH_REGIONS_H

#include <stdint.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The region of face f under labels (nvertices values). */
int32_t mesh_regions_face_label(const mesh_t *m, const int32_t *labels, size_t f);

/* The area of the faces of region `label`. */
double mesh_regions_area(const mesh_t *m, const int32_t *labels, int32_t label);

/* The submesh of the faces of region `label`: its vertices in their order in m (vertex_map, when not NULL,
 * receives for each of them its 0-based index in m: room for nvertices). NULL with a message when the
 * region has no face or memory is short. */
mesh_t *mesh_regions_submesh(const mesh_t *m, const int32_t *labels, int32_t label, uint32_t *vertex_map,
                             size_t *nmap, char err[BL_ERRLEN]);

/* The vertices of region a that share an edge with a vertex of region b, ascending, into out (room for
 * nvertices); returns their count, or (size_t)-1 when out of memory. */
size_t mesh_regions_border(const mesh_t *m, const int32_t *labels, int32_t a, int32_t b, uint32_t *out);

#ifdef __cplusplus
}
#endif
#endif
