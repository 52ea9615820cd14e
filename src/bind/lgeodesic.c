/* lgeodesic: geodesic.distance(m, sources [, opts]) (see lgeodesic.h and geodesic.h). */
#include "lgeodesic.h"

#include <lauxlib.h>
#include <math.h>
#include <stdio.h>

#include "bind_util.h"
#include "lmesh.h"

static uint32_t checkindex(lua_State *L, int arg, int item, const mesh_t *m, const char *what) {
  int isint = 0;
  lua_Integer i = lua_tointegerx(L, -1, &isint);
  if (!isint) {
    if (item) luaL_argerror(L, arg, lua_pushfstring(L, "%s %d: integer expected, got %s", what, item, luaL_typename(L, -1)));
    luaL_argerror(L, arg, lua_pushfstring(L, "%s: integer or list of integers expected, got %s", what,
                                          luaL_typename(L, -1)));
  }
  if (i < 1 || (lua_Unsigned)i > m->nvertices)
    luaL_argerror(L, arg, lua_pushfstring(L, "%s %I out of range 1..%I", what, i, (lua_Integer)m->nvertices));
  return (uint32_t)(i - 1);
}

uint32_t *lgeodesic_checkvertices(lua_State *L, int idx, int arg, const mesh_t *m, const char *what, size_t *n) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) {
    lua_pushvalue(L, idx);
    uint32_t v = checkindex(L, arg, 0, m, what);
    lua_pop(L, 1);
    uint32_t *out = bl_scratch(L, 1, sizeof *out);
    *out = v;
    *n = 1;
    return out;
  }
  lua_Integer len = luaL_len(L, idx);
  if (len < 1) luaL_argerror(L, arg, lua_pushfstring(L, "%s: an empty list", what));
  uint32_t *out = bl_scratch(L, (size_t)len, sizeof *out);
  for (lua_Integer k = 1; k <= len; k++) {
    lua_geti(L, idx, k);
    out[k - 1] = checkindex(L, arg, (int)k, m, what);
    lua_pop(L, 1);
  }
  *n = (size_t)len;
  return out;
}

geodesic_method_t lgeodesic_optmethod(lua_State *L, int arg) {
  static const char *const methods[] = {"dijkstra", "fmm", "heat", NULL};
  return (geodesic_method_t)bl_optchoice(L, arg, "method", "fmm", methods);
}

/* geodesic.distance(m, sources [, {method = "fmm" | "dijkstra" | "heat", limit = d}]) -> {d1, ..., dn} */
static int l_geodesic_distance(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  lua_settop(L, 3); /* scratch goes above the options */
  static const char *const known[] = {"method", "limit", NULL};
  bl_checkoptions(L, 3, known);
  size_t n;
  uint32_t *src = lgeodesic_checkvertices(L, 2, 2, m, "source vertex", &n);
  geodesic_query_t q = {lgeodesic_optmethod(L, 3), src, n, NULL, NULL, bl_optnumber(L, 3, "limit", 0)};
  luaL_argcheck(L, q.limit >= 0, 3, "option 'limit' must not be negative");
  double *d = bl_scratch(L, m->nvertices, sizeof *d);
  char err[BL_ERRLEN];
  /* nothing raises between new and free: g cannot leak */
  geodesic_t *g = geodesic_new(m, err);
  int status = g ? geodesic_march(g, &q, d, NULL, err) : -1;
  geodesic_free(g);
  if (status != 0) return luaL_error(L, "%s", err);
  bl_pushnumbers(L, d, m->nvertices);
  return 1;
}

static const luaL_Reg functions[] = {
  {"distance", l_geodesic_distance},
  {NULL, NULL},
};

int luaopen_bonelab_geodesic(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
