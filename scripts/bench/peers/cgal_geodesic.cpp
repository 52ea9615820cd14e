// cgal_geodesic: the CGAL peer of scripts/bench/geodesic. Reads a mesh (PLY, OFF, STL, OBJ) and computes the
// geodesic distances from vertex 0 by CGAL's heat method (Heat_method_3, Crane, Weischedel and Wardetzky;
// the direct variant, with CGAL's Eigen-based sparse Cholesky) or, with "exact", by
// Surface_mesh_shortest_path (the exact polyhedral distances of Xin and Wang's variant of Chen and Han).
// Prints the CPU seconds of the precomputation (the heat method's factorisations; the exact method's source
// tree) and of one query, and writes the distances to out.txt, one a line, in vertex order.
//   usage: cgal_geodesic mesh.ply heat|exact out.txt   ->   precompute_seconds query_seconds
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <cstdio>
#include <cstring>
#include <ctime>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef Mesh::Vertex_index Vertex;
typedef CGAL::Surface_mesh_shortest_path_traits<K, Mesh> Traits;
typedef CGAL::Surface_mesh_shortest_path<Traits> Shortest_path;

static double cpu() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cgal_geodesic mesh heat|exact out.txt\n");
    return 2;
  }
  Mesh m;
  if (!CGAL::Polygon_mesh_processing::IO::read_polygon_mesh(argv[1], m)) {
    std::fprintf(stderr, "cgal_geodesic: cannot read '%s'\n", argv[1]);
    return 1;
  }
  Vertex source = *m.vertices().begin();
  auto dist = m.add_property_map<Vertex, double>("v:distance", 0).first;
  double t0 = cpu(), t1, t2;
  if (std::strcmp(argv[2], "exact") == 0) {
    Shortest_path sp(m);
    sp.add_source_point(source);
    sp.build_sequence_tree();
    t1 = cpu();
    for (Vertex v : m.vertices()) dist[v] = sp.shortest_distance_to_source_points(v).first;
    t2 = cpu();
  } else {
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh, CGAL::Heat_method_3::Direct> heat(m);
    heat.add_source(source);
    t1 = cpu();
    heat.estimate_geodesic_distances(dist);
    t2 = cpu();
  }
  std::FILE *f = std::fopen(argv[3], "w");
  if (!f) return 1;
  for (Vertex v : m.vertices()) std::fprintf(f, "%.9g\n", dist[v]);
  std::fclose(f);
  std::printf("%.4f %.4f\n", t1 - t0, t2 - t1);
  return 0;
}
