/* mesh_io: reading and writing mesh files.
 *
 * Formats, chosen by the file's extension (case-insensitive):
 *   .stl  binary and ASCII. A file of exactly 84 + 50 n bytes (n = the triangle count at byte 80) is binary,
 *         even when its header starts with "solid"; otherwise a file starting with "solid" is ASCII. Corners
 *         are welded (bit-identical coordinates merged). Binary STL is read in C (mesh_stl.h says why);
 *         saved binary unless opts->binary = 0.
 *   .ply  ASCII and binary (OpenMesh); polygons are triangulated as fans. Saved binary unless opts->binary
 *         = 0; with opts->field, that field is written as a float vertex property of the same name and as
 *         RGB vertex colours through the colour map (colormap.h), which MeshLab shows.
 *   .obj  (OpenMesh) polygons triangulated as fans; negative (relative) indices are OpenMesh's business.
 *   .off  (OpenMesh) ASCII OFF and its variants (COFF, NOFF, ...).
 *   .vtp  save only: VTK XML PolyData with every field as a named point-data array (mesh_vtp.h).
 *
 * Load failures, each "cannot load mesh 'path': <problem>" with one of these problems:
 *   no such file | is a directory | not a regular file | permission denied (or another system error)
 *   no file extension (known: stl, ply, obj, off) | unknown extension '.xyz' (known: stl, ply, obj, off)
 *   empty file
 *   truncated binary STL (684 bytes expected, 300 found)
 *   binary STL of 12 triangles should be 684 bytes, but it is 700
 *   not a PLY file (it does not start with 'ply') | PLY header does not end (no end_header)
 *   PLY header declares -5 vertices | PLY header declares 4000000000 faces, more than 120 bytes can hold
 *   not an OFF file (it does not start with 'OFF') | OFF header has no vertex and face counts
 *   OFF header declares 4000000000 vertices, more than 120 bytes can hold
 *   the file declares more vertices than it can hold        (a count beyond the file's size, met while parsing)
 *   not a valid PLY file (openmesh's first message)          (the parser gave up; likewise STL, OBJ, OFF)
 *   face 3 refers to vertex 10, but there are 4 vertices     (1-based, as a user counts)
 *   face 3 refers to a vertex that does not exist             (an index the parser could not read)
 *   vertex 7 has a non-finite coordinate (nan)                (checked after scaling: overflow shows too)
 *   no faces
 *   not enough memory
 * Save failures are "cannot save mesh 'path': <problem>": unknown extension, no field 'x' on this mesh,
 * unknown colour map 'x' (known: diverging, sequential), a system error (no such file or directory, ...), or
 * OpenMesh's message. */
#ifndef BONELAB_MESH_IO_H
#define BONELAB_MESH_IO_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mesh_load_options {
  double scale;   /* multiply coordinates by this (1 for mm, 10 for cm, 1000 for m); 0 means 1 */
} mesh_load_options_t;

typedef struct mesh_save_options {
  int binary;            /* 1: binary STL/PLY, appended raw VTP (the default with opts NULL), 0: ASCII */
  const char *field;     /* name of a per-vertex field to write (PLY: scalar property + colour; VTP: the
                          * active scalars, all fields being written anyway), or NULL */
  double range_min, range_max; /* colour map range for `field`; equal values mean the map's default range
                                * (colormap_default_range: symmetric about 0 for the diverging map) */
  const char *colormap;  /* "diverging" (NULL means this) or "sequential" */
} mesh_save_options_t;

/* Loads path into a new mesh. opts may be NULL. On failure returns NULL and writes
 * "cannot load mesh 'path': problem" (see above) to err. */
mesh_t *mesh_load(const char *path, const mesh_load_options_t *opts, char err[BL_ERRLEN]);
/* Saves m to path, the format chosen by the extension. The file is written to a temporary name beside path
 * (".name.XXXXXX.ext"), flushed to disk and renamed over path, so a failure never leaves a half-written file
 * and never touches an existing one. opts may be NULL. Returns 0, or -1 with a message. */
int mesh_save(const mesh_t *m, const char *path, const mesh_save_options_t *opts, char err[BL_ERRLEN]);
/* "stl", "ply", "obj", "off", "vtp" or NULL for an unknown extension (case-insensitive). */
const char *mesh_format_of(const char *path);

#ifdef __cplusplus
}
#endif
#endif
