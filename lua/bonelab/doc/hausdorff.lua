-- Documentation of the hausdorff module: the source of help(hausdorff) and of the man page's HAUSDORFF section.
return {
  name = "hausdorff",
  summary = "deviation between two surfaces: Hausdorff distance, mean, RMS, percentiles, regions",
  text = [[
hausdorff(a, b) measures how far two meshes are apart. The forward side takes every sample point of a
(by default its vertices) and finds the exact closest point of the surface of b: point to triangle, not
point to vertex. The backward side does the same from b to a. The Hausdorff distance is the larger of the
two one-sided maxima.

Closest points come from an Embree 3 bounding-volume hierarchy over the faces with an exact
double-precision point-to-triangle distance, so the values equal a brute-force loop over every face to
rounding. The hierarchy of a mesh is built on first use and kept with the mesh until it changes, so
comparing one mesh with many costs one build. Both cores are used. On the 2-core machine of
scripts/bench/hausdorff, two 11.6k-vertex femurs take 0.020-0.028 s both ways, index builds included,
two 160k-vertex meshes 0.21-0.22 s and two of a million vertices 1.75 s: 5.8 to 7.4 times less than
CGAL's sequential max_distance_to_triangle_mesh on the same files, over two runs. A hierarchy takes about
60 bytes per face.

Definitions. Each side has samples s_i with distances d_i and weights w_i (1, or the vertex areas with
weighted = true). For one side: max = the largest d_i; mean = sum(w_i d_i) / sum(w_i); rms =
sqrt(sum(w_i d_i^2) / sum(w_i)). The percentile q (0 to 100) is the smallest d_k, in ascending order, whose
cumulative weight reaches q/100 of the total weight (the inverse of the weighted empirical distribution;
with unit weights the "nearest rank" percentile, so p100 is the max and p0 the min). The symmetric
statistics (r.max, r.mean, r.rms, r.p95, r:percentile) are the same formulas over the union of both
sides' samples with their weights: r.max = max(forward max, backward max), r.mean = (sum over a's samples
of w d + sum over b's samples of w d) / (total weight of both). With unit weights every sample of either
mesh counts once, so the mesh with more samples weighs more; with weighted = true, or surface sampling
by density, the symmetric mean is an area average over both surfaces.

Signed distances (signed = true) are positive outside the other mesh and negative inside. Inside is
decided at the closest point by the sign of the dot product of (sample - closest point) with the
angle-weighted pseudo-normal of the closest feature: the face normal inside a face, the sum of the two
face normals on an edge, the angle-weighted sum of the face normals at a vertex (Baerentzen and Aanaes,
2005). This is exact for closed, consistently oriented, manifold meshes; near holes or non-manifold edges
the sign may be wrong. Statistics stay those of the absolute values; the signed extremes are
r.max_outside and r.max_inside and the signed mean is r.signed_mean.

Units are those of the meshes (mm).]],
  entries = {
    {name = "hausdorff", usage = "hausdorff(a, b [, opts]) -> r",
     text = [[
Computes the deviation of mesh a from mesh b. Options:
  symmetric = true      false: only the forward side (a to b); r.backward is nil
  sampling = "vertices" the vertices of each mesh, in their order; or "surface": area-uniform random points
                        of the faces (Monte Carlo sampling, as MeshLab's Metro does)
  samples = N           surface sampling: N points on each mesh (default: its vertex count)
  density = d           surface sampling: ceil(d * area) points on each mesh (points per mm^2)
  seed = 1              surface sampling: a is sampled from seed, b from seed + 1; the same seed gives the
                        same points on every machine
  weighted = false      vertex sampling: weight each vertex by its area (a third of the area of its faces)
  signed = false        signed distances, see above
  mode = "surface"      or "vertex": distance to the nearest vertex only, the definition of the first paper
                        (Tables 1-3), for faithful reproductions
  regions = {la, lb}    per-vertex integer labels of a and b (tables of #a and #b integers)
  regions = "name"      or the name of a label set that both meshes have (m:set_labels): its values are
                        the labels, and its names of values name the regions
  regions = {sa, sb}    or a segmentation of a and one of b (segmentation.femur, seg:transfer): their
                        label set, so r.regions.head and weights = {head = 0.2, ...} name the regions
  weights = {[l] = w}   with regions: r.total = sum of w_l times the symmetric max of region l, the second
                        paper's H_total = sum w_i H_i; with a label set, a key may be a label's name
Region l's forward side measures the samples of a labelled l against the part of b labelled l (the faces
with at least one vertex labelled l; in vertex mode the vertices labelled l), and the backward side
alike, as the second paper's H_i "between the points of the i-th region of the two models". A surface
sample takes the label of the nearest corner of its face.

Raises on misuse, naming the option: an unknown option, a wrong type, samples or density without
sampling = "surface", weighted with surface sampling, signed in vertex mode, label tables of the wrong
length or with non-integers, a label set that a mesh does not have, a label named differently in the
two meshes' sets (or two labels named alike), a region present in one mesh and missing from the other,
weights without regions, for a label that is not a region (or a name that no label has), given twice (a
label and its name), or negative; segmentations that are not of a and b, or name their label sets
differently. Raises on an empty mesh ("mesh a has no
vertices"), a target without faces ("mesh b has no faces") and non-finite coordinates.]]},
    {name = "hausdorff.compute", usage = "hausdorff.compute(a, b [, opts]) -> r",
     text = [[The same function as hausdorff(a, b [, opts]): the module table is callable.]]},
    {name = "r.max", usage = "r.max, r.mean, r.rms, r.p95, r.min, r.n, r.weight",
     text = [[
Symmetric statistics as defined above (on a side or region, those of that part). r.n is the number of
samples and r.weight their total weight (the area with weighted = true). r.seconds is the wall time of the
computation, index builds included.]]},
    {name = "r.forward", usage = "r.forward, r.backward -> side",
     text = [[
The one-sided results, a to b and b to a, with the same fields and methods (max, mean, rms, p95, n,
argmax, percentile, values, histogram). r.backward is nil for symmetric = false.]]},
    {name = "r.argmax", usage = "r.argmax -> {side =, a = {x, y, z}, b = {x, y, z}, distance =, vertex = | sample =, face =}",
     text = [[
Where the maximum is, on both surfaces: a and b are the two ends of the longest closest-point segment,
side says which side it belongs to, vertex (vertex sampling) or sample is its 1-based sample index on
the sampled mesh, face the 1-based face of the other mesh that holds its closest point (the vertex in
vertex mode). Region results give only the points.]]},
    {name = "r.regions", usage = "r.regions[label | name] -> result; r.total",
     text = [[
With the regions option: one result per label (with its forward and backward sides), keyed by the
label, or by its name when the regions come from a label set that names it (r.regions.head), and with
the fields label and name (nil without one); with weights, the weighted total r.total.]]},
    {name = "r:percentile", usage = "r:percentile(q) -> d",
     text = [[The q-th percentile (0 <= q <= 100) of the distances, as defined above. r.p95 is r:percentile(95).]]},
    {name = "r:values", usage = "r:values(\"forward\"|\"backward\") -> {d1, d2, ...}",
     text = [[
The distance of every sample point (signed with signed = true), in the vertex order of the sampled
mesh for vertex sampling: r:values("forward") has one value per vertex of a, ready for
a:set_field("deviation", r:values("forward")) and a PLY or VTP colour map. On a side, the argument may be
omitted.]]},
    {name = "r:histogram", usage = "r:histogram(bins [, lo = 0, hi = max]) -> counts, edges",
     text = [[
Counts of the distances in bins equal bins over [lo, hi] (a value equal to hi falls in the last bin;
values outside are not counted), as sums of the sample weights; edges has bins + 1 bounds.]]},
  },
}
