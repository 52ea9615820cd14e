/* mesh_blm: the .blm file, written and read (see mesh_blm.h). */
#include "mesh_blm.h"

#include <string.h>

static const char magic[8] = {'B', 'L', 'M', 'E', 'S', 'H', '1', '\n'};
enum { HEADER = 24 };

/* Numbers of 4 or 8 bytes in the host's order, as unsigned integers (doubles by their bits). */
static uint64_t host_get(const unsigned char *p, size_t size) {
  if (size == 8) {
    uint64_t u;
    memcpy(&u, p, 8);
    return u;
  }
  uint32_t u;
  memcpy(&u, p, 4);
  return u;
}

static void host_put(unsigned char *p, size_t size, uint64_t u) {
  if (size == 8) {
    memcpy(p, &u, 8);
  } else {
    uint32_t v = (uint32_t)u;
    memcpy(p, &v, 4);
  }
}

/* Writes n numbers of size bytes (4 or 8) little-endian, whatever the host's order. */
static void put_numbers(FILE *out, const void *items, size_t n, size_t size) {
  unsigned char buf[4096];
  const unsigned char *p = items;
  size_t fill = 0;
  for (size_t i = 0; i < n; i++, p += size) {
    uint64_t u = host_get(p, size);
    for (size_t k = 0; k < size; k++) buf[fill++] = (unsigned char)(u >> (8 * k));
    if (fill == sizeof buf || i + 1 == n) {
      fwrite(buf, 1, fill, out);
      fill = 0;
    }
  }
}

/* Reads n little-endian numbers of size bytes into items, in the host's order. 0, or -1 when short. */
static int get_numbers(FILE *f, void *items, size_t n, size_t size) {
  unsigned char buf[4096];
  unsigned char *p = items;
  size_t per = sizeof buf / size;
  for (size_t i = 0; i < n; i += per) {
    size_t k = n - i < per ? n - i : per;
    if (fread(buf, size, k, f) != k) return -1;
    for (size_t j = 0; j < k; j++, p += size) {
      uint64_t u = 0;
      for (size_t b = 0; b < size; b++) u |= (uint64_t)buf[j * size + b] << (8 * b);
      host_put(p, size, u);
    }
  }
  return 0;
}

int mesh_blm_write(const mesh_t *m, FILE *out) {
  uint64_t counts[2] = {m->nvertices, m->nfaces};
  fwrite(magic, 1, sizeof magic, out);
  put_numbers(out, counts, 2, sizeof counts[0]);
  put_numbers(out, m->vertices, 3 * m->nvertices, sizeof(double));
  put_numbers(out, m->faces, 3 * m->nfaces, sizeof(uint32_t));
  return ferror(out) ? -1 : 0;
}

/* The counts of the header against the file's size: 0, or -1 with a problem. A count whose bytes would
 * not even fit in 64 bits is reported as such; any other mismatch as a truncated (or too long) file. */
static int check_counts(uint64_t nv, uint64_t nf, uint64_t size, char problem[BL_ERRLEN]) {
  const uint64_t most = UINT64_MAX / 64; /* so that 24 + 24 nv + 12 nf cannot overflow */
  if (nv > most || nf > most) {
    snprintf(problem, BL_ERRLEN, "bonelab cache mesh declares %llu %s, more than %llu bytes can hold",
             (unsigned long long)(nv > most ? nv : nf), nv > most ? "vertices" : "faces",
             (unsigned long long)size);
    return -1;
  }
  uint64_t expected = HEADER + 24 * nv + 12 * nf;
  if (size < expected) {
    snprintf(problem, BL_ERRLEN, "truncated bonelab cache mesh (%llu bytes expected, %llu found)",
             (unsigned long long)expected, (unsigned long long)size);
    return -1;
  }
  if (size > expected) {
    snprintf(problem, BL_ERRLEN, "bonelab cache mesh of %llu vertices and %llu faces should be %llu bytes, but "
                                 "it is %llu",
             (unsigned long long)nv, (unsigned long long)nf, (unsigned long long)expected,
             (unsigned long long)size);
    return -1;
  }
  return 0;
}

mesh_t *mesh_blm_read(FILE *f, uint64_t size, char problem[BL_ERRLEN]) {
  unsigned char header[HEADER];
  size_t got = fread(header, 1, size < HEADER ? (size_t)size : HEADER, f);
  if (got < sizeof magic || memcmp(header, magic, sizeof magic) != 0) {
    snprintf(problem, BL_ERRLEN, "not a bonelab cache mesh (it does not start with 'BLMESH1')");
    return NULL;
  }
  if (got < HEADER) {
    snprintf(problem, BL_ERRLEN, "truncated bonelab cache mesh (%d bytes expected, %llu found)", HEADER,
             (unsigned long long)size);
    return NULL;
  }
  uint64_t counts[2] = {0, 0};
  for (int b = 0; b < 8; b++) {
    counts[0] |= (uint64_t)header[8 + b] << (8 * b);
    counts[1] |= (uint64_t)header[16 + b] << (8 * b);
  }
  if (check_counts(counts[0], counts[1], size, problem) != 0) return NULL;
  mesh_t *m = mesh_new((size_t)counts[0], (size_t)counts[1]);
  if (!m) {
    snprintf(problem, BL_ERRLEN, "not enough memory");
    return NULL;
  }
  if (get_numbers(f, m->vertices, 3 * m->nvertices, sizeof(double)) != 0 ||
      get_numbers(f, m->faces, 3 * m->nfaces, sizeof(uint32_t)) != 0) {
    mesh_free(m);
    snprintf(problem, BL_ERRLEN, "read error");
    return NULL;
  }
  return m;
}
