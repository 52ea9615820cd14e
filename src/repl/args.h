/* args: the command line of bonelab, read as lua reads its own:
 *   bonelab [options] [script [args]]
 * Options come before the script; "--" ends them and "-" as the script means standard input. */
#ifndef BONELAB_REPL_ARGS_H
#define BONELAB_REPL_ARGS_H

#include <lua.h>

enum {
  ARGS_EXEC = 1 << 0,    /* -e stat */
  ARGS_REPL = 1 << 1,    /* -i */
  ARGS_VERSION = 1 << 2, /* -v (and -i) */
  ARGS_HELP = 1 << 3,    /* -h, --help */
  ARGS_NOENV = 1 << 4,   /* -E */
};

typedef struct args {
  unsigned flags;
  int script;        /* index in argv of the script, or 0 when there is none */
  int end;           /* index in argv just after the options */
  const char *error; /* why the command line is wrong, or NULL */
  char message[128];
} args;

/* Reads the options of argv (ends with NULL). On a wrong command line sets a->error. */
void args_read(char **argv, args *a);

/* Sets the global arg: arg[0] is the script, arg[1..] its arguments, negative indices the program and
 * its options. */
void args_set_global(lua_State *L, char **argv, int argc, int script);

/* Pushes the script's arguments (for its "..."), arg[1] to arg[#arg] of the global arg as it is when the
 * script starts, and returns how many. Raises "'arg' is not a table" when the global is something else. */
int args_push_script_args(lua_State *L);

/* Runs -e, -l and -W in their order on the command line. Returns 0 as soon as one fails. */
int args_run(lua_State *L, char **argv, const args *a);
#endif
