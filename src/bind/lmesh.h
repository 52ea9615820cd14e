/* lmesh: the bonelab.mesh userdata, shared by every binding that takes or returns meshes. */
#ifndef BONELAB_LMESH_H
#define BONELAB_LMESH_H

#include <lua.h>
#include "mesh.h"

#define BL_MESH "bonelab.mesh"

/* Checks that arg is an open mesh; raises "attempt to use a closed mesh" after close. */
mesh_t *lmesh_check(lua_State *L, int arg);
mesh_t *lmesh_test(lua_State *L, int arg); /* NULL when arg is not an open mesh */
/* Pushes a new mesh object that owns m (m may be NULL: then raises "not enough memory"). */
void lmesh_push(lua_State *L, mesh_t *m);
/* The list at arg of one label per vertex of m (integers in int32_t's range) in a scratch array that it
 * pushes (bl_scratch); raises "8 labels expected (one per vertex), got 2", "label 8 is not an integer
 * (1.5)". */
int32_t *lmesh_checklabels(lua_State *L, int arg, const mesh_t *m);

int luaopen_bonelab_mesh(lua_State *L);
#endif
