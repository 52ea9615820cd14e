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
  },
}
