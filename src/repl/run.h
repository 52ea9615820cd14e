/* run: how the program runs Lua chunks, for scripts and for the REPL alike.
 *
 * Every chunk runs under lua_pcall with a traceback handler, and with SIGINT and SIGTERM turned into a Lua
 * error ("interrupted!") raised inside the chunk, so Ctrl-C stops the chunk and not the program. Messages go to
 * stderr as "bonelab: message". Each function returns a lua_pcall status (LUA_OK on success). */
#ifndef BONELAB_REPL_RUN_H
#define BONELAB_REPL_RUN_H

#include <lua.h>

#define RUN_PROGNAME "bonelab"
#define RUN_INIT_VAR "BONELAB_INIT"

/* Calls the function below the narg arguments on top of the stack, like lua_pcall(L, narg, nres, h) with a
 * handler h that appends a traceback to the message. */
int run_call(lua_State *L, int narg, int nres);

/* After a failed load or call: prints the message on top of the stack and pops it. Returns status. */
int run_report(lua_State *L, int status);
void run_message(const char *msg);

int run_string(lua_State *L, const char *chunk, const char *chunkname);
int run_file(lua_State *L, const char *path); /* NULL: standard input */

/* -l: spec is "mod" (sets the global mod) or "g=mod" (sets the global g) to require(mod). */
int run_library(lua_State *L, const char *spec);

/* BONELAB_INIT_5_4, else BONELAB_INIT, as lua does LUA_INIT_5_4 and LUA_INIT: "@file" runs file, anything
 * else is a chunk. */
int run_init(lua_State *L);
#endif
