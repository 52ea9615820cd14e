-- Documentation of the cells module: the source of help(cells) and of the man page's CELLS section.
return {
  name = "cells",
  summary = "a runner of cached cells: pure functions computed once, on worker processes or in-process",
  text = [[
A cell is a pure function of its inputs, named by a key: {key = "...", kind = "fit", ...} with whatever else
its computation needs. The key names the inputs (the SHA-256 of their contents, made by the caller), so
that two cells with the same key are the same cell. cells.run computes, phase by phase, the cells that
have no result in the results folder, and stores each result as DIR/cells/KK/KEY.lua (KK the key's first
two characters), written to a temporary name, fsync'ed and renamed: after a kill or a power loss a result
is complete or absent. A result holds its key and ends in a line "-- sha256 <hex>" of the bytes before
it; one that cannot be read, or whose checksum or key does not match (a full disk, an edit, another
cell's file copied over it), is named on stderr ("bonelab: 'FILE' does not match its checksum (changed
or damaged): computing it again"), removed and computed again, and so is the task file. So an interrupted
or damaged run resumes where it stopped, a finished one costs the reading of its files, and a changed
input gets a new key. The experiment's grid runs through it, and so will the
second paper's pipeline.

    local stats = assert(cells.run{dir = "results/mine", compute = "mycells.lua", task = {scale = 2},
                                   phases = {{label = "squares", cells = {{key = "k1", kind = "sq", x = 3}}}}})
    print(cells.read("results/mine", "k1"))

with mycells.lua returning {setup = function(task) return function(cell) return cell.x ^ 2 * task.scale
end end}.

The cell function. compute names a module (for require) or a file ending in .lua (for dofile, relative
to the working directory) whose value has a function setup(task); setup returns the cell function, f(cell)
-> value (a function or a callable object that keeps what its cells share: loaded meshes, caches), or nil
and a message. Every process calls setup once for its task (cells.computer). The value is numbers,
strings, booleans and tables of them; f returns nil and a message for a failure of the outside world (a
file it needs is missing) and raises on anything else.

Workers. With jobs = J > 0, the pending cells of a phase are written to a phase file and J workers are
started, each running cells.worker on it; a worker claims a cell by an exclusive create of
DIR/claims/KEY.0 holding its pid and host (written whole or not at all), shared by every run on the
folder, so a cell is computed once however many workers and runs race; a worker then waits for the cells
that others compute, and claims KEY.1 (and so on) of a cell whose owner on this machine has died. When the
run ends the claims of the cells done are removed, and so are the phase files, logs and half-made claims
that runs of this machine that have ended (killed, interrupted) left. Each worker gets cores/J
OpenMP threads (OMP_NUM_THREADS, OMP_WAIT_POLICY=passive). The runner polls the results folder: progress
goes to stderr, on a terminal one line updated in place (cells done of the phase's total, elapsed,
remaining), otherwise a plain line every 5 seconds (quiet = true: none). jobs = 0 computes the cells in
this process, in order. The workers' output goes to DIR/logs/worker-RUN-K.log, removed when the phase is
complete.

Backends. The workers are started by a backend, cells.backends[name]; the one backend now is "local":
processes of this program on this machine, started without a shell (posix_spawn), their standard input
/dev/null, each with a report pipe (its descriptor 3) on which a failing worker writes its reason, and
each asking to get SIGTERM when the run that started it ends (PR_SET_PDEATHSIG), so a kill -9 of the run
leaves no worker behind. A backend only starts, counts and stops workers (backend.start, backend.running,
backend.stop, and optionally backend.reasons);
the workers and the runner talk through the results folder alone (the phase and task files, the claims,
the atomic results), so a backend whose workers run elsewhere over a shared folder, such as a Slurm job
array whose tasks run cells.worker, needs nothing more.

Failures. A folder or file that cannot be made or written returns nil and a message. A worker that stops
(killed, out of memory, or its cell function raised) leaves its cells undone: the run raises "LABEL: N of M
cells were not computed (a worker stopped); run again to resume" with a line "worker K: reason" from each
worker that failed (through its report pipe, so it arrives when the logs are on a full disk) and the end
of the workers' logs; what the workers finished is kept. Ctrl-C or SIGTERM stops the workers and raises
"interrupted: LABEL: N of M cells done and kept; run again to resume". With jobs = 0 an error of the cell function is raised as it is.]],
  entries = {
    {name = "cells.run", usage = "cells.run{dir =, compute =, phases = {{label =, cells = {...}}, ...} [, task = {}, jobs = 2, backend = \"local\", quiet =]} -> stats | nil, message",
     text = [[
Computes, phase by phase (in the order of the list), every cell of phases that has no result in dir.
A cell is a table with a key (two or more letters, digits, '_' or '-') and a kind (a string); a key that
appears twice is one cell. task: a table of values that every process's setup(task) gets, written once
to DIR/task-HASH.lua for the workers. stats: {cells, cached, computed, time} (cells with a result before
the run, cells computed by it, seconds). Raises on misuse (a missing option, a cell without a key), on a
stopped worker and on Ctrl-C, as above; returns nil and a message when dir cannot be made or written, or
when a cell function returns one (with jobs = 0).]]},
    {name = "cells.read", usage = "cells.read(dir, key) -> value | nil [, problem]",
     text = [[
The result of a cell; nil when it has none, and with it what is wrong when its file is there but cannot
be read or does not match its checksum or key.]]},
    {name = "cells.path", usage = "cells.path(dir, key) -> path",
     text = [[The file of a cell's result: DIR/cells/KK/KEY.lua.]]},
    {name = "cells.computer", usage = "cells.computer(compute, task) -> f | nil, message",
     text = [[
The cell function of compute for task in this process: setup(task) on the first call, the same function
afterwards while it is in use (a caller that keeps it, as an experiment keeps its own for ex:model, shares
it with the runs of this process).]]},
    {name = "cells.worker", usage = "cells.worker(phase_file)",
     text = [[
The body of a worker process (bonelab -e "require('bonelab.cells').worker(FILE)"): computes the unclaimed
cells without a result of a phase file written by cells.run, and raises (into its log) on any failure.
BONELAB_EXPERIMENT_STOP = k in its environment makes it exit after k cells (for tests of interrupted runs).]]},
    {name = "cells.stop", usage = "cells.stop()",
     text = [[Ends the workers of this process's runs that still run (a run that raises ends its own).]]},
    {name = "cells.cores", usage = "cells.cores() -> n", text = [[The number of online processors.]]},
    {name = "cells.backends.local.start", usage = "backend.start(run) -> handle | nil, message",
     text = [[
Starts run.workers workers, each running cells.worker(run.phase_file) with run.threads OpenMP threads and
its output and errors going to run.logs[k]; run.dir is the results folder, which every worker must see.
The local backend's workers are processes of this program (its own executable, bonelab -e).]]},
    {name = "cells.backends.local.running", usage = "backend.running(handle) -> n",
     text = [[The number of the handle's workers that have not ended (the local backend reaps those that have).]]},
    {name = "cells.backends.local.stop", usage = "backend.stop(handle)",
     text = [[
Ends the handle's workers that still run (SIGTERM; SIGKILL for one that has not ended 5 s later), and
returns once none does.]]},
    {name = "cells.backends.local.reasons", usage = "backend.reasons(handle) -> {\"worker K: reason\", ...}",
     text = [[
What the handle's workers that failed said on their report pipes, or how they ended ("ended by signal 9",
"exited with status 3"). Optional in a backend.]]},
  },
}
