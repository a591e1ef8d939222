"""Helpers for the fault tests: a workflow run in the background, its job processes, signals."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest


def children(pid: int) -> list[int]:
    """Every descendant process of ``pid`` (from /proc)."""
    parents: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = [], [pid]
    while todo:
        for child in parents.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


class Run:
    """``snakemake`` started in the background in ``workdir``."""

    def __init__(self, workdir: Path, *args: str):
        self.workdir = workdir
        self.proc = subprocess.Popen([sys.executable, "-m", "snakemake", *args], cwd=workdir,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     start_new_session=True)

    def job_pid(self, script_part: str, timeout: float = 300) -> int:
        """The pid of the running job whose command line contains ``script_part``."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for pid in children(self.proc.pid):
                argv = cmdline(pid).split()
                # the job's own interpreter, not the shell Snakemake may start it through
                if argv and Path(argv[0]).name.startswith("python") and script_part in cmdline(pid):
                    return pid
            if self.proc.poll() is not None:
                out = self.proc.stdout.read()
                raise AssertionError(f"snakemake ended before {script_part} started:\n{out}")
            time.sleep(0.2)
        raise AssertionError(f"no job running {script_part} after {timeout} s")

    def wait_for_log(self, log: str, text: str, timeout: float = 300) -> str:
        """Wait until ``log`` (relative to the workdir) contains ``text``; return the log."""
        path = self.workdir / log
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if path.is_file() and text in (got := path.read_text(errors="ignore")):
                return got
            time.sleep(0.01)
        raise AssertionError(f"{log} never said {text!r}")

    def pause_job(self, script_part: str, log: str, text: str) -> int:
        """Stop (SIGSTOP) the job running ``script_part`` as soon as its log says ``text``, and
        check it had not finished by then; return its pid. The signal sent next reaches a job
        that is certainly mid-run, however loaded the machine."""
        pid = self.job_pid(script_part)
        self.wait_for_log(log, text)
        os.kill(pid, signal.SIGSTOP)
        got = (self.workdir / log).read_text(errors="ignore")
        assert "done in" not in got, f"the job finished before it could be interrupted:\n{got}"
        return pid

    def interrupt_job(self, script_part: str, log: str, text: str, sig: int) -> int:
        """Send ``sig`` to the job running ``script_part`` while its log's last news is ``text``."""
        pid = self.pause_job(script_part, log, text)
        os.kill(pid, sig)
        if sig != signal.SIGKILL:
            os.kill(pid, signal.SIGCONT)
        return pid

    def signal(self, sig: int) -> None:
        os.kill(self.proc.pid, sig)

    def finish(self, timeout: float = 600) -> tuple[int, str]:
        out, _ = self.proc.communicate(timeout=timeout)
        return self.proc.returncode, out


@pytest.fixture
def background():
    runs: list[Run] = []

    def start(workdir, *args):
        runs.append(Run(workdir, *args))
        return runs[-1]

    yield start
    for run in runs:
        if run.proc.poll() is None:
            os.killpg(run.proc.pid, signal.SIGKILL)
            run.proc.wait()
        for pid in children(run.proc.pid):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
