-- Documentation of the measure module: the source of help(measure) and of the man page's MEASURE section.
return {
  name = "measure",
  summary = "long-bone parameters of meshes and datasets, measured or given",
  text = [[
measure.long_bone measures a mesh in a bone frame by exactly the definitions of the synth module's
parameters (see synth.long_bone): length, head_width, head_height, tail_width, tail_height, head_angle,
tail_angle, body_angle, twist_angle, shaft_width, shaft_height, in mm and degrees. It is the same code that
the generator uses to hit its parameters, run on a copy of the mesh smoothed by 5 passes of Taubin's
lambda|mu filter: widths and heights are extents, and scanner noise would otherwise widen every one of
them (by about 3% of an 8 mm height for 0.03 mm noise). On a clean bone the smoothing changes sizes by
under 0.5% and angles by under 0.3 degree.

The frame is the bone's own. The definitions hold in the canonical frame, which is itself a measurement
of the shape (synth.long_bone: the shaft axis c(0.75) - c(0.25) along z, the head's direction dir(H)
along x, c(0.5) on the z axis); measure.long_bone finds it from the smoothed copy, by a few rigid steps
from the frame the mesh is in, before it measures. So a turn about the long axis or a tilt of it (as an
alignment onto another bone leaves) changes no parameter, where it changed widths by 2.6% and the head and
tail angles by 2 degrees when the frame was taken as given. The mesh must still be in a bone frame: its
long axis within 20 degrees of z, the proximal end up, and its x within 45 degrees of the head's direction
(the principal-axes frame of align.pca can be 90 degrees off: its x is the direction of the middle
variance, and a nearly round end may have it either way; align onto a bone in the canonical frame,
align.dataset(ds, {reference = synth.long_bone({}, {style = ...})}), to be sure). On synthetic
populations with noise, posed and aligned so, every sample is within 0.1% (length), 0.5% (widths,
heights) and 0.5 degree (angles) of its truth.

measure.params gives the parameter table of a dataset: measured, or the user's own values (the dataset's
params.csv, as ds[i].params), or a mix: the first paper measured by hand, and both are first-class.
measure.rows chooses between them name by name, as model.train and experiment.new read a dataset.]],
  entries = {
    {name = "measure.long_bone", usage = "measure.long_bone(m [, names]) -> table by name",
     text = [[
The parameters of m (names: a list of names, or one name; default all). Raises on a mesh with fewer than
100 faces, an open mesh (sections need a closed surface), a mesh whose principal long axis is more than 20
degrees from z ("not in a bone frame", with the fix: m:transform(align.pca(m))), and unknown names.]]},
    {name = "measure.params", usage = "measure.params(ds [, names [, {given = true | {names}}]]) -> rows, names",
     text = [[
rows[i] is the table by name of sample i; names the list asked, in order (default measure.names). Names
in given are read from ds[i].params instead of measured (given = true: all of them); a given name may be
any column of params.csv, a measured one must be a long-bone parameter. Raises "cannot measure sample
'name': why", or "sample 'name' has no given value of 'p'".]]},
    {name = "measure.rows", usage = "measure.rows(ds, names [, how [, level]]) -> rows, source",
     text = [[
The parameters of every sample (rows[i] by name) as models and experiments read them: with how = "auto"
(the default) a name is given (ds[i].params) when every sample has a value of it, else measured on the
meshes (measure.params, which needs them in a bone frame: align them first); "given" or "measured" forces
either. source says which: "given", "measured" or "given and measured". Raises "unknown parameter 'p' (not
given by every sample, and not measurable; measurable: ...)", "sample 'name' has no value of parameter
'p'", "sample 'name': parameter 'p' must be a number, got string" or "... is not finite (nan)", at level
(as error's, counted from the caller: 1, the default, is the caller of measure.rows; model.train passes 2,
so that the message names the line that trained the model).]]},
    {name = "measure.check", usage = "measure.check(m) -> true | nil, why",
     text = [[Whether measure.long_bone can measure m, and if not why.]]},
    {name = "measure.names", usage = "measure.names",
     text = [[The list of the long-bone parameter names, in the generator's order.]]},
    {name = "measure.femur", usage = "measure.femur(m [, labels]) -> params, info | nil, message",
     text = [[
The second paper's morphological parameters of a human LEFT femur (mirror a right one first), measured on
the regions that labels gives its vertices (a list of #m integers: 1 head, 2 neck, 3 greater_trochanter,
4 lesser_trochanter, 5 shaft, 6 medial_condyle, 7 lateral_condyle; 0 unlabelled; or the name of a label
set of m, by default "regions", which synth.femur's meshes carry), by primitives fitted to the regions
and by feature points. Every definition is a property of the labelled surface, whatever its
pose; m must be closed (the isthmus is a section). These are the definitions that synth.femur is made to
hit, and that real femurs are measured by through a segmentation's labels:

  w_i             the area of vertex i: a third of the area of its faces; c(R) the centroid of region R's
                  vertices weighted by w_i.
  shaft axis a    the principal axis (of the largest eigenvalue of sum W_i (v_i - c)(v_i - c)^T) of the
                  diaphysis, through its weighted centroid s, directed toward the head centre: the shaft's
                  vertices weighted by w_i times a window of their height along the shaft's own principal
                  axis a0, as a fraction of the extent of all vertices along a0 (0 below 0.1, rising
                  smoothly to 1 at 0.2, 1 up to 0.7, falling to 0 at 0.8).
  head centre h   and radius r: the sphere of least sum w_i (|v_i - h| - r)^2 over the head's vertices.
  condylar axis k c(medial_condyle) - c(lateral_condyle).
  femur frame     z = a; x = the unit part of k normal to a (medial); y = z cross x (anterior for a left
                  femur); the origin on the shaft axis level with the most distal vertex.
  neck base b     the centroid of the neck's border with the shaft and the trochanters: the curve through
                  the midpoints of the edges from a neck vertex to a shaft or trochanter vertex (a segment
                  per face), weighted by length. The neck axis n = (h - b) / |h - b|.
  length          the extent of all vertices along a.
  head_diameter   2 r.
  neck_length     |h - b|.
  neck_shaft_angle  the angle between n and -a, degrees.
  anteversion     the angle about a from x to the part of n normal to a, positive toward +y (the neck
                  forward): atan2(n . y, n . x), degrees.
  offset          the distance from h to the shaft axis.
  condyle_width   the extent along x of both condyles' vertices.
  medial_condyle_ap, lateral_condyle_ap   the extent along y of each condyle's vertices.
  isthmus_diameter  the least, over the planes normal to a at heights f length, f in [0.25, 0.75], of
                  2 sqrt(A / pi), A the area the plane's section encloses: sections every 0.025 length,
                  then a golden-section search, to 1e-6 length, about the least.

Where the regions end: one anatomical definition, which synth.femur's labels and segmentation.femur both
follow (r the head radius, heights along the shaft axis, phi the angle about the subtrochanteric axis from
medial toward anterior; that axis is the line along a through the centroid of the surface from 1.6 to 1 r
below the lesser trochanter's tip, the shaft's own centre clear of the bow of its middle):

  head            the head sphere's surface within 128 degrees of its pole on the neck axis: the head-neck
                  junction is the plane normal to the neck axis 0.62 r from the centre toward the neck.
  neck            from that junction to the trochanters and the shaft.
  lesser_trochanter  phi within 31.5 degrees of -60 (posteromedial), from 0.58 r below its tip (its vertex
                  farthest from the shaft axis) to 0.39 r above it.
  greater_trochanter  phi within 77.3 degrees of 197 (lateral, 17 degrees toward posterior: it overhangs
                  the intertrochanteric crest), from 0.53 r below the lesser trochanter's tip (the level of
                  the vastus ridge) up to the neck.
  shaft           the rest between them and the condyles: the intertrochanteric surface in front of and
                  below the neck belongs to it.
  condyles        below the plane normal to a at 0.44 condyle_width + 0.53 (medial_condyle_ap +
                  lateral_condyle_ap) above the most distal point (the epiphysis and the metaphyseal flare,
                  about 1.2 condyle widths high), medial and lateral of the plane through the shaft axis
                  normal to x (the intercondylar notch).

synth.femur draws these on its layout (stations of its parts, angles about its spine): the head and the
trochanters' angles exactly, the trochanters' heights within 0.05 r, the condyles' plane within 4 mm (30
random femurs).

info holds frame (the 4x4 rigid map into the femur frame), head_centre, neck_base, shaft_centre (s),
shaft_axis (a) and condylar_axis (k), and landmarks {name = vertex index}, the paper's feature points:
centre (the vertex nearest the mean of all vertices); head_top, greater_trochanter_tip,
medial_condyle_distal, lateral_condyle_distal (the vertex of the region farthest from the centre point);
lesser_trochanter_tip (its vertex farthest from the shaft axis); medial_epicondyle, lateral_epicondyle (the
condyles' vertices of greatest and least x); and a boundary point per pair of neighbouring regions
(head_neck, neck_greater_trochanter, neck_shaft, greater_trochanter_shaft, lesser_trochanter_shaft,
shaft_medial_condyle, shaft_lateral_condyle, medial_condyle_lateral_condyle: of the first region's vertices
with a neighbour in the second, the one farthest from the centre point), left out where the mesh has no
such border. nil and a message for a mesh without the label set named, a label out of range, a missing region (head, neck, shaft or a condyle),
a neck without a border, a head too flat for a sphere or a shaft without sections; misuse (a labels list
of the wrong length, a label that is not an integer) raises.]]},
  },
}
