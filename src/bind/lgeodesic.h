/* lgeodesic: the bonelab.geodesic module (geodesic distances on a mesh), and the reading of vertex lists
 * that the segmentation shares. */
#ifndef BONELAB_LGEODESIC_H
#define BONELAB_LGEODESIC_H

#include <lua.h>
#include <stdint.h>

#include "geodesic.h"
#include "mesh.h"

/* Reads a vertex index (1-based integer) or a non-empty list of them at idx into a new Lua-owned array of
 * 0-based indices, left on the stack; *n receives the count. Errors are about argument errarg and name the
 * value by `what`: "bad argument #2 to 'distance' (source vertex 12 out of range 1..10)". */
uint32_t *lgeodesic_checkvertices(lua_State *L, int idx, int errarg, const mesh_t *m, const char *what, size_t *n);
/* The option `method` of the table at arg: "fmm" (the default), "dijkstra" or "heat". */
geodesic_method_t lgeodesic_optmethod(lua_State *L, int arg);

int luaopen_bonelab_geodesic(lua_State *L);
#endif
