/* completion: readline's rl_attempted_completion_function for Lua (see completion.h). */
#include "repl/completion.h"

#include <lauxlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/readline.h>

#include "repl/words.h"

#define MAX_CHAIN 16 /* __index tables followed: a bound on cycles */

static lua_State *state;

/* The candidates of one completion, handed to readline one by one by the generator. */
typedef struct candidates {
  char **items;
  size_t n, cap, next;
} candidates;

static candidates found;

static void add_candidate(const char *s, size_t len) {
  if (found.n == found.cap) {
    size_t cap = found.cap ? 2 * found.cap : 32;
    char **items = realloc(found.items, cap * sizeof *items);
    if (items == NULL) return;
    found.items = items;
    found.cap = cap;
  }
  char *copy = malloc(len + 1);
  if (copy == NULL) return;
  memcpy(copy, s, len);
  copy[len] = '\0';
  found.items[found.n++] = copy;
}

static void clear_candidates(void) {
  for (size_t i = found.next; i < found.n; i++) free(found.items[i]);
  free(found.items);
  memset(&found, 0, sizeof found);
}

/* Replaces the value on top by its metatable's __index, read raw; returns 0 (and pops it) when there is
 * none or it is a function, whose results could only be known by calling it. */
static int next_in_chain(lua_State *L) {
  if (!lua_getmetatable(L, -1)) {
    lua_pop(L, 1);
    return 0;
  }
  lua_pushliteral(L, "__index");
  lua_rawget(L, -2);
  lua_replace(L, -3);
  lua_pop(L, 1);
  if (lua_type(L, -1) == LUA_TTABLE || lua_type(L, -1) == LUA_TUSERDATA) return 1;
  lua_pop(L, 1);
  return 0;
}

/* Replaces the value on top by its field key: the raw field of a table, else the same field of its
 * __index chain; nil when there is none. */
static void get_field(lua_State *L, const char *key, size_t len) {
  for (int depth = 0; depth < MAX_CHAIN; depth++) {
    if (lua_type(L, -1) == LUA_TTABLE) {
      lua_pushlstring(L, key, len);
      lua_rawget(L, -2);
      if (!lua_isnil(L, -1)) {
        lua_remove(L, -2);
        return;
      }
      lua_pop(L, 1);
    }
    if (!next_in_chain(L)) {
      lua_pushnil(L);
      return;
    }
  }
  lua_pop(L, 1);
  lua_pushnil(L);
}

/* Adds "<head><key><suffix>" for each string key of the table on top that starts with prefix; a function
 * gets "(" so the call can be typed at once. Methods (after ':') must be functions. */
static void add_keys(lua_State *L, const char *head, size_t hlen, const char *prefix, int methods) {
  size_t plen = strlen(prefix);
  lua_pushnil(L);
  while (lua_next(L, -2)) {
    size_t klen;
    const char *key = lua_type(L, -2) == LUA_TSTRING ? lua_tolstring(L, -2, &klen) : NULL;
    int is_function = lua_type(L, -1) == LUA_TFUNCTION;
    if (key && words_is_name(key, klen) && strncmp(key, prefix, plen) == 0 && (is_function || !methods)) {
      luaL_Buffer b;
      luaL_buffinit(L, &b);
      luaL_addlstring(&b, head, hlen);
      luaL_addlstring(&b, key, klen);
      if (is_function) luaL_addchar(&b, '(');
      luaL_pushresult(&b);
      size_t n;
      const char *s = lua_tolstring(L, -1, &n);
      add_candidate(s, n);
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
}

/* The keys of the value on top and of its __index chain; pops the value. */
static void add_chain_keys(lua_State *L, const char *head, size_t hlen, const char *prefix, int methods) {
  for (int depth = 0; depth < MAX_CHAIN; depth++) {
    if (lua_type(L, -1) == LUA_TTABLE) add_keys(L, head, hlen, prefix, methods);
    if (!next_in_chain(L)) return;
  }
  lua_pop(L, 1);
}

static void add_keywords(const char *prefix) {
  for (const char *const *k = words_reserved; *k; k++)
    if (strncmp(*k, prefix, strlen(prefix)) == 0) add_candidate(*k, strlen(*k));
}

/* Pushes the value that the path text[0..len) ("a.b.c") names, starting from the globals. */
static void push_path(lua_State *L, const char *text, size_t len) {
  lua_pushglobaltable(L);
  size_t start = 0;
  for (size_t i = 0; i <= len; i++) {
    if (i < len && text[i] != '.') continue;
    if (!words_is_name(text + start, i - start)) {
      lua_pop(L, 1);
      lua_pushnil(L);
      return;
    }
    get_field(L, text + start, i - start);
    start = i + 1;
  }
}

/* In protected mode, so that a memory error cannot unwind through readline. Argument: the word. */
static int collect(lua_State *L) {
  const char *text = lua_touserdata(L, 1);
  const char *sep = strrchr(text, '.');
  const char *colon = strrchr(text, ':');
  if (colon && (!sep || colon > sep)) sep = colon;
  if (sep == NULL) {
    add_keywords(text);
    lua_pushglobaltable(L);
    add_chain_keys(L, "", 0, text, 0);
    return 0;
  }
  if (colon && colon != sep) return 0; /* "a:b.c" is no expression */
  push_path(L, text, (size_t)(sep - text));
  add_chain_keys(L, text, (size_t)(sep - text) + 1, sep + 1, *sep == ':');
  return 0;
}

static char *generate(const char *text, int state_) {
  (void)text;
  (void)state_;
  return found.next < found.n ? found.items[found.next++] : NULL; /* readline frees it */
}

static char **complete(const char *text, int start, int end) {
  (void)start;
  (void)end;
  if (rl_completion_quote_character) return NULL; /* inside a string: readline's file names */
  rl_attempted_completion_over = 1;
  rl_completion_append_character = '\0';
  int top = lua_gettop(state);
  lua_pushcfunction(state, collect);
  lua_pushlightuserdata(state, (void *)text);
  lua_pcall(state, 1, 0, 0); /* on a memory error, the candidates found so far */
  lua_settop(state, top);
  char **matches = found.n ? rl_completion_matches(text, generate) : NULL;
  clear_candidates();
  return matches;
}

/* '.' and ':' are not word breaks, so "a.b.c" and "m:vo" are one word. */
static char lua_breaks[] = " \t\n\"'`@$><=;|&{}()[],+-*/%^~#";
static char string_breaks[] = " \t\n";

/* Inside a string only the quote starts the word, so a path ("/data/femur.stl", "~/scans") stays whole
 * though '/' and '~' are Lua operators: readline would skip such a first character as a word break. */
static char *word_breaks(void) {
  char quote = 0;
  for (int i = 0; i < rl_point && rl_line_buffer[i]; i++) {
    char c = rl_line_buffer[i];
    if (quote && c == '\\') i++;
    else if (quote && c == quote) quote = 0;
    else if (!quote && (c == '"' || c == '\'')) quote = c;
  }
  return quote ? string_breaks : lua_breaks;
}

void completion_install(lua_State *L) {
  state = L;
  rl_attempted_completion_function = complete;
  rl_completion_word_break_hook = word_breaks;
  rl_completer_word_break_characters = lua_breaks;
  rl_completer_quote_characters = "\"'";
}
