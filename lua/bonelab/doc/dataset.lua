-- Documentation of the dataset module: the source of help(dataset) and of the man page's DATASET section.
return {
  name = "dataset",
  summary = "lists of bone samples: synthetic populations and folders of scans",
  text = [[
A dataset is a list of samples: #ds, and for each ds[i].name, ds[i].mesh (the scan-like mesh),
ds[i].clean (the noise-free mesh in the canonical frame, when known), ds[i].pose (the 4x4 that maps
clean to mesh, when known) and ds[i].params (a table by parameter name; empty when unknown). A human
femur's sample also has ds[i].landmarks ({name = vertex index} of ds[i].clean, see measure.femur) and
ds[i].labels (the region of each vertex of ds[i].clean, its label set "regions", see synth.femur).

On disk a dataset is a folder: NAME.stl for each mesh, clean/NAME.stl, params.csv (first column the name,
then one column per parameter) and manifest.csv (name, file, clean file, the pose as 16 numbers); a clean
mesh with label sets is clean/NAME.ply instead, an int vertex property per set (the regions of a femur,
read back as ds[i].labels); with landmarks, landmarks.csv (name, landmark, vertex of the clean mesh, its
x, y, z there). Any folder
of scans (.stl, .ply, .obj, .off) with an optional params.csv loads as a dataset too: that is how real data
comes in. In params.csv the first column may give the file name with or without its extension, and an empty
cell is an unknown value.]],
  entries = {
    {name = "dataset.new", usage = "dataset.new(samples) -> ds",
     text = [[
A dataset of a list of {name =, mesh =, clean =, pose =, params =} tables. Raises on a sample that is not
a table, has no name or whose mesh (or clean mesh) is not a mesh.]]},
    {name = "dataset.invalid", usage = "dataset.invalid(ds) -> nil | why",
     text = [[
nil when ds is a list of samples (a dataset or a plain list of {name =, mesh =, ...}), else what is wrong
("sample 2: mesh expected, got number"). The functions that take a dataset (measure.params,
align.dataset, model.train, experiment.new) raise with this message.]]},
    {name = "dataset.data_option_problem", usage = "dataset.data_option_problem(ds) -> nil | why",
     text = [[
nil when ds can be the data option of model.train or experiment.new (a dataset with at least one valid
sample), else the message they raise with ("option 'data': a dataset with samples expected").]]},
    {name = "dataset.load", usage = "dataset.load(dir [, {units =, repair =, quiet =}]) -> ds | nil, message",
     text = [[
Reads a folder written by ds:save, or any folder of scans with an optional params.csv, in file-name order.
units goes to mesh.load ("mm", "cm", "m"). Fails, returning nil and a message, on a missing, unreadable or
empty folder, a path that is not a folder ("cannot load dataset 'dir': not a folder"), a mesh that does not
load, a params.csv cell that is not a number, or a landmarks.csv row without a landmark name or vertex
number. Raises, before reading any file, on options that mesh.load refuses.

What loads but is likely wrong is listed in ds.warnings, and written to stderr ("dataset.load: warning:
...") unless quiet = true:
  a scan whose largest extent is below 5 mm or above 2000 mm, implausible for a bone in millimetres, with
    the likely unit ("sample 'FemurL' is 0.424 mm across, ...: the scans are likely in metres: load them
    with {units = "m"}");
  an inside-out scan (closed and oriented, its normals pointing in, as every left bone of the VHP set),
    which lattice.new refuses: repair = true turns it (m:repair()) and says so;
  a row of params.csv that names no scan ("DIR/params.csv:3: row 'c' names no scan of the folder");
  samples of several kinds of bone by their names (ds:kinds()): a model is of one kind, and ICP does not
    align one kind onto another.]]},
    {name = "ds:kinds", usage = "ds:kinds() -> groups, text",
     text = [[
The samples grouped by the kind of bone their names say (femur, tibia, fibula, metatarsal, humerus, ...:
FemurL, FifthMetatarsalR, 2008_tibia_r), sorted by kind: groups[k] = {kind =, samples = {indices},
names = {...}}; names that say none are of kind "unknown". text lists them for a message: "femur (FemurL,
FemurR), metatarsal (10)".]]},
    {name = "ds:save", usage = "ds:save(dir) -> true | nil, message",
     text = [[Writes the meshes as binary STL (single precision; clean meshes with label sets as binary PLY),
params.csv and manifest.csv (and landmarks.csv when samples have landmarks) into dir (created).
Each file is written atomically, the meshes first and the two tables last, so a save that fails half-way
(a full disk) returns nil and a message naming the file, and leaves the tables of the folder as they were.]]},
    {name = "ds:column", usage = "ds:column(name) -> values",
     text = [[The values of one parameter in sample order (nil where unknown).]]},
  },
}
