/* test_fs_tree: folders made with their parents, and removed with their contents without leaving the tree. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fs_tree.h"
#include "test.h"

static char root[64];

static const char *at(const char *name) {
  static char buf[4][256];
  static int next;
  char *b = buf[next++ % 4];
  snprintf(b, sizeof buf[0], "%s/%s", root, name);
  return b;
}

static int is_dir(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int exists(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0;
}

static void touch(const char *path) {
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) fclose(f);
}

static void makeMakesEveryMissingParent(void) {
  size_t failed = 99;
  char problem[128];
  CHECK(fs_tree_make(at("a/b/c"), &failed, problem, sizeof problem) == 0);
  CHECK(is_dir(at("a/b/c")));
  /* again, and with a trailing slash: the folders exist, which is fine */
  CHECK(fs_tree_make(at("a/b/c"), &failed, problem, sizeof problem) == 0);
  CHECK(fs_tree_make(at("a/b/"), &failed, problem, sizeof problem) == 0);
}

static void makeUnderAFileFailsAtTheFirstFolderItCannotMake(void) {
  size_t failed = 0;
  char problem[128];
  touch(at("file"));
  const char *path = at("file/x/y");
  CHECK(fs_tree_make(path, &failed, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "not a directory") == 0);
  CHECK(failed == strlen(at("file/x")));
}

static void makeOverAFileSaysSo(void) {
  size_t failed = 0;
  char problem[128];
  touch(at("plain"));
  const char *path = at("plain");
  CHECK(fs_tree_make(path, &failed, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "a file of that name exists") == 0);
  CHECK(failed == strlen(path));
}

static void makeOfNothingFails(void) {
  size_t failed = 9;
  char problem[128];
  CHECK(fs_tree_make("", &failed, problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "no such file or directory") == 0 && failed == 0);
}

static void removeTakesEverythingBelow(void) {
  char problem[128];
  size_t failed;
  CHECK(fs_tree_make(at("t/x/y/z"), &failed, problem, sizeof problem) == 0);
  touch(at("t/f1"));
  touch(at("t/x/f2"));
  touch(at("t/x/y/z/f3"));
  CHECK(fs_tree_make(at("t/empty"), &failed, problem, sizeof problem) == 0);
  CHECK(fs_tree_remove(at("t"), problem, sizeof problem) == 0);
  CHECK(!exists(at("t")));
}

static void removeNeverFollowsALinkOutOfTheTree(void) {
  char problem[128];
  size_t failed;
  CHECK(fs_tree_make(at("outside"), &failed, problem, sizeof problem) == 0);
  touch(at("outside/keep"));
  CHECK(fs_tree_make(at("tree/sub"), &failed, problem, sizeof problem) == 0);
  CHECK(symlink(at("outside"), at("tree/sub/link")) == 0);
  CHECK(symlink(at("outside/keep"), at("tree/file-link")) == 0);
  CHECK(fs_tree_remove(at("tree"), problem, sizeof problem) == 0);
  CHECK(!exists(at("tree")));
  CHECK(exists(at("outside/keep")));
}

static void removeOfALinkRemovesTheLinkOnly(void) {
  char problem[128];
  size_t failed;
  CHECK(fs_tree_make(at("target"), &failed, problem, sizeof problem) == 0);
  touch(at("target/keep"));
  CHECK(symlink(at("target"), at("link")) == 0);
  /* with a trailing slash too: "link/" would otherwise name the target */
  CHECK(fs_tree_remove(at("link/"), problem, sizeof problem) == 0);
  CHECK(!exists(at("link")));
  CHECK(exists(at("target/keep")));
}

static void removeOfAFileOrOfNothing(void) {
  char problem[128];
  touch(at("single"));
  CHECK(fs_tree_remove(at("single"), problem, sizeof problem) == 0);
  CHECK(!exists(at("single")));
  CHECK(fs_tree_remove(at("never-made"), problem, sizeof problem) == 0);
}

static void removeRefusesTheRootAndDots(void) {
  char problem[128];
  const char *refused[] = {"/", "//", "", ".", "..", "a/.", "a/..", "./"};
  for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
    problem[0] = '\0';
    CHECK(fs_tree_remove(refused[i], problem, sizeof problem) == -1);
    CHECK(strcmp(problem, "invalid argument") == 0);
  }
}

static void removeBelowAFileFails(void) {
  char problem[128];
  touch(at("notdir"));
  CHECK(fs_tree_remove(at("notdir/x"), problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "not a directory") == 0);
  CHECK(exists(at("notdir")));
}

static void removeOfAReadOnlyFolderFails(void) {
  if (geteuid() == 0) return; /* root is not bound by permissions */
  char problem[128];
  size_t failed;
  CHECK(fs_tree_make(at("ro/inner"), &failed, problem, sizeof problem) == 0);
  touch(at("ro/inner/f"));
  CHECK(chmod(at("ro/inner"), 0555) == 0);
  CHECK(fs_tree_remove(at("ro"), problem, sizeof problem) == -1);
  CHECK(strcmp(problem, "permission denied") == 0);
  CHECK(chmod(at("ro/inner"), 0755) == 0);
  CHECK(fs_tree_remove(at("ro"), problem, sizeof problem) == 0);
}

int main(void) {
  snprintf(root, sizeof root, "/tmp/test_fs_tree.XXXXXX");
  if (!mkdtemp(root)) {
    perror("mkdtemp");
    return 1;
  }
  RUN(makeMakesEveryMissingParent);
  RUN(makeUnderAFileFailsAtTheFirstFolderItCannotMake);
  RUN(makeOverAFileSaysSo);
  RUN(makeOfNothingFails);
  RUN(removeTakesEverythingBelow);
  RUN(removeNeverFollowsALinkOutOfTheTree);
  RUN(removeOfALinkRemovesTheLinkOnly);
  RUN(removeOfAFileOrOfNothing);
  RUN(removeRefusesTheRootAndDots);
  RUN(removeBelowAFileFails);
  RUN(removeOfAReadOnlyFolderFails);
  char problem[128];
  CHECK(fs_tree_remove(root, problem, sizeof problem) == 0);
  CHECK(!exists(root));
  return TEST_SUMMARY();
}
