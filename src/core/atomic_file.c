/* atomic_file: temporary file, sync, rename (see atomic_file.h). */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* mkstemps, fsync, fchmod, umask */
#endif
#include "atomic_file.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *atomic_file_strerror(int e, char *buf, size_t len) {
  snprintf(buf, len, "%s", strerror(e));
  for (char *c = buf; *c; c++) *c = (char)tolower((unsigned char)*c);
  return buf;
}

static int failed(int e, char *problem, size_t len) {
  atomic_file_strerror(e, problem, len);
  return -1;
}

int atomic_file_create(const char *path, int keep_extension, char **tmp, char *problem, size_t len) {
  *tmp = NULL;
  struct stat st;
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
    snprintf(problem, len, "%s", S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file");
    return -1;
  }
  /* the writer's host (letters and digits) and pid, so that a results folder's runner can remove the
   * temporary files of writers that were killed */
  char host[64] = "";
  if (gethostname(host, sizeof host) != 0) host[0] = '\0';
  host[sizeof host - 1] = '\0';
  for (char *c = host; *c; c++)
    if (!isalnum((unsigned char)*c)) *c = '_';
  size_t n = strlen(path) + strlen(host) + 48;
  char *name = malloc(n);
  if (!name) return failed(ENOMEM, problem, len);
  const char *slash = strrchr(path, '/');
  size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
  const char *base = path + dirlen;
  const char *ext = keep_extension ? strrchr(base, '.') : NULL;
  if (!ext || ext == base) ext = base + strlen(base); /* none kept (or none, or a hidden name) */
  snprintf(name, n, "%.*s.%.*s.tmp-%s-%ld-XXXXXX%s", (int)dirlen, path, (int)(ext - base), base, host,
           (long)getpid(), ext);
  int fd = mkstemps(name, (int)strlen(ext));
  if (fd < 0) {
    int e = errno;
    free(name);
    return failed(e, problem, len);
  }
  /* mkstemps makes the file 0600; a result gets the permissions any new file would */
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  *tmp = name;
  return fd;
}

static void sync_folder_of(const char *path) {
  const char *slash = strrchr(path, '/');
  char *dir = slash ? strndup(path, slash == path ? 1 : (size_t)(slash - path)) : strdup(".");
  if (!dir) return;
  int fd = open(dir, O_RDONLY);
  free(dir);
  if (fd < 0) return;
  fsync(fd); /* best effort: some file systems refuse to sync a folder */
  close(fd);
}

int atomic_file_commit(const char *tmp, const char *path, char *problem, size_t len) {
  /* flushed to disk before the rename, so that a crash cannot leave an empty file under the final name */
  int fd = open(tmp, O_RDONLY);
  int e = 0;
  if (fd < 0 || fsync(fd) != 0) e = errno;
  if (fd >= 0) close(fd);
  if (e == 0 && rename(tmp, path) != 0) e = errno;
  if (e != 0) {
    unlink(tmp);
    return failed(e, problem, len);
  }
  sync_folder_of(path);
  return 0;
}

void atomic_file_discard(char *tmp) {
  if (!tmp) return;
  unlink(tmp);
  free(tmp);
}
