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
#ifdef __linux__
#include <sys/prctl.h>
#endif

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

/* A pipe whose ends are closed on exec (the child's copy is made by a dup2, so no other child inherits one),
 * the read end non-blocking, and the write end not PROCESS_REPORT_FD itself: a dup2 onto itself would leave
 * it closed on exec. */
static int open_report_pipe(int fds[2]) {
  if (pipe(fds) != 0) return -1;
  if (fds[1] == PROCESS_REPORT_FD) {
    int moved = fcntl(fds[1], F_DUPFD, PROCESS_REPORT_FD + 1);
    close(fds[1]);
    fds[1] = moved;
  }
  if (fds[1] < 0 || fcntl(fds[0], F_SETFD, FD_CLOEXEC) != 0 || fcntl(fds[1], F_SETFD, FD_CLOEXEC) != 0 ||
      fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK) != 0) {
    int e = errno;
    close(fds[0]);
    if (fds[1] >= 0) close(fds[1]);
    errno = e;
    return -1;
  }
  return 0;
}

int process_spawn(const char *file, char *const argv[], const char *const env[], const char *log, int *report,
                  pid_t *pid, char *problem, size_t len) {
  char **envp = child_environment(env);
  if (!envp) return failed(ENOMEM, problem, len);
  int pipe_fds[2] = {-1, -1};
  if (report && open_report_pipe(pipe_fds) != 0) {
    int e = errno;
    free(envp);
    return failed(e, problem, len);
  }
  posix_spawn_file_actions_t actions;
  int e = posix_spawn_file_actions_init(&actions);
  if (e == 0) {
    e = posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    if (e == 0 && log) e = posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (e == 0 && log) e = posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    if (e == 0 && report) e = posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], PROCESS_REPORT_FD);
    /* glibc reports a failed open or exec in the child as the result of posix_spawnp (its child shares the
     * caller's memory until exec), so a missing program or log folder is an error here, not an exit 127 */
    if (e == 0) e = posix_spawnp(pid, file, &actions, NULL, argv, envp);
    posix_spawn_file_actions_destroy(&actions);
  }
  free(envp);
  if (report) {
    close(pipe_fds[1]);
    if (e != 0) close(pipe_fds[0]);
    else *report = pipe_fds[0];
  }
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

int process_end_with_parent(pid_t parent, int sig) {
#ifdef PR_SET_PDEATHSIG
  if (prctl(PR_SET_PDEATHSIG, sig) != 0) return -1;
  /* a parent that ended before the request left the caller to another (init, a subreaper) */
  if (getppid() != parent) {
    errno = ESRCH;
    return -1;
  }
  return 0;
#else
  (void)parent;
  (void)sig;
  errno = ENOSYS;
  return -1;
#endif
}

int process_cores(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n >= 1 && n <= 1 << 20 ? (int)n : 1;
}
