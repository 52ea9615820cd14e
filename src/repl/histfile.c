/* histfile: readline's history, kept in a bounded file (see histfile.h). */
#include "repl/histfile.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/history.h>

static char *path; /* NULL: no history file */
static int max;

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
  read_history(path); /* a missing file is a first session */
  history_truncate_file(path, max);
}

/* The same chunk twice in a row is kept once, as shells do with ignoredups. */
static int is_last(const char *chunk) {
  HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
  return last && strcmp(last->line, chunk) == 0;
}

void histfile_remember(const char *chunk) {
  if (chunk[0] == '\0' || is_last(chunk)) return;
  add_history(chunk);
  /* Appending at once keeps what was typed even when the session ends by os.exit or a signal. */
  if (path && append_history(1, path) != 0) write_history(path);
}

void histfile_close(void) {
  if (path) history_truncate_file(path, max);
  free(path);
  path = NULL;
}
