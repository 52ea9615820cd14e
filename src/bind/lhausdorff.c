/* lhausdorff: the bonelab.hausdorff module: hausdorff(a, b [, opts]) and its result objects.
 *
 * A result is a userdata "bonelab.hausdorff.result" viewing one part of a core hd_result_t: the symmetric
 * union, one side (r.forward, r.backward), or a region (r.regions[label], or r.regions[name] when the
 * regions come from a label set that names the label) and its sides. The root view owns
 * the core result; every other view keeps the root alive through its user value. Fields are read by
 * __index from the core summaries, so a view costs nothing until it is used; percentiles sort on first
 * use. */
#include <lauxlib.h>
#include <math.h>
#include <string.h>

#include "bind_util.h"
#include "hausdorff.h"
#include "lmesh.h"
#include "lsegmentation.h"

#define BL_HAUSDORFF "bonelab.hausdorff.result"

typedef struct view {
  hd_result_t *owned;   /* the root only: freed by __gc */
  hd_result_t *node;    /* the result (root or region) viewed; NULL until computed */
  hd_which_t which;
  int is_region;
  int has_total;
  double total;         /* the weighted total of the `weights` option */
  int vertex_sampling;
  int64_t label;        /* a region's label */
  const char *name;     /* a region's name (in the root's result), or NULL */
} view_t;

static view_t *checkview(lua_State *L, int arg) {
  view_t *v = luaL_checkudata(L, arg, BL_HAUSDORFF);
  if (!v->node) luaL_error(L, "attempt to use an incomplete hausdorff result");
  return v;
}

static view_t *newview(lua_State *L, int root_index, const view_t *proto) {
  view_t *v = lua_newuserdatauv(L, sizeof *v, 1);
  *v = *proto;
  v->owned = NULL;
  luaL_setmetatable(L, BL_HAUSDORFF);
  lua_pushvalue(L, root_index);
  lua_setiuservalue(L, -2, 1);
  return v;
}

/* The root userdata of a view (itself for the root). */
static void pushroot(lua_State *L, int arg) {
  view_t *v = lua_touserdata(L, arg);
  if (v->owned) lua_pushvalue(L, arg);
  else lua_getiuservalue(L, arg, 1);
}

static const char *const side_names[] = {"symmetric", "forward", "backward", NULL};

/* The side a view shows: the root of a one-sided result (symmetric = false) is its forward side. */
static const char *side_name(const view_t *v) {
  return v->which == HD_SYMMETRIC && !v->node->symmetric ? side_names[HD_FORWARD] : side_names[v->which];
}

/* ---- options ---- */

static int64_t *read_labels(lua_State *L, int arg, int t, int item, const mesh_t *m, const char *name) {
  if (lua_rawgeti(L, t, item) != LUA_TTABLE)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': {labels_a, labels_b} expected, %s is %s",
                                          name, luaL_typename(L, -1)));
  int lt = lua_gettop(L);
  lua_Integer n = luaL_len(L, lt);
  if ((size_t)n != m->nvertices)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': %s has %I labels, mesh %s has %I vertices",
                                          name, n, name + strlen(name) - 1, (lua_Integer)m->nvertices));
  int64_t *labels = bl_scratch(L, m->nvertices, sizeof *labels);
  for (lua_Integer i = 1; i <= n; i++) {
    lua_rawgeti(L, lt, i);
    int isint = 0;
    lua_Integer x = lua_tointegerx(L, -1, &isint);
    if (!isint)
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': label %I of %s is not an integer (%s)", i,
                                            name, luaL_typename(L, -1)));
    labels[i - 1] = (int64_t)x;
    lua_pop(L, 1);
  }
  lua_remove(L, lt); /* the label table; the buffer stays on the stack until compute returns */
  return labels;
}

/* regions = {seg_a, seg_b} (the table at t, its first item above it): the segmentations of a and of b,
 * whose regions are their label set, one name in both. 0 (and nothing read) when item 1 is not one. */
static int read_segmentations(lua_State *L, int arg, int t, mesh_t *a, mesh_t *b, hd_options_t *o) {
  mesh_t *ma, *mb;
  lua_rawgeti(L, t, 1);
  const char *sa = lsegmentation_test(L, -1, &ma);
  if (!sa) {
    lua_pop(L, 1);
    return 0;
  }
  lua_rawgeti(L, t, 2);
  const char *sb = lsegmentation_test(L, -1, &mb);
  if (!sb) luaL_argerror(L, arg, "option 'regions': {seg_a, seg_b} expected, item 2 is not a segmentation");
  if (ma != a || mb != b)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': segmentation %d is not of mesh %s",
                                          ma != a ? 1 : 2, ma != a ? "a" : "b"));
  if (strcmp(sa, sb) != 0)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': the segmentations name their label sets "
                                             "differently ('%s' and '%s')", sa, sb));
  o->label_set = sa; /* anchored by the segmentation, on the stack until compute returns */
  return 1;
}

static void read_options(lua_State *L, int arg, mesh_t *a, mesh_t *b, hd_options_t *o) {
  static const char *const known[] = {"symmetric", "sampling", "samples", "density", "seed", "weighted",
                                      "signed", "mode", "regions", "weights", NULL};
  static const char *const samplings[] = {"vertices", "surface", NULL};
  static const char *const modes[] = {"surface", "vertex", NULL};
  bl_checkoptions(L, arg, known);
  hd_options_init(o);
  o->symmetric = bl_optboolean(L, arg, "symmetric", 1);
  o->sampling = (hd_sampling_t)bl_optchoice(L, arg, "sampling", "vertices", samplings);
  o->mode = (hd_mode_t)bl_optchoice(L, arg, "mode", "surface", modes);
  o->weighted = bl_optboolean(L, arg, "weighted", 0);
  o->signed_distance = bl_optboolean(L, arg, "signed", 0);
  lua_Integer samples = bl_optinteger(L, arg, "samples", 0);
  double density = bl_optnumber(L, arg, "density", 0);
  lua_Integer seed = bl_optinteger(L, arg, "seed", 1);
  int surface = o->sampling == HD_SAMPLE_SURFACE;
  if (lua_isnoneornil(L, arg)) return;
  int has_samples = lua_getfield(L, arg, "samples") != LUA_TNIL;
  int has_density = lua_getfield(L, arg, "density") != LUA_TNIL;
  int has_seed = lua_getfield(L, arg, "seed") != LUA_TNIL;
  lua_pop(L, 3);
  if ((has_samples || has_density || has_seed) && !surface)
    luaL_argerror(L, arg, has_samples ? "option 'samples' needs sampling = 'surface'"
                          : has_density ? "option 'density' needs sampling = 'surface'"
                                        : "option 'seed' needs sampling = 'surface'");
  if (has_samples && has_density) luaL_argerror(L, arg, "options 'samples' and 'density' exclude each other");
  if (has_samples && samples <= 0)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'samples': positive integer expected, got %I", samples));
  if (has_density && !(density > 0 && isfinite(density)))
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'density': positive number expected, got %f", density));
  if (o->weighted && surface)
    luaL_argerror(L, arg, "option 'weighted' applies to sampling = 'vertices' (surface samples are uniform)");
  if (o->signed_distance && o->mode == HD_MODE_VERTEX)
    luaL_argerror(L, arg, "option 'signed' needs mode = 'surface' (a vertex has no inside)");
  o->samples = (size_t)samples;
  o->density = density;
  o->seed = (uint64_t)seed;
  if (lua_getfield(L, arg, "regions") == LUA_TSTRING) {
    o->label_set = lua_tostring(L, -1); /* the string stays on the stack until compute returns */
    if (!mesh_get_labels(a, o->label_set) || !mesh_get_labels(b, o->label_set))
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': mesh %s has no label set '%s'",
                                            mesh_get_labels(a, o->label_set) ? "b" : "a", o->label_set));
  } else if (lua_istable(L, -1) && read_segmentations(L, arg, lua_gettop(L), a, b, o)) {
    /* {seg_a, seg_b}: their label set */
  } else if (!lua_isnil(L, -1)) {
    if (!lua_istable(L, -1))
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'regions': {labels_a, labels_b} or a label set name "
                                               "expected, got %s", luaL_typename(L, -1)));
    int t = lua_gettop(L);
    o->labels_a = read_labels(L, arg, t, 1, a, "labels_a");
    o->labels_b = read_labels(L, arg, t, 2, b, "labels_b");
  }
  /* the regions table stays on the stack, below the label buffers: they live until compute returns */
}

/* The label of a weight's key: an integer, or with label sets (la of mesh a, lb of mesh b; NULL without)
 * the name of a label. */
static int64_t weight_label(lua_State *L, int arg, int key, const mesh_labels_t *la, const mesh_labels_t *lb) {
  int isint = 0;
  lua_Integer label = lua_tointegerx(L, key, &isint);
  if (isint && lua_type(L, key) == LUA_TNUMBER) return (int64_t)label;
  int32_t value;
  if (la && lua_type(L, key) == LUA_TSTRING) {
    const char *name = lua_tostring(L, key);
    if (mesh_label_value(la, name, &value) == 0 || mesh_label_value(lb, name, &value) == 0) return value;
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'weights': no label of label set '%s' is named '%s'",
                                          la->name, name));
  }
  luaL_argerror(L, arg, lua_pushfstring(L, "option 'weights': keys must be integer labels%s, got %s",
                                        la ? " or label names" : "", luaL_typename(L, key)));
  return 0;
}

/* Reads opts.weights into parallel arrays (Lua-owned buffers on the stack) and returns their count. */
static size_t read_weights(lua_State *L, int arg, int has_regions, const mesh_labels_t *la,
                           const mesh_labels_t *lb, int64_t **labels, double **weights) {
  if (lua_isnoneornil(L, arg) || lua_getfield(L, arg, "weights") == LUA_TNIL) {
    if (!lua_isnoneornil(L, arg)) lua_pop(L, 1);
    return 0;
  }
  int t = lua_gettop(L);
  if (!lua_istable(L, t))
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'weights': table {[label] = w} expected, got %s",
                                          luaL_typename(L, t)));
  if (!has_regions) luaL_argerror(L, arg, "option 'weights' needs option 'regions'");
  size_t n = 0;
  for (lua_pushnil(L); lua_next(L, t); lua_pop(L, 1)) n++;
  *labels = bl_scratch(L, n, sizeof **labels);
  *weights = bl_scratch(L, n, sizeof **weights);
  size_t i = 0;
  for (lua_pushnil(L); lua_next(L, t); lua_pop(L, 1), i++) {
    int isnum = 0;
    int64_t label = weight_label(L, arg, lua_gettop(L) - 1, la, lb);
    double w = lua_tonumberx(L, -1, &isnum);
    if (!isnum || lua_type(L, -1) != LUA_TNUMBER || !isfinite(w))
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'weights': weight of label %I must be a finite number",
                                            label));
    if (w < 0) /* H_total is a weighted sum of distances: a negative weight would reward a deviation */
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'weights': weight of label %I must not be negative (got %f)",
                                            label, w));
    for (size_t j = 0; j < i; j++) /* a label and its name, both given */
      if ((*labels)[j] == label)
        luaL_argerror(L, arg, lua_pushfstring(L, "option 'weights': label %I has two weights", (lua_Integer)label));
    (*labels)[i] = label;
    (*weights)[i] = w;
  }
  return n;
}

/* hausdorff.compute(a, b [, opts]) -> r */
static int l_hausdorff_compute(lua_State *L) {
  mesh_t *a = lmesh_check(L, 1), *b = lmesh_check(L, 2);
  hd_options_t o;
  read_options(L, 3, a, b, &o);
  int64_t *wl = NULL;
  double *ww = NULL;
  const mesh_labels_t *la = o.label_set ? mesh_get_labels(a, o.label_set) : NULL;
  const mesh_labels_t *lb = o.label_set ? mesh_get_labels(b, o.label_set) : NULL;
  size_t nw = read_weights(L, 3, o.labels_a || o.label_set, la, lb, &wl, &ww);
  view_t *v = lua_newuserdatauv(L, sizeof *v, 1);
  memset(v, 0, sizeof *v); /* incomplete until computed: __gc frees nothing */
  luaL_setmetatable(L, BL_HAUSDORFF);
  char err[BL_ERRLEN];
  hd_result_t *r = hd_compute(a, b, &o, err);
  if (!r) return luaL_error(L, "%s", err);
  v->owned = v->node = r;
  v->which = HD_SYMMETRIC;
  v->vertex_sampling = o.sampling == HD_SAMPLE_VERTICES;
  if (nw > 0) {
    if (hd_weighted_total(r, wl, ww, nw, &v->total, err) != 0)
      return luaL_argerror(L, 3, lua_pushfstring(L, "option 'weights': %s", err));
    v->has_total = 1;
  }
  return 1;
}

/* ---- fields ---- */

static void push_argmax(lua_State *L, const view_t *v) {
  const hd_result_t *r = v->node;
  const hd_side_t *s = &r->forward;
  hd_which_t side = HD_FORWARD;
  if (v->which == HD_BACKWARD || (v->which == HD_SYMMETRIC && r->symmetric &&
                                  r->backward.summary.max > r->forward.summary.max)) {
    s = &r->backward;
    side = HD_BACKWARD;
  }
  if (s->n == 0) {
    lua_pushnil(L);
    return;
  }
  int fwd = side == HD_FORWARD;
  lua_createtable(L, 0, 6);
  lua_pushstring(L, side_names[side]);
  lua_setfield(L, -2, "side");
  bl_pushpoint(L, fwd ? s->argmax_from : s->argmax_to);
  lua_setfield(L, -2, "a");
  bl_pushpoint(L, fwd ? s->argmax_to : s->argmax_from);
  lua_setfield(L, -2, "b");
  lua_pushnumber(L, s->values[s->summary.argmax]);
  lua_setfield(L, -2, "distance");
  if (!v->is_region) { /* region indices would refer to the region's own numbering */
    lua_pushinteger(L, (lua_Integer)s->summary.argmax + 1);
    lua_setfield(L, -2, v->vertex_sampling ? "vertex" : "sample");
    lua_pushinteger(L, (lua_Integer)s->argmax_face + 1);
    lua_setfield(L, -2, "face");
  }
}

static void push_regions(lua_State *L, int arg, const view_t *v) {
  const hd_result_t *r = v->node;
  if (v->is_region || v->which != HD_SYMMETRIC || !r->region_labels) {
    lua_pushnil(L);
    return;
  }
  lua_createtable(L, 0, (int)r->nregions);
  pushroot(L, arg);
  int root = lua_gettop(L);
  for (size_t k = 0; k < r->nregions; k++) {
    view_t proto = *v;
    proto.node = r->regions[k];
    proto.is_region = 1;
    proto.has_total = 0;
    proto.label = r->region_labels[k];
    proto.name = r->region_names ? r->region_names[k] : NULL;
    newview(L, root, &proto);
    if (proto.name) lua_setfield(L, root - 1, proto.name);
    else lua_rawseti(L, root - 1, (lua_Integer)proto.label);
  }
  lua_pop(L, 1);
}

static int push_number_or_nil(lua_State *L, double x, size_t n) {
  if (n == 0) lua_pushnil(L);
  else lua_pushnumber(L, x);
  return 1;
}

static int l_hausdorff_index(lua_State *L) {
  view_t *v = checkview(L, 1);
  const char *key = lua_tostring(L, 2);
  if (lua_type(L, 2) != LUA_TSTRING) return 0;
  if (lua_getfield(L, lua_upvalueindex(1), key) != LUA_TNIL) return 1; /* a method */
  const hd_result_t *r = v->node;
  const stats_summary_t *s = hd_summary(r, v->which, 0), *ss = hd_summary(r, v->which, 1);
  if (strcmp(key, "max") == 0) return push_number_or_nil(L, s->max, s->n);
  if (strcmp(key, "mean") == 0) return push_number_or_nil(L, s->mean, s->n);
  if (strcmp(key, "rms") == 0) return push_number_or_nil(L, s->rms, s->n);
  if (strcmp(key, "min") == 0) return push_number_or_nil(L, s->min, s->n);
  if (strcmp(key, "p95") == 0) {
    char err[BL_ERRLEN];
    double q;
    if (hd_percentile(v->node, v->which, 95, &q, err) != 0) return luaL_error(L, "%s", err);
    return push_number_or_nil(L, q, s->n);
  }
  if (strcmp(key, "n") == 0) {
    lua_pushinteger(L, (lua_Integer)s->n);
    return 1;
  }
  if (strcmp(key, "weight") == 0) return push_number_or_nil(L, s->sum_w, s->n);
  if (r->signed_distance) {
    if (strcmp(key, "max_outside") == 0) return push_number_or_nil(L, fmax(ss->max, 0), ss->n);
    if (strcmp(key, "max_inside") == 0) return push_number_or_nil(L, fmax(-ss->min, 0), ss->n);
    if (strcmp(key, "signed_mean") == 0) return push_number_or_nil(L, ss->mean, ss->n);
  }
  if (v->which == HD_SYMMETRIC && (strcmp(key, "forward") == 0 || strcmp(key, "backward") == 0)) {
    view_t proto = *v;
    proto.which = key[0] == 'f' ? HD_FORWARD : HD_BACKWARD;
    proto.has_total = 0;
    if (proto.which == HD_BACKWARD && !r->symmetric) return 0;
    pushroot(L, 1);
    newview(L, lua_gettop(L), &proto);
    return 1;
  }
  if (strcmp(key, "argmax") == 0) {
    push_argmax(L, v);
    return 1;
  }
  if (strcmp(key, "regions") == 0) {
    push_regions(L, 1, v);
    return 1;
  }
  if (strcmp(key, "total") == 0 && v->has_total) {
    lua_pushnumber(L, v->total);
    return 1;
  }
  if (strcmp(key, "seconds") == 0 && v->owned) {
    lua_pushnumber(L, r->seconds);
    return 1;
  }
  if (v->is_region && strcmp(key, "label") == 0) {
    lua_pushinteger(L, (lua_Integer)v->label);
    return 1;
  }
  if (v->is_region && strcmp(key, "name") == 0) {
    if (v->name) lua_pushstring(L, v->name);
    else lua_pushnil(L);
    return 1;
  }
  if (strcmp(key, "side") == 0) {
    lua_pushstring(L, side_name(v));
    return 1;
  }
  return 0;
}

/* ---- methods ---- */

static int l_hausdorff_percentile(lua_State *L) {
  view_t *v = checkview(L, 1);
  double q = luaL_checknumber(L, 2);
  if (!(q >= 0 && q <= 100)) luaL_argerror(L, 2, lua_pushfstring(L, "percentile in [0, 100] expected, got %f", q));
  const stats_summary_t *s = hd_summary(v->node, v->which, 0);
  char err[BL_ERRLEN];
  double x;
  if (hd_percentile(v->node, v->which, q, &x, err) != 0) return luaL_error(L, "%s", err);
  return push_number_or_nil(L, x, s->n);
}

static int l_hausdorff_values(lua_State *L) {
  view_t *v = checkview(L, 1);
  static const char *const sides[] = {"forward", "backward", NULL};
  hd_which_t which = v->which;
  if (which == HD_SYMMETRIC) {
    if (lua_isnoneornil(L, 2))
      return luaL_argerror(L, 2, "side expected: 'forward' (samples of a) or 'backward' (samples of b)");
    which = (hd_which_t)(luaL_checkoption(L, 2, NULL, sides) + 1);
  } else if (!lua_isnoneornil(L, 2) && (hd_which_t)(luaL_checkoption(L, 2, NULL, sides) + 1) != which) {
    return luaL_argerror(L, 2, lua_pushfstring(L, "this result is the %s side", side_names[which]));
  }
  if (which == HD_BACKWARD && !v->node->symmetric)
    return luaL_argerror(L, 2, "no backward side: the result was computed with symmetric = false");
  const hd_side_t *s = which == HD_FORWARD ? &v->node->forward : &v->node->backward;
  bl_pushnumbers(L, s->values, s->n);
  return 1;
}

/* r:histogram(bins [, lo, hi]) -> counts, edges */
static int l_hausdorff_histogram(lua_State *L) {
  view_t *v = checkview(L, 1);
  lua_Integer bins = luaL_checkinteger(L, 2);
  if (bins < 1 || bins > 100000000)
    return luaL_argerror(L, 2, lua_pushfstring(L, "number of bins in [1, 1e8] expected, got %I", bins));
  const stats_summary_t *s = hd_summary(v->node, v->which, 0);
  double lo = lua_isnoneornil(L, 3) ? 0 : bl_checkfinite(L, 3);
  double hi = lua_isnoneornil(L, 4) ? (s->n ? s->max : 0) : bl_checkfinite(L, 4);
  if (lua_isnoneornil(L, 4) && !(hi > lo)) hi = lo + 1;
  if (!(hi > lo)) return luaL_argerror(L, 4, "upper bound must exceed the lower bound");
  double *counts = bl_scratch(L, (size_t)bins, sizeof *counts);
  hd_histogram(v->node, v->which, lo, hi, (size_t)bins, counts);
  bl_pushnumbers(L, counts, (size_t)bins);
  lua_createtable(L, (int)bins + 1, 0);
  for (lua_Integer i = 0; i <= bins; i++) {
    lua_pushnumber(L, i == bins ? hi : lo + (hi - lo) * (double)i / (double)bins);
    lua_rawseti(L, -2, i + 1);
  }
  return 2;
}

static int l_hausdorff_tostring(lua_State *L) {
  view_t *v = luaL_checkudata(L, 1, BL_HAUSDORFF);
  if (!v->node) {
    lua_pushliteral(L, "hausdorff result (incomplete)");
    return 1;
  }
  const stats_summary_t *s = hd_summary(v->node, v->which, 0);
  if (s->n == 0) {
    lua_pushfstring(L, "hausdorff (%s): no samples", side_name(v));
    return 1;
  }
  double p95 = NAN;
  char err[BL_ERRLEN];
  hd_percentile(v->node, v->which, 95, &p95, err);
  char buf[256];
  snprintf(buf, sizeof buf, "hausdorff (%s, %zu samples): max %.4g, p95 %.4g, mean %.4g, rms %.4g mm",
           side_name(v), s->n, s->max, p95, s->mean, s->rms);
  lua_pushstring(L, buf);
  return 1;
}

static int l_hausdorff_gc(lua_State *L) {
  view_t *v = luaL_checkudata(L, 1, BL_HAUSDORFF);
  hd_result_free(v->owned);
  v->owned = NULL;
  v->node = NULL;
  return 0;
}

static int l_hausdorff_call(lua_State *L) {
  lua_remove(L, 1); /* the module table */
  return l_hausdorff_compute(L);
}

int luaopen_bonelab_hausdorff(lua_State *L) {
  static const luaL_Reg methods[] = {
    {"percentile", l_hausdorff_percentile},
    {"values", l_hausdorff_values},
    {"histogram", l_hausdorff_histogram},
    {NULL, NULL},
  };
  static const luaL_Reg meta[] = {
    {"__tostring", l_hausdorff_tostring},
    {"__gc", l_hausdorff_gc},
    {NULL, NULL},
  };
  luaL_newlib(L, methods);
  bl_newclass(L, BL_HAUSDORFF, -1, meta, l_hausdorff_index);
  lua_pop(L, 1);
  lua_createtable(L, 0, 1);
  lua_pushcfunction(L, l_hausdorff_compute);
  lua_setfield(L, -2, "compute");
  lua_createtable(L, 0, 1);
  lua_pushcfunction(L, l_hausdorff_call);
  lua_setfield(L, -2, "__call");
  lua_setmetatable(L, -2);
  return 1;
}
