/* process: posix_spawnp, waitpid and kill for the worker processes (see process.h). */
#include "process.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_file.h"

extern char **environ;

/* The length of the name of "NAME=value" (the whole string when it has no '='). */
static size_t name_length(const char *entry) {
  const char *eq = strchr(entry, '=');
  return eq ? (size_t)(eq - entry) : strlen(entry);
}

static int replaced(const char *entry, const char *const env[]) {
  size_t n = name_length(entry);
  for (size_t i = 0; env && env[i]; i++)
    if (name_length(env[i]) == n && strncmp(env[i], entry, n) == 0) return 1;
  return 0;
}

/* The child's environment: the caller's variables that env does not name, then env. The strings are the
 * callers' (not copied); the array is malloc'ed (NULL when out of memory). */
static char **child_environment(const char *const env[]) {
  size_t n = 0, k = 0;
  for (char **e = environ; e && *e; e++) n++;
  for (size_t i = 0; env && env[i]; i++) n++;
  char **out = malloc((n + 1) * sizeof *out);
  if (!out) return NULL;
  for (char **e = environ; e && *e; e++)
    if (!replaced(*e, env)) out[k++] = *e;
  for (size_t i = 0; env && env[i]; i++) out[k++] = (char *)env[i];
  out[k] = NULL;
  return out;
}

static int failed(int e, char *problem, size_t len) {
  atomic_file_strerror(e, problem, len);
  return -1;
}

int process_spawn(const char *file, char *const argv[], const char *const env[], const char *log, pid_t *pid,
                  char *problem, size_t len) {
  char **envp = child_environment(env);
  if (!envp) return failed(ENOMEM, problem, len);
  posix_spawn_file_actions_t actions;
  int e = posix_spawn_file_actions_init(&actions);
  if (e != 0) {
    free(envp);
    return failed(e, problem, len);
  }
  e = posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (e == 0 && log) e = posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (e == 0 && log) e = posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  /* glibc reports a failed open or exec in the child as the result of posix_spawnp (its child shares the
   * caller's memory until exec), so a missing program or log folder is an error here, not an exit 127 */
  if (e == 0) e = posix_spawnp(pid, file, &actions, NULL, argv, envp);
  posix_spawn_file_actions_destroy(&actions);
  free(envp);
  if (e != 0) return failed(e, problem, len);
  return 0;
}

int process_wait(pid_t pid, int block, int *code) {
  int status;
  pid_t r = waitpid(pid, &status, block ? 0 : WNOHANG);
  if (r < 0) return -1;
  if (r == 0) return PROCESS_RUNNING;
  if (WIFSIGNALED(status)) {
    *code = WTERMSIG(status);
    return PROCESS_KILLED;
  }
  *code = WEXITSTATUS(status);
  return PROCESS_EXITED;
}

int process_signal(pid_t pid, int sig) {
  if (pid <= 1) {
    errno = EINVAL;
    return -1;
  }
  return kill(pid, sig);
}

int process_cores(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n >= 1 && n <= 1 << 20 ? (int)n : 1;
}
