// cgal_hausdorff: the CGAL peer of scripts/bench/hausdorff. Reads two meshes (PLY, OFF, STL, OBJ) and
// prints the one-sided maximum distances from the vertices of each to the other surface, computed by
// CGAL::Polygon_mesh_processing::max_distance_to_triangle_mesh (an AABB tree of the faces, exact
// point-to-triangle distances), and the wall time of both calls (tree builds included, file reading not).
//   usage: cgal_hausdorff a.ply b.ply [seq|par]   ->   forward backward seconds
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace PMP = CGAL::Polygon_mesh_processing;

template <class Tag>
static double max_distance(const Mesh &from, const Mesh &to) {
  std::vector<K::Point_3> points(from.points().begin(), from.points().end());
  return PMP::max_distance_to_triangle_mesh<Tag>(points, to);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: cgal_hausdorff a b [seq|par]\n");
    return 2;
  }
  Mesh a, b;
  if (!PMP::IO::read_polygon_mesh(argv[1], a) || !PMP::IO::read_polygon_mesh(argv[2], b)) {
    std::fprintf(stderr, "cgal_hausdorff: cannot read '%s' or '%s'\n", argv[1], argv[2]);
    return 1;
  }
  bool par = argc > 3 && std::strcmp(argv[3], "par") == 0;
  auto t0 = std::chrono::steady_clock::now();
  double f, g;
  if (par) {
    f = max_distance<CGAL::Parallel_if_available_tag>(a, b);
    g = max_distance<CGAL::Parallel_if_available_tag>(b, a);
  } else {
    f = max_distance<CGAL::Sequential_tag>(a, b);
    g = max_distance<CGAL::Sequential_tag>(b, a);
  }
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%.17g %.17g %.6f\n", f, g, s);
  return 0;
}
