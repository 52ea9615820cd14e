/* lmeasure: the bonelab.measure_core C module: long-bone parameters of a mesh in a bone frame
 * (src/core/measure_long_bone.h, with the checks of measure.h). measure.params is Lua (measure.lua). */
#include <lauxlib.h>
#include <lua.h>
#include <string.h>

#include "bind_util.h"
#include "lmesh.h"
#include "lmeasure.h"
#include "measure.h"
#include "measure_long_bone.h"

/* Reads the names argument (nil: all; a string; a list of strings) into want[]. */
static void check_names(lua_State *L, int arg, int want[LONG_BONE_NPARAMS]) {
  if (lua_isnoneornil(L, arg)) {
    for (int k = 0; k < LONG_BONE_NPARAMS; k++) want[k] = 1;
    return;
  }
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) want[k] = 0;
  int single = lua_type(L, arg) == LUA_TSTRING;
  if (!single) luaL_checktype(L, arg, LUA_TTABLE);
  lua_Integer n = single ? 1 : (lua_Integer)luaL_len(L, arg);
  for (lua_Integer i = 1; i <= n; i++) {
    if (single) lua_pushvalue(L, arg);
    else lua_geti(L, arg, i);
    want[bl_toname(L, -1, arg, long_bone_param_names, "parameter")] = 1;
    lua_pop(L, 1);
  }
}

/* measure.long_bone(m [, names]) -> table by name */
static int l_measure_long_bone(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  int want[LONG_BONE_NPARAMS];
  check_names(L, 2, want);
  double P[LONG_BONE_NPARAMS];
  char err[BL_ERRLEN];
  if (measure_long_bone(m, P, err) != 0) return luaL_error(L, "measure.long_bone: %s", err);
  lua_createtable(L, 0, LONG_BONE_NPARAMS);
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
    if (!want[k]) continue;
    lua_pushnumber(L, P[k]);
    lua_setfield(L, -2, long_bone_param_names[k]);
  }
  return 1;
}

/* measure_core.check(m) -> true | nil, why */
static int l_measure_check(lua_State *L) {
  char err[BL_ERRLEN];
  if (measure_check_bone_frame(lmesh_check(L, 1), err) != 0) return bl_fail(L, err);
  lua_pushboolean(L, 1);
  return 1;
}

static const luaL_Reg functions[] = {
  {"long_bone", l_measure_long_bone},
  {"check", l_measure_check},
  {NULL, NULL},
};

int luaopen_bonelab_measure_core(lua_State *L) {
  luaL_newlib(L, functions);
  bl_pushstrings(L, long_bone_param_names);
  lua_setfield(L, -2, "names");
  return 1;
}
