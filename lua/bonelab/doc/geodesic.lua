-- Documentation of the geodesic module: the source of help(geodesic) and of the man page's GEODESIC section.
return {
  name = "geodesic",
  summary = "distances along a surface: fast marching on the triangles, Dijkstra on the edges, the heat method",
  text = [[
The distance between two points of a bone measured on its surface, as the second paper measures it from
its centre point to find the salient points. Three methods, in C:

  fmm        fast marching on the triangles (Kimmel and Sethian, 1998): each triangle updates its third
             corner by the planar wave through its two known corners; obtuse corners are split by unfolding
             their neighbours into the plane until a vertex lies in their acute wedge, so the distances
             converge to the true surface distance as the mesh is refined. The default.
  dijkstra   shortest paths along the edges, the paper's "Dijkstra's algorithm based on edge length". Edge
             paths zig-zag across the triangles, so they overestimate by a factor that depends on the
             triangulation's directions and does not shrink under refinement.
  heat       the heat method (Crane, Weischedel and Wardetzky, 2013): heat diffused from the sources for a
             short time by the cotangent Laplacian, its normalised gradient, and the distance whose gradient
             that is; two sparse Cholesky factorisations (CHOLMOD) made once per call, then two solves.
             Smooth, but less accurate than fmm near the sources.

Measured (tests/core/test_geodesic.c, scripts/bench/geodesic): on icospheres, the largest error as a
fraction of the half circumference is 0.74% (fmm) against 6.3% (dijkstra) at 10k vertices, 0.42% against
6.3% at 41k and 0.24% against 6.3% at 164k; on a real femur of 11,649 vertices, against CGAL's exact
polyhedral distances (farthest 479 mm), fmm errs by 0.88 mm at most (0.16 mm on average), dijkstra by 20.5
mm (7.6 mm), the heat method by 5.5 mm (1.4 mm; CGAL's by 5.3 and 1.3). A femur of 100k vertices takes about
0.2 s of one core by fmm from scratch (0.1 s for the marching structure, 0.1 s for the march; dijkstra 0.03
s), 1.3 s by the heat method (its factorisations; a further solve 0.06 s). Use fmm where a distance or a
border's position matters.]],
  entries = {
    {name = "geodesic.distance", usage = "geodesic.distance(m, sources [, {method = \"fmm\" | \"dijkstra\" | \"heat\", limit = d}]) -> {d1, ..., dn}",
     text = [[
The distance of every vertex of m from the nearest of the source vertices (one index or a list of them,
1-based), along the surface (mm). Vertices of another component of m, or farther than limit (when given),
get math.huge. Raises on a source out of range ("source vertex 12 out of range 1..10"), an empty list, an
unknown method or a mesh without faces.]]},
  },
}
