/* mesh_io: checks around OpenMesh's parsers, binary STL in C, atomic saves (see mesh_io.h).
 *
 * OpenMesh trusts what a file's header says: a PLY or OFF header declaring 2^31 vertices makes it loop (and,
 * through a naive importer, allocate) that many times even after the stream has failed, and a FIFO or a
 * device would make it wait forever. So the file is examined here first (kind, size, magic, the declared
 * counts against the size) and OpenMesh only sees files that can hold what they declare; the shim's importer
 * also refuses to grow past what the file's size allows, for the counts that are not in a header. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* mkstemps, fsync, fchmod, umask */
#endif
#include "mesh_io.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "colormap.h"
#include "meshio.h"
#include "mesh_stl.h"
#include "mesh_vtp.h"

#define KNOWN "(known: stl, ply, obj, off)"
#define PROBE_BYTES 65536 /* the part of a file read to check its header */

static void fail(char err[BL_ERRLEN], const char *verb, const char *path, const char *fmt, ...) {
  if (!err) return;
  char problem[BL_ERRLEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(problem, sizeof problem, fmt, ap);
  va_end(ap);
  /* a long path truncates the message, which is fine: the return value is looked at to say so */
  if (snprintf(err, BL_ERRLEN, "cannot %s mesh '%s': %s", verb, path, problem) >= BL_ERRLEN)
    memcpy(err + BL_ERRLEN - 4, "...", 4);
}

/* strerror, lower-cased, for messages in our convention */
static const char *system_error(int e, char buf[128]) {
  snprintf(buf, 128, "%s", strerror(e));
  for (char *c = buf; *c; c++) *c = (char)tolower((unsigned char)*c);
  return buf;
}

static const char *extension(const char *path) {
  const char *slash = strrchr(path, '/');
  const char *dot = strrchr(slash ? slash + 1 : path, '.');
  return dot && dot[1] ? dot + 1 : NULL;
}

static int same_word(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) return 0;
  return *a == *b;
}

const char *mesh_format_of(const char *path) {
  static const char *const formats[] = {"stl", "ply", "obj", "off", "vtp"};
  const char *ext = extension(path);
  if (!ext) return NULL;
  for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++)
    if (same_word(ext, formats[i])) return formats[i];
  return NULL;
}

/* ---------------------------------------------------------------------------------------------------------
 * Header checks. Each returns 0, or -1 with a problem in `problem`. `head` is the first `nhead` bytes of the
 * file (NUL-terminated by the caller), `size` the whole file's size. */

static uint32_t le_u32(const unsigned char *b) {
  return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

enum stl_kind { STL_ASCII, STL_BINARY };

static int starts_with_solid(const char *head, size_t nhead) {
  size_t i = 0;
  while (i < nhead && isspace((unsigned char)head[i])) i++;
  return nhead - i >= 5 && strncmp(head + i, "solid", 5) == 0;
}

static int check_stl(const char *head, size_t nhead, size_t size, enum stl_kind *kind, uint32_t *ntri,
                     char *problem) {
  if (size >= 84) {
    *ntri = le_u32((const unsigned char *)head + 80);
    if (size == 84 + 50 * (unsigned long long)*ntri) {
      *kind = STL_BINARY;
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
      *kind = STL_ASCII;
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

static int check_ply(const char *head, size_t nhead, size_t size, char *problem) {
  if (!(nhead >= 4 && strncmp(head, "ply", 3) == 0 && (head[3] == '\n' || head[3] == '\r'))) {
    snprintf(problem, BL_ERRLEN, "not a PLY file (it does not start with 'ply')");
    return -1;
  }
  const char *end = strstr(head, "end_header");
  if (!end) {
    snprintf(problem, BL_ERRLEN, "PLY header does not end (no end_header)");
    return -1;
  }
  for (const char *line = head; line < end;) {
    const char *next = strchr(line, '\n');
    if (!next || next > end) next = end;
    if (strncmp(line, "element", 7) == 0 && (line[7] == ' ' || line[7] == '\t')) {
      /* element <name> <count> */
      const char *p = line + 7, *name, *count;
      while (p < next && (*p == ' ' || *p == '\t')) p++;
      name = p;
      while (p < next && !isspace((unsigned char)*p)) p++;
      size_t name_len = (size_t)(p - name);
      while (p < next && (*p == ' ' || *p == '\t')) p++;
      count = p;
      while (p < next && !isspace((unsigned char)*p)) p++;
      char what[64];
      char element[32];
      snprintf(element, sizeof element, "%.*s", (int)(name_len < 31 ? name_len : 31), name);
      const char *plural = plural_of(element);
      if (plural) snprintf(what, sizeof what, "%s", plural);
      else snprintf(what, sizeof what, "'%s' elements", element);
      /* a vertex takes at least 3 bytes (three 1-byte properties), anything else at least one */
      if (declared_count(what, count, (size_t)(p - count), size, plural && plural[0] == 'v' ? 3 : 1, "PLY",
                         problem) != 0)
        return -1;
    }
    line = next + 1;
  }
  return 0;
}

/* OFF: [ST][C][N][4][n]OFF [BINARY], counts, then (ASCII) one vertex a line and one face a line, as every
 * writer lays it out. OpenMesh reads it with `>>` and does not look at the stream's state: a file cut in a
 * face, or a line of garbage, would come back as faces of zeros. So ASCII OFF is scanned here first, line by
 * line: every vertex line has at least 3 numbers, every face line its count k and k integers. */
typedef struct off_scan {
  FILE *f;
  char *line;
  size_t cap;
  size_t ntok;
  char *tok[8]; /* the first tokens of the current line (all of them counted in ntok) */
} off_scan_t;

/* Next line with content (comments removed); 0 at the end of the file */
static int off_next_line(off_scan_t *s) {
  for (;;) {
    ssize_t n = getline(&s->line, &s->cap, s->f);
    if (n < 0) return 0;
    char *hash = memchr(s->line, '#', (size_t)n);
    if (hash) *hash = '\0';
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

static int is_number(const char *t) {
  char *end;
  strtod(t, &end);
  return end != t && *end == '\0';
}

static int is_integer(const char *t, long long *v) {
  char *end;
  errno = 0;
  *v = strtoll(t, &end, 10);
  return end != t && *end == '\0' && !errno;
}

/* The rest of the current line's tokens, past the 8 kept: re-tokenising is not needed, only their kind */
static int off_tokens_are(off_scan_t *s, size_t from, int integers, size_t upto) {
  /* tokens are NUL-separated in s->line: walk them */
  char *p = s->tok[0];
  for (size_t i = 0; i < s->ntok && i < upto; i++) {
    while (!*p || isspace((unsigned char)*p)) p++;
    long long v;
    if (i >= from && !(integers ? is_integer(p, &v) : is_number(p))) return 0;
    p += strlen(p);
  }
  return 1;
}

static int check_off(FILE *f, const char *head, size_t size, char *problem) {
  const char *p = head;
  while (*p && isspace((unsigned char)*p)) p++;
  const char *magic = p;
  while (*p && strchr("STCN4n", *p)) p++;
  if (strncmp(p, "OFF", 3) != 0 || (p[3] && !isspace((unsigned char)p[3]))) {
    snprintf(problem, BL_ERRLEN, "not an OFF file (it does not start with 'OFF')");
    return -1;
  }
  int dimension = memchr(magic, 'n', (size_t)(p - magic)) != NULL; /* nOFF: the dimension comes first */
  const char *eol = strchr(p, '\n');
  const char *binary = strstr(p, "BINARY");
  if (binary && (!eol || binary < eol)) return 0; /* binary counts: bounded by the shim's importer */

  off_scan_t s = {f, NULL, 0, 0, {0}};
  int status = -1;
  long long counts[2];
  size_t got = 0, skip = 1 + (size_t)dimension; /* the magic token, and the dimension */
  rewind(f);
  while (got < 2 && off_next_line(&s)) {
    for (size_t i = 0; i < s.ntok && i < 8 && got < 2; i++) {
      if (skip) {
        skip--;
        continue;
      }
      if (!is_integer(s.tok[i], &counts[got]) || counts[got] < 0) {
        snprintf(problem, BL_ERRLEN, "OFF header declares %.32s %s", s.tok[i], got ? "faces" : "vertices");
        goto done;
      }
      got++;
    }
  }
  if (got < 2) {
    snprintf(problem, BL_ERRLEN, "OFF header has no vertex and face counts");
    goto done;
  }
  /* a vertex takes at least "0 0 0\n" (6 bytes), a face "3 0 0 0\n" (8) */
  if ((unsigned long long)counts[0] > size / 6 || (unsigned long long)counts[1] > size / 8) {
    int v = (unsigned long long)counts[0] > size / 6;
    snprintf(problem, BL_ERRLEN, "OFF header declares %lld %s, more than %zu bytes can hold", counts[!v],
             v ? "vertices" : "faces", size);
    goto done;
  }
  for (long long i = 0; i < counts[0]; i++) {
    if (!off_next_line(&s)) {
      snprintf(problem, BL_ERRLEN, "OFF file ends after %lld of %lld vertices", i, counts[0]);
      goto done;
    }
    if (s.ntok < 3 || !off_tokens_are(&s, 0, 0, 3)) {
      snprintf(problem, BL_ERRLEN, "OFF vertex %lld is not 3 numbers", i + 1);
      goto done;
    }
  }
  for (long long i = 0; i < counts[1]; i++) {
    long long k;
    if (!off_next_line(&s)) {
      snprintf(problem, BL_ERRLEN, "OFF file ends after %lld of %lld faces", i, counts[1]);
      goto done;
    }
    if (!is_integer(s.tok[0], &k) || k < 0) {
      snprintf(problem, BL_ERRLEN, "OFF face %lld does not start with its number of corners", i + 1);
      goto done;
    }
    if ((unsigned long long)k > s.ntok - 1 || !off_tokens_are(&s, 1, 1, (size_t)k + 1)) {
      snprintf(problem, BL_ERRLEN, "OFF face %lld does not list its %lld corners", i + 1, k);
      goto done;
    }
  }
  status = 0;
done:
  free(s.line);
  return status;
}

/* ---------------------------------------------------------------------------------------------------------
 * Loading */

static mesh_t *mesh_of_meshio(meshio_data_t *d) {
  mesh_t *m = mesh_new(0, 0);
  if (!m) return NULL;
  free(m->vertices);
  free(m->faces);
  m->vertices = d->vertices;
  m->faces = d->faces;
  m->nvertices = d->nvertices;
  m->nfaces = d->nfaces;
  d->vertices = NULL, d->faces = NULL;
  return m;
}

static int validate(const mesh_t *m, char *problem) {
  if (m->nfaces == 0) {
    snprintf(problem, BL_ERRLEN, "no faces");
    return -1;
  }
  for (size_t i = 0; i < 3 * m->nfaces; i++) {
    if (m->faces[i] == UINT32_MAX) {
      snprintf(problem, BL_ERRLEN, "face %zu refers to a vertex that does not exist", i / 3 + 1);
      return -1;
    }
    if (m->faces[i] >= m->nvertices) {
      snprintf(problem, BL_ERRLEN, "face %zu refers to vertex %lu, but there are %zu vertices", i / 3 + 1,
               (unsigned long)m->faces[i] + 1, m->nvertices);
      return -1;
    }
  }
  for (size_t i = 0; i < 3 * m->nvertices; i++) {
    if (!isfinite(m->vertices[i])) {
      snprintf(problem, BL_ERRLEN, "vertex %zu has a non-finite coordinate (%s)", i / 3 + 1,
               isnan(m->vertices[i]) ? "nan" : m->vertices[i] > 0 ? "inf" : "-inf");
      return -1;
    }
  }
  return 0;
}

/* Reads up to PROBE_BYTES of the file's start, NUL-terminated. */
static size_t read_head(FILE *f, char *head, size_t cap) {
  size_t n = fread(head, 1, cap - 1, f);
  head[n] = '\0';
  return n;
}

mesh_t *mesh_load(const char *path, const mesh_load_options_t *opts, char err[BL_ERRLEN]) {
  char problem[BL_ERRLEN], sys[128];
  struct stat st;
  if (stat(path, &st) != 0) {
    fail(err, "load", path, "%s", errno == ENOENT ? "no such file" : system_error(errno, sys));
    return NULL;
  }
  if (S_ISDIR(st.st_mode)) {
    fail(err, "load", path, "is a directory");
    return NULL;
  }
  if (!S_ISREG(st.st_mode)) { /* a FIFO or a device would never end */
    fail(err, "load", path, "not a regular file");
    return NULL;
  }
  const char *format = mesh_format_of(path);
  if (!format || strcmp(format, "vtp") == 0) {
    const char *ext = extension(path);
    if (ext) fail(err, "load", path, "unknown extension '.%s' " KNOWN, ext);
    else fail(err, "load", path, "no file extension " KNOWN);
    return NULL;
  }
  size_t size = (size_t)st.st_size;
  if (size == 0) {
    fail(err, "load", path, "empty file");
    return NULL;
  }
  FILE *f = fopen(path, "rb");
  if (!f) {
    fail(err, "load", path, "%s", system_error(errno, sys));
    return NULL;
  }
  char *head = malloc(PROBE_BYTES + 1);
  if (!head) {
    fclose(f);
    fail(err, "load", path, "not enough memory");
    return NULL;
  }
  size_t nhead = read_head(f, head, PROBE_BYTES + 1);

  mesh_t *m = NULL;
  int status = 0, weld = 0;
  if (strcmp(format, "stl") == 0) {
    enum stl_kind kind;
    uint32_t ntri = 0;
    status = check_stl(head, nhead, size, &kind, &ntri, problem);
    if (status == 0 && kind == STL_BINARY) {
      if (fseek(f, 84, SEEK_SET) != 0) {
        snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
        status = -1;
      } else {
        m = stl_read_binary(f, ntri, problem);
        if (!m) status = -1;
      }
    }
    weld = 1;
  } else if (strcmp(format, "ply") == 0) {
    status = check_ply(head, nhead, size, problem);
  } else if (strcmp(format, "off") == 0) {
    status = check_off(f, head, size, problem);
  }
  free(head);
  fclose(f);

  if (status == 0 && !m) {
    meshio_data_t d;
    status = meshio_read(path, &d, problem, sizeof problem);
    if (status == 0) {
      m = mesh_of_meshio(&d);
      meshio_data_free(&d);
      if (!m) {
        snprintf(problem, BL_ERRLEN, "not enough memory");
        status = -1;
      }
    }
  }
  /* Binary STL is welded while read; this is for ASCII STL, whose corners OpenMesh's reader does not merge
   * through our importer (the map it welds with lives in its ImporterT path, tests/core/test_mesh_io.c
   * checks the result either way). Welding twice changes nothing. */
  if (status == 0 && weld && mesh_weld(m) != 0) {
    snprintf(problem, BL_ERRLEN, "not enough memory");
    status = -1;
  }
  if (status == 0) {
    double scale = opts && opts->scale != 0 ? opts->scale : 1;
    if (scale != 1)
      for (size_t i = 0; i < 3 * m->nvertices; i++) m->vertices[i] *= scale;
    status = validate(m, problem);
  }
  if (status != 0) {
    mesh_free(m);
    fail(err, "load", path, "%s", problem);
    return NULL;
  }
  return m;
}

/* ---------------------------------------------------------------------------------------------------------
 * Saving */

static int write_vtp(const mesh_t *m, int fd, int binary, const char *active, char *problem) {
  char sys[128];
  FILE *out = fdopen(fd, "wb");
  if (!out) {
    snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
    close(fd);
    return -1;
  }
  int status = mesh_vtp_write(m, out, binary, active);
  if (fflush(out) != 0 || fsync(fileno(out)) != 0) status = -1;
  int e = errno;
  if (fclose(out) != 0) status = -1, e = errno;
  if (status != 0) snprintf(problem, BL_ERRLEN, "%s", system_error(e ? e : EIO, sys));
  return status;
}

static int write_openmesh(const mesh_t *m, const char *tmp, int fd, int binary, const mesh_field_t *field,
                          const mesh_save_options_t *opts, colormap_kind_t kind, char *problem) {
  char sys[128];
  close(fd); /* OpenMesh opens the file by name */
  meshio_data_t d = {m->nvertices, m->nfaces, m->vertices, m->faces};
  meshio_write_options_t w = {binary, NULL, NULL, NULL};
  unsigned char *rgb = NULL;
  if (field) {
    rgb = malloc((m->nvertices ? m->nvertices : 1) * 3);
    if (!rgb) {
      snprintf(problem, BL_ERRLEN, "not enough memory");
      return -1;
    }
    double lo = opts->range_min, hi = opts->range_max;
    if (lo == hi) colormap_default_range(kind, field->values, m->nvertices, &lo, &hi);
    colormap_apply(kind, field->values, m->nvertices, lo, hi, rgb);
    w.field_name = field->name;
    w.field = field->values;
    w.colors = rgb;
  }
  int status = meshio_write(tmp, &d, &w, problem, BL_ERRLEN);
  free(rgb);
  if (status != 0) return -1;
  /* flushed to disk before the rename, so that a crash cannot leave an empty file under the final name */
  int rd = open(tmp, O_RDONLY);
  if (rd < 0 || fsync(rd) != 0) {
    snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
    if (rd >= 0) close(rd);
    return -1;
  }
  close(rd);
  return 0;
}

int mesh_save(const mesh_t *m, const char *path, const mesh_save_options_t *opts, char err[BL_ERRLEN]) {
  char problem[BL_ERRLEN], sys[128];
  const char *format = mesh_format_of(path);
  if (!format) {
    const char *ext = extension(path);
    if (ext) fail(err, "save", path, "unknown extension '.%s' (known: stl, ply, obj, off, vtp)", ext);
    else fail(err, "save", path, "no file extension (known: stl, ply, obj, off, vtp)");
    return -1;
  }
  int binary = opts ? opts->binary : 1;
  const mesh_field_t *field = NULL;
  colormap_kind_t kind = COLORMAP_DIVERGING;
  if (opts && opts->field) {
    field = mesh_get_field(m, opts->field);
    if (!field) {
      fail(err, "save", path, "no field '%s' on this mesh", opts->field);
      return -1;
    }
    if (strcmp(format, "ply") != 0 && strcmp(format, "vtp") != 0) {
      fail(err, "save", path, "a field can only be saved to PLY or VTP, not %s", format);
      return -1;
    }
  }
  if (opts && colormap_parse(opts->colormap, &kind) != 0) {
    fail(err, "save", path, "unknown colour map '%s' (known: diverging, sequential)", opts->colormap);
    return -1;
  }

  /* dir/.name.XXXXXX.ext: same directory (rename is atomic only within a file system), same extension
   * (OpenMesh picks its writer by it), hidden while it is being written */
  size_t len = strlen(path);
  char *tmp = malloc(len + 16);
  if (!tmp) {
    fail(err, "save", path, "not enough memory");
    return -1;
  }
  const char *slash = strrchr(path, '/');
  size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
  const char *base = path + dirlen;
  const char *ext = strrchr(base, '.');
  snprintf(tmp, len + 16, "%.*s.%.*s.XXXXXX%s", (int)dirlen, path, (int)(ext - base), base, ext);
  int fd = mkstemps(tmp, (int)strlen(ext));
  if (fd < 0) {
    fail(err, "save", path, "%s", system_error(errno, sys));
    free(tmp);
    return -1;
  }
  /* mkstemps makes the file 0600; a saved mesh gets the permissions any new file would */
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);

  int status = strcmp(format, "vtp") == 0
                   ? write_vtp(m, fd, binary, field ? field->name : NULL, problem)
                   : write_openmesh(m, tmp, fd, binary, field, opts, kind, problem);
  if (status == 0 && rename(tmp, path) != 0) {
    snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
    status = -1;
  }
  if (status != 0) {
    unlink(tmp);
    fail(err, "save", path, "%s", problem);
  }
  free(tmp);
  return status;
}
