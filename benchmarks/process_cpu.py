"""Wall and CPU time of one command, and the CPU of its Snakemake process alone (Linux).

    from process_cpu import run_measured
    m = run_measured([".venv/bin/snakemake", "-c2"], cwd=checkout)
    m.wall_s, m.cpu_s, m.main_cpu_s      # the command's wall, its whole tree's CPU, Snakemake's

``cpu_s`` is the user + system time of the command and every descendant it waited for
(``os.wait4``'s rusage). ``main_cpu_s`` is the user + system time of the *Snakemake process
itself* (the scheduler, without the jobs it starts), read from ``/proc/<pid>/stat``: exactly,
when the command is that process (its final times are read after it exits and before it is
reaped, ``os.waitid(WNOWAIT)``); else (``make reproduce`` runs Snakemake as its child) sampled
every ``interval`` seconds, so it may miss up to ``interval`` seconds of CPU per thread at its
end. Hand-written because neither ``resource`` nor ``psutil`` separate one descendant's own time
from that of its children after they exit.
"""

from __future__ import annotations

import os
import subprocess
import threading
import time
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Measurement", "run_measured", "is_snakemake"]

TICK = os.sysconf("SC_CLK_TCK")


@dataclass(frozen=True)
class Measurement:
    """One command: exit code, wall (s), CPU of its tree (s), CPU of its Snakemake process (s;
    None if it started none), and whether that was read exactly or sampled."""

    returncode: int
    wall_s: float
    cpu_s: float
    main_cpu_s: float | None
    main_exact: bool


def _stat(pid: int) -> tuple[int, float] | None:
    """(parent pid, own user + system CPU s) of process ``pid``, None if it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2 :].split()  # after "pid (comm) "
    return int(fields[1]), (int(fields[11]) + int(fields[12])) / TICK


def _cmdline(pid: int) -> list[str]:
    try:
        raw = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return []
    return [part.decode(errors="replace") for part in raw.split(b"\0") if part]


def is_snakemake(argv: list[str]) -> bool:
    """Whether a command line runs Snakemake: ``snakemake ...``, ``python .../snakemake ...``
    (its entry-point script) or ``python -m snakemake ...``."""
    head = argv[:3]
    if any(os.path.basename(a) == "snakemake" for a in head[:2]):
        return True
    return len(head) >= 3 and head[1] == "-m" and head[2] == "snakemake"


def _descendants(root: int) -> list[int]:
    """Pids of the living descendants of ``root``, parents before children."""
    children: dict[int, list[int]] = {}
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            found = _stat(int(entry.name))
            if found is not None:
                children.setdefault(found[0], []).append(int(entry.name))
    order, stack = [], list(children.get(root, []))
    while stack:
        pid = stack.pop(0)
        order.append(pid)
        stack.extend(children.get(pid, []))
    return order


class _Sampler(threading.Thread):
    """Finds the first Snakemake process below ``root`` and samples its own CPU time."""

    def __init__(self, root: int, interval: float) -> None:
        super().__init__(daemon=True)
        self.root, self.interval = root, interval
        self.pid: int | None = root if is_snakemake(_cmdline(root)) else None
        self.cpu_s: float | None = None
        self.stop = threading.Event()

    def run(self) -> None:
        while not self.stop.is_set():
            if self.pid is None:
                self.pid = next((p for p in _descendants(self.root) if is_snakemake(_cmdline(p))),
                                None)  # fmt: skip
            if self.pid is not None and (found := _stat(self.pid)) is not None:
                self.cpu_s = found[1]
            self.stop.wait(self.interval)


def run_measured(cmd: list[str], *, cwd=None, env=None, stdout=None, stderr=None,
                 interval: float = 0.1) -> Measurement:  # fmt: skip
    """Run ``cmd`` to its end and measure it (see the module docstring); ``stdout``/``stderr``
    as for subprocess.Popen."""
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=stdout, stderr=stderr)
    sampler = _Sampler(proc.pid, interval)
    sampler.start()
    os.waitid(os.P_PID, proc.pid, os.WEXITED | os.WNOWAIT)  # exited, not yet reaped
    exact = sampler.pid == proc.pid
    final = _stat(proc.pid) if exact else None
    sampler.stop.set()
    sampler.join()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - started
    proc.returncode = os.waitstatus_to_exitcode(status)
    main = final[1] if final is not None else sampler.cpu_s
    return Measurement(proc.returncode, wall, usage.ru_utime + usage.ru_stime, main, exact)
