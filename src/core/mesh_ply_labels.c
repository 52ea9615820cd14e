/* mesh_ply_labels: label sets as PLY vertex properties and header comments (see mesh_ply_labels.h). */
#include "mesh_ply_labels.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define COMMENT_TAG "bonelab labels"
#define MAX_COMMENTS 60000 /* bytes: mesh_load reads the first 64 KiB of a file for its header */

static int openmesh_name(const char *name) {
  static const char *const names[] = {"x",   "y",     "z",    "nx",    "ny",          "nz",
                                      "u",   "v",     "s",    "t",     "red",         "green",
                                      "blue", "alpha", "diffuse_red", "diffuse_green", "diffuse_blue"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (strcmp(name, names[i]) == 0) return 1;
  return 0;
}

int ply_labels_check(const mesh_t *m, const char *field, char problem[BL_ERRLEN]) {
  for (size_t i = 0; i < m->nlabels; i++) {
    const char *name = m->labels[i].name;
    if (openmesh_name(name)) {
      snprintf(problem, BL_ERRLEN, "label set '%s' cannot be a PLY vertex property (a PLY reader takes that "
                                   "name for a coordinate, a normal or a colour)", name);
      return -1;
    }
    if (field && strcmp(name, field) == 0) {
      snprintf(problem, BL_ERRLEN, "label set '%s' has the name of the field saved with it", name);
      return -1;
    }
  }
  return 0;
}

/* ---- writing ---- */

typedef struct text {
  char *s;
  size_t n, cap;
  int failed;
} text_t;

static void put(text_t *t, const char *s, size_t n) {
  if (t->failed) return;
  if (t->n + n + 1 > t->cap) {
    size_t cap = 2 * (t->n + n + 1);
    char *grown = realloc(t->s, cap);
    if (!grown) {
      t->failed = 1;
      return;
    }
    t->s = grown, t->cap = cap;
  }
  memcpy(t->s + t->n, s, n);
  t->n += n;
  t->s[t->n] = '\0';
}

static void put_str(text_t *t, const char *s) { put(t, s, strlen(s)); }

static int escaped(unsigned char c) { return c <= ' ' || c == 0x7f || c == '%'; }

static void put_name(text_t *t, const char *name) {
  for (const unsigned char *p = (const unsigned char *)name; *p; p++) {
    char buf[4];
    if (escaped(*p)) snprintf(buf, sizeof buf, "%%%02X", *p);
    else buf[0] = (char)*p, buf[1] = '\0';
    put_str(t, buf);
  }
}

char *ply_labels_comments(const mesh_t *m, char problem[BL_ERRLEN]) {
  text_t t = {NULL, 0, 0, 0};
  put(&t, "", 0);
  for (size_t i = 0; i < m->nlabels; i++) {
    const mesh_labels_t *l = &m->labels[i];
    if (l->nnames == 0) continue;
    put_str(&t, "comment " COMMENT_TAG " ");
    put_str(&t, l->name);
    for (size_t k = 0; k < l->nnames; k++) {
      char value[16];
      snprintf(value, sizeof value, " %ld ", (long)l->names[k].value);
      put_str(&t, value);
      put_name(&t, l->names[k].name);
    }
    put_str(&t, "\n");
  }
  if (t.failed) {
    free(t.s);
    snprintf(problem, BL_ERRLEN, "not enough memory");
    return NULL;
  }
  if (t.n > MAX_COMMENTS) {
    free(t.s);
    snprintf(problem, BL_ERRLEN, "the names of the label sets take %zu bytes, more than a PLY header here may "
                                 "(%d)", t.n, MAX_COMMENTS);
    return NULL;
  }
  return t.s;
}

/* ---- reading ---- */

static int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/* Decodes the %XX of word (len bytes) into a new string; NULL for a bad escape or an empty result (or out
 * of memory, told apart by *nomem). */
static char *decode_name(const char *word, size_t len, int *nomem) {
  char *out = malloc(len + 1);
  size_t n = 0;
  if (!out) {
    *nomem = 1;
    return NULL;
  }
  for (size_t i = 0; i < len; i++) {
    if (word[i] != '%') {
      out[n++] = word[i];
      continue;
    }
    int hi = i + 2 < len ? hex_digit(word[i + 1]) : -1, lo = i + 2 < len ? hex_digit(word[i + 2]) : -1;
    if (hi < 0 || lo < 0 || (hi == 0 && lo == 0)) { /* cut short, not hex, or a NUL */
      free(out);
      return NULL;
    }
    out[n++] = (char)(hi * 16 + lo);
    i += 2;
  }
  out[n] = '\0';
  if (n == 0) {
    free(out);
    return NULL;
  }
  return out;
}

static void free_names(mesh_label_name_t *names, size_t n) {
  for (size_t i = 0; i < n; i++) free(names[i].name);
  free(names);
}

static int bad_comment(const char *comment, char problem[BL_ERRLEN]) {
  snprintf(problem, BL_ERRLEN, "PLY comment '%.80s' is not understood (bonelab labels <set> <value> <name> ...)",
           comment);
  return -1;
}

/* The names that comment gives to the values of set (when it is a bonelab labels comment for set):
 * returns 1 and *names, 0 when the comment is about something else, -1 with a problem. */
static int parse_comment(const char *comment, const char *set, mesh_label_name_t **names, size_t *nnames,
                         char problem[BL_ERRLEN]) {
  size_t tag = strlen(COMMENT_TAG);
  if (strncmp(comment, COMMENT_TAG, tag) != 0 || !isspace((unsigned char)comment[tag])) return 0;
  const char *p = comment + tag;
  while (isspace((unsigned char)*p)) p++;
  size_t setlen = strcspn(p, " \t");
  if (setlen == 0) return bad_comment(comment, problem);
  if (setlen != strlen(set) || strncmp(p, set, setlen) != 0) return 0;
  p += setlen;
  size_t cap = 8, n = 0;
  mesh_label_name_t *out = malloc(cap * sizeof *out);
  int nomem = !out;
  while (!nomem) {
    while (*p == ' ' || *p == '\t') p++;
    if (!*p) break;
    char *end;
    errno = 0;
    long long value = strtoll(p, &end, 10);
    if (end == p || (*end != ' ' && *end != '\t') || errno || value < INT32_MIN || value > INT32_MAX) break;
    p = end;
    while (*p == ' ' || *p == '\t') p++;
    size_t len = strcspn(p, " \t");
    char *name = len ? decode_name(p, len, &nomem) : NULL;
    if (!name) break;
    if (n == cap) {
      mesh_label_name_t *grown = realloc(out, 2 * cap * sizeof *out);
      if (!grown) {
        free(name);
        nomem = 1;
        break;
      }
      out = grown, cap *= 2;
    }
    out[n].value = (int32_t)value;
    out[n++].name = name;
    p += len;
  }
  if (nomem || *p) {
    free_names(out, n);
    if (nomem) snprintf(problem, BL_ERRLEN, "not enough memory");
    return nomem ? -1 : bad_comment(comment, problem);
  }
  *names = out;
  *nnames = n;
  return 1;
}

int ply_labels_apply(mesh_t *m, const ply_extras_t *x, char problem[BL_ERRLEN]) {
  for (size_t i = 0; i < x->nints; i++) {
    const ply_int_property_t *q = &x->ints[i];
    if (!q->fits || openmesh_name(q->name) || !mesh_label_set_name_ok(q->name) || x->nvertices != m->nvertices)
      continue;
    mesh_label_name_t *names = NULL;
    size_t nnames = 0;
    for (size_t c = 0; c < x->ncomments && !names; c++)
      if (parse_comment(x->comments[c], q->name, &names, &nnames, problem) < 0) return -1;
    int status = mesh_set_labels(m, q->name, q->values, names, nnames, problem);
    free_names(names, nnames);
    if (status != 0) return -1; /* names given twice: a broken bonelab comment; or out of memory */
  }
  return 0;
}
