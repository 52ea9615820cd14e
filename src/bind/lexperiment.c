/* lexperiment: the bonelab.experiment_core C module (see lexperiment.h).
 *
 * Atomic files (atomic_file.h): data goes to a temporary file in the destination's folder, is flushed and
 * fsync'ed, renamed over the destination, and the folder is fsync'ed, so that after a kill or a power loss the
 * destination is either absent or complete, never partial. */
#include <errno.h>
#include <dirent.h>
#include <fcntl.h>
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "bind_util.h"
#include "fs_tree.h"
#include "process.h"
#include "sha256.h"
#include "lexperiment.h"
#include "lmesh.h"
#include "mesh_hash.h"
#include "mesh_io.h"

/* experiment_core.sha256(s, ...) -> hex: the hash of the strings concatenated, each preceded by its length
 * (so that ("ab", "c") and ("a", "bc") differ) */
static int l_experiment_sha256(lua_State *L) {
  sha256_t h;
  sha256_init(&h);
  int n = lua_gettop(L);
  for (int i = 1; i <= n; i++) {
    size_t len;
    const char *s = luaL_checklstring(L, i, &len);
    sha256_u64(&h, len);
    sha256_update(&h, s, len);
  }
  char hex[65];
  sha256_hex(&h, hex);
  lua_pushstring(L, hex);
  return 1;
}

/* experiment_core.hash_mesh(m) -> hex: the mesh's content key (mesh_hash.h), as model_core.hash(m) */
static int l_experiment_hash_mesh(lua_State *L) {
  char hex[65];
  mesh_hash(lmesh_check(L, 1), hex);
  lua_pushstring(L, hex);
  return 1;
}

static int fail_errno(lua_State *L, const char *what, const char *path) {
  char why[128];
  atomic_file_strerror(errno, why, sizeof why);
  return bl_fail(L, lua_pushfstring(L, "cannot %s '%s': %s", what, path, why));
}

/* Writes n bytes of each of the k buffers to path atomically (atomic_file.h). Returns 0, or -1 with the
 * reason in problem. */
static int write_atomic(const char *path, int k, const void *const *bufs, const size_t *lens, char *problem,
                        size_t len) {
  char *tmp;
  int fd = atomic_file_create(path, 0, &tmp, problem, len);
  if (fd < 0) return -1;
  for (int i = 0; i < k; i++) {
    const char *p = bufs[i];
    size_t left = lens[i];
    while (left > 0) {
      ssize_t w = write(fd, p, left);
      if (w < 0) {
        if (errno == EINTR) continue;
        atomic_file_strerror(errno, problem, len);
        close(fd);
        atomic_file_discard(tmp);
        return -1;
      }
      p += w;
      left -= (size_t)w;
    }
  }
  if (close(fd) != 0) {
    atomic_file_strerror(errno, problem, len);
    atomic_file_discard(tmp);
    return -1;
  }
  int status = atomic_file_commit(tmp, path, problem, len);
  free(tmp);
  return status;
}

static int fail_write(lua_State *L, const char *path, const char *problem) {
  return bl_fail(L, lua_pushfstring(L, "cannot write '%s': %s", path, problem));
}

/* experiment_core.write_atomic(path, data) -> true | nil, message */
static int l_experiment_write_atomic(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  size_t len;
  const char *data = luaL_checklstring(L, 2, &len);
  const void *bufs[1] = {data};
  char problem[256];
  if (write_atomic(path, 1, bufs, &len, problem, sizeof problem) != 0) return fail_write(L, path, problem);
  lua_pushboolean(L, 1);
  return 1;
}

/* experiment_core.save_mesh(path, m) -> true | nil, message: a .blm file (mesh_blm.h), atomically */
static int l_experiment_save_mesh(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  mesh_t *m = lmesh_check(L, 2);
  mesh_save_options_t o = {.binary = 1, .blm = 1};
  char err[BL_ERRLEN];
  if (mesh_save(m, path, &o, err) != 0) return bl_fail(L, err);
  lua_pushboolean(L, 1);
  return 1;
}

/* experiment_core.load_mesh(path) -> m | nil, message: a .blm file, whatever its name */
static int l_experiment_load_mesh(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  mesh_load_options_t o = {.scale = 1, .blm = 1};
  char err[BL_ERRLEN];
  mesh_t *m = mesh_load(path, &o, err);
  if (!m) return bl_fail(L, err);
  lmesh_push(L, m);
  return 1;
}

/* experiment_core.exists(path) -> boolean */
static int l_experiment_exists(lua_State *L) {
  struct stat st;
  lua_pushboolean(L, stat(luaL_checkstring(L, 1), &st) == 0);
  return 1;
}

/* experiment_core.mkdir(path) -> true | nil, message: makes the folder and its parents (like mkdir -p) */
static int l_experiment_mkdir(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  size_t failed;
  char problem[256];
  if (fs_tree_make(path, &failed, problem, sizeof problem) != 0) {
    lua_pushlstring(L, path, failed);
    return bl_fail(L, lua_pushfstring(L, "cannot make folder '%s': %s", lua_tostring(L, -1), problem));
  }
  lua_pushboolean(L, 1);
  return 1;
}

/* experiment_core.remove_tree(path) -> true | nil, message: removes a file, a link or a folder with its
 * contents (like rm -rf, never following a link: fs_tree.h); a missing path is no error */
static int l_experiment_remove_tree(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  char problem[256];
  if (fs_tree_remove(path, problem, sizeof problem) != 0)
    return bl_fail(L, lua_pushfstring(L, "cannot remove '%s': %s", path, problem));
  lua_pushboolean(L, 1);
  return 1;
}

/* This machine's name, as claims record it ("localhost" when it has none). */
static void host_name(char *out, size_t len) {
  if (gethostname(out, len) != 0 || !out[0]) snprintf(out, len, "localhost");
  out[len - 1] = '\0';
}

/* experiment_core.hostname() -> the name of this machine, as claims record it */
static int l_experiment_hostname(lua_State *L) {
  char host[256];
  host_name(host, sizeof host);
  lua_pushstring(L, host);
  return 1;
}

/* experiment_core.claim(path) -> true when this call made the file, false when it existed | nil, message.
 * The file holds "PID HOST\n", the owner: it is written under a name of this process's and linked to
 * path, so that it appears whole or not at all (an exclusive create and a write would show an empty claim
 * to a reader in between, or after a kill), and the link fails when path exists. A file system without
 * hard links gets the exclusive create. */
static int l_experiment_claim(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  char host[256], owner[300];
  host_name(host, sizeof host);
  int n = snprintf(owner, sizeof owner, "%ld %s\n", (long)getpid(), host);
  const char *tmp = lua_pushfstring(L, "%s.%d.tmp", path, (int)getpid());
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return fail_errno(L, "create", tmp);
  ssize_t w = write(fd, owner, (size_t)n);
  int e = w == n ? 0 : w < 0 ? errno : ENOSPC;
  if (close(fd) != 0 && e == 0) e = errno;
  if (e == 0 && link(tmp, path) != 0) e = errno;
  unlink(tmp);
  if (e == EPERM || e == ENOTSUP || e == EOPNOTSUPP || e == ENOSYS) { /* no hard links here */
    fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
    e = fd < 0 ? errno : 0;
    if (fd >= 0) {
      w = write(fd, owner, (size_t)n);
      (void)w;
      close(fd);
    }
  }
  if (e == EEXIST) {
    lua_pushboolean(L, 0);
    return 1;
  }
  if (e != 0) {
    errno = e;
    return fail_errno(L, "create", path);
  }
  lua_pushboolean(L, 1);
  return 1;
}

/* experiment_core.list(folder) -> {names} | nil, message: the names in folder but "." and "..", in no order */
static int l_experiment_list(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  DIR *d = opendir(path);
  if (!d) return fail_errno(L, "read folder", path);
  lua_newtable(L);
  lua_Integer n = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    lua_pushstring(L, e->d_name);
    lua_rawseti(L, -2, ++n);
  }
  closedir(d);
  return 1;
}

/* experiment_core.now() -> seconds of a monotonic clock */
static int l_experiment_now(lua_State *L) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  lua_pushnumber(L, (double)t.tv_sec + t.tv_nsec * 1e-9);
  return 1;
}

/* The longest sleep, in seconds (about 31 years: within a 32-bit time_t). Converting a double beyond
 * time_t's range is undefined: sleep(1e300) slept not at all. */
#define SLEEP_MAX 1e9

/* experiment_core.sleep(seconds): returns early on a signal (so that Ctrl-C is seen at once) */
static int l_experiment_sleep(lua_State *L) {
  double s = luaL_checknumber(L, 1);
  luaL_argcheck(L, !isnan(s), 1, "a number of seconds expected, got nan");
  if (s > SLEEP_MAX) s = SLEEP_MAX;
  if (s > 0) {
    struct timespec t = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&t, NULL);
  }
  return 0;
}

/* experiment_core.isatty(file) -> boolean, for io.stdout and the like */
static int l_experiment_isatty(lua_State *L) {
  luaL_Stream *p = (luaL_Stream *)luaL_checkudata(L, 1, LUA_FILEHANDLE);
  lua_pushboolean(L, p->f != NULL && isatty(fileno(p->f)));
  return 1;
}

static int l_experiment_getpid(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)getpid());
  return 1;
}

/* experiment_core.kill(pid [, "term" | "kill" | "int" | "alive"]) -> true | false: "alive" (signal 0) asks
 * whether pid lives (a child that has ended lives on as a zombie until experiment_core.wait reaps it) */
static int l_experiment_kill(lua_State *L) {
  lua_Integer pid = luaL_checkinteger(L, 1);
  if (pid <= 1) luaL_argerror(L, 1, "a process id above 1 expected");
  static const char *const names[] = {"term", "kill", "int", "alive", NULL};
  static const int sigs[] = {SIGTERM, SIGKILL, SIGINT, 0};
  int sig = sigs[luaL_checkoption(L, 2, "term", names)];
  lua_pushboolean(L, process_signal((pid_t)pid, sig) == 0);
  return 1;
}

/* The strings of the list at arg as a NULL-terminated array (a userdata on the stack: a raised error
 * leaks nothing). The strings stay the list's, alive while it is on the stack. */
static char **check_argv(lua_State *L, int arg) {
  luaL_checktype(L, arg, LUA_TTABLE);
  lua_Integer n = (lua_Integer)lua_rawlen(L, arg);
  luaL_argcheck(L, n >= 1, arg, "a list of arguments expected, the program's name first");
  char **argv = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *argv, 0);
  for (lua_Integer i = 1; i <= n; i++) {
    if (lua_rawgeti(L, arg, i) != LUA_TSTRING)
      luaL_argerror(L, arg, lua_pushfstring(L, "item %d: string expected, got %s", (int)i, luaL_typename(L, -1)));
    argv[i - 1] = (char *)lua_tostring(L, -1);
    lua_pop(L, 1);
  }
  argv[n] = NULL;
  return argv;
}

/* The option env = {NAME = value} of the options at arg as "NAME=value" strings, NULL-terminated, or NULL
 * without it. Pushes the array (a userdata) and a table that keeps the strings alive. */
static const char **check_env(lua_State *L, int arg) {
  int t = lua_isnoneornil(L, arg) ? LUA_TNIL : lua_getfield(L, arg, "env");
  if (t == LUA_TNIL) {
    if (!lua_isnoneornil(L, arg)) lua_pop(L, 1);
    return NULL;
  }
  if (t != LUA_TTABLE)
    luaL_argerror(L, arg, lua_pushfstring(L, "option 'env': a table of variables expected, got %s", luaL_typename(L, -1)));
  int env = lua_gettop(L);
  size_t n = 0;
  for (lua_pushnil(L); lua_next(L, env); lua_pop(L, 1)) n++;
  const char **list = lua_newuserdatauv(L, (n + 1) * sizeof *list, 1);
  lua_newtable(L); /* the strings, kept as the array's user value */
  int strings = lua_gettop(L);
  size_t k = 0;
  for (lua_pushnil(L); lua_next(L, env); lua_pop(L, 1)) {
    const char *name = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : NULL;
    if (!name || !*name || strchr(name, '='))
      luaL_argerror(L, arg, "option 'env': variable names must be strings without '='");
    if (!lua_isstring(L, -1))
      luaL_argerror(L, arg, lua_pushfstring(L, "option 'env': the value of '%s' must be a string, got %s", name,
                                            luaL_typename(L, -1)));
    lua_pushvalue(L, -1); /* a copy: lua_tostring converts numbers in place */
    list[k] = lua_pushfstring(L, "%s=%s", name, lua_tostring(L, -1));
    lua_rawseti(L, strings, (lua_Integer)++k);
    lua_pop(L, 1);
  }
  list[k] = NULL;
  lua_setiuservalue(L, -2, 1);
  lua_remove(L, env);
  return list;
}

/* A child's report pipe (process.h): the read end, -1 once closed. */
#define BL_REPORT "bonelab.experiment_core.report"

static int report_close(lua_State *L) {
  int *fd = luaL_checkudata(L, 1, BL_REPORT);
  if (*fd >= 0) close(*fd);
  *fd = -1;
  return 0;
}

/* The most of a report that is kept: a reason, not a log. */
#define REPORT_MAX 8192

/* experiment_core.read_report(report) -> text: what the child has written to its report pipe so far (all of
 * it once the child has ended), at most REPORT_MAX bytes; the pipe is closed at its end */
static int l_experiment_read_report(lua_State *L) {
  int *fd = luaL_checkudata(L, 1, BL_REPORT);
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  size_t total = 0;
  while (*fd >= 0 && total < REPORT_MAX) {
    char buf[1024];
    ssize_t n = read(*fd, buf, sizeof buf);
    if (n > 0) {
      size_t keep = (size_t)n < REPORT_MAX - total ? (size_t)n : REPORT_MAX - total;
      luaL_addlstring(&b, buf, keep);
      total += keep;
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      if (n == 0 || errno != EAGAIN) report_close(L); /* the end, or an error: nothing more will come */
      break;
    }
  }
  luaL_pushresult(&b);
  return 1;
}

/* experiment_core.spawn(file, argv [, {env = {NAME = value}, log = path, report = true}]) -> pid [, report]
 * | nil, message: starts file (looked for in PATH when it has no '/') with the arguments argv (argv[1] is the
 * program's name), standard input /dev/null, standard output and errors to log, the variables of env set,
 * and with report a pipe on its descriptor 3 that read_report reads (process.h). The child must be waited
 * for (experiment_core.wait). */
static int l_experiment_spawn(lua_State *L) {
  const char *file = luaL_checkstring(L, 1);
  lua_settop(L, 3); /* the options stay argument 3 when the arrays are pushed */
  static const char *const known[] = {"env", "log", "report", NULL};
  bl_checkoptions(L, 3, known);
  const char *log = bl_optstring(L, 3, "log", NULL);
  int want_report = 0;
  if (lua_istable(L, 3)) {
    lua_getfield(L, 3, "report");
    want_report = lua_toboolean(L, -1);
    lua_pop(L, 1);
  }
  char **argv = check_argv(L, 2);
  const char **env = check_env(L, 3);
  /* the box first, closed, so that a failed start leaks nothing */
  int *report = NULL;
  if (want_report) {
    report = lua_newuserdatauv(L, sizeof *report, 0);
    *report = -1;
    if (luaL_newmetatable(L, BL_REPORT)) {
      lua_pushcfunction(L, report_close);
      lua_setfield(L, -2, "__gc");
      lua_pushcfunction(L, report_close);
      lua_setfield(L, -2, "__close");
    }
    lua_setmetatable(L, -2);
  }
  pid_t pid;
  char problem[256];
  if (process_spawn(file, argv, env, log, report, &pid, problem, sizeof problem) != 0)
    return bl_fail(L, lua_pushfstring(L, "cannot start '%s': %s", file, problem));
  lua_pushinteger(L, (lua_Integer)pid);
  if (!report) return 1;
  lua_rotate(L, -2, 1); /* pid, report */
  return 2;
}

/* experiment_core.end_with_parent(pid) -> true | nil, message: this process gets SIGTERM (handled as Ctrl-C)
 * when its parent, pid, ends (process.h) */
static int l_experiment_end_with_parent(lua_State *L) {
  lua_Integer pid = luaL_checkinteger(L, 1);
  luaL_argcheck(L, pid > 1, 1, "a process id above 1 expected");
  /* where the system cannot (ENOSYS), a worker lives on after its run as it did before */
  if (process_end_with_parent((pid_t)pid, SIGTERM) == 0 || errno == ENOSYS) {
    lua_pushboolean(L, 1);
    return 1;
  }
  if (errno == ESRCH) return bl_fail(L, lua_pushfstring(L, "the process %d that started this one has ended", (int)pid));
  char why[128];
  atomic_file_strerror(errno, why, sizeof why);
  return bl_fail(L, lua_pushfstring(L, "cannot ask to end with process %d: %s", (int)pid, why));
}

/* experiment_core.wait(pid [, "block" | "poll"]) -> "exit", status | "signal", number | "running" | nil,
 * message: waits for the child pid to end (or, with "poll", asks whether it has: "running" when not) and
 * reaps it */
static int l_experiment_wait(lua_State *L) {
  lua_Integer pid = luaL_checkinteger(L, 1);
  luaL_argcheck(L, pid > 1, 1, "a process id above 1 expected");
  static const char *const modes[] = {"block", "poll", NULL};
  int block = luaL_checkoption(L, 2, "block", modes) == 0;
  int code = 0;
  int r = process_wait((pid_t)pid, block, &code);
  if (r < 0) {
    char why[128];
    atomic_file_strerror(errno, why, sizeof why);
    return bl_fail(L, lua_pushfstring(L, "cannot wait for process %d: %s", (int)pid, why));
  }
  if (r == PROCESS_RUNNING) {
    lua_pushliteral(L, "running");
    return 1;
  }
  lua_pushstring(L, r == PROCESS_EXITED ? "exit" : "signal");
  lua_pushinteger(L, code);
  return 2;
}

/* experiment_core.cores() -> the number of online processors */
static int l_experiment_cores(lua_State *L) {
  lua_pushinteger(L, process_cores());
  return 1;
}

/* experiment_core.executable() -> path of the running program, or nil */
static int l_experiment_executable(lua_State *L) {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return 0;
  /* a program rebuilt while it runs: the new file has the old name */
  static const char deleted[] = " (deleted)";
  size_t len = (size_t)n, d = sizeof deleted - 1;
  if (len > d && memcmp(buf + len - d, deleted, d) == 0) len -= d;
  lua_pushlstring(L, buf, len);
  return 1;
}

static const luaL_Reg functions[] = {
  {"sha256", l_experiment_sha256},
  {"hash_mesh", l_experiment_hash_mesh},
  {"write_atomic", l_experiment_write_atomic},
  {"save_mesh", l_experiment_save_mesh},
  {"load_mesh", l_experiment_load_mesh},
  {"exists", l_experiment_exists},
  {"mkdir", l_experiment_mkdir},
  {"claim", l_experiment_claim},
  {"hostname", l_experiment_hostname},
  {"list", l_experiment_list},
  {"now", l_experiment_now},
  {"sleep", l_experiment_sleep},
  {"isatty", l_experiment_isatty},
  {"getpid", l_experiment_getpid},
  {"kill", l_experiment_kill},
  {"executable", l_experiment_executable},
  {"remove_tree", l_experiment_remove_tree},
  {"spawn", l_experiment_spawn},
  {"read_report", l_experiment_read_report},
  {"end_with_parent", l_experiment_end_with_parent},
  {"wait", l_experiment_wait},
  {"cores", l_experiment_cores},
  {NULL, NULL},
};

int luaopen_bonelab_experiment_core(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
