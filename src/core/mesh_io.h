/* mesh_io: reading and writing mesh files.
 *
 * Formats, chosen by the file's extension (case-insensitive):
 *   .stl  binary and ASCII. A file of exactly 84 + 50 n bytes (n = the triangle count at byte 80) is binary,
 *         even when its header starts with "solid"; otherwise a text file starting with "solid" is ASCII.
 *         Both are read in C (mesh_stl.h says why), corners welded (bit-identical coordinates merged) as
 *         they are read. Saved binary unless binary = 0.
 *   .ply  ASCII and binary (OpenMesh); polygons become triangle fans. Saved binary unless binary = 0; with
 *         opts->field, that field is written as a float vertex property of its name and as RGB vertex colours
 *         through the colour map (colormap.h), which MeshLab shows. Label sets are written as int vertex
 *         properties and read back, with the names of their values (mesh_ply_labels.h).
 *   .obj  (OpenMesh) polygons become fans; negative (relative) indices work; materials are ignored.
 *   .off  (OpenMesh) ASCII OFF, COFF, NOFF, STOFF, without comments; binary OFF, 4OFF and nOFF are refused.
 *   .blm  bonelab's own binary mesh, exact doubles (mesh_blm.h): the meshes of a results folder; read and
 *         written without fields nor label sets. The lists of known extensions in the messages below name
 *         the exchange formats only.
 *   .vtp  save only: VTK XML PolyData with every field and label set as a named point-data array
 *         (mesh_vtp.h); the active scalars are opts->field, or opts->labels, or else the first label set.
 * Precision: OpenMesh's readers hand over float coordinates whatever the file holds, so every format but
 * VTP and BLM comes back to float precision (about 1e-7 relative; 5e-5 mm on a femur); PLY is also written as float.
 * Before OpenMesh parses a file, mesh_precheck checks that it holds what it declares (mesh_precheck.h):
 * OpenMesh's readers loop, abort or allocate without bound on malformed input, and fuzzing found all three.
 *
 * Load failures, each "cannot load mesh 'path': <problem>", the problem being one of:
 *   no such file | is a directory | not a regular file | permission denied (or another system error)
 *   no file extension (known: stl, ply, obj, off) | unknown extension '.xyz' (known: stl, ply, obj, off)
 *   empty file
 *   truncated binary STL (684 bytes expected, 300 found)
 *   binary STL of 12 triangles should be 684 bytes, but it is 700
 *   line 4: vertex coordinate is not a finite number ('nan')  (and the other problems of ASCII STL, mesh_stl.h)
 *   not a PLY file (it does not start with 'ply') | PLY header does not end (no end_header)
 *   PLY header line 6 is not understood ('propert] float z') | PLY header has no format line
 *   PLY header declares -5 vertices | PLY header declares 4000000000 faces, more than 120 bytes can hold
 *   PLY file ends after 2 of 6 vertices | PLY face 3 has fewer values than the header declares (and more,
 *   a list of 4000000000 values, more than the file holds)
 *   PLY vertex 1: x is too large for a float ('1e300') | PLY vertex 2: y is not a number ('0x1p3') (a value
 *   is also "not a finite number", "not an integer", "out of the range of a uchar"; numbers: decimal.h)
 *   not an OFF file (it does not start with 'OFF') | OFF header declares three vertices
 *   OFF header declares 4000000000 vertices, more than 120 bytes can hold | OFF comments are not supported
 *   OFF file ends after 1 of 2 faces | OFF face 2 (line 9) is not 3 vertex numbers
 *   OFF vertex 1 (line 3): a coordinate is too large for a float ('1e308') (or a normal; not a number, ...)
 *   binary OFF files are not supported (save it as ASCII OFF, PLY or STL)
 *   OBJ line 4: a vertex needs 3 numbers | OBJ line 4: vertex coordinate is not a number ('0x1p3')
 *   OBJ line 9: a face corner needs a vertex number ('/2')
 *   the file declares more vertices than it can hold        (met while parsing, beyond the file's size)
 *   not a valid PLY file (openmesh's first message)          (the parser gave up; likewise STL, OBJ, OFF)
 *   face 3 refers to vertex 10, but there are 4 vertices     (triangles after fan triangulation, 1-based)
 *   face 3 refers to a vertex that does not exist             (an index 0 or below in an OBJ)
 *   vertex 7 has a non-finite coordinate (nan)                (checked after scaling: overflow shows too)
 *   no faces
 *   not enough memory
 *   not a bonelab cache mesh (it does not start with 'BLMESH1') (and the other problems of mesh_blm.h)
 * Save failures are "cannot save mesh 'path': <problem>": unknown extension '.xyz' (known: stl, ply, obj,
 * off, vtp), no field 'x' on this mesh, no label set 'x' on this mesh, a field (labels) can only be saved to
 * PLY or VTP, not stl, a field and labels cannot both be shown, colours need a label set (option labels),
 * label set 'red' cannot be a PLY vertex property (...), unknown colour map 'x' (known: diverging,
 * sequential), or a system error (no such file or directory, file too large, ...).
 * Load failures of PLY label sets: PLY comment 'bonelab labels ...' is not understood, label set 'r': label
 * 1 has two names ('a' and 'b') (and the other checks of mesh_set_labels). */
#ifndef BONELAB_MESH_IO_H
#define BONELAB_MESH_IO_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mesh_load_options {
  double scale;   /* multiply coordinates by this (1 for mm, 10 for cm, 1000 for m); 0 means 1 */
  int blm;        /* 1: read the file as .blm whatever its extension (experiment_core.load_mesh) */
} mesh_load_options_t;

typedef struct mesh_save_options {
  int binary;            /* 1: binary STL/PLY, appended raw VTP (the default with opts NULL), 0: ASCII */
  const char *field;     /* name of a per-vertex field to write (PLY: scalar property + colour; VTP: the
                          * active scalars, all fields being written anyway), or NULL */
  double range_min, range_max; /* colour map range for `field`; equal values mean the map's default range
                                * (colormap_default_range: symmetric about 0 for the diverging map) */
  const char *colormap;  /* "diverging" (NULL means this) or "sequential" */
  const char *labels;    /* name of a label set to show (every label set is written to PLY and VTP anyway):
                          * VTP's active scalars, and with `colors` PLY's vertex colours; or NULL. Excludes
                          * `field` */
  int colors;            /* with labels: PLY vertex colours of the labels (colormap_labels) */
  int blm;               /* 1: write .blm whatever the extension (experiment_core.save_mesh) */
} mesh_save_options_t;

/* Loads path into a new mesh. opts may be NULL. On failure returns NULL and writes
 * "cannot load mesh 'path': problem" (see above) to err. */
mesh_t *mesh_load(const char *path, const mesh_load_options_t *opts, char err[BL_ERRLEN]);
/* Saves m to path, the format chosen by the extension. The file is written to a temporary name beside path
 * (".name.XXXXXX.ext"), flushed to disk and renamed over path, so a failure never leaves a half-written file
 * and never touches an existing one; a path that is a device, a FIFO or a folder is refused (atomic_file.h).
 * opts may be NULL. Returns 0, or -1 with a message. */
int mesh_save(const mesh_t *m, const char *path, const mesh_save_options_t *opts, char err[BL_ERRLEN]);
/* "stl", "ply", "obj", "off", "vtp", "blm" or NULL for an unknown extension (case-insensitive). */
const char *mesh_format_of(const char *path);

#ifdef __cplusplus
}
#endif
#endif
