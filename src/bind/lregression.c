/* lregression: the bonelab.regression userdata, a map from k named parameters to d outputs fitted by
 * src/core/regression.h. User values: 1 the parameter names (a list, or nil for positional parameters),
 * 2 the list of warnings of the fit. The module table is also the table of methods. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bind_util.h"
#include "lregression.h"
#include "regression.h"

#define BL_REGRESSION "bonelab.regression"
#define STATE_VERSION 1

static const char *const kinds[] = {"linear", "poly", "ridge", NULL};

static regression_t *check_regression(lua_State *L, int arg) { return bl_checkbox(L, arg, BL_REGRESSION); }

/* The closed box, on the stack, with a copy of the names (or nil) at index `names` as user value 1: the
 * caller's table stays the caller's, so that changing it later does not rename the parameters. */
static void **new_box(lua_State *L, int names) {
  names = lua_absindex(L, names);
  void **box = bl_newbox(L, BL_REGRESSION, 2);
  if (lua_istable(L, names)) {
    lua_Integer k = luaL_len(L, names);
    lua_createtable(L, (int)k, 0);
    for (lua_Integer j = 1; j <= k; j++) {
      lua_geti(L, names, j);
      lua_rawseti(L, -2, j);
    }
  } else {
    lua_pushnil(L);
  }
  lua_setiuservalue(L, -2, 1);
  lua_newtable(L);
  lua_setiuservalue(L, -2, 2);
  return box;
}

/* Reads the value on top (popping it) as parameter `what` of sample i: a finite number, or raises. */
static double take_value(lua_State *L, int arg, size_t i, const char *what) {
  int t = lua_type(L, -1);
  if (t == LUA_TNIL)
    luaL_argerror(L, arg, lua_pushfstring(L, "sample %d: parameter %s is missing", (int)i + 1, what));
  if (t != LUA_TNUMBER)
    luaL_argerror(L, arg, lua_pushfstring(L, "sample %d: parameter %s must be a number, got %s", (int)i + 1, what,
                                          luaL_typename(L, -1)));
  double v = lua_tonumber(L, -1);
  if (!isfinite(v))
    luaL_argerror(L, arg, lua_pushfstring(L, "sample %d: parameter %s is not finite (%f)", (int)i + 1, what, v));
  lua_pop(L, 1);
  return v;
}

/* Parameter names at index `names` (a list of distinct strings), returns k. */
static size_t check_names(lua_State *L, int names, int arg) {
  if (!lua_istable(L, names))
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'names': a list of parameter names expected, got %s",
                                          luaL_typename(L, names)));
  size_t k = (size_t)luaL_len(L, names);
  if (k == 0) luaL_argerror(L, arg, "option 'names': a non-empty list of parameter names expected");
  for (size_t j = 1; j <= k; j++) {
    if (lua_geti(L, names, (lua_Integer)j) != LUA_TSTRING)
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'names': item %d is %s, not a string", (int)j,
                                            luaL_typename(L, -1)));
    for (size_t a = 1; a < j; a++) {
      lua_geti(L, names, (lua_Integer)a);
      if (lua_rawequal(L, -1, -2))
        luaL_argerror(L, arg, lua_pushfstring(L, "option 'names': '%s' appears twice", lua_tostring(L, -2)));
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
  return k;
}

/* Reads one parameter vector (the table at `row`) into p: by position, or by name when names (at index
 * `names`, 0 for none) are known. Sample i is for the messages. Keyed rows may hold other keys. */
static void read_params(lua_State *L, int arg, int row, int names, size_t k, size_t i, double *p) {
  row = lua_absindex(L, row);
  int keyed = names && lua_rawlen(L, row) == 0;
  for (size_t j = 0; j < k; j++) {
    if (keyed) {
      lua_geti(L, names, (lua_Integer)j + 1);
      char what[80];
      snprintf(what, sizeof what, "'%.60s'", lua_tostring(L, -1));
      lua_getfield(L, row, lua_tostring(L, -1));
      lua_remove(L, -2);
      p[j] = take_value(L, arg, i, what);
    } else {
      lua_geti(L, row, (lua_Integer)j + 1);
      char what[32];
      snprintf(what, sizeof what, "%d", (int)j + 1);
      p[j] = take_value(L, arg, i, what);
    }
  }
}

/* Reads output row i (numbers, or points {x, y, z} flattened) into y, or counts it when y is NULL. */
static size_t read_outputs(lua_State *L, int arg, int row, size_t i, double *y) {
  row = lua_absindex(L, row);
  size_t len = (size_t)lua_rawlen(L, row), d = 0;
  char what[48];
  snprintf(what, sizeof what, "sample %d: output point", (int)i + 1);
  for (size_t a = 1; a <= len; a++) {
    int t = lua_geti(L, row, (lua_Integer)a);
    if (t == LUA_TTABLE) {
      double p[3];
      bl_topoint(L, -1, arg, what, (lua_Integer)a, p);
      if (y) memcpy(y + d, p, sizeof p);
      d += 3;
    } else {
      int ok;
      double v = lua_tonumberx(L, -1, &ok);
      if (t != LUA_TNUMBER || !ok || !isfinite(v))
        luaL_argerror(L, arg, lua_pushfstring(L, "sample %d: output %d must be a finite number, got %s", (int)i + 1,
                                              (int)a, t == LUA_TNUMBER ? "a non-finite one" : luaL_typename(L, -1)));
      if (y) y[d] = v;
      d++;
    }
    lua_pop(L, 1);
  }
  return d;
}

/* Optional k numbers at opts[name] into v; returns v or NULL. */
static const double *opt_vector(lua_State *L, int arg, const char *name, size_t k, double *v) {
  if (bl_getoption(L, arg, name) == LUA_TNIL) {
    lua_pop(L, 1);
    return NULL;
  }
  if (!lua_istable(L, -1) || lua_rawlen(L, -1) != k)
    luaL_argerror(L, arg, lua_pushfstring(L, "option '%s': a list of %d numbers expected", name, (int)k));
  char item[64];
  snprintf(item, sizeof item, "option '%s': item", name);
  bl_tonumbers(L, -1, arg, k, item, v);
  lua_pop(L, 1);
  return v;
}

static void push_warnings(lua_State *L, int ud, const regression_t *r, int quiet) {
  lua_getiuservalue(L, ud, 2);
  for (int w = 0; w < r->nwarnings; w++) {
    lua_pushstring(L, r->warnings[w]);
    lua_rawseti(L, -2, w + 1);
    if (!quiet) fprintf(stderr, "regression.fit: warning: %s\n", r->warnings[w]);
  }
  lua_pop(L, 1);
}

static const char *const fit_options[] = {"kind", "degree", "interactions", "lambda", "rcond", "names", "center",
                                          "scale", "quiet", NULL};

/* regression.fit(P, Y [, opts]) */
static int l_regression_fit(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  luaL_checktype(L, 2, LUA_TTABLE);
  bl_checkoptions(L, 3, fit_options);
  regression_options_t o;
  regression_defaults(&o, (regression_kind_t)bl_optchoice(L, 3, "kind", "linear", kinds));
  o.degree = bl_optint(L, 3, "degree", o.degree);
  o.interactions = bl_optboolean(L, 3, "interactions", 1);
  o.rcond = bl_optnumber(L, 3, "rcond", o.rcond);
  int quiet = bl_optboolean(L, 3, "quiet", 0);
  int t = bl_getoption(L, 3, "lambda");
  if (t == LUA_TSTRING && strcmp(lua_tostring(L, -1), "loo") == 0)
    o.lambda = REGRESSION_LAMBDA_LOO;
  else if (t == LUA_TNUMBER)
    o.lambda = lua_tonumber(L, -1);
  else if (t != LUA_TNIL)
    luaL_argerror(L, 3, "option 'lambda': a number >= 0 or \"loo\" expected");
  lua_pop(L, 1);
  if (t != LUA_TNIL && o.kind != REGRESSION_RIDGE) luaL_argerror(L, 3, "option 'lambda' is for kind = \"ridge\"");
  if (t == LUA_TNUMBER && !(o.lambda >= 0 && isfinite(o.lambda)))
    luaL_argerror(L, 3, "option 'lambda': a number >= 0 or \"loo\" expected");
  bl_getoption(L, 3, "names");
  int names = lua_gettop(L);
  int has_names = !lua_isnil(L, names);
  size_t n = (size_t)luaL_len(L, 1);
  if (n == 0) luaL_argerror(L, 1, "no samples");
  if ((size_t)luaL_len(L, 2) != n)
    luaL_argerror(L, 2, lua_pushfstring(L, "%d rows of outputs for %d samples of parameters", (int)luaL_len(L, 2),
                                        (int)n));
  size_t k;
  if (has_names) {
    k = check_names(L, names, 3);
  } else {
    if (lua_geti(L, 1, 1) != LUA_TTABLE) luaL_argerror(L, 1, "sample 1: a table of parameters expected");
    k = (size_t)lua_rawlen(L, -1);
    if (k == 0) luaL_argerror(L, 1, "sample 1: no parameters (rows keyed by name need opts.names)");
    lua_pop(L, 1);
  }
  if (lua_geti(L, 2, 1) != LUA_TTABLE) luaL_argerror(L, 2, "sample 1: a table of outputs expected");
  size_t d = read_outputs(L, 2, -1, 0, NULL);
  lua_pop(L, 1);
  if (d == 0) luaL_argerror(L, 2, "sample 1: no outputs");
  double *P = bl_scratch(L, n * k, sizeof(double)), *Y = bl_scratch(L, n * d, sizeof(double));
  for (size_t i = 0; i < n; i++) {
    if (lua_geti(L, 1, (lua_Integer)i + 1) != LUA_TTABLE)
      luaL_argerror(L, 1, lua_pushfstring(L, "sample %d: a table of parameters expected, got %s", (int)i + 1,
                                          luaL_typename(L, -1)));
    if (!has_names && lua_rawlen(L, -1) != k)
      luaL_argerror(L, 1, lua_pushfstring(L, "sample %d has %d parameters, sample 1 has %d", (int)i + 1,
                                          (int)lua_rawlen(L, -1), (int)k));
    read_params(L, 1, -1, has_names ? names : 0, k, i, P + i * k);
    lua_pop(L, 1);
    if (lua_geti(L, 2, (lua_Integer)i + 1) != LUA_TTABLE)
      luaL_argerror(L, 2, lua_pushfstring(L, "sample %d: a table of outputs expected, got %s", (int)i + 1,
                                          luaL_typename(L, -1)));
    if (read_outputs(L, 2, -1, i, NULL) != d)
      luaL_argerror(L, 2, lua_pushfstring(L, "sample %d has %d outputs, sample 1 has %d", (int)i + 1,
                                          (int)read_outputs(L, 2, -1, i, NULL), (int)d));
    read_outputs(L, 2, -1, i, Y + i * d);
    lua_pop(L, 1);
  }
  double *center = bl_scratch(L, k, sizeof(double)), *scale = bl_scratch(L, k, sizeof(double));
  o.center = opt_vector(L, 3, "center", k, center);
  o.scale = opt_vector(L, 3, "scale", k, scale);
  if (n < k + 1)
    luaL_argerror(L, 1, lua_pushfstring(L, "%d samples for %d parameters: a regression needs at least "
                                        "parameters + 1 = %d samples", (int)n, (int)k, (int)k + 1));
  void **box = new_box(L, names);
  int ud = lua_gettop(L);
  char err[BL_ERRLEN];
  *box = regression_fit(P, n, k, Y, d, &o, err);
  if (!*box) return luaL_error(L, "cannot fit the regression: %s", err);
  push_warnings(L, ud, *box, quiet);
  return 1;
}

static const char *param_name(lua_State *L, int ud, size_t j, char buf[32]) {
  lua_getiuservalue(L, ud, 1);
  const char *s = NULL;
  if (lua_istable(L, -1)) {
    lua_geti(L, -1, (lua_Integer)j + 1);
    s = lua_tostring(L, -1); /* kept alive by the names table */
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  if (s) return s;
  snprintf(buf, 32, "p%d", (int)j + 1);
  return buf;
}

/* Reads the parameter vector at arg for predict: a list of k numbers, or a table keyed by name. */
static void check_point(lua_State *L, int ud, int arg, const regression_t *r, double *p) {
  luaL_checktype(L, arg, LUA_TTABLE);
  lua_getiuservalue(L, ud, 1);
  int names = lua_istable(L, -1) ? lua_gettop(L) : 0;
  if (lua_rawlen(L, arg) == 0 && names) {
    lua_pushnil(L);
    while (lua_next(L, arg)) {
      lua_pop(L, 1);
      int known = 0;
      for (size_t j = 0; j < r->k && !known; j++) {
        lua_geti(L, names, (lua_Integer)j + 1);
        known = lua_rawequal(L, -1, -2);
        lua_pop(L, 1);
      }
      if (!known) {
        const char *key = luaL_tolstring(L, -1, NULL);
        luaL_Buffer b;
        luaL_buffinit(L, &b);
        for (size_t j = 0; j < r->k; j++) {
          lua_geti(L, names, (lua_Integer)j + 1);
          if (j) luaL_addstring(&b, ", ");
          luaL_addvalue(&b);
        }
        luaL_pushresult(&b);
        luaL_argerror(L, arg, lua_pushfstring(L, "unknown parameter '%s' (the regression was fitted on %s)", key,
                                              lua_tostring(L, -1)));
      }
    }
  } else if (lua_rawlen(L, arg) != r->k) {
    luaL_argerror(L, arg, lua_pushfstring(L, "%d parameters expected, got %d", (int)r->k, (int)lua_rawlen(L, arg)));
  }
  /* "sample 1" in read_params' messages would mislead here: read by hand. */
  for (size_t j = 0; j < r->k; j++) {
    char buf[32];
    const char *name = param_name(L, ud, j, buf);
    int t = names && lua_rawlen(L, arg) == 0 ? lua_getfield(L, arg, name) : lua_geti(L, arg, (lua_Integer)j + 1);
    if (t == LUA_TNIL) luaL_argerror(L, arg, lua_pushfstring(L, "parameter '%s' is missing", name));
    if (t != LUA_TNUMBER)
      luaL_argerror(L, arg, lua_pushfstring(L, "parameter '%s' must be a number, got %s", name, luaL_typename(L, -1)));
    p[j] = lua_tonumber(L, -1);
    if (!isfinite(p[j])) luaL_argerror(L, arg, lua_pushfstring(L, "parameter '%s' is not finite (%f)", name, p[j]));
    lua_pop(L, 1);
  }
  if (names) lua_remove(L, names);
  else lua_pop(L, 1);
}

static void push_rows(lua_State *L, const double *v, size_t n, size_t d) {
  lua_createtable(L, (int)n, 0);
  for (size_t i = 0; i < n; i++) {
    bl_pushnumbers(L, v + i * d, d);
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
}

/* reg:predict(p) -> {y_1, ..., y_d} */
static int l_regression_predict(lua_State *L) {
  const regression_t *r = check_regression(L, 1);
  double *p = bl_scratch(L, r->k, sizeof(double)), *y = bl_scratch(L, r->d, sizeof(double));
  check_point(L, 1, 2, r, p);
  regression_predict(r, p, y);
  bl_pushnumbers(L, y, r->d);
  return 1;
}

static void push_names(lua_State *L, int ud, size_t k) {
  lua_createtable(L, (int)k, 0);
  for (size_t j = 0; j < k; j++) {
    char buf[32];
    lua_pushstring(L, param_name(L, ud, j, buf));
    lua_rawseti(L, -2, (lua_Integer)j + 1);
  }
}

static void push_terms(lua_State *L, int ud, const regression_t *r) {
  lua_createtable(L, (int)r->m + 1, 0);
  lua_pushliteral(L, "1");
  lua_rawseti(L, -2, 1);
  for (size_t l = 0; l < r->m; l++) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    int first = 1;
    for (size_t j = 0; j < r->k; j++) {
      int e = r->exponents[l * r->k + j];
      if (!e) continue;
      char buf[32];
      const char *name = param_name(L, ud, j, buf);
      if (!first) luaL_addchar(&b, '*');
      luaL_addstring(&b, name);
      if (e > 1) {
        snprintf(buf, sizeof buf, "^%d", e);
        luaL_addstring(&b, buf);
      }
      first = 0;
    }
    luaL_pushresult(&b);
    lua_rawseti(L, -2, (lua_Integer)l + 2);
  }
}

/* reg:coefficients([{standardised = false}]) -> {terms =, values =, standardised =, center =, scale =} */
static int l_regression_coefficients(lua_State *L) {
  const regression_t *r = check_regression(L, 1);
  static const char *const known[] = {"standardised", NULL};
  bl_checkoptions(L, 2, known);
  int standardised = bl_optboolean(L, 2, "standardised", r->degree > 1) || r->degree > 1;
  size_t rows = standardised ? r->m + 1 : r->k + 1;
  double *c = bl_scratch(L, rows * r->d, sizeof(double));
  if (standardised) regression_polynomial(r, c);
  else regression_linear_coefficients(r, c);
  lua_createtable(L, 0, 5);
  push_terms(L, 1, r);
  lua_setfield(L, -2, "terms");
  push_rows(L, c, rows, r->d);
  lua_setfield(L, -2, "values");
  bl_setboolean(L, "standardised", standardised);
  bl_pushnumbers(L, r->center, r->k);
  lua_setfield(L, -2, "center");
  bl_pushnumbers(L, r->scale, r->k);
  lua_setfield(L, -2, "scale");
  return 1;
}

/* reg:loo() -> {predictions =, errors =, hat =, mse =, fit_mse =, refits =} | nil, message */
static int l_regression_loo(lua_State *L) {
  const regression_t *r = check_regression(L, 1);
  if (r->n == 0) return bl_fail(L, "no leave-one-out for a restored regression (it has no training samples)");
  size_t n = r->n, d = r->d;
  lua_createtable(L, 0, 6);
  push_rows(L, r->loo, n, d);
  lua_setfield(L, -2, "predictions");
  lua_createtable(L, (int)n, 0);
  for (size_t i = 0; i < n; i++) {
    lua_createtable(L, (int)d, 0);
    for (size_t c = 0; c < d; c++) {
      lua_pushnumber(L, r->loo[i * d + c] - r->y[i * d + c]);
      lua_rawseti(L, -2, (lua_Integer)c + 1);
    }
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
  lua_setfield(L, -2, "errors");
  bl_pushnumbers(L, r->hat, n);
  lua_setfield(L, -2, "hat");
  bl_setnumber(L, "mse", r->loo_mse);
  bl_setnumber(L, "fit_mse", r->fit_mse);
  bl_setinteger(L, "refits", (lua_Integer)r->loo_refits);
  return 1;
}

/* The fields that say which map r is, in the table on top (info and state have them). */
static void set_kind(lua_State *L, const regression_t *r) {
  bl_setstring(L, "kind", kinds[r->kind]);
  bl_setinteger(L, "degree", r->degree);
  bl_setboolean(L, "interactions", r->interactions);
  bl_setnumber(L, "lambda", r->lambda);
}

static int l_regression_info(lua_State *L) {
  const regression_t *r = check_regression(L, 1);
  lua_createtable(L, 0, 12);
  set_kind(L, r);
  bl_setinteger(L, "rank", (lua_Integer)r->rank);
  bl_setinteger(L, "samples", (lua_Integer)r->n);
  bl_setinteger(L, "parameters", (lua_Integer)r->k);
  bl_setinteger(L, "outputs", (lua_Integer)r->d);
  bl_setinteger(L, "terms", (lua_Integer)r->m);
  if (r->n) {
    bl_setnumber(L, "fit_mse", r->fit_mse);
    bl_setnumber(L, "loo_mse", r->loo_mse);
  }
  push_names(L, 1, r->k);
  lua_setfield(L, -2, "names");
  return 1;
}

/* reg:state() -> a table of plain numbers and strings from which regression.restore rebuilds the map */
static int l_regression_state(lua_State *L) {
  const regression_t *r = check_regression(L, 1);
  double *c = bl_scratch(L, (r->m + 1) * r->d, sizeof(double));
  regression_polynomial(r, c);
  lua_createtable(L, 0, 10);
  bl_setinteger(L, "version", STATE_VERSION);
  set_kind(L, r);
  lua_getiuservalue(L, 1, 1);
  if (lua_istable(L, -1)) push_names(L, 1, r->k);
  else lua_pushnil(L);
  lua_setfield(L, -3, "names");
  lua_pop(L, 1);
  bl_pushnumbers(L, r->center, r->k);
  lua_setfield(L, -2, "center");
  bl_pushnumbers(L, r->scale, r->k);
  lua_setfield(L, -2, "scale");
  push_rows(L, c, r->m + 1, r->d);
  lua_setfield(L, -2, "polynomial");
  return 1;
}

/* Reads row l of a state's polynomial (the value on top) into c: d finite numbers, or raises naming the row
 * and the item (read_outputs speaks of a fit's samples and outputs). */
static void read_polynomial_row(lua_State *L, size_t l, size_t d, double *c) {
  if (!lua_istable(L, -1) || lua_rawlen(L, -1) != d)
    luaL_argerror(L, 1, lua_pushfstring(L, "field 'polynomial': row %d must have %d numbers", (int)l + 1, (int)d));
  for (size_t a = 0; a < d; a++) {
    int t = lua_geti(L, -1, (lua_Integer)a + 1);
    double v = lua_tonumber(L, -1);
    if (t != LUA_TNUMBER || !isfinite(v))
      luaL_argerror(L, 1, lua_pushfstring(L, "field 'polynomial': row %d, item %d must be a finite number, got %s",
                                          (int)l + 1, (int)a + 1, t != LUA_TNUMBER ? luaL_typename(L, -1)
                                                                  : isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"));
    c[a] = v;
    lua_pop(L, 1);
  }
}

/* regression.restore(state) -> reg */
static int l_regression_restore(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const known[] = {"version", "kind", "degree", "interactions", "lambda", "names", "center",
                                      "scale", "polynomial", NULL};
  bl_checkoptions(L, 1, known);
  lua_Integer version = bl_optinteger(L, 1, "version", 0);
  if (version != STATE_VERSION)
    luaL_argerror(L, 1, lua_pushfstring(L, "state version %I is not %d", version, STATE_VERSION));
  regression_kind_t kind = (regression_kind_t)bl_optchoice(L, 1, "kind", "linear", kinds);
  int degree = bl_optint(L, 1, "degree", 1);
  int interactions = bl_optboolean(L, 1, "interactions", 1);
  double lambda = bl_optnumber(L, 1, "lambda", 0);
  if (lua_getfield(L, 1, "center") != LUA_TTABLE) luaL_argerror(L, 1, "field 'center': a list of numbers expected");
  size_t k = (size_t)lua_rawlen(L, -1);
  lua_pop(L, 1);
  if (k == 0) luaL_argerror(L, 1, "field 'center': a list of numbers expected");
  double *center = bl_scratch(L, k, sizeof(double)), *scale = bl_scratch(L, k, sizeof(double));
  opt_vector(L, 1, "center", k, center);
  opt_vector(L, 1, "scale", k, scale) ? (void)0 : (void)luaL_argerror(L, 1, "field 'scale' missing");
  size_t m = regression_nterms(k, degree, interactions);
  if (m == 0) luaL_argerror(L, 1, "bad degree");
  if (lua_getfield(L, 1, "polynomial") != LUA_TTABLE || lua_rawlen(L, -1) != m + 1)
    luaL_argerror(L, 1, lua_pushfstring(L, "field 'polynomial': %d rows expected", (int)m + 1));
  int poly = lua_gettop(L);
  lua_geti(L, poly, 1);
  size_t d = lua_istable(L, -1) ? (size_t)lua_rawlen(L, -1) : 0;
  lua_pop(L, 1);
  if (d == 0) luaL_argerror(L, 1, "field 'polynomial': rows of numbers expected");
  double *c = bl_scratch(L, (m + 1) * d, sizeof(double));
  for (size_t l = 0; l <= m; l++) {
    lua_geti(L, poly, (lua_Integer)l + 1);
    read_polynomial_row(L, l, d, c + l * d);
    lua_pop(L, 1);
  }
  if (lua_getfield(L, 1, "names") != LUA_TNIL && check_names(L, lua_gettop(L), 1) != k)
    luaL_argerror(L, 1, "field 'names': one name per parameter expected");
  int names = lua_gettop(L);
  void **box = new_box(L, names);
  char err[BL_ERRLEN];
  *box = regression_restore(kind, degree, interactions, k, d, center, scale, lambda, c, err);
  if (!*box) return luaL_error(L, "cannot restore the regression: %s", err);
  return 1;
}

static int l_regression_close(lua_State *L) {
  regression_free(bl_closebox(L, 1, BL_REGRESSION));
  return 0;
}

static int l_regression_tostring(lua_State *L) {
  const regression_t *r = bl_tobox(L, 1, BL_REGRESSION);
  if (!r) {
    lua_pushliteral(L, "regression (closed)");
    return 1;
  }
  char what[64];
  if (r->kind == REGRESSION_RIDGE) snprintf(what, sizeof what, "ridge, degree %d, lambda %.3g", r->degree, r->lambda);
  else if (r->kind == REGRESSION_POLY) snprintf(what, sizeof what, "poly, degree %d", r->degree);
  else snprintf(what, sizeof what, "linear");
  if (r->n)
    lua_pushfstring(L, "regression (%s, %d parameters -> %d outputs, %d samples, rms error fit %f loo %f)", what,
                    (int)r->k, (int)r->d, (int)r->n, sqrt(r->fit_mse), sqrt(r->loo_mse));
  else
    lua_pushfstring(L, "regression (%s, %d parameters -> %d outputs, restored)", what, (int)r->k, (int)r->d);
  return 1;
}

/* __index: the methods, then the fields warnings and names. */
static int l_regression_index(lua_State *L) {
  luaL_checkudata(L, 1, BL_REGRESSION);
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(1)) != LUA_TNIL) return 1;
  const char *key = lua_tostring(L, 2);
  if (key && strcmp(key, "warnings") == 0) {
    lua_getiuservalue(L, 1, 2);
    return 1;
  }
  if (key && strcmp(key, "names") == 0) {
    lua_getiuservalue(L, 1, 1);
    if (lua_istable(L, -1)) push_names(L, 1, check_regression(L, 1)->k);
    return 1;
  }
  return 0;
}

static const luaL_Reg functions[] = {
  {"fit", l_regression_fit},
  {"restore", l_regression_restore},
  {"predict", l_regression_predict},
  {"coefficients", l_regression_coefficients},
  {"loo", l_regression_loo},
  {"info", l_regression_info},
  {"state", l_regression_state},
  {"close", l_regression_close},
  {NULL, NULL},
};

static const luaL_Reg metamethods[] = {
  {"__gc", l_regression_close},
  {"__close", l_regression_close},
  {"__tostring", l_regression_tostring},
  {NULL, NULL},
};

int luaopen_bonelab_regression(lua_State *L) {
  luaL_newlib(L, functions);
  bl_newclass(L, BL_REGRESSION, -1, metamethods, l_regression_index);
  return 1;
}
