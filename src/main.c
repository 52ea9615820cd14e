/* bonelab: the program. It behaves like lua (options -e -l -i -v -E -W -h, "-" for stdin, "--", the global
 * arg, the REPL on a terminal) in a state that also has bonelab's modules, as globals and through
 * require "bonelab". The pieces live in repl/: args (command line), run (chunks), repl (the loop). */
#include <lauxlib.h>
#include <lualib.h>
#if defined(__GLIBC__) || defined(__linux__)
#include <malloc.h>
#endif
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h" /* atomic_file_strerror: the system's reason, in lower case */
#include "bonelab.h"
#include "repl/args.h"
#include "repl/repl.h"
#include "repl/run.h"

#define VERSION_LINE "bonelab " BONELAB_VERSION " (" LUA_VERSION ")"

static void print_version(void) {
  puts(VERSION_LINE);
  fflush(stdout);
}

/* The usage text is made by help.usage from the same document as the man page's OPTIONS. */
static void print_usage(lua_State *L, FILE *out) {
  lua_getglobal(L, "require");
  lua_pushliteral(L, "bonelab.help");
  lua_call(L, 1, 1);
  lua_getfield(L, -1, "usage");
  lua_pushliteral(L, RUN_PROGNAME);
  lua_call(L, 1, 1);
  fputs(lua_tostring(L, -1), out);
  fflush(out);
  lua_pop(L, 2);
}

/* Everything a state of bonelab has, scripts and REPL alike. */
static void open_state(lua_State *L, unsigned flags) {
  if (flags & ARGS_NOENV) { /* the standard libraries then ignore LUA_PATH and LUA_CPATH */
    lua_pushboolean(L, 1);
    lua_setfield(L, LUA_REGISTRYINDEX, "LUA_NOENV");
  }
  luaL_openlibs(L);
  bonelab_openlibs(L);
  bonelab_setglobals(L);
  lua_pushliteral(L, BONELAB_VERSION);
  lua_setglobal(L, "_BONELAB_VERSION");
}

/* The script at argv[script] ("-" alone is stdin, unless it follows "--") with its arguments as "...". */
static int run_script(lua_State *L, char **argv, int script) {
  const char *path = argv[script];
  if (strcmp(path, "-") == 0 && strcmp(argv[script - 1], "--") != 0) path = NULL;
  int status = luaL_loadfile(L, path);
  if (status == LUA_OK) {
    int n = args_push_script_args(L);
    status = run_call(L, n, LUA_MULTRET);
  }
  return run_report(L, status);
}

/* Without a script, -e or -v: a REPL on a terminal, else all of stdin as one script, silently. */
static int run_default(lua_State *L) {
  if (isatty(STDIN_FILENO)) {
    print_version();
    repl_run(L);
    return LUA_OK;
  }
  return run_file(L, NULL);
}

/* Runs in protected mode, so that an error anywhere (even out of memory) is reported. */
static int protected_main(lua_State *L) {
  int argc = (int)lua_tointeger(L, 1);
  char **argv = lua_touserdata(L, 2);
  args a;
  args_read(argv, &a);
  open_state(L, a.flags);
  lua_pushboolean(L, 0); /* the result until everything has succeeded */
  if (a.error) {
    run_message(a.error);
    print_usage(L, stderr);
    return 1;
  }
  if (a.flags & ARGS_HELP) {
    print_usage(L, stdout);
    lua_pushboolean(L, 1);
    return 1;
  }
  args_set_global(L, argv, argc, a.script);
  if (a.flags & ARGS_VERSION) print_version();
  if (!(a.flags & ARGS_NOENV) && run_init(L) != LUA_OK) return 1;
  if (!args_run(L, argv, &a)) return 1;
  if (a.script && run_script(L, argv, a.script) != LUA_OK) return 1;
  if (a.flags & ARGS_REPL) repl_run(L);
  else if (!a.script && !(a.flags & (ARGS_EXEC | ARGS_VERSION)) && run_default(L) != LUA_OK) return 1;
  lua_pushboolean(L, 1);
  return 1;
}

/* Keeps freed memory for the next allocation instead of giving it back to the system at once: bonelab
 * frees and allocates blocks of megabytes in turn (meshes, indices, fits), and a block freshly mapped from
 * the system costs a page fault per 4 kB page on first touch, about 10 us each on a virtual machine. With
 * glibc's defaults, blocks above its mmap threshold are mapped and unmapped every time. */
static void keep_freed_memory(void) {
#if defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  /* glibc's largest: below 32 MB, from the heap */
  mallopt(M_TRIM_THRESHOLD, 256 << 20); /* give back only free space beyond 256 MB at the heap's top */
#endif
}

/* Output that could not be written (a full disk under `bonelab script.lua > table.md`) is a failure: stdio
 * keeps the error until the end, so it is checked at exit (after os.exit too), as GNU's close_stdout does. */
static void check_stdout(void) {
  int failed = fflush(stdout) != 0; /* then errno says why; an earlier failed write left only ferror */
  if (!failed && !ferror(stdout)) return;
  char msg[160] = "cannot write standard output";
  if (failed) {
    char why[128];
    size_t n = strlen(msg);
    snprintf(msg + n, sizeof msg - n, ": %s", atomic_file_strerror(errno, why, sizeof why));
  }
  run_message(msg);
  _exit(EXIT_FAILURE);
}

/* A write past the file size limit (ulimit -f) raises SIGXFSZ, whose default ends the process at once: no
 * message, no cleanup, a temporary file left beside the result. Ignored, the write fails with EFBIG ("file
 * too large") and takes the path of every other write error: the atomic writers remove their temporary
 * file and report it. An ignored signal stays ignored across fork and exec, so the experiment's workers
 * (this same program) and any other process started from a script have it ignored too. */
static void ignore_file_size_signal(void) {
#ifdef SIGXFSZ
  signal(SIGXFSZ, SIG_IGN);
#endif
}

int main(int argc, char **argv) {
  keep_freed_memory();
  ignore_file_size_signal();
  atexit(check_stdout);
  lua_State *L = luaL_newstate();
  if (L == NULL) {
    run_message("cannot create state: not enough memory");
    return EXIT_FAILURE;
  }
  lua_pushcfunction(L, protected_main);
  lua_pushinteger(L, argc);
  lua_pushlightuserdata(L, argv);
  int status = lua_pcall(L, 2, 1, 0);
  int ok = status == LUA_OK && lua_toboolean(L, -1);
  run_report(L, status);
  lua_close(L);
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
