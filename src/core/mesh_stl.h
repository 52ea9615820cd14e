/* mesh_stl: binary and ASCII STL read in C, and the weld that merges STL's repeated corners.
 *
 * Why not OpenMesh's STL reader for binary files: it welds through a std::map of float points, which costs
 * a tree node per vertex and a cache miss per level of the tree: on a 1,000,000-vertex file it takes 2.2 s
 * of CPU (4.4 to 13.6 s wall on a busy 2-core machine) against 0.55 s (1.1 s) here, and 111 MB peak against
 * 85 MB (scripts/bench/load measures both). This reader streams the file in blocks and welds
 * with an open-addressing hash of vertex indices, so the mesh is built at its final size (24 bytes a vertex,
 * 12 a triangle) with only the hash (4 to 8 bytes a vertex) on top.
 *
 * Why not OpenMesh's for ASCII files: its reader does not look at its stream's state, so a coordinate it
 * cannot read ("nan", "inf", "1e999", "abc", a vertex line of two numbers) leaves the vertex's float
 * uninitialised, and the mesh loads with garbage that changes from run to run (issue 16). The reader here
 * is strict, line by line, and names the line of what it refuses: a file is one or more solids, each
 *     solid [name]
 *       facet normal <3 numbers>        (any numbers, "nan" too: the normal is not read)
 *         outer loop
 *           vertex <3 finite numbers>   (exactly three such lines: STL facets are triangles)
 *         endloop
 *       endfacet
 *     endsolid [name]
 * keywords in any case, blank lines and any indentation allowed, CRLF line ends too. Numbers are decimals
 * (decimal.h) rounded to float, as OpenMesh's reader and binary STL have them. Vertices come in the order
 * of their first occurrence, welded as they are read (the weld below), which is the order and the merging
 * OpenMesh's reader gave: the meshes of valid files are the same as before.
 *
 * Welding merges corners with bit-identical coordinates (after -0 = +0); it never moves a vertex. */
#ifndef BONELAB_MESH_STL_H
#define BONELAB_MESH_STL_H

#include <stdio.h>

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads the nfaces triangles of a binary STL file positioned just after its 84-byte header. The caller has
 * checked that the file is 84 + 50 nfaces bytes long. Returns a mesh, or NULL with a problem (no file name)
 * in err: "not enough memory", "read error", "file ended after N of M triangles". */
mesh_t *stl_read_binary(FILE *f, uint32_t nfaces, char err[BL_ERRLEN]);

/* Reads an ASCII STL file from f's position; size is the file's size (for the first allocations only).
 * Returns a mesh, or NULL with a problem (no file name) in err: "line 4: vertex coordinate is not a finite
 * number ('nan')", "line 4: a vertex needs 3 numbers, not 2 ('vertex 1 0')", "line 3: expected 'outer
 * loop', found 'outer'", "line 8: a facet of 4 vertices (STL facets are triangles)"... "line 9 holds a
 * NUL byte: not a text file", "the file ends before 'endsolid'", "the file ends inside a facet (line 5)",
 * "read error", "not enough memory". A solid without facets gives a mesh without faces. */
mesh_t *stl_read_ascii(FILE *f, size_t size, char err[BL_ERRLEN]);

/* Merges bit-identical vertices of m in place: faces are renumbered, the vertex array shrinks, first
 * occurrences keep their order. Fields and label sets are dropped if the count changes. Returns 0, or -1 (out of memory,
 * m unchanged). */
int mesh_weld(mesh_t *m);

#ifdef __cplusplus
}
#endif
#endif
