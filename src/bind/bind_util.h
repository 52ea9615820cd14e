/* bind_util: argument checks and conversions shared by every binding in src/bind.
 *
 * Convention (also in the man page): a failure of the outside world (a missing or unreadable file) returns
 * nil and a message; misuse (a wrong argument type, an impossible option) raises an error. */
#ifndef BONELAB_BIND_UTIL_H
#define BONELAB_BIND_UTIL_H

#include <lua.h>
#include <lauxlib.h>
#include <stddef.h>

/* Makes (or finds) the metatable `tname` of a bound type, sets the metamethods `meta` (__gc, __close,
 * __tostring, ...) in it, and leaves the stack as it was. Its __index is the table at index `methods` (the
 * module table, so that m:area() and mesh.area(m) are the same function) or, when `index` is not NULL, the
 * closure of `index` with that table as upvalue 1 (for a type that also has fields). */
void bl_newclass(lua_State *L, const char *tname, int methods, const luaL_Reg *meta, lua_CFunction index);

/* Returns the usual outside-world failure: pushes nil and msg, returns 2. */
int bl_fail(lua_State *L, const char *msg);

/* Boxes: the userdata of a bound object holds one pointer to its core object, NULL once closed (liolib's
 * luaL_Stream). bl_newbox pushes a closed box of type tname with nuvalue user values, for the caller to fill:
 * nothing is half-made if a later step fails. */
void **bl_newbox(lua_State *L, const char *tname, int nuvalue);
/* The object in the box at arg; raises like luaL_checkudata for another type, and "attempt to use a closed
 * mesh" (tname's last part) once the box is closed. */
void *bl_checkbox(lua_State *L, int arg, const char *tname);
void *bl_tobox(lua_State *L, int arg, const char *tname); /* the same, but NULL once closed */
/* Takes the object out of the box at arg, which stays closed (NULL when it was already): the type's __gc
 * and __close free what this returns, and so are one idempotent function. */
void *bl_closebox(lua_State *L, int arg, const char *tname);

/* Scratch space for n items of `size` bytes (room for one at least, so that n = 0 is no special case),
 * owned by a userdata that it pushes: a raised error frees it, and it lives until the C function returns
 * or the caller pops it. Raises "not enough memory" when n * size overflows. */
void *bl_scratch(lua_State *L, size_t n, size_t size);

/* Reads a finite number: raises "bad argument #arg to 'f' (finite number expected, got nan)". */
double bl_checkfinite(lua_State *L, int arg);

/* Items 1..n of the list at stack index idx (argument arg) into out, numbers (or numeric strings), or
 * raises "bad argument #3 to 'set_field' (value 2 is not a number)" (`item` is "value"); the caller checks
 * the list's type and length. */
void bl_tonumbers(lua_State *L, int idx, int arg, size_t n, const char *item, double *out);

/* Points: tables {x, y, z} of 3 finite numbers (numeric strings are taken, as luaL_checknumber takes them;
 * items past the third are not read). A bad point raises an error of argument `arg` that names it:
 * "bad argument #2 to 'deform' (point 2: item 3 is not a finite number)". */
/* The argument arg, named "point". */
void bl_checkpoint(lua_State *L, int arg, double out[3]);
/* The value at stack index idx (an item or a field of argument arg), named `what` i ("face 2"), or `what`
 * alone when i is 0. */
void bl_topoint(lua_State *L, int idx, int arg, const char *what, lua_Integer i, double out[3]);
/* Items 1..n of the list at stack index idx into out (n by 3), named "<item> i"; the caller checks the
 * list's type and length. */
void bl_topoints(lua_State *L, int idx, int arg, size_t n, const char *item, double *out);
/* Fields of the table on top of the stack: t[name] = v. */
void bl_setnumber(lua_State *L, const char *name, double v);
void bl_setinteger(lua_State *L, const char *name, lua_Integer v);
void bl_setboolean(lua_State *L, const char *name, int v);
void bl_setstring(lua_State *L, const char *name, const char *v);

void bl_pushnumbers(lua_State *L, const double *v, size_t n); /* a new list of n numbers */
void bl_pushstrings(lua_State *L, const char *const lst[]);  /* a new list of the strings of lst, NULL-ended */
/* Pushes and returns the strings of lst (NULL-ended) joined by ", ", each between two `quote` characters
 * unless quote is 0: the "(known: a, b)" of a message. */
const char *bl_pushjoined(lua_State *L, const char *const lst[], char quote);
void bl_pushpoint(lua_State *L, const double p[3]);          /* a new table {x, y, z} */
void bl_pushpoints(lua_State *L, const double *p, size_t n); /* a new list of n points; p is n by 3 */

/* opts[name] as a range {min, max} of finite numbers, min < max, into out: returns 0, and leaves out as it
 * was, when the option is absent. Raises "bad argument #3 to 'save' (option 'range': min must be below max)". */
int bl_optrange(lua_State *L, int arg, const char *name, double out[2]);

/* 4x4 affine transforms: 4 rows of 4 finite numbers, or 16 row by row, into out (row-major); the last row
 * must be 0 0 0 1. Raises "bad argument #2 to 'transform' (4x4 matrix expected (4 rows of 4, or 16 numbers))". */
void bl_checkmatrix4(lua_State *L, int arg, double out[16]);
/* opts[name] of the options table at arg as such a matrix: returns 0, and leaves out as it was, when the option
 * is absent; the messages begin "option 'name': ". */
int bl_optmatrix4(lua_State *L, int arg, const char *name, double out[16]);
void bl_pushmatrix4(lua_State *L, const double M[16]); /* a new table of 4 rows of 4 */

/* Options tables. `arg` may be none or nil (then every getter returns its default). The getters raise
 * "bad argument #arg to 'f' (option 'name': number expected, got string)". */
void bl_checkoptions(lua_State *L, int arg, const char *const known[]); /* raises on an unknown option */
/* Pushes opts[name] (nil when arg is none or nil) and returns its type, for an option no getter reads. */
int bl_getoption(lua_State *L, int arg, const char *name);
double bl_optnumber(lua_State *L, int arg, const char *name, double def);
lua_Integer bl_optinteger(lua_State *L, int arg, const char *name, lua_Integer def);
/* bl_optinteger for a C int: a value outside int's range raises (a cast would turn 2^32 + 1 into 1). */
int bl_optint(lua_State *L, int arg, const char *name, int def);
int bl_optboolean(lua_State *L, int arg, const char *name, int def);
const char *bl_optstring(lua_State *L, int arg, const char *name, const char *def);
/* One of the strings of `lst`, returned as its index (like luaL_checkoption, for an option field). */
int bl_optchoice(lua_State *L, int arg, const char *name, const char *def, const char *const lst[]);

#endif
