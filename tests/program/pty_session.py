"""pty_session: bonelab on a pseudo-terminal, for the REPL tests (the REPL behaves differently off one).

A Session starts the program with a pty as its controlling terminal, so that readline runs and Ctrl-C
(byte 0x03) becomes SIGINT through the terminal, exactly as for a user. expect() waits for a regular
expression in the output and fails with what was seen, so a failing test says what the screen showed.
"""
import os
import pty
import re
import select
import signal
import time

TIMEOUT = 10.0


class Failure(Exception):
    pass


class Session:
    def __init__(self, program, args=(), env=None):
        self.output = b""
        self.seen = 0
        pid, fd = pty.fork()
        if pid == 0:
            os.execve(program, [program] + list(args), env or os.environ)
        self.pid, self.fd = pid, fd

    def send(self, text):
        os.write(self.fd, text.encode())

    def _read(self, timeout):
        r, _, _ = select.select([self.fd], [], [], timeout)
        if not r:
            return False
        try:
            data = os.read(self.fd, 4096)
        except OSError:  # the program has ended: Linux reports EIO on the master
            return None
        if not data:
            return None
        self.output += data
        return True

    def expect(self, pattern, timeout=TIMEOUT):
        """Waits for pattern after what the previous expect matched; returns the match."""
        regex = re.compile(pattern.encode() if isinstance(pattern, str) else pattern)
        deadline = time.monotonic() + timeout
        while True:
            m = regex.search(self.output, self.seen)
            if m:
                self.seen = m.end()
                return m
            left = deadline - time.monotonic()
            if left <= 0 or self._read(left) is None:
                raise Failure("expected %r, the terminal showed:\n%s" % (pattern, self.screen()))

    def screen(self):
        return self.output.decode(errors="replace")

    def wait(self, timeout=TIMEOUT):
        """Reads until the program ends; returns its exit status."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                while self._read(0.05):
                    pass
                return os.waitstatus_to_exitcode(status)
            self._read(0.05)
        os.kill(self.pid, signal.SIGKILL)
        os.waitpid(self.pid, 0)
        raise Failure("the program did not end; the terminal showed:\n" + self.screen())
