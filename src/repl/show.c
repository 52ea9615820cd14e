/* show: the REPL's short form of a table (see show.h). Every piece is a string on the Lua stack, so that
 * an error on the way (a __tostring that raises, memory) leaks nothing. Widths count bytes. */
#include "repl/show.h"

#include <lauxlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "repl/words.h"

/* A string or a tostring is cut to fit only in this many columns or more; in fewer, "<func...>" would say
 * nothing, and the table around it is cut instead. */
#define CUT_WIDTH 16

/* The entries of a table in the order shown: t[1], t[2], ... up to the first nil, then the other keys. */
typedef struct entries {
  int table, keys; /* stack indices: the table, and the list of its other keys, sorted */
  lua_Integer nseq, total;
} entries;

typedef struct sort_key {
  int rank;         /* numbers, strings, booleans, anything else */
  lua_Number num;   /* a number's value, a boolean's 0 or 1 */
  const char *s;    /* a string's bytes, kept alive by the list of keys */
  size_t len;
  lua_Integer slot; /* where it is in the list; the order among keys of the last rank */
} sort_key;

static int compare_keys(const void *pa, const void *pb) {
  const sort_key *a = pa, *b = pb;
  if (a->rank != b->rank) return a->rank < b->rank ? -1 : 1;
  if (a->rank == 1) {
    int c = memcmp(a->s, b->s, a->len < b->len ? a->len : b->len);
    if (c != 0) return c;
    if (a->len != b->len) return a->len < b->len ? -1 : 1;
  } else if (a->num != b->num) {
    return a->num < b->num ? -1 : 1;
  }
  return (a->slot > b->slot) - (a->slot < b->slot);
}

static void describe_key(lua_State *L, int idx, lua_Integer slot, sort_key *k) {
  int type = lua_type(L, idx);
  k->rank = type == LUA_TNUMBER ? 0 : type == LUA_TSTRING ? 1 : type == LUA_TBOOLEAN ? 2 : 3;
  k->num = type == LUA_TNUMBER ? lua_tonumber(L, idx) : type == LUA_TBOOLEAN ? lua_toboolean(L, idx) : 0;
  k->s = type == LUA_TSTRING ? lua_tolstring(L, idx, &k->len) : NULL;
  if (k->s == NULL) k->len = 0;
  k->slot = slot;
}

/* Pushes the list of the keys of the table t other than 1..nseq, sorted; returns how many there are. */
static lua_Integer push_sorted_keys(lua_State *L, int t, lua_Integer nseq) {
  lua_newtable(L); /* in lua_next's order */
  int found = lua_gettop(L);
  lua_Integer m = 0;
  lua_pushnil(L);
  while (lua_next(L, t)) {
    lua_pop(L, 1);
    if (lua_isinteger(L, -1) && lua_tointeger(L, -1) >= 1 && lua_tointeger(L, -1) <= nseq) continue;
    lua_pushvalue(L, -1);
    lua_rawseti(L, found, ++m);
  }
  sort_key *keys = lua_newuserdatauv(L, (size_t)m * sizeof *keys, 0); /* scratch the GC frees */
  for (lua_Integer j = 1; j <= m; j++) {
    lua_rawgeti(L, found, j);
    describe_key(L, -1, j, &keys[j - 1]);
    lua_pop(L, 1);
  }
  qsort(keys, (size_t)m, sizeof *keys, compare_keys);
  lua_createtable(L, m < 1 << 20 ? (int)m : 1 << 20, 0);
  for (lua_Integer j = 1; j <= m; j++) {
    lua_rawgeti(L, found, keys[j - 1].slot);
    lua_rawseti(L, -2, j);
  }
  lua_replace(L, found);
  lua_pop(L, 1);
  return m;
}

/* Pushes the list of other keys (see entries). */
static void open_entries(lua_State *L, int t, entries *e) {
  e->table = lua_absindex(L, t);
  e->nseq = 0;
  while (lua_rawgeti(L, e->table, e->nseq + 1) != LUA_TNIL) {
    lua_pop(L, 1);
    e->nseq++;
  }
  lua_pop(L, 1);
  e->total = e->nseq + push_sorted_keys(L, e->table, e->nseq);
  e->keys = lua_gettop(L);
}

/* Pushes the key of entry i (counted from 0; nil for one of the sequence) and its value. */
static void push_entry(lua_State *L, const entries *e, lua_Integer i) {
  if (i < e->nseq) {
    lua_pushnil(L);
    lua_rawgeti(L, e->table, i + 1);
  } else {
    lua_rawgeti(L, e->keys, i - e->nseq + 1);
    lua_pushvalue(L, -1);
    lua_rawget(L, e->table);
  }
}

/* "... (N items)" in buf; returns its length. */
static size_t cut_mark(lua_Integer n, char *buf, size_t size) {
  int len = snprintf(buf, size, "... (%lld item%s)", (long long)n, n == 1 ? "" : "s");
  return len > 0 ? (size_t)len : 0;
}

/* Writes byte c of a string as it would be in a Lua literal; returns the length. */
static size_t escape(unsigned char c, char out[8]) {
  if (c == '"' || c == '\\') return (size_t)snprintf(out, 8, "\\%c", c);
  if (c == '\n') return (size_t)snprintf(out, 8, "\\n");
  if (c == '\t') return (size_t)snprintf(out, 8, "\\t");
  if (c == '\r') return (size_t)snprintf(out, 8, "\\r");
  if (c < 32 || c == 127) return (size_t)snprintf(out, 8, "\\%03d", c);
  out[0] = (char)c;
  return 1;
}

static int is_continuation(char c) {
  return ((unsigned char)c & 0xC0) == 0x80;
}

/* The length of the escaped bytes s[i..j), and j: the end of the UTF-8 character at i. */
static size_t escaped_char(const char *s, size_t len, size_t i, size_t *j) {
  char esc[8];
  size_t n = escape((unsigned char)s[i], esc);
  for (*j = i + 1; *j < len && is_continuation(s[*j]); (*j)++) n += escape((unsigned char)s[*j], esc);
  return n;
}

/* Pushes the string at idx quoted; one longer than width (at least CUT_WIDTH) is cut, with "..." before
 * the closing quote, between UTF-8 characters. Returns whether it was cut. */
static int push_quoted(lua_State *L, int idx, size_t width) {
  size_t len, full = 2, j;
  const char *s = lua_tolstring(L, idx, &len);
  for (size_t i = 0; i < len; i = j) full += escaped_char(s, len, i, &j);
  int cut = full > width && width >= CUT_WIDTH;
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  luaL_addchar(&b, '"');
  size_t used = 2;
  for (size_t i = 0; i < len; i = j) {
    size_t n = escaped_char(s, len, i, &j);
    if (cut && used + n + 3 > width) {
      luaL_addstring(&b, "...");
      break;
    }
    char esc[8];
    for (size_t k = i; k < j; k++) luaL_addlstring(&b, esc, escape((unsigned char)s[k], esc));
    used += n;
  }
  luaL_addchar(&b, '"');
  luaL_pushresult(&b);
  return cut;
}

/* Pushes "<tostring(v)>" of the value at idx: its first line, cut to width when that is at least
 * CUT_WIDTH. Returns whether it was cut to the width. */
static int push_bracketed(lua_State *L, int idx, size_t width) {
  size_t len;
  const char *s = luaL_tolstring(L, idx, &len);
  size_t n = strcspn(s, "\n");
  int more = n < len, cut = 0;
  if (n + 2 > width && width >= CUT_WIDTH) {
    n = width - 5;
    while (n > 0 && is_continuation(s[n])) n--;
    more = cut = 1;
  }
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  luaL_addchar(&b, '<');
  luaL_addlstring(&b, s, n);
  if (more) luaL_addstring(&b, "...");
  luaL_addchar(&b, '>');
  luaL_pushresult(&b);
  lua_remove(L, -2);
  return cut;
}

static int has_tostring(lua_State *L, int idx) {
  if (luaL_getmetafield(L, idx, "__tostring") == LUA_TNIL) return 0;
  lua_pop(L, 1);
  return 1;
}

static int push_brief(lua_State *L, int idx, int depth, size_t width);

/* Pushes "name = " for a key that is a name, "[key] = " for another one, "" for nil (the sequence). */
static void push_key_text(lua_State *L, int k) {
  size_t len;
  k = lua_absindex(L, k);
  if (lua_isnil(L, k)) {
    lua_pushliteral(L, "");
    return;
  }
  if (lua_type(L, k) == LUA_TSTRING) {
    const char *s = lua_tolstring(L, k, &len);
    if (words_is_name(s, len) && !words_is_reserved(s, len)) {
      lua_pushfstring(L, "%s = ", s);
      return;
    }
  }
  push_brief(L, k, SHOW_DEPTH, SHOW_WIDTH);
  lua_pushfstring(L, "[%s] = ", lua_tostring(L, -1));
  lua_remove(L, -2);
}

/* Pushes "key = value" for entry i, in width columns. Returns whether something was cut. */
static int push_item(lua_State *L, const entries *e, lua_Integer i, int depth, size_t width) {
  push_entry(L, e, i);
  push_key_text(L, -2);
  size_t klen = lua_rawlen(L, -1);
  int cut = push_brief(L, -2, depth, width > klen ? width - klen : 0);
  lua_concat(L, 2);
  lua_replace(L, -3);
  lua_pop(L, 1);
  return cut;
}

/* Pushes the table t on one line in width columns, cut with "... (N items)" where it does not fit; its
 * values are at depth. Returns whether something was cut to the width. */
static int push_inline(lua_State *L, int t, int depth, size_t width) {
  luaL_checkstack(L, 24, "table too deep to show");
  t = lua_absindex(L, t);
  lua_pushnil(L);
  if (!lua_next(L, t)) {
    lua_pushliteral(L, "{}");
    return 0;
  }
  lua_pop(L, 2);
  if (depth >= SHOW_DEPTH) {
    lua_pushliteral(L, "{...}");
    return 0;
  }
  entries e;
  open_entries(L, t, &e);
  char mark[48];
  size_t mlen = cut_mark(e.total, mark, sizeof mark);
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  luaL_addchar(&b, '{');
  size_t used = 1;
  int cut = 0;
  for (lua_Integer i = 0; i < e.total; i++) {
    size_t sep = i > 0 ? 2 : 0;
    size_t after = i + 1 < e.total ? 2 + mlen + 1 : 1; /* ", ... (N items)}" must fit after it, or "}" */
    size_t room = width > used + sep + after ? width - used - sep - after : 0;
    if (sep) luaL_addstring(&b, ", ");
    int inner = push_item(L, &e, i, depth + 1, room);
    size_t n = lua_rawlen(L, -1);
    if (n > room) {
      lua_pop(L, 1);
      luaL_addlstring(&b, mark, mlen);
      cut = 1;
      break;
    }
    luaL_addvalue(&b);
    used += sep + n;
    cut |= inner;
  }
  luaL_addchar(&b, '}');
  luaL_pushresult(&b);
  lua_remove(L, e.keys);
  return cut;
}

/* The brief form of a value inside a table, at that depth, in width columns. Returns whether it was cut. */
static int push_brief(lua_State *L, int idx, int depth, size_t width) {
  idx = lua_absindex(L, idx);
  switch (lua_type(L, idx)) {
  case LUA_TSTRING: return push_quoted(L, idx, width);
  case LUA_TNUMBER:
  case LUA_TBOOLEAN:
  case LUA_TNIL: luaL_tolstring(L, idx, NULL); return 0;
  case LUA_TTABLE:
    if (!has_tostring(L, idx)) return push_inline(L, idx, depth, width);
    return push_bracketed(L, idx, width);
  default: return push_bracketed(L, idx, width);
  }
}

/* A list of numbers, strings and booleans: one line however long, since one a line says no more. */
static int is_plain_list(lua_State *L, int t) {
  lua_Integer n = 0;
  for (;; n++) {
    int type = lua_rawgeti(L, t, n + 1);
    lua_pop(L, 1);
    if (type == LUA_TNIL) break;
    if (type != LUA_TNUMBER && type != LUA_TSTRING && type != LUA_TBOOLEAN) return 0;
  }
  lua_pushnil(L);
  while (lua_next(L, t)) {
    int in_list = lua_isinteger(L, -2) && lua_tointeger(L, -2) >= 1 && lua_tointeger(L, -2) <= n;
    lua_pop(L, 1);
    if (!in_list) {
      lua_pop(L, 1);
      return 0;
    }
  }
  return 1;
}

/* One entry a line, at most SHOW_LINES of them. */
static void push_lines(lua_State *L, int t) {
  entries e;
  open_entries(L, t, &e);
  lua_Integer shown = e.total < SHOW_LINES ? e.total : SHOW_LINES;
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  luaL_addstring(&b, "{\n");
  for (lua_Integer i = 0; i < shown; i++) {
    luaL_addstring(&b, "  ");
    push_item(L, &e, i, 1, SHOW_WIDTH - 3); /* the indent and the comma */
    luaL_addvalue(&b);
    luaL_addstring(&b, ",\n");
  }
  if (shown < e.total) {
    char mark[48];
    size_t mlen = cut_mark(e.total, mark, sizeof mark);
    luaL_addstring(&b, "  ");
    luaL_addlstring(&b, mark, mlen);
    luaL_addchar(&b, '\n');
  }
  luaL_addchar(&b, '}');
  luaL_pushresult(&b);
  lua_remove(L, e.keys);
}

int show_table(lua_State *L, int idx) {
  if (lua_type(L, idx) != LUA_TTABLE || has_tostring(L, idx)) return 0;
  idx = lua_absindex(L, idx);
  if (!push_inline(L, idx, 0, SHOW_WIDTH) || is_plain_list(L, idx)) return 1;
  lua_pop(L, 1);
  push_lines(L, idx);
  return 1;
}
