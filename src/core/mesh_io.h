/* mesh_io: reading and writing mesh files (STL ASCII/binary, PLY ASCII/binary, OBJ, OFF).
 *
 * The parsing is OpenMesh's, through src/shim/meshio; this layer adds what a researcher needs around it:
 * a check of the file before the parser sees it (missing, empty, truncated binary STL, garbage), welding of
 * STL's duplicated corners, unit conversion, and a validation of the result (indices in range, finite
 * coordinates, at least one face), each failure reported with the file's name and the problem. */
#ifndef BONELAB_MESH_IO_H
#define BONELAB_MESH_IO_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mesh_load_options {
  double scale;   /* multiply coordinates by this (1 for mm, 10 for cm, 1000 for m) */
} mesh_load_options_t;

typedef struct mesh_save_options {
  int binary;            /* 1: binary STL/PLY (the default for STL and PLY), 0: ASCII */
  const char *field;     /* name of a per-vertex field to write (PLY: scalar property + colour; VTP), or NULL */
  double range_min, range_max; /* colour map range for `field`; equal values mean the field's own range */
} mesh_save_options_t;

/* Loads path into a new mesh. On failure returns NULL and writes "cannot load mesh 'path': problem". */
mesh_t *mesh_load(const char *path, const mesh_load_options_t *opts, char err[BL_ERRLEN]);
/* Saves m to path, the format chosen by the extension. The file is written to a temporary name beside path
 * and renamed, so a failure never leaves a half-written file. Returns 0, or -1 with a message. */
int mesh_save(const mesh_t *m, const char *path, const mesh_save_options_t *opts, char err[BL_ERRLEN]);
/* "stl", "ply", "obj", "off", "vtp" or NULL for an unknown extension (case-insensitive). */
const char *mesh_format_of(const char *path);

#ifdef __cplusplus
}
#endif
#endif
