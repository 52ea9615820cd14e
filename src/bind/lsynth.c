/* lsynth: the bonelab.synth C module: the long-bone and human-femur generators, the long bone's
 * measurement, scan defects and the reproducible random generator (bonelab.rng) that the Lua population
 * code draws from. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lsynth.h"

#include "bind_util.h"
#include "lmesh.h"
#include "measure_long_bone.h"
#include "rng.h"
#include "synth_femur.h"
#include "synth_long_bone.h"
#include "synth_scan.h"

#define BL_RNG "bonelab.rng"

/* Reads params (a table by parameter name, of the NULL-terminated names) into P; unknown names and
 * non-numbers raise. Missing parameters keep the value already in P. */
static void check_params(lua_State *L, int arg, const char *const names[], double *P) {
  luaL_checktype(L, arg, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, arg)) {
    int k = bl_toname(L, -2, arg, names, "parameter");
    if (lua_type(L, -1) != LUA_TNUMBER)
      luaL_argerror(L, arg, lua_pushfstring(L, "parameter '%s': number expected, got %s", names[k],
                                            luaL_typename(L, -1)));
    P[k] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
}

static int optstyle(lua_State *L, int arg) {
  return bl_optchoice(L, arg, "style", "metatarsus", synth_style_names);
}

static void push_params(lua_State *L, const char *const names[], const double *P) {
  lua_newtable(L);
  for (int k = 0; names[k]; k++) bl_setnumber(L, names[k], P[k]);
}

/* The length in params, or the typical length def: the other defaults are scaled to it. */
static double given_length(lua_State *L, int arg, double def) {
  double len = def;
  if (lua_getfield(L, arg, "length") == LUA_TNUMBER) len = lua_tonumber(L, -1);
  lua_pop(L, 1);
  return isfinite(len) && len > 0 ? len : 1; /* an invalid length is reported by the validation */
}

/* The options vertices (lo to hi), variation and seed of a generator, the others checked against known. */
static void check_make_options(lua_State *L, int arg, const char *const known[], lua_Integer lo, lua_Integer hi,
                               size_t *vertices, double *variation, uint64_t *seed) {
  bl_checkoptions(L, arg, known);
  lua_Integer n = bl_optinteger(L, arg, "vertices", (lua_Integer)*vertices);
  if (n < lo || n > hi)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'vertices' must be between %I and %I (got %I)", lo, hi, n));
  *vertices = (size_t)n;
  *variation = bl_optnumber(L, arg, "variation", 0);
  *seed = (uint64_t)bl_optinteger(L, arg, "seed", 1);
}

/* The long bone of params at arg and options at arg + 1; style is the preset's, or -1 for the option's. */
static int make_long_bone(lua_State *L, int arg, int style) {
  static const char *const known[] = {"style", "vertices", "variation", "seed", NULL}; /* + 1: no style */
  luaL_checktype(L, arg, LUA_TTABLE);
  synth_options_t o;
  synth_options_defaults(&o);
  check_make_options(L, arg + 1, style < 0 ? known : known + 1, 500, 4000000, &o.vertices, &o.variation, &o.seed);
  o.style = (synth_style_t)(style < 0 ? optstyle(L, arg + 1) : style);
  double P[LONG_BONE_NPARAMS];
  synth_long_bone_defaults(o.style, given_length(L, arg, o.style == SYNTH_STYLE_FEMUR ? 200 : 80), P);
  check_params(L, arg, long_bone_param_names, P);
  char err[BL_ERRLEN];
  if (synth_long_bone_validate(P, &o, err) != 0) luaL_argerror(L, arg, err);
  mesh_t *m = synth_long_bone(P, &o, err);
  if (!m) return luaL_error(L, "%s", err);
  lmesh_push(L, m);
  return 1;
}

static int make_femur(lua_State *L, int arg);

/* The bones of synth.lua's presets, for synth.long_bone(preset, params [, opts]): a long-bone style, or
 * SYNTH_NSTYLES for the human femur. */
static const char *const bone_names[] = {"chicken-metatarsus", "human-femur", "pig-femur", NULL};
static const int bone_styles[] = {SYNTH_STYLE_METATARSUS, SYNTH_NSTYLES, SYNTH_STYLE_FEMUR};

/* synth_core.long_bone(params [, opts]) or (preset, params [, opts]) */
static int l_synth_long_bone(lua_State *L) {
  if (lua_type(L, 1) != LUA_TSTRING) return make_long_bone(L, 1, -1);
  int k = bl_indexof(bone_names, lua_tostring(L, 1));
  if (k < 0) {
    bl_pushjoined(L, bone_names, 0);
    luaL_argerror(L, 1, lua_pushfstring(L, "unknown preset '%s' (known: %s)", lua_tostring(L, 1), lua_tostring(L, -1)));
  }
  if (lua_isnoneornil(L, 2)) {
    lua_settop(L, 3);
    lua_newtable(L);
    lua_replace(L, 2);
  }
  return bone_styles[k] == SYNTH_NSTYLES ? make_femur(L, 2) : make_long_bone(L, 2, bone_styles[k]);
}

static int l_synth_defaults(lua_State *L) {
  int style = luaL_checkoption(L, 1, "metatarsus", synth_style_names);
  double len = luaL_optnumber(L, 2, style == SYNTH_STYLE_FEMUR ? 200 : 80);
  luaL_argcheck(L, isfinite(len) && len > 0, 2, "length must be a positive number");
  double P[LONG_BONE_NPARAMS];
  synth_long_bone_defaults((synth_style_t)style, len, P);
  push_params(L, long_bone_param_names, P);
  return 1;
}

static int l_synth_measure(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  long_bone_measurement_t ms;
  char err[BL_ERRLEN];
  if (measure_long_bone_as_is(m, &ms, err) != 0) return bl_fail(L, err);
  push_params(L, long_bone_param_names, ms.params);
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

/* ---- the human femur (synth_femur.h) ---- */

/* The femur of params at arg and options at arg + 1 -> m (with its label set "regions"), labels (a list of
 * #m region values, 1 head ... 7 lateral_condyle), landmarks {name = vertex index}. */
static int make_femur(lua_State *L, int arg) {
  static const char *const known[] = {"vertices", "variation", "seed", NULL};
  luaL_checktype(L, arg, LUA_TTABLE);
  synth_femur_options_t o;
  synth_femur_options_defaults(&o);
  check_make_options(L, arg + 1, known, 2000, 1000000, &o.vertices, &o.variation, &o.seed);
  double P[FEMUR_NPARAMS];
  synth_femur_defaults(given_length(L, arg, 440), P);
  check_params(L, arg, femur_param_names, P);
  char err[BL_ERRLEN];
  if (synth_femur_validate(P, &o, err) != 0) luaL_argerror(L, strncmp(err, "option", 6) == 0 ? arg + 1 : arg, err);
  synth_femur_t f;
  if (synth_femur(P, &o, &f, err) != 0) return luaL_error(L, "%s", err);
  size_t nv = f.mesh->nvertices;
  int32_t *labels = bl_scratch(L, nv, sizeof *labels); /* Lua's, so that nothing leaks on a raise */
  memcpy(labels, f.labels, nv * sizeof *labels);
  free(f.labels);
  lmesh_push(L, f.mesh);
  lua_createtable(L, (int)nv, 0);
  for (size_t i = 0; i < nv; i++) {
    lua_pushinteger(L, labels[i]);
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
  lua_createtable(L, 0, FEMUR_NLANDMARKS);
  for (int k = 0; k < FEMUR_NLANDMARKS; k++) bl_setinteger(L, femur_landmark_names[k], (lua_Integer)f.landmarks[k] + 1);
  return 3;
}

/* synth_core.femur(params [, {vertices =, variation =, seed =}]) -> m, labels, landmarks */
static int l_synth_femur(lua_State *L) { return make_femur(L, 1); }

static int l_synth_femur_defaults(lua_State *L) {
  double len = luaL_optnumber(L, 1, 440), P[FEMUR_NPARAMS];
  luaL_argcheck(L, isfinite(len) && len > 0, 1, "length must be a positive number");
  synth_femur_defaults(len, P);
  push_params(L, femur_param_names, P);
  return 1;
}

/* The femur's names and ranges, as fields of the module table on top of the stack. */
static void set_femur_fields(lua_State *L) {
  bl_pushstrings(L, femur_param_names);
  lua_setfield(L, -2, "femur_names");
  bl_pushstrings(L, femur_region_names + 1); /* by value: 1 is the head */
  lua_setfield(L, -2, "femur_regions");
  bl_pushstrings(L, femur_landmark_names);
  lua_setfield(L, -2, "femur_landmarks");
  lua_newtable(L);
  for (int k = 0; k < FEMUR_NPARAMS; k++) {
    double range[2];
    synth_femur_range(k, &range[0], &range[1]);
    bl_pushnumbers(L, range, 2);
    lua_setfield(L, -2, femur_param_names[k]);
  }
  lua_setfield(L, -2, "femur_ranges");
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
  {"femur", l_synth_femur},         {"femur_defaults", l_synth_femur_defaults},
  {NULL, NULL},
};

int luaopen_bonelab_synth_core(lua_State *L) {
  luaL_newlib(L, rng_methods);
  bl_newclass(L, BL_RNG, -1, rng_metamethods, NULL);
  lua_pop(L, 1);
  luaL_newlib(L, synth_functions);
  bl_pushstrings(L, long_bone_param_names);
  lua_setfield(L, -2, "param_names");
  set_femur_fields(L);
  return 1;
}
