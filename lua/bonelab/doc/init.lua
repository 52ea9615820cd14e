-- doc: the documents of bonelab, in the order of the man page. Each name is a file lua/bonelab/doc/<name>.lua
-- (see program.lua for the shape of one); a name whose file does not exist yet is skipped.
return {"program", "mesh", "hausdorff", "synth", "align", "measure", "lattice", "regression", "model",
        "experiment"}
