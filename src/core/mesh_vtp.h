/* mesh_vtp: writes a mesh as VTK XML PolyData (.vtp), the format ParaView opens with its fields.
 *
 * Points are Float64, triangles are Polys (Int64 connectivity and offsets), every per-vertex field of the
 * mesh is a Float64 point-data array under its own name and every label set an Int32 one (the names of
 * label values are not written); `active` (or NULL) names the field or label set ParaView colours by first
 * (PointData's Scalars attribute). binary = 1 writes the arrays as appended raw data (UInt64 byte
 * counts, the host's byte order, declared in the header); binary = 0 writes them as ASCII text. */
#ifndef BONELAB_MESH_VTP_H
#define BONELAB_MESH_VTP_H

#include <stdio.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes to an open stream; returns 0, or -1 when a write failed (the stream's error). */
int mesh_vtp_write(const mesh_t *m, FILE *out, int binary, const char *active);

#ifdef __cplusplus
}
#endif
#endif
