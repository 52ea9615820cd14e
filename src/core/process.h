/* process: child processes started without a shell, waited for and signalled: the worker processes of the
 * cell runner (lua/bonelab/cells.lua), which used to go through `sh -c "... > log 2>&1 & echo $!"`.
 *
 * A child is started by posix_spawnp: a file without a '/' is looked for in PATH, as a shell would. It gets
 * the caller's environment with some variables set or replaced, the working directory, the signal mask and
 * the ignored signals (so `nohup bonelab ...` keeps its workers through a hangup) and the process group (so a
 * Ctrl-C at the terminal reaches the workers too, as it did through the shell). Its standard input reads
 * /dev/null, as an asynchronous shell command's does: a worker never takes the terminal's input. Its standard
 * output and standard error go to one log file (created or truncated), or stay the caller's. It can also get
 * a report pipe, its file descriptor 3, which the caller reads once it has ended: the reason a worker gives
 * for its failure arrives even when its log cannot be written (a full disk, a file size limit).
 *
 * A child must be waited for (process_wait) once it has ended, or it stays a zombie until the caller exits:
 * the caller keeps its pid and polls it, which also means that the pid cannot be reused by another process
 * before it is waited for, so signalling it never reaches a stranger. */
#ifndef BONELAB_PROCESS_H
#define BONELAB_PROCESS_H

#include <stddef.h>
#include <sys/types.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The child's file descriptor that writes to its report pipe. */
#define PROCESS_REPORT_FD 3

/* Starts file with the arguments argv (argv[0] first, NULL-terminated; not owned, only read). env: NULL, or
 * a NULL-terminated list of "NAME=value" strings that replace or add to the caller's variables of those
 * names (the caller's own environment is not changed). log: NULL, or the file that gets the child's standard
 * output and standard error. report: NULL, or where the read end of the child's report pipe goes (a
 * non-blocking descriptor, closed on exec; the caller closes it). Returns 0 and sets *pid, or -1 with the
 * reason, lower case ("no such file or directory" for a missing program or log folder), in problem (len
 * bytes). */
int process_spawn(const char *file, char *const argv[], const char *const env[], const char *log, int *report,
                  pid_t *pid, char *problem, size_t len);

/* Asks that the caller get sig when its parent ends (Linux's PR_SET_PDEATHSIG), so that a worker does not
 * outlive the run that started it (a kill -9 of the run). parent: the pid the caller was started by, checked
 * after the request: a parent that ended before it was made is not signalled for. Returns 0, or -1 with
 * errno: ESRCH when the parent has ended already, ENOSYS where the system has no such request. */
int process_end_with_parent(pid_t parent, int sig);

/* What process_wait found. */
enum {
  PROCESS_RUNNING = 0, /* only when not blocking: the child has not ended */
  PROCESS_EXITED = 1,  /* it exited; *code is its exit status */
  PROCESS_KILLED = 2,  /* a signal ended it; *code is the signal's number */
};

/* Waits for the child pid to end (block != 0), or asks whether it has (block == 0), and reaps it once it
 * has. Returns one of the values above (setting *code for an ended child), or -1 with errno set: ECHILD for
 * a pid that is not an unwaited child of the caller, EINTR when a signal interrupted a blocking wait (the
 * caller decides whether to wait again: the child is still there). */
int process_wait(pid_t pid, int block, int *code);

/* Sends sig to pid; sig 0 asks whether pid exists. Returns 0, or -1 with errno set. pid must be above 1:
 * 0, -1 and negative pids address process groups or every process (EINVAL), and 1 is init. */
int process_signal(pid_t pid, int sig);

/* The number of online processors, at least 1. */
int process_cores(void);

#ifdef __cplusplus
}
#endif
#endif
