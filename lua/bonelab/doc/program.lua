-- doc/program: the bonelab program itself: the first part of the man page, and help("program").
--
-- A document of lua/bonelab/doc/ is a table:
--   name     the module it documents ("mesh"), or "program"
--   summary  one line, for help() and for the man page
--   text     paragraphs, separated by blank lines; a paragraph indented further than the text around it
--            is shown as it is (code)
--   entries  {name = "mesh.load" or "m:area" (a method), usage = "...", text = [[...]]}, one per function
-- help(f) finds the entry of a function f by its name: "mesh.load" is a path from require "bonelab", and a
-- method "m:area" is looked up in the module table, then in the __index table of the metatable named
-- "bonelab.mesh". Entries for data fields ("r.max") are fine: help("r.max") finds them by name.
-- tests/program/doc_coverage.lua checks that every function of every module has an entry.
-- This one also has the program's own sections: before the modules in the man page, and after them.
return {
  name = "program",
  summary = "the program: options, the REPL, errors, environment",
  whatis = "a Lua laboratory for parametric bone models",
  synopsis = "bonelab [options] [script [args]]",
  text = [[
bonelab runs Lua 5.4 scripts, or a REPL, in a Lua state that also holds bonelab's modules: triangle meshes,
surface deviation, synthetic bone populations, alignment, measurements, free-form deformation lattices,
regression and parametric bone models. The modules are globals (mesh, hausdorff, ...), and require "bonelab"
returns them all in one table, so a script can also say local bonelab = require "bonelab".

The command line is that of lua(1). A script runs with the global arg: arg[0] is the script, arg[1], arg[2],
... its arguments, and the negative indices hold the program and the options before the script. The
script's "..." is arg[1] to arg[#arg] as they are when the script starts, so that -e and BONELAB_INIT may
change them (bonelab -e "arg[1] = 100" script.lua); a global arg that is no longer a table is an error.
Options run in the order they are given, then the script, then the
REPL if -i asks for it. Without a script, -e or -v, bonelab starts the REPL when its input is a terminal,
and otherwise runs the whole of its standard input as one script, with no prompt.

The Lua library of bonelab (lua/bonelab/) is compiled into the program, so require "bonelab" works from any
working directory.]],

  options = {
    {term = "-e stat", brief = "run the Lua statement stat",
     text = [[Runs the Lua chunk stat. It may be given more than once.]]},
    {term = "-l mod", brief = "require mod and set the global mod to it",
     text = [[Calls require("mod") and sets the global mod to its result.]]},
    {term = "-l g=mod", brief = "require mod and set the global g to it",
     text = [[Calls require("mod") and sets the global g to its result, as in -l m=bonelab.mesh.]]},
    {term = "-i", brief = "enter the REPL after running the script",
     text = [[Enters the REPL after the other options and the script have run (and prints the version).]]},
    {term = "-v", brief = "print the version",
     text = [[Prints the version, as "bonelab 0.1.0 (Lua 5.4)".]]},
    {term = "-E", brief = "ignore environment variables",
     text = [[Ignores BONELAB_INIT, LUA_PATH and LUA_CPATH (and their versions, BONELAB_INIT_5_4, ...).]]},
    {term = "-W", brief = "turn warnings on",
     text = [[Turns Lua's warnings (warn) on.]]},
    {term = "-h, --help", brief = "print this help",
     text = [[Prints the options and exits.]]},
    {term = "--", brief = "stop handling options",
     text = [[Ends the options: the next argument is the script, even when it starts with "-".]]},
    {term = "-", brief = "run standard input as the script",
     text = [[Runs the standard input as the script, with the arguments that follow.]]},
  },

  before = {
    {title = "THE REPL", text = [[
On a terminal, bonelab reads Lua at the prompt "> " with readline editing and history. An expression typed
alone prints its values (1 + 1 prints 2, mesh.box(1, 2, 3) prints the mesh). A chunk that is not finished
yet, such as the first line of a function, continues on the next line at the prompt ">> ". An error prints
its message and a traceback, and the session goes on. help() lists the modules, and help(x) documents a
module, a function, an object or a name:

  > help(mesh)
  > help(mesh.load)
  > m = mesh.box(1, 2, 3)
  > help(m)
  > help(m.area)
  > help("mesh.load")

A table is printed in a short form rather than as its address: the array part first, then the other keys
sorted, on one line when it fits in 80 columns and one entry a line (at most 25) otherwise. Nested tables
are written on one line, cut with "... (N items)" where they do not fit, and tables more than three levels
deep as {...}; strings are quoted, and other values, such as meshes, functions and tables with their own
__tostring, are written as <tostring>. print() still writes tables as addresses, as in Lua.

  > m:check()
  {
    boundary_edges = 0,
    boundary_loops = 0,
    closed = true,
    ...
  }
  > ds[1]
  {
    clean = <mesh: 20002 vertices, 40000 faces, 15.7 x 13.0 x 89.4 mm>,
    ...
    params = {body_angle = 2.7269055505002, ... (11 items)},
    pose = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}},
  }

The prompts are the globals _PROMPT and _PROMPT2 when they are set, as in lua(1), through tostring: a
table with a __tostring metamethod makes a prompt that changes (a counter, the current folder). A prompt
whose __tostring fails is reported, and the default is used.

When the input is not a terminal (bonelab -i < file), each prompt is still written, followed by the line
read, so that the output reads as the session would on a terminal; nothing is edited or kept in the
history.]],
     items = {
       {term = "Tab", text = [[Completes the word at the cursor: globals and keywords (mes), fields of tables
(mesh.lo), and the methods of an object (m:vo completes m:volume(), also for userdata, whose methods are
in the __index table of their metatable). For an object of one of bonelab's types, its module's
documentation says more: after m: only methods are offered, not the module's constructors and other
functions (mesh.box, mesh.load), and the fields and methods of an object that computes them on demand,
such as a hausdorff result, come from its entries (r.ma completes r.max, r:perc r:percentile(). Inside a
string it completes file names.]]},
       {term = "Ctrl-C", text = [[While a chunk runs, stops it with the error "interrupted!" and returns to the
prompt; at the prompt, clears the line or the unfinished chunk. A second Ctrl-C while a chunk is stuck in C
code ends the program.]]},
       {term = "Ctrl-D", text = [[At an empty prompt, ends the session.]]},
       {term = "Ctrl-Z", text = [[Stops bonelab as a shell job, with the terminal as it was; fg brings back the
prompt and the line being typed.]]},
       {term = "Up, Down, Ctrl-R", text = [[Walk and search the history, which is kept in the history file
(see FILES). A chunk of several lines, such as a function, is one entry: it comes back whole, and Enter
runs it again.]]},
     }},
  },

  after = {
    {title = "THE INTERPRETER", text = [[
Apart from its modules, bonelab is lua(1): it passes the test of the stand-alone interpreter in Lua 5.4's
own test suite (testes/main.lua, run as bonelab main.lua), with these differences, all on purpose:]],
     items = {
       {term = "-v", text = [[Prints "bonelab 0.1.0 (Lua 5.4)" instead of Lua's copyright line.]]},
       {term = "-h", text = [[Prints the usage and exits with status 0; lua rejects it as an unrecognized
option.]]},
       {term = "Messages", text = [[Start with "bonelab: " whatever path the program was started by, where lua
names itself by that path (its argv[0]: "/usr/bin/lua: 6"), so that a script or a test can match them.]]},
       {term = "BONELAB_INIT", text = [[bonelab reads BONELAB_INIT_5_4 and BONELAB_INIT where lua reads
LUA_INIT_5_4 and LUA_INIT, so that code meant for lua does not run in bonelab, nor the reverse. LUA_PATH and
LUA_CPATH (and LUA_PATH_5_4, LUA_CPATH_5_4) are read as lua reads them.]]},
     }},
    {title = "ERRORS", text = [[
bonelab's functions follow one convention, that of Lua's io library. A failure of the outside world, such
as a file that is missing, unreadable or malformed, returns nil and a message that names the file and the
problem, so a script can go on:

  local m, err = mesh.load("femur.stl")
  if not m then print(err) end

Misuse, such as an argument of the wrong type, a value out of range or an unknown option, raises an error
that names the function and the argument:

  bad argument #1 to 'load' (string expected, got nil)

Use assert(mesh.load(path)) to turn a failure into an error. An error that no script catches ends the
program with exit status 1, after printing, on the standard error:

  bonelab: script.lua:12: message
  stack traceback:
          ...]]},
    {title = "MEMORY", text = [[
bonelab keeps the memory it frees for its next allocations rather than returning it to the system at
once: meshes, indices and fits allocate and free blocks of megabytes in turn, and each page fresh from
the system costs a fault when first touched (about 10 us on a virtual machine). Free space at the top of
the heap goes back to the system once it exceeds 256 MB, so the resident size stays near its peak during
a session. Closest-point hierarchies of 2 MB or more are mapped directly, with transparent huge pages
asked for, and unmapped when their mesh is freed or its index is rebuilt after a change.]]},
    {title = "FILES", items = {
       {term = "~/.bonelab_history", text = [[The REPL's history, kept to its last 1000 entries: after the
line "#bonelab history 2", one entry a line, the newlines of a chunk of several lines written as \n and
backslashes as \\. A file without that first line, from an older bonelab, is read one entry a line. Each
chunk is saved when it is entered, by writing the whole file anew and renaming it over the old one, so that
the file is never left half written; it is readable by its owner only.]]},
    }},
    {title = "ENVIRONMENT", items = {
       {term = "BONELAB_INIT_5_4, BONELAB_INIT", text = [[Lua code run before the options and the script, or,
when it starts with @, the name of a file to run. BONELAB_INIT_5_4 (named for the Lua version, as lua(1)
reads LUA_INIT_5_4) is used when it is set, and BONELAB_INIT otherwise. -E ignores them.]]},
       {term = "BONELAB_HISTORY", text = [[The history file, instead of ~/.bonelab_history. When it is set
and empty, no history file is read or written.]]},
       {term = "LUA_PATH, LUA_CPATH", text = [[Where require looks for Lua and C modules after the ones built
into bonelab, as in lua(1). -E ignores them.]]},
       {term = "HOME", text = [[Where the history file is.]]},
    }},
    {title = "EXIT STATUS", text = [[
0 when the options, the script and the REPL have run without an uncaught error; 1 after an uncaught error
or a wrong command line, and when the standard output could not be written (a full disk: "bonelab: cannot
write standard output", with the reason when it is known); the status given to os.exit otherwise.]]},
    {title = "SEE ALSO", text = [[lua(1), readline(3). The papers behind bonelab's method are in papers/ of its
source tree.]]},
  },

  entries = {
    {name = "help", usage = "help([x])", summary = "this help: modules, functions, objects",
     text = [[Without an argument, lists the modules with a line about each. help(x) prints the
documentation of x: a module (help(mesh)), a function (help(mesh.load), help(m.area)), an object, whose
module is found from its type (help(m) for a mesh), or a name (help("mesh.load"), help("m:area"),
help("program")).]]},
    {name = "help.text", usage = "help.text([x]) -> string",
     text = [[The text that help(x) prints.]]},
    {name = "help.usage", usage = "help.usage(progname) -> string",
     text = [[The text that bonelab -h prints.]]},
    {name = "help.documents", usage = "help.documents() -> {doc, ...}",
     text = [[The documents of lua/bonelab/doc/ that exist, in the order of the man page. scripts/gen-man
makes the man page of them.]]},
    {name = "help.members", usage = "help.members(x) -> {methods =, functions =, fields =} or nil",
     text = [[What the documentation of x's type says its objects have, for the REPL's Tab completion: the
names of its methods (entries m:area), of its module's own functions (entries mesh.box, which are no
methods), and of its fields (entries r.max, and the r.name their usage and text mention), each as a set
{name = true}. nil when x's type has no document.]]},
    {name = "help.paragraphs", usage = "help.paragraphs(text) -> {{verbatim = boolean, lines}, ...}",
     text = [[Splits the text of a document into its paragraphs: blank lines separate them, and a paragraph
indented further than the text is verbatim (code). The common indentation is removed.]]},
  },
}
