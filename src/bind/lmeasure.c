/* lmeasure: the bonelab.measure_core C module: long-bone parameters of a mesh in a bone frame
 * (src/core/measure_long_bone.h, with the checks of measure.h) and the human femur's parameters of a
 * labelled mesh (measure_femur.h). measure.params is Lua (measure.lua). */
#include <lauxlib.h>
#include <lua.h>
#include <string.h>

#include "bind_util.h"
#include "lmesh.h"
#include "lmeasure.h"
#include "measure.h"
#include "measure_femur.h"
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

/* ---- the human femur (measure_femur.h) ---- */

/* The labels of measure.femur: a list of #m region values at arg, or the name of a label set of m (default
 * "regions"). NULL, with the message pushed, when m has no such set. */
static const int32_t *check_femur_labels(lua_State *L, int arg, const mesh_t *m) {
  if (lua_isnoneornil(L, arg) || lua_type(L, arg) == LUA_TSTRING) {
    const char *name = luaL_optstring(L, arg, FEMUR_LABELS);
    const mesh_labels_t *set = mesh_get_labels(m, name);
    if (!set) lua_pushfstring(L, "the mesh has no label set '%s' (give the labels, or set them with m:set_labels)", name);
    return set ? set->values : NULL;
  }
  return lmesh_checklabels(L, arg, m);
}

void lmeasure_pushfemurparams(lua_State *L, const double params[FEMUR_NPARAMS]) {
  lua_createtable(L, 0, FEMUR_NPARAMS);
  for (int k = 0; k < FEMUR_NPARAMS; k++) bl_setnumber(L, femur_param_names[k], params[k]);
}

void lmeasure_pushlandmarks(lua_State *L, const uint32_t lm[FEMUR_NLANDMARKS]) {
  lua_createtable(L, 0, FEMUR_NLANDMARKS);
  for (int k = 0; k < FEMUR_NLANDMARKS; k++)
    if (lm[k] != FEMUR_NO_LANDMARK) bl_setinteger(L, femur_landmark_names[k], (lua_Integer)lm[k] + 1);
}

/* measure.femur(m [, labels]) -> params, {frame =, landmarks =, head_centre =, neck_base =, shaft_centre =,
 * shaft_axis =, condylar_axis =} | nil, message. labels: a list of #m region values (0 to 7), or the name of
 * a label set of m (default "regions"). */
static int l_measure_femur(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  const int32_t *labels = check_femur_labels(L, 2, m);
  if (!labels) return bl_fail(L, lua_tostring(L, -1));
  femur_measurement_t ms;
  uint32_t lm[FEMUR_NLANDMARKS];
  char err[BL_ERRLEN];
  if (measure_femur(m, labels, &ms, err) != 0 || measure_femur_landmarks(m, labels, &ms, lm, err) != 0)
    return bl_fail(L, err);
  lmeasure_pushfemurparams(L, ms.params);
  lua_createtable(L, 0, 7);
  bl_pushmatrix4(L, ms.frame);
  lua_setfield(L, -2, "frame");
  lmeasure_pushlandmarks(L, lm);
  lua_setfield(L, -2, "landmarks");
  static const char *const points[] = {"head_centre", "neck_base", "shaft_centre", "shaft_axis", "condylar_axis"};
  const double *values[] = {ms.head_centre, ms.neck_base, ms.shaft_centre, ms.shaft_axis, ms.condylar_axis};
  for (int k = 0; k < 5; k++) {
    bl_pushpoint(L, values[k]);
    lua_setfield(L, -2, points[k]);
  }
  return 2;
}

static const luaL_Reg functions[] = {
  {"long_bone", l_measure_long_bone},
  {"check", l_measure_check},
  {"femur", l_measure_femur},
  {NULL, NULL},
};

int luaopen_bonelab_measure_core(lua_State *L) {
  luaL_newlib(L, functions);
  bl_pushstrings(L, long_bone_param_names);
  lua_setfield(L, -2, "names");
  return 1;
}
