-- experiment_core_spec: the process and folder bindings of the cell runner (src/core/process, fs_tree):
-- spawn with an environment and a log, wait (blocking and polling), kill, remove_tree, mkdir's messages,
-- cores; their failures return nil and a message, their misuse raises.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local core = require "bonelab.experiment_core"

local root = helper.tmpdir()
local sh = {"sh", "-c"}
local function script(s) return {sh[1], sh[2], s} end

local function spawn_and_wait()
  local log = root .. "/out.log"
  local pid = assert(core.spawn("/bin/sh", script("echo \"$A $B\"; echo err >&2; exit 4"),
                                {env = {A = "one", B = 2}, log = log}))
  assert(math.type(pid) == "integer" and pid > 1)
  local how, code = core.wait(pid)
  assert(how == "exit" and code == 4, tostring(how) .. " " .. tostring(code))
  assert(helper.read(log) == "one 2\nerr\n", helper.read(log))
  -- reaped: a second wait fails, as does a wait for a process that is no child
  helper.checkfail("cannot wait for process " .. pid .. ": no child processes", core.wait(pid))
  -- without a log the child writes where this process does; "sleep" is found in PATH
  pid = assert(core.spawn("sleep", {"sleep", "30"}))
  assert(core.wait(pid, "poll") == "running" and core.kill(pid, "alive"))
  assert(core.kill(pid, "term"))
  how, code = core.wait(pid)
  assert(how == "signal" and code == 15)
end

-- issue 16: a worker whose log is on a full disk gives its reason through a pipe (its descriptor 3)
local function the_report_pipe()
  local pid, report = core.spawn("/bin/sh", script("printf 'disk full' >&3; echo lost; exit 1"),
                                 {log = "/dev/full", report = true})
  assert(pid and report, report)
  assert(core.wait(pid) == "exit")
  assert(core.read_report(report) == "disk full")
  assert(core.read_report(report) == "") -- read to its end: closed
  -- while a child runs, what it has written so far, without waiting
  pid, report = core.spawn("sleep", {"sleep", "30"}, {report = true})
  assert(core.read_report(report) == "")
  assert(core.kill(pid, "kill") and core.wait(pid) == "signal")
  assert(core.read_report(report) == "")
  -- without the option, no pipe
  pid, report = core.spawn("/bin/sh", script("true"))
  assert(pid and report == nil and core.wait(pid) == "exit")
  -- end_with_parent: true for this process's parent, a message for another
  local ppid = math.tointeger(tonumber(helper.read("/proc/self/stat"):match("^%d+ %b() %S+ (%d+)")))
  helper.checkfail("the process 999999999 that started this one has ended", core.end_with_parent(999999999))
  assert(core.end_with_parent(ppid))
end

local function spawn_failures()
  helper.checkfail("cannot start '/nonexistent/program': no such file or directory",
                   core.spawn("/nonexistent/program", {"program"}))
  helper.checkfail("cannot start '/bin/sh': no such file or directory",
                   core.spawn("/bin/sh", script("true"), {log = root .. "/none/x.log"}))
  helper.checkerr("bad argument #2 to 'bonelab.experiment_core.spawn' (a list of arguments expected, the program's name first)",
                  core.spawn, "sh", {})
  helper.checkerr("(item 2: string expected, got number)", core.spawn, "sh", {"sh", 2})
  helper.checkerr("(unknown option 'logs' (known: env, log, report))", core.spawn, "sh", {"sh"}, {logs = "x"})
  helper.checkerr("(option 'env': variable names must be strings without '=')", core.spawn, "sh", {"sh"},
                  {env = {["A=B"] = "x"}})
  helper.checkerr("(option 'env': the value of 'A' must be a string, got table)", core.spawn, "sh", {"sh"},
                  {env = {A = {}}})
  helper.checkerr("(a process id above 1 expected)", core.wait, 1)
  helper.checkerr("(invalid option 'soon')", core.wait, 99999, "soon")
end

local function folders()
  assert(core.mkdir(root .. "/t/a/b"))
  assert(core.write_atomic(root .. "/t/a/b/f", "x"))
  assert(core.mkdir(root .. "/outside"))
  assert(core.write_atomic(root .. "/outside/keep", "x"))
  assert(os.execute(string.format("ln -s '%s/outside' '%s/t/a/link'", root, root)))
  assert(core.remove_tree(root .. "/t"))
  assert(not core.exists(root .. "/t") and core.exists(root .. "/outside/keep"))
  assert(core.remove_tree(root .. "/never-made")) -- already gone: fine
  helper.checkfail("cannot remove '/': invalid argument", core.remove_tree("/"))
  helper.checkfail("cannot remove '" .. root .. "/outside/keep/x': not a directory",
                   core.remove_tree(root .. "/outside/keep/x"))
  -- mkdir names the folder that could not be made
  helper.checkfail("cannot make folder '" .. root .. "/outside/keep/x': not a directory",
                   core.mkdir(root .. "/outside/keep/x/y"))
  helper.checkfail("cannot make folder '" .. root .. "/outside/keep': a file of that name exists",
                   core.mkdir(root .. "/outside/keep"))
  helper.checkfail("cannot make folder '': no such file or directory", core.mkdir(""))
end

local function cores()
  local n = core.cores()
  assert(math.type(n) == "integer" and n >= 1)
  assert(require("bonelab").experiment.cores() == n and require("bonelab").cells.cores() == n)
end

spawn_and_wait()
the_report_pipe()
spawn_failures()
folders()
cores()
assert(core.remove_tree(root))
print("experiment_core_spec: ok")
