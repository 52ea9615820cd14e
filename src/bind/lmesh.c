/* lmesh: being written */
#include "lmesh.h"
#include <lauxlib.h>
mesh_t *lmesh_check(lua_State *L, int arg) { mesh_t **p = luaL_checkudata(L, arg, BL_MESH); return *p; }
void lmesh_push(lua_State *L, mesh_t *m) { mesh_t **p = lua_newuserdatauv(L, sizeof *p, 1); *p = m; luaL_setmetatable(L, BL_MESH); }
int luaopen_bonelab_mesh(lua_State *L) { lua_newtable(L); return 1; }
