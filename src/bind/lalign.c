/* lalign: the bonelab.align_core C module: principal-axes frames and ICP (src/core/align_pca.h,
 * align_icp.h). The dataset step (align.dataset) is Lua, in lua/bonelab/align.lua. */
#include <lauxlib.h>
#include <lua.h>

#include "align_icp.h"
#include "align_pca.h"
#include "bind_util.h"
#include "lalign.h"
#include "lmesh.h"

/* align.pca(m [, {proximal = "moment" | "plateau"}]) -> M, frame */
static int l_align_pca(lua_State *L) {
  mesh_t *m = lmesh_check(L, 1);
  static const char *const known[] = {"proximal", NULL};
  static const char *const rules[] = {"moment", "plateau", NULL};
  int rule = ALIGN_PROXIMAL_MOMENT;
  if (!lua_isnoneornil(L, 2)) {
    bl_checkoptions(L, 2, known);
    rule = bl_optchoice(L, 2, "proximal", "moment", rules);
  }
  align_frame_t f;
  char err[BL_ERRLEN];
  if (align_pca_frame_rule(m, (align_proximal_t)rule, &f, err) != 0) return luaL_error(L, "align.pca: %s", err);
  double M[16];
  align_frame_matrix(&f, M);
  bl_pushmatrix4(L, M);
  lua_createtable(L, 0, 6);
  bl_pushpoint(L, f.centroid);
  lua_setfield(L, -2, "centroid");
  static const char *const names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; a++) {
    bl_pushpoint(L, f.axes[a]);
    lua_setfield(L, -2, names[a]);
  }
  bl_pushpoint(L, f.variance);
  lua_setfield(L, -2, "variance");
  if (rule == ALIGN_PROXIMAL_PLATEAU) {
    bl_setnumber(L, "plateau", f.plateau);
  }
  lua_createtable(L, 0, 2);
  bl_setboolean(L, "x", f.ambiguous & 1);
  bl_setboolean(L, "z", f.ambiguous & 4);
  lua_setfield(L, -2, "ambiguous");
  return 2;
}

/* align.icp(moving, fixed [, opts]) -> M, rms, iterations, info */
static int l_align_icp(lua_State *L) {
  static const char *const known[] = {"scale", "mirror", "margin", "flips", "trim", "iterations", "samples",
                                      "tolerance", "init", "proximal", NULL};
  static const char *const rules[] = {"moment", "plateau", NULL};
  mesh_t *moving = lmesh_check(L, 1), *fixed = lmesh_check(L, 2);
  bl_checkoptions(L, 3, known);
  align_icp_options_t o;
  align_icp_defaults(&o);
  o.scale = bl_optboolean(L, 3, "scale", 0);
  o.mirror = bl_optboolean(L, 3, "mirror", 0);
  o.flips = bl_optboolean(L, 3, "flips", 1);
  if (bl_getoption(L, 3, "proximal") != LUA_TNIL) o.proximal = bl_optchoice(L, 3, "proximal", "moment", rules);
  lua_pop(L, 1);
  o.mirror_margin = bl_optnumber(L, 3, "margin", o.mirror_margin);
  luaL_argcheck(L, o.mirror_margin >= 0 && o.mirror_margin < 1, 3, "option 'margin' must be in [0, 1)");
  o.trim = bl_optnumber(L, 3, "trim", o.trim);
  luaL_argcheck(L, o.trim >= 0 && o.trim <= 0.9, 3, "option 'trim' must be between 0 and 0.9");
  lua_Integer it = bl_optinteger(L, 3, "iterations", o.max_iterations);
  luaL_argcheck(L, it >= 1 && it <= 100000, 3, "option 'iterations' must be between 1 and 100000");
  o.max_iterations = (int)it;
  lua_Integer ns = bl_optinteger(L, 3, "samples", (lua_Integer)o.samples);
  luaL_argcheck(L, ns >= 100 && ns <= 10000000, 3, "option 'samples' must be between 100 and 10000000");
  o.samples = (size_t)ns;
  if (o.coarse_samples > o.samples) o.coarse_samples = o.samples;
  o.tolerance = bl_optnumber(L, 3, "tolerance", o.tolerance);
  luaL_argcheck(L, o.tolerance > 0, 3, "option 'tolerance' must be positive");
  double init[16];
  if (bl_optmatrix4(L, 3, "init", init)) o.init = init;
  align_icp_result_t r;
  char err[BL_ERRLEN];
  if (align_icp(moving, fixed, &o, &r, err) != 0) return luaL_error(L, "align.icp: %s", err);
  bl_pushmatrix4(L, r.transform);
  lua_pushnumber(L, r.rms);
  lua_pushinteger(L, r.iterations);
  lua_createtable(L, 0, 6);
  bl_setnumber(L, "rms_all", r.rms_all);
  bl_setnumber(L, "scale", r.scale);
  bl_setboolean(L, "mirrored", r.mirrored);
  bl_setinteger(L, "start", r.start + 1);
  lua_createtable(L, 8, 0);
  for (int k = 0; k < 8; k++) {
    if (!r.tried[k]) continue;
    lua_pushnumber(L, r.start_rms[k]); /* by start number: 1-4 proper, 5-8 reflected */
    lua_rawseti(L, -2, k + 1);
  }
  lua_setfield(L, -2, "start_rms");
  return 4;
}

static const luaL_Reg functions[] = {
  {"pca", l_align_pca},
  {"icp", l_align_icp},
  {NULL, NULL},
};

int luaopen_bonelab_align_core(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
