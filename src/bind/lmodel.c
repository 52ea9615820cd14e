/* lmodel: the bonelab.model_core C module, what model.lua needs fast: content hashes of meshes and strings
 * (src/core/content_hash.h) for its cache. */
#include <lauxlib.h>
#include <lua.h>

#include "content_hash.h"
#include "lmesh.h"
#include "lmodel.h"

/* hash(mesh | string) -> 32 hexadecimal digits */
static int l_hash(lua_State *L) {
  char out[33];
  if (lua_type(L, 1) == LUA_TSTRING) {
    size_t n;
    const char *s = lua_tolstring(L, 1, &n);
    content_hash_t h;
    content_hash_init(&h);
    content_hash_bytes(&h, s, n);
    content_hash_hex(&h, out);
  } else {
    mesh_t *m = lmesh_test(L, 1);
    if (!m) return luaL_typeerror(L, 1, "mesh or string");
    content_hash_mesh(m, out);
  }
  lua_pushstring(L, out);
  return 1;
}

static const luaL_Reg functions[] = {
  {"hash", l_hash},
  {NULL, NULL},
};

int luaopen_bonelab_model_core(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
