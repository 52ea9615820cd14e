-- Documentation of the align module: the source of help(align) and of the man page's ALIGN section.
return {
  name = "align",
  summary = "a common frame for bone samples: principal axes, ICP, datasets",
  text = [[
Samples must share a frame before they can be compared, fitted or measured. align.pca puts one bone in its
principal-axes frame; align.icp aligns one bone onto another; align.dataset does the first paper's step for
a whole dataset: the reference into its principal-axes frame (or a bone you give, in its own frame), every
other sample onto it, mirrored when it is the other side's bone. A transform is a 4x4 matrix as 4 rows of
4 numbers, p' = M [p; 1], the shape m:transform(M) takes.

Moments are those of the surface (exact triangle integrals), so a frame does not depend on how densely a
scan is sampled. The sign rules, in the words of the code (src/core/align_pca.h):
  z  the eigenvector of the largest variance, signed by one of two rules (option proximal):
     "moment" (default): the third moment of the surface along z is positive. That puts the proximal end
       up on every synthetic pig femur and on all 21 real human femurs of ../shared/data, but not on the
       tibiae, and on only about half of the synthetic chicken metatarsi, which are nearly symmetric end to
       end (third moments within 0.03 of zero, in units of the variance to the power 1.5).
     "plateau": the end with more surface within 2% of the length from its extreme goes up: an articular
       plateau against rounded condyles or trochleae. Right on every synthetic metatarsus (that end has about
       twice the other's surface), the real tibiae (4.7 times) and fibulae (1.35), wrong on femurs (0.2 to
       0.9 times: the femoral head is rounded). Under 1.1 times it does not decide.
     Choose the rule of your bone, or give align.dataset a reference in the canonical frame.
  x  the eigenvector of the middle variance, signed so that the third moment along x of the proximal region
     (the top quarter of the extent along z) is negative: the femoral head, on its neck, goes to -x
     (medial for a right femur), as in synth.long_bone.
  y  z cross x (right-handed): anterior for a right bone, posterior for its mirror image.
A rule that does not decide (a third moment below 1e-3 of the variance to the power 1.5, a plateau ratio
under 1.1) leaves the sign that is closest to the mesh's own axis, and the frame reports it as ambiguous.
ICP tries the flips anyway.]],
  entries = {
    {name = "align.pca", usage = "align.pca(m [, {proximal = \"moment\" | \"plateau\"}]) -> M, frame",
     text = [[
The transform of m into its principal-axes frame: the centroid of the surface to the origin, the axes of
the largest, middle and smallest variance onto z, x and y, with the signs above; det M = 1. frame holds
centroid, x, y, z (unit axes in m's coordinates), variance ({x, y, z}, mm^2), ambiguous ({x =, z =}) and,
with proximal = "plateau", plateau (the larger end's plateau surface over the other's).
Raises on a mesh without area and on a shape whose axes are not defined (two equal variances: a sphere).]]},
    {name = "align.icp",
     usage = "align.icp(moving, fixed [, {scale = false, mirror = false, trim = 0.1, iterations = 100, samples = 3000, tolerance = 1e-7, margin = 0.1, flips = true, proximal = nil, init = M}]) -> M, rms, iterations, info",
     text = [[
Aligns moving onto fixed: M maps moving's coordinates onto fixed's. Point-to-plane ICP: 3000 area-uniform
samples of moving (a fixed seed: the same meshes give the same answer), their exact closest points on fixed
(Embree), the worst trim fraction dropped every iteration (surface that the other mesh lacks), and the
rigid step (with a uniform scale when scale) solved by Ceres with a Huber loss of 1.5 times the median
distance. Starts: the principal-axes frames of both meshes under the 4 flips (identity, half turns about x,
y, z) unless flips = false, and with mirror also under the 4 reflections; each start runs a coarse ICP on
600 points, the best one is refined until a step turns less than tolerance radians and moves less than
tolerance times the size of fixed, or for iterations steps. A reflection wins only when its coarse RMS is
below (1 - margin) times the best proper one. proximal = "moment" or "plateau" takes both frames by that
rule of align.pca and trusts their proximal ends: only the starts that keep them together are tried (the
identity and the half turn about z, and their reflections in x and y). init replaces the starts by one
transform.
rms is the RMS distance of the kept correspondences at the end (mm); iterations counts the coarse and
refining steps of the kept start; info has rms_all (every sample point), scale, mirrored (det M < 0),
start (1-4 proper, 5-8 reflected) and start_rms (the coarse RMS of each start tried; inf for one that
diverged). Raises on a mesh without area, an unknown or out-of-range option, and when the iteration
diverges: when the kept correspondences end up more than 10 times the sizes of the two meshes away, the
transform is not finite or the scale changes tenfold, which a moving mesh that does not pin its position
(flat, thin, a few triangles) brings about; a start that diverges is dropped, and the error comes when
every start or the refinement does ("align.icp: icp diverges: the RMS distance of its kept correspondences
grew from 0.106 to 2.14e+03 mm, ...").]]},
    {name = "align.dataset",
     usage = "align.dataset(ds [, {reference = 1 | mesh, proximal = \"moment\" | \"plateau\", mirror = \"auto\" | false, cache =, quiet =, ...icp options}]) -> aligned, report",
     text = [[
Aligns every sample of ds. With reference = i (default 1), sample i goes into its principal-axes frame (by
the rule proximal of align.pca, which align.icp then also uses) and every other sample is aligned onto it
there; with reference = a mesh, every sample is aligned onto that mesh in its own frame (a synthetic bone of
the style, to land in the canonical frame that measure.long_bone expects). For the synthetic metatarsi give
proximal = "plateau" (see align.pca), or their proximal ends may come out down. mirror = "auto" (default)
also tries reflections, so that a left bone is mirrored onto a right reference; false never mirrors. Other
options go to align.icp. aligned is a new dataset whose samples are copies of ds's with mesh replaced by the
aligned copy, pose (when ds has one) by M pose, and an alignment field; report[i] = {transform = M, rms =,
iterations =, mirrored =}. ds is not changed. A sample that
cannot be aligned raises "cannot align sample 'name': why". cache (a model.cache, or any object with
get(key) and put(key, value)): each sample's transform is kept in it by content (the sample's mesh, the
reference in its frame, the ICP options), so aligning the same data again is a look-up, and Ctrl-C raises
"interrupted: aligning: N of M samples done and kept; run again to resume". Progress ("aligning N of M
samples", elapsed, remaining) goes to stderr as ex:run's does; quiet = true: none.]]},
    {name = "align.compose", usage = "align.compose(A, B) -> A B",
     text = [[The product of two 4x4 matrices (4 rows of 4): the transform that applies B, then A.]]},
  },
}
