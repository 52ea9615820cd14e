/* bind_util: what every binding shares (see bind_util.h). */
#include "bind_util.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

void bl_newclass(lua_State *L, const char *tname, int methods, const luaL_Reg *meta, lua_CFunction index) {
  methods = lua_absindex(L, methods);
  luaL_newmetatable(L, tname);
  luaL_setfuncs(L, meta, 0);
  lua_pushvalue(L, methods);
  if (index) lua_pushcclosure(L, index, 1);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
}

void **bl_newbox(lua_State *L, const char *tname, int nuvalue) {
  void **box = lua_newuserdatauv(L, sizeof *box, nuvalue);
  *box = NULL;
  luaL_setmetatable(L, tname);
  return box;
}

void *bl_tobox(lua_State *L, int arg, const char *tname) { return *(void **)luaL_checkudata(L, arg, tname); }

void *bl_checkbox(lua_State *L, int arg, const char *tname) {
  void *p = bl_tobox(L, arg, tname);
  if (!p) {
    const char *dot = strrchr(tname, '.');
    luaL_error(L, "attempt to use a closed %s", dot ? dot + 1 : tname);
  }
  return p;
}

void *bl_closebox(lua_State *L, int arg, const char *tname) {
  void **box = luaL_checkudata(L, arg, tname);
  void *p = *box;
  *box = NULL;
  return p;
}

void *bl_scratch(lua_State *L, size_t n, size_t size) {
  if (n == 0) n = 1;
  if (size != 0 && n > SIZE_MAX / size) luaL_error(L, "not enough memory");
  return lua_newuserdatauv(L, n * size, 0);
}

int bl_fail(lua_State *L, const char *msg) {
  lua_pushnil(L);
  lua_pushstring(L, msg);
  return 2;
}

int bl_indexof(const char *const lst[], const char *s) {
  for (int i = 0; lst[i]; i++)
    if (strcmp(lst[i], s) == 0) return i;
  return -1;
}

int bl_toname(lua_State *L, int idx, int arg, const char *const lst[], const char *what) {
  idx = lua_absindex(L, idx);
  if (lua_type(L, idx) != LUA_TSTRING)
    luaL_argerror(L, arg, lua_pushfstring(L, "%s names must be strings, got %s", what, luaL_typename(L, idx)));
  const char *name = lua_tostring(L, idx);
  int i = bl_indexof(lst, name);
  if (i < 0)
    luaL_argerror(L, arg, lua_pushfstring(L, "unknown %s '%s' (known: %s)", what, name, bl_pushjoined(L, lst, 0)));
  return i;
}

double bl_checkfinite(lua_State *L, int arg) {
  double x = luaL_checknumber(L, arg);
  if (!isfinite(x)) luaL_argerror(L, arg, lua_pushfstring(L, "finite number expected, got %f", x));
  return x;
}

void bl_tonumbers(lua_State *L, int idx, int arg, size_t n, const char *item, double *out) {
  idx = lua_absindex(L, idx);
  for (size_t i = 0; i < n; i++) {
    int isnum = 0;
    lua_geti(L, idx, (lua_Integer)i + 1);
    out[i] = lua_tonumberx(L, -1, &isnum);
    lua_pop(L, 1);
    if (!isnum) luaL_argerror(L, arg, lua_pushfstring(L, "%s %I is not a number", item, (lua_Integer)i + 1));
  }
}

void bl_topoint(lua_State *L, int idx, int arg, const char *what, lua_Integer i, double out[3]) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) {
    const char *got = luaL_typename(L, idx);
    luaL_argerror(L, arg, i ? lua_pushfstring(L, "%s %I: table of 3 numbers expected, got %s", what, i, got)
                            : lua_pushfstring(L, "%s: table of 3 numbers expected, got %s", what, got));
  }
  for (int k = 0; k < 3; k++) {
    int isnum = 0;
    lua_geti(L, idx, k + 1);
    out[k] = lua_tonumberx(L, -1, &isnum);
    lua_pop(L, 1);
    if (!isnum || !isfinite(out[k]))
      luaL_argerror(L, arg, i ? lua_pushfstring(L, "%s %I: item %d is not a finite number", what, i, k + 1)
                              : lua_pushfstring(L, "%s: item %d is not a finite number", what, k + 1));
  }
}

void bl_checkpoint(lua_State *L, int arg, double out[3]) { bl_topoint(L, arg, arg, "point", 0, out); }

void bl_topoints(lua_State *L, int idx, int arg, size_t n, const char *item, double *out) {
  idx = lua_absindex(L, idx);
  for (size_t i = 0; i < n; i++) {
    lua_geti(L, idx, (lua_Integer)i + 1);
    bl_topoint(L, -1, arg, item, (lua_Integer)i + 1, out + 3 * i);
    lua_pop(L, 1);
  }
}

/* The matrix at stack index idx, for argument arg; prefix begins every message. */
static void tomatrix4(lua_State *L, int idx, int arg, const char *prefix, double M[16]) {
  static const char expected[] = "4x4 matrix expected (4 rows of 4, or 16 numbers)";
  if (!lua_istable(L, idx))
    luaL_argerror(L, arg, lua_pushfstring(L, "%s%s, got %s", prefix, expected, luaL_typename(L, idx)));
  int nested = lua_geti(L, idx, 1) == LUA_TTABLE;
  lua_pop(L, 1);
  if (luaL_len(L, idx) != (nested ? 4 : 16)) luaL_argerror(L, arg, lua_pushfstring(L, "%s%s", prefix, expected));
  for (int i = 0; i < 16; i++) {
    int isnum = 0;
    if (nested) {
      if (lua_geti(L, idx, i / 4 + 1) != LUA_TTABLE || luaL_len(L, -1) != 4)
        luaL_argerror(L, arg, lua_pushfstring(L, "%srow %d: 4 numbers expected", prefix, i / 4 + 1));
      lua_geti(L, -1, i % 4 + 1);
      M[i] = lua_tonumberx(L, -1, &isnum);
      lua_pop(L, 2);
    } else {
      lua_geti(L, idx, i + 1);
      M[i] = lua_tonumberx(L, -1, &isnum);
      lua_pop(L, 1);
    }
    if (!isnum || !isfinite(M[i]))
      luaL_argerror(L, arg, lua_pushfstring(L, "%sentry (%d, %d) is not a finite number", prefix, i / 4 + 1,
                                            i % 4 + 1));
  }
  if (M[12] != 0 || M[13] != 0 || M[14] != 0 || M[15] != 1)
    luaL_argerror(L, arg, lua_pushfstring(L, "%slast row must be 0 0 0 1 (affine transforms only)", prefix));
}

void bl_checkmatrix4(lua_State *L, int arg, double out[16]) { tomatrix4(L, arg, arg, "", out); }

void bl_pushnumbers(lua_State *L, const double *v, size_t n) {
  lua_createtable(L, (int)n, 0);
  for (size_t i = 0; i < n; i++) {
    lua_pushnumber(L, v[i]);
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
}

void bl_pushpoint(lua_State *L, const double p[3]) {
  lua_createtable(L, 3, 0);
  for (int k = 0; k < 3; k++) {
    lua_pushnumber(L, p[k]);
    lua_rawseti(L, -2, k + 1);
  }
}

void bl_pushpoints(lua_State *L, const double *p, size_t n) {
  lua_createtable(L, (int)n, 0);
  for (size_t i = 0; i < n; i++) {
    bl_pushpoint(L, p + 3 * i);
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
}

void bl_pushmatrix4(lua_State *L, const double M[16]) {
  lua_createtable(L, 4, 0);
  for (int r = 0; r < 4; r++) {
    lua_createtable(L, 4, 0);
    for (int c = 0; c < 4; c++) {
      lua_pushnumber(L, M[4 * r + c]);
      lua_rawseti(L, -2, c + 1);
    }
    lua_rawseti(L, -2, r + 1);
  }
}

void bl_pushstrings(lua_State *L, const char *const lst[]) {
  lua_newtable(L);
  for (int i = 0; lst[i]; i++) {
    lua_pushstring(L, lst[i]);
    lua_rawseti(L, -2, i + 1);
  }
}

const char *bl_pushjoined(lua_State *L, const char *const lst[], char quote) {
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  for (int i = 0; lst[i]; i++) {
    if (i) luaL_addstring(&b, ", ");
    if (quote) luaL_addchar(&b, quote);
    luaL_addstring(&b, lst[i]);
    if (quote) luaL_addchar(&b, quote);
  }
  luaL_pushresult(&b);
  return lua_tostring(L, -1);
}

void bl_setnumber(lua_State *L, const char *name, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, name);
}

void bl_setinteger(lua_State *L, const char *name, lua_Integer v) {
  lua_pushinteger(L, v);
  lua_setfield(L, -2, name);
}

void bl_setboolean(lua_State *L, const char *name, int v) {
  lua_pushboolean(L, v);
  lua_setfield(L, -2, name);
}

void bl_setstring(lua_State *L, const char *name, const char *v) {
  lua_pushstring(L, v);
  lua_setfield(L, -2, name);
}

void bl_checkoptions(lua_State *L, int arg, const char *const known[]) {
  if (lua_isnoneornil(L, arg)) return;
  luaL_checktype(L, arg, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, arg)) {
    lua_pop(L, 1);
    bl_toname(L, -1, arg, known, "option");
  }
}

int bl_getoption(lua_State *L, int arg, const char *name) {
  if (lua_isnoneornil(L, arg)) {
    lua_pushnil(L);
    return LUA_TNIL;
  }
  luaL_checktype(L, arg, LUA_TTABLE);
  return lua_getfield(L, arg, name);
}

static int opterror(lua_State *L, int arg, const char *name, const char *expected) {
  return luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': %s expected, got %s", name, expected,
                                               luaL_typename(L, -1)));
}

double bl_optnumber(lua_State *L, int arg, const char *name, double def) {
  if (bl_getoption(L, arg, name) == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  int isnum = 0;
  double x = lua_tonumberx(L, -1, &isnum);
  if (!isnum || lua_type(L, -1) != LUA_TNUMBER) opterror(L, arg, name, "number");
  if (!isfinite(x))
    luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': finite number expected, got %f", name, x));
  lua_pop(L, 1);
  return x;
}

lua_Integer bl_optinteger(lua_State *L, int arg, const char *name, lua_Integer def) {
  if (bl_getoption(L, arg, name) == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  int isint = 0;
  lua_Integer x = lua_tointegerx(L, -1, &isint);
  if (!isint || lua_type(L, -1) != LUA_TNUMBER) opterror(L, arg, name, "integer");
  lua_pop(L, 1);
  return x;
}

int bl_optint(lua_State *L, int arg, const char *name, int def) {
  lua_Integer x = bl_optinteger(L, arg, name, def);
  if (x < INT_MIN || x > INT_MAX)
    luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': %I is out of range", name, x));
  return (int)x;
}

int bl_optboolean(lua_State *L, int arg, const char *name, int def) {
  int t = bl_getoption(L, arg, name);
  if (t == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  if (t != LUA_TBOOLEAN) opterror(L, arg, name, "boolean");
  int b = lua_toboolean(L, -1);
  lua_pop(L, 1);
  return b;
}

const char *bl_optstring(lua_State *L, int arg, const char *name, const char *def) {
  int t = bl_getoption(L, arg, name);
  if (t == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  if (t != LUA_TSTRING) opterror(L, arg, name, "string");
  const char *s = lua_tostring(L, -1);
  lua_pop(L, 1); /* still referenced by the options table, so s stays valid */
  return s;
}

int bl_optchoice(lua_State *L, int arg, const char *name, const char *def, const char *const lst[]) {
  const char *s = bl_optstring(L, arg, name, def);
  int i = bl_indexof(lst, s);
  if (i >= 0) return i;
  return luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': invalid value '%s' (expected one of %s)", name, s,
                                               bl_pushjoined(L, lst, '"')));
}

int bl_optrange(lua_State *L, int arg, const char *name, double out[2]) {
  if (bl_getoption(L, arg, name) == LUA_TNIL) {
    lua_pop(L, 1);
    return 0;
  }
  if (!lua_istable(L, -1) || luaL_len(L, -1) != 2)
    luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': {min, max} expected", name));
  for (int k = 0; k < 2; k++) {
    int isnum = 0;
    lua_geti(L, -1, k + 1);
    out[k] = lua_tonumberx(L, -1, &isnum);
    lua_pop(L, 1);
    if (!isnum || !isfinite(out[k]))
      luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': item %d is not a finite number", name, k + 1));
  }
  if (!(out[0] < out[1])) luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': min must be below max", name));
  lua_pop(L, 1);
  return 1;
}

int bl_optmatrix4(lua_State *L, int arg, const char *name, double out[16]) {
  if (bl_getoption(L, arg, name) == LUA_TNIL) {
    lua_pop(L, 1);
    return 0;
  }
  int idx = lua_gettop(L);
  tomatrix4(L, idx, arg, lua_pushfstring(L, "option '%s': ", name), out);
  lua_pop(L, 2);
  return 1;
}
