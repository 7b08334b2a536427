"""Helpers of the ground segment's tests (imported by them; fixtures are in conftest.py)."""
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run_cli(*args, timeout=60, stdin=None):
    """The ground CLI as an operator runs it (a separate Python process)."""
    import subprocess
    env = dict(os.environ)
    env["PYTHONPATH"] = f"{ROOT / 'msgs'}:{ROOT / 'ground'}"
    return subprocess.run([sys.executable, "-m", "pixelrig_ground", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=env, input=stdin)


def threads_taking_stop_signals(pid):
    """The thread ids of a process's threads that do not block SIGINT or SIGTERM: the kernel may
    hand a stop signal sent to the process to any of them. Our programs want the main thread
    only, whose wait the signal then interrupts (ground/dds/stop_signals.hpp)."""
    import signal
    stop = (1 << (signal.SIGINT - 1)) | (1 << (signal.SIGTERM - 1))
    takers = []
    for tid in sorted(os.listdir(f"/proc/{pid}/task"), key=int):
        try:
            with open(f"/proc/{pid}/task/{tid}/status") as f:
                fields = dict(line.rstrip("\n").split(":\t", 1) for line in f if ":\t" in line)
        except OSError:  # the thread ended meanwhile
            continue
        if int(fields["SigBlk"], 16) & stop != stop:
            takers.append(int(tid))
    return takers
