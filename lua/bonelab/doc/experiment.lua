-- Documentation of the experiment module: the source of help(experiment) and of the man page's EXPERIMENT section.
return {
  name = "experiment",
  summary = "grids of parametric bone models, run on worker processes, as the first paper's tables and figures",
  text = [[
An experiment is a grid of parametric bone models (model.train) over control-vertex counts, parameter sets
and training samples, each evaluated on every sample of a dataset, as in Section 4 of the first paper: its
Tables 1-3 (ex:table), Figures 6 and 7 (ex:plot) and the deviation maps of Figures 4 and 8
(ex:deviation_map). scripts/paper1/chicken.lua, pig.lua and scans.lua reproduce them.

    local ds = synth.population("chicken-metatarsus", {n = 13, seed = 1})
    local ex = experiment.new{data = ds, template = 7, evaluate = {"all", "loo"},
                              models = {{vertices = 17, params = "3", samples = 8},
                                        {vertices = 17, params = "5a", samples = 13}}}
    assert(ex:run{jobs = 2})
    print(ex:table{metric = "max"})

Evaluation. "all" (the paper's) predicts every sample from its parameters with the model trained on the
model's training samples; training samples are marked in the tables (green in the paper) and the template
too (yellow). "loo" (leave-one-out, which the paper does not report and a reader needs) predicts each
training sample with the model trained on the other training samples; the other samples as "all" does. A
prediction is compared with the sample's (aligned) mesh by hausdorff(predicted, actual, distance): max,
p95, mean and rms of the symmetric deviation.

Cells and the results folder. The grid is cut into cells, pure functions of their inputs: a control mesh per
control-vertex count ("lattices"), a fit per count and training sample ("fits", shared by every model of that
count: a grid of 13 models costs 3 lattices and 39 fits), and a deviation per model, sample and evaluation
("evaluate"). A cell's result is a file in DIR/cells/ named by the SHA-256 of its inputs: the contents of the
template and sample meshes, the parameters, the options, experiment.VERSION. Files are written to a temporary
name, fsync'ed and renamed, so after a kill or a power loss a result is complete or absent. A run computes
only the cells without a result: an interrupted run resumes where it stopped, a finished one costs the
reading of its files, and a changed input (another sample, other fit options) gets new keys. The fits also go
into model.lua's cache in DIR/cache/, which ex:model and model.train{cache = DIR .. "/cache"} reuse. DIR also
holds the aligned meshes (meshes/KEY.blm, exact doubles, KEY the SHA-256 of the mesh's content) and the task
file the workers read; delete DIR to start afresh. Every file is checked when it is read: a result, cache
entry or task file against its key and checksum, a mesh against the key of its name; one that does not
match is named on stderr and made again, so a rerun also heals a damaged folder.

Workers. The cells run through the cells module (help(cells)): ex:run{jobs = J} starts J processes of the
bonelab program itself (bonelab -e), which claim cells one at a time (an exclusive create of a claim file),
shared by every run on the folder, so a cell is computed once however the workers and runs race; each gets
cores/J OpenMP threads. The results folder may be shared: on a cluster, the same cells map onto a Slurm job
array whose tasks run experiment.worker on a shared folder. Ctrl-C or SIGTERM stops the workers and the run
(a kill -9 of the run ends its workers too); running the script again resumes it.

Parameters. A model's params is the name of one of experiment.sets (the paper's "1", "3", "4a", "4b", "5a",
"5b"), of a set given with experiment.new{sets = {...}}, or a list of parameter names. The values are the
dataset's own (ds[i].params, e.g. a synthetic population's ground truth or params.csv) when every sample has
them, else measured on the aligned meshes (measure.rows, as model.train reads them); measure = "given" or
"measured" forces either.]],
  entries = {
    {name = "experiment.new", usage = "experiment.new{data =, template =, models = {...} [, evaluate =, metrics =, dir =, sets =, align =, measure =, fit =, fit_check =, distance =, beta =, name =, quiet =]} -> ex",
     text = [[
An experiment (nothing is computed yet). data: a dataset; template: the index of the template sample
(default 1); models: a list of {vertices = N, params = set name or list of names, samples = n (the first n,
as the paper does; default all) or a list of indices, regression = "linear" or regression options, name =
the column label (default its number)}. evaluate: "all" (default), "loo" or {"all", "loo"}. metrics: the
metrics of ex:table's grouped layout (default {"max", "p95", "mean"}). dir: the results folder (default
$BONELAB_RESULTS/NAME or results/NAME, NAME from the samples' names). align: nil aligns the samples
(align.dataset onto the template) unless every sample has an identity pose (a synthetic population in its
canonical frame); true, false or align options force it. measure: "auto", "given" or "measured". fit: the
options of lat:fit; fit_check: the guard of the fits, as model.train's ("auto", "descent" or "start");
distance: the options of hausdorff; beta: the lattice's range (2). quiet = true: no progress and no
warnings on stderr. Raises on misuse, naming the model and the option: an unknown set, too few training samples for
the parameters (at least parameters + 1), an index that is not a sample.]]},
    {name = "experiment.sets", usage = "experiment.sets[name] -> {parameter names}",
     text = [[
The first paper's parameter sets: "1" = length; "3" = length, head_width, tail_width; "4a" = 3 + body_angle;
"4b" = 3 + twist_angle; "5a" = 3 + head_angle, tail_angle; "5b" = 3 + head_height, tail_height. Adding a set
here makes it known to every later experiment.new.]]},
    {name = "ex:run", usage = "ex:run([{jobs = 2}]) -> ex | nil, message",
     text = [[
Aligns and measures the samples, writes them to the results folder, computes the cells that have no result
(phase by phase: lattices, fits, evaluations) on jobs worker processes (jobs = 0: in this process), and
reads every result. The alignment is kept by content in DIR/cache, as the fits are: a second run on the
same data aligns nothing. Progress of every step (aligning, lattices, fits, evaluate) goes to stderr: on a
terminal one line updated in place (done of the step's total, elapsed, remaining), otherwise a plain line
every 5 seconds and one when the step is done. Ctrl-C ends the run with "interrupted: STEP: N of M cells
done and kept; run again to resume", an error object that the program prints without a traceback (its
__tostring is the message); running again resumes. ex.stats then says {cells,
cached, computed, time}; ex.results.fits[N][i] the deviation of sample i's fit with N control vertices
{max, p95, mean, time, warning}, and ex.results.warnings the guard's warnings about the fits ({vertices,
sample, message}, also written to stderr unless quiet). Returns nil and a message when the results folder
cannot be made or written. A
worker that stops (killed, or out of memory) leaves its cells undone: the run raises "N of M cells were not
computed (a worker stopped); run again to resume" with the end of the worker's log; what the workers
finished is kept.]]},
    {name = "ex:save_samples", usage = "ex:save_samples() -> files | nil, message",
     text = [[
Writes the samples as the experiment uses them beside its cache: each aligned mesh as DIR/aligned/NAME.ply
by sample name (MeshLab and ParaView open it), and their parameters, given or measured, as DIR/params.csv
(a name column, then one per parameter the models use: the format dataset.load reads). files lists them,
params.csv last.]]},
    {name = "ex:result", usage = "ex:result(model, sample [, evaluate]) -> {max =, p95 =, mean =, rms =} | {error =}",
     text = [[The deviation of one cell (mm). A model that cannot be trained (a singular design) gives {error = message}.]]},
    {name = "ex:table", usage = "ex:table{metric = \"max\" | metrics = {...} [, evaluate =, models =, title =, digits = 2, fits = false]} -> tbl",
     text = [[
The results as a table. With one metric, Table 1's layout: a column per model under the header rows
"# control facets", "# control vertices", "set of parameter", "no. of sample"; a row per bone; an "Average"
row (the mean over every bone). With metrics = {"max", "p95", "mean"}, Table 3's grouped layout: a group of
columns per model and a "Deviation" row naming the metric of each column. Training samples and the template
are marked: in Markdown "(s)" and "(t)" with a legend, in LaTeX \cellcolor (green, yellow; needs
\usepackage[table]{xcolor}), in HTML background colours; CSV has the numbers only. evaluate: "all" or "loo"
(default the experiment's first); models: the columns, as indices (default all). fits = true: the same
layout with each sample's fit error at each model's number of control vertices (the deviation of the
template fitted to the sample: the floor a prediction can reach; "-" where no model of that size fits the
sample). Under the table, Markdown, LaTeX and HTML list the guard's warnings about the fits its models use
("warning: the fit of sample '...' ...").]]},
    {name = "tbl.markdown", usage = "tbl:markdown(), tbl:csv(), tbl:latex(), tbl:html() -> text; tbl:format(name) -> text",
     text = [[The table in one format; tostring(tbl) and print(tbl) give Markdown.]]},
    {name = "tbl.save", usage = "tbl:save(path) -> true | nil, message",
     text = [[Writes the table atomically in the format of the extension: .md or .txt (Markdown), .csv, .tex, .html.]]},
    {name = "tbl.value", usage = "tbl:value(bone | \"average\", column) -> number | nil",
     text = [[The number in a cell (a column is a model, or one metric of a model in a grouped table).]]},
    {name = "ex:plot", usage = "ex:plot{path = [, metric = \"p95\", models =, evaluate =, title =, labels =, ylabel =, formats = {\"png\", \"svg\"}, width = 900, height = 560]} -> files | nil, message",
     text = [[
Figures 6 and 7: the metric per bone, one series per model, drawn by gnuplot (pngcairo, else png; svg) into
PATH.png and PATH.svg, with the data (PATH.dat: a row per bone, a column per model) and the script (PATH.gp)
kept beside them, so that `gnuplot NAME.gp` in that folder redraws a restyled figure. A series is labelled
by what sets its model apart from the others of the figure (its control vertices, parameter set or number
of samples) unless labels gives them. Returns nil and gnuplot's message when gnuplot fails or is missing.
gnuplot draws into hidden temporary files beside PATH, renamed over the figures only when it succeeds, so
a failed redraw leaves the old figures as they were.]]},
    {name = "ex:deviation_map", usage = "ex:deviation_map{model =, bone =, path = [, evaluate =, range = {min, max}, title =, width =, height =]} -> files, h | nil, message",
     text = [[
Figures 4 and 8: the bone predicted by a model (trained as the evaluation says), coloured by its signed
deviation from the actual bone (hausdorff with signed = true: positive outside the actual bone, per vertex
of the prediction), as PATH.png (front and back views with a colour bar, rendered by the program: see
experiment.render.png), PATH.ply (vertex colours, for MeshLab) and PATH.vtp (the field "deviation", for
ParaView). The colour range is symmetric about 0 by default. Also returns the hausdorff result.]]},
    {name = "ex:model", usage = "ex:model(j [, left_out]) -> mdl | nil, message",
     text = [[
The trained model of column j (without sample left_out), from the results folder's fit cache; nil and a
message when the results folder cannot be made or written.]]},
    {name = "ex:sample", usage = "ex:sample(i) -> mesh, params, name | nil, message",
     text = [[
Sample i as the experiment uses it: aligned, with the parameter values of its models (nil and a message
when the results folder cannot be made or written).]]},
    {name = "ex:close", usage = "ex:close()",
     text = [[Stops the workers of a run that did not finish (an error or Ctrl-C in ex:run stops them already): cells.stop.]]},
    {name = "experiment.worker", usage = "experiment.worker(phase_file)",
     text = [[
The body of a worker process, cells.worker: computes the unclaimed cells without a result of a phase file
written by ex:run. BONELAB_EXPERIMENT_STOP = k in its environment makes it exit after k cells (for tests of
interrupted runs).]]},
    {name = "experiment.cores", usage = "experiment.cores() -> n", text = [[The number of online processors (cells.cores).]]},
    {name = "experiment.to_text", usage = "experiment.to_text(v) -> text",
     text = [[A Lua table constructor of v (numbers to 17 digits: exact), the form of the result files.]]},
    {name = "experiment.render.png", usage = "experiment.render.png(m, path [, {values = | field =, range = {min, max}, map = \"diverging\", width = 1200, height = 800, title =, unit = \"mm\", views =, colorbar = true, labels =}]) -> true | nil, message",
     text = [[
A software rendering of mesh m (also require "bonelab.render"): orthographic views with a z-buffer, Lambert
shading with a light at the camera, 2x2 supersampling, coloured per vertex by values (a table of #m numbers)
or by a field of m through the colour map (diverging: blue, grey at 0, red; sequential), with a colour bar
whose ticks are labelled by a built-in bitmap font; written as an 8-bit RGB PNG. No display is needed. The
default views are the front (seen from +y, the head to the right) and the back (from -y) of a long bone in
synth's canonical frame; views = {{right = {x, y, z}, up = {x, y, z}, label = "..."}, ...} gives up to 4
others (right and up perpendicular). The views are stacked when the bone is wider than tall, side by side
otherwise, all at one scale. Without values the mesh is drawn bone-white without a colour bar. labels =
"name" colours the regions of a label set of m instead (seg:render does this), each pixel the region of
its triangle's nearest corner, in colour-blind-safe colours (Okabe and Ito), with a legend of the set's
names in place of the colour bar. Raises on
misuse; returns nil and "cannot write 'path': why" when the file cannot be written. The file is written
to a temporary name beside path, synced and renamed, so a failure never leaves a partial image and an
existing one stays as it was.]]},
    {name = "experiment.render.ticks", usage = "experiment.render.ticks(lo, hi) -> {t1, ...}, decimals",
     text = [[The colour bar's ticks over [lo, hi]: multiples of 1, 2, 2.5 or 5 times a power of ten, at most 8.]]},
  },
}
