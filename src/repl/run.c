/* run: chunks under lua_pcall, with a traceback and a Ctrl-C that stops the chunk (see run.h). */
#include "repl/run.h"

#include <lauxlib.h>
#include <lualib.h> /* LUA_VERSUFFIX */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The state whose running chunk SIGINT stops. One program, one state: a global is the only way a signal
 * handler can reach it. */
static lua_State *running;

/* Installed by the handler; runs at the chunk's next call, return or instruction, where raising is safe. */
static void stop_hook(lua_State *L, lua_Debug *ar) {
  (void)ar;
  lua_sethook(L, NULL, 0, 0);
  luaL_error(L, "interrupted!");
}

/* lua_sethook is the one Lua function that is safe in a signal handler. The default action comes back
 * first, so a second Ctrl-C still ends a program stuck in C code that never reaches the hook. */
static void on_sigint(int sig) {
  signal(sig, SIG_DFL);
  lua_sethook(running, stop_hook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKCOUNT, 1);
}

/* SIGTERM (a kill, the end of a session, the parent of a worker gone) stops the chunk as Ctrl-C does, so a
 * run ends its workers and says what it kept instead of vanishing. */
static void set_sigint(void (*handler)(int), struct sigaction old[2]) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old[0]);
  sigaction(SIGTERM, &sa, &old[1]);
}

/* Message handler: the message (or what __tostring makes of a non-string error) plus a traceback. */
static int traceback(lua_State *L) {
  const char *msg = lua_tostring(L, 1);
  if (msg == NULL) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
    msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  luaL_traceback(L, L, msg, 1);
  return 1;
}

int run_call(lua_State *L, int narg, int nres) {
  int base = lua_gettop(L) - narg;
  lua_pushcfunction(L, traceback);
  lua_insert(L, base);
  struct sigaction before[2]; /* the REPL's, between chunks; else the default */
  running = L;
  set_sigint(on_sigint, before);
  int status = lua_pcall(L, narg, nres, base);
  sigaction(SIGINT, &before[0], NULL);
  sigaction(SIGTERM, &before[1], NULL);
  if (lua_gethook(L) == stop_hook) lua_sethook(L, NULL, 0, 0); /* a Ctrl-C just as the chunk ended */
  lua_remove(L, base);
  return status;
}

void run_message(const char *msg) {
  fprintf(stderr, "%s: %s\n", RUN_PROGNAME, msg);
  fflush(stderr);
}

int run_report(lua_State *L, int status) {
  if (status != LUA_OK) {
    const char *msg = lua_tostring(L, -1);
    run_message(msg ? msg : "(error object is not a string)");
    lua_pop(L, 1);
  }
  return status;
}

/* Runs the chunk just loaded (status is the load's), and reports either failure. */
static int run_loaded(lua_State *L, int status) {
  if (status == LUA_OK) status = run_call(L, 0, 0);
  return run_report(L, status);
}

int run_string(lua_State *L, const char *chunk, const char *chunkname) {
  return run_loaded(L, luaL_loadbuffer(L, chunk, strlen(chunk), chunkname));
}

int run_file(lua_State *L, const char *path) {
  return run_loaded(L, luaL_loadfile(L, path));
}

int run_library(lua_State *L, const char *spec) {
  const char *eq = strchr(spec, '=');
  const char *modname = eq ? eq + 1 : spec;
  lua_getglobal(L, "require");
  lua_pushstring(L, modname);
  int status = run_call(L, 1, 1);
  if (status == LUA_OK) {
    if (eq) lua_pushlstring(L, spec, (size_t)(eq - spec));
    else lua_pushstring(L, spec);
    lua_insert(L, -2);
    lua_setglobal(L, lua_tostring(L, -2));
    lua_pop(L, 1);
  }
  return run_report(L, status);
}

/* The versioned name first, as lua reads LUA_INIT_5_4 before LUA_INIT; the chunk is named for the variable
 * it came from, so an error in it says which one ("BONELAB_INIT_5_4:1: ..."). */
int run_init(lua_State *L) {
  const char *name = "=" RUN_INIT_VAR LUA_VERSUFFIX;
  const char *init = getenv(name + 1);
  if (init == NULL) {
    name = "=" RUN_INIT_VAR;
    init = getenv(name + 1);
  }
  if (init == NULL) return LUA_OK;
  if (init[0] == '@') return run_file(L, init + 1);
  return run_string(L, init, name);
}
