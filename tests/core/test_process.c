/* test_process: children started without a shell (environment, log, standard input), waited for, polled and
 * signalled. The children are /bin/sh and sleep. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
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
  if (process_spawn("/bin/sh", argv, env, log, &pid, problem, sizeof problem) != 0) {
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
  CHECK(process_spawn("sleep", argv, NULL, NULL, &pid, problem, sizeof problem) == 0);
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
  CHECK(process_spawn("/nonexistent/program", argv, NULL, NULL, &pid, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0);
  problem[0] = '\0';
  CHECK(process_spawn("bonelab-test-no-such-program", argv, NULL, NULL, &pid, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0);
}

static void spawnWithALogInAMissingFolderFails(void) {
  char *argv[] = {"sh", "-c", "true", NULL};
  pid_t pid = 0;
  char problem[128] = "";
  CHECK(process_spawn("/bin/sh", argv, NULL, at("none/x.log"), &pid, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0);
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
  RUN(waitOfANonChildFails);
  RUN(signalRefusesGroupsAndInit);
  RUN(coresIsAtLeastOne);
  char problem[128];
  CHECK(fs_tree_remove(root, problem, sizeof problem) == 0);
  return TEST_SUMMARY();
}
