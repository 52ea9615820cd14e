/* lmodel: the bonelab.model_core C module, what model.lua needs fast: content keys of meshes and strings for
 * its cache, the same SHA-256 (src/core/sha256.h) that keys the experiment's results; a mesh's key is
 * mesh_hash's, as the experiment's hash_mesh. */
#include <lauxlib.h>
#include <lua.h>

#include "lmesh.h"
#include "lmodel.h"
#include "mesh_hash.h"
#include "sha256.h"

/* hash(mesh | string) -> 64 hexadecimal digits */
static int l_model_hash(lua_State *L) {
  char out[65];
  if (lua_type(L, 1) == LUA_TSTRING) {
    size_t n;
    const char *s = lua_tolstring(L, 1, &n);
    sha256_t h;
    sha256_init(&h);
    sha256_update(&h, s, n);
    sha256_hex(&h, out);
  } else {
    if (!luaL_testudata(L, 1, BL_MESH)) return luaL_typeerror(L, 1, "mesh or string");
    mesh_hash(lmesh_check(L, 1), out); /* a closed mesh: "attempt to use a closed mesh" */
  }
  lua_pushstring(L, out);
  return 1;
}

static const luaL_Reg functions[] = {
  {"hash", l_model_hash},
  {NULL, NULL},
};

int luaopen_bonelab_model_core(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
