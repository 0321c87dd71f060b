"""What the reproduction costs a newcomer, and how much of a run Snakemake's own process takes.

    python benchmarks/costs.py fresh              # clone, make setup, make reproduce (cold),
                                                  # make reproduce after statistics.alpha, make test
    python benchmarks/costs.py fresh --dry-run    # the steps it would run, nothing run
    python benchmarks/costs.py fresh --configfile config/test.yaml \
        --pytest-args tests/test_angles.py        # the same steps on a tiny study (a trial)
    python benchmarks/costs.py workflow --configfile config/test.yaml --baseline REF --rounds 2
                                                  # snakemake -c2 from scratch, HEAD and REF
                                                  # alternating, warm kernel caches
    python benchmarks/costs.py commands -- 'CMD' 'CMD'   # any shell commands, measured alike

``fresh`` clones this repository (``--source``, ``--ref``; committed files only) into a new
directory and runs there, with empty user caches (pip's, uv's, matplotlib's, numba's:
``XDG_CACHE_HOME`` and ``MPLCONFIGDIR`` inside the work directory; ``--warm-pip`` keeps pip's
and uv's): ``make setup``, ``make reproduce`` (the numba cache starts empty: it lives in the
clone), ``statistics.alpha`` changed in the config and ``make reproduce`` again, ``make test``.
``--configfile`` copies a config over the clone's config/config.yaml first (so ``make
reproduce`` runs that study) and ``--pytest-args`` restricts ``make test``
(``PYTEST_ADDOPTS``): trials only, the figures of docs/costs.md come from the defaults.

Every step prints one row of one Markdown table (:data:`COLUMNS`): the step, its command, wall
and CPU seconds (the command and all it waited for), the CPU seconds of its Snakemake process
alone and their share of the step's CPU (process_cpu.py), its exit code, the machine, the 1-min
load average at its start and end, and its start time (UTC). ``--json FILE`` writes the rows too.
Timings on a shared machine are noisy: compare rows of one run, and quote the load.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from process_cpu import run_measured  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
COLUMNS = ("step", "command", "wall s", "CPU s", "Snakemake CPU s", "Snakemake share",
           "exit", "machine", "load 1 min (start, end)", "date (UTC)")  # fmt: skip
DASH = "—"
ALPHA_FROM, ALPHA_TO = "0.05", "0.01"
TREE = ("Snakefile", "workflow", "config", "profiles", "src")  # what a workflow run needs


@dataclass(frozen=True)
class Step:
    """One command to measure: a label, a shell command, where to run it, and whether it runs
    Snakemake (then its own CPU is reported)."""

    label: str
    command: str
    cwd: Path
    snakemake: bool = False
    env: dict | None = None


@dataclass(frozen=True)
class Result:
    """One measured step (None: not run, a dry run)."""

    step: str
    command: str
    wall_s: float | None
    cpu_s: float | None
    snakemake_cpu_s: float | None
    exit: int | None
    machine: str
    load_start: float | None
    load_end: float | None
    date: str


def machine() -> str:
    """'<system> <arch>, <n> cores, <GB> GB, <CPU model>, Python <version>'."""
    model, memory = platform.processor() or "unknown CPU", 0.0
    try:
        text = Path("/proc/cpuinfo").read_text()
        model = re.search(r"^model name\s*:\s*(.+)$", text, re.M).group(1).strip()
        kib = re.search(r"^MemTotal:\s*(\d+)", Path("/proc/meminfo").read_text(), re.M)
        memory = int(kib.group(1)) / 2**20
    except (OSError, AttributeError):
        pass
    return (f"{platform.system()} {platform.machine()}, {os.cpu_count()} cores, "
            f"{memory:.0f} GB, {model}, Python {platform.python_version()}")  # fmt: skip


def now() -> str:
    return datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M")


def _argv(command: str) -> list[str]:
    """A simple command as its words (its process is the one measured: Snakemake's own CPU is
    then exact), anything with shell syntax through bash."""
    if re.search(r"[;&|<>()$`*?~]", command):
        return ["bash", "-c", command]
    return shlex.split(command)


def run_step(step: Step, log, host: str) -> Result:
    """Run ``step`` (stdout and stderr to ``log``) and measure it."""
    date, load = now(), os.getloadavg()[0]
    print(f"[costs] {step.label}: {step.command} (in {step.cwd})", file=sys.stderr, flush=True)
    m = run_measured(_argv(step.command), cwd=step.cwd, env=step.env, stdout=log,
                     stderr=subprocess.STDOUT)  # fmt: skip
    main = m.main_cpu_s if step.snakemake else None
    return Result(step.label, step.command, m.wall_s, m.cpu_s, main, m.returncode, host, load,
                  os.getloadavg()[0], date)  # fmt: skip


def planned(step: Step, host: str) -> Result:
    return Result(step.label, step.command, None, None, None, None, host, None, None, now())


def _number(value: float | None, digits: int = 1) -> str:
    return DASH if value is None else f"{value:.{digits}f}"


def table(results: list[Result]) -> str:
    """The Markdown table of ``results`` (columns :data:`COLUMNS`)."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for r in results:
        share = None
        if r.snakemake_cpu_s is not None and r.cpu_s:
            share = 100 * r.snakemake_cpu_s / r.cpu_s
        cells = [r.step, f"`{r.command}`", _number(r.wall_s), _number(r.cpu_s),
                 _number(r.snakemake_cpu_s), DASH if share is None else f"{share:.1f} %",
                 DASH if r.exit is None else str(r.exit), r.machine,
                 f"{_number(r.load_start, 2)}, {_number(r.load_end, 2)}", r.date]  # fmt: skip
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    return "\n".join(lines)


def set_alpha(config: Path, value: str) -> None:
    """Replace the value of ``statistics.alpha`` in the YAML file ``config`` (text edit: the
    comments stay); ValueError naming the file if it has no such line."""
    text = config.read_text(encoding="utf-8")
    pattern = re.compile(r"(^statistics:\n(?:[ \t]+.*\n|\n)*?[ \t]+alpha:[ \t]*)([^\s#]+)", re.M)
    edited, count = pattern.subn(lambda m: m.group(1) + value, text, count=1)
    if count != 1:
        raise ValueError(f"{config}: no statistics.alpha line to change")
    config.write_text(edited, encoding="utf-8")


# ----------------------------------------------------------------------------- fresh
def _user_cache() -> Path:
    """The caller's user cache folder (XDG_CACHE_HOME, else ~/.cache)."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")


def fresh_environment(work: Path, warm_pip: bool) -> dict:
    """The environment of every step: empty user caches inside ``work`` (pip's and uv's too
    unless ``warm_pip``), no NUMBA_CACHE_DIR or PYTHONPATH from the caller, and none of its
    switches that turn pip's or uv's cache off (a warm run inside a cold one stays warm)."""
    dropped = ("NUMBA_CACHE_DIR", "PYTHONPATH", "PIP_NO_CACHE_DIR", "UV_NO_CACHE")
    env = {k: v for k, v in os.environ.items() if k not in dropped}
    if warm_pip:
        cache = subprocess.run([sys.executable, "-m", "pip", "cache", "dir"], text=True,
                               capture_output=True).stdout.strip()  # fmt: skip
        if cache:
            env["PIP_CACHE_DIR"] = cache
        env["UV_CACHE_DIR"] = os.environ.get("UV_CACHE_DIR") or str(_user_cache() / "uv")
    else:
        env["PIP_NO_CACHE_DIR"] = env["UV_NO_CACHE"] = "1"
    env["XDG_CACHE_HOME"] = str(work / "cache")
    env["MPLCONFIGDIR"] = str(work / "mplconfig")
    return env


def fresh_steps(args, work: Path, env: dict) -> list[Step]:
    """The clone and the four steps of the newcomer's first session (see the module doc)."""
    clone = work / "ikbench"
    q = shlex.quote
    source = args.source or str(REPO)
    steps = [Step("clone", f"git clone --quiet {q(source)} {q(str(clone))} && git -C "
                  f"{q(str(clone))} checkout --quiet {q(args.ref)}", work, env=env)]  # fmt: skip
    if args.configfile:
        steps.append(Step("tiny study", f"cp {q(str(Path(args.configfile).resolve()))} "
                          "config/config.yaml", clone, env=env))  # fmt: skip
    test_env = dict(env, PYTEST_ADDOPTS=args.pytest_args) if args.pytest_args else env
    return steps + [
        Step("make setup (fresh venv)", "make setup", clone, env=env),
        Step("make reproduce (cold caches)", "make reproduce", clone, snakemake=True, env=env),
        Step(
            f"rerun after statistics.alpha {ALPHA_FROM} -> {ALPHA_TO}",
            "make reproduce",
            clone,
            snakemake=True,
            env=env,
        ),
        Step("make test", "make test", clone, env=test_env),
    ]


def run_fresh(args) -> list[Result]:
    work = Path(args.dir or tempfile.mkdtemp(prefix="ikbench-costs-")).resolve()
    env = fresh_environment(work, args.warm_pip)
    steps, host = fresh_steps(args, work, env), machine()
    if args.dry_run:
        return [planned(s, host) for s in steps]
    work.mkdir(parents=True, exist_ok=True)
    if (work / "ikbench").exists():
        raise SystemExit(f"{work / 'ikbench'} exists: give an empty --dir")
    results = []
    with open(work / "costs.log", "a", encoding="utf-8") as log:
        for step in steps:
            config = step.cwd / "config" / "config.yaml"
            if step.label.startswith("rerun after statistics.alpha"):
                set_alpha(config, ALPHA_TO)
            elif step.label == "make test":  # the tests read the committed config
                set_alpha(config, ALPHA_FROM)
            results.append(run_step(step, log, host))
            if results[-1].exit != 0:
                print(f"[costs] {step.label} failed: see {work / 'costs.log'}", file=sys.stderr)
                break
    return results


# ----------------------------------------------------------------------------- workflow
def export_tree(ref: str, into: Path) -> Path:
    """The workflow files of git ref ``ref`` of this repository (:data:`TREE`) under ``into``."""
    into.mkdir(parents=True)
    archive = subprocess.run(["git", "-C", str(REPO), "archive", ref, *TREE],
                             capture_output=True, check=True).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


def run_workflow(args) -> list[Result]:
    """``snakemake -c<cores>`` from scratch (no results/, .snakemake/), per ref and round, refs
    alternating; each ref's kernels compiled into its tree's numba cache once, unmeasured,
    before the first round."""
    refs = [args.ref] + ([args.baseline] if args.baseline else [])
    work = Path(tempfile.mkdtemp(prefix="ikbench-workflow-"))
    snakemake = str(Path(sys.executable).parent / "snakemake")
    options = f"-c{args.cores} --configfile {shlex.quote(args.configfile)} {args.snakemake_args}"
    host, results = machine(), []
    trees = {ref: export_tree(ref, work / f"tree{k}") for k, ref in enumerate(refs)}
    with open(work / "costs.log", "a", encoding="utf-8") as log:
        for ref, tree in trees.items():
            env = {**os.environ, "PYTHONPATH": str(tree / "src")}
            warm = Step(
                f"{ref} compile",  # the target first: --configfile takes every word after it
                f"{snakemake} -c2 results/compile/numba.txt --configfile "
                f"{shlex.quote(args.configfile)} {args.snakemake_args}".strip(),
                tree,
                env=env,
            )
            if run_step(warm, log, host).exit != 0:
                raise SystemExit(f"[costs] compile of {ref} failed: see {work / 'costs.log'}")
        for round_ in range(1, args.rounds + 1):
            for ref, tree in trees.items() if round_ % 2 else reversed(trees.items()):
                for folder in ("results", ".snakemake"):
                    shutil.rmtree(tree / folder, ignore_errors=True)
                env = {**os.environ, "PYTHONPATH": str(tree / "src")}
                step = Step(f"{ref} round {round_}", f"{snakemake} {options}".strip(), tree,
                            snakemake=True, env=env)  # fmt: skip
                results.append(run_step(step, log, host))
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return results


def summary(results: list[Result]) -> str:
    """Per ref (the label before ' round'): medians of wall, CPU and Snakemake CPU."""
    by_ref: dict[str, list[Result]] = {}
    for r in results:
        by_ref.setdefault(r.step.rsplit(" round", 1)[0], []).append(r)
    lines = ["| ref | rounds | median wall s | median CPU s | median Snakemake CPU s | share |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for ref, rows in by_ref.items():
        wall, cpu = (statistics.median(getattr(r, k) for r in rows) for k in ("wall_s", "cpu_s"))
        own = statistics.median(r.snakemake_cpu_s or 0.0 for r in rows)
        lines.append(f"| {ref} | {len(rows)} | {wall:.1f} | {cpu:.1f} | {own:.1f} | "
                     f"{100 * own / cpu:.1f} % |")  # fmt: skip
    return "\n".join(lines)


# ----------------------------------------------------------------------------- commands
def run_commands(args) -> list[Result]:
    host, results = machine(), []
    for k, command in enumerate(args.commands, 1):
        step = Step(f"command {k}", command, Path.cwd(), snakemake=True)
        results.append(run_step(step, subprocess.DEVNULL, host))
    return results


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="also write the rows here")
    sub = parser.add_subparsers(dest="mode", required=True)
    fresh = sub.add_parser("fresh", help="a newcomer's first session in a fresh clone")
    fresh.add_argument("--source", help="repository to clone (default: this one)")
    fresh.add_argument("--ref", default="HEAD", help="commit to check out (default HEAD)")
    fresh.add_argument("--dir", help="work directory (default: a new temporary one)")
    fresh.add_argument("--configfile", help="copied over config/config.yaml (a trial)")
    fresh.add_argument("--pytest-args", help="PYTEST_ADDOPTS of make test (a trial)")
    fresh.add_argument("--warm-pip", action="store_true", help="keep pip's and uv's caches")
    fresh.add_argument("--dry-run", action="store_true", help="print the steps, run nothing")
    flow = sub.add_parser("workflow", help="snakemake from scratch, per ref, alternating")
    flow.add_argument("--configfile", default="config/test.yaml")
    flow.add_argument("--ref", default="HEAD")
    flow.add_argument("--baseline", help="a second ref, run alternately with --ref")
    flow.add_argument("--rounds", type=int, default=2)
    flow.add_argument("--cores", type=int, default=2)
    flow.add_argument("--snakemake-args", default="", help="more snakemake options")
    flow.add_argument("--keep", action="store_true", help="keep the work directory")
    cmds = sub.add_parser("commands", help="measure the given shell commands")
    cmds.add_argument("commands", nargs="+")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    run = {"fresh": run_fresh, "workflow": run_workflow, "commands": run_commands}[args.mode]
    results = run(args)
    print(table(results))
    if args.mode == "workflow":
        print()
        print(summary(results))
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in results], indent=2))
    return 0 if all(r.exit in (0, None) for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
