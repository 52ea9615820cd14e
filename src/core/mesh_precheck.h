/* mesh_precheck: what a mesh file must look like before OpenMesh's parser may see it.
 *
 * OpenMesh's readers trust their input: a count in a header is looped over (and allocated) even after the
 * stream has failed, a list count of 4 billion is a resize of 4 billion, a PLY header line they do not
 * understand puts them in an endless loop, a file cut short comes back as faces of zeros. tests/fuzz found
 * these. So each format is checked here first, cheaply (one pass, no mesh built), and OpenMesh only sees
 * files whose every element is where the header says and whose every count fits in the file:
 *   STL  binary or ASCII by size (binary when exactly 84 + 50 n bytes), truncation by size
 *   PLY  the whole header (keywords, types, counts), then the body: ASCII line by line (each element one line,
 *        as many numbers as its properties say, each a decimal (decimal.h) in the range of the type OpenMesh
 *        reads it as: a float for coordinates, normals and texture coordinates, whatever the header says), binary
 *        byte by byte (list counts against the bytes left), from the offset where OpenMesh will start;
 *        on the way it keeps the integer vertex properties and the comments (label sets, mesh_ply_labels.h)
 *   OFF  the header, then ASCII bodies line by line (3 floats a vertex, k and k integers a face); binary
 *        OFF is refused
 *   OBJ  every "v" line has 3 floats, every face corner a vertex number, an "mtllib" names a regular file
 * Each function returns 0, or -1 with a problem (no file name; mesh_io adds it) in problem[BL_ERRLEN].
 * head is the file's first nhead bytes, NUL-terminated; size is the file's size; f is the open file (its
 * position is changed). */
#ifndef BONELAB_MESH_PRECHECK_H
#define BONELAB_MESH_PRECHECK_H

#include <stdint.h>
#include <stdio.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* *binary = 1 and *ntri = the triangle count for a binary file, *binary = 0 for ASCII */
int precheck_stl(const char *head, size_t nhead, size_t size, int *binary, uint32_t *ntri, char *problem);
/* What precheck_ply finds on the way that OpenMesh does not read: the scalar integer properties (char,
 * uchar, short, ushort, int, uint) of the vertex element with their values, and the header's comments. */
typedef struct ply_int_property {
  char *name;       /* owned */
  int32_t *values;  /* nvertices, owned; meaningless when !fits */
  int fits;         /* 0 when a uint value is above INT32_MAX */
} ply_int_property_t;

typedef struct ply_extras {
  size_t nvertices;          /* the vertex element's count */
  size_t nints;
  ply_int_property_t *ints;  /* in the header's order */
  size_t ncomments;
  char **comments;           /* each comment line's text after "comment ", without its line end */
} ply_extras_t;

/* x (or NULL: nothing collected) is filled on success and left empty on failure. */
int precheck_ply(FILE *f, const char *head, size_t nhead, size_t size, ply_extras_t *x, char *problem);
void ply_extras_free(ply_extras_t *x); /* and leaves x empty; NULL does nothing */
int precheck_off(FILE *f, const char *head, size_t size, char *problem);
/* path: the OBJ's own path, for its material libraries */
int precheck_obj(FILE *f, const char *path, char *problem);

#ifdef __cplusplus
}
#endif
#endif
