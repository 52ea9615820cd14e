/* lrender: the bonelab.render C module (see lrender.h). */
#include <lauxlib.h>
#include <lua.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bind_util.h"
#include "lmesh.h"
#include "lrender.h"
#include "render.h"

static const char *const png_options[] = {"values", "field", "range", "map", "width", "height", "title", "unit",
                                          "views", "colorbar", "labels", NULL};

/* opts.labels: a label set of m, coloured by region with a legend of its names (or of its values present,
 * when it names none: up to 16, as numbers). The legend's arrays are scratch userdata on the stack. */
static void check_labels(lua_State *L, int opts, const mesh_t *m, render_options_t *o) {
  const char *name = bl_optstring(L, opts, "labels", NULL);
  if (!name) return;
  const mesh_labels_t *l = mesh_get_labels(m, name);
  if (!l) luaL_argerror(L, opts, lua_pushfstring(L, "option 'labels': the mesh has no label set '%s'", name));
  lua_getfield(L, opts, "values");
  lua_getfield(L, opts, "field");
  luaL_argcheck(L, lua_isnil(L, -1) && lua_isnil(L, -2), opts, "option 'labels' excludes options 'values' and 'field'");
  lua_pop(L, 2);
  o->labels = l->values;
  int32_t *values = bl_scratch(L, 16, sizeof *values);
  const char **names = bl_scratch(L, 16, sizeof *names);
  int n = 0;
  for (size_t i = 0; i < l->nnames && n < 16; i++, n++) values[n] = l->names[i].value, names[n] = l->names[i].name;
  for (size_t v = 0; l->nnames == 0 && v < m->nvertices && n < 16; v++) {
    int seen = 0;
    for (int k = 0; k < n && !seen; k++) seen = values[k] == l->values[v];
    if (seen) continue;
    values[n] = l->values[v];
    names[n++] = lua_pushfstring(L, "%d", (int)l->values[v]); /* kept on the stack until the call returns */
  }
  o->nlegend = n, o->legend_values = values, o->legend_names = names;
}

/* Reads opts.values (a table of #m numbers) or opts.field (a field of m) into a new array, or NULL. */
static double *check_values(lua_State *L, int opts, const mesh_t *m) {
  bl_getoption(L, opts, "values");
  bl_getoption(L, opts, "field");
  if (!lua_isnil(L, -2) && !lua_isnil(L, -1)) luaL_argerror(L, opts, "give either option 'values' or 'field'");
  double *v = NULL;
  if (lua_isstring(L, -1)) {
    const mesh_field_t *f = mesh_get_field(m, lua_tostring(L, -1));
    if (!f) luaL_argerror(L, opts, lua_pushfstring(L, "the mesh has no field '%s'", lua_tostring(L, -1)));
    v = bl_scratch(L, m->nvertices, sizeof *v);
    memcpy(v, f->values, m->nvertices * sizeof *v);
  } else if (lua_istable(L, -2)) {
    if ((size_t)lua_rawlen(L, -2) != m->nvertices)
      luaL_argerror(L, opts, lua_pushfstring(L, "option 'values': %d values for a mesh of %d vertices",
                                             (int)lua_rawlen(L, -2), (int)m->nvertices));
    v = bl_scratch(L, m->nvertices, sizeof *v);
    bl_tonumbers(L, -3, opts, m->nvertices, "option 'values': item", v);
  } else if (!lua_isnil(L, -1) || !lua_isnil(L, -2)) {
    luaL_argerror(L, opts, "option 'values' must be a table, option 'field' a string");
  }
  /* the userdata (if any) stays on the stack, anchoring v until the call returns */
  return v;
}

static void check_views(lua_State *L, int opts, render_options_t *o) {
  if (bl_getoption(L, opts, "views") == LUA_TNIL) {
    lua_pop(L, 1);
    return;
  }
  if (!lua_istable(L, -1)) luaL_argerror(L, opts, "option 'views' must be a list of {right =, up =, label =}");
  int n = (int)lua_rawlen(L, -1);
  if (n < 1 || n > RENDER_MAX_VIEWS)
    luaL_argerror(L, opts, lua_pushfstring(L, "option 'views': 1 to %d views, got %d", RENDER_MAX_VIEWS, n));
  o->nviews = n;
  for (int i = 0; i < n; i++) {
    lua_rawgeti(L, -1, i + 1);
    int view = lua_gettop(L);
    if (!lua_istable(L, view)) luaL_argerror(L, opts, lua_pushfstring(L, "option 'views': view %d is not a table", i + 1));
    char what[64];
    lua_getfield(L, view, "right");
    snprintf(what, sizeof what, "option 'views': view %d: right", i + 1);
    bl_topoint(L, -1, opts, what, 0, o->views[i].right);
    lua_getfield(L, view, "up");
    snprintf(what, sizeof what, "option 'views': view %d: up", i + 1);
    bl_topoint(L, -1, opts, what, 0, o->views[i].up);
    lua_getfield(L, view, "label");
    o->views[i].label = lua_tostring(L, -1); /* anchored by the options table */
    lua_pop(L, 4);
  }
  lua_pop(L, 1);
}

/* render.png(m, path [, opts]) -> true | nil, message */
static int l_render_png(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  const char *path = luaL_checkstring(L, 2);
  bl_checkoptions(L, 3, png_options);
  render_options_t o;
  render_defaults(&o);
  o.width = bl_optint(L, 3, "width", o.width);
  o.height = bl_optint(L, 3, "height", o.height);
  o.colorbar = bl_optboolean(L, 3, "colorbar", o.colorbar);
  o.title = bl_optstring(L, 3, "title", NULL);
  o.unit = bl_optstring(L, 3, "unit", "mm");
  const char *map = bl_optstring(L, 3, "map", "diverging");
  if (colormap_parse(map, &o.map) != 0)
    luaL_argerror(L, 3, lua_pushfstring(L, "option 'map': unknown colour map '%s' (diverging, sequential)", map));
  double range[2];
  if (bl_optrange(L, 3, "range", range)) {
    o.lo = range[0];
    o.hi = range[1];
  }
  check_views(L, 3, &o);
  check_labels(L, 3, m, &o);
  double *values = o.labels ? NULL : check_values(L, 3, m);
  char err[BL_ERRLEN];
  render_image_t *img = render_mesh(m, values, &o, err);
  if (!img) return luaL_error(L, "render.png: %s", err);
  int r = render_write_png(img, path, err);
  render_image_free(img);
  if (r != 0) return bl_fail(L, err);
  lua_pushboolean(L, 1);
  return 1;
}

/* render.ticks(lo, hi) -> {t1, t2, ...}, decimals */
static int l_render_ticks(lua_State *L) {
  double lo = bl_checkfinite(L, 1), hi = bl_checkfinite(L, 2), t[32];
  int decimals, n = render_ticks(lo, hi, t, 32, &decimals);
  bl_pushnumbers(L, t, (size_t)n);
  lua_pushinteger(L, decimals);
  return 2;
}

static const luaL_Reg functions[] = {
  {"png", l_render_png},
  {"ticks", l_render_ticks},
  {NULL, NULL},
};

int luaopen_bonelab_render(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
