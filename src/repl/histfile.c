/* histfile: readline's history, kept in a bounded file written atomically (see histfile.h). */
#include "repl/histfile.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <readline/history.h>

#include "atomic_file.h"

static char *path; /* NULL: no history file */
static int max;

typedef struct entries {
  char **items;
  size_t n, cap;
} entries;

static void free_entries(entries *e) {
  for (size_t i = 0; i < e->n; i++) free(e->items[i]);
  free(e->items);
  memset(e, 0, sizeof *e);
}

/* Takes s (malloc'ed); returns 0 when there is no memory for it (then s is freed). */
static int add_entry(entries *e, char *s) {
  if (e->n == e->cap) {
    size_t cap = e->cap ? 2 * e->cap : 64;
    char **items = realloc(e->items, cap * sizeof *items);
    if (items == NULL) {
      free(s);
      return 0;
    }
    e->items = items;
    e->cap = cap;
  }
  e->items[e->n++] = s;
  return 1;
}

/* \n back to a newline and \\ to a backslash, in place; any other escape is kept as it is. */
static void unescape(char *s) {
  char *out = s;
  for (; *s; s++) {
    if (s[0] == '\\' && (s[1] == 'n' || s[1] == '\\')) *out++ = *++s == 'n' ? '\n' : '\\';
    else *out++ = *s;
  }
  *out = '\0';
}

/* The entries of the file at p, oldest first; none when it cannot be read (a first session). */
static void read_entries(const char *p, entries *e) {
  memset(e, 0, sizeof *e);
  FILE *f = fopen(p, "r");
  if (f == NULL) return;
  char *line = NULL;
  size_t size = 0;
  ssize_t n;
  int escaped = 0;
  for (int first = 1; (n = getline(&line, &size, f)) >= 0; first = 0) {
    if (n > 0 && line[n - 1] == '\n') line[--n] = '\0';
    if (first && strcmp(line, HISTFILE_HEADER) == 0) {
      escaped = 1;
      continue;
    }
    if (escaped) unescape(line);
    char *copy = strdup(line);
    if (copy == NULL || !add_entry(e, copy)) break;
  }
  free(line);
  fclose(f);
}

static int write_escaped(FILE *f, const char *s) {
  for (; *s; s++) {
    if (*s == '\n') fputs("\\n", f);
    else if (*s == '\\') fputs("\\\\", f);
    else fputc(*s, f);
  }
  return fputc('\n', f);
}

/* Writes the last max entries of e to p, atomically; returns 0, or -1 (the old file is left as it was). */
static int write_entries(const char *p, const entries *e) {
  char problem[128], *tmp;
  int fd = atomic_file_create(p, 0, &tmp, problem, sizeof problem);
  if (fd < 0) return -1;
  fchmod(fd, S_IRUSR | S_IWUSR); /* what was typed may be private, as a shell's history is */
  FILE *f = fdopen(fd, "w");
  if (f == NULL) {
    close(fd);
    atomic_file_discard(tmp);
    return -1;
  }
  int failed = fprintf(f, "%s\n", HISTFILE_HEADER) < 0;
  for (size_t i = e->n > (size_t)max ? e->n - (size_t)max : 0; i < e->n && !failed; i++)
    failed = write_escaped(f, e->items[i]) == EOF;
  failed |= fclose(f) != 0;
  if (failed) {
    atomic_file_discard(tmp);
    return -1;
  }
  int status = atomic_file_commit(tmp, p, problem, sizeof problem);
  free(tmp);
  return status;
}

/* $BONELAB_HISTORY, else ~/.bonelab_history; NULL when there is to be no file. */
static char *history_path(void) {
  const char *env = getenv("BONELAB_HISTORY");
  if (env) return env[0] ? strdup(env) : NULL;
  const char *home = getenv("HOME");
  if (home == NULL || home[0] == '\0') return NULL;
  size_t n = strlen(home) + sizeof "/.bonelab_history";
  char *p = malloc(n);
  if (p) snprintf(p, n, "%s/.bonelab_history", home);
  return p;
}

void histfile_open(int max_entries) {
  max = max_entries;
  stifle_history(max);
  path = history_path();
  if (path == NULL) return;
  entries e;
  read_entries(path, &e);
  for (size_t i = e.n > (size_t)max ? e.n - (size_t)max : 0; i < e.n; i++) add_history(e.items[i]);
  free_entries(&e);
}

/* The same chunk twice in a row is kept once, as shells do with ignoredups. */
static int is_last(const char *chunk) {
  HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
  return last && strcmp(last->line, chunk) == 0;
}

void histfile_remember(const char *chunk) {
  if (chunk[0] == '\0' || is_last(chunk)) return;
  add_history(chunk);
  if (path == NULL) return;
  entries e;
  read_entries(path, &e);
  char *copy = strdup(chunk);
  if (copy && add_entry(&e, copy)) write_entries(path, &e); /* a history that cannot be kept is no error */
  free_entries(&e);
}

void histfile_close(void) {
  free(path);
  path = NULL;
}
