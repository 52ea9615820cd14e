/* repl: the loop that reads a chunk, runs it and prints its values (see repl.h). */
#include "repl/repl.h"

#include <lauxlib.h>
#include <stdlib.h>
#include <string.h>

#include "repl/line.h"
#include "repl/run.h"
#include "repl/show.h"

#define DEFAULT_PROMPT(first) ((first) ? "> " : ">> ")
#define CHUNKNAME "=stdin"

enum { CHUNK_EOF = -1, CHUNK_CANCEL = -2 };

/* A syntax error that ends at <eof> means the chunk is not finished yet: pops the message and says so. */
static int is_incomplete(lua_State *L, int status) {
  static const char mark[] = "<eof>";
  size_t len, n = sizeof mark - 1;
  if (status != LUA_ERRSYNTAX) return 0;
  const char *msg = lua_tolstring(L, -1, &len);
  if (len < n || strcmp(msg + len - n, mark) != 0) return 0;
  lua_pop(L, 1);
  return 1;
}

/* In protected mode: reading a global may run __index (a strict mode), and tostring runs __tostring. */
static int prompt_of(lua_State *L) {
  int first = lua_toboolean(L, 1);
  if (lua_getglobal(L, first ? "_PROMPT" : "_PROMPT2") == LUA_TNIL)
    lua_pushstring(L, DEFAULT_PROMPT(first));
  else
    luaL_tolstring(L, -1, NULL);
  return 1;
}

/* Pushes the prompt: the global _PROMPT (_PROMPT2 for a chunk's next line) through tostring, as lua does,
 * or the default when it is nil. A prompt that cannot be made is reported and the default used, so that a
 * broken __tostring does not end the session. */
static const char *push_prompt(lua_State *L, int first) {
  lua_pushcfunction(L, prompt_of);
  lua_pushboolean(L, first);
  if (run_report(L, lua_pcall(L, 1, 1, 0)) != LUA_OK) lua_pushstring(L, DEFAULT_PROMPT(first));
  return lua_tostring(L, -1);
}

/* Reads a line and pushes it; CHUNK_EOF or CHUNK_CANCEL when there is none. "=x" is lua 5.1's "return x". */
static int push_line(lua_State *L, int first) {
  char *line = NULL;
  line_status st = line_read(push_prompt(L, first), &line);
  lua_pop(L, 1);
  if (st != LINE_OK) return st == LINE_EOF ? CHUNK_EOF : CHUNK_CANCEL;
  if (first && line[0] == '=') lua_pushfstring(L, "return %s", line + 1);
  else lua_pushstring(L, line);
  free(line);
  return LUA_OK;
}

/* The line on top as an expression ("return line"): the function replaces the line, or nothing changes. */
static int load_as_expression(lua_State *L) {
  const char *line = lua_tostring(L, -1);
  const char *chunk = lua_pushfstring(L, "return %s;", line);
  int status = luaL_loadbuffer(L, chunk, strlen(chunk), CHUNKNAME);
  lua_remove(L, -2);
  if (status == LUA_OK) {
    line_remember(line);
    lua_remove(L, -2);
  } else {
    lua_pop(L, 1);
  }
  return status;
}

/* The line on top as statements, reading more lines while the chunk is incomplete. Replaces the text by
 * the function, or by the error message; returns a load status, CHUNK_EOF or CHUNK_CANCEL. */
static int load_as_statements(lua_State *L) {
  for (;;) {
    size_t len;
    const char *chunk = lua_tolstring(L, -1, &len);
    int status = luaL_loadbuffer(L, chunk, len, CHUNKNAME);
    if (!is_incomplete(L, status)) {
      line_remember(chunk);
      lua_remove(L, -2);
      return status;
    }
    int more = push_line(L, 0);
    if (more != LUA_OK) { /* Ctrl-C or Ctrl-D drops the unfinished chunk */
      lua_pop(L, 1);
      return more;
    }
    lua_pushliteral(L, "\n");
    lua_insert(L, -2);
    lua_concat(L, 3);
  }
}

/* Pushes the function of the next chunk (or its error message); returns its load status, CHUNK_EOF or
 * CHUNK_CANCEL (with nothing pushed). */
static int load_chunk(lua_State *L) {
  int status = push_line(L, 1);
  if (status != LUA_OK) return status;
  if (load_as_expression(L) == LUA_OK) return LUA_OK;
  return load_as_statements(L);
}

/* The values to print: a table in its short form (show.h), where print would write its address. */
static int print_shown(lua_State *L) {
  int n = lua_gettop(L);
  for (int i = 1; i <= n; i++)
    if (show_table(L, i)) lua_replace(L, i);
  lua_getglobal(L, "print");
  lua_insert(L, 1);
  lua_call(L, n, 0);
  return 0;
}

/* Prints the values a chunk returned with the global print, as lua does, but for tables. */
static void print_results(lua_State *L, int base) {
  int n = lua_gettop(L) - base;
  if (n == 0) return;
  luaL_checkstack(L, LUA_MINSTACK, "too many results to print");
  lua_pushcfunction(L, print_shown);
  lua_insert(L, base + 1);
  if (lua_pcall(L, n, 0, 0) != LUA_OK)
    run_message(lua_pushfstring(L, "error calling 'print' (%s)", lua_tostring(L, -1)));
}

void repl_run(lua_State *L) {
  line_open(L);
  int status, base = lua_gettop(L); /* a chunk's results are what it leaves above base */
  while ((status = load_chunk(L)) != CHUNK_EOF) {
    if (status == CHUNK_CANCEL) continue;
    if (status == LUA_OK) status = run_call(L, 0, LUA_MULTRET);
    if (status == LUA_OK) print_results(L, base);
    else run_report(L, status);
    lua_settop(L, base);
  }
  lua_writeline();
  line_close();
}
