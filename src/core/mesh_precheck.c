/* mesh_precheck: the checks of a mesh file before OpenMesh parses it (see mesh_precheck.h). */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* getline */
#endif
#include "mesh_precheck.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "decimal.h"

/* ---- STL ---- */

static uint32_t le_u32(const unsigned char *b) {
  return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static int starts_with_solid(const char *head, size_t nhead) {
  size_t i = 0;
  while (i < nhead && isspace((unsigned char)head[i])) i++;
  return nhead - i >= 5 && strncmp(head + i, "solid", 5) == 0;
}

int precheck_stl(const char *head, size_t nhead, size_t size, int *binary, uint32_t *ntri, char *problem) {
  if (size >= 84) {
    *ntri = le_u32((const unsigned char *)head + 80);
    if (size == 84 + 50 * (unsigned long long)*ntri) {
      *binary = 1;
      return 0;
    }
  }
  /* "solid" and text: ASCII. Binary files whose exporter wrote "solid" in the header (many do) show NUL or
   * other control bytes after it, in the triangle records. */
  if (starts_with_solid(head, nhead)) {
    int text = 1;
    for (size_t i = 0; i < nhead && text; i++) {
      unsigned char c = (unsigned char)head[i];
      if (c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') text = 0;
    }
    if (text) {
      *binary = 0;
      return 0;
    }
  }
  if (size < 84) {
    snprintf(problem, BL_ERRLEN, "truncated binary STL (84 bytes expected, %zu found)", size);
    return -1;
  }
  unsigned long long expected = 84 + 50 * (unsigned long long)*ntri;
  if (size < expected)
    snprintf(problem, BL_ERRLEN, "truncated binary STL (%llu bytes expected, %zu found)", expected, size);
  else
    snprintf(problem, BL_ERRLEN, "binary STL of %lu triangles should be %llu bytes, but it is %zu",
             (unsigned long)*ntri, expected, size);
  return -1;
}

/* ---- shared by PLY and OFF ---- */

static const char *plural_of(const char *element) {
  if (strcmp(element, "vertex") == 0) return "vertices";
  if (strcmp(element, "face") == 0) return "faces";
  return NULL;
}

/* A count as the header has it: anything but a plain non-negative decimal is reported verbatim. */
static int declared_count(const char *what, const char *text, size_t len, size_t size, size_t min_bytes,
                          const char *format, char *problem) {
  char word[32];
  if (len >= sizeof word) len = sizeof word - 1;
  memcpy(word, text, len);
  word[len] = '\0';
  char *end;
  errno = 0;
  long long n = strtoll(word, &end, 10);
  if (len == 0 || *end || n < 0 || errno) {
    snprintf(problem, BL_ERRLEN, "%s header declares %s %s", format, word, what);
    return -1;
  }
  if ((unsigned long long)n > size / min_bytes) {
    snprintf(problem, BL_ERRLEN, "%s header declares %lld %s, more than %zu bytes can hold", format, n, what,
             size);
    return -1;
  }
  return 0;
}

/* Whitespace-separated words of [p, end), at most max of them kept; returns how many there are */
static size_t split_words(const char *p, const char *end, const char **word, size_t *len, size_t max) {
  size_t n = 0;
  while (p < end) {
    while (p < end && isspace((unsigned char)*p)) p++;
    if (p == end) break;
    const char *start = p;
    while (p < end && !isspace((unsigned char)*p)) p++;
    if (n < max) word[n] = start, len[n] = (size_t)(p - start);
    n++;
  }
  return n;
}

static int word_is(const char *w, size_t len, const char *s) { return len == strlen(s) && memcmp(w, s, len) == 0; }

/* ---- PLY ---- */

typedef struct ply_type {
  const char *name, *alias;
  int size;     /* bytes in binary files */
  int floating; /* read as float (4) or double (8) */
  double min, max;
} ply_type_t;

static const ply_type_t ply_types[] = {
    {"char", "int8", 1, 0, -128, 127},        {"uchar", "uint8", 1, 0, 0, 255},
    {"short", "int16", 2, 0, -32768, 32767},  {"ushort", "uint16", 2, 0, 0, 65535},
    {"int", "int32", 4, 0, -2147483648.0, 2147483647.0}, {"uint", "uint32", 4, 0, 0, 4294967295.0},
    {"float", "float32", 4, 4, -FLT_MAX, FLT_MAX}, {"double", "float64", 8, 8, -DBL_MAX, DBL_MAX},
};

static const ply_type_t *ply_type(const char *w, size_t len) {
  for (size_t i = 0; i < sizeof ply_types / sizeof ply_types[0]; i++)
    if (word_is(w, len, ply_types[i].name) || word_is(w, len, ply_types[i].alias)) return &ply_types[i];
  return NULL;
}

enum { PLY_MAX_ELEMENTS = 16, PLY_MAX_PROPERTIES = 64 };

typedef struct ply_property {
  const ply_type_t *type;
  const ply_type_t *count; /* NULL for a scalar, the count's type for a list */
  const char *name;        /* in the header text, not NUL-terminated */
  size_t name_len;
} ply_property_t;

typedef struct ply_element {
  char name[32];
  unsigned long long count;
  int nprops;
  ply_property_t props[PLY_MAX_PROPERTIES];
} ply_element_t;

typedef struct ply_header {
  int format; /* 0 ascii, 1 binary little endian, 2 binary big endian */
  int nelements;
  ply_element_t elements[PLY_MAX_ELEMENTS];
  size_t body; /* offset of the first byte of data, as OpenMesh will seek to it */
} ply_header_t;

/* "vertex 3", "face 3", "'edge' element 3" */
static void ply_item(const ply_element_t *e, unsigned long long i, char *out, size_t n) {
  if (strcmp(e->name, "vertex") == 0 || strcmp(e->name, "face") == 0) snprintf(out, n, "%s %llu", e->name, i);
  else snprintf(out, n, "'%s' element %llu", e->name, i);
}

static void ply_items(const ply_element_t *e, char *out, size_t n) {
  const char *plural = plural_of(e->name);
  if (plural) snprintf(out, n, "%s", plural);
  else snprintf(out, n, "'%s' elements", e->name);
}

static int ply_bad_line(char *problem, size_t number, const char *line, const char *next) {
  int shown = (int)(next - line);
  for (int i = 0; i < shown; i++)
    if ((unsigned char)line[i] < 32 && line[i] != '\t') shown = i;
  if (shown > 40) shown = 40;
  while (shown > 0 && isspace((unsigned char)line[shown - 1])) shown--;
  snprintf(problem, BL_ERRLEN, "PLY header line %zu is not understood ('%.*s')", number, shown, line);
  return -1;
}

static int ply_nomem(char *problem) {
  snprintf(problem, BL_ERRLEN, "not enough memory");
  return -1;
}

/* Keeps the text of a comment line (after "comment" and its blanks, without the line's end) in x. */
static int ply_keep_comment(ply_extras_t *x, const char *text, const char *next) {
  while (text < next && (*text == ' ' || *text == '\t')) text++;
  const char *end = next;
  while (end > text && isspace((unsigned char)end[-1])) end--;
  char **grown = realloc(x->comments, (x->ncomments + 1) * sizeof *grown);
  if (!grown) return -1;
  x->comments = grown;
  if (!(x->comments[x->ncomments] = malloc((size_t)(end - text) + 1))) return -1;
  memcpy(x->comments[x->ncomments], text, (size_t)(end - text));
  x->comments[x->ncomments++][end - text] = '\0';
  return 0;
}

/* The header, line by line: OpenMesh reads it word by word with >> and loops for ever once its stream has
 * failed (a version or a count that is not a number) or never sees end_header. Comments go to x (if any). */
static int ply_parse_header(const char *head, size_t nhead, size_t size, ply_header_t *h, ply_extras_t *x,
                            char *problem) {
  memset(h, 0, sizeof *h);
  h->format = -1;
  if (!(nhead >= 4 && strncmp(head, "ply", 3) == 0 && (head[3] == '\n' || head[3] == '\r'))) {
    snprintf(problem, BL_ERRLEN, "not a PLY file (it does not start with 'ply')");
    return -1;
  }
  const char *end = head + nhead;
  const char *first = memchr(head, '\n', nhead);
  if (!first) {
    snprintf(problem, BL_ERRLEN, "PLY header does not end (no end_header)");
    return -1;
  }
  const char *line = first + 1;
  /* where OpenMesh's stream stands after the previous keyword's words: after a getline (the first line,
   * comments) at the start of the next line, otherwise just after the last word read */
  size_t stream_pos = (size_t)(line - head);
  for (size_t number = 2; line < end; number++) {
    const char *next = memchr(line, '\n', (size_t)(end - line));
    if (!next) break;
    const char *w[6];
    size_t len[6];
    size_t n = split_words(line, next, w, len, 6);
    int ok = memchr(line, '\0', (size_t)(next - line)) == NULL;
    int comment = 0;
    if (!ok) return ply_bad_line(problem, number, line, next);
    if (n == 0) {
      line = next + 1;
      continue;
    }
    if (word_is(w[0], len[0], "end_header")) {
      if (n != 1) return ply_bad_line(problem, number, line, next);
      if (h->format < 0) {
        snprintf(problem, BL_ERRLEN, "PLY header has no format line");
        return -1;
      }
      /* OpenMesh seeks back to where its stream stood before reading "end_header", then skips 12 bytes, or
       * 14 when the two bytes there are CR LF: its idea of where binary data starts, which is ours too */
      if (h->format == 0) {
        h->body = (size_t)(next + 1 - head);
      } else {
        int crlf = stream_pos + 1 < nhead && head[stream_pos] == '\r' && head[stream_pos + 1] == '\n';
        h->body = stream_pos + (crlf ? 14 : 12);
        if (h->body > size) h->body = size;
      }
      return 0;
    } else if (word_is(w[0], len[0], "comment")) {
      comment = 1;
      if (x && ply_keep_comment(x, w[0] + len[0], next) != 0) return ply_nomem(problem);
    } else if (word_is(w[0], len[0], "obj_info")) {
      /* OpenMesh reads its words as keywords: harmless unless one of them is one */
      for (size_t i = 1; i < n && i < 6; i++)
        if (word_is(w[i], len[i], "element") || word_is(w[i], len[i], "property") ||
            word_is(w[i], len[i], "format") || word_is(w[i], len[i], "end_header") ||
            word_is(w[i], len[i], "comment"))
          ok = 0;
      ok = ok && n <= 6;
    } else if (word_is(w[0], len[0], "format")) {
      ok = n == 3 && h->format < 0;
      if (ok) {
        h->format = word_is(w[1], len[1], "ascii") ? 0 : word_is(w[1], len[1], "binary_little_endian") ? 1
                    : word_is(w[1], len[1], "binary_big_endian") ? 2 : -1;
        ok = h->format >= 0;
      }
      /* the version is read as a float */
      for (size_t i = 0; ok && i < len[2]; i++) ok = isdigit((unsigned char)w[2][i]) || w[2][i] == '.';
      ok = ok && isdigit((unsigned char)w[2][0]) && len[2] < 10;
    } else if (word_is(w[0], len[0], "element")) {
      ok = n == 3 && h->nelements < PLY_MAX_ELEMENTS;
      if (!ok && n == 3) {
        snprintf(problem, BL_ERRLEN, "PLY header has more than %d elements", PLY_MAX_ELEMENTS);
        return -1;
      }
      if (ok) {
        ply_element_t *e = &h->elements[h->nelements++];
        snprintf(e->name, sizeof e->name, "%.*s", (int)(len[1] < 31 ? len[1] : 31), w[1]);
        char what[64];
        ply_items(e, what, sizeof what);
        /* a vertex takes at least 3 bytes (three 1-byte properties), anything else at least one; the count
         * is read as an unsigned int */
        if (declared_count(what, w[2], len[2], size, strcmp(e->name, "vertex") == 0 ? 3 : 1, "PLY", problem))
          return -1;
        e->count = strtoull(w[2], NULL, 10);
      }
    } else if (word_is(w[0], len[0], "property")) {
      ply_element_t *e = h->nelements ? &h->elements[h->nelements - 1] : NULL;
      ply_property_t prop = {NULL, NULL, NULL, 0};
      if (n >= 2 && word_is(w[1], len[1], "list")) {
        ok = n == 5 && (prop.count = ply_type(w[2], len[2])) && (prop.type = ply_type(w[3], len[3])) &&
             !prop.count->floating;
        if (ok) prop.name = w[4], prop.name_len = len[4];
      } else {
        ok = n == 3 && (prop.type = ply_type(w[1], len[1]));
        if (ok) prop.name = w[2], prop.name_len = len[2];
      }
      ok = ok && e;
      if (ok && e->nprops == PLY_MAX_PROPERTIES) {
        snprintf(problem, BL_ERRLEN, "PLY header has more than %d properties in an element", PLY_MAX_PROPERTIES);
        return -1;
      }
      if (ok) e->props[e->nprops++] = prop;
    } else {
      ok = 0;
    }
    if (!ok) return ply_bad_line(problem, number, line, next);
    if (comment) {
      stream_pos = (size_t)(next + 1 - head);
    } else { /* just after the line's last word */
      const char *p = next;
      while (p > line && isspace((unsigned char)p[-1])) p--;
      stream_pos = (size_t)(p - head);
    }
    line = next + 1;
  }
  snprintf(problem, BL_ERRLEN, "PLY header does not end (no end_header)");
  return -1;
}

/* The type as which OpenMesh's ASCII reader reads a property of an element with >>, which may not be the
 * header's: vertex coordinates, normals and texture coordinates go into floats whatever their type
 * (so a double 1e300 fails the stream), colours into ints unless they are floats (so a double 0.5 is
 * read as 0, and ".5" as the next value). Everything else as the header declares it. */
static const ply_type_t *ply_read_as(const ply_element_t *e, const ply_property_t *p) {
  static const char *const floats[] = {"x", "y", "z", "nx", "ny", "nz", "u", "v", "s", "t", "texture_u",
                                       "texture_v", "texture_s", "texture_t"};
  static const char *const colours[] = {"red", "green", "blue", "alpha", "diffuse_red", "diffuse_green",
                                        "diffuse_blue", "diffuse_alpha"};
  if (p->count || strcmp(e->name, "vertex") != 0) return p->type;
  for (size_t i = 0; i < sizeof floats / sizeof floats[0]; i++)
    if (word_is(p->name, p->name_len, floats[i])) return ply_type("float", 5);
  for (size_t i = 0; i < sizeof colours / sizeof colours[0]; i++)
    if (word_is(p->name, p->name_len, colours[i]))
      return p->type->floating == 4 ? p->type : ply_type("int", 3);
  return p->type;
}

/* A word of an ASCII body as C++'s >> reads it into type t: it must be all of the word (or the next read
 * starts in its middle) and in range (or the stream fails). Returns 0, or -1 with what is wrong with it
 * ("not a number", "too large for a float", "out of the range of a uchar") in why. */
static int ply_word_ok(const char *w, const ply_type_t *t, double *value, char why[64]) {
  if (t->floating) {
    float f;
    decimal_status_t d = t->floating == 4 ? decimal_float(w, &f) : decimal_double(w, value);
    if (d != DECIMAL_OK) {
      snprintf(why, 64, "%s", decimal_problem(d, t->floating == 4 ? "float" : "double"));
      return -1;
    }
    if (t->floating == 4) *value = f;
    return 0;
  }
  char *end;
  errno = 0;
  long long v = strtoll(w, &end, 10);
  if (end == w || *end) {
    snprintf(why, 64, "not an integer");
    return -1;
  }
  if (errno || (double)v < t->min || (double)v > t->max) {
    snprintf(why, 64, "out of the range of a%s %s", t->name[0] == 'i' ? "n" : "", t->name);
    return -1;
  }
  *value = (double)v;
  return 0;
}

/* What the body checks collect: the values of the vertex element's scalar integer properties. */
typedef struct ply_collector {
  ply_extras_t *x;              /* NULL: nothing is collected */
  int element;                  /* the vertex element's index, or -1 */
  int any;                      /* some slot is not -1 */
  int slot[PLY_MAX_PROPERTIES]; /* property k of the vertex element goes to x->ints[slot[k]], or nowhere (-1) */
} ply_collector_t;

static int ply_collector_init(const ply_header_t *h, ply_extras_t *x, ply_collector_t *c, char *problem) {
  c->x = x;
  c->element = -1;
  c->any = 0;
  for (int e = 0; x && e < h->nelements && c->element < 0; e++)
    if (strcmp(h->elements[e].name, "vertex") == 0) c->element = e;
  if (c->element < 0) return 0;
  const ply_element_t *el = &h->elements[c->element];
  x->nvertices = (size_t)el->count;
  for (int k = 0; k < el->nprops; k++) {
    const ply_property_t *p = &el->props[k];
    c->slot[k] = -1;
    if (p->count || p->type->floating) continue;
    ply_int_property_t *grown = realloc(x->ints, (x->nints + 1) * sizeof *grown);
    if (!grown) return ply_nomem(problem);
    x->ints = grown;
    ply_int_property_t *q = &x->ints[x->nints];
    q->name = malloc(p->name_len + 1);
    q->values = malloc((el->count ? (size_t)el->count : 1) * sizeof *q->values);
    q->fits = 1;
    x->nints++; /* counted now, so that ply_extras_free frees what was made */
    if (!q->name || !q->values) return ply_nomem(problem);
    memcpy(q->name, p->name, p->name_len);
    q->name[p->name_len] = '\0';
    c->slot[k] = (int)x->nints - 1;
    c->any = 1;
  }
  return 0;
}

/* Value v of property k of item i of element e, kept when it is one of the collected. */
static void ply_collect(const ply_collector_t *c, int e, int k, unsigned long long i, double v) {
  if (e != c->element || c->slot[k] < 0) return;
  ply_int_property_t *q = &c->x->ints[c->slot[k]];
  if (v > INT32_MAX) q->fits = 0;
  else q->values[i] = (int32_t)v;
}

static int ply_check_ascii(FILE *f, const ply_header_t *h, const ply_collector_t *collect, char *problem) {
  char *line = NULL, item[80], items[64];
  size_t cap = 0, number = 0;
  int status = -1;
  if (fseek(f, (long)h->body, SEEK_SET) != 0) goto io;
  for (int e = 0; e < h->nelements; e++) {
    const ply_element_t *el = &h->elements[e];
    for (unsigned long long i = 0; i < el->count; i++) {
      ssize_t n;
      char *p;
      do { /* blank lines are skipped by >> too */
        n = getline(&line, &cap, f);
        number++;
        p = line;
        if (n >= 0)
          while (*p && isspace((unsigned char)*p)) p++;
      } while (n >= 0 && !*p);
      if (n < 0) {
        ply_items(el, items, sizeof items);
        snprintf(problem, BL_ERRLEN, "PLY file ends after %llu of %llu %s", i, el->count, items);
        goto done;
      }
      ply_item(el, i + 1, item, sizeof item);
      for (int k = 0; k < el->nprops; k++) {
        const ply_property_t *pr = &el->props[k];
        double count = 1;
        for (int c = pr->count ? -1 : 0; c < count; c++) {
          while (*p && isspace((unsigned char)*p)) p++;
          char *w = p;
          while (*p && !isspace((unsigned char)*p)) p++;
          if (w == p) {
            snprintf(problem, BL_ERRLEN, "PLY %s has fewer values than the header declares", item);
            goto done;
          }
          char saved = *p;
          *p = '\0';
          double v;
          char why[64], as[96] = "";
          const ply_type_t *t = c < 0 ? pr->count : ply_read_as(el, pr);
          if (ply_word_ok(w, t, &v, why) != 0) {
            if (t != (c < 0 ? pr->count : pr->type))
              snprintf(as, sizeof as, ": bonelab reads %.*s as a%s %s %s", (int)pr->name_len, pr->name,
                       t->floating ? "" : "n", t->name, t->floating ? "whatever its type" : "unless it is a float");
            snprintf(problem, BL_ERRLEN, "PLY %s: %s%.*s is %s ('%.20s')%s", item, c < 0 ? "the count of " : "",
                     (int)pr->name_len, pr->name, why, w, as);
            goto done;
          }
          *p = saved;
          if (!pr->count) ply_collect(collect, e, k, i, v);
          if (c < 0) {
            if (v < 0) {
              snprintf(problem, BL_ERRLEN, "PLY %s has a list of %g values", item, v);
              goto done;
            }
            count = v;
          }
        }
      }
      while (*p && isspace((unsigned char)*p)) p++;
      if (*p) {
        snprintf(problem, BL_ERRLEN, "PLY %s has more values than the header declares", item);
        goto done;
      }
    }
  }
  status = 0;
  goto done;
io:
  snprintf(problem, BL_ERRLEN, "read error");
done:
  free(line);
  return status;
}

/* An integer of a binary body (a list count, a value) */
static double ply_binary_int(const unsigned char *b, const ply_type_t *t, int big_endian) {
  unsigned long long u = 0;
  for (int i = 0; i < t->size; i++) u |= (unsigned long long)b[big_endian ? t->size - 1 - i : i] << (8 * i);
  if (t->min < 0 && t->size < 8 && (u >> (8 * t->size - 1)) & 1) return (double)u - ldexp(1, 8 * t->size);
  return (double)u;
}

/* Reads the n items of fixed size of element e, to collect their integers. */
static int ply_collect_fixed(FILE *f, const ply_header_t *h, int e, size_t fixed, const ply_collector_t *c) {
  const ply_element_t *el = &h->elements[e];
  unsigned char item[PLY_MAX_PROPERTIES * 8];
  for (unsigned long long i = 0; i < el->count; i++) {
    if (fread(item, 1, fixed, f) != fixed) return -1;
    size_t at = 0;
    for (int k = 0; k < el->nprops; k++) {
      if (c->slot[k] >= 0) ply_collect(c, e, k, i, ply_binary_int(item + at, el->props[k].type, h->format == 2));
      at += (size_t)el->props[k].type->size;
    }
  }
  return 0;
}

static int ply_check_binary(FILE *f, const ply_header_t *h, size_t size, const ply_collector_t *collect,
                            char *problem) {
  char item[80], items[64];
  size_t pos = h->body;
  if (fseek(f, (long)pos, SEEK_SET) != 0) {
    snprintf(problem, BL_ERRLEN, "read error");
    return -1;
  }
  for (int e = 0; e < h->nelements; e++) {
    const ply_element_t *el = &h->elements[e];
    int has_list = 0;
    size_t fixed = 0;
    for (int k = 0; k < el->nprops; k++) {
      if (el->props[k].count) has_list = 1;
      else fixed += (size_t)el->props[k].type->size;
    }
    int collecting = e == collect->element && collect->any;
    if (!has_list) { /* every item the same size: one comparison */
      if ((unsigned long long)fixed * el->count > size - pos) {
        ply_items(el, items, sizeof items);
        snprintf(problem, BL_ERRLEN, "PLY file ends before its %llu %s", el->count, items);
        return -1;
      }
      if (collecting && ply_collect_fixed(f, h, e, fixed, collect) != 0) goto short_file;
      pos += fixed * el->count;
      if (fseek(f, (long)pos, SEEK_SET) != 0) return -1;
      continue;
    }
    for (unsigned long long i = 0; i < el->count; i++) {
      for (int k = 0; k < el->nprops; k++) {
        const ply_property_t *pr = &el->props[k];
        double count = 1;
        if (pr->count) {
          unsigned char b[8];
          if (fread(b, 1, (size_t)pr->count->size, f) != (size_t)pr->count->size) goto short_file;
          pos += (size_t)pr->count->size;
          count = ply_binary_int(b, pr->count, h->format == 2);
          if (count < 0 || count * pr->type->size > (double)(size - pos)) {
            ply_item(el, i + 1, item, sizeof item);
            snprintf(problem, BL_ERRLEN, "PLY %s has a list of %.0f values, more than the file holds", item,
                     count);
            return -1;
          }
        }
        size_t skip = (size_t)count * (size_t)pr->type->size;
        if (skip > size - pos) goto short_file;
        if (collecting && !pr->count && collect->slot[k] >= 0) {
          unsigned char b[8];
          if (fread(b, 1, skip, f) != skip) goto short_file;
          ply_collect(collect, e, k, i, ply_binary_int(b, pr->type, h->format == 2));
        }
        pos += skip;
        if (skip && fseek(f, (long)pos, SEEK_SET) != 0) goto short_file;
      }
    }
    continue;
  short_file:
    ply_items(el, items, sizeof items);
    snprintf(problem, BL_ERRLEN, "PLY file ends in its %s", items);
    return -1;
  }
  return 0;
}

int precheck_ply(FILE *f, const char *head, size_t nhead, size_t size, ply_extras_t *x, char *problem) {
  if (x) memset(x, 0, sizeof *x);
  ply_header_t *h = malloc(sizeof *h);
  if (!h) return ply_nomem(problem);
  ply_collector_t collect;
  int status = ply_parse_header(head, nhead, size, h, x, problem);
  if (status == 0) status = ply_collector_init(h, x, &collect, problem);
  if (status == 0)
    status = h->format == 0 ? ply_check_ascii(f, h, &collect, problem)
                            : ply_check_binary(f, h, size, &collect, problem);
  free(h);
  if (status != 0) ply_extras_free(x);
  return status;
}

void ply_extras_free(ply_extras_t *x) {
  if (!x) return;
  for (size_t i = 0; i < x->nints; i++) {
    free(x->ints[i].name);
    free(x->ints[i].values);
  }
  for (size_t i = 0; i < x->ncomments; i++) free(x->comments[i]);
  free(x->ints);
  free(x->comments);
  memset(x, 0, sizeof *x);
}

/* ---- OFF ---- */

/* OFF, as OpenMesh's reader reads it: the whole first line is the magic ([ST][C][N]OFF [BINARY]; anything
 * after it on that line is ignored, counts included), then nV nF nE read with >>, then per vertex 3 numbers
 * (6 with N) and the rest of its line (colours, texture coordinates), then per face k and k indices with >>
 * (and, with C, the rest of the line as a colour). It knows no comments, and it does not look at its
 * stream's state: a '#', a count that does not parse, a face cut short, a face line with a colour in a file
 * without C, each makes it read garbage, or loop over an uninitialised count (tests/fuzz found these). So
 * the file is checked here, one element a line, in OpenMesh's own terms. */
typedef struct off_scan {
  FILE *f;
  char *line;
  size_t cap, number;
  size_t ntok;
  char *tok[8]; /* the first tokens of the current line, NUL-terminated in place */
  char *raw;    /* the line as read, before tokenizing (same offsets) */
  size_t raw_cap;
} off_scan_t;

/* OpenMesh's getColorType: the rest of a line after the values it read, trimmed, counted as the number of
 * ' ' characters plus one; with texture coordinates 2 less. Outside 0..6 it prints to std::cerr itself. */
static int off_colour_count(const off_scan_t *s, const char *after, int texcoords) {
  const char *p = s->raw + (after - s->line);
  while (*p && isspace((unsigned char)*p)) p++;
  const char *e = p + strlen(p);
  while (e > p && isspace((unsigned char)e[-1])) e--;
  int count = e > p;
  for (const char *q = p; q < e; q++) count += *q == ' ';
  return texcoords ? count - 2 : count;
}

/* Next line with content; 0 at the end of the file, -1 for a line with a NUL byte */
static int off_next_line(off_scan_t *s) {
  for (;;) {
    ssize_t n = getline(&s->line, &s->cap, s->f);
    if (n < 0) return 0;
    s->number++;
    if (memchr(s->line, '\0', (size_t)n)) return -1;
    if (s->raw_cap < (size_t)n + 1) {
      char *grown = realloc(s->raw, (size_t)n + 1);
      if (!grown) return -1;
      s->raw = grown, s->raw_cap = (size_t)n + 1;
    }
    memcpy(s->raw, s->line, (size_t)n + 1);
    s->ntok = 0;
    for (char *p = s->line;;) {
      while (*p && isspace((unsigned char)*p)) p++;
      if (!*p) break;
      if (s->ntok < 8) s->tok[s->ntok] = p;
      s->ntok++;
      while (*p && !isspace((unsigned char)*p)) p++;
      if (*p) *p++ = '\0';
    }
    if (s->ntok) return 1;
  }
}

/* the i-th token of the current line (tokens are NUL-separated in place) */
static const char *off_token(const off_scan_t *s, size_t i) {
  if (i < 8) return s->tok[i];
  const char *p = s->tok[7];
  for (size_t k = 7; k < i; k++) {
    p += strlen(p);
    while (!*p || isspace((unsigned char)*p)) p++;
  }
  return p;
}

static int off_unsigned_ok(const char *w, unsigned long long *v) {
  char *end;
  errno = 0;
  long long x = strtoll(w, &end, 10);
  if (end == w || *end || errno || x > (long long)UINT32_MAX || x < -(long long)UINT32_MAX) return 0;
  *v = (unsigned long long)(x < 0 ? 0 : x); /* >> unsigned wraps a negative: an invalid index, reported later */
  return 1;
}

int precheck_off(FILE *f, const char *head, size_t size, char *problem) {
  const char *p = head;
  int normals = 0, colours = 0;
  if (p[0] == 'S' && p[1] == 'T') p += 2;
  if (*p == 'C') colours = 1, p++;
  if (*p == 'N') normals = 1, p++;
  if (*p == '4' || *p == 'n') {
    snprintf(problem, BL_ERRLEN, "OFF files of a dimension other than 3 (4OFF, nOFF) are not supported");
    return -1;
  }
  /* OpenMesh skips whatever byte follows "OFF" before looking for BINARY: a NUL there would hide a BINARY
   * from strstr below (found by tests/fuzz), so only whitespace may follow */
  if (strncmp(p, "OFF", 3) != 0 || (p[3] != ' ' && p[3] != '\t' && p[3] != '\n' && p[3] != '\r')) {
    snprintf(problem, BL_ERRLEN, "not an OFF file (it does not start with 'OFF')");
    return -1;
  }
  const char *eol = strchr(p, '\n');
  const char *binary = strstr(p, "BINARY");
  if (binary && (!eol || binary < eol)) {
    /* OpenMesh's binary OFF reader trusts every count it reads (tests/fuzz: a face of 2^31 corners); the
     * format is rare, and refused rather than guarded */
    snprintf(problem, BL_ERRLEN, "binary OFF files are not supported (save it as ASCII OFF, PLY or STL)");
    return -1;
  }

  off_scan_t s = {f, NULL, 0, 0, 0, {0}, NULL, 0};
  int texcoords = head[0] == 'S' && head[1] == 'T';
  int status = -1, r;
  unsigned long long counts[3];
  rewind(f);
  char *magic = NULL;
  size_t magic_cap = 0;
  if (getline(&magic, &magic_cap, f) < 0) magic = NULL;
  free(magic);
  s.number = 1;
  r = off_next_line(&s);
  if (r <= 0 || s.tok[0][0] == '#') {
    snprintf(problem, BL_ERRLEN, r < 0 ? "OFF line %zu holds a NUL byte: not a text file"
                                       : s.ntok && s.tok[0][0] == '#' ? "OFF comments are not supported (line %zu)"
                                                                      : "OFF header has no vertex and face counts",
             s.number);
    goto done;
  }
  if (s.ntok != 3) {
    snprintf(problem, BL_ERRLEN, "OFF line %zu should hold the vertex, face and edge counts", s.number);
    goto done;
  }
  for (int i = 0; i < 3; i++) {
    if (!off_unsigned_ok(s.tok[i], &counts[i]) || s.tok[i][0] == '-') {
      snprintf(problem, BL_ERRLEN, "OFF header declares %.32s %s", s.tok[i],
               i == 0 ? "vertices" : i == 1 ? "faces" : "edges");
      goto done;
    }
  }
  /* a vertex takes at least "0 0 0\n" (6 bytes), a face "3 0 0 0\n" (8) */
  if (counts[0] > size / 6 || counts[1] > size / 8) {
    int v = counts[0] > size / 6;
    snprintf(problem, BL_ERRLEN, "OFF header declares %llu %s, more than %zu bytes can hold", counts[!v],
             v ? "vertices" : "faces", size);
    goto done;
  }
  size_t per_vertex = normals ? 6 : 3;
  for (unsigned long long i = 0; i < counts[0]; i++) {
    r = off_next_line(&s);
    if (r <= 0) {
      if (r < 0) snprintf(problem, BL_ERRLEN, "OFF line %zu holds a NUL byte: not a text file", s.number);
      else snprintf(problem, BL_ERRLEN, "OFF file ends after %llu of %llu vertices", i, counts[0]);
      goto done;
    }
    if (s.tok[0][0] == '#') {
      snprintf(problem, BL_ERRLEN, "OFF comments are not supported (line %zu)", s.number);
      goto done;
    }
    if (s.ntok < per_vertex) {
      snprintf(problem, BL_ERRLEN, "OFF vertex %llu (line %zu) is not %zu numbers", i + 1, s.number, per_vertex);
      goto done;
    }
    for (size_t k = 0; k < per_vertex; k++) {
      const char *w = off_token(&s, k);
      float v;
      decimal_status_t d = decimal_float(w, &v); /* OpenMesh reads them into floats with >> */
      if (d != DECIMAL_OK) {
        snprintf(problem, BL_ERRLEN, "OFF vertex %llu (line %zu): %s is %s ('%.20s')", i + 1, s.number,
                 k < 3 ? "a coordinate" : "a normal", decimal_problem(d, "float"), w);
        goto done;
      }
    }
    if (colours) {
      const char *last = off_token(&s, per_vertex - 1);
      int c = off_colour_count(&s, last + strlen(last), texcoords);
      if (c < 0 || c > 6) {
        snprintf(problem, BL_ERRLEN, "OFF vertex %llu (line %zu) has a colour of %d values", i + 1, s.number, c);
        goto done;
      }
    }
  }
  for (unsigned long long i = 0; i < counts[1]; i++) {
    unsigned long long k, idx;
    r = off_next_line(&s);
    if (r <= 0) {
      if (r < 0) snprintf(problem, BL_ERRLEN, "OFF line %zu holds a NUL byte: not a text file", s.number);
      else snprintf(problem, BL_ERRLEN, "OFF file ends after %llu of %llu faces", i, counts[1]);
      goto done;
    }
    if (s.tok[0][0] == '#') {
      snprintf(problem, BL_ERRLEN, "OFF comments are not supported (line %zu)", s.number);
      goto done;
    }
    if (!off_unsigned_ok(s.tok[0], &k) || s.tok[0][0] == '-') {
      snprintf(problem, BL_ERRLEN, "OFF face %llu (line %zu) does not start with its number of corners", i + 1,
               s.number);
      goto done;
    }
    /* without C in the magic, what follows the indices would be read as the next face */
    int ok = colours ? s.ntok >= k + 1 : s.ntok == k + 1;
    for (size_t c = 1; ok && c <= k; c++) ok = off_unsigned_ok(off_token(&s, c), &idx);
    if (!ok) {
      snprintf(problem, BL_ERRLEN, "OFF face %llu (line %zu) is not %llu vertex numbers", i + 1, s.number, k);
      goto done;
    }
    if (colours) {
      const char *last = off_token(&s, (size_t)k);
      int c = off_colour_count(&s, last + strlen(last), 0);
      if (c < 0 || c > 6) {
        snprintf(problem, BL_ERRLEN, "OFF face %llu (line %zu) has a colour of %d values", i + 1, s.number, c);
        goto done;
      }
    }
  }
  status = 0;
done:
  free(s.line);
  free(s.raw);
  return status;
}

/* ---- OBJ ---- */

/* OpenMesh's OBJ reader (assertions compiled in, in Debian's build) aborts the process on a face corner
 * without a vertex index ("f /1/2"), silently skips a "v" line whose numbers do not parse (which shifts the
 * numbering of every later vertex), reuses the previous index when one overflows an int, and reads any file
 * an "mtllib" line names, /dev/zero included. So, line by line, as it reads them: */
static int obj_int_ok(const char *w, size_t len) {
  char buf[24], *end;
  if (len == 0 || len >= sizeof buf) return 0;
  memcpy(buf, w, len);
  buf[len] = '\0';
  errno = 0;
  long long v = strtoll(buf, &end, 10);
  return *end == '\0' && !errno && v >= INT32_MIN && v <= INT32_MAX;
}

int precheck_obj(FILE *f, const char *path, char *problem) {
  char *line = NULL;
  size_t cap = 0, number = 0;
  ssize_t n;
  int status = -1;
  rewind(f);
  while ((n = getline(&line, &cap, f)) >= 0) {
    number++;
    if (memchr(line, '\0', (size_t)n)) {
      snprintf(problem, BL_ERRLEN, "OBJ line %zu holds a NUL byte: not a text file", number);
      goto done;
    }
    char *p = line;
    while (*p && isspace((unsigned char)*p)) p++;
    char *key = p;
    while (*p && !isspace((unsigned char)*p)) p++;
    size_t keylen = (size_t)(p - key);
    if (keylen == 0 || key[0] == '#') continue;
    if (keylen == 1 && key[0] == 'v') {
      for (int k = 0; k < 3; k++) {
        while (*p && isspace((unsigned char)*p)) p++;
        char *w = p;
        while (*p && !isspace((unsigned char)*p)) p++;
        char saved = *p;
        *p = '\0';
        float v;
        decimal_status_t d = decimal_float(w, &v); /* OpenMesh reads them into floats with >> */
        if (d != DECIMAL_OK && w != p) {
          snprintf(problem, BL_ERRLEN, "OBJ line %zu: vertex coordinate is %s ('%.20s')", number,
                   decimal_problem(d, "float"), w);
          goto done;
        }
        *p = saved;
        if (d != DECIMAL_OK) {
          snprintf(problem, BL_ERRLEN, "OBJ line %zu: a vertex needs 3 numbers", number);
          goto done;
        }
      }
    } else if (keylen == 1 && key[0] == 'f') {
      for (;;) {
        while (*p && isspace((unsigned char)*p)) p++;
        if (!*p) break;
        char *w = p;
        while (*p && !isspace((unsigned char)*p)) p++;
        char *slash = memchr(w, '/', (size_t)(p - w));
        size_t len = (size_t)((slash ? slash : p) - w);
        if (!obj_int_ok(w, len)) {
          snprintf(problem, BL_ERRLEN, "OBJ line %zu: a face corner needs a vertex number ('%.*s')", number,
                   (int)((p - w) < 20 ? (p - w) : 20), w);
          goto done;
        }
      }
    } else if (keylen == 6 && strncmp(key, "mtllib", 6) == 0) {
      /* OpenMesh opens <directory of the OBJ>/<name>: refuse what is not a small regular file */
      while (*p && isspace((unsigned char)*p)) p++;
      char *e = p + strlen(p);
      while (e > p && isspace((unsigned char)e[-1])) e--;
      const char *slash = strrchr(path, '/');
      size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
      char *lib = malloc(dirlen + (size_t)(e - p) + 1);
      if (!lib) {
        snprintf(problem, BL_ERRLEN, "not enough memory");
        goto done;
      }
      memcpy(lib, path, dirlen);
      memcpy(lib + dirlen, p, (size_t)(e - p));
      lib[dirlen + (size_t)(e - p)] = '\0';
      struct stat st;
      int bad = stat(lib, &st) == 0 && (!S_ISREG(st.st_mode) || st.st_size > (1 << 24));
      free(lib);
      if (bad) {
        snprintf(problem, BL_ERRLEN, "OBJ line %zu: material library '%.*s' is not a regular file", number,
                 (int)((e - p) < 60 ? (e - p) : 60), p);
        goto done;
      }
    }
  }
  status = 0;
done:
  free(line);
  return status;
}
