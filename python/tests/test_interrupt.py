"""Ctrl-C during a 30 s solve: a child Python process is sent SIGINT while it solves, and
must return control (KeyboardInterrupt caught, a line printed) within 0.5 s of the signal,
with the interpreter still usable for another solve."""

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO

CHILD = r"""
import sys, marrt
p = marrt.Problem.load(sys.argv[1])
call = sys.argv[2]
print("solving", flush=True)
try:
    # MA-RRT* cannot prove its plan optimal on the swap: it would run its whole 30 s.
    if call == "solve":
        marrt.solve(p, "marrt", time_limit=30.0)
    else:
        marrt.solve_many([p, p, p], "marrt", time_limit=30.0, threads=2)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
# Usable afterwards: the next solves run to their end.
print(marrt.solve(p, "cbs", time_limit=30.0).status, flush=True)
print(" ".join(r.status for r in marrt.solve_many([p, p], "cbs", time_limit=30.0, threads=2)), flush=True)
"""


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child is POSIX")
@pytest.mark.parametrize("call", ["solve", "solve_many"])
def test_ctrl_c_returns_control_within_half_a_second(call):
    swap = REPO / "data" / "examples" / "swap.json"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(swap), call],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout.readline() == "solving\n"
        time.sleep(1.0)  # well inside the solve
        assert child.poll() is None
        sent = time.monotonic()
        os.kill(child.pid, signal.SIGINT)
        line = child.stdout.readline()
        waited = time.monotonic() - sent
        assert line == "interrupted\n", (line, child.stderr.read())
        assert waited < 0.5, f"control came back {waited:.3f} s after SIGINT"
        # Read through the same buffered stream as the line above (communicate() would read
        # the pipe beneath it and miss what that buffer already holds).
        out = child.stdout.read()
        child.wait(timeout=60)
        err = child.stderr.read()
        assert out == "solved\nsolved solved\n", (out, err)
        assert child.returncode == 0, err
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
