"""``ahead serve`` as a real process, for the tests that signal it (SIGSTOP, SIGINT) or need its CLI."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def start_serve(record_dir: Path, *flags: str) -> tuple[subprocess.Popen[str], str]:
    """Start ``ahead serve --port 0 --record-dir RECORD_DIR FLAGS...``; the process and the URL it
    prints once it listens. Fails with its stderr when it does not start."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "ahead", "serve", "--port", "0", "--record-dir", str(record_dir), *flags],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    if "serving on" not in line:
        proc.kill()
        _, err = proc.communicate()
        raise AssertionError(f"ahead serve did not start: {line!r} {err}")
    return proc, line.split("serving on ")[1].split()[0]
