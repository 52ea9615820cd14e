/* fs_tree: mkdir -p and rm -rf without a shell (see fs_tree.h). */
#include "fs_tree.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"

static int failed(int e, char *problem, size_t len) {
  atomic_file_strerror(e, problem, len);
  return -1;
}

int fs_tree_make(const char *path, size_t *failed_at, char *problem, size_t len) {
  size_t n = strlen(path);
  *failed_at = 0;
  if (n == 0) return failed(ENOENT, problem, len);
  char *buf = malloc(n + 1);
  if (!buf) return failed(ENOMEM, problem, len);
  memcpy(buf, path, n + 1);
  /* each prefix that ends before a '/' or at the end, the first character skipped so that "/" is no prefix */
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    if (mkdir(buf, 0755) != 0 && errno != EEXIST) {
      int e = errno;
      free(buf);
      *failed_at = i;
      return failed(e, problem, len);
    }
    buf[i] = c;
  }
  free(buf);
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
    *failed_at = n;
    snprintf(problem, len, "a file of that name exists");
    return -1;
  }
  return 0;
}

static int remove_entry(int parent, const char *name);

/* Removes the entries of the open folder d (one pass); *removed counts them. 0, or -1 with errno set. */
static int remove_contents(DIR *d, int *removed) {
  for (;;) {
    errno = 0;
    struct dirent *ent = readdir(d);
    if (!ent) return errno == 0 ? 0 : -1;
    if (strcmp(ent->d_name, ".") == 0 || strcmp(ent->d_name, "..") == 0) continue;
    if (remove_entry(dirfd(d), ent->d_name) != 0) return -1;
    (*removed)++;
  }
}

/* Removes name, relative to the folder parent, without following it when it is a link. */
static int remove_entry(int parent, const char *name) {
  struct stat st;
  if (fstatat(parent, name, &st, AT_SYMLINK_NOFOLLOW) != 0) return errno == ENOENT ? 0 : -1;
  if (!S_ISDIR(st.st_mode)) return unlinkat(parent, name, 0) == 0 || errno == ENOENT ? 0 : -1;
  /* O_NOFOLLOW: a folder swapped for a link since fstatat fails here (ELOOP) instead of being entered */
  int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT ? 0 : -1;
  DIR *d = fdopendir(fd);
  if (!d) {
    int e = errno;
    close(fd);
    errno = e;
    return -1;
  }
  /* Entries removed while a folder is read may make readdir skip others on some file systems: read it again
   * while the folder is not empty and the last pass removed something. */
  int status = 0;
  for (;;) {
    int removed = 0;
    if (remove_contents(d, &removed) != 0) {
      status = -1;
      break;
    }
    if (unlinkat(parent, name, AT_REMOVEDIR) == 0 || errno == ENOENT) break;
    if ((errno != ENOTEMPTY && errno != EEXIST) || removed == 0) {
      status = -1;
      break;
    }
    rewinddir(d);
  }
  int e = errno;
  closedir(d);
  errno = e;
  return status;
}

int fs_tree_remove(const char *path, char *problem, size_t len) {
  size_t n = strlen(path);
  while (n > 1 && path[n - 1] == '/') n--;
  char *name = malloc(n + 1);
  if (!name) return failed(ENOMEM, problem, len);
  memcpy(name, path, n);
  name[n] = '\0';
  const char *slash = strrchr(name, '/');
  const char *last = slash ? slash + 1 : name;
  int status;
  if (strcmp(name, "/") == 0 || *last == '\0' || strcmp(last, ".") == 0 || strcmp(last, "..") == 0) {
    status = failed(EINVAL, problem, len);
  } else {
    status = remove_entry(AT_FDCWD, name) == 0 ? 0 : failed(errno, problem, len);
  }
  free(name);
  return status;
}
