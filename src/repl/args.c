/* args: options of the command line, the global arg, and the options that run code (see args.h). */
#include "repl/args.h"

#include <lauxlib.h>
#include <stdio.h>
#include <string.h>

#include "repl/run.h"

static void fail(args *a, const char *fmt, const char *opt) {
  snprintf(a->message, sizeof a->message, fmt, opt);
  a->error = a->message;
}

/* -e and -l take the rest of their word ("-eprint(1)") or the next one, which may not look like an option. */
static int takes_argument(char **argv, int *i, args *a) {
  if (argv[*i][2] != '\0') return 1;
  if (argv[*i + 1] == NULL || argv[*i + 1][0] == '-') {
    fail(a, "'%s' needs argument", argv[*i]);
    return 0;
  }
  (*i)++;
  return 1;
}

/* One option word at argv[*i]. Returns 0 when it ends the options (a script, "-", "--") or is wrong. */
static int read_option(char **argv, int *i, args *a) {
  const char *w = argv[*i];
  if (w[0] != '-' || w[1] == '\0') {
    a->script = *i; /* a script, or "-" for stdin */
    return 0;
  }
  if (strcmp(w, "--") == 0) {
    a->script = argv[*i + 1] ? *i + 1 : 0;
    return 0;
  }
  if (strcmp(w, "--help") == 0) {
    a->flags |= ARGS_HELP;
    return 1;
  }
  if (strchr("EWivh", w[1]) && w[2] != '\0') {
    fail(a, "unrecognized option '%s'", w);
    return 0;
  }
  switch (w[1]) {
  case 'E': a->flags |= ARGS_NOENV; return 1;
  case 'W': return 1;
  case 'i': a->flags |= ARGS_REPL | ARGS_VERSION; return 1;
  case 'v': a->flags |= ARGS_VERSION; return 1;
  case 'h': a->flags |= ARGS_HELP; return 1;
  case 'e': a->flags |= ARGS_EXEC; return takes_argument(argv, i, a);
  case 'l': return takes_argument(argv, i, a);
  default: fail(a, "unrecognized option '%s'", argv[*i]); return 0;
  }
}

void args_read(char **argv, args *a) {
  memset(a, 0, sizeof *a);
  int i = 1;
  while (argv[0] && argv[i] && read_option(argv, &i, a)) i++;
  a->end = a->script ? a->script : i;
  if (a->script && strcmp(argv[a->script - 1], "--") == 0) a->end = a->script - 1;
}

void args_set_global(lua_State *L, char **argv, int argc, int script) {
  lua_createtable(L, argc - script, script + 1);
  for (int i = 0; i < argc; i++) {
    lua_pushstring(L, argv[i]);
    lua_rawseti(L, -2, i - script);
  }
  lua_setglobal(L, "arg");
}

/* From the global arg as it is now, not from argv: -e and BONELAB_INIT may have changed it, as in lua. */
int args_push_script_args(lua_State *L) {
  if (lua_getglobal(L, "arg") != LUA_TTABLE) luaL_error(L, "'arg' is not a table");
  int t = lua_gettop(L);
  int n = (int)luaL_len(L, t);
  luaL_checkstack(L, n + 3, "too many arguments to script");
  for (int i = 1; i <= n; i++) lua_rawgeti(L, t, i);
  lua_remove(L, t);
  return n;
}

/* The text of an option that takes one: the rest of its word, or the next word. */
static const char *argument(char **argv, int *i) {
  return argv[*i][2] != '\0' ? argv[*i] + 2 : argv[++*i];
}

int args_run(lua_State *L, char **argv, const args *a) {
  for (int i = 1; i < a->end; i++) {
    const char *w = argv[i];
    if (w[0] != '-') continue;
    if (w[1] == 'e' && run_string(L, argument(argv, &i), "=(command line)") != LUA_OK) return 0;
    if (w[1] == 'l' && run_library(L, argument(argv, &i)) != LUA_OK) return 0;
    if (w[1] == 'W') lua_warning(L, "@on", 0);
  }
  return 1;
}
