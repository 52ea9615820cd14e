/* mesh_vtp: VTK XML PolyData writer (see mesh_vtp.h). */
#include "mesh_vtp.h"

#include <stdint.h>
#include <string.h>

/* Field names are the user's text: XML-escape them inside attributes. */
static void put_escaped(FILE *out, const char *s) {
  for (; *s; s++) {
    switch (*s) {
      case '&': fputs("&amp;", out); break;
      case '<': fputs("&lt;", out); break;
      case '>': fputs("&gt;", out); break;
      case '"': fputs("&quot;", out); break;
      case '\'': fputs("&apos;", out); break;
      default: fputc(*s, out);
    }
  }
}

static int little_endian(void) {
  const uint16_t one = 1;
  unsigned char b;
  memcpy(&b, &one, 1);
  return b == 1;
}

/* Sizes in bytes of the appended blocks: points, connectivity, offsets, a field, a label set */
static uint64_t block_size(const mesh_t *m, int block) {
  switch (block) {
    case 0: return (uint64_t)m->nvertices * 3 * sizeof(double);
    case 1: return (uint64_t)m->nfaces * 3 * sizeof(int64_t);
    case 2: return (uint64_t)m->nfaces * sizeof(int64_t);
    case 3: return (uint64_t)m->nvertices * sizeof(double);
    default: return (uint64_t)m->nvertices * sizeof(int32_t);
  }
}

static void open_array(FILE *out, const char *type, const char *name, int ncomp, int binary, uint64_t *offset,
                       uint64_t size) {
  fprintf(out, "        <DataArray type=\"%s\"", type);
  if (name) {
    fputs(" Name=\"", out);
    put_escaped(out, name);
    fputc('"', out);
  }
  if (ncomp > 1) fprintf(out, " NumberOfComponents=\"%d\"", ncomp);
  if (binary) {
    fprintf(out, " format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)*offset);
    *offset += sizeof(uint64_t) + size;
  } else {
    fputs(" format=\"ascii\">\n", out);
  }
}

static void put_doubles(FILE *out, const double *v, size_t n, int per_line) {
  for (size_t i = 0; i < n; i++) fprintf(out, "%.17g%c", v[i], (i + 1) % per_line == 0 || i + 1 == n ? '\n' : ' ');
}

static void put_block(FILE *out, const void *data, uint64_t size) {
  fwrite(&size, sizeof size, 1, out);
  if (size) fwrite(data, 1, (size_t)size, out);
}

/* Connectivity and offsets are Int64 in VTK, faces are uint32: convert through a small buffer. */
static void put_int64_block(FILE *out, const mesh_t *m, int offsets) {
  uint64_t size = block_size(m, offsets ? 2 : 1);
  fwrite(&size, sizeof size, 1, out);
  int64_t buf[1024];
  size_t n = offsets ? m->nfaces : 3 * m->nfaces, k = 0;
  for (size_t i = 0; i < n; i++) {
    buf[k++] = offsets ? (int64_t)(3 * (i + 1)) : (int64_t)m->faces[i];
    if (k == 1024 || i + 1 == n) {
      fwrite(buf, sizeof buf[0], k, out);
      k = 0;
    }
  }
}

int mesh_vtp_write(const mesh_t *m, FILE *out, int binary, const char *active) {
  uint64_t offset = 0;
  fprintf(out,
          "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n"
          "  <PolyData>\n"
          "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\""
          " NumberOfPolys=\"%zu\">\n",
          little_endian() ? "LittleEndian" : "BigEndian", m->nvertices, m->nfaces);

  fputs("      <PointData", out);
  if (active) {
    fputs(" Scalars=\"", out);
    put_escaped(out, active);
    fputc('"', out);
  }
  fputs(">\n", out);
  for (size_t f = 0; f < m->nfields; f++) {
    open_array(out, "Float64", m->fields[f].name, 1, binary, &offset, block_size(m, 3));
    if (!binary) {
      put_doubles(out, m->fields[f].values, m->nvertices, 6);
      fputs("        </DataArray>\n", out);
    }
  }
  for (size_t l = 0; l < m->nlabels; l++) {
    open_array(out, "Int32", m->labels[l].name, 1, binary, &offset, block_size(m, 4));
    if (!binary) {
      for (size_t i = 0; i < m->nvertices; i++)
        fprintf(out, "%ld%c", (long)m->labels[l].values[i], (i + 1) % 12 == 0 || i + 1 == m->nvertices ? '\n' : ' ');
      fputs("        </DataArray>\n", out);
    }
  }
  fputs("      </PointData>\n      <Points>\n", out);
  open_array(out, "Float64", "Points", 3, binary, &offset, block_size(m, 0));
  if (!binary) {
    put_doubles(out, m->vertices, 3 * m->nvertices, 3);
    fputs("        </DataArray>\n", out);
  }
  fputs("      </Points>\n      <Polys>\n", out);
  open_array(out, "Int64", "connectivity", 1, binary, &offset, block_size(m, 1));
  if (!binary) {
    for (size_t i = 0; i < m->nfaces; i++)
      fprintf(out, "%lu %lu %lu\n", (unsigned long)m->faces[3 * i], (unsigned long)m->faces[3 * i + 1],
              (unsigned long)m->faces[3 * i + 2]);
    fputs("        </DataArray>\n", out);
  }
  open_array(out, "Int64", "offsets", 1, binary, &offset, block_size(m, 2));
  if (!binary) {
    for (size_t i = 0; i < m->nfaces; i++) fprintf(out, "%zu%c", 3 * (i + 1), (i + 1) % 12 == 0 ? '\n' : ' ');
    fputs("\n        </DataArray>\n", out);
  }
  fputs("      </Polys>\n    </Piece>\n  </PolyData>\n", out);

  if (binary) {
    /* The appended blocks, in the order of their offsets above: fields, label sets, points, connectivity,
     * offsets. */
    fputs("  <AppendedData encoding=\"raw\">\n   _", out);
    for (size_t f = 0; f < m->nfields; f++) put_block(out, m->fields[f].values, block_size(m, 3));
    for (size_t l = 0; l < m->nlabels; l++) put_block(out, m->labels[l].values, block_size(m, 4));
    put_block(out, m->vertices, block_size(m, 0));
    put_int64_block(out, m, 0);
    put_int64_block(out, m, 1);
    fputs("\n  </AppendedData>\n", out);
  }
  fputs("</VTKFile>\n", out);
  return ferror(out) ? -1 : 0;
}
