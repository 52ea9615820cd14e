/* meshio: extern "C" wrapper of OpenMesh's file readers and writers.
 *
 * Flat arrays in, flat arrays out: no OpenMesh type and no C++ exception crosses this header. The reader
 * keeps every face the file has (also non-manifold ones, which OpenMesh's own mesh would drop), triangulating
 * polygons as a fan. Arrays returned are allocated with malloc; the caller frees them. */
#ifndef BONELAB_SHIM_MESHIO_H
#define BONELAB_SHIM_MESHIO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct meshio_data {
  size_t nvertices, nfaces;
  double *vertices;   /* nvertices by 3 */
  uint32_t *faces;    /* nfaces by 3; an index may be out of range if the file says so: the caller checks */
} meshio_data_t;

/* Reads `path` (format by extension: stl, ply, obj, off). Returns 0, or -1 with a message (without the file
 * name, which the caller adds) in err. On failure *out is left empty. */
int meshio_read(const char *path, meshio_data_t *out, char *err, size_t errlen);

typedef struct meshio_write_options {
  int binary;                 /* STL and PLY: binary (1) or ASCII (0) */
  const char *field_name;     /* PLY: a per-vertex scalar property of this name, or NULL */
  const double *field;        /* nvertices values for field_name */
  const unsigned char *colors;/* PLY: nvertices by 3 RGB vertex colours, or NULL */
  size_t nlabels;             /* PLY: int vertex properties, after the field */
  const char *const *label_names; /* nlabels property names */
  const int32_t *const *labels;   /* nlabels arrays of nvertices values */
  const char *comments;       /* PLY: header lines ("comment ...\n") put after the format line, or NULL */
} meshio_write_options_t;

/* Writes the mesh to `path` (format by extension). Returns 0, or -1 with a message. */
int meshio_write(const char *path, const meshio_data_t *mesh, const meshio_write_options_t *opts, char *err,
                 size_t errlen);
void meshio_data_free(meshio_data_t *d);

#ifdef __cplusplus
}
#endif
#endif
