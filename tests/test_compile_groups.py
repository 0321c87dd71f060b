"""ikbench.solvers.compile_groups: the compile job's two groups share no numba function (so two
processes may compile them at once), the call graph that says so finds callees, the job
compiles both groups whatever its core count, and the test session's one compile
(compile_everything) leaves every kernel it warms in numba's cache."""

from __future__ import annotations

import os
import sys
import textwrap

import pytest

from ikbench.solvers import compile_groups as groups


def test_the_two_groups_share_no_numba_function():
    modules = groups.group_modules()
    assert set(modules) == set(groups.GROUPS)
    kinematics = groups.numba_functions(modules["kinematics"])
    metaheuristics = groups.numba_functions(modules["metaheuristics"])
    assert not kinematics & metaheuristics
    # what each group's warm-up is for (and the helpers their kernels call)
    assert {"ikbench.kinematics.dh_kernels.evaluate_population",
            "ikbench.kinematics.chain_kernels.evaluate_population",
            "ikbench.kinematics.measure_kernels.pose_measures",
            "ikbench.kinematics.linalg_kernels._residual",
            "ikbench.solvers.levenberg_marquardt.solve_damped"} <= kinematics  # fmt: skip
    assert {"ikbench.solvers.pso._move", "ikbench.solvers.alo._ants",
            "ikbench.solvers._random.uniform", "ikbench.solvers._ga_matlab.breed_matlab_adaptive",
            "ikbench.solvers.base._track_best"} <= metaheuristics  # fmt: skip


def test_the_league_groups_share_no_numba_function_beyond_what_compiles_before_them():
    """compile_everything compiles the two league groups at once after the groups and the
    peer helpers: what each can compile besides those is disjoint, and holds its kernels."""
    before = set()
    for modules in groups.group_modules().values():
        before |= groups.numba_functions(modules)
    league = groups.league_modules()
    assert set(league) == {"peer helpers", *groups.LEAGUE_GROUPS}
    before |= groups.numba_functions(league["peer helpers"])
    squares = groups.numba_functions(league["least squares"]) - before
    closed = groups.numba_functions(league["closed forms"]) - before
    assert not squares & closed, sorted(squares & closed)
    peers = "ikbench.solvers.peers"
    assert {f"{peers}._restarts.seed_rows_ok", f"{peers}._restarts.target_frame",
            "ikbench.solvers.batch_targets._target_codes"} <= before  # fmt: skip
    assert {
        f"{peers}.least_squares.compiled_lm",
        f"{peers}.least_squares.restart_run",
        f"{peers}.seed_library.library_seeds",
        "ikbench.solvers.batch._solve_all",
    } <= squares
    assert {f"{peers}.analytic_floor.floor_call", "ikbench.solvers.analytic_batch._solve_all",
            "ikbench.kinematics.analytic_kernels.ur_solutions",
            f"{peers}.tracik.quaternion_xyzw"} <= closed  # fmt: skip


def test_the_call_graph_follows_globals_module_attributes_and_python_code(tmp_path, monkeypatch):
    """A kernel's callee named by a global or as a module attribute, and a kernel a module's
    Python function calls, are found; a kernel nobody names is not."""
    (tmp_path / "cg_leaf.py").write_text(
        textwrap.dedent("""
        from numba import njit

        @njit
        def leaf(x):
            return x + 1.0

        @njit
        def unused(x):
            return x
    """)
    )
    (tmp_path / "cg_mid.py").write_text(
        textwrap.dedent("""
        from numba import njit
        import cg_leaf

        @njit
        def mid(x):
            return cg_leaf.leaf(x) * 2.0
    """)
    )
    (tmp_path / "cg_top.py").write_text(
        textwrap.dedent("""
        from numba import njit
        from cg_mid import mid
        import cg_leaf

        def python_caller(x):
            return cg_leaf.unused(x)

        class Holder:
            def method(self, x):
                return mid(x)
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("cg_leaf", "cg_mid", "cg_top"):
        sys.modules.pop(name, None)
    assert groups.numba_functions(["cg_top"]) == {"cg_mid.mid", "cg_leaf.leaf", "cg_leaf.unused"}
    assert groups.numba_functions(["cg_mid"]) == {"cg_mid.mid", "cg_leaf.leaf"}


def test_compile_groups_runs_every_group_once_in_order_or_at_once(tmp_path, monkeypatch):
    """One worker: every group here, in order. Two: the first here and the second in another
    process, at the same time: each announces its start and waits for the other's."""
    (tmp_path / "cg_groups.py").write_text(
        textwrap.dedent(f"""
        import os, time
        FOLDER = {str(tmp_path)!r}

        def record(name, wait_for=None):
            open(os.path.join(FOLDER, name + ".started"), "w").close()
            other = os.path.join(FOLDER, str(wait_for) + ".started")
            deadline = time.time() + 120
            while wait_for and not os.path.exists(other) and time.time() < deadline:
                time.sleep(0.05)
            with open(os.path.join(FOLDER, name), "w") as fh:
                fh.write(f"{{os.getpid()}} {{bool(wait_for) and os.path.exists(other)}}")

        def alone_first():
            record("alone_first")

        def alone_second():
            assert os.path.exists(os.path.join(FOLDER, "alone_first"))  # after the first
            record("alone_second")

        def first():
            record("first", wait_for="second")

        def second():
            record("second", wait_for="first")
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    import cg_groups

    def read(name):
        pid, saw = (tmp_path / name).read_text().split()
        return int(pid), saw == "True"

    alone = {"alone_first": cg_groups.alone_first, "alone_second": cg_groups.alone_second}
    assert list(groups.compile_groups(1, alone)) == ["alone_first", "alone_second"]
    assert read("alone_first")[0] == read("alone_second")[0] == os.getpid()
    seconds = groups.compile_groups(2, {"first": cg_groups.first, "second": cg_groups.second})
    assert set(seconds) == {"first", "second"}
    (pid1, saw1), (pid2, saw2) = read("first"), read("second")
    assert pid1 == os.getpid() != pid2 and saw1 and saw2  # two processes, running together


def test_the_compile_job_holds_the_lock_and_passes_its_threads(tmp_path, monkeypatch):
    """The compile rule (compile_groups.run): the groups are compiled in as many processes as
    the job's threads, under the warm-up lock, then the flag file names the numba version and
    each group's time."""
    import numba

    from ikbench.solvers import compile_groups, warmup

    seen = []

    def fake(workers):
        seen.append((workers, warmup._LOCK_DEPTH[0]))
        return {"kinematics": 1.5, "metaheuristics": 0.25}

    monkeypatch.setattr(compile_groups, "compile_groups", fake)
    flag = tmp_path / "numba.txt"
    compile_groups.run({}, {}, {"flag": str(flag)}, threads=2)
    assert seen == [(2, 1)]
    text = flag.read_text()
    assert text.startswith(f"numba {numba.__version__}; warm-up ")
    assert "(kinematics 1.50 s, metaheuristics 0.25 s; 2 processes)" in text


def test_a_failing_group_in_the_other_process_is_an_error_naming_it(tmp_path, monkeypatch):
    (tmp_path / "cg_broken.py").write_text(
        "def fine():\n    pass\n\n\ndef broken():\n    raise ValueError('planted failure')\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    import cg_broken

    with pytest.raises(RuntimeError, match=r"compiling group broken failed:(.|\n)*planted failure"):
        groups.compile_groups(2, {"fine": cg_broken.fine, "broken": cg_broken.broken})


_CACHED_CHILD = """
import json, sys
from numba.core.registry import CPUDispatcher
from ikbench.solvers.compile_groups import compile_everything
compile_everything(1)
kernels = {f"{m.__name__}.{name}": d for m in list(sys.modules.values())
           if getattr(m, "__name__", "").startswith("ikbench.")
           for name, d in vars(m).items() if isinstance(d, CPUDispatcher)}
print(json.dumps({"hits": sorted(k for k, d in kernels.items() if d.stats.cache_hits),
                  "misses": sorted(k for k, d in kernels.items() if d.stats.cache_misses)}))
"""


def test_the_test_sessions_compile_leaves_every_warmed_kernel_in_the_cache(tmp_path_factory):
    """tests/shared_checkout.compile_package compiles the package once per session before its
    snapshot is copied: warming every kernel again from the snapshot (compile_everything,
    groups and league) in a fresh interpreter loads each one and compiles none."""
    import json
    import subprocess

    from shared_checkout import jobs_environment, package_snapshot

    src = package_snapshot(tmp_path_factory)
    proc = subprocess.run([sys.executable, "-c", _CACHED_CHILD], env=jobs_environment(src),
                          capture_output=True, text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    kernels = json.loads(proc.stdout.strip().splitlines()[-1])
    assert kernels["misses"] == []
    expected = {"ikbench.solvers.peers.least_squares.restart_attempt",
                "ikbench.solvers.peers.analytic_floor.floor_call",
                "ikbench.solvers.batch._solve_all", "ikbench.solvers.pso._move",
                "ikbench.kinematics.chain_kernels.evaluate_population"}  # fmt: skip
    assert expected <= set(kernels["hits"])
