/* lsynth: the bonelab.synth C module: long-bone generator, its measurement, scan defects and the
 * reproducible random generator (bonelab.rng) that the Lua population code draws from. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <string.h>

#include "lsynth.h"

#include "bind_util.h"
#include "lmesh.h"
#include "measure_long_bone.h"
#include "rng.h"
#include "synth_long_bone.h"
#include "synth_scan.h"

#define BL_RNG "bonelab.rng"

/* Reads params (a table by parameter name) into P; unknown names and non-numbers raise. Missing parameters
 * keep the value already in P. */
static void check_params(lua_State *L, int arg, double P[LONG_BONE_NPARAMS]) {
  luaL_checktype(L, arg, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, arg)) {
    int k = bl_toname(L, -2, arg, long_bone_param_names, "parameter");
    const char *name = long_bone_param_names[k];
    if (lua_type(L, -1) != LUA_TNUMBER)
      luaL_argerror(L, arg, lua_pushfstring(L, "parameter '%s': number expected, got %s", name,
                                            luaL_typename(L, -1)));
    P[k] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
}

static int optstyle(lua_State *L, int arg) {
  return bl_optchoice(L, arg, "style", "metatarsus", synth_style_names);
}

static void push_params(lua_State *L, const double P[LONG_BONE_NPARAMS]) {
  lua_createtable(L, 0, LONG_BONE_NPARAMS);
  for (int k = 0; k < LONG_BONE_NPARAMS; k++) {
    lua_pushnumber(L, P[k]);
    lua_setfield(L, -2, long_bone_param_names[k]);
  }
}

/* The length in params, or the style's typical length: the other defaults are scaled to it. */
static double given_length(lua_State *L, int arg, synth_style_t style) {
  double len = style == SYNTH_STYLE_FEMUR ? 200 : 80;
  if (lua_getfield(L, arg, "length") == LUA_TNUMBER) len = lua_tonumber(L, -1);
  lua_pop(L, 1);
  return isfinite(len) && len > 0 ? len : 1; /* an invalid length is reported by the validation */
}

static int l_synth_long_bone(lua_State *L) {
  static const char *const known[] = {"vertices", "style", "variation", "seed", NULL};
  luaL_checktype(L, 1, LUA_TTABLE);
  bl_checkoptions(L, 2, known);
  synth_options_t o;
  synth_options_defaults(&o);
  o.style = (synth_style_t)optstyle(L, 2);
  lua_Integer n = bl_optinteger(L, 2, "vertices", (lua_Integer)o.vertices);
  if (n < 500 || n > 4000000)
    luaL_argerror(L, 2, lua_pushfstring(L, "option 'vertices' must be between 500 and 4000000 (got %I)", n));
  o.vertices = (size_t)n;
  o.variation = bl_optnumber(L, 2, "variation", 0);
  o.seed = (uint64_t)bl_optinteger(L, 2, "seed", 1);
  double P[LONG_BONE_NPARAMS];
  synth_long_bone_defaults(o.style, given_length(L, 1, o.style), P);
  check_params(L, 1, P);
  char err[BL_ERRLEN];
  if (synth_long_bone_validate(P, &o, err) != 0) luaL_argerror(L, 1, err);
  mesh_t *m = synth_long_bone(P, &o, err);
  if (!m) return luaL_error(L, "%s", err);
  lmesh_push(L, m);
  return 1;
}

static int l_synth_defaults(lua_State *L) {
  int style = luaL_checkoption(L, 1, "metatarsus", synth_style_names);
  double len = luaL_optnumber(L, 2, style == SYNTH_STYLE_FEMUR ? 200 : 80);
  luaL_argcheck(L, isfinite(len) && len > 0, 2, "length must be a positive number");
  double P[LONG_BONE_NPARAMS];
  synth_long_bone_defaults((synth_style_t)style, len, P);
  push_params(L, P);
  return 1;
}

static int l_synth_measure(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  long_bone_measurement_t ms;
  char err[BL_ERRLEN];
  if (measure_long_bone_as_is(m, &ms, err) != 0) return bl_fail(L, err);
  push_params(L, ms.params);
  return 1;
}

static int l_synth_noise(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  double sigma = bl_checkfinite(L, 2);
  luaL_argcheck(L, sigma >= 0, 2, "noise sigma must not be negative");
  lua_Integer seed = luaL_optinteger(L, 3, 1);
  char err[BL_ERRLEN];
  if (synth_add_noise(m, sigma, (uint64_t)seed, err) != 0) return luaL_error(L, "%s", err);
  lua_settop(L, 1);
  return 1;
}

static int l_synth_holes(lua_State *L) {
  static const char *const known[] = {"count", "radius", "seed", NULL};
  mesh_t *m = lmesh_check(L, 1);
  bl_checkoptions(L, 2, known);
  lua_Integer count = bl_optinteger(L, 2, "count", 3);
  double radius = bl_optnumber(L, 2, "radius", 1);
  lua_Integer seed = bl_optinteger(L, 2, "seed", 1);
  if (count < 0 || count > 10000)
    luaL_argerror(L, 2, lua_pushfstring(L, "option 'count' must be between 0 and 10000 (got %I)", count));
  if (!(radius > 0)) luaL_argerror(L, 2, lua_pushfstring(L, "option 'radius' must be positive (got %f)", radius));
  char err[BL_ERRLEN];
  mesh_t *h = synth_punch_holes(m, (int)count, radius, (uint64_t)seed, err);
  if (!h) return luaL_error(L, "%s", err);
  lmesh_push(L, h);
  return 1;
}

/* ---- bonelab.rng ---- */

static rng_t *check_rng(lua_State *L) { return luaL_checkudata(L, 1, BL_RNG); }

static int l_rng_new(lua_State *L) {
  lua_Integer seed = luaL_optinteger(L, 1, 1);
  rng_t *r = lua_newuserdatauv(L, sizeof *r, 0);
  rng_seed(r, (uint64_t)seed);
  luaL_setmetatable(L, BL_RNG);
  return 1;
}

/* r:uniform() in [0, 1), r:uniform(a, b) in [a, b) */
static int l_rng_uniform(lua_State *L) {
  rng_t *r = check_rng(L);
  double u = rng_uniform(r);
  if (lua_gettop(L) >= 2) {
    double a = bl_checkfinite(L, 2), b = bl_checkfinite(L, 3);
    luaL_argcheck(L, a <= b, 2, "empty interval");
    /* a wider interval would make every draw infinite */
    luaL_argcheck(L, isfinite(b - a), 3, "interval too wide (b - a is not finite)");
    u = a + (b - a) * u;
  }
  lua_pushnumber(L, u);
  return 1;
}

/* r:normal([mean [, sd]]): both finite, sd >= 0 (a NaN would make every later draw of the caller NaN) */
static int l_rng_normal(lua_State *L) {
  rng_t *r = check_rng(L);
  double mean = lua_isnoneornil(L, 2) ? 0 : bl_checkfinite(L, 2);
  double sd = lua_isnoneornil(L, 3) ? 1 : bl_checkfinite(L, 3);
  luaL_argcheck(L, sd >= 0, 3, "standard deviation must not be negative");
  lua_pushnumber(L, mean + sd * rng_normal(r));
  return 1;
}

/* r:integer(n) in [1, n], r:integer(a, b) in [a, b] */
static int l_rng_integer(lua_State *L) {
  rng_t *r = check_rng(L);
  lua_Integer a = 1, b = luaL_checkinteger(L, 2);
  if (!lua_isnoneornil(L, 3)) a = b, b = luaL_checkinteger(L, 3);
  luaL_argcheck(L, a <= b, 2, "empty interval");
  /* in unsigned arithmetic: b - a overflows a lua_Integer when the interval spans more than half its range */
  uint64_t span = (uint64_t)b - (uint64_t)a;
  uint64_t k = span == UINT64_MAX ? rng_next(r) : rng_below(r, span + 1);
  lua_pushinteger(L, (lua_Integer)((uint64_t)a + k));
  return 1;
}

/* r:seed() -> a fresh 53-bit integer seed, for handing a stream to a sub-computation */
static int l_rng_seed(lua_State *L) {
  rng_t *r = check_rng(L);
  lua_pushinteger(L, (lua_Integer)(rng_next(r) >> 11));
  return 1;
}

static int l_rng_tostring(lua_State *L) {
  check_rng(L);
  lua_pushliteral(L, "rng (xoshiro256**)");
  return 1;
}

static const luaL_Reg rng_methods[] = {
  {"uniform", l_rng_uniform}, {"normal", l_rng_normal}, {"integer", l_rng_integer},
  {"seed", l_rng_seed},       {NULL, NULL},
};

static const luaL_Reg rng_metamethods[] = {
  {"__tostring", l_rng_tostring},
  {NULL, NULL},
};

static const luaL_Reg synth_functions[] = {
  {"long_bone", l_synth_long_bone}, {"defaults", l_synth_defaults}, {"measure", l_synth_measure},
  {"noise", l_synth_noise},         {"holes", l_synth_holes},       {"rng", l_rng_new},
  {NULL, NULL},
};

int luaopen_bonelab_synth_core(lua_State *L) {
  luaL_newlib(L, rng_methods);
  bl_newclass(L, BL_RNG, -1, rng_metamethods, NULL);
  lua_pop(L, 1);
  luaL_newlib(L, synth_functions);
  bl_pushstrings(L, long_bone_param_names);
  lua_setfield(L, -2, "param_names");
  return 1;
}
