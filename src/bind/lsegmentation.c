/* lsegmentation: see lsegmentation.h. */
#include "lsegmentation.h"

#include <lauxlib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bind_util.h"
#include "femur_segment.h"
#include "feature_points.h"
#include "lgeodesic.h"
#include "lmesh.h"

/* ---- the C-owned results of one call, in a box that a raised error cannot leak ---- */

#define BL_WORK "bonelab.segmentation.work"

typedef struct work {
  geodesic_t *g;
  features_t f;
} work_t;

static int work_gc(lua_State *L) {
  work_t *w = luaL_checkudata(L, 1, BL_WORK);
  geodesic_free(w->g);
  features_free(&w->f);
  memset(w, 0, sizeof *w);
  return 0;
}

/* Pushes an empty work box and makes the marching structure of m in it; raises on failure. */
static work_t *push_work(lua_State *L, const mesh_t *m) {
  work_t *w = lua_newuserdatauv(L, sizeof *w, 0);
  memset(w, 0, sizeof *w);
  if (luaL_newmetatable(L, BL_WORK)) {
    lua_pushcfunction(L, work_gc);
    lua_setfield(L, -2, "__gc");
  }
  lua_setmetatable(L, -2);
  char err[BL_ERRLEN];
  w->g = geodesic_new(m, err);
  if (!w->g) luaL_error(L, "%s", err);
  return w;
}

/* ---- features ---- */

static const char *const feature_keys[] = {"radius", "smooth", "salient_radius", "salient_depth", "boundary_depth",
                                           "method", NULL};

static void read_feature_options(lua_State *L, int arg, feature_options_t *o) {
  feature_options_defaults(o);
  o->radius = bl_optnumber(L, arg, "radius", 0);
  o->smooth = bl_optint(L, arg, "smooth", o->smooth);
  o->salient_radius = bl_optnumber(L, arg, "salient_radius", 0);
  o->salient_depth = bl_optnumber(L, arg, "salient_depth", 0);
  o->boundary_depth = bl_optnumber(L, arg, "boundary_depth", 0);
  o->method = lgeodesic_optmethod(L, arg);
  luaL_argcheck(L, o->radius >= 0 && isfinite(o->radius), arg, "option 'radius' must not be negative");
  luaL_argcheck(L, o->salient_radius >= 0 && isfinite(o->salient_radius), arg,
                "option 'salient_radius' must not be negative");
  luaL_argcheck(L, o->salient_depth >= 0 && isfinite(o->salient_depth), arg,
                "option 'salient_depth' must not be negative");
  luaL_argcheck(L, o->smooth >= 0 && o->smooth <= 1000, arg, "option 'smooth' must be in 0..1000");
  luaL_argcheck(L, isfinite(o->boundary_depth), arg, "option 'boundary_depth' must be a finite number");
}

static void push_indices(lua_State *L, const uint32_t *v, size_t n) {
  lua_createtable(L, (int)n, 0);
  for (size_t i = 0; i < n; i++) {
    lua_pushinteger(L, (lua_Integer)v[i] + 1);
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
}

/* Pushes the table of f. */
static void push_features(lua_State *L, const mesh_t *m, const features_t *f) {
  lua_createtable(L, 0, 8);
  lua_pushinteger(L, (lua_Integer)f->centre + 1);
  lua_setfield(L, -2, "centre");
  push_indices(L, f->salient, f->nsalient);
  lua_setfield(L, -2, "salient");
  push_indices(L, f->boundary, f->nboundary);
  lua_setfield(L, -2, "boundary");
  lgeodesic_pushvalues(L, f->depth, m->nvertices);
  lua_setfield(L, -2, "depth");
  lgeodesic_pushvalues(L, f->distance, m->nvertices);
  lua_setfield(L, -2, "distance");
  lua_pushnumber(L, f->radius);
  lua_setfield(L, -2, "radius");
}

/* segmentation.features(m [, opts]) -> {centre, salient, boundary, depth, distance, radius} */
static int l_segmentation_features(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  bl_checkoptions(L, 2, feature_keys);
  feature_options_t o;
  read_feature_options(L, 2, &o);
  work_t *w = push_work(L, m);
  char err[BL_ERRLEN];
  if (feature_points(w->g, &o, &w->f, err) != 0) return luaL_error(L, "%s", err);
  push_features(L, m, &w->f);
  return 1;
}

/* segmentation.femur(m [, opts]) -> (for now) a table of labels and landmarks */
static int l_segmentation_femur(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  static const char *const known[] = {"side", "barrier", "head_tolerance", NULL};
  static const char *const sides[] = {"auto", "left", "right", NULL};
  bl_checkoptions(L, 2, known);
  femur_segment_options_t o;
  femur_segment_options_defaults(&o);
  o.side = (femur_side_t)bl_optchoice(L, 2, "side", "auto", sides);
  o.barrier = bl_optnumber(L, 2, "barrier", o.barrier);
  o.head_tolerance = bl_optnumber(L, 2, "head_tolerance", 0);
  work_t *w = push_work(L, m);
  char err[BL_ERRLEN];
  feature_options_t fo;
  feature_options_defaults(&fo);
  if (feature_points(w->g, &fo, &w->f, err) != 0) return luaL_error(L, "%s", err);
  femur_segmentation_t s;
  if (femur_segment(w->g, &w->f, &o, &s, err) != 0) return luaL_error(L, "%s", err);
  lua_createtable(L, 0, 4);
  lua_createtable(L, (int)m->nvertices, 0);
  for (size_t v = 0; v < m->nvertices; v++) {
    lua_pushinteger(L, s.labels[v]);
    lua_rawseti(L, -2, (lua_Integer)v + 1);
  }
  lua_setfield(L, -2, "labels");
  lua_createtable(L, 0, FEMUR_FP_COUNT);
  for (int k = 0; k < FEMUR_FP_COUNT; k++) {
    lua_pushinteger(L, (lua_Integer)s.features[k] + 1);
    lua_setfield(L, -2, femur_feature_names[k]);
  }
  lua_setfield(L, -2, "femur");
  lua_pushstring(L, s.side == FEMUR_SIDE_LEFT ? "left" : "right");
  lua_setfield(L, -2, "side");
  lua_pushnumber(L, s.head_radius);
  lua_setfield(L, -2, "head_radius");
  lua_pushnumber(L, s.head_rms);
  lua_setfield(L, -2, "head_rms");
  femur_segmentation_free(&s);
  return 1;
}

static const luaL_Reg functions[] = {
  {"features", l_segmentation_features},
  {"femur", l_segmentation_femur},
  {NULL, NULL},
};

int luaopen_bonelab_segmentation(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
