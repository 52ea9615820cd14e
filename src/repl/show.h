/* show: the short form in which the REPL echoes a table, where print would write its address:
 *
 *   > m:check()                              > {3, 1, 2, x = {y = {z = {1}}}}
 *   {                                        {3, 1, 2, x = {y = {z = {...}}}}
 *     boundary_edges = 0,
 *     closed = true,
 *     ...
 *   }
 *
 * The array part comes first, in order, then the other keys sorted (numbers, then strings, then the rest).
 * A table that fits in SHOW_WIDTH columns takes one line, any other one line per entry, at most
 * SHOW_LINES of them; a list of numbers or strings stays on one line. Nested tables are written on one
 * line, cut to the width with "... (N items)", and tables deeper than SHOW_DEPTH as {...}. Other values
 * inside a table: strings quoted, numbers and booleans as Lua writes them, and anything else (a mesh, a
 * table with __tostring, a function) as <tostring>, its first line. print() itself is not changed. */
#ifndef BONELAB_REPL_SHOW_H
#define BONELAB_REPL_SHOW_H

#include <lua.h>

#define SHOW_WIDTH 80
#define SHOW_LINES 25
#define SHOW_DEPTH 3

/* When the value at idx is a table without __tostring, pushes its short form and returns 1; otherwise
 * pushes nothing and returns 0. May raise (a __tostring of a value inside it, memory). */
int show_table(lua_State *L, int idx);
#endif
