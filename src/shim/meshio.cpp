// meshio: OpenMesh's readers and writers behind a C interface (see meshio.h).
//
// Reading goes through a BaseImporter of our own that appends to flat vectors: no halfedge structure is
// built (memory and speed), non-manifold faces are kept (OpenMesh's own mesh would refuse them) and
// polygons become triangle fans. Writing goes through a BaseExporter over the caller's flat arrays.
//
// OpenMesh reports problems on its omerr()/omlog() streams, which print to the terminal by default; their
// buffers are replaced once (see Capture), so that nothing reaches the terminal and the first error message
// can end up in the caller's error string. Every entry point catches everything: no exception leaves.
#include "meshio.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/Mesh/BaseKernel.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cerrno>
#include <fstream>
#include <iostream>
#include <mutex>
#include <new>
#include <string>
#include <vector>

namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3d;
using OpenMesh::Vec3f;
using OpenMesh::Vec3uc;
using OpenMesh::Vec3ui;
using OpenMesh::Vec4f;
using OpenMesh::Vec4uc;
using OpenMesh::Vec4ui;
using StatusInfo = OpenMesh::Attributes::StatusInfo;

// ---------------------------------------------------------------------------------------------------------
// OpenMesh's log streams, captured. OpenMesh's IOManager is a process-wide singleton that is not documented
// as thread-safe, so every call into it holds io_mutex; the capture buffer is guarded by the same mutex.

std::mutex io_mutex;

// OpenMesh's omerr()/omlog()/omout() are std::ostreams over a multiplexing buffer that prints to the
// terminal. Their buffer is replaced (ostream::rdbuf) rather than their targets disconnected: OpenMesh's
// disconnect forgets to delete what connect allocated, which LeakSanitizer reports.
class Capture : public std::streambuf {
public:
  explicit Capture(bool keep) : keep_(keep) {}
  std::string text;

protected:
  int_type overflow(int_type c) override {
    if (keep_ && c != traits_type::eof() && text.size() < 4096) text.push_back(char(c));
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char *s, std::streamsize n) override {
    if (keep_ && text.size() < 4096) text.append(s, size_t(std::min<std::streamsize>(n, 4096)));
    return n;
  }

private:
  bool keep_;
};

Capture &capture() {
  static Capture errors(true), chatter(false);  // omlog and omout chat about every file: dropped
  static bool redirected = [] {
    omerr().rdbuf(&errors);
    omlog().rdbuf(&chatter);
    omout().rdbuf(&chatter);
    return true;
  }();
  (void)redirected;
  return errors;
}

// The first captured line, trimmed, lower-cased and without OpenMesh's "[XReader] : " prefix.
std::string first_message(const std::string &text) {
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    size_t colon = line.find("] : ");
    if (line.size() > 0 && line[0] == '[' && colon != std::string::npos) line = line.substr(colon + 4);
    while (!line.empty() && (line.back() == ' ' || line.back() == '.' || line.back() == '\r' ||
                             line.back() == '!'))
      line.pop_back();
    size_t lead = line.find_first_not_of(" \t");
    if (lead == std::string::npos) continue;
    line = line.substr(lead);
    for (char &ch : line) {
      if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
      if ((unsigned char)ch < 32) ch = ' ';
    }
    if (line.size() > 200) line.resize(200);
    return line;
  }
  return std::string();
}

void set_err(char *err, size_t errlen, const std::string &msg) {
  if (err && errlen) std::snprintf(err, errlen, "%s", msg.c_str());
}

// strerror in bonelab's convention: lower case
std::string system_error(int e) {
  std::string s = std::strerror(e);
  for (char &ch : s)
    if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
  return s;
}

std::string extension_of(const char *path) {
  const char *slash = std::strrchr(path, '/');
  const char *dot = std::strrchr(slash ? slash + 1 : path, '.');
  std::string ext = dot ? dot + 1 : "";
  for (char &ch : ext)
    if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
  return ext;
}

// Thrown by the importer when a file asks for more elements than its size can hold: OpenMesh's readers
// trust the counts of a header and loop over them even after the stream has failed, so without this a
// 100-byte file declaring 2^31 vertices would allocate gigabytes and spin for minutes.
struct TooMany {
  const char *what;
};

// ---------------------------------------------------------------------------------------------------------
// Importer: flat arrays, nothing else.

class FlatImporter : public OpenMesh::IO::BaseImporter {
public:
  std::vector<double> vertices;  // 3 per vertex
  std::vector<uint32_t> faces;   // 3 per triangle
  size_t max_vertices, max_faces;
  size_t npolygons = 0;

  FlatImporter(size_t max_v, size_t max_f) : max_vertices(max_v), max_faces(max_f) {}

  VertexHandle add_vertex(const Vec3f &p) override { return push(p[0], p[1], p[2]); }
  VertexHandle add_vertex(const Vec3d &p) override { return push(p[0], p[1], p[2]); }
  VertexHandle add_vertex() override { return push(0, 0, 0); }
  void set_point(VertexHandle vh, const Vec3f &p) override {
    if (vh.is_valid() && size_t(vh.idx()) < n_vertices()) {
      double *v = &vertices[3 * size_t(vh.idx())];
      v[0] = p[0], v[1] = p[1], v[2] = p[2];
    }
  }

  FaceHandle add_face(const VHandles &idx) override {
    if (idx.size() < 3) return FaceHandle();
    if (n_faces() + (idx.size() - 2) > max_faces) throw TooMany{"faces"};
    // An invalid handle (OpenMesh's reader met an index it could not use) becomes UINT32_MAX, which the
    // caller reports as out of range, instead of being dropped silently.
    auto index = [](VertexHandle vh) { return vh.idx() < 0 ? UINT32_MAX : uint32_t(vh.idx()); };
    for (size_t k = 1; k + 1 < idx.size(); k++) {
      faces.push_back(index(idx[0]));
      faces.push_back(index(idx[k]));
      faces.push_back(index(idx[k + 1]));
    }
    return FaceHandle(int(npolygons++));
  }

  void reserve(unsigned int nv, unsigned int, unsigned int nf) override {
    // Counts come from the file's header: trust them only as far as the file's size allows.
    vertices.reserve(3 * std::min<size_t>(nv, max_vertices));
    faces.reserve(3 * std::min<size_t>(nf, max_faces));
  }

  size_t n_vertices() const override { return vertices.size() / 3; }
  size_t n_faces() const override { return faces.size() / 3; }
  size_t n_edges() const override { return 0; }

  // Everything else a reader may hand over (normals, colours, texture coordinates, status) is not kept.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f> &) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f> &) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f &) override {}
  void set_normal(VertexHandle, const Vec3d &) override {}
  void set_color(VertexHandle, const Vec3uc &) override {}
  void set_color(VertexHandle, const Vec4uc &) override {}
  void set_color(VertexHandle, const Vec3f &) override {}
  void set_color(VertexHandle, const Vec4f &) override {}
  void set_texcoord(VertexHandle, const Vec2f &) override {}
  void set_status(VertexHandle, const StatusInfo &) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f &) override {}
  void set_texcoord(VertexHandle, const Vec3f &) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f &) override {}
  void set_status(HalfedgeHandle, const StatusInfo &) override {}
  void set_color(EdgeHandle, const Vec3uc &) override {}
  void set_color(EdgeHandle, const Vec4uc &) override {}
  void set_color(EdgeHandle, const Vec3f &) override {}
  void set_color(EdgeHandle, const Vec4f &) override {}
  void set_status(EdgeHandle, const StatusInfo &) override {}
  void set_normal(FaceHandle, const Vec3f &) override {}
  void set_normal(FaceHandle, const Vec3d &) override {}
  void set_color(FaceHandle, const Vec3uc &) override {}
  void set_color(FaceHandle, const Vec4uc &) override {}
  void set_color(FaceHandle, const Vec3f &) override {}
  void set_color(FaceHandle, const Vec4f &) override {}
  void set_status(FaceHandle, const StatusInfo &) override {}
  void add_texture_information(int, std::string) override {}

private:
  VertexHandle push(double x, double y, double z) {
    if (n_vertices() >= max_vertices) throw TooMany{"vertices"};
    vertices.push_back(x);
    vertices.push_back(y);
    vertices.push_back(z);
    return VertexHandle(int(n_vertices() - 1));
  }
};

// ---------------------------------------------------------------------------------------------------------
// Exporter: the caller's arrays as OpenMesh's writers want to see them.

class FlatExporter : public OpenMesh::IO::BaseExporter {
public:
  FlatExporter(const meshio_data_t &m, const meshio_write_options_t *o) : mesh(m), opts(o) {
    // The PLY writer finds custom properties in a kernel: give it one holding the field and the label
    // sets, in that order (the order of the header).
    kernel_.resize(m.nvertices);
    if (o && o->field_name && o->field) {
      kernel_.add_property(field_, o->field_name);
      kernel_.property(field_).set_persistent(true);
      for (size_t i = 0; i < m.nvertices; i++) kernel_.property(field_)[i] = float(o->field[i]);
    }
    for (size_t k = 0; o && k < o->nlabels; k++) {
      OpenMesh::VPropHandleT<int> h;
      kernel_.add_property(h, o->label_names[k]);
      kernel_.property(h).set_persistent(true);
      for (size_t i = 0; i < m.nvertices; i++) kernel_.property(h)[i] = int(o->labels[k][i]);
    }
  }

  Vec3f point(VertexHandle vh) const override { return Vec3f(pointd(vh)); }
  Vec3d pointd(VertexHandle vh) const override {
    const double *v = &mesh.vertices[3 * size_t(vh.idx())];
    return Vec3d(v[0], v[1], v[2]);
  }
  bool is_point_double() const override { return true; }
  bool has_vertex_colors() const override { return opts && opts->colors; }
  Vec3uc color(VertexHandle vh) const override {
    if (!has_vertex_colors()) return Vec3uc(0, 0, 0);
    const unsigned char *c = &opts->colors[3 * size_t(vh.idx())];
    return Vec3uc(c[0], c[1], c[2]);
  }
  Vec4uc colorA(VertexHandle vh) const override {
    Vec3uc c = color(vh);
    return Vec4uc(c[0], c[1], c[2], 255);
  }
  Vec3ui colori(VertexHandle vh) const override {
    Vec3uc c = color(vh);
    return Vec3ui(c[0], c[1], c[2]);
  }
  Vec4ui colorAi(VertexHandle vh) const override {
    Vec3uc c = color(vh);
    return Vec4ui(c[0], c[1], c[2], 255);
  }
  Vec3f colorf(VertexHandle vh) const override {
    Vec3uc c = color(vh);
    return Vec3f(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f);
  }
  Vec4f colorAf(VertexHandle vh) const override {
    Vec3f c = colorf(vh);
    return Vec4f(c[0], c[1], c[2], 1.f);
  }

  unsigned int get_vhandles(FaceHandle fh, std::vector<VertexHandle> &vh) const override {
    const uint32_t *f = &mesh.faces[3 * size_t(fh.idx())];
    vh.clear();
    for (int k = 0; k < 3; k++) vh.push_back(VertexHandle(int(f[k])));
    return 3;
  }
  // The STL writers ask for face normals; computed here from the corners (unit length, or zero).
  Vec3f normal(FaceHandle fh) const override { return Vec3f(normald(fh)); }
  Vec3d normald(FaceHandle fh) const override {
    const uint32_t *f = &mesh.faces[3 * size_t(fh.idx())];
    Vec3d a = pointd(VertexHandle(int(f[0]))), b = pointd(VertexHandle(int(f[1])));
    Vec3d c = pointd(VertexHandle(int(f[2])));
    Vec3d n = (b - a) % (c - a);
    double len = n.norm();
    return len > 0 ? n / len : Vec3d(0, 0, 0);
  }

  const OpenMesh::BaseKernel *kernel() override { return &kernel_; }
  size_t n_vertices() const override { return mesh.nvertices; }
  size_t n_faces() const override { return mesh.nfaces; }
  size_t n_edges() const override { return 0; }
  bool is_triangle_mesh() const override { return true; }

  // Nothing else is stored in a bonelab mesh.
  Vec3f normal(VertexHandle) const override { return Vec3f(0, 0, 0); }
  Vec3d normald(VertexHandle) const override { return Vec3d(0, 0, 0); }
  bool is_normal_double() const override { return false; }
  Vec2f texcoord(VertexHandle) const override { return Vec2f(0, 0); }
  Vec2f texcoord(HalfedgeHandle) const override { return Vec2f(0, 0); }
  StatusInfo status(VertexHandle) const override { return StatusInfo(); }
  HalfedgeHandle getHeh(FaceHandle, VertexHandle) const override { return HalfedgeHandle(); }
  unsigned int get_face_texcoords(std::vector<Vec2f> &) const override { return 0; }
  Vec3uc color(FaceHandle) const override { return Vec3uc(0, 0, 0); }
  Vec4uc colorA(FaceHandle) const override { return Vec4uc(0, 0, 0, 0); }
  Vec3ui colori(FaceHandle) const override { return Vec3ui(0, 0, 0); }
  Vec4ui colorAi(FaceHandle) const override { return Vec4ui(0, 0, 0, 0); }
  Vec3f colorf(FaceHandle) const override { return Vec3f(0, 0, 0); }
  Vec4f colorAf(FaceHandle) const override { return Vec4f(0, 0, 0, 0); }
  StatusInfo status(FaceHandle) const override { return StatusInfo(); }
  Vec3uc color(EdgeHandle) const override { return Vec3uc(0, 0, 0); }
  Vec4uc colorA(EdgeHandle) const override { return Vec4uc(0, 0, 0, 0); }
  Vec3ui colori(EdgeHandle) const override { return Vec3ui(0, 0, 0); }
  Vec4ui colorAi(EdgeHandle) const override { return Vec4ui(0, 0, 0, 0); }
  Vec3f colorf(EdgeHandle) const override { return Vec3f(0, 0, 0); }
  Vec4f colorAf(EdgeHandle) const override { return Vec4f(0, 0, 0, 0); }
  StatusInfo status(EdgeHandle) const override { return StatusInfo(); }
  int get_halfedge_id(VertexHandle) override { return -1; }
  int get_halfedge_id(FaceHandle) override { return -1; }
  int get_next_halfedge_id(HalfedgeHandle) override { return -1; }
  int get_to_vertex_id(HalfedgeHandle) override { return -1; }
  int get_face_id(HalfedgeHandle) override { return -1; }
  StatusInfo status(HalfedgeHandle) const override { return StatusInfo(); }

private:
  const meshio_data_t &mesh;
  const meshio_write_options_t *opts;
  struct FieldKernel : OpenMesh::BaseKernel {
    size_t nv = 0;
    void resize(size_t n) { nv = n, vprops_resize(n); }
    size_t n_vertices() const override { return nv; }
  } kernel_;
  OpenMesh::VPropHandleT<float> field_;
};

// Passes everything through to the file, and puts the header comments in after the second line (PLY's
// "format" line): OpenMesh's PLY writer has no way to write comments.
class CommentInserter : public std::streambuf {
public:
  CommentInserter(std::streambuf *dest, const char *comments) : dest_(dest), comments_(comments) {}

protected:
  int_type overflow(int_type c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    char ch = char(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char *s, std::streamsize n) override {
    std::streamsize done = 0;
    while (lines_ < 2 && done < n) { // the header's first two lines, byte by byte
      if (dest_->sputc(s[done]) == traits_type::eof()) return done;
      if (s[done++] == '\n' && ++lines_ == 2) {
        std::streamsize len = std::streamsize(std::strlen(comments_));
        if (dest_->sputn(comments_, len) != len) return done - 1;
      }
    }
    return done + (done < n ? dest_->sputn(s + done, n - done) : 0);
  }
  int sync() override { return dest_->pubsync(); }

private:
  std::streambuf *dest_;
  const char *comments_;
  int lines_ = 0;
};

bool known_format(const std::string &ext) {
  return ext == "stl" || ext == "ply" || ext == "obj" || ext == "off";
}

}  // namespace

extern "C" int meshio_read(const char *path, meshio_data_t *out, char *err, size_t errlen) {
  *out = meshio_data_t{};
  try {
    std::string ext = extension_of(path);
    if (!known_format(ext)) {
      set_err(err, errlen, "unknown format '." + ext + "'");
      return -1;
    }
    struct stat st;
    if (stat(path, &st) != 0) {
      set_err(err, errlen, system_error(errno));
      return -1;
    }
    // Every vertex takes at least 3 bytes of a file (three 1-byte PLY properties; ASCII needs more) and
    // every triangle at least 1 (a polygon of k corners in binary PLY: 1 + k bytes, k - 2 triangles).
    size_t size = size_t(st.st_size);
    FlatImporter importer(size / 3 + 16, size + 16);
    OpenMesh::IO::Options opt;
    bool ok;
    std::string log;
    {
      std::lock_guard<std::mutex> lock(io_mutex);
      Capture &c = capture();
      c.text.clear();
      try {
        ok = OpenMesh::IO::IOManager().read(path, importer, opt);
      } catch (const TooMany &t) {
        omerr().flush();
        c.text.clear();
        set_err(err, errlen, std::string("the file declares more ") + t.what + " than it can hold");
        return -1;
      }
      omerr().flush();
      log.swap(c.text);
    }
    if (!ok) {
      std::string why = first_message(log);
      set_err(err, errlen, "not a valid " + std::string(ext == "stl" ? "STL" : ext == "ply" ? "PLY" :
                                                        ext == "obj" ? "OBJ" : "OFF") +
                               " file" + (why.empty() ? "" : " (" + why + ")"));
      return -1;
    }
    size_t nv = importer.n_vertices(), nf = importer.n_faces();
    out->vertices = static_cast<double *>(std::malloc((nv ? nv : 1) * 3 * sizeof(double)));
    out->faces = static_cast<uint32_t *>(std::malloc((nf ? nf : 1) * 3 * sizeof(uint32_t)));
    if (!out->vertices || !out->faces) {
      meshio_data_free(out);
      set_err(err, errlen, "not enough memory");
      return -1;
    }
    if (nv) std::memcpy(out->vertices, importer.vertices.data(), nv * 3 * sizeof(double));
    if (nf) std::memcpy(out->faces, importer.faces.data(), nf * 3 * sizeof(uint32_t));
    out->nvertices = nv;
    out->nfaces = nf;
    return 0;
  } catch (const std::bad_alloc &) {
    meshio_data_free(out);
    set_err(err, errlen, "not enough memory");
  } catch (const std::exception &e) {
    meshio_data_free(out);
    set_err(err, errlen, std::string("openmesh failed: ") + e.what());
  } catch (...) {
    meshio_data_free(out);
    set_err(err, errlen, "openmesh failed");
  }
  return -1;
}

extern "C" int meshio_write(const char *path, const meshio_data_t *mesh, const meshio_write_options_t *opts,
                            char *err, size_t errlen) {
  try {
    std::string ext = extension_of(path);
    if (!known_format(ext)) {
      set_err(err, errlen, "unknown format '." + ext + "'");
      return -1;
    }
    FlatExporter exporter(*mesh, opts);
    OpenMesh::IO::Options opt;
    if (opts && opts->binary && (ext == "stl" || ext == "ply")) opt += OpenMesh::IO::Options::Binary;
    if (ext == "ply" && opts && opts->colors) opt += OpenMesh::IO::Options::VertexColor;
    if (ext == "ply" && opts && ((opts->field_name && opts->field) || opts->nlabels))
      opt += OpenMesh::IO::Options::Custom;
    bool ok;
    std::string log;
    {
      std::lock_guard<std::mutex> lock(io_mutex);
      Capture &c = capture();
      c.text.clear();
      // Our own stream, because OpenMesh's writers do not look at the state of theirs: a full disk would
      // give a truncated file and success. 17 significant digits for the ASCII writers that use doubles.
      std::ofstream os(path, std::ios::binary | std::ios::trunc);
      if (!os) {
        set_err(err, errlen, system_error(errno));
        return -1;
      }
      bool comments = ext == "ply" && opts && opts->comments && *opts->comments;
      CommentInserter inserter(os.rdbuf(), comments ? opts->comments : "");
      std::ostream out(&inserter);
      ok = OpenMesh::IO::IOManager().write(comments ? out : os, ext, exporter, opt, 17);
      omerr().flush();
      log.swap(c.text);
      out.flush();
      os.close();
      if (ok && (os.fail() || out.fail())) {
        set_err(err, errlen, errno ? system_error(errno) : "write error");
        return -1;
      }
    }
    if (!ok) {
      std::string why = first_message(log);
      set_err(err, errlen, why.empty() ? "openmesh could not write the file" : why);
      return -1;
    }
    return 0;
  } catch (const std::bad_alloc &) {
    set_err(err, errlen, "not enough memory");
  } catch (const std::exception &e) {
    set_err(err, errlen, std::string("openmesh failed: ") + e.what());
  } catch (...) {
    set_err(err, errlen, "openmesh failed");
  }
  return -1;
}

extern "C" void meshio_data_free(meshio_data_t *d) {
  if (!d) return;
  std::free(d->vertices);
  std::free(d->faces);
  *d = meshio_data_t{};
}
