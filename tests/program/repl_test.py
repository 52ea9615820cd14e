#!/usr/bin/env python3
"""repl_test: the REPL on a terminal, one case per run: repl_test.py BONELAB CASE.

Each case types into bonelab over a pseudo-terminal, as a user would, and checks what the screen shows.
Input is typed only once the prompt is up: keys typed earlier reach a terminal that is not yet in
readline's mode (a Ctrl-D typed ahead, for instance, is read as a NUL byte).
Exit status 0: passed; 1: failed; 77: skipped.
"""
import os
import sys
import tempfile

import pty_session

PROMPT = r"(?<!>)> $"  # at the end of what the screen shows: the program waits
MORE = r">> $"


def start(home):
    env = dict(os.environ, HOME=home, TERM="dumb")
    env.pop("BONELAB_HISTORY", None)
    env.pop("BONELAB_INIT", None)
    s = pty_session.Session(PROGRAM, env=env)
    s.expect(r"bonelab \d+\.\d+\.\d+ \(Lua 5\.4\)")
    s.expect(PROMPT)
    return s


def enter(s, line, then=PROMPT):
    """Types line and Enter, and waits for the prompt that follows."""
    s.send(line + "\n")
    return s.expect(then)


def result(s, line, value):
    """Types line and checks that the line after it shows value, then the prompt."""
    s.send(line + "\n")
    s.expect(r"\n(\x1b\[\?2004l)?\r?" + value + r"\r?\n")  # the line after the typed one
    s.expect(PROMPT)


def make_mesh(s):
    """Sets the global m to a box mesh; False (the case skips) when mesh.box is not bound yet."""
    s.send("mesh and mesh.box and 'yes' or 'no'\n")
    if s.expect(r"(yes|no)\r?\n").group(1) == b"no":
        print("skipped: mesh.box is not bound yet")
        return False
    s.expect(PROMPT)
    enter(s, "m = mesh.box(1, 2, 3)")
    return True


def check_history(home, entries):
    """The history file holds its header and these entries, as written (escaped)."""
    with open(os.path.join(home, ".bonelab_history")) as f:
        lines = f.read().splitlines()
    if lines != ["#bonelab history 2"] + entries:
        raise pty_session.Failure("history file holds %r" % lines[:5] + (" ..." if len(lines) > 5 else ""))


def quit_session(s):
    s.send("\x04")
    status = s.wait()
    if status != 0:
        raise pty_session.Failure("exit status %d after Ctrl-D:\n%s" % (status, s.screen()))


def case_expression(s, home):
    result(s, "1 + 1", "2")
    result(s, "'a', 2, nil", "a\t2\tnil")
    result(s, "=3*3", "9")
    enter(s, "x = 5")  # a statement prints nothing
    result(s, "x", "5")


def case_continuation(s, home):
    enter(s, "function twice(x)", MORE)
    enter(s, "  return 2 * x", MORE)
    enter(s, "end")
    result(s, "twice(21)", "42")
    enter(s, "t = {", MORE)
    enter(s, "}")
    result(s, "type(t)", "table")


def case_error(s, home):
    s.send("error('boom')\n")
    s.expect(r"bonelab: stdin:1: boom\r?\nstack traceback:")
    s.expect(PROMPT)
    s.send("1 +* 2\n")
    s.expect(r"bonelab: stdin:1: unexpected symbol near")
    s.expect(PROMPT)
    result(s, "'still here'", "still here")


def case_help(s, home):
    s.send("help()\n")
    s.expect(r"bonelab's modules")
    s.expect(r"\n  mesh +triangle meshes")
    s.expect(PROMPT)
    s.send("help(help)\n")
    s.expect(r"\nhelp\(\[x\]\)\r?\n")
    s.expect(PROMPT)


def case_table(s, home):
    """A table echoed in its short form, not as an address; print() unchanged."""
    result(s, "{b = 1, a = {1, 2}, [2] = 'two', 'one'}", r'\{"one", "two", a = \{1, 2\}, b = 1\}')
    result(s, "{x = {y = {z = {1}}}}", r"\{x = \{y = \{z = \{\.\.\.\}\}\}\}")
    enter(s, "r = {} for i = 1, 100 do r[i] = i end")
    result(s, "r", r"\{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, \.\.\. \(100 items\)\}")
    result(s, "print({})", r"table: 0x[0-9a-f]+")
    result(s, "1, {}", r"1\t\{\}")
    # too wide for a line: one entry a line, keys sorted, objects as <tostring>
    s.send("{zeta = 1, alpha = io.stdout, mid = string.rep('m', 70)}\n")
    s.expect(r"\n\{\r?\n  alpha = <file \(0x[0-9a-f]+\)>,\r?\n  mid = \"m{60,}\.\.\.\",\r?\n  zeta = 1,\r?\n\}\r?\n")
    s.expect(PROMPT)
    # a table whose values fail to show: the error, and the session goes on
    s.send("{setmetatable({}, {__tostring = function() error('no text') end})}\n")
    s.expect(r"bonelab: error calling 'print' \(.*no text\)")
    s.expect(PROMPT)
    result(s, "'still here'", "still here")


def case_table_mesh(s, home):
    if not make_mesh(s):
        return 77
    s.send("m:check()\n")
    s.expect(r"\n\{\r?\n  boundary_edges = 0,\r?\n  boundary_loops = 0,\r?\n  closed = true,\r?\n")
    s.expect(r"\r?\n  vertices = 8,\r?\n\}\r?\n")
    s.expect(PROMPT)
    result(s, "{m}", r"\{<mesh: 8 vertices, 12 faces, 1\.0 x 2\.0 x 3\.0 mm>\}")


def case_complete_global(s, home):
    enter(s, "a_long_global_name = 7")
    result(s, "a_long_glo\t", "7")
    result(s, "string.form\t'%d', 5)", "5")


def case_complete_filename(s, home):
    open(os.path.join(home, "unique_scan.stl"), "w").close()
    result(s, "'%s/uniq\t" % home, "%s/unique_scan.stl" % home)


def case_complete_field(s, home):
    enter(s, "tbl = {alpha = {beta = 5}}")
    result(s, "tbl.alp\t.be\t", "5")


def case_complete_method(s, home):
    # A table whose methods are in its metatable's __index, like a bound object
    enter(s, "obj = setmetatable({}, {__index = {volume = function() return 42 end}})")
    result(s, "obj:vo\t)", "42")
    # and a userdata: a file handle's methods
    s.send("io.stdout:wri\t'hi', '\\n')\n")
    s.expect(r"hi\r?\nfile \(0x")
    s.expect(PROMPT)


def case_complete_mesh_method(s, home):
    if not make_mesh(s):
        return 77
    result(s, "m:vo\t)", r"6(\.0)?")


def case_complete_only_methods(s, home):
    """m:<Tab><Tab> lists the methods of a mesh, not the module's constructors (mesh.box, mesh.load)."""
    if not make_mesh(s):
        return 77
    s.send("m:\t\t")
    start = s.seen
    s.expect(r"m:volume\(")
    s.expect(r"\n> m:$")
    listing = s.output[start:s.seen].decode(errors="replace")
    for constructor in ("m:box(", "m:load(", "m:icosphere(", "m:cylinder(", "m:from("):
        if constructor in listing:
            raise pty_session.Failure("m:<Tab> offers %s:\n%s" % (constructor, s.screen()))
    s.send("\x03")
    s.expect(PROMPT)
    result(s, "m:vo\t)", r"6(\.0)?")


def case_complete_result(s, home):
    """A hausdorff result's fields and methods, which its __index function hides, come from its document."""
    if not make_mesh(s):
        return 77
    enter(s, "r = hausdorff(m, m)")
    result(s, "r.wei\t", r"16(\.0)?")
    result(s, "r.p9\t", r"0(\.0)?")
    result(s, "r:perc\t95)", r"0(\.0)?")
    result(s, "r.forward.n", "8")


def case_interrupt(s, home):
    s.send("while true do end\n")
    s.expect(r"while true do end\r?\n")
    import time
    time.sleep(0.3)
    s.send("\x03")
    s.expect(r"bonelab: interrupted!")
    s.expect(PROMPT)
    result(s, "'after'", "after")


def case_cancel_line(s, home):
    s.send("this is not lua")
    s.expect("not lua")
    s.send("\x03")
    s.expect(PROMPT)
    result(s, "2 + 3", "5")
    enter(s, "for i = 1, 2 do", MORE)
    s.send("\x03")
    s.expect(PROMPT)
    result(s, "'clean'", "clean")


def case_history(s, home):
    enter(s, "h = 1")
    enter(s, "h = 1")
    enter(s, "h = 2")
    quit_session(s)
    check_history(home, ["h = 1", "h = 2"])
    # a second session sees the first one's history: Up recalls "h = 2"
    s = start(home)
    enter(s, "h = nil")
    enter(s, "\x1b[A\x1b[A")  # Up twice: "h = 2"
    result(s, "h", "2")
    quit_session(s)
    return "ended"


def case_history_multiline(s, home):
    """A chunk of several lines is one entry, in the session and in the file."""
    enter(s, "function f()", MORE)
    enter(s, "  return 'a\\\\b'", MORE)  # a backslash, which the file escapes
    enter(s, "end")
    quit_session(s)
    check_history(home, ["function f()\\n  return 'a\\\\\\\\b'\\nend"])
    s = start(home)
    enter(s, "\x1b[A")  # Up once: the whole function, run as one chunk
    result(s, "f()", r"a\\b")
    quit_session(s)
    return "ended"


def case_history_file(s, home):
    """A file of an older bonelab (one entry a line, no header) is read, cut to 1000 entries when written,
    replaced whole (no temporary file left beside it) and readable by its owner only."""
    quit_session(s)
    old = ["old = %d" % i for i in range(1200)]
    with open(os.path.join(home, ".bonelab_history"), "w") as f:
        f.write("\n".join(old) + "\n")
    s = start(home)
    enter(s, "\x1b[A")  # the last entry of the old file: old = 1199
    result(s, "old", "1199")
    quit_session(s)
    check_history(home, old[201:] + ["old"])
    left = sorted(os.listdir(home))
    if left != [".bonelab_history"]:
        raise pty_session.Failure("the home folder holds %r" % left)
    mode = os.stat(os.path.join(home, ".bonelab_history")).st_mode & 0o777
    if mode != 0o600:
        raise pty_session.Failure("history file mode %o, expected 600" % mode)
    return "ended"


def case_suspend(s, home):
    """Ctrl-Z at the prompt under a job-control shell: the terminal is the shell's while stopped."""
    quit_session(s)
    if not os.path.exists("/bin/bash"):
        print("skipped: no /bin/bash for job control")
        return 77
    env = dict(os.environ, HOME=home, TERM="dumb", PS1="SH$ ")
    sh = pty_session.Session("/bin/bash", ["--norc", "--noprofile", "-i"], env=env)
    sh.expect(r"SH\$ $")
    sh.send(PROGRAM + "\n")
    sh.expect(PROMPT)
    sh.send("1 +")
    sh.expect(r"1 \+$")
    sh.send("\x1a")
    sh.expect(r"Stopped")
    sh.expect(r"SH\$ $")
    sh.send("stty -a | grep -c -- ' icanon'\n")  # canonical mode: readline gave the terminal back
    sh.expect(r"\n1\r?\n")
    sh.expect(r"SH\$ $")
    sh.send("fg\n")
    sh.expect(r"> 1 \+$")  # the line is drawn again
    sh.send(" 2\n")
    sh.expect(r"\n3\r?\n")
    sh.expect(PROMPT)
    sh.send("\x04")
    sh.expect(r"SH\$ $")
    sh.send("exit\n")
    sh.wait()
    return "ended"


def case_eof(s, home):
    quit_session(s)
    return "ended"


def main():
    global PROGRAM
    PROGRAM, name = sys.argv[1], sys.argv[2]
    case = globals()["case_" + name]
    with tempfile.TemporaryDirectory() as home:
        s = start(home)
        try:
            outcome = case(s, home)
            if outcome == 77:
                return 77
            if outcome != "ended":
                quit_session(s)
        except pty_session.Failure as e:
            print("FAIL %s: %s" % (name, e))
            return 1
    print("ok " + name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
