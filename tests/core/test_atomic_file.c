/* test_atomic_file: files that are complete or absent: the temporary file is hidden beside the destination
 * (with or without its extension), gets the usual permissions, replaces the old file only when committed,
 * and leaves nothing behind when discarded or when the commit fails; what is not a regular file is
 * refused; reasons are lower case. */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "test.h"

#define DIR_ "atomic-file-test"

static void write_all(int fd, const char *text) { CHECK(write(fd, text, strlen(text)) == (ssize_t)strlen(text)); }

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

static char *slurp(const char *path, char *buf, size_t n) {
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  size_t got = fread(buf, 1, n - 1, f);
  buf[got] = 0;
  fclose(f);
  return buf;
}

/* The names in the test folder, "." and ".." aside. */
static int entries(void) {
  DIR *d = opendir(DIR_);
  int n = 0;
  for (struct dirent *e; d && (e = readdir(d));) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
  if (d) closedir(d);
  return n;
}

static void fresh_folder(void) {
  DIR *d = opendir(DIR_);
  char path[512];
  for (struct dirent *e; d && (e = readdir(d));) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    snprintf(path, sizeof path, DIR_ "/%s", e->d_name);
    if (unlink(path) != 0) rmdir(path);
  }
  if (d) closedir(d);
  mkdir(DIR_, 0777);
}

static void commitReplacesTheOldFileWithTheNew(void) {
  fresh_folder();
  put(DIR_ "/table.csv", "old\n");
  char *tmp = NULL, problem[256] = "";
  int fd = atomic_file_create(DIR_ "/table.csv", 0, &tmp, problem, sizeof problem);
  CHECK(fd >= 0 && tmp != NULL);
  if (fd < 0) return;
  CHECK(strncmp(tmp, DIR_ "/.table.csv.", strlen(DIR_ "/.table.csv.")) == 0); /* hidden, beside it */
  CHECK(strcmp(tmp + strlen(tmp) - 4, ".csv") != 0); /* a listing of *.csv skips it */
  write_all(fd, "new\n");
  close(fd);
  char buf[64];
  CHECK(strcmp(slurp(DIR_ "/table.csv", buf, sizeof buf), "old\n") == 0); /* not yet */
  CHECK(entries() == 2);
  CHECK(atomic_file_commit(tmp, DIR_ "/table.csv", problem, sizeof problem) == 0);
  CHECK(strcmp(slurp(DIR_ "/table.csv", buf, sizeof buf), "new\n") == 0);
  CHECK(access(tmp, F_OK) != 0);
  CHECK(entries() == 1);
  free(tmp);
}

/* issue 16: a writer killed mid-write (kill -9) left its temporary file, which no one could tell from that
 * of a writer at work: the name says whose it is, .name.tmp-HOST-PID-XXXXXX. */
static void theTemporaryNameNamesItsWriter(void) {
  fresh_folder();
  char *tmp = NULL, problem[256], pid[32];
  int fd = atomic_file_create(DIR_ "/cell.lua", 0, &tmp, problem, sizeof problem);
  CHECK(fd >= 0);
  if (fd < 0) return;
  snprintf(pid, sizeof pid, "-%ld-", (long)getpid());
  CHECK(strncmp(tmp, DIR_ "/.cell.lua.tmp-", strlen(DIR_ "/.cell.lua.tmp-")) == 0);
  const char *host = tmp + strlen(DIR_ "/.cell.lua.tmp-");
  const char *at = strstr(host, pid);
  CHECK(at != NULL && at > host && strlen(at) == strlen(pid) + 6);
  for (const char *c = host; at && c < at; c++) CHECK(isalnum((unsigned char)*c) || *c == '_');
  close(fd);
  atomic_file_discard(tmp);
}

/* For writers that choose the format by the extension: dir/.name.tmp-HOST-PID-XXXXXX.ext. */
static void extensionIsKeptOnRequest(void) {
  fresh_folder();
  char *tmp = NULL, problem[256];
  int fd = atomic_file_create(DIR_ "/bone.ply", 1, &tmp, problem, sizeof problem);
  CHECK(fd >= 0);
  if (fd < 0) return;
  size_t n = strlen(tmp);
  CHECK(n > 4 && strcmp(tmp + n - 4, ".ply") == 0);
  CHECK(strncmp(tmp, DIR_ "/.bone.", strlen(DIR_ "/.bone.")) == 0);
  close(fd);
  atomic_file_discard(tmp);
  CHECK(entries() == 0);
  atomic_file_discard(NULL);
}

static void temporaryFileGetsTheUsualPermissions(void) {
  fresh_folder();
  mode_t old = umask(027);
  char *tmp = NULL, problem[256];
  int fd = atomic_file_create(DIR_ "/x.txt", 0, &tmp, problem, sizeof problem);
  umask(old);
  CHECK(fd >= 0);
  if (fd < 0) return;
  struct stat st;
  CHECK(fstat(fd, &st) == 0 && (st.st_mode & 0777) == 0640);
  close(fd);
  atomic_file_discard(tmp);
}

/* A folder or a device in the destination's place would be replaced by a rename: refused first. */
static void whatIsNotARegularFileIsRefused(void) {
  fresh_folder();
  char *tmp = (char *)"unchanged", problem[256];
  CHECK(atomic_file_create(DIR_, 0, &tmp, problem, sizeof problem) == -1);
  CHECK(tmp == NULL);
  CHECK_CONTAINS(problem, "is a directory");
  CHECK(atomic_file_create("/dev/null", 0, &tmp, problem, sizeof problem) == -1);
  CHECK_CONTAINS(problem, "not a regular file");
  CHECK(atomic_file_create(DIR_ "/no/such/folder.txt", 0, &tmp, problem, sizeof problem) == -1);
  CHECK_CONTAINS(problem, "no such file or directory");
  CHECK(entries() == 0);
}

/* A commit that cannot rename (the destination's folder is gone) reports why and removes the temporary. */
static void failedCommitLeavesNothing(void) {
  fresh_folder();
  char *tmp = NULL, problem[256];
  int fd = atomic_file_create(DIR_ "/y.txt", 0, &tmp, problem, sizeof problem);
  CHECK(fd >= 0);
  if (fd < 0) return;
  write_all(fd, "data");
  close(fd);
  CHECK(atomic_file_commit(tmp, DIR_ "/gone/y.txt", problem, sizeof problem) == -1);
  CHECK_CONTAINS(problem, "no such file or directory");
  CHECK(entries() == 0);
  free(tmp);
}

static void reasonsAreLowerCase(void) {
  char buf[128];
  CHECK(strcmp(atomic_file_strerror(ENOSPC, buf, sizeof buf), "no space left on device") == 0);
  CHECK(strcmp(atomic_file_strerror(EACCES, buf, sizeof buf), "permission denied") == 0);
  char small[8];
  CHECK(strcmp(atomic_file_strerror(ENOENT, small, sizeof small), "no such") == 0); /* cut to fit */
}

int main(void) {
  RUN(commitReplacesTheOldFileWithTheNew);
  RUN(theTemporaryNameNamesItsWriter);
  RUN(extensionIsKeptOnRequest);
  RUN(temporaryFileGetsTheUsualPermissions);
  RUN(whatIsNotARegularFileIsRefused);
  RUN(failedCommitLeavesNothing);
  RUN(reasonsAreLowerCase);
  fresh_folder();
  rmdir(DIR_);
  return TEST_SUMMARY();
}
