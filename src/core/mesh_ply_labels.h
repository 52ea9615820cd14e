/* mesh_ply_labels: a mesh's label sets in PLY files, which OpenMesh neither reads nor writes.
 *
 * A label set is a vertex property of type int named after the set, after the coordinates (and colours,
 * and a field): "property int regions". The names of its values go in a header comment of bonelab's own,
 * one line per set that has names:
 *   comment bonelab labels regions 1 head 2 neck
 * the set's name, then pairs of a value and its name; in a name, each byte that would end a word or the
 * line (a space, a control byte, DEL) and '%' itself are written %XX (two upper-case hex digits), so
 * "left head" is left%20head.
 *
 * Reading takes every scalar integer vertex property (char, uchar, short, ushort, int, uint, as
 * mesh_precheck collected them) as a label set, except those OpenMesh reads itself (x y z nx ny nz u v s t
 * red green blue alpha diffuse_red diffuse_green diffuse_blue) and those that cannot be one: a uint
 * property with a value above 2147483647, a name that is not one word. A bonelab labels comment naming a set the file does
 * not have is ignored; one that does not parse fails the load. */
#ifndef BONELAB_MESH_PLY_LABELS_H
#define BONELAB_MESH_PLY_LABELS_H

#include "mesh.h"
#include "mesh_precheck.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Whether m's label sets can be written as PLY properties beside the field named `field` (or NULL): none
 * may have a name that OpenMesh reads (above) or the field's. Returns 0, or -1 with a problem. */
int ply_labels_check(const mesh_t *m, const char *field, char problem[BL_ERRLEN]);

/* The header comment lines ("comment bonelab labels ...\n") of m's named label sets, "" when there are
 * none; malloc'ed, the caller frees. NULL with a problem when out of memory or when the lines would not
 * fit in the part of a header that mesh_load reads (60000 bytes). */
char *ply_labels_comments(const mesh_t *m, char problem[BL_ERRLEN]);

/* Gives m (just read from a PLY file) the label sets of x, with the names of x's bonelab comments.
 * Returns 0, or -1 with a problem (a comment that does not parse, out of memory). */
int ply_labels_apply(mesh_t *m, const ply_extras_t *x, char problem[BL_ERRLEN]);

#ifdef __cplusplus
}
#endif
#endif
