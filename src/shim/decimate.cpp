// decimate: OpenMesh's quadric decimater behind a C interface; see decimate.h.
#include "decimate.h"

// OpenMesh's VectorT leaves its coordinates uninitialised by design; GCC 12 then warns (inside OpenMesh's
// Property.hh) whenever a property of points grows. The warning is about OpenMesh, not about this file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <vector>

namespace {

struct Traits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
typedef OpenMesh::TriMesh_ArrayKernelT<Traits> Mesh;
typedef OpenMesh::Decimater::DecimaterT<Mesh> Decimater;
typedef OpenMesh::Decimater::ModQuadricT<Mesh>::Handle HQuadric;
typedef OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle HNormal;
typedef OpenMesh::Decimater::ModAspectRatioT<Mesh>::Handle HAspect;

struct Stage {
  double normal_deg;
  float aspect;
};
// The last stage keeps only what prevents a flipped facet.
const Stage stages[] = {{45, 5}, {60, 10}, {90, 20}, {120, 50}, {150, 1e9f}, {179, 1e9f}};

int fail(char *err, size_t errlen, const char *msg) {
  if (err && errlen) std::snprintf(err, errlen, "%s", msg);
  return -1;
}

int run(const double *vertices, size_t nvertices, const uint32_t *faces, size_t nfaces, size_t target,
        decimate_result_t *out, char *err, size_t errlen) {
  Mesh mesh;
  std::vector<Mesh::VertexHandle> vh(nvertices);
  for (size_t i = 0; i < nvertices; i++)
    vh[i] = mesh.add_vertex(Mesh::Point(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]));
  for (size_t f = 0; f < nfaces; f++) {
    const uint32_t *F = faces + 3 * f;
    if (F[0] >= nvertices || F[1] >= nvertices || F[2] >= nvertices) {
      std::snprintf(err, errlen, "face %zu has a vertex index out of range", f + 1);
      return -1;
    }
    if (!mesh.add_face(vh[F[0]], vh[F[1]], vh[F[2]]).is_valid()) {
      std::snprintf(err, errlen, "face %zu cannot be added to a manifold mesh (a non-manifold edge or vertex, "
                    "or a flipped neighbour)", f + 1);
      return -1;
    }
  }
  mesh.request_face_normals();
  mesh.update_face_normals();
  Decimater dec(mesh);
  HQuadric hq;
  HNormal hn;
  HAspect ha;
  dec.add(hq);
  dec.add(hn);
  dec.add(ha);
  dec.module(hq).unset_max_err();
  int used = 0;
  double bound = 0;
  for (const Stage &s : stages) {
    dec.module(hn).set_max_normal_deviation(s.normal_deg);
    dec.module(ha).set_aspect_ratio(s.aspect);
    if (used == 0 && !dec.initialize()) return fail(err, errlen, "the decimater could not be initialised");
    used++;
    bound = s.normal_deg;
    dec.decimate_to(target);
    // n_vertices() counts the collapsed vertices until the garbage collection; the quadrics (vertex
    // properties) survive it, so the next stage continues where this one stopped
    mesh.garbage_collection();
    if (mesh.n_vertices() <= target) break;
  }
  if (mesh.n_vertices() != target) {
    std::snprintf(err, errlen, "decimation stopped at %zu vertices, before the %zu asked: no collapse "
                  "that keeps the mesh manifold and unfolded is left", (size_t)mesh.n_vertices(), target);
    return -1;
  }
  out->nvertices = mesh.n_vertices();
  out->nfaces = mesh.n_faces();
  out->vertices = static_cast<double *>(std::malloc(3 * out->nvertices * sizeof(double)));
  out->faces = static_cast<uint32_t *>(std::malloc(3 * (out->nfaces ? out->nfaces : 1) * sizeof(uint32_t)));
  if (!out->vertices || !out->faces) {
    decimate_result_free(out);
    return fail(err, errlen, "not enough memory");
  }
  for (auto v : mesh.vertices()) {
    const Mesh::Point &p = mesh.point(v);
    for (int k = 0; k < 3; k++) out->vertices[3 * v.idx() + k] = p[k];
  }
  size_t f = 0;
  for (auto fh : mesh.faces()) {
    int k = 0;
    for (auto v : mesh.fv_range(fh)) out->faces[3 * f + k++] = static_cast<uint32_t>(v.idx());
    f++;
  }
  out->normal_bound = bound;
  out->stages = used;
  return 0;
}

}  // namespace

extern "C" int decimate_mesh(const double *vertices, size_t nvertices, const uint32_t *faces, size_t nfaces,
                             size_t target, decimate_result_t *out, char *err, size_t errlen) {
  std::memset(out, 0, sizeof *out);
  try {
    return run(vertices, nvertices, faces, nfaces, target, out, err, errlen);
  } catch (const std::bad_alloc &) {
    decimate_result_free(out);
    return fail(err, errlen, "not enough memory");
  } catch (const std::exception &e) {
    decimate_result_free(out);
    std::snprintf(err, errlen, "decimation failed: %s", e.what());
    return -1;
  } catch (...) {
    decimate_result_free(out);
    return fail(err, errlen, "decimation failed: unknown exception");
  }
}

extern "C" void decimate_result_free(decimate_result_t *r) {
  if (!r) return;
  std::free(r->vertices);
  std::free(r->faces);
  r->vertices = nullptr;
  r->faces = nullptr;
  r->nvertices = r->nfaces = 0;
}
