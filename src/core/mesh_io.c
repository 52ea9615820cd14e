/* mesh_io: checks around OpenMesh's parsers, STL in C, atomic saves (see mesh_io.h).
 *
 * OpenMesh trusts what a file says, and a FIFO or a device would make it wait for ever. So the file is
 * examined here first (kind, size) and by mesh_precheck (its contents against what it declares); the shim's
 * importer also refuses to grow past what the file's size allows. */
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

#include "atomic_file.h"
#include "colormap.h"
#include "mesh_blm.h"
#include "meshio.h"
#include "mesh_ply_labels.h"
#include "mesh_precheck.h"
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
static const char *system_error(int e, char buf[128]) { return atomic_file_strerror(e, buf, 128); }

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
  static const char *const formats[] = {"stl", "ply", "obj", "off", "vtp", "blm"};
  const char *ext = extension(path);
  if (!ext) return NULL;
  for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++)
    if (same_word(ext, formats[i])) return formats[i];
  return NULL;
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
  const char *format = opts && opts->blm ? "blm" : mesh_format_of(path);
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
  ply_extras_t extras = {0};
  int status = 0;
  if (strcmp(format, "stl") == 0) {
    int binary = 0;
    uint32_t ntri = 0;
    status = precheck_stl(head, nhead, size, &binary, &ntri, problem);
    if (status == 0 && fseek(f, binary ? 84 : 0, SEEK_SET) != 0) {
      snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
      status = -1;
    }
    if (status == 0 && !(m = binary ? stl_read_binary(f, ntri, problem) : stl_read_ascii(f, size, problem)))
      status = -1;
  } else if (strcmp(format, "ply") == 0) {
    status = precheck_ply(f, head, nhead, size, &extras, problem);
  } else if (strcmp(format, "off") == 0) {
    status = precheck_off(f, head, size, problem);
  } else if (strcmp(format, "obj") == 0) {
    status = precheck_obj(f, path, problem);
  } else if (strcmp(format, "blm") == 0) {
    if (fseek(f, 0, SEEK_SET) != 0) {
      snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
      status = -1;
    } else if (!(m = mesh_blm_read(f, size, problem))) {
      status = -1;
    }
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
  if (status == 0 && extras.nints) status = ply_labels_apply(m, &extras, problem);
  ply_extras_free(&extras);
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

/* The formats written by bonelab's own writers, to a stream over fd: VTP and BLM. */
static int write_stream(const mesh_t *m, int fd, const char *format, int binary, const char *active,
                        char *problem) {
  char sys[128];
  FILE *out = fdopen(fd, "wb");
  if (!out) {
    snprintf(problem, BL_ERRLEN, "%s", system_error(errno, sys));
    close(fd);
    return -1;
  }
  int status = strcmp(format, "vtp") == 0 ? mesh_vtp_write(m, out, binary, active) : mesh_blm_write(m, out);
  if (fflush(out) != 0) status = -1;
  int e = errno;
  if (fclose(out) != 0) status = -1, e = errno;
  if (status != 0) snprintf(problem, BL_ERRLEN, "%s", system_error(e ? e : EIO, sys));
  return status;
}

/* What shows on a mesh saved: a field (its colours), a label set (its colours on request), neither. */
typedef struct shown {
  const mesh_field_t *field;
  const mesh_labels_t *labels;
  int colors;
} shown_t;

/* PLY's label sets into w: every one of m's as an int property, with the comment lines of their names. */
static int ply_label_options(const mesh_t *m, meshio_write_options_t *w, char *problem) {
  const char **names = malloc((m->nlabels ? m->nlabels : 1) * sizeof *names);
  const int32_t **values = malloc((m->nlabels ? m->nlabels : 1) * sizeof *values);
  char *comments = ply_labels_comments(m, problem);
  if (!names || !values || !comments) {
    free(names), free(values), free(comments);
    if (comments) snprintf(problem, BL_ERRLEN, "not enough memory");
    return -1;
  }
  for (size_t i = 0; i < m->nlabels; i++) names[i] = m->labels[i].name, values[i] = m->labels[i].values;
  w->nlabels = m->nlabels;
  w->label_names = names;
  w->labels = values;
  w->comments = comments;
  return 0;
}

static int write_openmesh(const mesh_t *m, const char *tmp, int fd, int binary, const char *format,
                          const shown_t *show, const mesh_save_options_t *opts, colormap_kind_t kind,
                          char *problem) {
  close(fd); /* OpenMesh opens the file by name */
  meshio_data_t d = {m->nvertices, m->nfaces, m->vertices, m->faces};
  meshio_write_options_t w = {binary, NULL, NULL, NULL, 0, NULL, NULL, NULL};
  unsigned char *rgb = NULL;
  if (show->field || show->colors) {
    rgb = malloc((m->nvertices ? m->nvertices : 1) * 3);
    if (!rgb) {
      snprintf(problem, BL_ERRLEN, "not enough memory");
      return -1;
    }
    w.colors = rgb;
  }
  if (show->field) {
    const mesh_field_t *field = show->field;
    double lo = opts->range_min, hi = opts->range_max;
    if (lo == hi) colormap_default_range(kind, field->values, m->nvertices, &lo, &hi);
    colormap_apply(kind, field->values, m->nvertices, lo, hi, rgb);
    w.field_name = field->name;
    w.field = field->values;
  }
  if (show->colors) colormap_labels(show->labels->values, m->nvertices, rgb);
  int status = strcmp(format, "ply") == 0 && m->nlabels ? ply_label_options(m, &w, problem) : 0;
  if (status == 0) status = meshio_write(tmp, &d, &w, problem, BL_ERRLEN) != 0 ? -1 : 0;
  free(rgb);
  free((void *)w.label_names);
  free((void *)w.labels);
  free((void *)w.comments);
  return status;
}

/* The checks of what opts asks to show. Returns 0, or -1 with the problem. */
static int check_shown(const mesh_t *m, const char *format, const mesh_save_options_t *opts, shown_t *show,
                       char *problem) {
  int ply_or_vtp = strcmp(format, "ply") == 0 || strcmp(format, "vtp") == 0;
  memset(show, 0, sizeof *show);
  if (opts && opts->field) {
    if (!(show->field = mesh_get_field(m, opts->field))) {
      snprintf(problem, BL_ERRLEN, "no field '%s' on this mesh", opts->field);
      return -1;
    }
    if (!ply_or_vtp) {
      snprintf(problem, BL_ERRLEN, "a field can only be saved to PLY or VTP, not %s", format);
      return -1;
    }
  }
  if (opts && opts->labels) {
    if (!(show->labels = mesh_get_labels(m, opts->labels))) {
      snprintf(problem, BL_ERRLEN, "no label set '%s' on this mesh", opts->labels);
      return -1;
    }
    if (!ply_or_vtp) {
      snprintf(problem, BL_ERRLEN, "labels can only be saved to PLY or VTP, not %s", format);
      return -1;
    }
    if (show->field) {
      snprintf(problem, BL_ERRLEN, "a field and labels cannot both be shown");
      return -1;
    }
  }
  if (opts && opts->colors) {
    if (!show->labels) {
      snprintf(problem, BL_ERRLEN, "colours need a label set to show (option labels)");
      return -1;
    }
    show->colors = strcmp(format, "ply") == 0;
  }
  if (strcmp(format, "ply") == 0) return ply_labels_check(m, show->field ? show->field->name : NULL, problem);
  return 0;
}

int mesh_save(const mesh_t *m, const char *path, const mesh_save_options_t *opts, char err[BL_ERRLEN]) {
  char problem[BL_ERRLEN];
  const char *format = opts && opts->blm ? "blm" : mesh_format_of(path);
  if (!format) {
    const char *ext = extension(path);
    if (ext) fail(err, "save", path, "unknown extension '.%s' (known: stl, ply, obj, off, vtp)", ext);
    else fail(err, "save", path, "no file extension (known: stl, ply, obj, off, vtp)");
    return -1;
  }
  int binary = opts ? opts->binary : 1;
  shown_t show;
  colormap_kind_t kind = COLORMAP_DIVERGING;
  if (check_shown(m, format, opts, &show, problem) != 0) {
    fail(err, "save", path, "%s", problem);
    return -1;
  }
  if (opts && colormap_parse(opts->colormap, &kind) != 0) {
    fail(err, "save", path, "unknown colour map '%s' (known: diverging, sequential)", opts->colormap);
    return -1;
  }

  char *tmp;
  int fd = atomic_file_create(path, 1, &tmp, problem, BL_ERRLEN);
  if (fd < 0) {
    fail(err, "save", path, "%s", problem);
    return -1;
  }
  /* VTP's active scalars: what is shown, else the first label set (the natural colouring) */
  const char *active = show.field ? show.field->name : show.labels ? show.labels->name
                       : m->nlabels               ? m->labels[0].name
                                                  : NULL;
  int own = strcmp(format, "vtp") == 0 || strcmp(format, "blm") == 0;
  int status = own ? write_stream(m, fd, format, binary, active, problem)
                   : write_openmesh(m, tmp, fd, binary, format, &show, opts, kind, problem);
  if (status == 0) status = atomic_file_commit(tmp, path, problem, BL_ERRLEN);
  else unlink(tmp);
  if (status != 0) fail(err, "save", path, "%s", problem);
  free(tmp);
  return status;
}
