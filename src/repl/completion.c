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
 * none or it is a function, whose results could only be known by calling it (then *opaque is set). */
static int next_in_chain(lua_State *L, int *opaque) {
  if (!lua_getmetatable(L, -1)) {
    lua_pop(L, 1);
    return 0;
  }
  lua_pushliteral(L, "__index");
  lua_rawget(L, -2);
  lua_replace(L, -3);
  lua_pop(L, 1);
  if (lua_type(L, -1) == LUA_TTABLE || lua_type(L, -1) == LUA_TUSERDATA) return 1;
  if (opaque && lua_type(L, -1) == LUA_TFUNCTION) *opaque = 1;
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
    if (!next_in_chain(L, NULL)) {
      lua_pushnil(L);
      return;
    }
  }
  lua_pop(L, 1);
  lua_pushnil(L);
}

/* What the documents say of the type of the value being completed (help.members): the stack indices of
 * its sets of methods, module functions and fields, 0 for a set it does not have. */
typedef struct members {
  int methods, functions, fields;
} members;

static int in_set(lua_State *L, int set, const char *key, size_t len) {
  if (set == 0) return 0;
  lua_pushlstring(L, key, len);
  int in = lua_rawget(L, set) != LUA_TNIL;
  lua_pop(L, 1);
  return in;
}

/* A module function (mesh.box, mesh.load) found in a userdata's __index is no method of it. */
static int is_module_function(lua_State *L, const members *m, const char *key, size_t len) {
  return in_set(L, m->functions, key, len) && !in_set(L, m->methods, key, len);
}

/* Adds "<head><key>", with "(" for a function so the call can be typed at once. */
static void add_name(lua_State *L, const char *head, size_t hlen, const char *key, size_t klen, int call) {
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  luaL_addlstring(&b, head, hlen);
  luaL_addlstring(&b, key, klen);
  if (call) luaL_addchar(&b, '(');
  luaL_pushresult(&b);
  size_t n;
  const char *s = lua_tolstring(L, -1, &n);
  add_candidate(s, n);
  lua_pop(L, 1);
}

/* Adds a candidate for each string key of the table on top that starts with prefix. Methods (after ':')
 * must be functions, and not the module functions that the documents name. */
static void add_keys(lua_State *L, const char *head, size_t hlen, const char *prefix, int methods,
                     const members *m) {
  size_t plen = strlen(prefix);
  lua_pushnil(L);
  while (lua_next(L, -2)) {
    size_t klen;
    const char *key = lua_type(L, -2) == LUA_TSTRING ? lua_tolstring(L, -2, &klen) : NULL;
    int is_function = lua_type(L, -1) == LUA_TFUNCTION;
    if (key && words_is_name(key, klen) && strncmp(key, prefix, plen) == 0 && (is_function || !methods) &&
        !(methods && is_module_function(L, m, key, klen)))
      add_name(L, head, hlen, key, klen, is_function);
    lua_pop(L, 1);
  }
}

/* The keys of the value on top and of its __index chain; pops the value. Returns 1 when the chain ends
 * in an __index function, whose keys only the documents can tell. */
static int add_chain_keys(lua_State *L, const char *head, size_t hlen, const char *prefix, int methods,
                          const members *m) {
  int opaque = 0;
  for (int depth = 0; depth < MAX_CHAIN; depth++) {
    if (lua_type(L, -1) == LUA_TTABLE) add_keys(L, head, hlen, prefix, methods, m);
    if (!next_in_chain(L, &opaque)) return opaque;
  }
  lua_pop(L, 1);
  return 0;
}

/* Adds the names of a documented set that start with prefix (methods with "(" after them). */
static void add_documented(lua_State *L, int set, const char *head, size_t hlen, const char *prefix, int call) {
  if (set == 0) return;
  size_t plen = strlen(prefix);
  lua_pushnil(L);
  while (lua_next(L, set)) {
    size_t klen;
    const char *key = lua_type(L, -2) == LUA_TSTRING ? lua_tolstring(L, -2, &klen) : NULL;
    if (key && strncmp(key, prefix, plen) == 0) add_name(L, head, hlen, key, klen, call);
    lua_pop(L, 1);
  }
}

/* require("bonelab.help").members(x), in protected mode: the documents are Lua. */
static int call_members(lua_State *L) {
  lua_getglobal(L, "require");
  lua_pushliteral(L, "bonelab.help");
  lua_call(L, 1, 1);
  lua_getfield(L, -1, "members");
  lua_pushvalue(L, 1);
  lua_call(L, 1, 1);
  return 1;
}

/* Pushes what the documents say of the type of the value at idx, for a value of a named type (a userdata
 * or a table whose metatable has __name); pushes nil and sets no set otherwise, or when help cannot say. */
static void push_members(lua_State *L, int idx, members *m) {
  memset(m, 0, sizeof *m);
  idx = lua_absindex(L, idx);
  if (luaL_getmetafield(L, idx, "__name") == LUA_TNIL) {
    lua_pushnil(L);
    return;
  }
  lua_pop(L, 1);
  lua_pushcfunction(L, call_members);
  lua_pushvalue(L, idx);
  if (lua_pcall(L, 1, 1, 0) != LUA_OK || !lua_istable(L, -1)) {
    lua_pop(L, 1);
    lua_pushnil(L);
    return;
  }
  int t = lua_gettop(L);
  int *sets[] = {&m->methods, &m->functions, &m->fields};
  const char *names[] = {"methods", "functions", "fields"};
  for (int i = 0; i < 3; i++) {
    if (lua_getfield(L, t, names[i]) == LUA_TTABLE) *sets[i] = lua_gettop(L);
    else lua_pop(L, 1);
  }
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
  members none = {0, 0, 0}, m;
  if (sep == NULL) {
    add_keywords(text);
    lua_pushglobaltable(L);
    add_chain_keys(L, "", 0, text, 0, &none);
    return 0;
  }
  if (colon && colon != sep) return 0; /* "a:b.c" is no expression */
  size_t hlen = (size_t)(sep - text) + 1;
  int method = *sep == ':';
  push_path(L, text, hlen - 1);
  int value = lua_gettop(L);
  push_members(L, value, &m);
  lua_pushvalue(L, value);
  if (add_chain_keys(L, text, hlen, sep + 1, method, &m))
    add_documented(L, method ? m.methods : m.fields, text, hlen, sep + 1, method);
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
