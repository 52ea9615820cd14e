/* lexperiment: the bonelab.experiment_core C module (see lexperiment.h).
 *
 * Atomic files (atomic_file.h): data goes to a temporary file in the destination's folder, is flushed and
 * fsync'ed, renamed over the destination, and the folder is fsync'ed, so that after a kill or a power loss the
 * destination is either absent or complete, never partial. */
#include <errno.h>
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
  char buf[4096];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) return bl_fail(L, lua_pushfstring(L, "cannot make folder '%s'", path));
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    if (mkdir(buf, 0755) != 0 && errno != EEXIST) return fail_errno(L, "make folder", buf);
    buf[i] = c;
  }
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
    return bl_fail(L, lua_pushfstring(L, "cannot make folder '%s': a file of that name exists", path));
  lua_pushboolean(L, 1);
  return 1;
}

/* experiment_core.claim(path) -> true when this call made the file (O_EXCL), false when it existed */
static int l_experiment_claim(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    if (errno == EEXIST) {
      lua_pushboolean(L, 0);
      return 1;
    }
    return fail_errno(L, "create", path);
  }
  char pid[32];
  int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
  ssize_t w = write(fd, pid, (size_t)n);
  (void)w;
  close(fd);
  lua_pushboolean(L, 1);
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

/* experiment_core.kill(pid [, "term" | "kill" | 0]) -> true | false: signal 0 asks whether pid lives */
static int l_experiment_kill(lua_State *L) {
  lua_Integer pid = luaL_checkinteger(L, 1);
  if (pid <= 1) luaL_argerror(L, 1, "a process id above 1 expected");
  static const char *const names[] = {"term", "kill", "int", "alive", NULL};
  static const int sigs[] = {SIGTERM, SIGKILL, SIGINT, 0};
  int sig = sigs[luaL_checkoption(L, 2, "term", names)];
  lua_pushboolean(L, kill((pid_t)pid, sig) == 0);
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
  {"now", l_experiment_now},
  {"sleep", l_experiment_sleep},
  {"isatty", l_experiment_isatty},
  {"getpid", l_experiment_getpid},
  {"kill", l_experiment_kill},
  {"executable", l_experiment_executable},
  {NULL, NULL},
};

int luaopen_bonelab_experiment_core(lua_State *L) {
  luaL_newlib(L, functions);
  return 1;
}
