/* test_process: children started without a shell (environment, log, standard input), waited for, polled and
 * signalled. The children are /bin/sh and sleep. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <unistd.h>

#include "fs_tree.h"
#include "process.h"
#include "test.h"

static char root[64];

static const char *at(const char *name) {
  static char buf[256];
  snprintf(buf, sizeof buf, "%s/%s", root, name);
  return buf;
}

static char *contents(const char *path) {
  static char buf[256];
  buf[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* Runs sh -c script to its end; returns what process_wait said, the exit status or signal in *code. */
static int run_sh(const char *script, const char *const env[], const char *log, int *code) {
  char *argv[] = {"sh", "-c", (char *)script, NULL};
  pid_t pid = 0;
  char problem[128];
  if (process_spawn("/bin/sh", argv, env, log, NULL, &pid, problem, sizeof problem) != 0) {
    fprintf(stderr, "cannot start sh: %s\n", problem);
    return -1;
  }
  return process_wait(pid, 1, code);
}

static void waitGivesTheExitStatus(void) {
  int code = -1;
  CHECK(run_sh("exit 3", NULL, NULL, &code) == PROCESS_EXITED);
  CHECK(code == 3);
  CHECK(run_sh("true", NULL, NULL, &code) == PROCESS_EXITED && code == 0);
}

static void spawnReplacesAndAddsVariablesOfTheChildOnly(void) {
  setenv("BONELAB_TEST_A", "old", 1);
  const char *env[] = {"BONELAB_TEST_A=new", "BONELAB_TEST_B=7", NULL};
  int code = -1;
  /* the replaced variable is there once, with its new value */
  CHECK(run_sh("test \"$BONELAB_TEST_A\" = new && test \"$BONELAB_TEST_B\" = 7 && "
               "test \"$(env | grep -c '^BONELAB_TEST_A=')\" = 1",
               env, NULL, &code) == PROCESS_EXITED);
  CHECK(code == 0);
  CHECK(strcmp(getenv("BONELAB_TEST_A"), "old") == 0 && getenv("BONELAB_TEST_B") == NULL);
  /* and the others are inherited */
  CHECK(run_sh("test \"$BONELAB_TEST_A\" = old", NULL, NULL, &code) == PROCESS_EXITED && code == 0);
  unsetenv("BONELAB_TEST_A");
}

static void outputAndErrorsGoToTheLogWhichIsTruncated(void) {
  FILE *f = fopen(at("log"), "w");
  CHECK(f != NULL);
  if (f) {
    fputs("an older and longer log\n", f);
    fclose(f);
  }
  int code = -1;
  CHECK(run_sh("echo out; echo err >&2", NULL, at("log"), &code) == PROCESS_EXITED && code == 0);
  const char *text = contents(at("log"));
  CHECK(text && strcmp(text, "out\nerr\n") == 0);
}

static void standardInputIsDevNull(void) {
  /* our own standard input has a line to read: the child must not see it */
  int p[2];
  CHECK(pipe(p) == 0);
  CHECK(write(p[1], "a line\n", 7) == 7);
  close(p[1]);
  int saved = dup(STDIN_FILENO);
  CHECK(dup2(p[0], STDIN_FILENO) == STDIN_FILENO);
  close(p[0]);
  int code = -1;
  CHECK(run_sh("if read line; then exit 1; fi; exit 0", NULL, NULL, &code) == PROCESS_EXITED && code == 0);
  CHECK(dup2(saved, STDIN_FILENO) == STDIN_FILENO);
  close(saved);
}

static void pollSaysRunningUntilASignalEndsIt(void) {
  char *argv[] = {"sleep", "30", NULL};
  pid_t pid = 0;
  char problem[128];
  /* "sleep" without a slash: found in PATH */
  CHECK(process_spawn("sleep", argv, NULL, NULL, NULL, &pid, problem, sizeof problem) == 0);
  int code = -1;
  CHECK(process_wait(pid, 0, &code) == PROCESS_RUNNING);
  CHECK(process_signal(pid, 0) == 0);
  CHECK(process_signal(pid, SIGTERM) == 0);
  CHECK(process_wait(pid, 1, &code) == PROCESS_KILLED);
  CHECK(code == SIGTERM);
  /* reaped: no longer a child */
  CHECK(process_wait(pid, 0, &code) == -1 && errno == ECHILD);
}

static void spawnOfAMissingProgramFails(void) {
  char *argv[] = {"x", NULL};
  pid_t pid = 0;
  char problem[128] = "";
  CHECK(process_spawn("/nonexistent/program", argv, NULL, NULL, NULL, &pid, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0);
  problem[0] = '\0';
  CHECK(process_spawn("bonelab-test-no-such-program", argv, NULL, NULL, NULL, &pid, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0);
}

static void spawnWithALogInAMissingFolderFails(void) {
  char *argv[] = {"sh", "-c", "true", NULL};
  pid_t pid = 0;
  char problem[128] = "";
  CHECK(process_spawn("/bin/sh", argv, NULL, at("none/x.log"), NULL, &pid, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0);
}

/* issue 16: a worker on a full disk could not write its log, and its run said only "a worker stopped" */
static void theReportPipeCarriesWhatTheChildWritesToItsDescriptor3(void) {
  char *argv[] = {"sh", "-c", "echo 'no space left' >&3; echo out; exit 2", NULL};
  pid_t pid = 0;
  int report = -1;
  char problem[128];
  /* the log is /dev/full, as a log on a full disk: its writes fail */
  CHECK(process_spawn("/bin/sh", argv, NULL, "/dev/full", &report, &pid, problem, sizeof problem) == 0);
  int code = -1;
  CHECK(process_wait(pid, 1, &code) == PROCESS_EXITED && code == 2);
  char buf[64] = "";
  ssize_t n = read(report, buf, sizeof buf - 1);
  CHECK(n == 14 && memcmp(buf, "no space left\n", 14) == 0);
  CHECK(read(report, buf, sizeof buf) == 0); /* the child's end is closed: end of file */
  CHECK((fcntl(report, F_GETFD) & FD_CLOEXEC) && (fcntl(report, F_GETFL) & O_NONBLOCK));
  close(report);
  /* a child that writes nothing: the read end says "nothing yet" while it runs, and does not block */
  char *quiet[] = {"sleep", "30", NULL};
  CHECK(process_spawn("sleep", quiet, NULL, NULL, &report, &pid, problem, sizeof problem) == 0);
  CHECK(read(report, buf, sizeof buf) == -1 && errno == EAGAIN);
  CHECK(process_signal(pid, SIGKILL) == 0 && process_wait(pid, 1, &code) == PROCESS_KILLED);
  close(report);
  /* a failed start leaves no descriptor open */
  int before = dup(0);
  close(before);
  CHECK(process_spawn("/nonexistent/program", quiet, NULL, NULL, &report, &pid, problem, sizeof problem) == -1);
  int after = dup(0);
  CHECK(after == before);
  close(after);
}

/* issue 16: after a kill -9 of the run, its workers ran to the end of their phase */
static void aChildThatAsksIsSignalledWhenItsParentEnds(void) {
  /* a parent that is not the caller's: refused (signal 0: the request is cleared again) */
  CHECK(process_end_with_parent(getppid() + 100000, 0) == -1 && errno == ESRCH);
  /* a middle process starts a child that asks to end with it, then exits: the child gets SIGTERM, and comes
   * to this process (a subreaper) to be waited for */
  CHECK(prctl(PR_SET_CHILD_SUBREAPER, 1) == 0);
  int p[2];
  CHECK(pipe(p) == 0);
  pid_t middle = fork();
  if (middle == 0) {
    pid_t parent = getpid();
    pid_t child = fork();
    if (child == 0) {
      if (process_end_with_parent(parent, SIGTERM) != 0) _exit(3);
      if (write(p[1], "r", 1) != 1) _exit(4);
      sleep(30);
      _exit(5);
    }
    char c;
    if (read(p[0], &c, 1) != 1) _exit(6);
    if (write(p[1], &child, sizeof child) != (ssize_t)sizeof child) _exit(7);
    _exit(0);
  }
  int code = -1;
  CHECK(process_wait(middle, 1, &code) == PROCESS_EXITED && code == 0);
  pid_t child = 0;
  CHECK(read(p[0], &child, sizeof child) == (ssize_t)sizeof child);
  close(p[0]);
  close(p[1]);
  CHECK(child > 1 && process_wait(child, 1, &code) == PROCESS_KILLED && code == SIGTERM);
  CHECK(prctl(PR_SET_CHILD_SUBREAPER, 0) == 0);
}

static void waitOfANonChildFails(void) {
  int code;
  CHECK(process_wait(getppid(), 0, &code) == -1 && errno == ECHILD);
}

static void signalRefusesGroupsAndInit(void) {
  pid_t refused[] = {0, -1, 1, -2};
  for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
    errno = 0;
    CHECK(process_signal(refused[i], 0) == -1 && errno == EINVAL);
  }
  CHECK(process_signal(getpid(), 0) == 0);
}

static void coresIsAtLeastOne(void) {
  CHECK(process_cores() >= 1);
  CHECK(process_cores() == sysconf(_SC_NPROCESSORS_ONLN));
}

int main(void) {
  snprintf(root, sizeof root, "/tmp/test_process.XXXXXX");
  if (!mkdtemp(root)) {
    perror("mkdtemp");
    return 1;
  }
  RUN(waitGivesTheExitStatus);
  RUN(spawnReplacesAndAddsVariablesOfTheChildOnly);
  RUN(outputAndErrorsGoToTheLogWhichIsTruncated);
  RUN(standardInputIsDevNull);
  RUN(pollSaysRunningUntilASignalEndsIt);
  RUN(spawnOfAMissingProgramFails);
  RUN(spawnWithALogInAMissingFolderFails);
  RUN(theReportPipeCarriesWhatTheChildWritesToItsDescriptor3);
  RUN(aChildThatAsksIsSignalledWhenItsParentEnds);
  RUN(waitOfANonChildFails);
  RUN(signalRefusesGroupsAndInit);
  RUN(coresIsAtLeastOne);
  char problem[128];
  CHECK(fs_tree_remove(root, problem, sizeof problem) == 0);
  return TEST_SUMMARY();
}
