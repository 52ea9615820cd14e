/* bind_util: what every binding in src/bind shares: bound types (metatables and boxes), scratch arrays,
 * readers of arguments (numbers, points, matrices, options) and pushers of results.
 *
 * Convention (also in the man page): a failure of the outside world (a missing or unreadable file) returns
 * nil and a message; misuse (a wrong argument type, an impossible option) raises an error, an argument
 * error of the argument at fault: "bad argument #2 to 'deform' (point 2: item 3 is not a finite number)".
 * A reader that takes both `idx` and `arg` reads the value at stack index idx (an item or a field of the
 * argument) and raises as argument arg. */
#ifndef BONELAB_BIND_UTIL_H
#define BONELAB_BIND_UTIL_H

#include <lua.h>
#include <lauxlib.h>
#include <stddef.h>

/* ---- bound types ---- */

/* Makes (or finds) the metatable `tname` of a bound type, sets the metamethods `meta` (__gc, __close,
 * __tostring, ...) in it, and leaves the stack as it was. Its __index is the table at stack index `methods`
 * (the module table, so that m:area() and mesh.area(m) are the same function) or, when `index` is not
 * NULL, the closure of `index` with that table as upvalue 1 (for a type that also has fields). */
void bl_newclass(lua_State *L, const char *tname, int methods, const luaL_Reg *meta, lua_CFunction index);

/* Boxes: the userdata of a bound object holds one pointer to its core object, NULL once closed (liolib's
 * luaL_Stream). bl_newbox pushes a closed box with the metatable `tname` and `nuvalue` user values, for the
 * caller to fill: nothing is half-made if a later step fails. */
void **bl_newbox(lua_State *L, const char *tname, int nuvalue);
/* The object in the box at arg; raises like luaL_checkudata when arg is not a `tname`, and "attempt to use
 * a closed mesh" (the last part of tname) once the box is closed. */
void *bl_checkbox(lua_State *L, int arg, const char *tname);
void *bl_tobox(lua_State *L, int arg, const char *tname); /* the same, but NULL once closed (__tostring) */
/* Takes the object out of the box at arg, which stays closed (NULL when it was already): the type's __gc
 * and __close free what this returns, and so are one idempotent function. */
void *bl_closebox(lua_State *L, int arg, const char *tname);

/* Scratch space for n items of `size` bytes (room for one at least, so that n = 0 is no special case),
 * owned by a userdata that it pushes: a raised error frees it, and it lives until the C function returns
 * or the caller pops it. Raises "not enough memory" when n * size overflows. */
void *bl_scratch(lua_State *L, size_t n, size_t size);

/* Pushes nil and msg and returns 2: the outside-world failure (return bl_fail(L, err)). */
int bl_fail(lua_State *L, const char *msg);

/* ---- names, numbers, points and matrices ---- */

/* The index of the string s in lst (NULL-ended), or -1. */
int bl_indexof(const char *const lst[], const char *s);
/* The value at stack index idx, a string of lst, as its index; else raises, for `what` "option", "(option
 * names must be strings, got number)" or "(unknown option 'x' (known: a, b))". */
int bl_toname(lua_State *L, int idx, int arg, const char *const lst[], const char *what);

/* The number at arg, which must be finite: raises "bad argument #arg to 'f' (finite number expected, got
 * nan)". */
double bl_checkfinite(lua_State *L, int arg);

/* Items 1..n of the list at stack index idx into out: numbers (or numeric strings), or raises "bad argument
 * #3 to 'set_field' (value 2 is not a number)" when `item` is "value". The caller checks the list's type and
 * length. */
void bl_tonumbers(lua_State *L, int idx, int arg, size_t n, const char *item, double *out);

/* Points are tables {x, y, z} of 3 finite numbers (numeric strings are taken, as luaL_checknumber takes
 * them; items past the third are not read). */
/* The argument arg, named "point" in the messages: "(point: item 3 is not a finite number)". */
void bl_checkpoint(lua_State *L, int arg, double out[3]);
/* The value at stack index idx, named `what` i in the messages ("face 2: ..."), or `what` when i is 0. */
void bl_topoint(lua_State *L, int idx, int arg, const char *what, lua_Integer i, double out[3]);
/* Items 1..n of the list at stack index idx into out (n by 3), named "<item> i"; the caller checks the
 * list's type and length. */
void bl_topoints(lua_State *L, int idx, int arg, size_t n, const char *item, double *out);

/* 4x4 affine transforms are 4 rows of 4 finite numbers, or 16 numbers row by row, read into out
 * (row-major); the last row must be 0 0 0 1. bl_checkmatrix4 reads the argument arg and raises "bad
 * argument #2 to 'transform' (4x4 matrix expected (4 rows of 4, or 16 numbers))". */
void bl_checkmatrix4(lua_State *L, int arg, double out[16]);

/* ---- results ---- */

void bl_pushnumbers(lua_State *L, const double *v, size_t n); /* a new list of the n numbers of v */
void bl_pushpoint(lua_State *L, const double p[3]);          /* a new table {x, y, z} */
void bl_pushpoints(lua_State *L, const double *p, size_t n); /* a new list of n points; p is n by 3 */
void bl_pushmatrix4(lua_State *L, const double M[16]);       /* a new table of 4 rows of 4; M is row-major */
void bl_pushstrings(lua_State *L, const char *const lst[]);  /* a new list of the strings of lst, NULL-ended */
/* Pushes and returns the strings of lst (NULL-ended) joined by ", ", each between two `quote` characters
 * unless quote is 0: the "(known: a, b)" of a message. */
const char *bl_pushjoined(lua_State *L, const char *const lst[], char quote);

/* Fields of the table on top of the stack: t[name] = v. */
void bl_setnumber(lua_State *L, const char *name, double v);
void bl_setinteger(lua_State *L, const char *name, lua_Integer v);
void bl_setboolean(lua_State *L, const char *name, int v);
void bl_setstring(lua_State *L, const char *name, const char *v);

/* ---- options tables ---- */

/* The options table is the argument arg, which may be none or nil: then every getter returns its default
 * (or 0, "absent"). The getters raise "bad argument #arg to 'f' (option 'name': number expected, got
 * string)". */
void bl_checkoptions(lua_State *L, int arg, const char *const known[]); /* raises on a name not in known */
/* Pushes opts[name] (nil when there is no options table) and returns its type: for an option that no
 * getter below reads. */
int bl_getoption(lua_State *L, int arg, const char *name);
double bl_optnumber(lua_State *L, int arg, const char *name, double def); /* a finite number */
lua_Integer bl_optinteger(lua_State *L, int arg, const char *name, lua_Integer def);
/* bl_optinteger for a C int: a value outside int's range raises (a cast would turn 2^32 + 1 into 1). */
int bl_optint(lua_State *L, int arg, const char *name, int def);
int bl_optboolean(lua_State *L, int arg, const char *name, int def);
/* The string stays valid while the options table lives. */
const char *bl_optstring(lua_State *L, int arg, const char *name, const char *def);
/* One of the strings of `lst` (NULL-ended), returned as its index (like luaL_checkoption, for an option
 * field); def is one of them. */
int bl_optchoice(lua_State *L, int arg, const char *name, const char *def, const char *const lst[]);
/* opts[name] as a range {min, max} of finite numbers with min < max, into out; returns 0, and leaves out as
 * it was, when the option is absent. Raises "(option 'range': min must be below max)". */
int bl_optrange(lua_State *L, int arg, const char *name, double out[2]);
/* opts[name] as a 4x4 affine transform (see bl_checkmatrix4), into out; returns 0, and leaves out as it
 * was, when the option is absent. The messages begin "option 'name': ". */
int bl_optmatrix4(lua_State *L, int arg, const char *name, double out[16]);

#endif
